"""Read chacra documents: JSON text in, checked model objects out.

Every refusal raises :class:`chacra.errors.FormatError` with the source name,
the JSON path of the offending value (``components[2].outline``,
``poses.b.boom.translation``, ``""`` for the whole document) and a short
reason. Only the first problem found is reported.

Checks run in this order: JSON syntax, top-level object, ``format`` and
``version``, the sizes of :mod:`chacra.limits` (parts, vertices, steps),
non-finite numbers and text that is not valid Unicode anywhere, keys and
types (the pydantic models of :mod:`chacra.formats.documents`), the range of
every coordinate and angle (:mod:`chacra.limits`), then the checks that need
the whole document: ids, polygons, references, the character's tree and root
pose, the motor, the motion's row counts.

Defaults
--------
A component missing from a pose is at the identity; the model keeps only the
transforms that the file lists. A connection without ``parent_region`` or
``child_region`` keeps ``None``: the region is then computed by the
synthesis (see the format specification).
"""

from __future__ import annotations

import difflib
import functools
import json
import math
import sys
from collections.abc import Iterable
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from chacra.errors import FormatError
from chacra.formats.documents import (
    CHARACTER_FORMAT,
    MECHANISM_FORMAT,
    MOTION_FORMAT,
    VERSION,
    BodyDocument,
    CharacterDocument,
    ComponentDocument,
    ConnectionDocument,
    JointDocument,
    HardwareDocument,
    MechanismDocument,
    MotionDocument,
    TransformDocument,
    describe_value,
)
from chacra.geometry import Transform, polygon_gap, polygon_problem
from chacra.hardware import Hardware, HardwareError, default_hole
from chacra.limits import (
    MAX_ANGLE_DEG,
    MAX_BODIES,
    MAX_COMPONENTS,
    MAX_CONNECTIONS,
    MAX_COORDINATE,
    MAX_GEAR_RATIO,
    MAX_GEARS,
    MAX_JOINTS,
    MAX_POLYGON_VERTICES,
    MAX_STEPS,
    MAX_TEXT_LENGTH,
    MAX_TOTAL_VERTICES,
    MIN_LARGEST_PART,
    check_count,
    text_problem,
)
from chacra.model import Body, Character, Component, Connection, GearPair, Joint, Mechanism, Motion
from chacra.tolerances import ROOT_POSE_TOLERANCE

__all__ = ["REGION_ADVICE", "check_designable", "check_regions", "check_size", "region_missing_part", "parse_character", "parse_mechanism", "parse_motion", "parse_document", "parse_any_document"]

#: Longest rendering of an offending value inside a message.
_SHOWN_LENGTH = 40


# ----------------------------------------------------------------- public API


def parse_character(data: bytes | str, source: str = "<input>") -> Character:
    """Parse and check a character document.

    Parameters
    ----------
    data : bytes or str
        The JSON text (bytes are decoded as UTF-8).
    source : str
        Name of the document in messages, usually the file name.

    Returns
    -------
    Character

    Raises
    ------
    FormatError
        When the document is not a valid character, version 1.
    """
    return _character_from_object(_decode(data, source), source)


def parse_mechanism(data: bytes | str, source: str = "<input>") -> Mechanism:
    """Parse and check a mechanism document.

    Parameters
    ----------
    data : bytes or str
        The JSON text (bytes are decoded as UTF-8).
    source : str
        Name of the document in messages, usually the file name.

    Returns
    -------
    Mechanism

    Raises
    ------
    FormatError
        When the document is not a valid mechanism, version 1.
    """
    return _mechanism_from_object(_decode(data, source), source)


def parse_motion(data: bytes | str, source: str = "<input>") -> Motion:
    """Parse and check a motion document.

    Parameters
    ----------
    data : bytes or str
        The JSON text (bytes are decoded as UTF-8).
    source : str
        Name of the document in messages, usually the file name.

    Returns
    -------
    Motion

    Raises
    ------
    FormatError
        When the document is not a valid motion, version 1.
    """
    return _motion_from_object(_decode(data, source), source)


