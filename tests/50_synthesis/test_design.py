"""chacra.synthesis.design: the search, and chacra.design end to end on characters made here."""

import math

import numpy as np
import pytest

import chacra
from chacra.errors import DesignError
from chacra.examples import example
from chacra.geometry import Transform
from chacra.model import Character, Component, Connection, Mechanism
from chacra.synthesis import DesignOptions, Structure, synthesize
from chacra.synthesis.connectors import relative_frames
from chacra.synthesis.frames import apply

POSE_B_MM = 0.01
MIN_TRANSMISSION = 25.0


def assert_designs_and_verifies(character: Character, mechanism: Mechanism, min_transmission=MIN_TRANSMISSION):
    report = chacra.verify(mechanism, character)
    assert report.ok, report.problems
    assert report.degrees_of_freedom == 1
    assert report.pose_b_error_mm < POSE_B_MM
    assert report.return_error_mm < POSE_B_MM
    assert report.margins, "a designed mechanism has driven dyads"
    worst = min(report.margins, key=lambda m: m.smallest_angle_deg)
    assert worst.smallest_angle_deg >= min_transmission, worst
    components = {c.id: c for c in character.components}
    for body in mechanism.bodies:
        if body.id in components:
            assert body.role == "component"
            np.testing.assert_array_equal(body.outline, components[body.id].outline)
            assert body.pose_a == character.transform(body.id, "a")
        else:
            assert body.role and body.role != "component"
    assert set(components) <= {b.id for b in mechanism.bodies}
    assert mechanism.ground == character.root
    return report


# ------------------------------------------------------------------ options


def test_default_options():
    options = DesignOptions()
    assert options.alpha_deg == 35.0
    assert options.seed == 0
    assert options.min_transmission_deg == 25.0


# ------------------------------------------------------------------ the structure


@pytest.fixture(scope="module")
def excavator_structure():
    character = example("excavator")
    return character, synthesize(character)


def test_structure_places_every_connection_and_a_rocker_on_every_inner_part(excavator_structure):
    character, structure = excavator_structure
    assert isinstance(structure, Structure)
    assert set(structure.placements) == {c.child for c in character.connections}
    inner = {c.parent for c in character.connections} - {character.root}
    assert set(structure.rockers) == inner
    assert structure.motor[0] == 0.0
    assert structure.motor[-1] == pytest.approx(2 * math.pi)
    assert 0 < structure.motor_b < 2 * math.pi
    assert structure.motor_b == structure.motor[structure.pose_b_index]
    assert (np.diff(structure.motor) > 0).all()


def test_each_placement_moves_its_child_from_pose_a_to_pose_b(excavator_structure):
    character, structure = excavator_structure
    index = structure.pose_b_index
    for connection in character.connections:
        placement = structure.placements[connection.child]
        frame_a, frame_b = relative_frames(character, connection)
        rotation, translation = placement.frames
        assert rotation[0] == pytest.approx(frame_a[0], abs=1e-9)
        assert translation[0] == pytest.approx(frame_a[1], abs=1e-9)
        assert rotation[index] == pytest.approx(frame_b[0], abs=1e-9)
        assert translation[index] == pytest.approx(frame_b[1], abs=1e-9)
        # and back after the full turn
        assert rotation[-1] == pytest.approx(frame_a[0], abs=1e-6)
        assert translation[-1] == pytest.approx(frame_a[1], abs=1e-6)
        assert placement.progress[0] == pytest.approx(0.0, abs=1e-9)
        assert placement.progress[index] == pytest.approx(1.0, abs=1e-9)
        assert placement.margin_deg >= MIN_TRANSMISSION


def test_pin_placements_sit_at_the_pole(excavator_structure):
    character, structure = excavator_structure
    for connection in character.connections:
        placement = structure.placements[connection.child]
        if placement.connector.kind != "pin":
            continue
        frame_a, frame_b = relative_frames(character, connection)
        pivot = placement.connector.pivot
        # the pivot, as a point of the child, is in the same place in both poses
        tip = placement.connector.tip
        assert apply(frame_a, tip) == pytest.approx(pivot, abs=1e-9)
        assert apply(frame_b, tip) == pytest.approx(pivot, abs=1e-9)


def test_crank_trimmer_lengths_follow_from_the_extreme_distances(excavator_structure):
    character, structure = excavator_structure
    first = character.children(character.root)[0]
    placement = structure.placements[first.child]
    assert placement.arm_offset is None  # the crank on the root
    d_a = abs(placement.attach_a - placement.driver_pivot)
    d_b = abs(placement.attach_b - placement.driver_pivot)
    assert placement.arm_length == pytest.approx(abs(d_a - d_b) / 2, abs=1e-9)
    assert placement.coupler_length == pytest.approx((d_a + d_b) / 2, abs=1e-9)
    # stretched toward the attachment in the far pose, folded back in the near one
    toward_a = (placement.attach_a - placement.driver_pivot) / d_a
    expected = toward_a if d_a > d_b else -toward_a
    assert placement.arm_direction_a == pytest.approx(expected, abs=1e-9)


