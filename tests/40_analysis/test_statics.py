"""chacra analyze: known answers for the torque, the forces, the masses and the play."""

import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from chacra.analysis.statics import (
    GRAVITY,
    AnalysisSettings,
    PartShape,
    analyze_mechanism,
    jacobians,
    mass_properties,
)
from chacra.analysis.triangular import BatchedJacobian
from chacra.examples import four_bar, gear_pair, jansen_leg
from chacra.examples.linkages import geared_coupler
from chacra.geometry import Transform
from chacra.kinematics import Kinematics, motor_angles
from chacra.model import MechanismBuilder

FRICTIONLESS = AnalysisSettings(friction=0.0)


def rectangle(x0, x1, half_width):
    return np.array([[x0, -half_width], [x1, -half_width], [x1, half_width], [x0, half_width]], dtype=float)


def single_part(length=80.0, start_deg=30.0, with_hole=True):
    """A base and one part on the motor: a rectangle from -5 to ``length`` along its x axis, 10 wide."""
    builder = MechanismBuilder("single", ground="base")
    builder.add_body("base", "component", Transform(), Transform(), outline=rectangle(-20, 20, 20))
    builder.add_body("arm", "component", Transform(start_deg, (0.0, 0.0)), outline=rectangle(-5, length, 5))
    builder.motor(builder.pin("base", "arm", [0.0, 0.0], "motor"))
    mechanism = builder.build()
    holes = np.zeros((1 if with_hole else 0, 2))
    shapes = {"base": PartShape(rectangle(-20, 20, 20), holes, 3.2),
              "arm": PartShape(rectangle(-5, length, 5), holes, 3.2)}
    return mechanism, shapes


# -- the Jacobian and its solves --------------------------------------------------------------------------------

MECHANISMS = {"four-bar": lambda: four_bar(20, 50, 40, 50), "gears": gear_pair, "geared coupler": geared_coupler,
              "jansen": jansen_leg}


@pytest.mark.parametrize("name", MECHANISMS)
def test_the_batched_jacobian_is_the_solvers_own(name):
    kinematics = Kinematics(MECHANISMS[name]())
    trace = kinematics.trace(np.radians(motor_angles(12)))
    batched = jacobians(kinematics, trace.angles).dense()
    for step in range(len(trace.motor_rad)):
        state = kinematics.system.state_from_poses(trace.angles[step], trace.positions[step])
        np.testing.assert_allclose(batched[step], kinematics.system.jacobian(state).toarray(), atol=1e-12)


@pytest.mark.parametrize("name", MECHANISMS)
def test_block_triangular_solves_agree_with_dense_ones(name):
    kinematics = Kinematics(MECHANISMS[name]())
    trace = kinematics.trace(np.radians(motor_angles(24)))
    jacobian = jacobians(kinematics, trace.angles)
    assert jacobian.blocks is not None and max(len(b.rows) for b in jacobian.blocks) <= 6
    dense = jacobian.dense()
    rhs = np.random.default_rng(1).standard_normal((len(trace.motor_rad), dense.shape[1], 3))
    np.testing.assert_allclose(np.matmul(dense, jacobian.solve(rhs)), rhs, atol=1e-9)
    np.testing.assert_allclose(np.matmul(dense.transpose(0, 2, 1), jacobian.solve_transposed(rhs)), rhs, atol=1e-9)
    factorized = BatchedJacobian(jacobian.rows, jacobian.columns, jacobian.values, jacobian.shape).factorize()
    np.testing.assert_allclose(factorized.solve_transposed(rhs[..., 0]), jacobian.solve_transposed(rhs[..., 0]),
                               atol=1e-9)


def test_a_structure_without_a_triangular_form_falls_back_to_least_norm():
    values = np.array([[1.0, 2.0, 3.0]])
    matrix = BatchedJacobian(np.array([0, 1, 2]), np.array([0, 0, 1]), values, (3, 2))  # 3 equations, 2 unknowns
    assert matrix.blocks is None
    np.testing.assert_allclose(matrix.solve(np.array([[1.0, 2.0, 3.0]])), [[1.0, 1.0]], atol=1e-12)