def parse_document(data: bytes | str, source: str = "<input>") -> Character | Mechanism:
    """Parse a character or a mechanism, whichever its ``format`` key names.

    Parameters
    ----------
    data : bytes or str
        The JSON text (bytes are decoded as UTF-8).
    source : str
        Name of the document in messages, usually the file name.

    Returns
    -------
    Character or Mechanism

    Raises
    ------
    FormatError
        When the format is neither ``chacra-character`` nor
        ``chacra-mechanism``, or the document is not valid.
    """
    return _dispatch(_decode(data, source), source, {CHARACTER_FORMAT: _character_from_object,
                                                     MECHANISM_FORMAT: _mechanism_from_object})


def parse_any_document(data: bytes | str, source: str = "<input>") -> Character | Mechanism | Motion:
    """Parse a character, a mechanism or a motion, whichever its ``format`` key names.

    Parameters
    ----------
    data : bytes or str
        The JSON text (bytes are decoded as UTF-8).
    source : str
        Name of the document in messages, usually the file name.

    Returns
    -------
    Character, Mechanism or Motion

    Raises
    ------
    FormatError
        When the format is none of the three, or the document is not valid.
    """
    return _dispatch(_decode(data, source), source, {CHARACTER_FORMAT: _character_from_object,
                                                     MECHANISM_FORMAT: _mechanism_from_object,
                                                     MOTION_FORMAT: _motion_from_object})


def _dispatch(document: dict[str, Any], source: str, readers: dict) -> Any:
    """Hand a decoded document to the reader of its ``format``, refusing any other format."""
    if "format" not in document:
        raise FormatError(source, "", "missing key 'format'")
    reader = readers.get(document["format"]) if isinstance(document["format"], str) else None
    if reader is None:
        names = [f"'{name}'" for name in readers]
        expected = names[0] if len(names) == 1 else ", ".join(names[:-1]) + " or " + names[-1]
        raise FormatError(source, "format", f"expected {expected}, got {_show(document['format'])}")
    return reader(document, source)


# ------------------------------------------------------------ JSON and shape


def _decode(data: bytes | str, source: str) -> dict[str, Any]:
    """Decode JSON text into a dict, refusing what is not a JSON object."""
    text = _text(data, source)
    if not text.strip():
        raise FormatError(source, "", "the document is empty, expected a JSON object")
    try:
        document = json.loads(text)
    except json.JSONDecodeError as error:
        message = error.msg[:1].lower() + error.msg[1:]
        raise FormatError(
            source, "", f"not valid JSON: {message} at line {error.lineno}, column {error.colno}"
        ) from None
    except RecursionError:
        raise FormatError(source, "", "not valid JSON: nested too deeply") from None
    except ValueError as error:
        raise FormatError(source, "", f"not valid JSON: {error}") from None
    if not isinstance(document, dict):
        raise FormatError(source, "", f"expected a JSON object, got {describe_value(document)}")
    return document


def _text(data: bytes | str, source: str) -> str:
    """Return ``data`` as text, decoding bytes as UTF-8 (an initial BOM is dropped)."""
    if isinstance(data, str):
        return data.removeprefix("\ufeff")
    try:
        return bytes(data).decode("utf-8-sig")
    except UnicodeDecodeError as error:
        raise FormatError(source, "", f"not UTF-8 text (invalid byte at position {error.start})") from None


def _check_header(document: dict[str, Any], expected_format: str, source: str) -> None:
    """Refuse a document whose ``format`` or ``version`` is not the expected one."""
    for key in ("format", "version"):
        if key not in document:
            raise FormatError(source, "", f"missing key '{key}'")
    if document["format"] != expected_format:
        raise FormatError(source, "format", f"expected '{expected_format}', got {_show(document['format'])}")
    version = document["version"]
    if isinstance(version, bool) or not isinstance(version, int) or version != VERSION:
        raise FormatError(source, "version", f"only version {VERSION} is supported, got {_show(version)}")


def _check_values(document: Any, source: str) -> None:
    """Refuse NaN, infinities, integers too large for a float and text that is not UTF-8, anywhere.

    The walk goes depth first in document order, so the first problem of the
    file is the one named; a value's JSON path is only worked out for the
    message (a file may hold a million numbers).
    """
    if isinstance(document, dict):
        for key in document:
            _check_text(key, "", source, key=True)
    stack: list[tuple[Any, Iterable]] = [(None, _children(document))]
    while stack:
        location, children = stack[-1]
        for key, item in children:
            kind = type(item)
            if kind is float:
                if not math.isfinite(item):
                    raise FormatError(source, _render((location, key)), "NaN and infinite numbers are not allowed")
            elif kind is int:
                if abs(item) > sys.float_info.max:
                    raise FormatError(source, _render((location, key)), "number is too large")
            elif kind is str:
                if not item.isascii() or len(item) > MAX_TEXT_LENGTH:
                    _check_text(item, _render((location, key)), source)
            elif kind is dict or kind is list:
                if kind is dict:
                    for name in item:
                        if not name.isascii() or len(name) > MAX_TEXT_LENGTH:
                            _check_text(name, _render((location, key)), source, key=True)
                stack.append(((location, key), _children(item)))
                break
        else:
            stack.pop()


