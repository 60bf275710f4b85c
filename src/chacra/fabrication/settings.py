"""What the fabrication needs to know about the material, the pins, the laser and the sheets.

Every length is in millimetres. The defaults follow the paper (§6): 4 mm
plywood, metal pins at the joints, laser-cut parts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from chacra.hardware import DEFAULT_HARDWARE, MOTOR_SHAFT, Hardware

__all__ = ["ColourPreset", "COLOUR_PRESETS", "FabricationSettings"]


@dataclass(frozen=True)
class ColourPreset:
    """Stroke colours of the cut sheets, as CSS hex colours, and their DXF colour indices.

    Attributes
    ----------
    name : str
    outer_cut : str
        The outlines of the parts (cut last, so a part does not move while its holes are cut).
    inner_cut : str
        The holes.
    engrave : str
        The labels.
    annotation : str
        The 100 mm reference bar.
    """

    name: str
    outer_cut: str
    inner_cut: str
    engrave: str
    annotation: str


#: ``"default"``: red cut, blue engrave. ``"boxes"``: the colours of boxes.py
#: (black outer cut, blue inner cut, green etching, red annotations).
COLOUR_PRESETS: dict[str, ColourPreset] = {
    "default": ColourPreset("default", "#ff0000", "#ff0000", "#0000ff", "#0000ff"),
    "boxes": ColourPreset("boxes", "#000000", "#0000ff", "#00ff00", "#ff0000"),
}


@dataclass(frozen=True)
class FabricationSettings:
    """Material, pins, laser and sheets.

    Attributes
    ----------
    sheet_width, sheet_height : float
        The material sheet (mm).
    sheet_margin : float
        No part comes closer than this to a sheet's edge.
    part_spacing : float
        Parts on a sheet stay at least this far apart.
    thickness : float
        Material thickness: every layer is one sheet of it.
    layer_gap : float
        Gap between neighbouring layers (a washer's thickness), so that they slide freely.
    kerf : float
        Width of material the laser burns away. With ``compensate_kerf``
        outlines are grown and holes shrunk by half of it, so parts come out
        at their nominal size.
    compensate_kerf : bool
    pin : float
        Diameter of the metal pins at the joints.
    hole : float
        Diameter of a pin's hole in a part that turns on it (a running fit).
    press_fit : bool
        Whether one part on every pin holds it tight (the ground when it is
        on the pin, else the back-most part); the others turn on it.
    press_fit_hole : float or None
        Hole of the part that holds the pin; ``pin - 0.1`` when None.
    min_wall : float
        Material left between two holes of a part (:attr:`chacra.hardware.Hardware.wall`).
    rim : float
        Material left around every hole, to the outline (:attr:`chacra.hardware.Hardware.rim`).
    bar_width : float
        Width of the rounded slots cut for bars (at least ``hole + 2 min_wall``).
    pin_overhang : float
        How far a pin stands out of the front and back parts of its stack (for a cap or a drop of glue).
    motor_shaft : float
        Diameter of the motor's D-shaft; the part it turns gets a D-shaped hole.
    motor_shaft_flat : float
        Across the flat of the D-shaft.
    motion_clearance : float
        Two parts in the same layer never come closer than this during the motion.
    check_steps : int
        Motor steps per revolution at which the motion is checked (parts are
        grown by half of how far they move between two steps, so that a
        contact between steps is caught too).
    cut_spacers : bool
        Whether the spacer rings that fill empty layers on a pin are cut from the sheets too.
    colours : str
        A key of :data:`COLOUR_PRESETS`.
    label_height : float
        Largest height of the engraved letters; labels shrink to fit a part, down to ``min_label_height``.
    min_label_height : float
        Smallest engraved letters (mm); a part too small for them gets its label beside it, with a leader.
    nesting_resolution : float
        Cell size of the grid on which parts are laid on the sheets.
    arc_tolerance : float
        Largest distance between an arc and the straight segments that stand for it.
    """

    sheet_width: float = 600.0
    sheet_height: float = 400.0
    sheet_margin: float = 5.0
    part_spacing: float = 3.0
    thickness: float = DEFAULT_HARDWARE.thickness
    layer_gap: float = 0.5
    kerf: float = 0.15
    compensate_kerf: bool = True
    pin: float = DEFAULT_HARDWARE.pin
    hole: float = DEFAULT_HARDWARE.hole
    press_fit: bool = False
    press_fit_hole: float | None = None
    min_wall: float = DEFAULT_HARDWARE.wall
    rim: float = DEFAULT_HARDWARE.rim
    bar_width: float = 8.0
    pin_overhang: float = 0.5
    motor_shaft: float = MOTOR_SHAFT
    motor_shaft_flat: float = 2.5
    motion_clearance: float = 1.0
    check_steps: int = 180
    cut_spacers: bool = True
    colours: str = "default"
    label_height: float = 5.0
    min_label_height: float = 2.0
    nesting_resolution: float = 1.0
    arc_tolerance: float = 0.02

    def __post_init__(self) -> None:
        positive = ("sheet_width", "sheet_height", "thickness", "pin", "hole", "min_wall", "bar_width",
                    "motor_shaft", "motor_shaft_flat", "label_height", "min_label_height", "nesting_resolution",
                    "arc_tolerance")
        non_negative = ("rim", "sheet_margin", "part_spacing", "layer_gap", "kerf", "pin_overhang", "motion_clearance")
        for name in positive:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name}: must be a positive number of mm, got {value!r}")
        for name in non_negative:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"{name}: must be a number of mm, at least 0, got {value!r}")
        if self.hole <= self.pin:
            raise ValueError(f"hole: must be larger than the pin ({self.pin:g} mm) to turn on it, got {self.hole:g}")
        if self.press_fit_hole is not None and not 0 < self.press_fit_hole <= self.pin:
            raise ValueError(f"press_fit_hole: must be positive and at most the pin ({self.pin:g} mm), "
                             f"got {self.press_fit_hole:g}")
        if self.motor_shaft_flat >= self.motor_shaft:
            raise ValueError(f"motor_shaft_flat: must be less than the shaft ({self.motor_shaft:g} mm)")
        if self.kerf >= self.hole:
            raise ValueError(f"kerf: must be less than the hole ({self.hole:g} mm), got {self.kerf:g}")
        if self.colours not in COLOUR_PRESETS:
            raise ValueError(f"colours: must be one of {', '.join(COLOUR_PRESETS)}, got {self.colours!r}")
        if not isinstance(self.check_steps, int) or self.check_steps < 12:
            raise ValueError(f"check_steps: must be a whole number of at least 12, got {self.check_steps!r}")
        if self.min_label_height > self.label_height:
            raise ValueError("min_label_height: must not exceed label_height")
        usable = min(self.sheet_width, self.sheet_height) - 2 * self.sheet_margin
        if usable <= self.part_spacing:
            raise ValueError(f"sheet_margin: the {self.sheet_margin:g} mm margins leave no room on a "
                             f"{self.sheet_width:g} x {self.sheet_height:g} mm sheet")

    # derived sizes -----------------------------------------------------------------------------------------------

    @property
    def hardware(self) -> Hardware:
        """The pins, holes, walls and thickness of these settings, as synthesis and the checks read them."""
        return Hardware(pin=self.pin, hole=self.hole, wall=self.min_wall, rim=self.rim, thickness=self.thickness)

    @classmethod
    def from_hardware(cls, hardware: Hardware, **others) -> FabricationSettings:
        """Settings for ``hardware``, the rest at their defaults or as given."""
        return cls(pin=hardware.pin, hole=hardware.hole, min_wall=hardware.wall, rim=hardware.rim,
                   thickness=hardware.thickness, **others)

    @property
    def palette(self) -> ColourPreset:
        return COLOUR_PRESETS[self.colours]

    @property
    def held_hole(self) -> float:
        """Diameter of the hole of the part that holds a pin tight (press fit)."""
        return self.press_fit_hole if self.press_fit_hole is not None else self.pin - 0.1

    @property
    def slot_width(self) -> float:
        """Width of a bar: ``bar_width``, or wider when the holes need it."""
        return max(self.bar_width, self.hole + 2 * self.min_wall)

    @property
    def boss_radius(self) -> float:
        """Radius of material a hole needs around it: half the hole plus the wall."""
        return max(self.hole, self.motor_shaft) / 2 + self.min_wall

    @property
    def min_hole_distance(self) -> float:
        """Two holes of one part need their centres at least this far apart."""
        return self.hole + self.min_wall

    @property
    def spacer_diameter(self) -> float:
        """Outer diameter of a spacer ring on a pin: its hole and a rim around it (as every hole of a part has)."""
        return self.hole + 2 * self.rim

    @property
    def pitch(self) -> float:
        """Distance from one layer to the next: the material and the gap."""
        return self.thickness + self.layer_gap

    @property
    def kerf_offset(self) -> float:
        """How far cut lines move outward from outlines (and inward into holes)."""
        return self.kerf / 2 if self.compensate_kerf else 0.0

    def arc_segments(self, radius: float) -> int:
        """Segments per quarter circle that keep an arc of ``radius`` within ``arc_tolerance``."""
        if radius <= self.arc_tolerance:
            return 2
        step = 2 * math.acos(max(-1.0, 1 - self.arc_tolerance / radius))
        return max(2, math.ceil((math.pi / 2) / step))

    def with_options(self, **changes) -> FabricationSettings:
        """A copy with some settings changed (checked again)."""
        known = {f.name for f in fields(self)}
        unknown = set(changes) - known
        if unknown:
            raise ValueError(f"{sorted(unknown)[0]}: no such fabrication setting")
        return replace(self, **changes)
