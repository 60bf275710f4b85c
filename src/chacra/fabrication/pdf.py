"""The assembly guide as a PDF: bill of materials, every pin's stack from back to front, pictures of the poses.

Drawn with matplotlib (its PDF backend; the text can be searched and copied).
The document is reproducible: no creation date.
"""

from __future__ import annotations

import io
import textwrap

import numpy as np
from matplotlib import colormaps
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch

from chacra.fabrication.plan import FabricationPlan
from chacra.fabrication.sheets import Sheets
from chacra.geometry import Transform

__all__ = ["assembly_guide", "guide_lines"]

_PAGE = (8.27, 11.69)  # A4 portrait, inches
_LINES_PER_PAGE = 78
_FONT = {"family": "DejaVu Sans Mono", "size": 7.2}


def _size(outline: np.ndarray) -> str:
    extent = np.ptp(np.asarray(outline), axis=0)
    return f"{extent[0]:.0f} x {extent[1]:.0f}"


def guide_lines(plan: FabricationPlan, sheets: Sheets, problems=None) -> list[str]:
    """The guide's text, line by line (lines starting with ``#`` are headings, ``\\f`` starts a page)."""
    settings, mechanism = plan.settings, plan.mechanism
    lines = [f"# {mechanism.character}: assembly guide", ""]
    lines += [f"{len(plan.parts)} parts in {plan.layering.count} layers (at least {plan.layering.lower_bound} "
              f"are needed), {len(sheets.drawings)} sheet(s) of {settings.sheet_width:g} x {settings.sheet_height:g} mm,"
              f" {len(plan.pins)} pins.",
              f"Material {settings.thickness:g} mm thick, layers {settings.pitch:g} mm apart "
              f"({settings.layer_gap:g} mm washers between them). Layer 0 is the back: the ground part "
              f"{mechanism.ground}, with the motor behind it.",
              f"Pins {settings.pin:g} mm in {settings.hole:g} mm holes"
              + (f"; the part marked 'holds it' presses onto its pin ({settings.held_hole:g} mm hole)"
                 if settings.press_fit else "") + f"; kerf {settings.kerf:g} mm "
              + ("compensated." if settings.compensate_kerf else "not compensated."), ""]
    errors = [p for p in (plan.errors if problems is None else problems) if p.severity == "error"]
    notes = [p for p in plan.problems if p.severity != "error"]
    if errors:
        lines += ["# Problems to fix before cutting", ""]
        for problem in errors:
            lines += textwrap.wrap("! " + problem.describe(), 110, subsequent_indent="  ")
        lines.append("")
    if notes:
        lines += ["# Changes made to make the parts", ""]
        for problem in notes:
            lines += textwrap.wrap("- " + problem.describe(), 110, subsequent_indent="  ")
        lines.append("")

    lines += ["\f", "# Bill of materials", "", "## Parts", "",
              f"{'no.':>4}  {'part':<40} {'role':<11} {'layer':>5} {'sheet':>5}  {'size (mm)':>11}  label"]
    for index, part in enumerate(plan.parts):
        label = sheets.labels.get(part.body)
        lines.append(f"{index + 1:>4}  {part.body:<40} {part.role:<11} {plan.layers[part.body]:>5} "
                     f"{sheets.sheet_of(part.body):>5}  {_size(part.outline):>11}  {label.text if label else '(none)'}")
    lines += ["", "## Pins", "", f"{'pin':<12} {'diameter':>8} {'length':>8} {'layers':>8} {'spacers':>8} "
                                   f"{'washers':>8}  joints"]
    for pin in plan.pins:
        spacers = sum(s.rings for s in pin.spacers)
        lines.append(f"{pin.id:<12} {pin.diameter:>6.1f}mm {pin.length:>6.1f}mm {pin.back:>3}-{pin.front:<4} "
                     f"{spacers:>8} {pin.washers:>8}  {', '.join(pin.joints)}")
    total_rings = sum(s.rings for pin in plan.pins for s in pin.spacers)
    total_washers = sum(pin.washers for pin in plan.pins)
    lines += ["", "## Spacers and washers", "",
              f"{total_rings} spacer rings ({settings.spacer_diameter:g} mm across, {settings.thickness:g} mm thick, "
              f"{'cut on the sheets' if settings.cut_spacers else 'not cut: use tubes of the lengths below'}), "
              f"{total_washers} washers ({settings.layer_gap:g} mm thick) for {settings.pin:g} mm pins."]
    for pin in plan.pins:
        for spacer in pin.spacers:
            layers = ", ".join(str(layer) for layer in spacer.layers)
            lines.append(f"  {pin.id}: spacer {spacer.length:.1f} mm long across layer(s) {layers} "
                         f"({spacer.rings} ring(s))")
    motor = next((pin for pin in plan.pins if pin.motor), None)
    lines += ["", "## Motor", ""]
    if motor is not None:
        x, y = motor.position
        lines += [f"One geared motor (about 10 to 60 rpm) with a {settings.motor_shaft:g} mm D-shaft "
                  f"({settings.motor_shaft_flat:g} mm across the flat), e.g. an N20 gear motor.",
                  f"Mount it behind {mechanism.ground} (layer 0) with its shaft through the hole at "
                  f"({x:.1f}, {y:.1f}) mm; the shaft turns {motor.holder} (D-shaped hole, layer "
                  f"{plan.layers[motor.holder]}) and must stand {motor.length:.1f} mm out of the back part's back face.",
                  f"Motor joint: {mechanism.motor}. Turn it one way only; one turn swings the character from pose A "
                  "to pose B and back."]
    lines += ["\f", "# Pins, stack by stack (back to front)", ""]
    for pin in plan.pins:
        kind = "motor shaft" if pin.motor else f"pin {pin.diameter:g} x {pin.length:.1f} mm"
        x, y = pin.position
        lines.append(f"{pin.id} ({kind}) at ({x:.1f}, {y:.1f}) in pose A, joints {', '.join(pin.joints)}:")
        for entry in pin.stack:
            if entry.body is None:
                lines.append(f"    layer {entry.layer:>2}: spacer ring")
            else:
                held = " (holds the pin)" if entry.holds_pin else ""
                turned = " (turned by the shaft)" if pin.motor and entry.body == pin.holder else ""
                lines.append(f"    layer {entry.layer:>2}: part {plan.number(entry.body)} {entry.body}{held}{turned}")
        lines.append("")
    lines += ["# Order of assembly", "",
              f"Lay {mechanism.ground} (layer 0) face down with the motor fitted. Then, layer by layer from the "
              "back, put every part on its pins, with a washer between neighbours and spacer rings where the "
              "stacks above say 'spacer ring'. Secure each pin's front end (a cap or a drop of glue)."]
    for layer in range(plan.layering.count):
        members = [f"{plan.number(p.body)} {p.body}" for p in plan.parts if plan.layers[p.body] == layer]
        lines += textwrap.wrap(f"layer {layer:>2}: " + "; ".join(members), 110, subsequent_indent="           ")
    return lines


