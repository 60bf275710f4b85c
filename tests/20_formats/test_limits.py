"""The input limits of chacra.limits, enforced by the readers for every caller (issue 14)."""

import json
import math
import os
import time
from pathlib import Path

import pytest

from chacra import limits
from chacra.errors import FormatError
from chacra.formats import (
    load_character,
    parse_character,
    parse_mechanism,
    parse_motion,
    read_bytes,
)
from chacra.limits import check_seed, check_steps, text_problem

REPRO = Path(__file__).resolve().parent.parent / "data" / "repro"


def square(size=10.0, x=0.0):
    return [[x, 0.0], [x + size, 0.0], [x + size, size], [x, size]]


def character(**changes):
    document = {"format": "chacra-character", "version": 1, "name": "Box", "units": "mm", "root": "body",
                "components": [{"id": "body", "outline": square(100)}, {"id": "arm", "outline": square(20, 90)}],
                "connections": [{"parent": "body", "child": "arm"}],
                "poses": {"a": {}, "b": {"arm": {"rotation_deg": 10.0, "translation": [1.0, 2.0]}}}}
    document.update(changes)
    return document


def mechanism(**changes):
    document = {"format": "chacra-mechanism", "version": 1, "units": "mm", "character": "Box", "ground": "g",
                "bodies": [{"id": "g", "role": "ground", "pose_a": {"rotation_deg": 0, "translation": [0, 0]}},
                           {"id": "c", "role": "crank", "pose_a": {"rotation_deg": 0, "translation": [0, 0]}}],
                "joints": [{"id": "m", "body_a": "g", "point_a": [0, 0], "body_b": "c", "point_b": [0, 0]}],
                "gears": [], "motor": {"joint": "m"}}
    document.update(changes)
    return document


def refused(parse, document):
    with pytest.raises(FormatError) as caught:
        parse(json.dumps(document) if isinstance(document, dict) else document, "x.json")
    return str(caught.value)


# ------------------------------------------------------------ the repro files of issue 14


def test_a_huge_coordinate_is_refused_naming_it():
    message = str(pytest.raises(FormatError, load_character, REPRO / "huge-coordinates.chacra.json").value)
    assert message == (f"{REPRO / 'huge-coordinates.chacra.json'}: components[1].outline[0][0]: "
                       "a coordinate (mm) must be from -1e+06 to 1e+06, got 1e+308")


def test_a_lone_surrogate_in_a_name_is_refused_naming_the_field():
    message = str(pytest.raises(FormatError, load_character, REPRO / "lone-surrogate-name.chacra.json").value)
    assert message == (f"{REPRO / 'lone-surrogate-name.chacra.json'}: name: "
                       "text is not valid Unicode (a lone surrogate \\ud800 at character 0)")
    message.encode("utf-8")  # the message itself can be printed and sent


# ------------------------------------------------------------ coordinates, angles, ratios


def test_coordinates_up_to_the_limit_are_accepted():
    document = character()
    document["components"][0]["outline"] = [[-1e6, -1e6], [1e6, -1e6], [1e6, 1e6], [-1e6, 1e6]]
    parse_character(json.dumps(document))


@pytest.mark.parametrize(("edit", "path", "what", "value"), [
    (lambda d: d["components"][1]["outline"][2].__setitem__(1, -2e6), "components[1].outline[2][1]",
     "a coordinate (mm) must be from -1e+06 to 1e+06", "-2e+06"),
    (lambda d: d["connections"][0].__setitem__("parent_region", square(1e7)), "connections[0].parent_region[1][0]",
     "a coordinate (mm) must be from -1e+06 to 1e+06", "1e+07"),
    (lambda d: d["poses"]["b"]["arm"].__setitem__("translation", [0, 1e300]), "poses.b.arm.translation[1]",
     "a coordinate (mm) must be from -1e+06 to 1e+06", "1e+300"),
    (lambda d: d["poses"]["b"]["arm"].__setitem__("rotation_deg", 1e9), "poses.b.arm.rotation_deg",
     "an angle (degrees) must be from -1e+06 to 1e+06", "1e+09"),
])
def test_out_of_range_numbers_of_a_character(edit, path, what, value):
    document = character()
    edit(document)
    assert refused(parse_character, document) == f"x.json: {path}: {what}, got {value}"


def test_out_of_range_numbers_of_a_mechanism():
    document = mechanism()
    document["joints"][0]["point_b"] = [0, 5e6]
    assert refused(parse_mechanism, document) == (
        "x.json: joints[0].point_b[1]: a coordinate (mm) must be from -1e+06 to 1e+06, got 5e+06")
    document = mechanism(gears=[{"joint_a": "m", "joint_b": "m", "ratio": 1e5}])
    assert refused(parse_mechanism, document) == "x.json: gears[0].ratio: a gear ratio must be from -1000 to 1000, got 100000"


def test_out_of_range_numbers_of_a_motion():
    document = {"format": "chacra-motion", "version": 1, "mechanism": "m", "steps": 2, "motor_deg": [0, 180],
                "poses": {"c": [[0, 0, 0], [180, 3e6, 0]]}}
    assert refused(parse_motion, document) == "x.json: poses.c[1][0]: a coordinate (mm) must be from -1e+06 to 1e+06, got 3e+06"


