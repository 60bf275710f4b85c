"""The chacra file formats: parse, check, write and describe them.

Character (``*.chacra.json``), mechanism (``*.mechanism.json``) and motion
(``*.motion.json``) documents, version 1, as specified in ``docs/formats.md`` of the repository.
Every refusal is a :class:`chacra.errors.FormatError`.
"""

from chacra.formats.files import (
    load,
    load_any,
    load_character,
    load_mechanism,
    load_motion,
    read_bytes,
    save,
    write_atomic,
)
from chacra.formats.reading import (
    parse_any_document,
    check_designable,
    check_regions,
    check_size,
    parse_character,
    parse_document,
    parse_mechanism,
    parse_motion,
)
from chacra.formats.schemas import schema, shipped_schema, write_schema_files
from chacra.formats.writing import character_to_json, mechanism_to_json, motion_to_json, to_json

__all__ = [
    "check_designable",
    "check_regions",
    "check_size",
    "parse_character",
    "parse_mechanism",
    "parse_motion",
    "parse_document",
    "parse_any_document",
    "character_to_json",
    "mechanism_to_json",
    "motion_to_json",
    "to_json",
    "schema",
    "shipped_schema",
    "write_schema_files",
    "read_bytes",
    "load",
    "load_any",
    "load_character",
    "load_mechanism",
    "load_motion",
    "save",
    "write_atomic",
]
