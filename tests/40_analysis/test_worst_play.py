"""Known answers for chacra.analysis.play.worst_play: the largest play of the parts and the part, as play gives."""

import math

import numpy as np
import pytest

import chacra
from chacra.analysis.play import play, worst_play
from chacra.analysis.statics import jacobians
from chacra.examples import chain_character, example, example_names
from chacra.kinematics import Kinematics
from chacra.synthesis.robustness import character_parts


def _inputs(mechanism, steps):
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.linspace(0.0, 2.0 * math.pi, steps, endpoint=False))
    compiled = kinematics.compiled
    parts, vertices = character_parts(mechanism, compiled)
    jacobian = jacobians(kinematics, trace.angles).factorize()
    return jacobian, kinematics.system, compiled, trace.angles, vertices, parts


def _expected(jacobian, system, compiled, angles, vertices, parts):
    result = play(jacobian, system, compiled, angles, vertices, 0.1, None, parts)
    worst = max(parts, key=lambda k: result.play[k])
    return float(result.play[worst]), worst


CASES = list(example_names()) + ["chain-12"]


@pytest.fixture(scope="module")
def designs():
    found = {name: chacra.design(example(name), fabricate=False) for name in example_names()}
    found["chain-12"] = chacra.design(chain_character(12, link_length=80.0, link_width=30.0, turn_deg=20.0),
                                      fabricate=False)
    return found


@pytest.mark.parametrize("name", CASES)
def test_the_worst_play_is_that_of_play(designs, name):
    inputs = _inputs(designs[name], 49)  # every step evaluated: the bounded, pruned evaluation
    assert worst_play(*inputs[:5], 0.1, inputs[5]) == _expected(*inputs)


def test_a_sampled_evaluation_gives_the_worst_play_of_play_too(designs):
    inputs = _inputs(designs["chain-12"], 150)  # every k-th step and refined around the worst: play itself
    assert worst_play(*inputs[:5], 0.1, inputs[5]) == _expected(*inputs)


def test_without_parts_nothing_wanders(designs):
    inputs = _inputs(designs["fish-tail"], 49)
    assert worst_play(*inputs[:5], 0.1, set()) == (0.0, None)


def test_the_rows_as_solved_are_the_inverse_rows_read_through_their_places(designs):
    jacobian, system = _inputs(designs["chain-12"], 8)[:2]
    columns = np.array([5, 0, 3, system.n_variables - 1, 1, 7])
    solved, places = jacobian.inverse_rows_unordered(columns)
    expected = np.linalg.inv(jacobian.dense())[:, columns, :].transpose(2, 0, 1)
    np.testing.assert_allclose(solved[:, :, places], expected, atol=1e-9)
    assert np.array_equal(solved[:, :, places], jacobian.inverse_rows(columns))