def _wrapped(lines: list[str], width: int = 118) -> list[str]:
    out = []
    for line in lines:
        if len(line) <= width or line.startswith("#"):
            out.append(line)
        else:
            out += textwrap.wrap(line, width, subsequent_indent="  ")
    return out


def _text_pages(pdf: PdfPages, lines: list[str]) -> None:
    pages, page = [], []
    for line in _wrapped(lines):
        if line == "\f":
            if page:
                pages.append(page)
            page = []
            continue
        page.append(line)
        if len(page) >= _LINES_PER_PAGE:
            pages.append(page)
            page = []
    if page:
        pages.append(page)
    step = 0.0121
    for content in pages:
        figure = Figure(figsize=_PAGE)
        y, block, block_top = 0.965, [], None

        def flush():
            if block:  # one text object per block of plain lines: far faster than one per line
                figure.text(0.06, block_top, "\n".join(block), fontdict=_FONT, va="baseline", linespacing=1.21)
                block.clear()

        for line in content:
            if line.startswith("#"):
                flush()
                heading = line.lstrip("#").strip()
                size = 9.5 if line.startswith("## ") else 13
                figure.text(0.06, y, heading, fontsize=size, fontweight="bold", family="DejaVu Sans")
            else:
                if not block:
                    block_top = y
                block.append(line)
            y -= step
        flush()
        pdf.savefig(figure)


