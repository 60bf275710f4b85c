"""Tests of chacra.formats.reading: every refusal and its exact message."""

import copy
import json

import numpy as np
import pytest

from chacra.errors import FormatError
from chacra.formats.reading import (parse_any_document, parse_character, parse_document, parse_mechanism,
                                   parse_motion)
from chacra.geometry import Transform
from chacra.model import Character, Mechanism, Motion

SOURCE = "bird.chacra.json"
BOW_TIE = [[0, 0], [30, 0], [0, 10], [10, 10]]


@pytest.fixture(scope="module")
def character_example(shared_examples):
    return json.loads((shared_examples / "two-links.chacra.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def mechanism_example(shared_examples):
    return json.loads((shared_examples / "two-links.mechanism.json").read_text(encoding="utf-8"))


def motion_example():
    return {
        "format": "chacra-motion",
        "version": 1,
        "mechanism": "two-links",
        "steps": 3,
        "motor_deg": [0, 1.0, 2.0],
        "poses": {"C1": [[0, 40, 0], [1, 40, 0], [2.5, 40, 0.5]], "L01": [[0, 0, 0]] * 3},
    }


# ------------------------------------------------------------ edit helpers


def set_at(path, value):
    """An edit that sets the value at ``path`` (a tuple of keys and indices)."""

    def edit(document):
        *parents, last = path
        for key in parents:
            document = document[key]
        document[last] = value

    return edit


def rename_at(path, name):
    """An edit that moves the value at ``path`` under the key ``name`` (a typo in a key)."""

    def edit(document):
        *parents, last = path
        for key in parents:
            document = document[key]
        document[name] = document.pop(last)

    return edit


def delete_at(path):
    """An edit that removes the key or item at ``path``."""

    def edit(document):
        *parents, last = path
        for key in parents:
            document = document[key]
        del document[last]

    return edit


def append_at(path, value):
    """An edit that appends ``value`` to the list at ``path``."""

    def edit(document):
        for key in path:
            document = document[key]
        document.append(value)

    return edit


def refusal(parse, document, source=SOURCE):
    """The message of the FormatError that ``parse`` raises on ``document``."""
    data = document if isinstance(document, (bytes, str)) else json.dumps(document)
    with pytest.raises(FormatError) as caught:
        parse(data, source)
    return str(caught.value)


def edited(example, edit):
    document = copy.deepcopy(example)
    edit(document)
    return document


# ------------------------------------------------------------ valid input


def test_shared_character_parses(character_example):
    character = parse_character(json.dumps(character_example))
    assert isinstance(character, Character)
    assert character.name == "two-links"
    assert character.root == "C0"
    assert [component.id for component in character.components] == ["C0", "C1", "C2"]
    assert [(c.parent, c.child) for c in character.connections] == [("C0", "C1"), ("C1", "C2")]
    outline = character.components[0].outline
    assert outline.dtype == float and outline.shape == (4, 2)
    assert np.array_equal(outline[0], [-40.0, -30.0])
    assert character.pose_a["C1"] == Transform(0.0, (40.0, 0.0))
    assert character.pose_b["C2"].rotation_deg == -29.999999999999996
    assert character.connections[0].parent_region is None


def test_missing_poses_are_not_stored(character_example):
    character = parse_character(json.dumps(character_example))
    assert "C0" not in character.pose_a and "C0" not in character.pose_b
    assert character.transform("C0", "b") == Transform()


def test_shared_mechanism_parses(mechanism_example):
    mechanism = parse_mechanism(json.dumps(mechanism_example).encode("utf-8"))
    assert isinstance(mechanism, Mechanism)
    assert mechanism.ground == "C0" and mechanism.motor == "j1" and mechanism.character == "two-links"
    assert mechanism.gears == ()
    assert len(mechanism.bodies) == 8 and len(mechanism.joints) == 10
    crank = mechanism.body("crank01")
    assert crank.role == "motor_crank" and crank.outline is None and crank.layer is None
    assert crank.pose_b == Transform(-160.28564247068022, (-1.1600697726695512e-15, 0.0))
    joint = mechanism.joint("j0")
    assert joint.point_a.shape == (2,) and joint.point_a.dtype == float
    assert mechanism.body("C1").outline.shape == (4, 2)


def test_parse_document_returns_the_right_type(character_example, mechanism_example):
    assert isinstance(parse_document(json.dumps(character_example)), Character)
    assert isinstance(parse_document(json.dumps(mechanism_example)), Mechanism)


def test_motion_parses():
    motion = parse_motion(json.dumps(motion_example()))
    assert isinstance(motion, Motion)
    assert motion.steps == 3 and motion.mechanism == "two-links"
    assert motion.motor_deg.dtype == float and motion.motor_deg.shape == (3,)
    assert motion.poses["C1"].shape == (3, 3)
    assert np.array_equal(motion.poses["C1"][2], [2.5, 40.0, 0.5])


def test_unknown_keys_are_ignored(character_example):
    document = copy.deepcopy(character_example)
    document["author"] = {"anything": [1, "two"]}
    document["components"][0]["texture"] = "wood"
    document["poses"]["c"] = {"whatever": 1}
    assert parse_character(json.dumps(document)).components[0].id == "C0"


def test_optional_component_keys_are_read(character_example):
    document = copy.deepcopy(character_example)
    document["components"][1].update({"name": "Arm", "color": "#ff8800", "layer": 2})
    document["connections"][0]["child_region"] = [[0, -8], [10, -8], [10, 8], [0, 8]]
    character = parse_character(json.dumps(document))
    component = character.components[1]
    assert (component.name, component.color, component.layer) == ("Arm", "#ff8800", 2)
    assert character.connections[0].child_region.shape == (4, 2)


def test_integers_are_accepted_as_numbers(character_example):
    document = copy.deepcopy(character_example)
    document["poses"]["b"]["C1"] = {"rotation_deg": 25, "translation": [40, 0]}
    transform = parse_character(json.dumps(document)).pose_b["C1"]
    assert transform == Transform(25.0, (40.0, 0.0))
    assert isinstance(transform.rotation_deg, float)


def test_root_angles_are_compared_modulo_360(character_example):
    document = copy.deepcopy(character_example)
    document["poses"]["a"]["C0"] = {"rotation_deg": -180, "translation": [5, 5]}
    document["poses"]["b"]["C0"] = {"rotation_deg": 540, "translation": [5, 5]}
    assert parse_character(json.dumps(document)).pose_b["C0"].rotation_deg == 540.0


def test_a_byte_order_mark_is_accepted(character_example):
    data = b"\xef\xbb\xbf" + json.dumps(character_example).encode("utf-8")
    assert parse_character(data).root == "C0"


def test_non_component_bodies_need_no_outline_nor_pose_b(mechanism_example):
    document = copy.deepcopy(mechanism_example)
    del document["bodies"][4]["pose_b"]
    assert parse_mechanism(json.dumps(document)).body("L01").pose_b is None


def test_default_source_name():
    assert refusal(parse_character, "[]", source="<input>") == "<input>: expected a JSON object, got a list"
    with pytest.raises(FormatError, match="^<input>: "):
        parse_character("[]")


def test_format_error_fields(character_example):
    document = edited(character_example, set_at(("components", 2, "outline"), BOW_TIE))
    with pytest.raises(FormatError) as caught:
        parse_character(json.dumps(document), SOURCE)
    assert caught.value.source == SOURCE
    assert caught.value.path == "components[2].outline"
    assert caught.value.reason == "polygon intersects itself at (7.5, 7.5)"


# ------------------------------------------------------------ text and header


@pytest.mark.parametrize(
    ("data", "message"),
    [
        (b'{"format": "chacra-character",\n "version": 1,,}',
         "not valid JSON: expecting property name enclosed in double quotes at line 2, column 15"),
        (b'{"format": "chacra-character"', "not valid JSON: expecting ',' delimiter at line 1, column 30"),
        (b"\xff{}", "not UTF-8 text (invalid byte at position 0)"),
        (b"", "the document is empty, expected a JSON object"),
        (b"  \n", "the document is empty, expected a JSON object"),
        (b"[1, 2]", "expected a JSON object, got a list"),
        (b'"chacra"', "expected a JSON object, got a string"),
        (b"3", "expected a JSON object, got a number"),
        (b"null", "expected a JSON object, got null"),
        (b"[" * 100000 + b"]" * 100000, "not valid JSON: nested too deeply"),
        (b"{}", "missing key 'format'"),
        (b'{"format": "chacra-character"}', "missing key 'version'"),
        (b'{"format": "chacra-mechanism", "version": 1}',
         "format: expected 'chacra-character', got 'chacra-mechanism'"),
        (b'{"format": 3, "version": 1}', "format: expected 'chacra-character', got 3"),
        (b'{"format": "chacra-character", "version": 2}', "version: only version 1 is supported, got 2"),
        (b'{"format": "chacra-character", "version": "1"}', "version: only version 1 is supported, got '1'"),
        (b'{"format": "chacra-character", "version": true}', "version: only version 1 is supported, got true"),
        (b'{"format": "chacra-character", "version": 1.0}', "version: only version 1 is supported, got 1.0"),
    ],
)
def test_text_and_header_refusals(data, message):
    assert refusal(parse_character, data) == f"{SOURCE}: {message}"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('{"format": "chacra-character", "version": 1, "x": NaN}', "x: NaN and infinite numbers are not allowed"),
        ('{"format": "chacra-character", "version": 1, "x": [-Infinity]}',
         "x[0]: NaN and infinite numbers are not allowed"),
        ('{"format": "chacra-character", "version": 1, "x": {"y": 1e999}}',
         "x.y: NaN and infinite numbers are not allowed"),
        ('{"format": "chacra-character", "version": 1, "x": 1' + "0" * 400 + "}", "x: number is too large"),
    ],
)
def test_non_finite_numbers_are_refused_anywhere(text, message):
    assert refusal(parse_character, text) == f"{SOURCE}: {message}"


