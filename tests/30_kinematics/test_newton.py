"""Tests of chacra.kinematics.newton: sparse Newton with continuation, the reference solver."""

import math

import numpy as np
import pytest
import scipy.sparse as sparse

from chacra.examples import four_bar, gear_pair, jansen_leg
from chacra.kinematics import ConstraintSystem, Kinematics, compile_mechanism, motor_angles
from chacra.kinematics.newton import is_singular, smallest_singular_value, solve_configuration, trace_newton
from chacra.tolerances import NEWTON_RESIDUAL

FULL_TURN = np.radians(motor_angles(360, full_turn=True))


def joint_world(kinematics, trace, joint_id, side="a"):
    compiled = kinematics.compiled
    j = compiled.joint_ids.index(joint_id)
    body = compiled.joint_body_a[j] if side == "a" else compiled.joint_body_b[j]
    local = compiled.joint_point_a[j] if side == "a" else compiled.joint_point_b[j]
    angles = trace.angles[:, body]
    c, s = np.cos(angles), np.sin(angles)
    return np.column_stack([c * local[0] - s * local[1], s * local[0] + c * local[1]]) + trace.positions[:, body]


def pose_a(system):
    return system.state_from_poses(system.compiled.angle_a, system.compiled.position_a)


# ------------------------------------------------------------ one configuration


def test_solve_configuration_from_a_perturbed_guess():
    system = ConstraintSystem(compile_mechanism(four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0)))
    start = pose_a(system)
    rng = np.random.default_rng(1)
    guess = start + rng.normal(scale=0.01, size=start.shape)
    state, converged = solve_configuration(system, guess, 0.0)
    assert converged
    assert np.max(np.abs(system.residual(state, 0.0))) < NEWTON_RESIDUAL
    assert np.allclose(state, start, atol=1e-8)


def test_solve_configuration_at_pose_a_returns_at_once():
    system = ConstraintSystem(compile_mechanism(jansen_leg()))
    start = pose_a(system)
    state, converged = solve_configuration(system, start, 0.0)
    assert converged and np.array_equal(state, start)


def test_solve_configuration_fails_where_there_is_no_configuration():
    system = ConstraintSystem(compile_mechanism(four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0)))
    _, converged = solve_configuration(system, pose_a(system), math.radians(90.0))  # crank at 150: out of reach
    assert not converged


def test_smallest_singular_value_dense_and_sparse():
    matrix = sparse.csc_matrix(np.diag([3.0, 0.5, 2.0]))
    assert smallest_singular_value(matrix) == pytest.approx(0.5)
    assert smallest_singular_value(sparse.csc_matrix(np.ones((2, 3)))) == 0.0  # wide: rank-deficient
    large = sparse.diags(np.concatenate([[0.25], np.linspace(2.0, 5.0, 1599)])).tocsc()
    assert smallest_singular_value(large) == pytest.approx(0.25, rel=1e-6)
    singular = sparse.diags(np.concatenate([[0.0], np.ones(1599)])).tocsc()
    assert smallest_singular_value(singular) == 0.0


def test_is_singular():
    system = ConstraintSystem(compile_mechanism(four_bar(20.0, 50.0, 40.0, 50.0)))
    assert not is_singular(system, pose_a(system))


# ------------------------------------------------------------ continuation: four-bars


CRANK_ROCKERS = [(20.0, 50.0, 40.0, 50.0, 30.0, 1.0), (15.0, 60.0, 45.0, 55.0, -70.0, -1.0),
                 (25.0, 70.0, 60.0, 65.0, 200.0, -1.0)]


@pytest.mark.parametrize("crank, coupler, rocker, frame, start, branch", CRANK_ROCKERS)
def test_newton_freudenstein_and_full_turn(crank, coupler, rocker, frame, start, branch):
    kinematics = Kinematics(four_bar(crank, coupler, rocker, frame, input_deg=start, branch=branch))
    trace = kinematics.trace(FULL_TURN, "newton")
    assert trace.solver == "newton" and trace.findings == () and len(trace.motor_rad) == 361
    tip = joint_world(kinematics, trace, "crank-coupler", "a")
    elbow = joint_world(kinematics, trace, "coupler-rocker", "b")
    phi = np.arctan2(tip[:, 1], tip[:, 0])
    psi = np.arctan2(elbow[:, 1], elbow[:, 0] - frame)
    a, b, c, d = crank, coupler, rocker, frame
    k1, k2, k3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2 * a * c)
    assert np.max(np.abs(k1 * np.cos(psi) - k2 * np.cos(phi) + k3 - np.cos(phi - psi))) < 1e-9
    # the same assembly branch all the way: the elbow stays on its side of the line tip -> rocker pivot
    span = np.array([frame, 0.0]) - tip
    side = np.sign(span[:, 0] * (elbow - tip)[:, 1] - span[:, 1] * (elbow - tip)[:, 0])
    assert np.all(side == side[0])
    assert np.allclose(trace.positions[-1], trace.positions[0], atol=1e-9)