# -- mass -----------------------------------------------------------------------------------------------------------

def test_mass_of_a_plate_with_a_hole():
    outline, hole = rectangle(-5, 80, 5), np.array([[0.0, 0.0], [200.0, 0.0]])  # the second hole is outside
    properties = mass_properties(PartShape(outline, hole, 3.2), thickness=4.0, density=0.68)
    material = Polygon(outline).difference(Point(0, 0).buffer(1.6, quad_segs=256))
    assert properties.area_mm2 == pytest.approx(material.area, rel=1e-4)
    assert properties.mass_g == pytest.approx(material.area * 4.0 * 0.68e-3, rel=1e-4)
    np.testing.assert_allclose(properties.centroid, [material.centroid.x, material.centroid.y], atol=1e-4)
    # inertia: a full 85 x 10 plate about its centroid, less the disc (moved to the new centroid)
    plate = 85 * 10 * 4.0 * 0.68e-3
    disc = math.pi * 1.6 ** 2 * 4.0 * 0.68e-3
    centre = np.array([37.5, 0.0])
    about_origin = plate * ((85 ** 2 + 10 ** 2) / 12 + centre @ centre) - disc * 1.6 ** 2 / 2
    expected = about_origin - (plate - disc) * float(properties.centroid @ properties.centroid)
    assert properties.inertia_g_mm2 == pytest.approx(expected, rel=1e-9)


def test_a_clockwise_outline_weighs_the_same():
    outline = rectangle(0, 50, 5)
    forward = mass_properties(PartShape(outline, np.zeros((0, 2)), 3.2), 4.0, 0.68)
    backward = mass_properties(PartShape(outline[::-1], np.zeros((0, 2)), 3.2), 4.0, 0.68)
    assert backward.mass_g == pytest.approx(forward.mass_g) == pytest.approx(500 * 4 * 0.68e-3)
    np.testing.assert_allclose(backward.centroid, [25.0, 0.0])


# -- known answers --------------------------------------------------------------------------------------------------

def test_a_single_part_on_the_motor_needs_m_g_r_cos_phi():
    mechanism, shapes = single_part()
    analysis = analyze_mechanism(mechanism, FRICTIONLESS, shapes)
    properties = mass_properties(shapes["arm"], 4.0, 0.68)
    weight = properties.mass_g * 1e-3 * GRAVITY
    radius = properties.centroid[0]  # on the part's x axis
    assert radius == pytest.approx((85 * 10 * 37.5) / (850 - math.pi * 1.6 ** 2))
    phi = np.radians(30.0 + analysis.motor_deg)
    np.testing.assert_allclose(analysis.gravity_torque_nmm, weight * radius * np.cos(phi), atol=1e-9)
    np.testing.assert_allclose(analysis.torque_nmm, analysis.gravity_torque_nmm)
    assert analysis.peak_torque_nmm == pytest.approx(weight * radius, rel=1e-4)
    assert analysis.rms_torque_nmm == pytest.approx(weight * radius / math.sqrt(2), rel=1e-9)
    # the pin carries the weight; nothing else
    np.testing.assert_allclose(analysis.joint_force_n[:, 0], weight, rtol=1e-9)


def test_friction_at_the_single_pin_adds_mu_r_times_the_weight():
    mechanism, shapes = single_part()
    analysis = analyze_mechanism(mechanism, AnalysisSettings(friction=0.3, pin=3.0), shapes)
    weight = mass_properties(shapes["arm"], 4.0, 0.68).mass_g * 1e-3 * GRAVITY
    np.testing.assert_allclose(analysis.torque_nmm - analysis.gravity_torque_nmm, 0.3 * 1.5 * weight, rtol=1e-9)