def test_nan_in_an_outline_names_its_path(character_example):
    document = edited(character_example, set_at(("components", 0, "outline", 0, 0), float("nan")))
    text = json.dumps(document)
    assert "NaN" in text
    assert refusal(parse_character, text) == (
        f"{SOURCE}: components[0].outline[0][0]: NaN and infinite numbers are not allowed"
    )


def test_overflowing_number_in_a_pose(character_example):
    text = json.dumps(character_example).replace('"rotation_deg": 25.0', '"rotation_deg": 1e999')
    assert refusal(parse_character, text) == (
        f"{SOURCE}: poses.b.C1.rotation_deg: NaN and infinite numbers are not allowed"
    )


# ------------------------------------------------------------ character

CHARACTER_CASES = [
    (delete_at(("name",)), "missing key 'name'"),
    (delete_at(("root",)), "missing key 'root'"),
    (delete_at(("poses", "b")), "poses: missing key 'b'"),
    (delete_at(("components", 2, "outline")), "components[2]: missing key 'outline'"),
    (rename_at(("components", 2, "outline"), "outlin"),
     "components[2]: missing key 'outline' (is 'outlin' a misspelling of it?)"),
    (rename_at(("poses", "b", "C1", "translation"), "Translation"),
     "poses.b.C1: missing key 'translation' (is 'Translation' a misspelling of it?)"),
    (rename_at(("root",), "roots"), "missing key 'root' (is 'roots' a misspelling of it?)"),
    (delete_at(("poses", "b", "C1", "translation")), "poses.b.C1: missing key 'translation'"),
    (set_at(("units",), "cm"), "units: only 'mm' is supported, got 'cm'"),
    (set_at(("name",), 7), "name: expected a string, got 7"),
    (set_at(("components",), {}), "components: expected a list, got an object"),
    (set_at(("poses", "a"), []), "poses.a: expected an object, got a list"),
    (set_at(("components", 0), "C0"), "components[0]: expected an object, got a string"),
    (set_at(("components", 0, "id"), None), "components[0].id: expected a string, got null"),
    (set_at(("components", 0, "outline", 1, 0), "12"),
     "components[0].outline[1][0]: expected a number, got a string"),
    (set_at(("components", 0, "outline", 1, 0), True),
     "components[0].outline[1][0]: expected a number, got a boolean"),
    (set_at(("components", 0, "outline", 1), [1, 2, 3]),
     "components[0].outline[1]: expected a list of 2 numbers, got 3 items"),
    (set_at(("components", 0, "outline", 1), 5),
     "components[0].outline[1]: expected a list of 2 numbers, got a number"),
    (set_at(("poses", "b", "C1", "translation"), "40, 0"),
     "poses.b.C1.translation: expected a list of 2 numbers, got a string"),
    (set_at(("poses", "b", "C1", "rotation_deg"), "25"),
     "poses.b.C1.rotation_deg: expected a number, got a string"),
    (set_at(("components", 0, "layer"), "3"), "components[0].layer: expected a whole number, got a string"),
    (set_at(("components", 0, "layer"), 1.5), "components[0].layer: expected a whole number, got 1.5"),
    (set_at(("components", 0, "layer"), False), "components[0].layer: expected a whole number, got a boolean"),
    (set_at(("components", 0, "color"), [255, 0, 0]), "components[0].color: expected a string, got a list"),
    (set_at(("components", 1, "id"), ""), "components[1].id: an id must not be empty"),
    (set_at(("components", 2, "id"), "C1"), "components[2].id: duplicate id 'C1' (also used by components[1])"),
    (set_at(("components", 1, "outline"), [[0, 0], [1, 0]]),
     "components[1].outline: a polygon needs at least 3 vertices, got 2"),
    (set_at(("components", 1, "outline"), [[0, 0], [1, 1], [2, 2]]), "components[1].outline: polygon has zero area"),
    (set_at(("components", 2, "outline"), BOW_TIE), "components[2].outline: polygon intersects itself at (7.5, 7.5)"),
    (set_at(("root",), "C9"), "root: unknown component 'C9'"),
    (set_at(("connections", 1, "parent"), "wing"), "connections[1].parent: unknown component 'wing'"),
    (set_at(("connections", 1, "child"), "wing"), "connections[1].child: unknown component 'wing'"),
    (set_at(("connections", 1), {"parent": "C1", "child": "C1"}), "connections[1]: connection from 'C1' to itself"),
    (append_at(("connections",), {"parent": "C2", "child": "C0"}),
     "connections[2].child: the root 'C0' cannot be a child: it is fixed to the world"),
    (append_at(("connections",), {"parent": "C0", "child": "C2"}),
     "connections[2].child: second parent for 'C2': 'C0' here and 'C1' in connections[1]"),
    (delete_at(("connections", 1)),
     "components[2]: component 'C2' is not connected to the root 'C0' (no connection has it as child)"),
    (set_at(("connections",), [{"parent": "C2", "child": "C1"}, {"parent": "C1", "child": "C2"}]),
     "connections[1]: the connections form a cycle (C2 -> C1 -> C2) that the root 'C0' does not reach"),
    (set_at(("connections", 0, "parent_region"), BOW_TIE),
     "connections[0].parent_region: polygon intersects itself at (7.5, 7.5)"),
    (set_at(("connections", 1, "child_region"), [[0, 0], [5, 5]]),
     "connections[1].child_region: a polygon needs at least 3 vertices, got 2"),
    (set_at(("connections", 0, "parent_region"), "here"),
     "connections[0].parent_region: expected a list, got a string"),
    (set_at(("poses", "b", "boom"), {"rotation_deg": 25, "translation": [0, 0]}),
     "poses.b.boom: unknown component 'boom'"),
    (set_at(("poses", "b", "C0"), {"rotation_deg": 10, "translation": [0, 0]}),
     "poses.b.C0: the root 'C0' must not move: its pose a and pose b differ"),
    (set_at(("poses", "a", "C0"), {"rotation_deg": 0, "translation": [0, 0.001]}),
     "poses.a.C0: the root 'C0' must not move: its pose a and pose b differ"),
]


