"""Self-contained SVG pictures of a mechanism: an animation that plays without script, and stills.

Each body is drawn once, in its own frame, inside two nested groups: the outer
one carries the translation, the inner one the rotation, both animated with
SMIL ``<animateTransform>`` (``calcMode="linear"``, looping forever), which
Chromium and Firefox play natively. Rotations are unwrapped so that a crank
turning through 359 -> 0 degrees keeps turning the same way, and the loop is
closed with a copy of step 0 so the last step eases back into the first. The
model's y axis points up; the drawing group flips it.
"""

from __future__ import annotations

from dataclasses import dataclass
from xml.sax.saxutils import escape, quoteattr

import numpy as np

from chacra.model import Body, Mechanism, Motion
from chacra.render import style
from chacra.render.shapes import body_shapes, frame_bounds, pin_trails, pose_rows

__all__ = ["animated_svg", "still_svg", "loop_rows"]

_SWATCH_PX = 14
_LEGEND_ROW_PX = 22
_MOVING_TOLERANCE = 1e-6
_SHADOW = (
    '<defs><filter id="shadow" x="-5%" y="-5%" width="110%" height="115%">'
    '<feDropShadow dx="1" dy="1.6" stdDeviation="1.4" flood-color="#3b3024" flood-opacity="0.22"/>'
    "</filter></defs>"
)


@dataclass(frozen=True)
class _Layout:
    """Where the drawing sits on the page: page size and the mm-to-pixel map."""

    width: float
    height: float
    scale: float
    left: float
    top: float
    bounds: tuple[float, float, float, float]
    legend_rows: list[list[tuple[style.LegendEntry, float]]]

    @property
    def drawing_height(self) -> float:
        return (self.bounds[3] - self.bounds[1]) * self.scale

    @property
    def transform(self) -> str:
        xmin, ymin = self.bounds[0], self.bounds[1]
        return (
            f"translate({_number(self.left)},{_number(self.top + self.drawing_height)}) "
            f"scale({_number(self.scale, 6)},{_number(-self.scale, 6)}) translate({_number(-xmin)},{_number(-ymin)})"
        )


def _number(value: float, digits: int = 3) -> str:
    """Shortest decimal text of ``value`` with at most ``digits`` decimals."""
    text = f"{float(value):.{digits}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "", "-") else text


def _path_data(points: np.ndarray) -> str:
    """SVG path ``d`` of a closed polygon of shape (n, 2)."""
    head, *rest = (f"{_number(x)} {_number(y)}" for x, y in points)
    return "M" + head + "".join(" L" + point for point in rest) + " Z"


def loop_rows(rows: np.ndarray) -> np.ndarray:
    """Pose rows ready to loop: rotations unwrapped, closed by a copy of the first row.

    Parameters
    ----------
    rows : ndarray, shape (steps, 3)
        ``[rotation_deg, tx, ty]`` per step.

    Returns
    -------
    ndarray, shape (steps + 1, 3)
        The last row is the first row again, its rotation shifted by whole
        turns to lie within half a turn of the last step's rotation.
    """
    looped = np.asarray(rows, dtype=float).copy()
    looped[:, 0] = np.degrees(np.unwrap(np.radians(looped[:, 0])))
    closing = looped[0].copy()
    closing[0] = looped[-1, 0] + (looped[0, 0] - looped[-1, 0] + 180.0) % 360.0 - 180.0
    return np.vstack([looped, closing])


def _is_moving(rows: np.ndarray) -> bool:
    return bool(np.ptp(rows, axis=0).max() > _MOVING_TOLERANCE) if len(rows) > 1 else False


def _legend_width(entry: style.LegendEntry) -> float:
    return _SWATCH_PX + 6 + 0.56 * style.LEGEND_FONT_PX * len(entry.label) + 18


