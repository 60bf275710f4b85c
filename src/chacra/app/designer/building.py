"""Build the page's character: design its mechanism, simulate one turn and say how to draw it."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from chacra.app.designer.documents import checked_draft
from chacra.errors import FormatError
from chacra.formats import mechanism_to_json
from chacra.kinematics import simulate
from chacra.model import Mechanism, Motion
from chacra.render import style
from chacra.render.shapes import body_shapes, pose_rows
from chacra.synthesis import DesignOptions, DesignReport, design_with_report

__all__ = ["BuildOptions", "build", "simulate_view", "report_view", "scene_view", "STEPS"]

#: Motor steps of the animation shown in the page.
STEPS = 360
#: Transmission angles below this (degrees) get a warning in the report.
LOW_TRANSMISSION_DEG = 30.0
#: Moment arms shorter than this (mm) get a warning in the report.
SHORT_MOMENT_ARM_MM = 1.0


@dataclass(frozen=True)
class BuildOptions:
    """The options of :func:`chacra.design`, as the page sends them."""

    alpha: float = 35.0
    seed: int = 0
    min_transmission: float = 25.0

    @classmethod
    def from_json(cls, value: Any, source: str = "options") -> BuildOptions:
        """Read ``{"alpha": 35, "seed": 0, "min_transmission": 25}`` (every key optional), checked like the CLI."""
        if value is None:
            return cls()
        if not isinstance(value, dict):
            raise FormatError(source, "", "expected an object")
        defaults = cls()
        alpha = _number(value.get("alpha", defaults.alpha), source, "alpha")
        seed = value.get("seed", defaults.seed)
        minimum = _number(value.get("min_transmission", defaults.min_transmission), source, "min_transmission")
        if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**32:
            raise FormatError(source, "seed", "expected a whole number from 0 to 4294967295")
        if not 0 < alpha < 90:
            raise FormatError(source, "alpha", f"must be between 0 and 90 degrees, got {alpha:g}")
        if not 0 <= minimum < 90:
            raise FormatError(source, "min_transmission", f"must be between 0 and 90 degrees, got {minimum:g}")
        return cls(alpha, seed, minimum)

    def design_options(self) -> DesignOptions:
        return DesignOptions(alpha_deg=self.alpha, seed=self.seed, min_transmission_deg=self.min_transmission)


def _number(value: Any, source: str, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise FormatError(source, path, "expected a number")
    return float(value)


def _round(value: float | None, digits: int = 2) -> float | None:
    return None if value is None else round(float(value), digits)


def report_view(report: DesignReport) -> dict[str, Any]:
    """The design report as the page's report panel lists it, with warnings."""
    connections = []
    for c in report.connections:
        warnings = []
        if c.smallest_transmission_deg < LOW_TRANSMISSION_DEG:
            warnings.append(f"low transmission angle ({c.smallest_transmission_deg:.0f}°): the joint may bind; "
                            "bring pose b closer or raise the minimum transmission angle")
        if c.moment_arm_mm is not None and c.moment_arm_mm < SHORT_MOMENT_ARM_MM:
            warnings.append(f"short moment arm ({c.moment_arm_mm:.1f} mm): the motor needs more torque; "
                            "raise alpha or enlarge the regions")
        connections.append({"parent": c.parent, "child": c.child, "connector": c.connector,
                            "trimmer_mm": [_round(c.trimmer_mm[0], 1), _round(c.trimmer_mm[1], 1)],
                            "moment_arm_mm": _round(c.moment_arm_mm, 1),
                            "smallest_transmission_deg": _round(c.smallest_transmission_deg, 1),
                            "warnings": warnings})
    verification = report.verification
    return {
        "connections": connections,
        "motor_deg_at_pose_b": _round(report.motor_deg_at_pose_b, 1),
        "verification": {
            "ok": verification.ok,
            "problems": list(verification.problems),
            "degrees_of_freedom": verification.degrees_of_freedom,
            "pose_b_motor_deg": _round(verification.pose_b_motor_deg, 1),
            "pose_b_error_mm": _round(verification.pose_b_error_mm, 4),
            "tolerance_mm": _round(verification.tolerance_mm, 2),
            "return_error_mm": _round(verification.return_error_mm, 4),
            "findings": [finding.describe() for finding in verification.findings],
            "smallest_singular_value": (None if verification.smallest_singular_value is None
                                        else float(f"{verification.smallest_singular_value:.3g}")),
        },
        "text": report.describe(),
    }


