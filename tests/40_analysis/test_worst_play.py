"""Known answers for chacra.analysis.play.worst_play: the largest play of the parts and the part, as play gives."""

import math

import numpy as np
import pytest

import chacra
from chacra.analysis.play import play, worst_play
from chacra.analysis.statics import jacobians
from chacra.analysis.triangular import BatchedJacobian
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


def test_the_rows_coupled_entry_by_entry_are_the_inverse_rows_too(designs, monkeypatch):
    """Above a few columns a block's coupling is subtracted entry by entry, over the columns each row can be
    nonzero in: the same rows of J^-1."""
    import sys

    monkeypatch.setattr(sys.modules["chacra.analysis.triangular"], "_FEW_COLUMNS", 0)
    jacobian, system = _inputs(designs["chain-12"], 8)[:2]
    columns = np.array([5, 0, 3, system.n_variables - 1, 1, 7])
    solved, places = jacobian.inverse_rows_unordered(columns)
    expected = np.linalg.inv(jacobian.dense())[:, columns, :].transpose(2, 0, 1)
    np.testing.assert_allclose(solved[:, :, places], expected, atol=1e-9)


def test_the_bounds_summed_as_the_rows_are_solved_are_those_of_every_pin(designs):
    """The bound's sums over the pins, from the rows of J^-1 block by block as they are solved (none kept), are
    the sums over every pin and column of the whole rows."""
    from chacra.analysis.play import _streamed_norm_sums

    jacobian, system, compiled, angles, vertices, parts = _inputs(designs["chain-12"], 49)
    pins = compiled.joint_count
    group = [int(b) for b in system.free_bodies if b in parts]
    position = {int(b): k for k, b in enumerate(system.free_bodies)}
    columns = np.array([3 * position[b] + axis for b in group for axis in range(3)])
    solved, places = jacobian.inverse_rows_unordered(columns)
    places = places.reshape(-1, 3)
    rotation, translation = _streamed_norm_sums(jacobian, columns, pins, 49)
    squares = np.square(solved[:2 * pins]).reshape(pins, 2, 49, -1).sum(axis=1)
    np.testing.assert_allclose(rotation, np.sqrt(squares[:, :, places[:, 0]]).sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(translation, np.sqrt(squares[:, :, places[:, 1]] + squares[:, :, places[:, 2]]
                                                    ).sum(axis=0), rtol=1e-12)


@pytest.mark.parametrize("name", CASES)
def test_the_rows_solved_block_by_block_are_those_of_the_whole_solve(designs, name):
    """inverse_rows_blocks yields each block's rows as inverse_rows_unordered has them, bit for bit."""
    jacobian, system = _inputs(designs[name], 12)[:2]
    columns = np.arange(system.n_variables)[::-1]
    whole, places = jacobian.inverse_rows_unordered(columns)
    streamed_places, blocks = jacobian.inverse_rows_blocks(columns)
    assert np.array_equal(streamed_places, places)
    seen = 0
    for rows, solved in blocks:
        count = solved.shape[2]
        assert np.array_equal(whole[rows, :, :count], solved.transpose(1, 0, 2))
        assert not whole[rows, :, count:].any()
        seen += len(rows)
    assert seen == system.n_equations


@pytest.mark.parametrize("name", CASES)
def test_a_few_columns_solved_alone_like_all_of_them_are_the_same_numbers(designs, name):
    """The rows of J^-1 for a few columns, each block coupled as for all the columns, are those of the solve
    of all of them, bit for bit (worst_play evaluates the parts it needs so)."""
    jacobian, system, compiled, angles, vertices, parts = _inputs(designs[name], 49)
    group = [int(b) for b in system.free_bodies if b in parts]
    position = {int(b): k for k, b in enumerate(system.free_bodies)}
    columns = np.array([3 * position[b] + axis for b in group for axis in range(3)])
    whole, places = jacobian.inverse_rows_unordered(columns)
    for chosen in (group[:1], group[-1:], group[::3]):
        wanted = np.array([3 * position[b] + axis for b in chosen for axis in range(3)])
        alone, alone_places = jacobian.inverse_rows_unordered(wanted, like=columns)
        q = [group.index(b) for b in chosen]
        whole_columns = np.concatenate([places[3 * k:3 * k + 3] for k in q])
        assert np.array_equal(alone[:, :, alone_places], whole[:, :, whole_columns])


def test_the_entries_of_a_block_come_in_rounds_of_distinct_columns():
    from chacra.analysis.triangular import _rounds

    entries, targets = np.array([10, 11, 12, 13, 14]), np.array([2, 0, 2, 2, 0])
    rounds = _rounds(entries, targets)
    assert [(list(e), list(t)) for e, t in rounds] == [([10, 11], [2, 0]), ([12, 14], [2, 0]), ([13], [2])]
    assert _rounds(np.array([], dtype=int), np.array([], dtype=int)) == ()


@pytest.mark.parametrize("name", ["chain-12", "dragon-neck", "ballerina"])
def test_the_entries_subtracted_in_rounds_give_the_numbers_of_one_entry_at_a_time(designs, name, monkeypatch):
    """A block's entries subtracted a round at a time give the rows of J^-1 bit for bit as one entry at a time
    (each over its own row's width), in their order."""
    import dataclasses
    import sys

    monkeypatch.setattr(sys.modules["chacra.analysis.triangular"], "_FEW_COLUMNS", 0)  # entry by entry always
    jacobian, system = _inputs(designs[name], 12)[:2]
    columns = np.arange(system.n_variables)
    rounds, _ = jacobian.inverse_rows_unordered(columns)
    one_by_one = [dataclasses.replace(block, column_rounds=tuple(
        (block.column_entries[e:e + 1], np.argmax(block.column_scatter, axis=0)[e:e + 1])
        for e in range(len(block.column_entries)))) for block in jacobian.blocks]
    alone = BatchedJacobian(jacobian.rows, jacobian.columns, jacobian.values, jacobian.shape, one_by_one)
    expected, _ = alone.factorize().inverse_rows_unordered(columns)  # as _inputs factorizes
    assert np.array_equal(rounds, expected)