def _children(value: Any) -> Iterable:
    """(key, item) of an object or (index, item) of a list; nothing for any other value."""
    if isinstance(value, dict):
        return iter(value.items())
    if isinstance(value, list):
        return enumerate(value)
    return iter(())


def _render(location: Any) -> str:
    """The JSON path of a location of :func:`_check_values`: nested (parent, key) pairs."""
    keys = []
    while location is not None:
        location, key = location
        keys.append(key)
    return _path(reversed(keys))


def _check_text(text: str, path: str, source: str, key: bool = False) -> None:
    """Refuse a string (or a key of the object at ``path``) that cannot be written as UTF-8, or is too long."""
    problem = text_problem(text)
    if problem is not None:
        shown = text.encode("utf-8", "backslashreplace").decode("utf-8")
        shown = shown if len(shown) <= _SHOWN_LENGTH else shown[: _SHOWN_LENGTH - 3] + "..."
        raise FormatError(source, path, f"key '{shown}': {problem}" if key else problem)


#: The keys holding polygons in each list of a document: what the vertex limits count.
_POLYGON_KEYS = {"components": ("outline",), "connections": ("parent_region", "child_region"),
                 "bodies": ("outline",)}
#: The most items of each list of a document.
_LIST_LIMITS = {"components": MAX_COMPONENTS, "connections": MAX_CONNECTIONS, "bodies": MAX_BODIES,
                "joints": MAX_JOINTS, "gears": MAX_GEARS}


def _check_sizes(document: dict[str, Any], source: str) -> None:
    """Refuse a document larger than :mod:`chacra.limits` allows, before its values are read one by one."""
    total = 0
    for list_key, limit in _LIST_LIMITS.items():
        items = document.get(list_key)
        if not isinstance(items, list):
            continue
        check_count(len(items), limit, list_key, source, list_key)
        for index, item in enumerate(items):
            if not isinstance(item, dict):
                continue
            for key in _POLYGON_KEYS.get(list_key, ()):
                polygon = item.get(key)
                if isinstance(polygon, list):
                    path = f"{list_key}[{index}].{key}"
                    check_count(len(polygon), MAX_POLYGON_VERTICES, "vertices", source, path)
                    total += len(polygon)
                    check_count(total, MAX_TOTAL_VERTICES, "vertices in all", source, path)
    if document.get("format") == MOTION_FORMAT:
        steps = document.get("steps")
        if isinstance(steps, int) and not isinstance(steps, bool):
            check_count(steps, MAX_STEPS, "steps", source, "steps")
        for key in ("motor_deg", "poses"):
            if isinstance(document.get(key), (list, dict)):
                limit, what = (MAX_STEPS, "steps") if key == "motor_deg" else (MAX_BODIES, "bodies")
                check_count(len(document[key]), limit, what, source, key)


def _validated(document: dict[str, Any], model: type[BaseModel], expected_format: str, source: str):
    """Check the header, the sizes, the values and the shape; return the validated model."""
    _check_header(document, expected_format, source)
    _check_sizes(document, source)
    _check_values(document, source)
    try:
        return model.model_validate(document)
    except ValidationError as error:
        path, reason = _translate(error.errors()[0])
        raise FormatError(source, path, reason) from None


def _check_range(values: Any, limit: float, path: str, what: str, source: str) -> None:
    """Refuse a number (or a point, a polygon, rows) whose magnitude passes ``limit``."""
    if values is None:
        return
    array = np.asarray(values, dtype=float)
    if array.size == 0 or float(np.max(np.abs(array))) <= limit:
        return
    where = np.unravel_index(int(np.argmax(np.abs(array) > limit)), array.shape)
    index = "".join(f"[{int(i)}]" for i in where)
    raise FormatError(source, f"{path}{index}",
                      f"{what} must be from -{limit:g} to {limit:g}, got {float(array[where]):g}")


