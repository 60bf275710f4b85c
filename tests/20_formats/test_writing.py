"""Tests of chacra.formats.writing: key order, numbers, round trips."""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chacra.formats.reading import parse_character, parse_mechanism, parse_motion
from chacra.formats.writing import character_to_json, mechanism_to_json, motion_to_json
from chacra.geometry import Transform
from chacra.model import Body, Character, Component, Connection, GearPair, Joint, Mechanism, Motion

SQUARE = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]])


# ------------------------------------------------------------ comparisons


def same_array(first, second):
    if first is None or second is None:
        return first is None and second is None
    return first.shape == second.shape and np.array_equal(first, second)


def assert_same_character(first: Character, second: Character):
    assert (first.name, first.root) == (second.name, second.root)
    assert len(first.components) == len(second.components)
    for one, other in zip(first.components, second.components):
        assert (one.id, one.name, one.color, one.layer) == (other.id, other.name, other.color, other.layer)
        assert same_array(one.outline, other.outline)
    assert len(first.connections) == len(second.connections)
    for one, other in zip(first.connections, second.connections):
        assert (one.parent, one.child) == (other.parent, other.child)
        assert same_array(one.parent_region, other.parent_region)
        assert same_array(one.child_region, other.child_region)
    assert first.pose_a == second.pose_a and first.pose_b == second.pose_b
    assert list(first.pose_a) == list(second.pose_a) and list(first.pose_b) == list(second.pose_b)


def assert_same_mechanism(first: Mechanism, second: Mechanism):
    assert (first.character, first.ground, first.motor) == (second.character, second.ground, second.motor)
    assert first.gears == second.gears and first.hardware == second.hardware
    assert first.out_of_phase == second.out_of_phase
    assert len(first.bodies) == len(second.bodies)
    for one, other in zip(first.bodies, second.bodies):
        assert (one.id, one.role, one.pose_a, one.pose_b, one.layer, one.name, one.color) == (
            other.id, other.role, other.pose_a, other.pose_b, other.layer, other.name, other.color
        )
        assert same_array(one.outline, other.outline)
    assert len(first.joints) == len(second.joints)
    for one, other in zip(first.joints, second.joints):
        assert (one.id, one.body_a, one.body_b) == (other.id, other.body_a, other.body_b)
        assert same_array(one.point_a, other.point_a) and same_array(one.point_b, other.point_b)


def assert_same_motion(first: Motion, second: Motion):
    assert first.mechanism == second.mechanism
    assert same_array(first.motor_deg, second.motor_deg)
    assert list(first.poses) == list(second.poses)
    for key in first.poses:
        assert same_array(first.poses[key], second.poses[key])


# ------------------------------------------------------------ shared examples


def test_character_example_round_trips_byte_for_byte(shared_examples):
    data = (shared_examples / "two-links.chacra.json").read_bytes()
    character = parse_character(data)
    assert character_to_json(character) == data
    assert_same_character(parse_character(character_to_json(character)), character)


def test_mechanism_example_round_trips(shared_examples):
    data = (shared_examples / "two-links.mechanism.json").read_bytes()
    mechanism = parse_mechanism(data)
    written = mechanism_to_json(mechanism)
    assert json.loads(written) == {**json.loads(data), "gears": []}
    assert_same_mechanism(parse_mechanism(written), mechanism)


# ------------------------------------------------------------ layout


def small_character(**component_keys):
    return Character(
        name="Bird",
        root="body",
        components=(Component("body", SQUARE, **component_keys), Component("wing", SQUARE + 5)),
        connections=(Connection("body", "wing", child_region=SQUARE),),
        pose_a={},
        pose_b={"wing": Transform(np.float64(30.0), (np.float64(1.0), np.float32(0.5)))},
    )


