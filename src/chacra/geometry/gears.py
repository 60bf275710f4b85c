"""Involute spur gears: outlines, sizes and the phase that makes two gears mesh."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["MIN_TEETH", "PRESSURE_ANGLE_DEG", "spur_gear_outline", "pitch_radius", "mesh_phase", "min_teeth"]

#: Standard pressure angle (degrees).
PRESSURE_ANGLE_DEG = 20.0


def min_teeth(pressure_angle_deg: float = PRESSURE_ANGLE_DEG) -> int:
    """Fewest teeth a full-depth gear can have without undercut: ``2 / sin^2(alpha)``, rounded up."""
    return math.ceil(2.0 / math.sin(math.radians(pressure_angle_deg)) ** 2 - 1e-9)


#: Fewest teeth without undercut at the standard pressure angle (17).
MIN_TEETH = min_teeth()


def pitch_radius(teeth: int, module: float) -> float:
    """Pitch radius ``m z / 2`` (mm)."""
    return module * teeth / 2.0


def _involute(angle: np.ndarray) -> np.ndarray:
    return np.tan(angle) - angle


def spur_gear_outline(teeth: int, module: float, pressure_angle_deg: float = PRESSURE_ANGLE_DEG,
                      backlash: float = 0.1, flank_points: int = 6) -> np.ndarray:
    """The outline of an involute spur gear centred at the origin, a tooth centred on the +x axis.

    Parameters
    ----------
    teeth : int
    module : float
        mm per tooth of pitch diameter.
    backlash : float
        Circumferential play (mm at the pitch circle), taken off each tooth.

    Returns
    -------
    ndarray, shape (n, 2)
        Counter-clockwise polygon: root circle, involute flanks, tip land, for every tooth.
    """
    pitch = pitch_radius(teeth, module)
    base = pitch * math.cos(math.radians(pressure_angle_deg))
    outer = pitch + module
    root = max(pitch - 1.25 * module, 0.5 * module)
    half_pitch_angle = (math.pi * module / 2 - backlash) / (2 * pitch)  # half a tooth, at the pitch circle
    pitch_involute = _involute(math.radians(pressure_angle_deg))
    start = max(base, root)
    radii = np.linspace(start, outer, flank_points)
    pressure = np.arccos(np.clip(base / radii, -1.0, 1.0))
    half_angles = half_pitch_angle + pitch_involute - _involute(pressure)  # flank angle from the tooth's centre
    points = []
    step = 2 * math.pi / teeth
    for k in range(teeth):
        centre = k * step
        # up the trailing flank (from the root), over the tip, down the leading flank
        rising = [(r, centre - a) for r, a in zip(radii, half_angles)]
        falling = [(r, centre + a) for r, a in zip(radii[::-1], half_angles[::-1])]
        if root < start:  # radial line below the base circle
            rising.insert(0, (root, centre - half_angles[0]))
            falling.append((root, centre + half_angles[0]))
        points += rising + falling
    polar = np.array(points)
    return np.column_stack([polar[:, 0] * np.cos(polar[:, 1]), polar[:, 0] * np.sin(polar[:, 1])])


def mesh_phase(driver_angle: float, driver_teeth: int, driver_centre: complex, driven_teeth: int,
               driven_centre: complex) -> float:
    """The driven gear's rotation (radians) that meshes it with the driver.

    Gears are drawn with a tooth on their +x axis and turned by their rotation.
    Measured in teeth along the line of centres, the driver's phase ``p``
    and the driven gear's must add up to half a tooth (a tooth faces a gap),
    and stay so as the gears roll at the ratio ``-z_driver / z_driven``.
    """
    toward = math.atan2((driven_centre - driver_centre).imag, (driven_centre - driver_centre).real)
    back = toward + math.pi
    phase = driver_teeth * (driver_angle - toward)
    return back + (math.pi - phase) / driven_teeth
