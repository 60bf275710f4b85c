"""What motor it needs: the torque with a margin, and the speeds at which the quasi-static picture holds.

The analysis holds the mechanism in equilibrium at every step; turning it at a
speed ``w`` adds the torque that speeds up and slows down its parts. At a
steady motor speed that torque is ``1/2 dI/dmotor w^2``, with ``I`` the
mechanism's inertia seen from the motor (:attr:`Analysis.inertia_g_mm2`): the
motion stays smooth, with the torque curve the analysis predicts, while this
stays below a tenth of the peak torque.
"""

from __future__ import annotations

import math

import numpy as np

from chacra.analysis.statics import Analysis

__all__ = ["MARGIN", "MotorNeed", "motor_need", "motor_requirement"]

MARGIN = 2.0  # the torque asked of the motor: twice the predicted peak (friction and plywood vary)
_DYNAMIC_SHARE = 0.1  # inertia may add this share of the peak torque
_FASTEST_RPM = 1000.0  # quoted as "or more" beyond
_SLOWEST_RPM = 1.0  # slower, a cycle takes over a minute
_NEWTON_MM_PER_KG_CM = 98.0665


def _inertia_slope(analysis: Analysis) -> float:
    """Largest |dI/dmotor| over the cycle, g*mm^2 per radian."""
    inertia = np.asarray(analysis.inertia_g_mm2, dtype=float)
    if len(inertia) < 3:
        return 0.0
    step = math.radians(360.0 / len(inertia))
    slope = (np.roll(inertia, -1) - np.roll(inertia, 1)) / (2 * step)  # the steps cover one revolution
    return float(np.abs(slope).max())


class MotorNeed:
    """The motor a mechanism needs: ``torque_nmm`` (peak with the margin) and ``fastest_rpm``."""

    def __init__(self, peak_nmm: float, torque_nmm: float, fastest_rpm: float) -> None:
        self.peak_nmm = peak_nmm
        self.torque_nmm = torque_nmm
        self.fastest_rpm = fastest_rpm


def motor_need(analysis: Analysis) -> MotorNeed:
    """The torque to ask of the motor and the fastest smooth speed."""
    peak = max(analysis.peak_torque_nmm, analysis.largest_braking_nmm)
    slope = _inertia_slope(analysis)
    # 1/2 slope w^2 (g*mm^2/s^2 = 1e-9 N*m = 1e-6 N*mm) <= share x peak
    if slope > 0 and peak > 0:
        speed = math.sqrt(_DYNAMIC_SHARE * peak / (0.5 * slope * 1e-6))  # rad/s
        fastest = speed * 60 / (2 * math.pi)
    else:
        fastest = math.inf
    return MotorNeed(peak, MARGIN * peak, min(fastest, _FASTEST_RPM))


def motor_requirement(analysis: Analysis) -> str:
    """Lines on the motor to buy, for the assembly guide and the command line."""
    need = motor_need(analysis)
    # "at least": the figure shown is rounded up, and the kg*cm are those of the figure shown
    shown = max(math.ceil(need.torque_nmm - 1e-9), 1)
    kg_cm = math.ceil(shown / _NEWTON_MM_PER_KG_CM * 100 - 1e-9) / 100
    torque = (f"Motor torque: at least {shown} N*mm ({kg_cm:.2f} kg*cm), twice the "
              f"{need.peak_nmm:.1f} N*mm the mechanism needs at its peak, for the friction and the plywood "
              "that vary from build to build.")
    if need.fastest_rpm >= _FASTEST_RPM:
        speed = (f"Speed: from {_SLOWEST_RPM:g} rpm up; the parts are too light for their inertia to matter "
                 f"below {_FASTEST_RPM:g} rpm.")
    elif need.fastest_rpm <= _SLOWEST_RPM:
        speed = (f"Speed: below {need.fastest_rpm:.2g} rpm; faster, the parts' inertia adds more than "
                 f"{_DYNAMIC_SHARE:.0%} to the torque and the motion jerks.")
    else:
        speed = (f"Speed: {_SLOWEST_RPM:g} to {need.fastest_rpm:.0f} rpm keeps the motion smooth; faster, the "
                 f"parts' inertia adds more than {_DYNAMIC_SHARE:.0%} to the torque (a geared motor of a few rpm "
                 "suits it best).")
    return torque + "\n" + speed
