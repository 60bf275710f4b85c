"""docs/formats.md stays true to the code: its examples are valid files, it names every key of the schemas."""

import json
import re
from pathlib import Path

import jsonschema
import pytest

from chacra.formats import parse_any_document, shipped_schema
from chacra.formats.schemas import SCHEMA_KINDS

FORMATS = Path(__file__).resolve().parent.parent / "docs" / "formats.md"
KIND_OF_FORMAT = {"chacra-character": "character", "chacra-mechanism": "mechanism", "chacra-motion": "motion"}


def examples() -> list[dict]:
    """The examples of the three file formats (the analysis output, which has no ``format`` key, is not a file)."""
    blocks = re.findall(r"```json\n(.*?)```", FORMATS.read_text(encoding="utf-8"), re.S)
    return [example for example in map(json.loads, blocks) if example.get("format") in KIND_OF_FORMAT]


def test_there_is_an_example_of_every_file():
    assert sorted(KIND_OF_FORMAT[example["format"]] for example in examples()) == sorted(SCHEMA_KINDS)


@pytest.mark.parametrize("example", examples(), ids=lambda example: example["format"])
def test_each_example_is_a_valid_file(example):
    jsonschema.validate(example, shipped_schema(KIND_OF_FORMAT[example["format"]]))
    parse_any_document(json.dumps(example), "docs/formats.md")


def _keys(schema: dict) -> set[str]:
    keys = set(schema.get("properties", {}))
    for definition in schema.get("$defs", {}).values():
        keys |= _keys(definition)
    return keys


@pytest.mark.parametrize("kind", SCHEMA_KINDS)
def test_every_key_of_the_schema_is_described(kind):
    text = FORMATS.read_text(encoding="utf-8")
    assert sorted(key for key in _keys(shipped_schema(kind)) if f"`{key}`" not in text) == []