# ------------------------------------------------------------ sizes


def test_too_many_vertices_in_one_outline():
    document = character()
    count = limits.MAX_POLYGON_VERTICES + 1
    document["components"][0]["outline"] = [[math.cos(t / count * 6.28), math.sin(t / count * 6.28)]
                                            for t in range(count)]
    assert refused(parse_character, document) == "x.json: components[0].outline: too many vertices: 20,001, at most 20,000"


def test_too_many_vertices_in_all():
    ring = [[100 * math.cos(t / 20000 * 6.28), 100 * math.sin(t / 20000 * 6.28)] for t in range(20000)]
    components = [{"id": f"p{i}", "outline": ring} for i in range(6)]
    document = character(components=components, root="p0", connections=[], poses={"a": {}, "b": {}})
    assert refused(parse_character, document) == (
        "x.json: components[5].outline: too many vertices in all: 120,000, at most 100,000")


def test_too_many_parts_are_refused_before_they_are_read():
    components = [{"id": f"p{i}", "outline": square()} for i in range(limits.MAX_COMPONENTS + 1)]
    document = character(components=components)
    assert refused(parse_character, document) == "x.json: components: too many components: 501, at most 500"


def test_too_many_steps_in_a_motion():
    document = {"format": "chacra-motion", "version": 1, "mechanism": "m", "steps": 10**12, "motor_deg": [],
                "poses": {}}
    assert refused(parse_motion, document) == "x.json: steps: too many steps: 1,000,000,000,000, at most 100,000"


# ------------------------------------------------------------ text


def test_lone_surrogates_anywhere_are_refused():
    document = character()
    document["components"][1]["id"] = "a\udfffrm"
    assert refused(parse_character, document) == (
        "x.json: components[1].id: text is not valid Unicode (a lone surrogate \\udfff at character 1)")
    document = character()
    document["poses"]["b"]["\ud83d"] = document["poses"]["b"].pop("arm")
    assert refused(parse_character, document) == (
        "x.json: poses.b: key '\\ud83d': text is not valid Unicode (a lone surrogate \\ud83d at character 0)")
    # the escaped form in the JSON text is what a file holds
    text = json.dumps(character(name="\ud800x"))
    assert "\\ud800" in text and "name: text is not valid Unicode" in refused(parse_character, text)


def test_real_non_ascii_text_is_fine():
    document = character(name="Dragón 龍 🐉")
    assert parse_character(json.dumps(document)).name == "Dragón 龍 🐉"
    assert parse_character(json.dumps(document, ensure_ascii=False).encode()).name == "Dragón 龍 🐉"


def test_text_problem():
    assert text_problem("plain") is None and text_problem("é🐉") is None
    assert text_problem("x\ud800") == "text is not valid Unicode (a lone surrogate \\ud800 at character 1)"
    assert text_problem("x" * (limits.MAX_TEXT_LENGTH + 1)).startswith("text is too long: 10,001 characters")


# ------------------------------------------------------------ options


def test_steps_and_seed_ranges():
    assert check_steps(1) == 1 and check_steps(100_000) == 100_000
    for bad in (0, -1, 100_001, 10**12, 2.5, True, "3"):
        with pytest.raises(FormatError, match="must be a whole number from 1 to 100,000"):
            check_steps(bad)
    assert check_seed(0) == 0 and check_seed(2**32 - 1) == 2**32 - 1
    for bad in (-1, 2**32, 1.0, None):
        with pytest.raises(FormatError, match="--seed: must be a whole number from 0 to 4294967295"):
            check_seed(bad)


# ------------------------------------------------------------ files that are not regular files


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes")
def test_a_named_pipe_is_refused_at_once(tmp_path):
    pipe = tmp_path / "pipe.chacra.json"
    os.mkfifo(pipe)
    started = time.perf_counter()
    with pytest.raises(FormatError) as caught:
        read_bytes(pipe)
    assert str(caught.value) == f"{pipe}: is a named pipe, not a regular file"
    assert time.perf_counter() - started < 1


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="a device file")
def test_a_device_is_refused():
    with pytest.raises(FormatError) as caught:
        read_bytes("/dev/zero")
    assert str(caught.value) == "/dev/zero: is a device, not a regular file"


def test_a_name_with_a_nul_is_refused():
    with pytest.raises(FormatError, match="not a valid file name"):
        read_bytes("a\x00b.json")


def test_the_python_api_refuses_too_many_steps():
    """simulate and verify allocate in proportion to the steps: 10**12 of them is refused, not attempted."""
    import numpy as np

    from chacra.examples.linkages import four_bar
    from chacra.kinematics import motor_angles, simulate

    assert len(motor_angles(np.int64(12))) == 12
    for steps in (10**12, 100_001):
        with pytest.raises(FormatError, match="^steps: must be a whole number from 1 to 100,000"):
            simulate(four_bar(20.0, 40.0, 30.0, 50.0), steps=steps)


def test_the_python_api_refuses_a_negative_seed():
    import chacra
    from chacra.examples import example

    with pytest.raises(FormatError, match="^seed: must be a whole number from 0 to 4294967295, got -1$"):
        chacra.design(example("nodding-bird"), seed=-1)
