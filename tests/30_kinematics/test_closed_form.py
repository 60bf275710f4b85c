"""Tests of chacra.kinematics.closed_form: the vectorized solver, against closed-form answers and Newton."""

import math

import numpy as np
import pytest

from chacra.examples import JANSEN_LENGTHS, four_bar, gear_pair, jansen_leg
from chacra.formats import load_mechanism
from chacra.kinematics import Kinematics, motor_angles

FULL_TURN = np.radians(motor_angles(360, full_turn=True))  # 361 steps, 0 to 360 degrees


def world_points(kinematics, trace):
    """World positions of both points of every joint, shape (S, 2J, 2), mm."""
    compiled = kinematics.compiled
    bodies = np.concatenate([compiled.joint_body_a, compiled.joint_body_b])
    local = np.concatenate([compiled.joint_point_a, compiled.joint_point_b])
    angles = trace.angles[:, bodies]
    c, s = np.cos(angles), np.sin(angles)
    x = c * local[:, 0] - s * local[:, 1] + trace.positions[:, bodies, 0]
    y = s * local[:, 0] + c * local[:, 1] + trace.positions[:, bodies, 1]
    return np.stack([x, y], axis=-1)


def joint_world(kinematics, trace, joint_id, side="a"):
    compiled = kinematics.compiled
    j = compiled.joint_ids.index(joint_id)
    body = compiled.joint_body_a[j] if side == "a" else compiled.joint_body_b[j]
    local = compiled.joint_point_a[j] if side == "a" else compiled.joint_point_b[j]
    angles = trace.angles[:, body]
    c, s = np.cos(angles), np.sin(angles)
    return np.column_stack([c * local[0] - s * local[1], s * local[0] + c * local[1]]) + trace.positions[:, body]


def examples(shared_examples):
    return {
        "crank-rocker": four_bar(20.0, 50.0, 40.0, 50.0, input_deg=30.0),
        "crank-rocker-below": four_bar(15.0, 60.0, 45.0, 55.0, input_deg=-70.0, branch=-1.0),
        "jansen-leg": jansen_leg(),
        "gear-pair": gear_pair(-0.5),
        "gear-pair-2": gear_pair(-2.0),
        "gear-pair-1.5": gear_pair(1.5),
        "two-links": load_mechanism(shared_examples / "two-links.mechanism.json"),
    }


EXAMPLES = ["crank-rocker", "crank-rocker-below", "jansen-leg", "gear-pair", "gear-pair-2", "gear-pair-1.5",
            "two-links"]


@pytest.fixture(scope="module")
def mechanisms(shared_examples):
    return examples(shared_examples)


@pytest.fixture(scope="module")
def traces(mechanisms):
    """Closed-form and Newton traces of every example over 361 steps, computed once."""
    result = {}
    for name, mechanism in mechanisms.items():
        kinematics = Kinematics(mechanism)
        result[name] = (kinematics, kinematics.trace(FULL_TURN, "closed-form"), kinematics.trace(FULL_TURN, "newton"))
    return result


# ------------------------------------------------------------ agreement with Newton


@pytest.mark.parametrize("name", EXAMPLES)
def test_closed_form_agrees_with_newton(traces, name):
    kinematics, closed, newton = traces[name]
    assert kinematics.plan.complete
    assert closed.solver == "closed-form" and newton.solver == "newton"
    assert closed.findings == () and newton.findings == ()
    assert len(closed.motor_rad) == len(newton.motor_rad) == 361
    assert np.max(np.abs(world_points(kinematics, closed) - world_points(kinematics, newton))) < 1e-8
    assert np.max(np.abs(closed.positions - newton.positions)) < 1e-8
    assert np.max(np.abs(closed.angles - newton.angles)) < 1e-9


@pytest.mark.parametrize("name", EXAMPLES)
def test_closed_form_meets_every_constraint(traces, name):
    kinematics, closed, _ = traces[name]
    system = kinematics.system
    for step in range(0, 361, 10):
        state = system.state_from_poses(closed.angles[step], closed.positions[step])
        assert np.max(np.abs(system.residual(state, closed.motor_rad[step]))) < 1e-9


@pytest.mark.parametrize("name", EXAMPLES)
def test_first_step_is_pose_a(traces, name):
    kinematics, closed, _ = traces[name]
    assert np.allclose(closed.angles[0], kinematics.compiled.angle_a, atol=1e-12)
    assert np.allclose(closed.positions[0], kinematics.compiled.position_a, atol=1e-9)