def test_the_single_part_wanders_by_the_clearance_and_does_not_turn():
    mechanism, shapes = single_part()
    analysis = analyze_mechanism(mechanism, AnalysisSettings(pin=3.0, hole=3.4), shapes)
    assert analysis.parts["arm"].play_mm == pytest.approx(0.2)
    assert analysis.parts["arm"].angular_play_deg == pytest.approx(0.0, abs=1e-12)
    assert analysis.parts["base"].play_mm == 0.0
    assert analysis.parts["arm"].mass_g == pytest.approx((850 - math.pi * 1.6 ** 2) * 4 * 0.68e-3)


def _parallelogram(length=40.0, span=60.0, start_deg=20.0):
    mechanism = four_bar(length, span, length, span, input_deg=start_deg)
    assert abs(mechanism.body("coupler").pose_a.rotation_deg) < 1e-9  # the coupler is parallel to the frame
    return mechanism


def test_a_parallelogram_by_virtual_work():
    """Crank and rocker turn alike and the coupler only translates: V = g sin(phi) (m_c L/2 + m_r L/2 + m_k L)."""
    mechanism = _parallelogram()
    settings = AnalysisSettings(friction=0.0)
    analysis = analyze_mechanism(mechanism, settings)
    masses = {part.body: part.mass_g * 1e-3 for part in analysis.parts.values()}
    phi = np.radians(20.0 + analysis.motor_deg)
    expected = GRAVITY * np.cos(phi) * 40.0 * (masses["crank"] / 2 + masses["rocker"] / 2 + masses["coupler"])
    before_collinear = analysis.motor_deg < 150  # the four pins are collinear at 180 degrees
    np.testing.assert_allclose(analysis.gravity_torque_nmm[before_collinear], expected[before_collinear], atol=1e-9)


def _newton_euler_four_bar(mechanism, analysis, masses, centroids, steps):
    """An independent derivation: the force and moment balance of crank, coupler and rocker, per step.

    Unknowns: the force of the frame on the crank (2), of the crank on the coupler (2), of the coupler on the
    rocker (2), of the frame on the rocker (2) and the motor torque on the crank (1).
    """
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.radians(analysis.motor_deg))
    index = {b: i for i, b in enumerate(kinematics.compiled.body_ids)}

    def world(body, point, step):
        angle = trace.angles[step, index[body]]
        c, s = math.cos(angle), math.sin(angle)
        return trace.positions[step, index[body]] + np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])

    def balance(rows, rhs, step, body, forces, torque=0.0):
        """Rows of the force and moment balance of ``body``: forces (unknown index, sign, point), its weight."""
        centre = world(body, centroids[body], step)
        weight = masses[body] * GRAVITY
        for axis in (0, 1):
            row = np.zeros(9)
            for unknown, sign, _ in forces:
                row[unknown + axis] += sign
            rows.append(row)
            rhs.append(weight if axis == 1 else 0.0)
        row = np.zeros(9)
        for unknown, sign, point in forces:
            arm = point - centre
            row[unknown] += -sign * arm[1]
            row[unknown + 1] += sign * arm[0]
        row[8] = torque
        rows.append(row)
        rhs.append(0.0)

    results = []
    for step in steps:
        pins = {j.id: world(j.body_a, j.point_a, step) for j in mechanism.joints}
        rows, rhs = [], []
        balance(rows, rhs, step, "crank", [(0, 1, pins["motor"]), (2, -1, pins["crank-coupler"])], torque=1.0)
        balance(rows, rhs, step, "coupler", [(2, 1, pins["crank-coupler"]), (4, -1, pins["coupler-rocker"])])
        balance(rows, rhs, step, "rocker", [(4, 1, pins["coupler-rocker"]), (6, 1, pins["rocker-frame"])])
        results.append(np.linalg.solve(np.array(rows), np.array(rhs)))
    return np.array(results), trace


