"""Pydantic models that mirror the chacra JSON formats, version 1.

The models describe the *shape* of a document: which keys exist, which are
required, and the type of every value. Checks that need the whole document
(unknown ids, trees, polygons) live in :mod:`chacra.formats.reading`.

Conventions
-----------
- Unknown keys are ignored.
- A number is a JSON number: a boolean or a string is refused, an integer is
  accepted where a float is expected, NaN and infinities are refused.
- A point is a list of exactly two numbers, a motion row of exactly three.
- Optional keys may be absent or ``null``.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, StrictInt, model_validator
from pydantic_core import PydanticCustomError

from chacra.hardware import DEFAULT_HARDWARE

__all__ = [
    "CHARACTER_FORMAT",
    "MECHANISM_FORMAT",
    "MOTION_FORMAT",
    "VERSION",
    "Number",
    "Point",
    "Row",
    "Identifier",
    "Polygon",
    "TransformDocument",
    "ComponentDocument",
    "ConnectionDocument",
    "PosesDocument",
    "CharacterDocument",
    "BodyDocument",
    "JointDocument",
    "GearDocument",
    "MotorDocument",
    "MechanismDocument",
    "MotionDocument",
    "describe_value",
]

#: The ``format`` value of each kind of file.
CHARACTER_FORMAT = "chacra-character"
MECHANISM_FORMAT = "chacra-mechanism"
MOTION_FORMAT = "chacra-motion"
#: The only version these models describe.
VERSION = 1


def describe_value(value: Any) -> str:
    """Name the JSON type of ``value`` for a message, e.g. ``"a string"``.

    Parameters
    ----------
    value : object
        A value decoded from JSON.

    Returns
    -------
    str
        ``"a boolean"``, ``"a number"``, ``"a string"``, ``"a list"``,
        ``"an object"`` or ``"null"``.
    """
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, float)):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, (list, tuple)):
        return "a list"
    if isinstance(value, dict):
        return "an object"
    if value is None:
        return "null"
    return type(value).__name__


def _count(items: int) -> str:
    """``"1 item"``, ``"3 items"``."""
    return f"{items} item" if items == 1 else f"{items} items"


def _list_of_numbers(length: int):
    """Return a validator that refuses anything but a list of ``length`` items."""

    def check(value: Any) -> Any:
        if isinstance(value, (list, tuple)) and len(value) == length:
            return value
        got = _count(len(value)) if isinstance(value, (list, tuple)) else describe_value(value)
        raise PydanticCustomError(
            "chacra_shape",
            "expected a list of {length} numbers, got {got}",
            {"length": length, "got": got},
        )

    return check


#: A finite JSON number (int or float; not a boolean, not a string).
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
#: ``[x, y]`` in millimetres.
Point = Annotated[tuple[Number, Number], BeforeValidator(_list_of_numbers(2))]
#: ``[rotation_deg, tx, ty]``, one step of a motion.
Row = Annotated[tuple[Number, Number, Number], BeforeValidator(_list_of_numbers(3))]
#: A non-empty id.
Identifier = Annotated[str, Field(min_length=1)]
#: A polygon: at least 3 vertices (checked by the reader, which names the problem).
Polygon = Annotated[list[Point], Field(json_schema_extra={"minItems": 3})]


class _Document(BaseModel):
    """Base of every model: unknown keys are ignored."""

    model_config = ConfigDict(extra="ignore")


class TransformDocument(_Document):
    """A rigid transform, e.g. {"rotation_deg": 30.0, "translation": [12.5, -4.0]}."""

    rotation_deg: Number
    translation: Point


class ComponentDocument(_Document):
    """One rigid part of a character, in its sketch frame."""

    id: Identifier
    outline: Polygon
    name: str | None = None
    color: str | None = None
    layer: StrictInt | None = None


class ConnectionDocument(_Document):
    """A parent-child pair of the character's tree, with optional attachment regions."""

    parent: str
    child: str
    parent_region: Polygon | None = None
    child_region: Polygon | None = None


