"""Write chacra documents: model objects in, UTF-8 JSON bytes out.

Keys come in the order of the format specification; every key that the
specification lists is written (``gears`` even when empty) and optional keys
are written only when they are not None. Numbers are plain JSON numbers at
full precision (``repr`` of the float), the JSON is indented by one space and
has no trailing newline, like the shared examples.
"""

from __future__ import annotations

import json
from typing import Any

from chacra.formats.documents import CHARACTER_FORMAT, MECHANISM_FORMAT, MOTION_FORMAT, VERSION
from chacra.geometry import Transform
from chacra.model import Body, Character, Component, Connection, GearPair, Joint, Mechanism, Motion

__all__ = ["character_to_json", "mechanism_to_json", "motion_to_json", "to_json"]


def to_json(document: Character | Mechanism | Motion) -> bytes:
    """The file's bytes of a character, a mechanism or a motion."""
    if isinstance(document, Character):
        return character_to_json(document)
    if isinstance(document, Mechanism):
        return mechanism_to_json(document)
    if isinstance(document, Motion):
        return motion_to_json(document)
    raise TypeError(f"not a chacra document: {type(document).__name__}")


def character_to_json(character: Character) -> bytes:
    """Serialise a character as a ``chacra-character`` document.

    Parameters
    ----------
    character : Character

    Returns
    -------
    bytes
        UTF-8 JSON.

    Raises
    ------
    ValueError
        When a number is NaN or infinite.
    """
    document = {
        "format": CHARACTER_FORMAT,
        "version": VERSION,
        "name": character.name,
        "units": "mm",
        "root": character.root,
        "components": [_component(component) for component in character.components],
        "connections": [_connection(connection) for connection in character.connections],
        "poses": {"a": _poses(character.pose_a), "b": _poses(character.pose_b)},
    }
    return _encode(document)


def mechanism_to_json(mechanism: Mechanism) -> bytes:
    """Serialise a mechanism as a ``chacra-mechanism`` document.

    Parameters
    ----------
    mechanism : Mechanism

    Returns
    -------
    bytes
        UTF-8 JSON.

    Raises
    ------
    ValueError
        When a number is NaN or infinite.
    """
    document = {
        "format": MECHANISM_FORMAT,
        "version": VERSION,
        "units": "mm",
        "character": mechanism.character,
        "ground": mechanism.ground,
        "bodies": [_body(body) for body in mechanism.bodies],
        "joints": [_joint(joint) for joint in mechanism.joints],
        "gears": [_gear(gear) for gear in mechanism.gears],
        "motor": {"joint": mechanism.motor},
    }
    if mechanism.out_of_phase:
        document["out_of_phase"] = list(mechanism.out_of_phase)
    if mechanism.hardware is not None:
        hardware = mechanism.hardware
        document["hardware"] = {"pin": hardware.pin, "hole": hardware.hole, "wall": hardware.wall,
                                "rim": hardware.rim, "thickness": hardware.thickness}
    return _encode(document)


def motion_to_json(motion: Motion) -> bytes:
    """Serialise a motion as a ``chacra-motion`` document.

    The findings of the motion are not part of the format and are not written.

    Parameters
    ----------
    motion : Motion

    Returns
    -------
    bytes
        UTF-8 JSON.

    Raises
    ------
    ValueError
        When a number is NaN or infinite.
    """
    document = {
        "format": MOTION_FORMAT,
        "version": VERSION,
        "mechanism": motion.mechanism,
        "steps": int(len(motion.motor_deg)),
        "motor_deg": [_number(value) for value in motion.motor_deg],
        "poses": {key: [_numbers(row) for row in rows] for key, rows in motion.poses.items()},
    }
    return _encode(document)


def _encode(document: dict[str, Any]) -> bytes:
    """UTF-8 JSON, indented by one space, refusing NaN and infinities."""
    try:
        text = json.dumps(document, indent=1, ensure_ascii=False, allow_nan=False)
    except ValueError:
        raise ValueError("cannot write a NaN or infinite number: the format does not allow them") from None
    return text.encode("utf-8")


def _number(value: Any) -> float:
    """A plain Python float (numpy scalars and ints converted)."""
    return float(value)


def _numbers(values: Any) -> list[float]:
    """A point or a row as a list of plain floats."""
    return [_number(value) for value in values]


def _polygon(points: Any) -> list[list[float]]:
    """A polygon as a list of ``[x, y]`` lists."""
    return [_numbers(point) for point in points]


def _with_optional(document: dict[str, Any], **optional: Any) -> dict[str, Any]:
    """``document`` plus the optional keys whose value is not None."""
    document.update({key: value for key, value in optional.items() if value is not None})
    return document


def _transform(transform: Transform) -> dict[str, Any]:
    """``{"rotation_deg": ..., "translation": [tx, ty]}``."""
    return {"rotation_deg": _number(transform.rotation_deg), "translation": _numbers(transform.translation)}


def _poses(poses: dict[str, Transform]) -> dict[str, Any]:
    """One pose: component id to transform, as listed."""
    return {key: _transform(transform) for key, transform in poses.items()}


def _optional_int(value: Any) -> int | None:
    """A plain int, or None."""
    return None if value is None else int(value)


def _optional_polygon(points: Any) -> list[list[float]] | None:
    """A polygon, or None."""
    return None if points is None else _polygon(points)


def _component(component: Component) -> dict[str, Any]:
    """A character component: id, outline, then name, color, layer when given."""
    document = {"id": component.id, "outline": _polygon(component.outline)}
    return _with_optional(
        document, name=component.name, color=component.color, layer=_optional_int(component.layer)
    )


def _connection(connection: Connection) -> dict[str, Any]:
    """A connection: parent, child, then the regions when given."""
    document = {"parent": connection.parent, "child": connection.child}
    return _with_optional(
        document,
        parent_region=_optional_polygon(connection.parent_region),
        child_region=_optional_polygon(connection.child_region),
    )


def _body(body: Body) -> dict[str, Any]:
    """A mechanism body: id, role, outline, pose_a, pose_b, layer, name, color."""
    document = _with_optional({"id": body.id, "role": body.role}, outline=_optional_polygon(body.outline))
    document["pose_a"] = _transform(body.pose_a)
    pose_b = None if body.pose_b is None else _transform(body.pose_b)
    return _with_optional(
        document, pose_b=pose_b, layer=_optional_int(body.layer), name=body.name, color=body.color
    )


def _joint(joint: Joint) -> dict[str, Any]:
    """A joint: id, body_a, point_a, body_b, point_b."""
    return {
        "id": joint.id,
        "body_a": joint.body_a,
        "point_a": _numbers(joint.point_a),
        "body_b": joint.body_b,
        "point_b": _numbers(joint.point_b),
    }


def _gear(gear: GearPair) -> dict[str, Any]:
    """A gear pair: joint_a, joint_b, ratio."""
    return {"joint_a": gear.joint_a, "joint_b": gear.joint_b, "ratio": _number(gear.ratio)}