def test_a_four_bar_with_a_weight_against_newton_euler():
    mechanism = four_bar(20, 50, 40, 50)
    from chacra.analysis.statics import default_shapes

    settings = AnalysisSettings(friction=0.0)
    shapes = default_shapes(mechanism, settings)
    # a weight: the coupler carries a 60 x 20 plate off its line
    shapes["coupler"] = PartShape(np.array([[0, 0], [60, 0], [60, 20], [0, 20]], dtype=float), np.zeros((0, 2)), 3.2)
    analysis = analyze_mechanism(mechanism, settings, shapes)
    properties = {b: mass_properties(shapes[b], 4.0, 0.68) for b in ("crank", "coupler", "rocker")}
    masses = {b: p.mass_g * 1e-3 for b, p in properties.items()}
    centroids = {b: p.centroid for b, p in properties.items()}
    steps = range(0, 360, 15)
    solved, trace = _newton_euler_four_bar(mechanism, analysis, masses, centroids, steps)
    np.testing.assert_allclose(analysis.gravity_torque_nmm[list(steps)], solved[:, 8], atol=1e-9)
    # the rocker pins: force on the rocker from the coupler, along the rocker for the axial load
    joint = analysis.joint_ids.index("coupler-rocker")
    np.testing.assert_allclose(analysis.joint_force_n[list(steps), joint], np.hypot(solved[:, 4], solved[:, 5]),
                               rtol=1e-9, atol=1e-12)
    # the coupler's axial load: the pull of its two ends along the line between its pins
    kinematics = Kinematics(mechanism)
    coupler = kinematics.compiled.body_ids.index("coupler")
    angles = trace.angles[list(steps), coupler]
    along = np.column_stack([np.cos(angles), np.sin(angles)])  # the coupler's x axis runs from pin to pin
    on_start, on_end = solved[:, 2:4], -solved[:, 4:6]
    axial = 0.5 * (np.sum(on_end * along, axis=1) - np.sum(on_start * along, axis=1))
    bar = analysis.bars["coupler"]
    assert bar.max_tension_n >= max(axial.max(), 0) - 1e-9
    assert bar.max_compression_n >= max(-axial.min(), 0) - 1e-9
    assert bar.max_tension_n <= max(axial.max(), 0) * 1.05 + 1e-6  # sampled every 15 degrees here


def test_friction_costs_what_the_pins_dissipate():
    analysis = analyze_mechanism(jansen_leg(), AnalysisSettings(friction=0.3))
    kinematics = Kinematics(jansen_leg())
    trace = kinematics.trace(np.radians(analysis.motor_deg))
    rate = np.gradient(np.unwrap(trace.angles, axis=0), np.radians(1.0), axis=0)
    compiled = kinematics.compiled
    relative = rate[:, compiled.joint_body_b] - rate[:, compiled.joint_body_a]
    dissipated = (0.3 * 1.5 * analysis.joint_force_n * np.abs(relative)).sum(axis=1)
    excess = analysis.torque_nmm - analysis.gravity_torque_nmm
    np.testing.assert_allclose(excess, dissipated, atol=2e-3 * np.abs(analysis.torque_nmm).max())
    np.testing.assert_allclose(analysis.body_torque_nmm.sum(axis=1), analysis.torque_nmm, atol=1e-9)


def test_buckling_of_a_bar_by_euler():
    analysis = analyze_mechanism(four_bar(20, 50, 40, 50), AnalysisSettings(modulus=8000.0, bar_width=8.0))
    bar = analysis.bars["coupler"]
    second_moment = 8.0 * 4.0 ** 3 / 12
    assert bar.width_mm == pytest.approx(8.0)
    assert bar.critical_load_n == pytest.approx(math.pi ** 2 * 8000.0 * second_moment / 50.0 ** 2)
    assert bar.buckling_safety == pytest.approx(bar.critical_load_n / bar.max_compression_n)
    assert set(analysis.bars) == {"crank", "coupler", "rocker"}