def _rounded(points: np.ndarray, digits: int = 3) -> list:
    return np.round(np.asarray(points, dtype=float), digits).tolist()


def scene_view(mechanism: Mechanism, motion: Motion) -> dict[str, Any]:
    """How to draw the mechanism and move it: shapes in body frames, colours by role, poses per step."""
    shapes = body_shapes(mechanism)
    colors = style.body_colors(mechanism)
    order = style.drawing_order(mechanism)
    depth = {body.id: index for index, body in enumerate(order)}
    pins: dict[str, list] = {body.id: [] for body in order}
    for joint in mechanism.joints:
        # a pin is drawn on whichever of its two bodies is in front, so that it is seen
        front_a = depth.get(joint.body_a, -1) >= depth.get(joint.body_b, -1)
        carrier, point = (joint.body_a, joint.point_a) if front_a else (joint.body_b, joint.point_b)
        if carrier in pins:
            pins[carrier].append({"at": _rounded(point), "motor": joint.id == mechanism.motor})
    rows = pose_rows(mechanism, motion)
    bodies = []
    for body in order:
        color = colors[body.id]
        bodies.append({"id": body.id, "role": body.role, "label": style.role_label(body.role),
                       "fill": color.fill, "edge": color.edge, "opacity": color.opacity, "layer": body.layer,
                       "shape": _rounded(shapes[body.id]), "pins": pins[body.id]})
    legend = [{"label": entry.label, "fill": entry.fill, "edge": entry.edge, "marker": entry.marker}
              for entry in style.legend_entries(mechanism)]
    return {"bodies": bodies, "legend": legend, "motor_color": style.MOTOR_COLOR,
            "motion": {"steps": motion.steps, "motor_deg": _rounded(motion.motor_deg, 2),
                       "poses": {body_id: _rounded(row, 3) for body_id, row in rows.items()},
                       "findings": [finding.describe() for finding in motion.findings]}}


def simulate_view(mechanism: Mechanism, steps: int = STEPS) -> dict[str, Any]:
    """Simulate one turn of ``mechanism`` and describe how to draw it."""
    return scene_view(mechanism, simulate(mechanism, steps=steps))


def build(document: dict[str, Any] | bytes | str, source: str = "<document>",
          options: BuildOptions | None = None) -> dict[str, Any]:
    """Design the page's character, simulate one turn and describe it all.

    Returns
    -------
    dict
        ``mechanism`` (the mechanism file's content), ``report`` (:func:`report_view`)
        and ``scene`` (:func:`scene_view`).

    Raises
    ------
    FormatError
        When the document is invalid, empty, or has parts not yet connected.
    DesignError
        When a connection cannot be built (``connection P -> C: reason; hint``).
    """
    options = options or BuildOptions()
    draft = checked_draft(document, source)
    if draft.character is None:
        raise FormatError(source, "components", "nothing to build yet: draw a part first")
    if draft.unconnected:
        raise FormatError(source, "connections",
                          f"not every part is connected yet ({', '.join(draft.unconnected)}): "
                          "connect each part to the character or delete it")
    if not draft.character.connections:
        raise FormatError(source, "connections", "nothing moves yet: draw a second part and connect it to the root")
    mechanism, report = design_with_report(draft.character, options.design_options())
    return {"mechanism": json.loads(mechanism_to_json(mechanism)), "report": report_view(report),
            "scene": simulate_view(mechanism)}