def test_angles_are_continuous(traces):
    _, closed, _ = traces["crank-rocker"]
    assert np.max(np.abs(np.diff(closed.angles, axis=0))) < math.radians(5.0)
    crank = 1
    assert closed.angles[-1, crank] - closed.angles[0, crank] == pytest.approx(2 * math.pi)


# ------------------------------------------------------------ four-bar: Freudenstein, Grashof, lock


CRANK_ROCKERS = [(20.0, 50.0, 40.0, 50.0, 30.0, 1.0), (20.0, 50.0, 40.0, 50.0, 30.0, -1.0),
                 (15.0, 60.0, 45.0, 55.0, -70.0, 1.0), (25.0, 70.0, 60.0, 65.0, 200.0, -1.0)]


def freudenstein_error(crank, coupler, rocker, frame, phi, psi):
    """Residual of Freudenstein's equation K1 cos(psi) - K2 cos(phi) + K3 = cos(phi - psi).

    phi is the crank angle at the pivot (0, 0), psi the rocker angle at (frame, 0), both from the x axis;
    K1 = d/a, K2 = d/c, K3 = (a^2 - b^2 + c^2 + d^2) / (2ac) with a crank, b coupler, c rocker, d frame.
    """
    a, b, c, d = crank, coupler, rocker, frame
    k1, k2, k3 = d / a, d / c, (a * a - b * b + c * c + d * d) / (2 * a * c)
    return k1 * np.cos(psi) - k2 * np.cos(phi) + k3 - np.cos(phi - psi)


@pytest.mark.parametrize("crank, coupler, rocker, frame, start, branch", CRANK_ROCKERS)
def test_freudenstein_along_a_crank_rocker(crank, coupler, rocker, frame, start, branch):
    kinematics = Kinematics(four_bar(crank, coupler, rocker, frame, input_deg=start, branch=branch))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    assert trace.findings == ()  # a Grashof crank-rocker turns fully
    tip = joint_world(kinematics, trace, "crank-coupler", "a")
    elbow = joint_world(kinematics, trace, "coupler-rocker", "b")
    phi = np.arctan2(tip[:, 1], tip[:, 0])
    psi = np.arctan2(elbow[:, 1], elbow[:, 0] - frame)
    assert np.max(np.abs(freudenstein_error(crank, coupler, rocker, frame, phi, psi))) < 1e-9
    assert np.allclose(np.unwrap(phi) - phi[0], FULL_TURN, atol=1e-12)
    assert (phi[0] - math.radians(start) + math.pi) % (2 * math.pi) - math.pi == pytest.approx(0.0, abs=1e-12)
    # the rocker rocks: it turns less than half a turn and comes back
    rocker_angle = trace.angles[:, kinematics.compiled.body_ids.index("rocker")]
    assert np.ptp(rocker_angle) < math.pi and rocker_angle[-1] == pytest.approx(rocker_angle[0], abs=1e-12)


def lock_motor_deg(crank, coupler, rocker, frame, start_deg):
    """First motor angle (degrees from pose A, turning positively) where the crank tip's distance to the rocker
    pivot reaches coupler + rocker or |coupler - rocker|."""
    candidates = []
    for reach in (coupler + rocker, abs(coupler - rocker)):
        cosine = (crank ** 2 + frame ** 2 - reach ** 2) / (2 * crank * frame)
        if abs(cosine) <= 1:
            angle = math.degrees(math.acos(cosine))
            candidates += [(theta - start_deg) % 360.0 for theta in (angle, -angle)]
    return min(candidates)


DOUBLE_ROCKERS = [(40.0, 30.0, 45.0, 50.0, 60.0), (40.0, 30.0, 45.0, 50.0, -60.0), (30.0, 20.0, 40.0, 45.0, 90.0)]


@pytest.mark.parametrize("crank, coupler, rocker, frame, start", DOUBLE_ROCKERS)
def test_double_rocker_locks_at_the_closed_form_angle(crank, coupler, rocker, frame, start):
    kinematics = Kinematics(four_bar(crank, coupler, rocker, frame, input_deg=start))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    lock = trace.locked
    assert lock is not None and lock.kind == "lock"
    expected = lock_motor_deg(crank, coupler, rocker, frame, start)
    assert lock.motor_deg == pytest.approx(expected, abs=1e-4)
    assert set(lock.bodies) == {"coupler", "rocker"}
    # the trace ends at the last step before the lock
    assert math.degrees(trace.motor_rad[-1]) <= lock.motor_deg < math.degrees(trace.motor_rad[-1]) + 1.0
    assert trace.angles.shape[0] == len(trace.motor_rad) and not np.isnan(trace.angles).any()