def _legend_rows(entries: list[style.LegendEntry], width: float) -> list[list[tuple[style.LegendEntry, float]]]:
    """Legend entries wrapped into rows that fit ``width`` px; each item with its own width."""
    rows: list[list[tuple[style.LegendEntry, float]]] = [[]]
    used = 0.0
    for entry in entries:
        item = _legend_width(entry)
        if rows[-1] and used + item > width:
            rows.append([])
            used = 0.0
        rows[-1].append((entry, item))
        used += item
    return rows


def _layout(mechanism: Mechanism, motion: Motion, width_px: float) -> _Layout:
    bounds = frame_bounds(mechanism, motion)
    span_x, span_y = bounds[2] - bounds[0], bounds[3] - bounds[1]
    usable = width_px - 2 * style.PADDING_PX
    scale = min(usable / span_x, 0.9 * width_px / span_y)
    legend = _legend_rows(style.legend_entries(mechanism), usable)
    legend_height = style.LEGEND_BAND_PX + _LEGEND_ROW_PX * (len(legend) - 1)
    height = style.TITLE_BAND_PX + span_y * scale + legend_height
    left = (width_px - span_x * scale) / 2
    return _Layout(float(width_px), float(np.ceil(height)), scale, left, style.TITLE_BAND_PX, bounds, legend)


def _key_times(count: int) -> str:
    return ";".join(_number(value, 5) for value in np.linspace(0.0, 1.0, count))


def _animation(kind: str, values: list[str], duration_s: float) -> str:
    return (
        f'<animateTransform attributeName="transform" type="{kind}" calcMode="linear" '
        f'dur="{_number(duration_s)}s" repeatCount="indefinite" keyTimes="{_key_times(len(values))}" '
        f'values="{";".join(values)}"/>'
    )


def _translate(row) -> str:
    return f"{_number(row[1])},{_number(row[2])}"


def _pin_markup(point, radius: float, motor: bool) -> str:
    """A pin drawn as a rivet: a light disc with a dark rim and centre; the motor's is larger and warm."""
    x, y = _number(point[0]), _number(point[1])
    fill = style.MOTOR_COLOR if motor else style.PIN_FILL
    outer = radius * (style.MOTOR_PIN_SCALE if motor else 1.0)
    centre_fill = style.PIN_FILL if motor else style.INK
    return (
        f'<circle class="pin{" motor" if motor else ""}" cx="{x}" cy="{y}" r="{_number(outer)}" fill="{fill}" '
        f'stroke="{style.INK}" stroke-width="{style.PIN_EDGE_WIDTH_PX}" vector-effect="non-scaling-stroke"/>'
        f'<circle cx="{x}" cy="{y}" r="{_number(outer * 0.32)}" fill="{centre_fill}"/>'
    )


def _pins_by_body(mechanism: Mechanism, order: list[Body]) -> dict[str, list[tuple[np.ndarray, bool]]]:
    """Each pin on the front-most of its two bodies (so it is never hidden by them), in that body's frame."""
    depth = {body.id: index for index, body in enumerate(order)}
    pins: dict[str, list[tuple[np.ndarray, bool]]] = {body.id: [] for body in order}
    for joint in mechanism.joints:
        front_is_b = depth.get(joint.body_b, -1) > depth.get(joint.body_a, -1)
        body_id, point = (joint.body_b, joint.point_b) if front_is_b else (joint.body_a, joint.point_a)
        if body_id in pins:
            pins[body_id].append((np.asarray(point, dtype=float), joint.id == mechanism.motor))
    return pins


def _body_group(body: Body, content: str, rows: np.ndarray, duration_s: float) -> str:
    """The two nested groups of one body; animated when ``rows`` (shape (steps, 3)) change."""
    first = rows[0]
    outer_open = (
        f'<g class="body" data-body={quoteattr(body.id)} data-role={quoteattr(body.role)} '
        f'transform="translate({_translate(first)})">'
    )
    inner_open = f'<g transform="rotate({_number(first[0])})">'
    looped = loop_rows(rows)
    if _is_moving(rows[:, 1:]):
        outer_open += _animation("translate", [_translate(row) for row in looped], duration_s)
    if _is_moving(rows[:, :1]):
        inner_open += _animation("rotate", [_number(row[0]) for row in looped], duration_s)
    return outer_open + inner_open + content + "</g></g>"