def double_rocker_lock(crank, coupler, rocker, frame, start_deg):
    candidates = []
    for reach in (coupler + rocker, abs(coupler - rocker)):
        cosine = (crank ** 2 + frame ** 2 - reach ** 2) / (2 * crank * frame)
        if abs(cosine) <= 1:
            angle = math.degrees(math.acos(cosine))
            candidates += [(theta - start_deg) % 360.0 for theta in (angle, -angle)]
    return min(candidates)


@pytest.mark.parametrize("crank, coupler, rocker, frame, start",
                         [(40.0, 30.0, 45.0, 50.0, 60.0), (40.0, 30.0, 45.0, 50.0, -60.0), (30.0, 20.0, 40.0, 45.0, 90.0)])
def test_newton_lock_at_the_closed_form_angle(crank, coupler, rocker, frame, start):
    kinematics = Kinematics(four_bar(crank, coupler, rocker, frame, input_deg=start))
    trace = kinematics.trace(FULL_TURN, "newton")
    lock = trace.locked
    assert lock is not None
    assert lock.motor_deg == pytest.approx(double_rocker_lock(crank, coupler, rocker, frame, start), abs=1e-4)
    assert [f.kind for f in trace.findings] == ["lock"]
    assert math.degrees(trace.motor_rad[-1]) <= lock.motor_deg
    # every step solved before the lock is a true configuration
    system = kinematics.system
    for angles, positions, motor in zip(trace.angles, trace.positions, trace.motor_rad):
        assert np.max(np.abs(system.residual(system.state_from_poses(angles, positions), motor))) < 1e-9


def test_newton_lock_at_the_first_step():
    system = ConstraintSystem(compile_mechanism(four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0)))
    trace = trace_newton(system, pose_a(system), np.radians([90.0, 91.0]))
    assert len(trace.motor_rad) == 0 and trace.locked is not None
    assert trace.locked.motor_deg == pytest.approx(90.0)


def test_both_solvers_report_the_same_lock():
    kinematics = Kinematics(four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0))
    closed = kinematics.trace(FULL_TURN, "closed-form")
    newton = kinematics.trace(FULL_TURN, "newton")
    assert closed.locked.motor_deg == pytest.approx(newton.locked.motor_deg, abs=1e-5)
    assert len(closed.motor_rad) == len(newton.motor_rad)
    assert np.max(np.abs(closed.positions - newton.positions)) < 1e-8
    assert np.max(np.abs(closed.angles - newton.angles)) < 1e-9


@pytest.mark.parametrize("start", [0.5, 10.0, 37.3])
def test_newton_reports_a_change_point_as_singular(start):
    """crank 20 + frame 50 = coupler 40 + rocker 30: every link lines up at crank angle 180 degrees."""
    kinematics = Kinematics(four_bar(20.0, 40.0, 30.0, 50.0, input_deg=start))
    trace = kinematics.trace(FULL_TURN, "newton")
    assert trace.locked is None
    singular = [f for f in trace.findings if f.kind == "singular"]
    assert len(singular) == 1
    # reported at the first step after the collinear configuration
    assert 0.0 <= singular[0].motor_deg - (180.0 - start) <= 1.0 + 1e-9


# ------------------------------------------------------------ continuation: other mechanisms


def test_newton_jansen_and_gears_turn_fully():
    for mechanism in (jansen_leg(), gear_pair(-0.5), gear_pair(1.5)):
        trace = Kinematics(mechanism).trace(FULL_TURN, "newton")
        assert trace.findings == () and len(trace.motor_rad) == 361


def test_newton_halves_big_steps_and_keeps_the_branch():
    kinematics = Kinematics(four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0))
    coarse = np.radians(motor_angles(8, full_turn=True))
    newton = kinematics.trace(coarse, "newton")
    closed = kinematics.trace(coarse, "closed-form")
    assert newton.findings == ()
    assert np.max(np.abs(newton.angles - closed.angles)) < 1e-9