def test_transmission_margin_of_a_crank_rocker():
    kinematics = Kinematics(four_bar(20.0, 50.0, 40.0, 50.0, input_deg=0.0))
    (margin,) = kinematics.trace(FULL_TURN, "closed-form").margins
    # crank tip nearest the rocker pivot (30 mm): cos(gamma) = (50^2 + 40^2 - 30^2) / (2 * 50 * 40) = 0.8
    assert margin.smallest_angle_deg == pytest.approx(math.degrees(math.acos(0.8)), abs=1e-9)
    assert margin.motor_deg == pytest.approx(0.0) or margin.motor_deg == pytest.approx(360.0)
    assert set(margin.bodies) == {"coupler", "rocker"} and margin.joint == "coupler-rocker"


# ------------------------------------------------------------ singular configurations


def change_point(start):
    """crank + frame = coupler + rocker: all four links line up when the crank points away from the rocker."""
    return four_bar(20.0, 40.0, 30.0, 50.0, input_deg=start)


def test_change_point_sampled_exactly_is_singular():
    kinematics = Kinematics(change_point(10.0))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    singular = [f for f in trace.findings if f.kind == "singular"]
    assert len(singular) == 1 and trace.locked is None
    assert singular[0].motor_deg == pytest.approx(170.0)
    assert singular[0].value < 1e-3
    assert set(singular[0].bodies) == {"coupler", "rocker"}


def test_change_point_on_a_step_gives_finite_poses_and_singular():
    kinematics = Kinematics(change_point(0.0))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    assert not np.isnan(trace.angles).any()
    singular = [f for f in trace.findings if f.kind == "singular"]
    assert singular and singular[0].motor_deg == pytest.approx(180.0, abs=1.0)


def test_change_point_on_a_step_is_collinear_there():
    """At the exact collinear step the rounding-negative height is clamped: the dyad is placed collinear."""
    kinematics = Kinematics(change_point(0.0))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    (singular,) = [f for f in trace.findings if f.kind == "singular"]
    assert singular.motor_deg == pytest.approx(180.0, abs=1e-9) and singular.value < 1e-6
    tip = joint_world(kinematics, trace, "crank-coupler", "a")[180]
    elbow = joint_world(kinematics, trace, "coupler-rocker", "b")[180]
    assert np.allclose(tip, [-20.0, 0.0], atol=1e-9) and np.allclose(elbow, [20.0, 0.0], atol=1e-4)


@pytest.mark.parametrize("start", [0.5, 37.3])
def test_change_point_between_steps_is_singular(start):
    kinematics = Kinematics(change_point(start))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    singular = [f for f in trace.findings if f.kind == "singular"]
    assert singular and singular[0].motor_deg == pytest.approx(180.0 - start, abs=1.0)


@pytest.mark.parametrize("start, steps", [(0.5, 360), (37.3, 360), (3.0, 36), (11.0, 12), (0.01, 360)])
def test_change_point_between_steps_is_located(start, steps):
    """The refinement finds the collinear configuration itself, to a small fraction of a step."""
    kinematics = Kinematics(change_point(start))
    trace = kinematics.trace(np.radians(motor_angles(steps, full_turn=True)), "closed-form")
    (singular,) = trace.findings
    assert singular.kind == "singular" and trace.locked is None
    assert singular.motor_deg == pytest.approx(180.0 - start, abs=1e-2 * 360.0 / steps)
    assert singular.value < 1e-3 and set(singular.bodies) == {"coupler", "rocker"}
    # the margin reports the refined minimum, not the smallest sampled step
    (margin,) = trace.margins
    assert margin.smallest_angle_deg < 0.06 and margin.motor_deg == pytest.approx(singular.motor_deg)


@pytest.mark.parametrize("name", EXAMPLES)
def test_no_singular_configuration_where_there_is_none(traces, name):
    """The check between steps does not invent findings: coarse steps of the valid examples find none."""
    kinematics, _, _ = traces[name]
    for steps in (4, 12, 36, 360):
        assert kinematics.trace(np.radians(motor_angles(steps, full_turn=True)), "closed-form").findings == ()