@pytest.mark.parametrize(("edit", "message"), CHARACTER_CASES)
def test_character_refusals(character_example, edit, message):
    document = edited(character_example, edit)
    assert refusal(parse_character, document) == f"{SOURCE}: {message}"


def test_orphan_far_from_the_root_is_named(character_example):
    document = copy.deepcopy(character_example)
    document["components"].append({"id": "C3", "outline": [[0, 0], [1, 0], [1, 1]]})
    document["connections"] = [{"parent": "C0", "child": "C1"}, {"parent": "C3", "child": "C2"}]
    assert refusal(parse_character, document) == (
        f"{SOURCE}: components[3]: component 'C3' is not connected to the root 'C0' (no connection has it as child)"
    )


# ------------------------------------------------------------ mechanism

MECHANISM_CASES = [
    (set_at(("units",), "inch"), "units: only 'mm' is supported, got 'inch'"),
    (delete_at(("motor",)), "missing key 'motor'"),
    (delete_at(("motor", "joint")), "motor: missing key 'joint'"),
    (delete_at(("bodies", 0, "pose_b")), "bodies[0]: missing key 'pose_b'"),
    (delete_at(("bodies", 1, "outline")), "bodies[1]: missing key 'outline'"),
    (set_at(("bodies", 1, "outline"), None), "bodies[1]: a component needs 'outline', got null"),
    (delete_at(("bodies", 3, "pose_a")), "bodies[3]: missing key 'pose_a'"),
    (delete_at(("bodies", 3, "role")), "bodies[3]: missing key 'role'"),
    (set_at(("bodies", 3, "layer"), 1.0), "bodies[3].layer: expected a whole number, got 1.0"),
    (set_at(("bodies", 3, "pose_a", "translation"), [1]),
     "bodies[3].pose_a.translation: expected a list of 2 numbers, got 1 item"),
    (set_at(("bodies", 4, "id"), "crank01"), "bodies[4].id: duplicate id 'crank01' (also used by bodies[3])"),
    (set_at(("bodies", 4, "id"), ""), "bodies[4].id: an id must not be empty"),
    (set_at(("bodies", 3, "outline"), [[0, 0], [1, 0]]),
     "bodies[3].outline: a polygon needs at least 3 vertices, got 2"),
    (set_at(("bodies", 0, "outline"), BOW_TIE), "bodies[0].outline: polygon intersects itself at (7.5, 7.5)"),
    (set_at(("ground",), "base"), "ground: unknown body 'base'"),
    (set_at(("joints", 3, "id"), "j1"), "joints[3].id: duplicate id 'j1' (also used by joints[1])"),
    (set_at(("joints", 0, "id"), ""), "joints[0].id: an id must not be empty"),
    (set_at(("joints", 0, "body_a"), "C9"), "joints[0].body_a: unknown body 'C9'"),
    (set_at(("joints", 2, "body_b"), "L99"), "joints[2].body_b: unknown body 'L99'"),
    (set_at(("joints", 0, "body_b"), "C0"), "joints[0]: joint 'j0' joins body 'C0' to itself"),
    (set_at(("joints", 0, "point_b"), [0, 0, 0]), "joints[0].point_b: expected a list of 2 numbers, got 3 items"),
    (set_at(("gears",), [{"joint_a": "j0", "joint_b": "j9", "ratio": -1},
                         {"joint_a": "jx", "joint_b": "j0", "ratio": 1}]),
     "gears[1].joint_a: unknown joint 'jx'"),
    (set_at(("gears",), [{"joint_a": "j0", "joint_b": "j99", "ratio": -1}]), "gears[0].joint_b: unknown joint 'j99'"),
    (set_at(("gears",), [{"joint_a": "j0", "joint_b": "j9", "ratio": 0}]),
     "gears[0].ratio: a gear ratio must not be 0"),
    (set_at(("gears",), [{"joint_a": "j0", "joint_b": "j9", "ratio": "2"}]),
     "gears[0].ratio: expected a number, got a string"),
    (set_at(("gears",), [{"joint_a": "j0", "joint_b": "j9"}]), "gears[0]: missing key 'ratio'"),
    (set_at(("gears",), {}), "gears: expected a list, got an object"),
    (set_at(("motor", "joint"), "j99"), "motor.joint: unknown joint 'j99'"),
    (set_at(("motor", "joint"), "j3"),
     "motor.joint: the motor joint 'j3' must hold the ground 'C0' (it joins 'L01' and 'C1')"),
    (set_at(("motor",), "j1"), "motor: expected an object, got a string"),
]