def test_newton_coarse_steps_stay_on_the_branch_or_report_a_jump():
    kinematics = Kinematics(gear_pair(-2.0))
    coarse = np.radians(motor_angles(4, full_turn=True))
    newton = kinematics.trace(coarse, "newton")
    closed = kinematics.trace(coarse, "closed-form")
    assert closed.findings == ()
    same_branch = np.max(np.abs(newton.angles - closed.angles)) < 1e-9
    assert same_branch or any(f.kind == "branch" for f in newton.findings)
    assert not any(f.kind == "singular" for f in newton.findings)


def test_newton_jansen_coarse_steps():
    kinematics = Kinematics(jansen_leg())
    coarse = np.radians(motor_angles(3, full_turn=True))
    newton = kinematics.trace(coarse, "newton")
    closed = kinematics.trace(coarse, "closed-form")
    # the angles too: bars framed at a pin keep their origin on the other branch, only their angle tells
    same_branch = (np.max(np.abs(newton.positions - closed.positions)) < 1e-8
                   and np.max(np.abs(newton.angles - closed.angles)) < 1e-9)
    assert same_branch or any(f.kind == "branch" for f in newton.findings)


MECHANISMS = {"jansen-leg": jansen_leg, "gear-pair-2": lambda: gear_pair(-2.0), "gear-pair-1.5": lambda: gear_pair(1.5),
              "crank-rocker": lambda: four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0),
              "crank-rocker-below": lambda: four_bar(15.0, 60.0, 45.0, 55.0, input_deg=-70.0, branch=-1.0)}


@pytest.mark.parametrize("name", list(MECHANISMS))
@pytest.mark.parametrize("steps", [2, 3, 4, 5, 8])
def test_newton_keeps_the_branch_however_coarse_the_steps(name, steps):
    """Steps whose prediction is poor are halved until Newton's correction is small: the branch of pose A."""
    kinematics = Kinematics(MECHANISMS[name]())
    coarse = np.radians(motor_angles(steps, full_turn=True))
    newton = kinematics.trace(coarse, "newton")
    closed = kinematics.trace(coarse, "closed-form")
    assert newton.findings == () and closed.findings == ()
    assert np.max(np.abs(newton.angles - closed.angles)) < 1e-9
    assert np.max(np.abs(newton.positions - closed.positions)) < 1e-8


def test_a_step_that_cannot_be_halved_enough_is_a_branch_jump(monkeypatch):
    """With no halving allowed, Jansen's leg in thirds of a turn lands on other branches: each is reported."""
    import chacra.kinematics.newton as newton_module

    monkeypatch.setattr(newton_module, "NEWTON_MAX_HALVINGS", 0)
    kinematics = Kinematics(jansen_leg())
    coarse = np.radians(motor_angles(3, full_turn=True))
    newton = kinematics.trace(coarse, "newton")
    closed = kinematics.trace(coarse, "closed-form")
    branches = [f.motor_deg for f in newton.findings if f.kind == "branch"]
    assert branches and branches[0] == pytest.approx(120.0)
    assert set(np.round(branches, 6)) <= {120.0, 240.0, 360.0}  # reported at the motor step where it happens
    assert np.max(np.abs(newton.angles - closed.angles)) > 1.0  # it did leave the branch
    assert "jumps to another assembly branch at motor angle 120.00 degrees" in newton.findings[0].describe()


def test_smallest_singular_value_of_a_tall_matrix():
    """More equations than unknowns (a redundant constraint): the normal matrix is factored instead."""
    rng = np.random.default_rng(3)
    dense = rng.standard_normal((260, 250)) + 5 * np.eye(260, 250)
    expected = np.linalg.svd(dense, compute_uv=False)[-1]
    assert smallest_singular_value(sparse.csc_matrix(dense)) == pytest.approx(expected, rel=1e-6)
    assert smallest_singular_value(sparse.csc_matrix(np.ones((130, 200)))) == 0.0


def test_smallest_singular_value_sparse_agrees_with_dense():
    kinematics = Kinematics(jansen_leg())
    system = kinematics.system
    jacobian = system.jacobian(pose_a(system))
    exact = np.linalg.svd(jacobian.toarray(), compute_uv=False)[-1]
    import chacra.kinematics.newton as newton_module

    limit = newton_module._DENSE_SVD_COLUMNS
    try:
        newton_module._DENSE_SVD_COLUMNS = 0
        assert smallest_singular_value(jacobian) == pytest.approx(exact, rel=1e-6)
    finally:
        newton_module._DENSE_SVD_COLUMNS = limit