def test_a_near_change_point_is_not_singular():
    """crank + frame = coupler + rocker + 0.5 mm: the links come within a few degrees of collinear, no closer."""
    kinematics = Kinematics(four_bar(20.0, 40.0, 30.5, 50.0, input_deg=0.5))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    assert trace.findings == ()
    (margin,) = trace.margins
    # the transmission angle at the crank angle 180 degrees: cos = (40^2 + 30.5^2 - 70^2) / (2 * 40 * 30.5)
    expected = math.degrees(math.acos((40.0 ** 2 + 30.5 ** 2 - 70.0 ** 2) / (2 * 40.0 * 30.5)))
    assert margin.smallest_angle_deg == pytest.approx(180.0 - expected, abs=0.05)


# ------------------------------------------------------------ Jansen's leg


def jansen_points(crank_deg, branches=(-1.0, 1.0, -1.0, -1.0, -1.0)):
    """Every joint of the leg by circle intersections written out here (not chacra's), for one crank angle."""
    n = JANSEN_LENGTHS

    def meet(a, ra, b, rb, branch):
        span = b - a
        d2 = span @ span
        along = 0.5 + (ra * ra - rb * rb) / (2 * d2)
        height = math.sqrt(ra * ra / d2 - along * along) * branch
        return a + along * span + height * np.array([-span[1], span[0]])

    fixed = np.array([-n["a"], -n["l"]])
    tip = n["m"] * np.array([math.cos(math.radians(crank_deg)), math.sin(math.radians(crank_deg))])
    upper = meet(tip, n["j"], fixed, n["b"], branches[0])
    lower = meet(tip, n["k"], fixed, n["c"], branches[1])
    back = meet(upper, n["e"], fixed, n["d"], branches[2])
    knee = meet(back, n["f"], lower, n["g"], branches[3])
    foot = meet(knee, n["h"], lower, n["i"], branches[4])
    return {"tip": tip, "upper": upper, "lower": lower, "back": back, "knee": knee, "foot": foot}


def foot_path(kinematics, trace):
    mechanism = kinematics.mechanism
    foot = mechanism.body("foot")
    index = kinematics.compiled.body_ids.index("foot")
    local = foot.outline[2]  # the foot's outline is (lower joint, knee, foot)
    angles = trace.angles[:, index]
    c, s = np.cos(angles), np.sin(angles)
    return np.column_stack([c * local[0] - s * local[1], s * local[0] + c * local[1]]) + trace.positions[:, index]


def test_jansen_foot_path_is_closed_and_both_solvers_agree(traces):
    kinematics, closed, newton = traces["jansen-leg"]
    path, reference = foot_path(kinematics, closed), foot_path(kinematics, newton)
    assert np.max(np.abs(path - reference)) < 1e-8
    assert np.allclose(path[-1], path[0], atol=1e-9)  # closed curve
    steps = np.hypot(*np.diff(path, axis=0).T)
    assert steps.max() < 3.0  # continuous: no jump between one-degree steps
    low, high = path.min(axis=0), path.max(axis=0)
    low_ref, high_ref = reference.min(axis=0), reference.max(axis=0)
    assert np.allclose(low, low_ref, atol=1e-8) and np.allclose(high, high_ref, atol=1e-8)
    # the curve winds once around its centre
    centre = path.mean(axis=0)
    turn = np.unwrap(np.arctan2(path[:, 1] - centre[1], path[:, 0] - centre[0]))
    assert abs(turn[-1] - turn[0]) == pytest.approx(2 * math.pi, abs=1e-6)


def test_jansen_follows_its_own_circle_intersections(traces):
    kinematics, closed, _ = traces["jansen-leg"]
    path = foot_path(kinematics, closed)
    expected = np.array([jansen_points(turn)["foot"] for turn in np.degrees(closed.motor_rad)])
    assert np.max(np.abs(path - expected)) < 1e-8


