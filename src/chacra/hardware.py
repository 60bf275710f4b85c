"""The pins, holes and plywood a mechanism is built from: one truth for every layer.

Synthesis keeps the holes of every arm this far apart, fabrication cuts them,
the designer and the command line quote these figures in their messages.
Every length is in millimetres. The defaults: 3 mm pins in 3.2 mm holes, 2 mm
of wall between two holes (centres at least 5.2 mm apart), 1.5 mm of material
around every hole, 4 mm plywood.

>>> DEFAULT_HARDWARE.min_hole_distance
5.2
>>> DEFAULT_HARDWARE.describe()
'3 mm pins in 3.2 mm holes'
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

__all__ = ["Hardware", "DEFAULT_HARDWARE", "HardwareError", "MOTOR_SHAFT", "MOTOR_SHAFT_LENGTH", "default_hole"]


#: Diameter (mm) of the motor's D-shaft (an N20 gear motor's): the crank it turns has a hole of this size, the
#: root a running hole of it plus the pins' clearance
MOTOR_SHAFT = 3.0
#: Length (mm) of a standard N20 gear motor's shaft: a mechanism whose crank sits further out needs a motor with
#: a longer shaft, or the shaft extended (the guide says so)
MOTOR_SHAFT_LENGTH = 10.0


class HardwareError(ValueError):
    """A hardware setting out of range.

    Parameters
    ----------
    field : str
        The setting's name, as the command line spells it without dashes (``pin``, ``hole``, ...).
    reason : str
    """

    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        self.reason = reason
        super().__init__(f"{field}: {reason}")


@dataclass(frozen=True)
class Hardware:
    """Pins, holes, walls and plate thickness.

    Attributes
    ----------
    pin : float
        Diameter of the metal pins at the joints.
    hole : float
        Diameter of the hole a part turns in (pin plus clearance).
    wall : float
        Material left between two holes of one part.
    rim : float
        Material left around every hole, to the part's outline (or a gear's tooth roots).
    thickness : float
        Plate thickness: every layer is one plate.
    """

    pin: float = 3.0
    hole: float = 3.2
    wall: float = 2.0
    rim: float = 1.5
    thickness: float = 4.0

    def __post_init__(self) -> None:
        for name in ("pin", "hole", "wall", "rim", "thickness"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or not 0 < value <= 1000:
                raise HardwareError(name, f"must be a positive number of mm (at most 1000), got {value!r}")
        if self.hole <= self.pin:
            raise HardwareError("hole", f"must be larger than the pin ({self.pin:g} mm) to turn on it, "
                                        f"got {self.hole:g}")

    @classmethod
    def with_clearance(cls, clearance: float, **others) -> Hardware:
        """Hardware whose holes are the pin plus ``clearance`` (diametral, mm)."""
        pin = others.pop("pin", cls.pin)
        if isinstance(clearance, bool) or not isinstance(clearance, (int, float)) or not math.isfinite(clearance) \
                or clearance <= 0:
            raise HardwareError("clearance", f"must be a positive number of mm, got {clearance!r}")
        return cls(pin=pin, hole=pin + clearance, **others)

    @property
    def clearance(self) -> float:
        """Radial play of a pin in its hole: ``(hole - pin) / 2``."""
        return (self.hole - self.pin) / 2

    @property
    def min_hole_distance(self) -> float:
        """Two holes of one part need their centres at least this far apart: a hole and the wall."""
        return round(self.hole + self.wall, 9)

    @property
    def motor_hole_distance(self) -> float:
        """A hole's centre at least this far from the motor shaft's: the shaft's running hole (the shaft plus the
        pins' clearance), this hole and the wall between; never less than :attr:`min_hole_distance`.

        >>> Hardware(pin=2.0, hole=2.2).motor_hole_distance  # 3.2 mm around the shaft, a 2.2 mm hole, 2 mm wall
        4.7
        """
        running = MOTOR_SHAFT + self.hole - self.pin
        return max(self.min_hole_distance, round((running + self.hole) / 2 + self.wall, 9))

    @property
    def boss_radius(self) -> float:
        """Radius of material a hole needs around its centre: half the hole and the rim."""
        return round(self.hole / 2 + self.rim, 9)

    @property
    def min_arm(self) -> float:
        """The shortest arm (bar, crank, rocker arm, lever) that can carry a hole at each end."""
        return self.min_hole_distance

    def describe(self) -> str:
        """The pins and holes in words, for messages: ``"3 mm pins in 3.2 mm holes"``."""
        return f"{self.pin:g} mm pins in {self.hole:g} mm holes"

    def with_options(self, **changes) -> Hardware:
        """A copy with some settings changed (checked again)."""
        known = {f.name for f in fields(self)}
        unknown = set(changes) - known
        if unknown:
            raise HardwareError(sorted(unknown)[0], "no such hardware setting")
        return replace(self, **changes)


#: The defaults every layer reads: 3 mm pins, 3.2 mm holes, 2 mm wall, 1.5 mm rim, 4 mm plywood.
DEFAULT_HARDWARE = Hardware()


def default_hole(pin: float) -> float:
    """The hole a ``pin`` mm pin turns in when no hole is given: the pin plus the defaults' clearance (0.2 mm).

    >>> default_hole(2.0)
    2.2
    """
    return round(pin + (DEFAULT_HARDWARE.hole - DEFAULT_HARDWARE.pin), 9)