def test_a_bar_never_compressed_is_infinitely_safe_and_null_in_json():
    mechanism = four_bar(20, 50, 40, 50)
    analysis = analyze_mechanism(mechanism, AnalysisSettings(density=1e-12, friction=0.0))
    assert analysis.peak_torque_nmm == pytest.approx(0.0, abs=1e-9)
    assert all(bar.buckling_safety == math.inf for bar in analysis.bars.values())
    assert analysis.weakest_bar is None
    assert analysis.to_dict()["bars"]["coupler"]["buckling_safety"] is None


def test_the_inertia_seen_from_the_motor_of_a_single_part():
    """A part turned directly by the motor: its inertia about the motor's axis, I_c + m r^2, at every step."""
    from chacra.analysis.motor import motor_need

    mechanism, shapes = single_part()
    analysis = analyze_mechanism(mechanism, AnalysisSettings(), shapes)
    properties = mass_properties(shapes["arm"], 4.0, 0.68)
    expected = properties.inertia_g_mm2 + properties.mass_g * float(properties.centroid @ properties.centroid)
    np.testing.assert_allclose(analysis.inertia_g_mm2, expected, rtol=1e-12)
    assert motor_need(analysis).fastest_rpm == 1000.0  # a constant inertia adds no torque at a steady speed


@pytest.mark.parametrize("name", MECHANISMS)
def test_inverse_columns_are_those_of_the_dense_inverse(name):
    kinematics = Kinematics(MECHANISMS[name]())
    trace = kinematics.trace(np.radians(motor_angles(10)))
    jacobian = jacobians(kinematics, trace.angles)
    rows = np.array([5, 0, 3, 1, jacobian.shape[0] - 1])
    expected = np.linalg.inv(jacobian.dense())[:, :, rows]
    np.testing.assert_allclose(jacobian.inverse_columns(rows), expected, atol=1e-9)
    np.testing.assert_allclose(jacobian.factorize().inverse_columns(rows), expected, atol=1e-9)
    np.testing.assert_allclose(jacobian.inverse_columns(rows, variables_first=True), expected.transpose(1, 0, 2),
                               atol=1e-9)


@pytest.mark.parametrize("name", MECHANISMS)
def test_inverse_rows_are_those_of_the_dense_inverse(name):
    kinematics = Kinematics(MECHANISMS[name]())
    trace = kinematics.trace(np.radians(motor_angles(10)))
    jacobian = jacobians(kinematics, trace.angles)
    columns = np.array([4, 0, 2, jacobian.shape[1] - 1, 1])
    expected = np.linalg.inv(jacobian.dense())[:, columns, :].transpose(2, 0, 1)
    np.testing.assert_allclose(jacobian.inverse_rows(columns), expected, atol=1e-9)
    np.testing.assert_allclose(jacobian.factorize().inverse_rows(columns), expected, atol=1e-9)


@pytest.mark.parametrize("options, message", [
    ({"friction": -1}, "friction: must be a number of at least 0, got -1"),
    ({"steps": 0}, "steps: must be a whole number of at least 1, got 0"),
    ({"density": 0}, "density: must be a positive number, got 0"),
    ({"modulus": float("inf")}, "modulus: must be a positive number, got inf"),
    ({"thickness": -1}, "thickness: must be a positive number of mm (at most 1000), got -1"),
    ({"hole": 2.5}, "hole: must be larger than the pin (3 mm) to turn on it, got 2.5"),
])
def test_settings_out_of_range_are_refused_by_name(options, message):
    import chacra

    with pytest.raises(ValueError) as error:
        chacra.analyze(four_bar(20, 50, 40, 50), **options)
    assert str(error.value) == message


def test_steps_may_be_any_whole_number():
    analysis = analyze_mechanism(four_bar(20, 50, 40, 50), AnalysisSettings(steps=np.int64(8)))
    assert list(analysis.motor_deg) == [45.0 * k for k in range(8)]