def _check_transform_range(document: TransformDocument | None, path: str, source: str) -> None:
    """Refuse a transform that turns or moves farther than the limits."""
    if document is None:
        return
    _check_range(document.rotation_deg, MAX_ANGLE_DEG, f"{path}.rotation_deg", "an angle (degrees)", source)
    _check_range(document.translation, MAX_COORDINATE, f"{path}.translation", "a coordinate (mm)", source)


def _check_character_ranges(document: CharacterDocument, source: str) -> None:
    """Refuse coordinates and angles outside the limits of :mod:`chacra.limits`."""
    for index, component in enumerate(document.components):
        _check_range(component.outline, MAX_COORDINATE, f"components[{index}].outline", "a coordinate (mm)", source)
    for index, connection in enumerate(document.connections):
        for key in ("parent_region", "child_region"):
            _check_range(getattr(connection, key), MAX_COORDINATE, f"connections[{index}].{key}",
                         "a coordinate (mm)", source)
    for pose in ("a", "b"):
        for identifier, transform in getattr(document.poses, pose).items():
            _check_transform_range(transform, f"poses.{pose}.{identifier}", source)


def _check_mechanism_ranges(document: MechanismDocument, source: str) -> None:
    """Refuse coordinates, angles and gear ratios outside the limits of :mod:`chacra.limits`."""
    for index, body in enumerate(document.bodies):
        path = f"bodies[{index}]"
        _check_range(body.outline, MAX_COORDINATE, f"{path}.outline", "a coordinate (mm)", source)
        _check_transform_range(body.pose_a, f"{path}.pose_a", source)
        _check_transform_range(body.pose_b, f"{path}.pose_b", source)
    for index, joint in enumerate(document.joints):
        for key in ("point_a", "point_b"):
            _check_range(getattr(joint, key), MAX_COORDINATE, f"joints[{index}].{key}", "a coordinate (mm)", source)
    for index, gear in enumerate(document.gears):
        _check_range(gear.ratio, MAX_GEAR_RATIO, f"gears[{index}].ratio", "a gear ratio", source)


def _check_motion_ranges(document: MotionDocument, source: str) -> None:
    """Refuse motor angles, rotations and translations outside the limits of :mod:`chacra.limits`."""
    _check_range(document.motor_deg, MAX_ANGLE_DEG, "motor_deg", "an angle (degrees)", source)
    for body, rows in document.poses.items():
        if rows:
            array = np.asarray(rows, dtype=float)
            _check_range(array[:, :1], MAX_ANGLE_DEG, f"poses.{body}", "an angle (degrees)", source)
            _check_range(array[:, 1:], MAX_COORDINATE, f"poses.{body}", "a coordinate (mm)", source)


def _join(path: str, key: str | int) -> str:
    """Append a key (``.key``) or an index (``[3]``) to a JSON path."""
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


def _path(location: Iterable[str | int]) -> str:
    """Render a pydantic error location as a JSON path."""
    path = ""
    for key in location:
        path = _join(path, key)
    return path


def _show(value: Any) -> str:
    """Render an offending value for a message: strings quoted, long values cut."""
    shown = f"'{value}'" if isinstance(value, str) else json.dumps(value, ensure_ascii=False)
    return shown if len(shown) <= _SHOWN_LENGTH else shown[: _SHOWN_LENGTH - 3] + "..."