def test_rocker_propagators_keep_the_safety_angle(excavator_structure):
    character, structure = excavator_structure
    alpha = math.radians(DesignOptions().alpha_deg)
    for component, rocker in structure.rockers.items():
        propagator = rocker.propagator
        assert propagator.moment_arm == pytest.approx(propagator.length_m * math.sin(alpha), rel=1e-12)
        assert rocker.margin_deg >= MIN_TRANSMISSION
        np.testing.assert_allclose(np.abs(rocker.direction), 1.0, atol=1e-9)


# ------------------------------------------------------------------ characters made here


FLOPPY = {2, 3}  # chains whose every design wanders too far through the pins' play to drive in MuJoCo: refused


@pytest.mark.parametrize("seed", range(12))
def test_random_characters_design_and_verify(make_random_chain, seed):
    character = make_random_chain(seed)
    assert 2 <= len(character.components) <= 6
    if seed in FLOPPY:
        with pytest.raises(DesignError) as raised:
            chacra.design(character, seed=seed, fabricate=False)
        assert " too floppy to drive: " in str(raised.value)
        assert (raised.value.parent, raised.value.child) in {(c.parent, c.child) for c in character.connections}
        mechanism = chacra.design(character, seed=seed, fabricate=False, allow_unbuildable=True)
    else:
        mechanism = chacra.design(character, seed=seed, fabricate=False)
    assert_designs_and_verifies(character, mechanism)


@pytest.mark.parametrize("seed", [100, 101, 102, 103])
def test_random_characters_drawn_in_their_own_sketch_frames(make_random_chain, seed):
    character = make_random_chain(seed, sketched=True)
    assert any(t != Transform() for t in character.pose_a.values())
    mechanism = chacra.design(character, seed=seed, fabricate=False)
    assert_designs_and_verifies(character, mechanism)


@pytest.mark.parametrize("count", [2, 3, 4, 5, 6])
def test_every_size_from_two_to_six_parts(make_random_chain, count):
    character = make_random_chain(200 + count, count=count)
    assert len(character.components) == count
    assert_designs_and_verifies(character, chacra.design(character, fabricate=False))


@pytest.mark.parametrize("name, pose_b", [
    ("translation", Transform(0.0, (0.0, 15.0))),
    ("far-rotation", None),
])
def test_two_part_characters_without_a_pin(make_two_parts, turn_about, name, pose_b):
    pose_b = pose_b or turn_about((100.0, 200.0), 8.0)
    character = make_two_parts(pose_b, half=30.0)
    mechanism, report = chacra.synthesis.design_with_report(character)
    assert report.connections[0].connector in ("parallel", "cross")
    if name == "translation":
        assert report.connections[0].connector == "parallel"
    assert_designs_and_verifies(character, mechanism)
    roles = [b.role for b in mechanism.bodies]
    assert roles.count("connector") == 2


def test_two_part_pin_character(make_two_parts, turn_about):
    character = make_two_parts(turn_about((100.0, 0.0), 20.0))
    mechanism = chacra.design(character, fabricate=False)
    assert_designs_and_verifies(character, mechanism)


@pytest.mark.parametrize("alpha, min_transmission", [(20.0, 15.0), (30.0, 25.0), (45.0, 25.0)])
def test_alpha_option_reaches_the_propagators(alpha, min_transmission):
    character = example("fish-tail")
    # the range pinned to one value: every rocker gets that safety angle
    structure = synthesize(character, DesignOptions(alpha_deg=alpha, min_transmission_deg=min_transmission,
                                                    alpha_min_deg=alpha, alpha_max_deg=alpha))
    for rocker in structure.rockers.values():
        assert rocker.propagator.moment_arm == pytest.approx(
            rocker.propagator.length_m * math.sin(math.radians(alpha)), rel=1e-12)
    mechanism = chacra.design(character, alpha=alpha, min_transmission=min_transmission, alpha_min=alpha,
                              alpha_max=alpha, fabricate=False)
    assert_designs_and_verifies(character, mechanism, min_transmission=min_transmission)


def test_a_small_alpha_under_the_minimum_transmission_says_what_to_change():
    with pytest.raises(DesignError) as raised:
        chacra.design(example("fish-tail"), alpha=20.0, alpha_min=20.0, alpha_max=20.0, fabricate=False)
    assert str(raised.value) == (
        "connection body -> tail1: the best propagator to its children keeps a transmission angle of only "
        "19 degrees, below the minimum of 25; raise --alpha (now 20) or lower --min-transmission")