def _body_content(body: Body, shape: np.ndarray, colors: style.BodyColors, pins, pin_radius: float) -> str:
    title = escape(body.name or body.id)
    path = (
        f'<path d="{_path_data(shape)}" fill="{colors.fill}" fill-opacity="{colors.opacity}" '
        f'stroke="{colors.edge}" stroke-width="{style.EDGE_WIDTH_PX}" stroke-linejoin="round" '
        f'vector-effect="non-scaling-stroke"><title>{title} ({escape(body.role)})</title></path>'
    )
    return path + "".join(_pin_markup(point, pin_radius, motor) for point, motor in pins)


def _trails(mechanism: Mechanism, motion: Motion, order: list[Body]) -> str:
    """Faint dashed paths traced by every moving pin over the whole motion."""
    colors = style.body_colors(mechanism)
    depth = {body.id: index for index, body in enumerate(order)}
    lines = []
    for joint_id, path in pin_trails(mechanism, motion).items():
        joint = mechanism.joint(joint_id)
        front = max((joint.body_a, joint.body_b), key=lambda body_id: depth.get(body_id, -1))
        points = " ".join(f"{_number(x, 2)},{_number(y, 2)}" for x, y in path)
        lines.append(
            f'<polygon class="trail" points="{points}" fill="none" stroke="{colors[front].edge}" '
            f'stroke-opacity="{style.TRAIL_OPACITY}" stroke-width="{style.TRAIL_WIDTH_PX}" '
            f'stroke-dasharray="3 4" stroke-linecap="round" vector-effect="non-scaling-stroke"/>'
        )
    return "".join(lines)


def _drawing(mechanism: Mechanism, motion: Motion, layout: _Layout, step: int | None, duration_s: float) -> str:
    """The flipped group with trails and every body; ``step`` None animates the whole motion."""
    order = style.drawing_order(mechanism)
    shapes, colors, rows = body_shapes(mechanism), style.body_colors(mechanism), pose_rows(mechanism, motion)
    pins = _pins_by_body(mechanism, order)
    pin_radius = style.pin_radius_mm(layout.scale)
    groups = {"component": [], "part": []}
    for body in order:
        body_rows = rows[body.id] if step is None else rows[body.id][step : step + 1]
        content = _body_content(body, shapes[body.id], colors[body.id], pins[body.id], pin_radius)
        groups["component" if body.role == "component" else "part"].append(
            _body_group(body, content, body_rows, duration_s)
        )
    flip = f'transform="{layout.transform}"'
    return (
        f'<g class="drawing">'
        f'<g filter="url(#shadow)"><g class="components" {flip}>{"".join(groups["component"])}</g></g>'
        f'<g class="trails" {flip}>{_trails(mechanism, motion, order)}</g>'
        f'<g filter="url(#shadow)"><g class="parts" {flip}>{"".join(groups["part"])}</g></g></g>'
    )


def _legend_swatch(entry: style.LegendEntry, x: float, y: float) -> str:
    if entry.marker == "motor":
        radius = _SWATCH_PX / 2
        return _pin_markup((x + radius, y), radius / style.MOTOR_PIN_SCALE, True)
    return (
        f'<rect x="{_number(x)}" y="{_number(y - _SWATCH_PX / 2)}" width="{_SWATCH_PX}" height="{_SWATCH_PX}" '
        f'rx="3" fill="{entry.fill}" stroke="{entry.edge}" stroke-width="1.2"/>'
    )