def small_mechanism(gears=()):
    return Mechanism(
        character="Bird",
        ground="body",
        bodies=(
            Body("body", "component", Transform(), Transform(), outline=SQUARE),
            Body("crank", "crank", Transform(10.0, (1.0, 2.0)), layer=np.int64(2)),
        ),
        joints=(Joint("j1", "body", np.array([1.0, 2.0]), "crank", np.array([0.0, 0.0])),),
        gears=gears,
        motor="j1",
    )


def test_character_keys_in_spec_order():
    document = json.loads(character_to_json(small_character(name="Body", color="#123456", layer=1)))
    assert list(document) == ["format", "version", "name", "units", "root", "components", "connections", "poses"]
    assert list(document["components"][0]) == ["id", "outline", "name", "color", "layer"]
    assert list(document["components"][1]) == ["id", "outline"]
    assert list(document["connections"][0]) == ["parent", "child", "child_region"]
    assert list(document["poses"]) == ["a", "b"]
    assert document["poses"] == {"a": {}, "b": {"wing": {"rotation_deg": 30.0, "translation": [1.0, 0.5]}}}
    assert (document["format"], document["version"], document["units"]) == ("chacra-character", 1, "mm")


def test_mechanism_keys_in_spec_order():
    document = json.loads(mechanism_to_json(small_mechanism()))
    assert list(document) == [
        "format", "version", "units", "character", "ground", "bodies", "joints", "gears", "motor"
    ]
    assert document["gears"] == []
    assert list(document["bodies"][0]) == ["id", "role", "outline", "pose_a", "pose_b"]
    assert list(document["bodies"][1]) == ["id", "role", "pose_a", "layer"]
    assert document["bodies"][1]["layer"] == 2 and type(document["bodies"][1]["layer"]) is int
    assert list(document["joints"][0]) == ["id", "body_a", "point_a", "body_b", "point_b"]
    assert document["motor"] == {"joint": "j1"}


def test_gears_are_written():
    document = json.loads(mechanism_to_json(small_mechanism((GearPair("j1", "j1", np.float64(-0.5)),))))
    assert document["gears"] == [{"joint_a": "j1", "joint_b": "j1", "ratio": -0.5}]


def test_motion_layout():
    motion = Motion("Bird", np.array([0.0, 0.1 + 0.2]), {"wing": np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])})
    document = json.loads(motion_to_json(motion))
    assert list(document) == ["format", "version", "mechanism", "steps", "motor_deg", "poses"]
    assert document["steps"] == 2 and document["motor_deg"] == [0.0, 0.30000000000000004]
    assert document["poses"] == {"wing": [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]}


def test_json_text_style():
    text = character_to_json(small_character(name="Aile d'oiseau é")).decode("utf-8")
    assert text.startswith('{\n "format": "chacra-character",\n "version": 1,')
    assert "é" in text and not text.endswith("\n")


def test_full_precision_and_plain_numbers():
    value = np.float64(1 / 3)
    character = Character("x", "a", (Component("a", SQUARE * value),), (), {"a": Transform(value, (value, 0.0))},
                          {"a": Transform(value, (value, 0.0))})
    text = character_to_json(character).decode("utf-8")
    assert "0.3333333333333333" in text
    assert parse_character(text).pose_a["a"].rotation_deg == 1 / 3


def test_nan_is_not_written():
    motion = Motion("Bird", np.array([math.nan]), {})
    with pytest.raises(ValueError, match="NaN or infinite"):
        motion_to_json(motion)


def test_model_to_json_methods_use_the_writer():
    assert small_character().to_json() == character_to_json(small_character())
    assert small_mechanism().to_json() == mechanism_to_json(small_mechanism())


# ------------------------------------------------------------ generated round trips

coordinates = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
sizes = st.floats(min_value=0.5, max_value=1e3, allow_nan=False, allow_infinity=False)
angles = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False, allow_infinity=False)
identifiers = st.text(min_size=1, max_size=6)
optional_text = st.none() | st.text(max_size=6)
optional_layer = st.none() | st.integers(min_value=-3, max_value=9)  # a character's drawing order may be negative
optional_plane = st.none() | st.integers(min_value=0, max_value=9)  # a mechanism's planes count from the back