class PosesDocument(_Document):
    """The two extreme poses: component id to transform; unlisted means identity."""

    a: dict[str, TransformDocument]
    b: dict[str, TransformDocument]


class CharacterDocument(_Document):
    """A character file (*.chacra.json)."""

    model_config = ConfigDict(title="chacra character, version 1")

    format: Literal["chacra-character"]
    version: Literal[1]
    name: str
    units: Literal["mm"] = "mm"
    root: str
    components: list[ComponentDocument]
    connections: list[ConnectionDocument]
    poses: PosesDocument


_COMPONENT_NEEDS = {
    "if": {"properties": {"role": {"const": "component"}}, "required": ["role"]},
    "then": {
        "required": ["outline", "pose_b"],
        "properties": {"outline": {"not": {"type": "null"}}, "pose_b": {"not": {"type": "null"}}},
    },
}


class BodyDocument(_Document):
    """A rigid body of a mechanism; a body of role "component" needs outline and pose_b."""

    model_config = ConfigDict(json_schema_extra=_COMPONENT_NEEDS)

    id: Identifier
    role: str
    outline: Polygon | None = None
    pose_a: TransformDocument
    pose_b: TransformDocument | None = None
    layer: Annotated[StrictInt, Field(ge=0)] | None = None  # planes counted from the back, the ground's 0
    name: str | None = None
    color: str | None = None

    @model_validator(mode="after")
    def _component_is_complete(self) -> BodyDocument:
        """Refuse a component body without an outline or a pose B."""
        if self.role != "component":
            return self
        for key in ("outline", "pose_b"):
            if getattr(self, key) is None:
                if key in self.model_fields_set:
                    raise PydanticCustomError(
                        "chacra_component", "a component needs '{key}', got null", {"key": key}
                    )
                raise PydanticCustomError("chacra_component", "missing key '{key}'", {"key": key})
        return self


class JointDocument(_Document):
    """A revolute pin: point_a on body_a coincides with point_b on body_b."""

    id: Identifier
    body_a: str
    point_a: Point
    body_b: str
    point_b: Point


class GearDocument(_Document):
    """A meshing pair: relative rotation at joint_b = ratio x relative rotation at joint_a."""

    joint_a: str
    joint_b: str
    ratio: Number


class MotorDocument(_Document):
    """The joint that the motor turns."""

    joint: str


class HardwareDocument(_Document):
    """The pins, holes and plates a mechanism was designed for (mm); a key left out takes the default."""

    pin: Number = DEFAULT_HARDWARE.pin
    hole: Number | None = None  # the pin and the defaults' clearance (chacra.hardware.default_hole)
    wall: Number = DEFAULT_HARDWARE.wall
    rim: Number = DEFAULT_HARDWARE.rim
    thickness: Number = DEFAULT_HARDWARE.thickness


class MechanismDocument(_Document):
    """A mechanism file (*.mechanism.json)."""

    model_config = ConfigDict(title="chacra mechanism, version 1")

    format: Literal["chacra-mechanism"]
    version: Literal[1]
    units: Literal["mm"] = "mm"
    character: str
    ground: str
    bodies: list[BodyDocument]
    joints: list[JointDocument]
    gears: list[GearDocument] = Field(default_factory=list)
    motor: MotorDocument
    hardware: HardwareDocument | None = None
    out_of_phase: list[Identifier] = Field(default_factory=list)


class MotionDocument(_Document):
    """A motion file (*.motion.json): one row per motor step."""

    model_config = ConfigDict(title="chacra motion, version 1")

    format: Literal["chacra-motion"]
    version: Literal[1]
    mechanism: str
    steps: Annotated[StrictInt, Field(gt=0)]
    motor_deg: list[Number]
    poses: dict[str, list[Row]]
