"""The designer's document: a character that may still have parts not yet connected.

While a person sketches, a part exists before it is connected to anything, so
the document in the page is a character in the ``chacra-character`` format
whose connection tree may not yet reach every part. A character file must
reach every part (see the format specification), so such a draft is written
as a valid character made of the connected parts, plus the other parts under
an extra key (readers ignore keys they do not know)::

    "designer": {"unconnected": {"components": [...], "connections": [...],
                                 "poses": {"a": {...}, "b": {...}}}}

Everything is checked with the command line's reader,
:func:`chacra.formats.parse_character`: the whole draft once with a stand-in
root that holds the loose parts (so that the error paths name the draft's own
indices), then the connected character itself.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

from chacra.app.designer.options import read_options
from chacra.errors import FormatError
from chacra.formats import character_to_json, parse_character
from chacra.model import Character

__all__ = ["Draft", "draft_options", "parse_draft", "draft_file_bytes", "draft_from_file", "decode_json"]

#: Key of the designer's extension in a character file.
EXTENSION = "designer"
#: The stand-in root that holds the loose parts while a draft is checked.
_STAND_IN = "\u2063designer-root"
_STAND_IN_OUTLINE = [[-1e6, -1e6], [1e6, -1e6], [0.0, 1e6]]


@dataclass(frozen=True, eq=False)
class Draft:
    """A checked designer document.

    Attributes
    ----------
    character : Character or None
        The parts reached from the root and their connections; None when the
        draft has no part at all.
    unconnected : tuple of str
        Ids of the parts that the root does not reach yet.
    document : dict
        The whole draft, normalised (the writer's number format), as the page holds it.
    whole : Character or None
        Every part and connection of the draft, the loose ones too (its root is
        the draft's root, but its tree may not reach every part): what the
        per-connection feedback looks at. None when the draft has no part.
    """

    character: Character | None
    unconnected: tuple[str, ...]
    document: dict[str, Any]
    whole: Character | None = None

    @property
    def complete(self) -> bool:
        return self.character is not None and not self.unconnected


def decode_json(data: bytes | str | dict, source: str) -> dict[str, Any]:
    """The JSON object in ``data``; invalid text is refused with the reader's own message."""
    if isinstance(data, dict):
        return data
    try:
        document = json.loads(data)
    except (ValueError, RecursionError):
        parse_character(data, source)  # raises the reader's message for this text
        raise FormatError(source, "", "not valid JSON") from None
    if not isinstance(document, dict):
        parse_character(data, source)
        raise FormatError(source, "", "expected a JSON object")
    return document


def _well_formed(document: dict[str, Any]) -> bool:
    """Whether the tree can be walked (else the reader is left to name the fault)."""
    components, connections = document.get("components"), document.get("connections")
    if not isinstance(components, list) or not isinstance(connections, list):
        return False
    if not all(isinstance(c, dict) and isinstance(c.get("id"), str) for c in components):
        return False
    return all(isinstance(c, dict) and isinstance(c.get("parent"), str) and isinstance(c.get("child"), str)
               for c in connections)


def _reached(document: dict[str, Any]) -> set[str]:
    root = document.get("root")
    children: dict[str, list[str]] = {}
    for connection in document["connections"]:
        children.setdefault(connection["parent"], []).append(connection["child"])
    reached, pending = {root}, [root]
    while pending:
        for child in children.get(pending.pop(), []):
            if child not in reached:
                reached.add(child)
                pending.append(child)
    return reached


def _empty(document: dict[str, Any]) -> bool:
    return isinstance(document.get("components"), list) and not document["components"]


def draft_options(document: dict[str, Any], source: str) -> dict[str, Any] | None:
    """The Build options kept in the document (``designer.options``), checked; None when it keeps none."""
    extension = document.get(EXTENSION)
    if not isinstance(extension, dict) or extension.get("options") is None:
        return None
    return read_options(extension["options"], f"{source}: {EXTENSION}.options")


def _with_options(shown: dict[str, Any], options: dict[str, Any] | None) -> dict[str, Any]:
    if options is None:
        return shown
    return {**shown, EXTENSION: {"options": options}}


def parse_draft(data: bytes | str | dict, source: str = "<input>", normalise: bool = True) -> Draft:
    """Check a designer document (and its Build options) and split it into the connected character and loose parts."""
    document = decode_json(data, source)
    options = draft_options(document, source)
    draft = _parse_draft(document, source, normalise)
    if options is None or draft.document is document:
        return draft
    return Draft(draft.character, draft.unconnected, _with_options(draft.document, options), draft.whole)


def _parse_draft(data: bytes | str | dict, source: str = "<input>", normalise: bool = True) -> Draft:
    """Check a designer document and split it into the connected character and the loose parts.

    With ``normalise=False`` the checks are the same but ``Draft.document`` is the
    document as given (not rewritten in the writer's format): what live feedback
    while dragging needs, a little faster.

    Raises
    ------
    FormatError
        With the reader's message when anything in the draft is invalid.
    """
    document = decode_json(data, source)
    if _empty(document):
        return _empty_draft(document, source)
    if not _well_formed(document) or not isinstance(document.get("root"), str):
        character = parse_character(_dumps(document, source), source)  # the reader names the fault
        return Draft(character, (), _written(character) if normalise else document, character)
    reached = _reached(document)
    ids = [component["id"] for component in document["components"]]
    loose = [identifier for identifier in ids if identifier not in reached]
    if not loose:
        character = parse_character(_dumps(document, source), source)
        return Draft(character, (), _written(character) if normalise else document, character)
    whole = _check_whole(document, ids, source)
    connected = _subset(document, reached)
    character = parse_character(_dumps(connected, source), source)
    shown = _normalised(whole, document["root"]) if normalise else document
    return Draft(character, tuple(loose), shown, _without_stand_in(whole, document["root"]))


def _written(character: Character) -> dict[str, Any]:
    return json.loads(character_to_json(character))


def _dumps(document: dict[str, Any], source: str) -> str:
    """The document as JSON text for the reader (NaN and infinities are written so that the reader names them)."""
    try:
        return json.dumps(document)
    except (TypeError, ValueError, RecursionError):
        raise FormatError(source, "", "not valid JSON: the document cannot be encoded") from None


def _without_stand_in(whole: Character, root: str) -> Character:
    """The checked whole draft with its stand-in root taken out again."""
    return Character(whole.name, root, tuple(c for c in whole.components if c.id != _STAND_IN),
                     tuple(c for c in whole.connections if c.parent != _STAND_IN),
                     {k: v for k, v in whole.pose_a.items() if k != _STAND_IN},
                     {k: v for k, v in whole.pose_b.items() if k != _STAND_IN})


def _empty_draft(document: dict[str, Any], source: str) -> Draft:
    """A draft with no part yet: only its name and header are checked."""
    name = document.get("name", "Untitled")
    if not isinstance(name, str):
        raise FormatError(source, "name", "expected a string")
    if document.get("format") != "chacra-character":
        raise FormatError(source, "format", "expected 'chacra-character'")
    if document.get("version") != 1 or isinstance(document.get("version"), bool):
        raise FormatError(source, "version", "only version 1 is supported")
    return Draft(None, (), {"format": "chacra-character", "version": 1, "name": name, "units": "mm",
                            "root": None, "components": [], "connections": [], "poses": {"a": {}, "b": {}}})


def _check_whole(document: dict[str, Any], ids: list[str], source: str) -> Character:
    """Check every part of the draft with the reader, the loose parts held by a stand-in root."""
    root = document["root"]
    if root not in ids:
        raise FormatError(source, "root", f"unknown component '{root}'")
    for index, connection in enumerate(document["connections"]):
        if connection["parent"] == connection["child"]:
            raise FormatError(source, f"connections[{index}]", f"connection from '{connection['parent']}' to itself")
        if connection["child"] == root:
            raise FormatError(source, f"connections[{index}].child",
                              f"the root '{root}' cannot be a child: it is fixed to the world")
    whole = _with_stand_in(document)
    try:
        return parse_character(_dumps(whole, source), source)
    except FormatError as error:
        raise FormatError(error.source, error.path, error.reason.replace(_STAND_IN, root)) from None


def _subset(document: dict[str, Any], keep: set[str]) -> dict[str, Any]:
    """The draft restricted to the parts in ``keep`` (and the connections between them)."""
    poses = document.get("poses") if isinstance(document.get("poses"), dict) else {}
    subset = dict(document)
    subset["components"] = [c for c in document["components"] if c["id"] in keep]
    subset["connections"] = [c for c in document["connections"] if c["child"] in keep and c["parent"] in keep]
    subset["poses"] = {pose: {k: v for k, v in (poses.get(pose) or {}).items() if k in keep}
                       for pose in ("a", "b")}
    return subset


def _normalised(whole: Character, root: str) -> dict[str, Any]:
    """The whole draft (checked, with its stand-in root) in the writer's format, without the stand-in."""
    normal = json.loads(character_to_json(whole))
    normal["root"] = root
    normal["components"] = [c for c in normal["components"] if c["id"] != _STAND_IN]
    normal["connections"] = [c for c in normal["connections"] if c["parent"] != _STAND_IN]
    for pose in ("a", "b"):
        normal["poses"][pose].pop(_STAND_IN, None)
    return normal


def _with_stand_in(document: dict[str, Any]) -> dict[str, Any]:
    root = document["root"]
    parented = {connection["child"] for connection in document["connections"]}
    tops = [c["id"] for c in document["components"] if c["id"] != root and c["id"] not in parented]
    whole = dict(document)
    whole["root"] = _STAND_IN
    whole["components"] = list(document["components"]) + [{"id": _STAND_IN, "outline": _STAND_IN_OUTLINE}]
    whole["connections"] = list(document["connections"]) + [
        {"parent": _STAND_IN, "child": top} for top in [root] + tops]
    return whole


def draft_file_bytes(draft: Draft) -> bytes:
    """The draft as a character file: the connected character, the loose parts under ``designer``.

    Raises
    ------
    FormatError
        When the draft has no part yet (there is no character to write).
    """
    if draft.character is None:
        raise FormatError(draft.document.get("name") or "<input>", "components",
                          "nothing to save yet: draw a part first")
    text = character_to_json(draft.character)
    options = draft.document.get(EXTENSION, {}).get("options")
    if not draft.unconnected and options is None:
        return text
    document = json.loads(text)
    extension: dict[str, Any] = {}
    if options is not None:
        extension["options"] = options
    if draft.unconnected:
        loose = set(draft.unconnected)
        whole = draft.document
        extension["unconnected"] = {
            "components": [c for c in whole["components"] if c["id"] in loose],
            "connections": [c for c in whole["connections"] if c["child"] in loose],
            "poses": {pose: {k: v for k, v in whole["poses"][pose].items() if k in loose} for pose in ("a", "b")},
        }
    document[EXTENSION] = extension
    return json.dumps(document, indent=1, ensure_ascii=False).encode("utf-8")


def draft_from_file(data: bytes | str, source: str) -> Draft:
    """Read a character file, putting back the loose parts that the designer kept beside it.

    The file itself must be a valid character (it is checked first, as the
    command line would); the ``designer`` extension is then merged and the
    whole draft checked again.
    """
    parse_character(data, source)
    document = decode_json(data, source)
    extension = document.get(EXTENSION)
    loose = extension.get("unconnected") if isinstance(extension, dict) else None
    kept = {"options": extension["options"]} if isinstance(extension, dict) and "options" in extension else None
    if not isinstance(loose, dict):
        document.pop(EXTENSION, None)
        if kept is not None:
            document[EXTENSION] = kept
        return parse_draft(document, source)
    merged = {key: value for key, value in document.items() if key != EXTENSION}
    if kept is not None:
        merged[EXTENSION] = kept
    merged["components"] = list(document["components"]) + _list(loose.get("components"), source, "components")
    merged["connections"] = list(document["connections"]) + _list(loose.get("connections"), source, "connections")
    poses = loose.get("poses") if isinstance(loose.get("poses"), dict) else {}
    merged["poses"] = {pose: {**document["poses"][pose], **_dict(poses.get(pose), source, pose)}
                       for pose in ("a", "b")}
    return parse_draft(merged, source)


def _list(value: Any, source: str, key: str) -> list:
    if value is None:
        return []
    if not isinstance(value, list):
        raise FormatError(source, f"{EXTENSION}.unconnected.{key}", "expected a list")
    return value


def _dict(value: Any, source: str, key: str) -> dict:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise FormatError(source, f"{EXTENSION}.unconnected.poses.{key}", "expected an object")
    return value