def _legend(layout: _Layout) -> str:
    """Rows of swatches and labels, centred below the drawing."""
    items = []
    top = layout.top + layout.drawing_height + style.LEGEND_BAND_PX / 2
    for row_index, row in enumerate(layout.legend_rows):
        y = top + row_index * _LEGEND_ROW_PX
        x = (layout.width - sum(width for _, width in row)) / 2
        for entry, width in row:
            items.append(_legend_swatch(entry, x, y))
            items.append(
                f'<text x="{_number(x + _SWATCH_PX + 6)}" y="{_number(y)}" dominant-baseline="central">'
                f"{escape(entry.label)}</text>"
            )
            x += width
    return (
        f'<g class="legend" font-size="{style.LEGEND_FONT_PX}" fill="{style.INK}">' + "".join(items) + "</g>"
    )


def _heading(mechanism: Mechanism, motion: Motion, layout: _Layout) -> str:
    name = escape(mechanism.character or motion.mechanism or "mechanism")
    added = sum(1 for body in mechanism.bodies if body.role != "component")
    summary = f"{len(mechanism.components)} character parts · {added} added parts · {len(mechanism.joints)} joints"
    baseline = style.TITLE_BAND_PX / 2 + style.TITLE_FONT_PX * 0.35
    title = (
        f'<text class="title" x="{style.PADDING_PX}" y="{_number(baseline)}" font-size="{style.TITLE_FONT_PX}" '
        f'font-weight="600" fill="{style.INK}">{name}</text>'
    )
    needed = 0.64 * style.TITLE_FONT_PX * len(name) + 0.56 * style.LEGEND_FONT_PX * len(summary) + 24
    if needed > layout.width - 2 * style.PADDING_PX:
        return title
    return title + (
        f'<text class="summary" x="{_number(layout.width - style.PADDING_PX)}" y="{_number(baseline)}" '
        f'font-size="{style.LEGEND_FONT_PX}" fill="{style.MUTED_INK}" text-anchor="end">{summary}</text>'
    )


def _document(mechanism: Mechanism, motion: Motion, width_px: float, step: int | None, duration_s: float) -> bytes:
    layout = _layout(mechanism, motion, width_px)
    width, height = _number(layout.width), _number(layout.height)
    name = escape(mechanism.character or motion.mechanism or "mechanism")
    text = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="{escape(style.FONT_FAMILY)}">'
        f"<title>{name}</title>{_SHADOW}"
        f'<rect class="background" width="100%" height="100%" fill="{style.BACKGROUND}"/>'
        f"{_heading(mechanism, motion, layout)}"
        f"{_drawing(mechanism, motion, layout, step, duration_s)}"
        f"{_legend(layout)}</svg>\n"
    )
    return text.encode("utf-8")


def animated_svg(mechanism: Mechanism, motion: Motion, *, duration_s: float = 6.0, width_px: int = 800) -> bytes:
    """A self-contained SVG that plays one motor revolution in a loop, with no script.

    Parameters
    ----------
    mechanism : Mechanism
    motion : Motion
        ``poses`` of shape (steps, 3) per body; a body it does not list stays at its ``pose_a``.
    duration_s : float
        Seconds per revolution.
    width_px : int
        Width of the picture; the height follows the mechanism's proportions.

    Returns
    -------
    bytes
        UTF-8 SVG document.
    """
    if duration_s <= 0:
        raise ValueError(f"duration_s must be positive, got {duration_s}")
    return _document(mechanism, motion, width_px, None, duration_s)


def still_svg(mechanism: Mechanism, motion: Motion, step: int, *, width_px: int = 800) -> bytes:
    """An SVG of the mechanism at one step of ``motion`` (same look as :func:`animated_svg`).

    Parameters
    ----------
    mechanism : Mechanism
    motion : Motion
    step : int
        Row of the motion's ``poses`` arrays (shape (steps, 3)); negative counts from the end.
    width_px : int

    Returns
    -------
    bytes
        UTF-8 SVG document.
    """
    step = _checked_step(motion, step)
    return _document(mechanism, motion, width_px, step, 1.0)


def _checked_step(motion: Motion, step: int) -> int:
    steps = max(motion.steps, 1)
    if not -steps <= step < steps:
        raise IndexError(f"step {step} is outside the motion's {steps} steps")
    return step % steps