def test_min_transmission_option_is_honoured():
    character = example("nodding-bird")
    mechanism = chacra.design(character, min_transmission=30.0, fabricate=False)
    assert_designs_and_verifies(character, mechanism, min_transmission=30.0)


# ------------------------------------------------------------------ seeds


def test_same_seed_same_bytes(make_random_chain):
    character = make_random_chain(7)
    first = chacra.design(character, seed=5, fabricate=False).to_json()
    second = chacra.design(character, seed=5, fabricate=False).to_json()
    assert first == second
    again = chacra.design(example("excavator"), seed=3, fabricate=False).to_json()
    assert again == chacra.design(example("excavator"), seed=3, fabricate=False).to_json()


def test_same_seed_same_bytes_for_two_bar_designs(make_two_parts, turn_about):
    character = make_two_parts(turn_about((100.0, 200.0), 8.0), half=30.0)
    assert chacra.design(character, seed=11, fabricate=False).to_json() == chacra.design(character, seed=11, fabricate=False).to_json()


# ------------------------------------------------------------------ what cannot be built


def test_pose_b_far_away_raises_a_design_error_naming_the_connection(make_two_parts):
    character = make_two_parts(Transform(0.0, (400.0, 0.0)), half=5.0)
    with pytest.raises(DesignError) as raised:
        chacra.design(character, fabricate=False)
    error = raised.value
    assert (error.parent, error.child) == ("base", "arm")
    assert error.reason.startswith("no connector reaches pose b")
    assert "400 mm" in error.reason
    assert error.hint == "enlarge the regions or bring pose b closer"
    assert str(error) == f"connection base -> arm: {error.reason}; {error.hint}"
    assert "\n" not in str(error)


def test_pose_b_far_away_and_turned(make_two_parts):
    character = make_two_parts(Transform(30.0, (400.0, 50.0)), half=5.0)
    with pytest.raises(DesignError) as raised:
        chacra.design(character, fabricate=False)
    error = raised.value
    assert (error.parent, error.child) == ("base", "arm")
    assert "no connector reaches pose b" in error.reason
    assert "mm apart" in error.reason
    assert error.hint


def test_default_regions_too_far(make_two_parts):
    character = make_two_parts(Transform(0.0, (0.0, 400.0)), explicit=False)
    with pytest.raises(DesignError) as raised:
        synthesize(character)
    assert (raised.value.parent, raised.value.child) == ("base", "arm")
    assert raised.value.reason and raised.value.hint


def test_the_failing_connection_further_down_the_chain_is_named(make_random_chain):
    character = make_random_chain(3, count=4)
    pose_b = dict(character.pose_b)
    for part in ("part2", "part3"):  # part2 and everything it carries jump 300 mm
        t = pose_b[part]
        pose_b[part] = Transform(t.rotation_deg, (t.translation[0] + 300.0, t.translation[1]))
    with pytest.raises(DesignError) as raised:
        chacra.design(character.with_pose_b(pose_b), fabricate=False)
    assert (raised.value.parent, raised.value.child) == ("part1", "part2")
    assert "no connector reaches pose b" in raised.value.reason


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def test_a_root_with_two_children(make_square, turn_about):
    """This version drives one chain from the root: a root with two children is refused, naming them.

    (Branching through gears is a later issue; once it lands, such a character must design and verify.)
    """
    base = Component("body", rect(0, -30, 100, 30))
    left, right = Component("left", rect(-80, -10, 10, 10)), Component("right", rect(90, -10, 180, 10))
    character = Character(
        "two-wings", "body", (base, left, right),
        (Connection("body", "right", make_square((95, 0), 8), make_square((95, 0), 8)),
         Connection("body", "left", make_square((5, 0), 8), make_square((5, 0), 8))),
        {}, {"right": turn_about((95, 0), 15.0), "left": turn_about((5, 0), -15.0)})
    try:
        mechanism = chacra.design(character, fabricate=False)
    except DesignError as error:
        assert error.parent == "body"
        assert "right" in error.child or "left" in error.child
        assert error.reason and error.hint
        assert str(error).startswith("connection body -> ")
        if "drives" in error.reason:  # the one-chain version's refusal
            assert error.child == "right, left"
            assert error.reason == ("the root drives 2 parts directly; this version drives one chain from the root")
            assert error.hint == "join the other parts to the first child of the root"
    else:
        assert_designs_and_verifies(character, mechanism)


def test_a_root_without_children_is_refused():
    character = Character("lonely", "body", (Component("body", rect(0, 0, 50, 50)),), (), {}, {})
    with pytest.raises(DesignError) as raised:
        chacra.design(character, fabricate=False)
    assert raised.value.parent == "body"
    assert raised.value.reason