@st.composite
def rectangles(draw):
    x, y, width, height = draw(coordinates), draw(coordinates), draw(sizes), draw(sizes)
    return np.array([[x, y], [x + width, y], [x + width, y + height], [x, y + height]])


@st.composite
def transforms(draw):
    return Transform(draw(angles), (draw(coordinates), draw(coordinates)))


@st.composite
def characters(draw):
    ids = draw(st.lists(identifiers, min_size=1, max_size=4, unique=True))
    components = tuple(
        Component(identifier, draw(rectangles()), draw(optional_text), draw(optional_text), draw(optional_layer))
        for identifier in ids
    )
    connections = tuple(
        Connection(
            ids[draw(st.integers(0, index - 1))],
            ids[index],
            draw(st.none() | rectangles()),
            draw(st.none() | rectangles()),
        )
        for index in range(1, len(ids))
    )
    moving = ids[1:]
    pose_a = {key: draw(transforms()) for key in draw(st.lists(st.sampled_from(moving), unique=True))} if moving else {}
    pose_b = {key: draw(transforms()) for key in draw(st.lists(st.sampled_from(moving), unique=True))} if moving else {}
    if draw(st.booleans()):
        pose_a[ids[0]] = pose_b[ids[0]] = draw(transforms())
    return Character(draw(st.text(max_size=8)), ids[0], components, connections, pose_a, pose_b)


@st.composite
def mechanisms(draw):
    ids = draw(st.lists(identifiers, min_size=2, max_size=5, unique=True))
    bodies = []
    for identifier in ids:
        role = draw(st.sampled_from(["component", "crank", "connector", "gear"]))
        is_component = role == "component"
        bodies.append(
            Body(
                identifier,
                role,
                draw(transforms()),
                draw(transforms()) if is_component else draw(st.none() | transforms()),
                draw(rectangles()) if is_component else draw(st.none() | rectangles()),
                draw(optional_plane),
                draw(optional_text),
                draw(optional_text),
            )
        )
    pairs = st.lists(st.tuples(st.sampled_from(ids), st.sampled_from(ids)).filter(lambda p: p[0] != p[1]), max_size=3)
    links = [(ids[0], ids[1])] + draw(pairs)
    joints = tuple(
        Joint(f"j{index}", a, np.array([draw(coordinates), draw(coordinates)]), b,
              np.array([draw(coordinates), draw(coordinates)]))
        for index, (a, b) in enumerate(links)
    )
    joint_ids = st.sampled_from([joint.id for joint in joints])
    ratios = st.floats(min_value=-10, max_value=10, allow_nan=False).filter(lambda ratio: ratio != 0)
    gears = tuple(GearPair(draw(joint_ids), draw(joint_ids), draw(ratios)) for _ in range(draw(st.integers(0, 2))))
    return Mechanism(draw(st.text(max_size=8)), ids[0], tuple(bodies), joints, gears, "j0")


@st.composite
def motions(draw):
    steps = draw(st.integers(min_value=1, max_value=5))
    ids = draw(st.lists(identifiers, max_size=3, unique=True))
    motor = np.array(draw(st.lists(angles, min_size=steps, max_size=steps)))
    poses = {key: np.array(draw(st.lists(st.tuples(angles, coordinates, coordinates), min_size=steps, max_size=steps)))
             for key in ids}
    return Motion(draw(st.text(max_size=8)), motor, poses)


@settings(max_examples=60, deadline=None)
@given(characters())
def test_generated_characters_round_trip(character):
    data = character_to_json(character)
    again = parse_character(data)
    assert_same_character(again, character)
    assert character_to_json(again) == data


@settings(max_examples=60, deadline=None)
@given(mechanisms())
def test_generated_mechanisms_round_trip(mechanism):
    data = mechanism_to_json(mechanism)
    again = parse_mechanism(data)
    assert_same_mechanism(again, mechanism)
    assert mechanism_to_json(again) == data


