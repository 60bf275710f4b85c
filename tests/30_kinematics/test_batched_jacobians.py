"""Known answers for the Jacobians and smallest singular values at many states at once: the per-state ones."""

import math

import numpy as np
import pytest

import chacra
from chacra.examples import chain_character, example, four_bar, gear_pair, jansen_leg
from chacra.kinematics import Kinematics, motor_angles
from chacra.kinematics.newton import (
    _bracketed_candidates,
    least_singular_value,
    smallest_singular_value,
    smallest_singular_values,
)


def _states(mechanism, steps=12):
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.radians(motor_angles(steps)))
    system = kinematics.system
    return system, np.array([system.state_from_poses(a, p) for a, p in zip(trace.angles, trace.positions)])


MECHANISMS = {
    "four-bar": lambda: four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0),
    "jansen-leg": jansen_leg,
    "gear-pair": lambda: gear_pair(-0.5),  # gear rows: constant entries on the angle columns
}


@pytest.fixture(scope="module")
def chain():
    """A designed chain of 12 parts: more than 120 columns, the inverse iteration's side."""
    return chacra.design(chain_character(12, link_length=80.0, link_width=30.0, turn_deg=20.0), fabricate=False)


@pytest.mark.parametrize("name", MECHANISMS)
def test_the_batched_jacobians_are_entry_for_entry_the_single_ones(name):
    system, states = _states(MECHANISMS[name]())
    dense = system.dense_jacobians(states)
    matrices = system.sparse_jacobians(states)
    assert dense.shape == (len(states), system.n_equations, system.n_variables)
    for state, together, alone in zip(states, dense, matrices):
        single = system.jacobian(state)
        # bit for bit (a -0.0 is not a 0.0 to LAPACK): compared as integers
        assert np.array_equal(single.toarray().view(np.int64), together.view(np.int64))
        assert np.array_equal(single.indptr, alone.indptr) and np.array_equal(single.indices, alone.indices)
        assert np.array_equal(single.data.view(np.int64), alone.data.view(np.int64))


@pytest.mark.parametrize("name", MECHANISMS)
def test_the_batched_smallest_singular_values_are_the_single_ones(name):
    system, states = _states(MECHANISMS[name]())
    expected = [smallest_singular_value(system.jacobian(state)) for state in states]
    assert smallest_singular_values(system, states).tolist() == expected  # the same LAPACK call on each matrix


def test_the_batched_smallest_singular_values_of_a_long_chain_are_the_single_ones(chain):
    system, states = _states(chain, steps=6)
    assert system.n_variables > 120  # inverse iteration, not a dense SVD
    expected = [smallest_singular_value(system.jacobian(state)) for state in states]
    assert smallest_singular_values(system, states).tolist() == expected


def test_no_states_give_no_values():
    system, states = _states(MECHANISMS["four-bar"]())
    assert smallest_singular_values(system, states[:0]).shape == (0,)


@pytest.fixture(scope="module")
def ballerina():
    """105 columns: the smallest singular value is bracketed before the SVDs."""
    return chacra.design(example("ballerina"), fabricate=False)


def test_the_least_singular_value_is_the_smallest_of_the_single_ones_and_the_first_state_with_it(ballerina):
    system, states = _states(ballerina, steps=36)
    assert system.n_variables >= 80
    expected = [smallest_singular_value(system.jacobian(state)) for state in states]
    assert least_singular_value(system, states) == (min(expected), int(np.argmin(expected)))
    twice = np.concatenate([states, states])  # equal values: the first state is named
    assert least_singular_value(system, twice) == (min(expected), int(np.argmin(expected)))


@pytest.mark.parametrize("name", MECHANISMS)
def test_the_least_singular_value_of_a_small_system_is_that_of_every_state(name):
    system, states = _states(MECHANISMS[name]())
    expected = [smallest_singular_value(system.jacobian(state)) for state in states]
    assert least_singular_value(system, states) == (min(expected), int(np.argmin(expected)))
    assert least_singular_value(system, states[:0]) == (math.inf, -1)


def test_the_brackets_keep_every_matrix_that_may_have_the_smallest_singular_value():
    generator = np.random.default_rng(3)
    for _ in range(20):
        matrices = generator.standard_normal((12, 90, 90)) + 20 * np.eye(90)
        matrices[7] = matrices[2]  # a tie: both kept
        smallest = np.linalg.svd(matrices, compute_uv=False)[:, -1]
        kept = _bracketed_candidates(matrices)
        assert set(np.flatnonzero(smallest == smallest.min())) <= set(kept.tolist())
        assert 2 in kept and 7 in kept or smallest.argmin() not in (2, 7)


def test_an_ill_conditioned_batch_keeps_every_matrix():
    matrices = np.stack([np.eye(90)] * 4)
    matrices[1, 0, 0] = 1e-12  # condition 1e12: the inverse is not trusted
    assert _bracketed_candidates(matrices).tolist() == [0, 1, 2, 3]
    matrices[1, 0, 0] = 0.0  # exactly singular
    assert _bracketed_candidates(matrices).tolist() == [0, 1, 2, 3]