@pytest.mark.parametrize(("edit", "message"), MECHANISM_CASES)
def test_mechanism_refusals(mechanism_example, edit, message):
    document = edited(mechanism_example, edit)
    assert refusal(parse_mechanism, document) == f"{SOURCE}: {message}"


def test_mechanism_header(character_example):
    assert refusal(parse_mechanism, character_example) == (
        f"{SOURCE}: format: expected 'chacra-mechanism', got 'chacra-character'"
    )


def test_gears_are_read(mechanism_example):
    document = copy.deepcopy(mechanism_example)
    document["gears"] = [{"joint_a": "j0", "joint_b": "j9", "ratio": -2}]
    gear = parse_mechanism(json.dumps(document)).gears[0]
    assert (gear.joint_a, gear.joint_b, gear.ratio) == ("j0", "j9", -2.0)
    assert isinstance(gear.ratio, float)


# ------------------------------------------------------------ motion

MOTION_CASES = [
    (set_at(("format",), "chacra-mechanism"), "format: expected 'chacra-motion', got 'chacra-mechanism'"),
    (set_at(("steps",), 0), "steps: must be greater than 0, got 0"),
    (set_at(("steps",), 3.0), "steps: expected a whole number, got 3.0"),
    (delete_at(("mechanism",)), "missing key 'mechanism'"),
    (set_at(("motor_deg",), [0, 1]), "motor_deg: expected 3 values (one per step), got 2"),
    (set_at(("motor_deg", 1), None), "motor_deg[1]: expected a number, got null"),
    (set_at(("poses", "C1"), [[0, 40, 0], [1, 40, 0]]), "poses.C1: expected 3 rows (one per step), got 2"),
    (set_at(("poses", "C1", 1), [1, 40]), "poses.C1[1]: expected a list of 3 numbers, got 2 items"),
    (set_at(("poses", "C1", 1, 2), "0"), "poses.C1[1][2]: expected a number, got a string"),
    (set_at(("poses",), []), "poses: expected an object, got a list"),
]


