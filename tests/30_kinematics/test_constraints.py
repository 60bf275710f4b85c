"""Tests of chacra.kinematics.constraints: residuals and the analytic sparse Jacobian."""

import numpy as np
import pytest
import scipy.sparse as sparse

from chacra.examples import four_bar, gear_pair, jansen_leg
from chacra.formats import load_mechanism
from chacra.kinematics import ConstraintSystem, compile_mechanism


def examples(shared_examples):
    return {
        "four-bar": four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0),
        "jansen-leg": jansen_leg(),
        "gear-pair": gear_pair(-0.5),
        "gear-pair-1.5": gear_pair(1.5),
        "two-links": load_mechanism(shared_examples / "two-links.mechanism.json"),
    }


NAMES = ["four-bar", "jansen-leg", "gear-pair", "gear-pair-1.5", "two-links"]


@pytest.fixture(scope="module")
def mechanisms(shared_examples):
    return examples(shared_examples)


def pose_a_state(system):
    compiled = system.compiled
    return system.state_from_poses(compiled.angle_a, compiled.position_a)


def central_differences(system, state, motor, step=1e-6):
    columns = []
    for k in range(len(state)):
        delta = np.zeros_like(state)
        delta[k] = step
        columns.append((system.residual(state + delta, motor) - system.residual(state - delta, motor)) / (2 * step))
    return np.column_stack(columns)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("include_motor", [True, False])
def test_residual_is_zero_at_pose_a(mechanisms, name, include_motor):
    system = ConstraintSystem(compile_mechanism(mechanisms[name]), include_motor=include_motor)
    residual = system.residual(pose_a_state(system), 0.0)
    assert residual.shape == (system.n_equations,)
    assert np.max(np.abs(residual)) < 1e-9


@pytest.mark.parametrize("name", NAMES)
def test_sizes(mechanisms, name):
    mechanism = mechanisms[name]
    system = ConstraintSystem(compile_mechanism(mechanism))
    assert system.n_variables == 3 * (len(mechanism.bodies) - 1)
    assert system.n_equations == 2 * len(mechanism.joints) + len(mechanism.gears) + 1
    assert ConstraintSystem(compile_mechanism(mechanism), include_motor=False).n_equations == system.n_equations - 1


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("include_motor", [True, False])
def test_jacobian_equals_central_differences(mechanisms, name, include_motor):
    system = ConstraintSystem(compile_mechanism(mechanisms[name]), include_motor=include_motor)
    rng = np.random.default_rng(sum(map(ord, name)))
    base = pose_a_state(system)
    for _ in range(4):
        state = base + rng.normal(scale=[1.0, 20.0, 20.0] * (len(base) // 3))
        motor = float(rng.uniform(-np.pi, np.pi))
        analytic = system.jacobian(state)
        assert sparse.issparse(analytic)
        assert analytic.shape == (system.n_equations, system.n_variables)
        assert np.max(np.abs(analytic.toarray() - central_differences(system, state, motor))) < 1e-6


@pytest.mark.parametrize("name", NAMES)
def test_jacobian_is_sparse(mechanisms, name):
    system = ConstraintSystem(compile_mechanism(mechanisms[name]))
    jacobian = system.jacobian(pose_a_state(system))
    # each pin row touches at most two bodies (6 columns), a gear row four angles, the motor row two
    assert jacobian.nnz <= 6 * 2 * system.pin_count + 4 * system.gear_count + 2


@pytest.mark.parametrize("name", NAMES)
def test_state_round_trip(mechanisms, name):
    system = ConstraintSystem(compile_mechanism(mechanisms[name]))
    compiled = system.compiled
    angles, positions = system.poses_from_state(pose_a_state(system))
    assert np.allclose(angles, compiled.angle_a)
    assert np.allclose(positions, compiled.position_a)
    state = np.arange(system.n_variables, dtype=float)
    assert np.array_equal(system.state_from_poses(*system.poses_from_state(state)), state)
    # the ground never moves
    angles, positions = system.poses_from_state(state)
    assert angles[compiled.ground] == compiled.angle_a[compiled.ground]
    assert np.array_equal(positions[compiled.ground], compiled.position_a[compiled.ground])


def test_motor_row_measures_the_motor_angle():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0)
    system = ConstraintSystem(compile_mechanism(mechanism))
    state = pose_a_state(system)
    assert system.residual(state, 0.25)[-1] == pytest.approx(-0.25)
    crank = system.compiled.body_ids.index("crank")
    turned = state.copy()
    turned[3 * (crank - 1)] += 0.25  # the ground is body 0, so the crank's angle is column 3 (crank - 1)
    assert system.residual(turned, 0.25)[-1] == pytest.approx(0.0)


def test_gear_row_measures_the_ratio():
    mechanism = gear_pair(-2.0)
    system = ConstraintSystem(compile_mechanism(mechanism))
    compiled = system.compiled
    angles, positions = compiled.angle_a.copy(), compiled.position_a.copy()
    angles[compiled.body_ids.index("driver")] += 0.1
    angles[compiled.body_ids.index("driven")] += -0.2
    residual = system.residual(system.state_from_poses(angles, positions), 0.1)
    assert residual[2 * system.pin_count] == pytest.approx(0.0, abs=1e-15)
    assert residual[-1] == pytest.approx(0.0, abs=1e-15)