def _pose(plan: FabricationPlan, pose: str) -> dict[str, Transform]:
    mechanism = plan.mechanism
    if pose == "a":
        return {body.id: body.pose_a for body in mechanism.bodies}
    if all(body.pose_b is not None for body in mechanism.bodies):
        return {body.id: body.pose_b for body in mechanism.bodies}
    step = plan.motion.steps // 2
    return {body.id: Transform.from_row(plan.motion.poses[body.id][step]) if body.id in plan.motion.poses
            else body.pose_a for body in mechanism.bodies}


def _pose_page(pdf: PdfPages, plan: FabricationPlan) -> None:
    figure = Figure(figsize=_PAGE)
    figure.suptitle(f"{plan.mechanism.character}: pose A (top) and pose B (bottom), parts by number", fontsize=11)
    palette = colormaps["viridis"]
    count = max(plan.layering.count - 1, 1)
    poses = {"a": _pose(plan, "a"), "b": _pose(plan, "b")}
    world = np.vstack([poses[p][part.body].apply(part.outline) for p in poses for part in plan.parts])
    low, high = world.min(axis=0), world.max(axis=0)
    pad = 0.05 * float(np.max(high - low))
    for row, pose in enumerate(("a", "b")):
        axes = figure.add_axes([0.06, 0.52 - 0.46 * row, 0.88, 0.42])
        axes.set_aspect("equal")
        axes.set_xlim(low[0] - pad, high[0] + pad)
        axes.set_ylim(low[1] - pad, high[1] + pad)
        axes.set_title(f"pose {pose.upper()}", fontsize=9)
        axes.tick_params(labelsize=6)
        for number, part in sorted(enumerate(plan.parts, start=1), key=lambda item: plan.layers[item[1].body]):
            transform = poses[pose][part.body]
            layer = plan.layers[part.body]
            colour = palette(layer / count)
            axes.add_patch(PolygonPatch(transform.apply(part.outline), closed=True, facecolor=colour, alpha=0.35,
                                        edgecolor="black", linewidth=0.4, zorder=layer))
            for hole in part.holes:
                centre = transform.apply(hole.centre)
                axes.plot(centre[0], centre[1], "o", markersize=1.5, color="black", zorder=100)
            anchor = transform.apply(np.asarray(part.outline).mean(axis=0))
            axes.text(anchor[0], anchor[1], str(number), fontsize=5.5, ha="center", va="center", zorder=200)
    pdf.savefig(figure)


def _sheet_pages(pdf: PdfPages, plan: FabricationPlan, sheets: Sheets) -> None:
    for drawing in sheets.drawings:
        figure = Figure(figsize=_PAGE)
        axes = figure.add_axes([0.06, 0.3, 0.88, 0.6])
        axes.set_aspect("equal")
        axes.set_xlim(0, drawing.width)
        axes.set_ylim(0, drawing.height)
        axes.set_title(f"{drawing.title} ({drawing.width:g} x {drawing.height:g} mm)", fontsize=9)
        axes.tick_params(labelsize=6)
        for part in drawing.parts:
            axes.add_patch(PolygonPatch(part.outline, closed=True, fill=False, edgecolor="red", linewidth=0.4))
            if part.number is not None:
                centre = part.outline.mean(axis=0)
                axes.text(centre[0], centre[1], str(part.number), fontsize=5, ha="center", va="center")
        for stroke in drawing.reference:
            axes.plot(stroke[:, 0], stroke[:, 1], color="blue", linewidth=0.4)
        pdf.savefig(figure)


def assembly_guide(plan: FabricationPlan, sheets: Sheets, problems=None, paper: str = "a4") -> bytes:
    """The assembly guide of a plan as PDF bytes, listing ``problems`` (the plan's errors when None)."""
    import matplotlib

    stream = io.BytesIO()
    with matplotlib.rc_context({"pdf.fonttype": 3, "pdf.compression": 6}):
        with PdfPages(stream, metadata={"Title": f"{plan.mechanism.character}: assembly guide",
                                        "Creator": "chacra", "CreationDate": None}) as pdf:
            _text_pages(pdf, guide_lines(plan, sheets, problems))
            _pose_page(pdf, plan)
            _sheet_pages(pdf, plan, sheets)
    return stream.getvalue()