@pytest.mark.parametrize(("edit", "message"), MOTION_CASES)
def test_motion_refusals(edit, message):
    document = edited(motion_example(), edit)
    assert refusal(parse_motion, document) == f"{SOURCE}: {message}"


# ------------------------------------------------------------ dispatch


@pytest.mark.parametrize(
    ("document", "message"),
    [
        ({"version": 1}, "missing key 'format'"),
        ({"format": "chacra-motion", "version": 1},
         "format: expected 'chacra-character' or 'chacra-mechanism', got 'chacra-motion'"),
        ({"format": "svg", "version": 1}, "format: expected 'chacra-character' or 'chacra-mechanism', got 'svg'"),
        ({"format": ["chacra-character"], "version": 1},
         "format: expected 'chacra-character' or 'chacra-mechanism', got [\"chacra-character\"]"),
        ([], "expected a JSON object, got a list"),
    ],
)
def test_parse_document_refusals(document, message):
    assert refusal(parse_document, document) == f"{SOURCE}: {message}"


def test_parse_document_checks_the_document(mechanism_example):
    document = edited(mechanism_example, set_at(("ground",), "base"))
    assert refusal(parse_document, document) == f"{SOURCE}: ground: unknown body 'base'"


def test_long_values_are_cut_in_messages():
    text = json.dumps({"format": "x" * 100, "version": 1})
    assert refusal(parse_document, text) == (
        f"{SOURCE}: format: expected 'chacra-character' or 'chacra-mechanism', got '{'x' * 36}..."
    )


def test_parse_any_document_reads_every_format(character_example, mechanism_example):
    assert isinstance(parse_any_document(json.dumps(character_example)), Character)
    assert isinstance(parse_any_document(json.dumps(mechanism_example)), Mechanism)
    assert isinstance(parse_any_document(json.dumps(motion_example())), Motion)


@pytest.mark.parametrize(
    ("document", "message"),
    [
        ({"version": 1}, "missing key 'format'"),
        ({"format": "svg", "version": 1},
         "format: expected 'chacra-character', 'chacra-mechanism' or 'chacra-motion', got 'svg'"),
        ({"format": "chacra-motion", "version": 1}, "missing key 'mechanism'"),
        ([], "expected a JSON object, got a list"),
    ],
)
def test_parse_any_document_refusals(document, message):
    assert refusal(parse_any_document, document) == f"{SOURCE}: {message}"
