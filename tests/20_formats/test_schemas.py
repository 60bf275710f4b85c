"""Tests of chacra.formats.schemas: generated and shipped JSON Schemas."""

import json

import pytest

from chacra.formats.schemas import DRAFT, SCHEMA_KINDS, schema, schema_file_name, shipped_schema, write_schema_files

jsonschema = pytest.importorskip("jsonschema")

IDENTITY = {"rotation_deg": 0, "translation": [0, 0]}


def keys_anywhere(value):
    """Every key of every object nested in ``value``."""
    if isinstance(value, dict):
        for key, item in value.items():
            yield key
            yield from keys_anywhere(item)
    elif isinstance(value, list):
        for item in value:
            yield from keys_anywhere(item)


def validator(kind):
    return jsonschema.Draft202012Validator(schema(kind))


def test_three_kinds():
    assert SCHEMA_KINDS == ("character", "mechanism", "motion")


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_shipped_files_are_current(kind):
    assert shipped_schema(kind) == schema(kind), "run chacra.formats.schemas.write_schema_files()"


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_schema_header(kind):
    generated = schema(kind)
    assert generated["$schema"] == DRAFT
    assert generated["title"] == f"chacra {kind}, version 1"
    assert generated["type"] == "object"
    assert "$id" not in set(keys_anywhere(generated))
    jsonschema.Draft202012Validator.check_schema(generated)


def test_schema_is_a_fresh_copy():
    schema("motion")["title"] = "changed"
    assert schema("motion")["title"] == "chacra motion, version 1"


def test_unknown_kind():
    with pytest.raises(ValueError, match="unknown schema kind 'svg'"):
        schema("svg")


@pytest.mark.parametrize(
    ("kind", "file_name"),
    [("character", "two-links.chacra.json"), ("mechanism", "two-links.mechanism.json")],
)
def test_shared_examples_are_valid(shared_examples, kind, file_name):
    document = json.loads((shared_examples / file_name).read_text(encoding="utf-8"))
    validator(kind).validate(document)


def test_mechanism_schema_requires_what_a_component_needs(shared_examples):
    document = json.loads((shared_examples / "two-links.mechanism.json").read_text(encoding="utf-8"))
    del document["bodies"][0]["outline"]
    assert not validator("mechanism").is_valid(document)
    del document["bodies"][3]["pose_b"]
    document["bodies"][0]["outline"] = [[0, 0], [1, 0], [1, 1]]
    assert validator("mechanism").is_valid(document)


def test_character_schema_refuses_wrong_shapes(shared_examples):
    document = json.loads((shared_examples / "two-links.chacra.json").read_text(encoding="utf-8"))
    check = validator("character")
    for key, value in [("version", 2), ("units", "cm"), ("root", 3)]:
        assert not check.is_valid({**document, key: value})
    broken = json.loads(json.dumps(document))
    broken["components"][0]["outline"][0] = [1, 2, 3]
    assert not check.is_valid(broken)
    broken["components"][0]["outline"] = [[0, 0], [1, 1]]
    assert not check.is_valid(broken)


def test_motion_schema():
    document = {"format": "chacra-motion", "version": 1, "mechanism": "m", "steps": 1,
                "motor_deg": [0.0], "poses": {"b": [[0, 1, 2]]}}
    assert validator("motion").is_valid(document)
    assert not validator("motion").is_valid({**document, "steps": 0})
    assert not validator("motion").is_valid({**document, "poses": {"b": [[0, 1]]}})


def test_write_schema_files(tmp_path):
    written = write_schema_files(tmp_path)
    assert [path.name for path in written] == [schema_file_name(kind) for kind in SCHEMA_KINDS]
    for kind, path in zip(SCHEMA_KINDS, written):
        assert json.loads(path.read_text(encoding="utf-8")) == schema(kind)