def test_jansen_foot_path_has_the_published_proportions(traces):
    kinematics, closed, _ = traces["jansen-leg"]
    path = foot_path(kinematics, closed)
    width, height = np.ptp(path, axis=0)
    # Jansen's leg with the holy numbers: crank 15 at (0, 0), foot hanging about 70-92 mm below the axle;
    # the published leg at crank angle 90 degrees has its foot at (-7.69, -90.39)
    assert path[:, 1].max() < -60.0
    assert width == pytest.approx(67.9, abs=1.5) and height == pytest.approx(22.5, abs=1.5)
    quarter = Kinematics(jansen_leg(input_deg=90.0))
    start = foot_path(quarter, quarter.trace(np.zeros(1), "closed-form"))[0]
    assert np.allclose(start, [-7.69, -90.39], atol=0.05)


def test_published_jansen_leg_for_reference():
    """The branches of examples.jansen_leg give the published leg (GIBBON's Jansen demo lists these points at 90
    degrees); the opposite branches fold the leg up over the crank axle."""
    points = jansen_points(90.0, branches=(-1.0, 1.0, -1.0, -1.0, -1.0))
    assert np.allclose(points["foot"], [-7.69, -90.39], atol=0.01)
    assert np.allclose(points["knee"], [-57.45, -47.49], atol=0.01)
    path = np.array([jansen_points(t, (-1.0, 1.0, -1.0, -1.0, -1.0))["foot"] for t in range(360)])
    assert np.ptp(path, axis=0) == pytest.approx([67.9, 22.5], abs=0.1)


# ------------------------------------------------------------ gear pair


@pytest.mark.parametrize("name, ratio", [("gear-pair", -0.5), ("gear-pair-2", -2.0), ("gear-pair-1.5", 1.5)])
def test_driven_gear_turns_ratio_times_the_motor(traces, name, ratio):
    kinematics, closed, newton = traces[name]
    ids = kinematics.compiled.body_ids
    for trace in (closed, newton):
        driver = trace.angles[:, ids.index("driver")]
        driven = trace.angles[:, ids.index("driven")]
        assert np.allclose(driver - driver[0], trace.motor_rad, atol=1e-12)
        assert np.allclose(driven - driven[0], ratio * trace.motor_rad, atol=1e-9)
        # the driven axle stays put
        assert np.allclose(trace.positions[:, ids.index("driven")], [60.0, 0.0], atol=1e-9)


# ------------------------------------------------------------ a lock between two steps


def test_lock_narrower_than_a_step_is_reported():
    crank, coupler, rocker, frame, start = 20.0, 40.0, 29.9999, 50.0, 0.5
    kinematics = Kinematics(four_bar(crank, coupler, rocker, frame, input_deg=start))
    trace = kinematics.trace(FULL_TURN, "closed-form")
    assert trace.locked is not None
    assert trace.locked.motor_deg == pytest.approx(lock_motor_deg(crank, coupler, rocker, frame, start), abs=1e-4)


@pytest.mark.parametrize("steps", [360, 36, 7])
def test_lock_narrower_than_a_step_ends_the_trace(steps):
    crank, coupler, rocker, frame, start = 20.0, 40.0, 29.9999, 50.0, 0.5
    kinematics = Kinematics(four_bar(crank, coupler, rocker, frame, input_deg=start))
    trace = kinematics.trace(np.radians(motor_angles(steps, full_turn=True)), "closed-form")
    expected = lock_motor_deg(crank, coupler, rocker, frame, start)
    assert [f.kind for f in trace.findings] == ["lock"]
    assert trace.locked.motor_deg == pytest.approx(expected, abs=1e-4)
    assert set(trace.locked.bodies) == {"coupler", "rocker"}
    # the steps before the lock are kept, none after it
    assert math.degrees(trace.motor_rad[-1]) <= trace.locked.motor_deg < math.degrees(trace.motor_rad[-1]) + 360 / steps
    assert trace.angles.shape == (len(trace.motor_rad), kinematics.compiled.body_count)


def test_lock_between_steps_comes_before_a_sampled_lock():
    """A double-rocker that locks at a sampled step, started so that a narrow gap comes first: the gap is reported."""
    kinematics = Kinematics(four_bar(20.0, 40.0, 29.9999, 50.0, input_deg=0.5))
    trace = kinematics.trace(np.radians(np.arange(0.0, 300.0, 1.0)), "closed-form")
    assert trace.locked.motor_deg == pytest.approx(179.2857, abs=1e-3)


def test_lock_narrower_than_a_step_closed_form_angle():
    """The expected lock angle of the test above, for the record: 179.29 degrees."""
    assert lock_motor_deg(20.0, 40.0, 29.9999, 50.0, 0.5) == pytest.approx(179.2857, abs=1e-3)