@settings(max_examples=60, deadline=None)
@given(motions())
def test_generated_motions_round_trip(motion):
    data = motion_to_json(motion)
    again = parse_motion(data)
    assert_same_motion(again, motion)
    assert motion_to_json(again) == data


def test_the_hardware_is_written_last_and_read_back():
    import dataclasses

    from chacra.hardware import Hardware

    thin = dataclasses.replace(small_mechanism(), hardware=Hardware(pin=2.0, hole=2.2, wall=2.5, thickness=3.0))
    document = json.loads(mechanism_to_json(thin))
    assert list(document)[-1] == "hardware"
    assert document["hardware"] == {"pin": 2.0, "hole": 2.2, "wall": 2.5, "rim": 1.5, "thickness": 3.0}
    assert_same_mechanism(parse_mechanism(mechanism_to_json(thin)), thin)
    assert "hardware" not in json.loads(mechanism_to_json(small_mechanism()))  # a file that does not say


@pytest.mark.parametrize(("hardware", "read"), [
    ({}, (3.0, 3.2, 2.0, 1.5, 4.0)),
    ({"pin": 2.5}, (2.5, 2.7, 2.0, 1.5, 4.0)),  # the hole follows the pin
    ({"pin": 2, "hole": 2.4, "thickness": 6}, (2.0, 2.4, 2.0, 1.5, 6.0)),
])
def test_the_hardware_keys_left_out_take_the_defaults(hardware, read):
    document = json.loads(mechanism_to_json(small_mechanism()))
    document["hardware"] = hardware
    found = parse_mechanism(json.dumps(document)).hardware
    assert (found.pin, found.hole, found.wall, found.rim, found.thickness) == pytest.approx(read)


@pytest.mark.parametrize(("hardware", "message"), [
    ({"pin": 3, "hole": 2}, "hardware.hole: must be larger than the pin (3 mm) to turn on it, got 2"),
    ({"pin": -1}, "hardware.pin: must be a positive number of mm (at most 1000), got -1.0"),
    ({"thickness": "4"}, "hardware.thickness: expected a number, got a string"),
    ("3 mm", "hardware: expected an object, got a string"),
])
def test_a_wrong_hardware_is_refused_naming_its_key(hardware, message):
    from chacra.errors import FormatError

    document = json.loads(mechanism_to_json(small_mechanism()))
    document["hardware"] = hardware
    with pytest.raises(FormatError) as raised:
        parse_mechanism(json.dumps(document), "bird.mechanism.json")
    assert str(raised.value) == f"bird.mechanism.json: {message}"


def test_the_limbs_out_of_phase_are_written_and_read_back():
    import dataclasses

    from chacra.errors import FormatError

    shifted = dataclasses.replace(small_mechanism(), out_of_phase=("crank",))
    document = json.loads(mechanism_to_json(shifted))
    assert document["out_of_phase"] == ["crank"]
    assert_same_mechanism(parse_mechanism(mechanism_to_json(shifted)), shifted)
    assert "out_of_phase" not in json.loads(mechanism_to_json(small_mechanism()))
    document["out_of_phase"] = ["wing"]
    with pytest.raises(FormatError) as raised:
        parse_mechanism(json.dumps(document), "bird.mechanism.json")
    assert str(raised.value).startswith("bird.mechanism.json: out_of_phase[0]: unknown body 'wing'")


def test_a_mechanisms_plane_below_the_back_is_refused():
    """Layers count from the back (the ground's 0): a negative one is a wrong file, named by its path."""
    from pathlib import Path

    from chacra.errors import FormatError

    example = Path(__file__).resolve().parent.parent / "data" / "spec-examples" / "two-links.mechanism.json"
    document = json.loads(example.read_bytes())
    document["bodies"][1]["layer"] = -1
    with pytest.raises(FormatError) as error:
        parse_mechanism(json.dumps(document).encode(), "m.mechanism.json")
    assert str(error.value) == "m.mechanism.json: bodies[1].layer: must be at least 0, got -1"