def _got(value: Any) -> str:
    """Describe a value that has the wrong type: its kind, or the number itself."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return _show(value)
    return describe_value(value)


_EXPECTED = {
    "float_type": "a number",
    "int_type": "a whole number",
    "int_from_float": "a whole number",
    "string_type": "a string",
    "list_type": "a list",
    "tuple_type": "a list",
    "dict_type": "an object",
    "model_type": "an object",
    "model_attributes_type": "an object",
}


def _translate(error: dict[str, Any]) -> tuple[str, str]:
    """Turn one pydantic error into a JSON path and a short reason."""
    location, kind, value = tuple(error["loc"]), error["type"], error.get("input")
    if kind == "missing":
        return _path(location[:-1]), f"missing key '{location[-1]}'{_misspelt(location[-1], value)}"
    if kind.startswith("chacra_"):
        return _path(location), error["msg"]
    if kind in _EXPECTED:
        return _path(location), f"expected {_EXPECTED[kind]}, got {_got(value)}"
    return _path(location), _constraint_reason(error, location, kind, value)


@functools.cache
def _known_keys() -> frozenset[str]:
    """Every key some document of the formats has (such a key is no one's misspelling)."""
    from chacra.formats import documents

    models = [value for value in vars(documents).values()
              if isinstance(value, type) and issubclass(value, BaseModel)]
    return frozenset(name for model in models for name in model.model_fields)


def _misspelt(key: Any, given: Any) -> str:
    """`` (is 'outlin' a misspelling of it?)`` when the object holds a key close to the missing one."""
    if not isinstance(given, dict):
        return ""
    others = [name for name in given if isinstance(name, str) and name not in _known_keys()]
    close = difflib.get_close_matches(str(key), others, n=1, cutoff=0.7)
    return f" (is '{close[0]}' a misspelling of it?)" if close else ""


def _constraint_reason(error: dict[str, Any], location: tuple, kind: str, value: Any) -> str:
    """Reason for a value of the right type that breaks a constraint."""
    context = error.get("ctx") or {}
    if kind == "finite_number":
        return "NaN and infinite numbers are not allowed"
    if kind == "literal_error" and location and location[-1] == "units":
        return f"only 'mm' is supported, got {_show(value)}"
    if kind == "literal_error":
        return f"expected {context.get('expected')}, got {_show(value)}"
    if kind == "string_too_short":
        return "an id must not be empty"
    if kind == "greater_than":
        return f"must be greater than {context.get('gt')}, got {_show(value)}"
    if kind == "greater_than_equal":
        return f"must be at least {context.get('ge')}, got {_show(value)}"
    message = str(error.get("msg", "invalid value"))
    return message[:1].lower() + message[1:]


# ------------------------------------------------------------- common checks


def _check_ids(ids: list[str], list_path: str, source: str) -> dict[str, int]:
    """Refuse a repeated id; return each id's index."""
    indices: dict[str, int] = {}
    for index, identifier in enumerate(ids):
        if identifier in indices:
            raise FormatError(
                source,
                f"{list_path}[{index}].id",
                f"duplicate id '{identifier}' (also used by {list_path}[{indices[identifier]}])",
            )
        indices[identifier] = index
    return indices


def _check_known(identifier: str, known: Iterable[str], path: str, kind: str, source: str) -> None:
    """Refuse a reference to an id that the document does not define."""
    if identifier not in known:
        raise FormatError(source, path, f"unknown {kind} '{identifier}'")


def _check_polygon(points: list | None, path: str, source: str) -> None:
    """Refuse a polygon that is not simple (a missing optional polygon passes)."""
    if points is None:
        return
    problem = polygon_problem(np.asarray(points, dtype=float).reshape(-1, 2))
    if problem is not None:
        raise FormatError(source, path, problem)


def _transform(document: TransformDocument | None) -> Transform | None:
    """Model transform of a transform document (None stays None)."""
    if document is None:
        return None
    translation = (float(document.translation[0]), float(document.translation[1]))
    return Transform(float(document.rotation_deg), translation)


def _array(points: list | tuple | None) -> np.ndarray | None:
    """Float array of a point (shape (2,)) or a polygon (shape (n, 2)); None stays None."""
    if points is None:
        return None
    return np.array(points, dtype=float)


# ------------------------------------------------------------------ character


def _character_from_object(document: dict[str, Any], source: str) -> Character:
    """Validate and check a decoded character document; build the model."""
    character = _validated(document, CharacterDocument, CHARACTER_FORMAT, source)
    _check_character_ranges(character, source)
    _check_character(character, source)
    return _character(character)


def _check_character(document: CharacterDocument, source: str) -> None:
    """Every whole-document check of a character."""
    ids = _check_ids([component.id for component in document.components], "components", source)
    for index, component in enumerate(document.components):
        _check_polygon(component.outline, f"components[{index}].outline", source)
    _check_known(document.root, ids, "root", "component", source)
    parents = _check_connections(document, ids, source)
    _check_tree(document, ids, parents, source)
    _check_poses(document, ids, source)
    _check_root_pose(document, source)


def _check_connections(document: CharacterDocument, ids: dict[str, int], source: str) -> dict[str, int]:
    """Check each connection alone; return the index of each child's connection."""
    parents: dict[str, int] = {}
    for index, connection in enumerate(document.connections):
        path = f"connections[{index}]"
        _check_known(connection.parent, ids, f"{path}.parent", "component", source)
        _check_known(connection.child, ids, f"{path}.child", "component", source)
        _check_link(document, connection, path, parents, source)
        _check_polygon(connection.parent_region, f"{path}.parent_region", source)
        _check_polygon(connection.child_region, f"{path}.child_region", source)
        parents[connection.child] = index
    return parents


#: What to do about a region that misses its part (:func:`check_regions`, and the page's check of a joint).
REGION_ADVICE = "draw it over the part (in its sketch frame), where the connector may attach"


def region_missing_part(character: Character, connection: Connection) -> tuple[str, str, float] | None:
    """The first of a connection's regions that neither overlaps nor touches its part's outline: its key
    (``"parent_region"`` or ``"child_region"``), the part and how far off it lies (mm); None when both meet
    their parts (or are not given)."""
    for key, part, region in (("parent_region", connection.parent, connection.parent_region),
                              ("child_region", connection.child, connection.child_region)):
        if region is not None:
            gap = _gap(_key(region), _key(character.component(part).outline))
            if gap > 0.0:
                return key, part, gap
    return None


def _key(points: np.ndarray) -> bytes:
    return np.ascontiguousarray(points, dtype=float).tobytes()


@functools.lru_cache(maxsize=1024)
def _gap(region: bytes, outline: bytes) -> float:
    """:func:`polygon_gap` of two polygons given by their coordinates' bytes, remembered: the page's check of a
    joint asks at every mouse move of a drag, while the outlines and regions (in their sketch frames) stay put."""
    return polygon_gap(np.frombuffer(region).reshape(-1, 2), np.frombuffer(outline).reshape(-1, 2))


def check_regions(character: Character, source: str) -> None:
    """Refuse a connection region that misses its part, before a design (a file may hold one: it reads).

    A region marks where on the part, in its sketch frame, the connector may attach, so one that neither
    overlaps nor touches the part's outline leaves nothing to attach to: the input is wrong, not the design.

    Raises
    ------
    FormatError
        Naming the region (``connections[i].child_region``), its part and how far off it lies.
    """
    for index, connection in enumerate(character.connections):
        missing = region_missing_part(character, connection)
        if missing is not None:
            key, part, gap = missing
            raise FormatError(source, f"connections[{index}].{key}",
                              f"the region lies {gap:.1f} mm outside '{part}': {REGION_ADVICE}")


def check_size(character: Character, source: str) -> None:
    """Refuse a character whose largest part is smaller than :data:`chacra.limits.MIN_LARGEST_PART`: its
    lengths are surely not millimetres (drawn in metres, as a rule), and no design could say why itself.

    Raises
    ------
    FormatError
        Naming the largest part and its size, and what to do.
    """
    sizes = [(float(np.ptp(c.outline, axis=0).max()), c.id) for c in character.components if len(c.outline)]
    size, part = max(sizes, default=(math.inf, ""))
    if size < MIN_LARGEST_PART:
        raise FormatError(source, "components",
                          f"the largest part, '{part}', is only {size:.2g} mm across: lengths are in millimetres "
                          f"(parts are usually 20 to 300 mm across); scale the drawing up (if it was drawn in "
                          f"metres, multiply every coordinate by 1000)")


def check_designable(character: Character, source: str) -> None:
    """What a design refuses in the input before any search: a character too small to be in millimetres
    (:func:`check_size`), a region that misses its part (:func:`check_regions`).

    Raises
    ------
    FormatError
    """
    check_size(character, source)
    check_regions(character, source)


def _check_link(
    document: CharacterDocument, connection: ConnectionDocument, path: str, parents: dict[str, int], source: str
) -> None:
    """Refuse a connection to itself, to the root as child, or to a child that has a parent."""
    if connection.parent == connection.child:
        raise FormatError(source, path, f"connection from '{connection.parent}' to itself")
    if connection.child == document.root:
        raise FormatError(
            source, f"{path}.child", f"the root '{document.root}' cannot be a child: it is fixed to the world"
        )
    if connection.child in parents:
        first = parents[connection.child]
        raise FormatError(
            source,
            f"{path}.child",
            f"second parent for '{connection.child}': '{connection.parent}' here and "
            f"'{document.connections[first].parent}' in connections[{first}]",
        )


def _check_tree(document: CharacterDocument, ids: dict[str, int], parents: dict[str, int], source: str) -> None:
    """Refuse components that the root does not reach: an orphan or a cycle."""
    reached = _reachable(document, document.root)
    for component in document.components:
        if component.id not in reached:
            _refuse_unreached(document, component.id, ids, parents, source)


def _reachable(document: CharacterDocument, root: str) -> set[str]:
    """Ids of the components reached from ``root`` through the connections."""
    children: dict[str, list[str]] = {}
    for connection in document.connections:
        children.setdefault(connection.parent, []).append(connection.child)
    reached, pending = {root}, [root]
    while pending:
        for child in children.get(pending.pop(), []):
            if child not in reached:
                reached.add(child)
                pending.append(child)
    return reached


def _refuse_unreached(
    document: CharacterDocument, start: str, ids: dict[str, int], parents: dict[str, int], source: str
) -> None:
    """Walk up the parents of an unreached component and name the fault: a cycle or an orphan."""
    chain, node = [start], start
    while node in parents:
        node = document.connections[parents[node]].parent
        if node in chain:
            cycle = list(reversed(chain[chain.index(node):]))
            parts = " -> ".join(cycle + [cycle[0]])
            raise FormatError(
                source,
                f"connections[{parents[cycle[0]]}]",
                f"the connections form a cycle ({parts}) that the root '{document.root}' does not reach",
            )
        chain.append(node)
    raise FormatError(
        source,
        f"components[{ids[node]}]",
        f"component '{node}' is not connected to the root '{document.root}' (no connection has it as child)",
    )


def _check_poses(document: CharacterDocument, ids: dict[str, int], source: str) -> None:
    """Refuse a pose that moves a component that does not exist."""
    for pose in ("a", "b"):
        for identifier in getattr(document.poses, pose):
            _check_known(identifier, ids, f"poses.{pose}.{identifier}", "component", source)


def _check_root_pose(document: CharacterDocument, source: str) -> None:
    """Refuse a root that is not at the same place in both poses."""
    root, poses = document.root, document.poses
    in_a = _transform(poses.a.get(root)) or Transform()
    in_b = _transform(poses.b.get(root)) or Transform()
    if not in_a.is_close(in_b, ROOT_POSE_TOLERANCE):
        path = f"poses.b.{root}" if root in poses.b else f"poses.a.{root}"
        raise FormatError(
            source, path, f"the root '{root}' must not move: its pose a and pose b differ"
        )


def _character(document: CharacterDocument) -> Character:
    """Model of a checked character document."""
    return Character(
        name=document.name,
        root=document.root,
        components=tuple(_component(component) for component in document.components),
        connections=tuple(_connection(connection) for connection in document.connections),
        pose_a={key: _transform(value) for key, value in document.poses.a.items()},
        pose_b={key: _transform(value) for key, value in document.poses.b.items()},
    )


def _component(document: ComponentDocument) -> Component:
    """Model of a component document."""
    return Component(
        id=document.id,
        outline=_array(document.outline),
        name=document.name,
        color=document.color,
        layer=document.layer,
    )


def _connection(document: ConnectionDocument) -> Connection:
    """Model of a connection document."""
    return Connection(
        parent=document.parent,
        child=document.child,
        parent_region=_array(document.parent_region),
        child_region=_array(document.child_region),
    )


# ------------------------------------------------------------------ mechanism


def _mechanism_from_object(document: dict[str, Any], source: str) -> Mechanism:
    """Validate and check a decoded mechanism document; build the model."""
    mechanism = _validated(document, MechanismDocument, MECHANISM_FORMAT, source)
    _check_mechanism_ranges(mechanism, source)
    _check_mechanism(mechanism, source)
    return _mechanism(mechanism, source)


def _check_mechanism(document: MechanismDocument, source: str) -> None:
    """Every whole-document check of a mechanism."""
    bodies = _check_ids([body.id for body in document.bodies], "bodies", source)
    for index, body in enumerate(document.bodies):
        _check_polygon(body.outline, f"bodies[{index}].outline", source)
    _check_known(document.ground, bodies, "ground", "body", source)
    joints = _check_ids([joint.id for joint in document.joints], "joints", source)
    for index, joint in enumerate(document.joints):
        _check_joint(joint, f"joints[{index}]", bodies, source)
    for index, gear in enumerate(document.gears):
        _check_known(gear.joint_a, joints, f"gears[{index}].joint_a", "joint", source)
        _check_known(gear.joint_b, joints, f"gears[{index}].joint_b", "joint", source)
        if gear.ratio == 0:
            raise FormatError(source, f"gears[{index}].ratio", "a gear ratio must not be 0")
    _check_motor(document, joints, source)
    for index, limb in enumerate(document.out_of_phase):
        _check_known(limb, bodies, f"out_of_phase[{index}]", "body", source)


def _check_joint(joint: JointDocument, path: str, bodies: dict[str, int], source: str) -> None:
    """Refuse a joint to an unknown body or from a body to itself."""
    _check_known(joint.body_a, bodies, f"{path}.body_a", "body", source)
    _check_known(joint.body_b, bodies, f"{path}.body_b", "body", source)
    if joint.body_a == joint.body_b:
        raise FormatError(source, path, f"joint '{joint.id}' joins body '{joint.body_a}' to itself")


def _check_motor(document: MechanismDocument, joints: dict[str, int], source: str) -> None:
    """Refuse a motor on an unknown joint or on a joint that does not hold the ground."""
    _check_known(document.motor.joint, joints, "motor.joint", "joint", source)
    joint = document.joints[joints[document.motor.joint]]
    if document.ground not in (joint.body_a, joint.body_b):
        raise FormatError(
            source,
            "motor.joint",
            f"the motor joint '{joint.id}' must hold the ground '{document.ground}' "
            f"(it joins '{joint.body_a}' and '{joint.body_b}')",
        )


def _mechanism(document: MechanismDocument, source: str) -> Mechanism:
    """Model of a checked mechanism document."""
    return Mechanism(
        character=document.character,
        ground=document.ground,
        bodies=tuple(_body(body) for body in document.bodies),
        joints=tuple(_joint(joint) for joint in document.joints),
        gears=tuple(GearPair(gear.joint_a, gear.joint_b, float(gear.ratio)) for gear in document.gears),
        motor=document.motor.joint,
        hardware=None if document.hardware is None else _hardware(document.hardware, source),
        out_of_phase=tuple(document.out_of_phase),
    )


def _hardware(document: HardwareDocument, source: str) -> Hardware:
    """The hardware a mechanism file names, checked as every layer checks it (:class:`chacra.hardware.Hardware`)."""
    pin = float(document.pin)
    hole = default_hole(pin) if document.hole is None else float(document.hole)
    try:
        return Hardware(pin=pin, hole=hole, wall=float(document.wall), rim=float(document.rim),
                        thickness=float(document.thickness))
    except HardwareError as error:
        raise FormatError(source, f"hardware.{error.field}", error.reason) from None


def _body(document: BodyDocument) -> Body:
    """Model of a body document."""
    return Body(
        id=document.id,
        role=document.role,
        pose_a=_transform(document.pose_a),
        pose_b=_transform(document.pose_b),
        outline=_array(document.outline),
        layer=document.layer,
        name=document.name,
        color=document.color,
    )


def _joint(document: JointDocument) -> Joint:
    """Model of a joint document."""
    return Joint(
        id=document.id,
        body_a=document.body_a,
        point_a=_array(document.point_a),
        body_b=document.body_b,
        point_b=_array(document.point_b),
    )


# --------------------------------------------------------------------- motion


def _motion_from_object(document: dict[str, Any], source: str) -> Motion:
    """Validate and check a decoded motion document; build the model."""
    motion = _validated(document, MotionDocument, MOTION_FORMAT, source)
    _check_motion(motion, source)
    _check_motion_ranges(motion, source)
    return Motion(
        mechanism=motion.mechanism,
        motor_deg=np.array(motion.motor_deg, dtype=float),
        poses={key: np.array(rows, dtype=float).reshape(-1, 3) for key, rows in motion.poses.items()},
    )


def _check_motion(document: MotionDocument, source: str) -> None:
    """Refuse a motion whose lists do not have one entry per step."""
    steps = document.steps
    if len(document.motor_deg) != steps:
        raise FormatError(
            source, "motor_deg", f"expected {steps} values (one per step), got {len(document.motor_deg)}"
        )
    for body, rows in document.poses.items():
        if len(rows) != steps:
            raise FormatError(source, f"poses.{body}", f"expected {steps} rows (one per step), got {len(rows)}")
