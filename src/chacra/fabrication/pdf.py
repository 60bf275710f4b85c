"""The assembly guide as a PDF: bill of materials, pin stacks as a table, pictures of the poses, the sheets.

Drawn with matplotlib (its PDF backend; the text can be searched and copied)
on A4 or US Letter. Everything stays inside a margin that every printer can
print (:data:`MARGIN_MM`): text pages hold as many lines and characters as
fit, each line placed on its own; pictures have no ticks or labels outside
their frames, and their part numbers are placed so that none covers another
(inside the part where there is room, else beside it with a leader line).
The document is reproducible: no creation date.
"""

from __future__ import annotations

import io
import math
import textwrap
import warnings

import numpy as np
import shapely
from matplotlib import colormaps
from matplotlib.backends.backend_pdf import PdfPages
from matplotlib.figure import Figure
from matplotlib.patches import Polygon as PolygonPatch
from matplotlib.patches import Circle, Rectangle
from shapely.geometry import Polygon

from chacra.hardware import MOTOR_SHAFT_LENGTH
from chacra.fabrication.plan import FabricationPlan
from chacra.fabrication.sheets import Sheets
from chacra.geometry import Transform

__all__ = ["assembly_guide", "guide_lines", "PAPERS", "MARGIN_MM", "place_numbers"]

#: Paper sizes (width, height) in millimetres, portrait.
PAPERS: dict[str, tuple[float, float]] = {"a4": (210.0, 297.0), "letter": (215.9, 279.4)}
_SIZES = {**PAPERS, **{f"{key}-landscape": (height, width) for key, (width, height) in PAPERS.items()}}
#: Nothing is drawn closer than this to a page's edge (printers leave 3 to 6.35 mm unprinted).
MARGIN_MM = 12.0
_POINT_MM = 25.4 / 72
_TEXT_PT = 7.0
_LINE_MM = _TEXT_PT * 1.3 * _POINT_MM
_CHAR_MM = 0.602 * _TEXT_PT * _POINT_MM  # advance of DejaVu Sans Mono
_MONO = {"family": "DejaVu Sans Mono", "size": _TEXT_PT}
_HEADING = {1: (12.0, 2.0), 2: (9.0, 1.5)}  # level -> (points, lines it takes)
_CELL = 6  # characters per layer column of the pin table


def _size(outline: np.ndarray) -> str:
    extent = np.ptp(np.asarray(outline), axis=0)
    return f"{extent[0]:.0f} x {extent[1]:.0f}"


def _columns(paper: str) -> int:
    width = _SIZES[paper][0] - 2 * MARGIN_MM
    return int(width / _CHAR_MM) - 1


def _pin_table(plan: FabricationPlan, columns: int) -> list[str]:
    """The pin stacks as a table: a row per pin, a column per layer (split when the layers do not fit)."""
    numbers = {part.body: index + 1 for index, part in enumerate(plan.parts)}
    head = f"{'pin':<12}{'size':>12}  "
    per_table = max(1, (columns - len(head)) // _CELL)
    lines = ["Each row is a pin from the back (left) to the front: a number is a part (see the bill of materials), "
             "'ring' a spacer ring, 'free' a layer left open (parts of that layer pass the pin there), '*' the "
             "part that holds the pin (or that the motor's shaft turns), '.' a washer's gap only.", ""]
    count = plan.layering.count
    for start in range(0, count, per_table):
        layers = range(start, min(count, start + per_table))
        lines.append(head + "".join(f"{'L' + str(layer):>{_CELL}}" for layer in layers))
        lines.append("-" * (len(head) + _CELL * len(layers)))
        for pin in plan.pins:
            if pin.front < layers.start or pin.back >= layers.stop:
                continue
            size = "shaft" if pin.motor else f"{pin.diameter:g}x{pin.length:.1f}"
            cells = []
            for layer in layers:
                entry = next((e for e in pin.stack if e.layer == layer), None)
                if entry is None:
                    cells.append("")
                elif entry.body is None:
                    cells.append("ring" if entry.ring else "free")
                else:
                    mark = "*" if entry.holds_pin or (pin.motor and entry.body == pin.holder) else ""
                    cells.append(f"{numbers[entry.body]}{mark}")
            lines.append(f"{pin.id:<12}{size:>12}  " + "".join(f"{cell:>{_CELL}}" for cell in cells))
        lines.append("")
    return lines


def guide_lines(plan: FabricationPlan, sheets: Sheets, problems=None, columns: int = 120,
                motor: str | None = None) -> list[str]:
    """The guide's text, line by line (lines starting with ``#`` are headings, ``\\f`` starts a page).

    ``problems`` are listed first (the plan's errors when None); ``columns`` is the width of a line;
    ``motor`` is the motor the mechanism needs, in lines (torque and speed, from the analysis of the app layer).
    """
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
            lines += textwrap.wrap("! " + problem.describe(), columns, subsequent_indent="  ")
        lines.append("")
    if notes:
        lines += ["# Changes made to make the parts", ""]
        for problem in notes:
            lines += textwrap.wrap("- " + problem.describe(), columns, subsequent_indent="  ")
        lines.append("")

    # the columns as wide as their longest entry (a Ballerina's part names run to 39 characters)
    name = max([len("part")] + [len(part.body) for part in plan.parts])
    role = max([len("role")] + [len(part.role) for part in plan.parts])
    lines += ["\f", "# Bill of materials", "", "## Parts", "",
              f"{'no.':>4}  {'part':<{name}} {'role':<{role}} {'layer':>5} {'sheet':>5}  {'size (mm)':>11}  label"]
    for index, part in enumerate(plan.parts):
        label = sheets.labels.get(part.body)
        shown = "(none)" if label is None else f"{label.text}" + (" (beside)" if label.beside else "")
        lines.append(f"{index + 1:>4}  {part.body:<{name}} {part.role:<{role}} {plan.layers[part.body]:>5} "
                     f"{sheets.sheet_of(part.body):>5}  {_size(part.outline):>11}  {shown}")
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
    shaft = next((pin for pin in plan.pins if pin.motor), None)
    lines += ["", "## Motor", ""]
    if shaft is not None:
        x, y = shaft.position
        speed = "" if motor else " (about 10 to 60 rpm)"  # the motor's lines below give its speeds
        lines += [f"One geared motor{speed} with a {settings.motor_shaft:g} mm D-shaft "
                  f"({settings.motor_shaft_flat:g} mm across the flat), e.g. an N20 gear motor.",
                  f"Mount it behind {mechanism.ground} (layer 0) with its shaft through the hole at "
                  f"({x:.1f}, {y:.1f}) mm; the shaft turns {shaft.holder} (D-shaped hole, layer "
                  f"{plan.layers[shaft.holder]}) and must stand {shaft.length:.1f} mm out of the back part's back face.",
                  f"Motor joint: {mechanism.motor}. Turn it one way only; one turn swings the character from pose A "
                  "to pose B and back."]
        if shaft.length > MOTOR_SHAFT_LENGTH:
            lines.append(f"A standard N20's shaft is about {MOTOR_SHAFT_LENGTH:g} mm long: take a motor with a shaft "
                         f"of at least {math.ceil(shaft.length):.0f} mm, or extend its shaft with a "
                         f"{settings.motor_shaft:g} mm shaft coupler and rod.")
    if motor:
        lines += [""] + motor.splitlines()
    lines += ["\f", "# Pin stacks (back to front)", ""]
    lines += _pin_table(plan, columns)
    lines += ["## Where the pins are (pose A)", ""]
    for pin in plan.pins:
        kind = "motor shaft" if pin.motor else f"pin {pin.diameter:g} x {pin.length:.1f} mm"
        x, y = pin.position
        lines.append(f"{pin.id} ({kind}) at ({x:.1f}, {y:.1f}), joints {', '.join(pin.joints)}")
    lines += ["", "# Order of assembly", "",
              f"Lay {mechanism.ground} (layer 0) face down with the motor fitted. Then, layer by layer from the "
              "back, put every part on its pins, with a washer between neighbours and spacer rings where the "
              "table says 'ring'. Secure each pin's front end (a cap or a drop of glue)."]
    for layer in range(plan.layering.count):
        members = [f"{plan.number(p.body)} {p.body}" for p in plan.parts if plan.layers[p.body] == layer]
        lines += textwrap.wrap(f"layer {layer:>2}: " + "; ".join(members), columns, subsequent_indent="           ")
    return lines


def _fitted(lines: list[str], columns: int) -> list[str]:
    out = []
    for line in lines:
        if len(line) <= columns or line == "\f":
            out.append(line)
        elif line.startswith("#"):
            level = 1 if not line.startswith("##") else 2
            out += [("#" * level) + " " + piece for piece in textwrap.wrap(line.lstrip("#").strip(), columns // 2)]
        else:
            indent = len(line) - len(line.lstrip(" "))
            out += textwrap.wrap(line, columns, initial_indent="", subsequent_indent=" " * (indent + 2),
                                 drop_whitespace=True) or [""]
    return out


def _paginate(lines: list[str], rows: float) -> list[list[str]]:
    """Lines by page: a page ends at ``\\f`` or when its lines (headings count more) would pass ``rows``."""
    pages, page, used = [], [], 0.0
    for line in lines:
        if line == "\f":
            if page:
                pages.append(page)
            page, used = [], 0.0
            continue
        cost = _HEADING[2 if line.startswith("##") else 1][1] if line.startswith("#") else 1.0
        if used + cost > rows and page:
            pages.append(page)
            page, used = [], 0.0
        if not page and not line.strip():
            continue  # a page never starts with an empty line
        page.append(line)
        used += cost
    if page:
        pages.append(page)
    return pages


def _figure(paper: str) -> Figure:
    width, height = _SIZES[paper]
    return Figure(figsize=(width / 25.4, height / 25.4))


def _landscape(paper: str) -> str:
    """The key of ``paper`` turned sideways."""
    return f"{paper}-landscape"


def _text_pages(pdf: PdfPages, lines: list[str], paper: str) -> None:
    width, height = _SIZES[paper]
    columns = _columns(paper)
    rows = (height - 2 * MARGIN_MM) / _LINE_MM - 1
    for content in _paginate(_fitted(lines, columns), rows):
        figure = _figure(paper)
        top = height - MARGIN_MM
        y = top  # mm from the bottom, the top of the next line
        for line in content:
            if line.startswith("#"):
                level = 2 if line.startswith("##") else 1
                points, taken = _HEADING[level]
                y -= taken * _LINE_MM
                figure.text(MARGIN_MM / width, (y + 0.35 * taken * _LINE_MM) / height, line.lstrip("#").strip(),
                            fontsize=points, fontweight="bold", family="DejaVu Sans", va="baseline")
            else:
                y -= _LINE_MM
                if line.strip():
                    figure.text(MARGIN_MM / width, (y + 0.25 * _LINE_MM) / height, line, fontdict=_MONO,
                                va="baseline")
        pdf.savefig(figure)


def _title(figure: Figure, paper: str, text: str) -> float:
    """A title at the top of a picture page; returns the height (mm from the bottom) below it."""
    width, height = _SIZES[paper]
    size = 10.0
    limit = int((width - 2 * MARGIN_MM) / (0.6 * size * _POINT_MM))
    pieces = textwrap.wrap(text, limit) or [""]
    y = height - MARGIN_MM
    for piece in pieces:
        y -= size * 1.4 * _POINT_MM
        figure.text(MARGIN_MM / width, y / height, piece, fontsize=size, family="DejaVu Sans", va="baseline")
    return y - 3.0


def _axes(figure: Figure, paper: str, box: tuple[float, float, float, float], low, high):
    """Axes on ``box`` (left, bottom, width, height in mm), equal scale over ``low``..``high``, nothing outside.

    Returns the axes and millimetres of paper per unit of data.
    """
    width, height = _SIZES[paper]
    left, bottom, box_width, box_height = box
    span = np.maximum(np.asarray(high, dtype=float) - np.asarray(low, dtype=float), 1e-9)
    scale = min(box_width / span[0], box_height / span[1])
    used = span * scale
    # the axes take exactly the box the data needs, centred in the box given
    x0 = left + (box_width - used[0]) / 2
    y0 = bottom + (box_height - used[1]) / 2
    axes = figure.add_axes([x0 / width, y0 / height, used[0] / width, used[1] / height])
    axes.set_xlim(low[0], high[0])
    axes.set_ylim(low[1], high[1])
    axes.set_axis_off()
    return axes, scale


def place_numbers(items, low, high, scale: float, points: float,
                  avoid=()) -> list[tuple[float, float, np.ndarray | None]]:
    """Where to write each part's number so that no two overlap, inside the frame ``low``..``high``.

    Parameters
    ----------
    items : list of (str, shapely Polygon)
        The text and the part's shape, in data units.
    low, high : (2,) float
        The frame.
    scale : float
        Millimetres of paper per data unit.
    points : float
        Font size.
    avoid : sequence of shapely geometry
        What no number may cover (other text drawn in the picture).

    Returns
    -------
    list of (x, y, leader)
        The centre of each text; ``leader`` is None inside the part, else a (2, 2)
        segment from the text to the part.
    """
    height = points * _POINT_MM * 1.95 / scale  # as tall as the font's whole box, as PDF readers take it
    placed: list = list(avoid)
    result = []
    low = np.asarray(low, dtype=float)
    high = np.asarray(high, dtype=float)

    def box(x, y, text):
        half = (len(text) * 0.72 * points * _POINT_MM / scale + 0.6 / scale) / 2
        return shapely.box(x - half, y - height / 2, x + half, y + height / 2)

    def free(candidate):
        bounds = candidate.bounds
        if bounds[0] < low[0] or bounds[1] < low[1] or bounds[2] > high[0] or bounds[3] > high[1]:
            return False
        return not any(candidate.intersects(other) for other in placed)

    for text, shape in items:
        shape = shape if shape.is_valid else shape.buffer(0)
        centre = shapely.ops.polylabel(shape if shape.geom_type == "Polygon" else
                                       max(shape.geoms, key=lambda g: g.area), tolerance=0.5 / scale)
        choice = None
        x0, y0, x1, y1 = shape.bounds
        step = max(height / 2, (max(x1 - x0, y1 - y0)) / 24)
        xs, ys = np.meshgrid(np.arange(x0, x1 + step, step), np.arange(y0, y1 + step, step))
        grid = np.column_stack([xs.ravel(), ys.ravel()])
        grid = grid[shapely.contains_xy(shape, grid[:, 0], grid[:, 1])]
        grid = np.vstack([[centre.x, centre.y], grid])
        grid = grid[np.argsort(np.hypot(grid[:, 0] - centre.x, grid[:, 1] - centre.y), kind="stable")]
        for x, y in grid[:200]:
            candidate = box(x, y, text)
            if free(candidate) and candidate.within(shape.buffer(height / 2)):
                choice = (x, y, None, candidate)
                break
        if choice is None:  # beside the part, with a leader
            radius = max(x1 - x0, y1 - y0) / 2
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
            for ring in range(1, 40):
                distance = radius + ring * height
                for k in range(24):
                    angle = 2 * math.pi * (k + 0.5 * (ring % 2)) / 24
                    x, y = cx + distance * math.cos(angle), cy + distance * math.sin(angle)
                    candidate = box(x, y, text)
                    if free(candidate):
                        near = shapely.ops.nearest_points(shape, candidate)
                        leader = np.array([[near[1].x, near[1].y], [near[0].x, near[0].y]])
                        choice = (x, y, leader, candidate)
                        break
                if choice is not None:
                    break
        if choice is None:  # nowhere free: at the centre (the frame is full)
            choice = (centre.x, centre.y, None, box(centre.x, centre.y, text))
        placed.append(choice[3])
        result.append(choice[:3])
    return result


def _numbers(axes, items, low, high, scale: float, points: float, zorder: int = 200, avoid=()) -> None:
    for (text, _), (x, y, leader) in zip(items, place_numbers(items, low, high, scale, points, avoid)):
        if leader is not None:
            axes.plot(leader[:, 0], leader[:, 1], color="black", linewidth=0.3, zorder=zorder - 1)
        axes.text(x, y, text, fontsize=points, ha="center", va="center", zorder=zorder, family="DejaVu Sans",
                  bbox={"boxstyle": "square,pad=0.1", "facecolor": "white", "edgecolor": "none", "alpha": 0.8})


def _pose(plan: FabricationPlan, pose: str) -> dict[str, Transform]:
    mechanism = plan.mechanism
    if pose == "a":
        return {body.id: body.pose_a for body in mechanism.bodies}
    if all(body.pose_b is not None for body in mechanism.bodies):
        return {body.id: body.pose_b for body in mechanism.bodies}
    step = plan.motion.steps // 2
    return {body.id: Transform.from_row(plan.motion.poses[body.id][step]) if body.id in plan.motion.poses
            else body.pose_a for body in mechanism.bodies}


def _pose_page(pdf: PdfPages, plan: FabricationPlan, paper: str) -> None:
    width, _ = _SIZES[paper]
    figure = _figure(paper)
    below = _title(figure, paper, f"{plan.mechanism.character}: pose A (top) and pose B (bottom), parts by number")
    palette = colormaps["viridis"]
    count = max(plan.layering.count - 1, 1)
    poses = {"a": _pose(plan, "a"), "b": _pose(plan, "b")}
    world = np.vstack([poses[p][part.body].apply(part.outline) for p in poses for part in plan.parts])
    pad = 0.08 * float(np.max(np.ptp(world, axis=0))) + 1.0
    low, high = world.min(axis=0) - pad, world.max(axis=0) + pad
    gap = 6.0
    box_height = (below - MARGIN_MM - gap) / 2 - 5.0
    for row, pose in enumerate(("a", "b")):
        top = below - row * (box_height + 5.0 + gap)
        figure.text(MARGIN_MM / width, (top - 3.0) / _SIZES[paper][1], f"pose {pose.upper()}", fontsize=9,
                    family="DejaVu Sans", va="baseline")
        box = (MARGIN_MM, top - 5.0 - box_height, width - 2 * MARGIN_MM, box_height)
        axes, scale = _axes(figure, paper, box, low, high)
        items = []
        for number, part in sorted(enumerate(plan.parts, start=1), key=lambda item: plan.layers[item[1].body]):
            transform = poses[pose][part.body]
            layer = plan.layers[part.body]
            outline = transform.apply(part.outline)
            axes.add_patch(PolygonPatch(outline, closed=True, facecolor=palette(layer / count), alpha=0.35,
                                        edgecolor="black", linewidth=0.4, zorder=layer))
            for hole in part.holes:
                centre = transform.apply(hole.centre)
                axes.plot(centre[0], centre[1], "o", markersize=1.2, color="black", zorder=100)
            for slot in part.slots:
                axes.add_patch(PolygonPatch(transform.apply(slot.outline), closed=True, fill=False,
                                            edgecolor="black", linewidth=0.3, zorder=layer))
            items.append((str(number), Polygon(outline)))
        items.sort(key=lambda item: item[1].area)  # small parts first: they have the least room
        _numbers(axes, items, low, high, scale, 6.0)
    pdf.savefig(figure)


def _sheet_pages(pdf: PdfPages, plan: FabricationPlan, sheets: Sheets, paper: str) -> None:
    for drawing in sheets.drawings:
        page = _landscape(paper) if drawing.width > drawing.height else paper
        width, _ = _SIZES[page]
        figure = _figure(page)
        below = _title(figure, page, f"{drawing.title} ({drawing.width:g} x {drawing.height:g} mm): red cut, "
                                     "blue engrave; numbers as in the bill of materials")
        border = 0.01 * max(drawing.width, drawing.height)  # the sheet's frame stays inside the picture
        low, high = -np.full(2, border), np.array([drawing.width, drawing.height]) + border
        axes, scale = _axes(figure, page, (MARGIN_MM, MARGIN_MM, width - 2 * MARGIN_MM, below - MARGIN_MM),
                            low, high)
        axes.add_patch(Rectangle((0, 0), drawing.width, drawing.height, fill=False, edgecolor="black",
                                 linewidth=0.5))
        items, engraved = [], []
        for part in drawing.parts:
            axes.add_patch(PolygonPatch(part.outline, closed=True, fill=False, edgecolor="red", linewidth=0.3))
            for hole in part.holes:  # holes and clearance slots, as cut
                if hole.points is None:
                    axes.add_patch(Circle(tuple(hole.centre), hole.radius, fill=False, edgecolor="red",
                                          linewidth=0.2))
                else:
                    axes.add_patch(PolygonPatch(hole.points, closed=True, fill=False, edgecolor="red",
                                                linewidth=0.2))
            for stroke in part.engrave:
                axes.plot(stroke[:, 0], stroke[:, 1], color="blue", linewidth=0.2)
            if part.engrave:  # the engraved letters are text too: no number covers them
                engraved.append(shapely.MultiPoint(np.vstack(part.engrave)).envelope.buffer(0.5))
            if part.number is not None:
                items.append((str(part.number), Polygon(part.outline)))
        for stroke in drawing.reference:
            axes.plot(stroke[:, 0], stroke[:, 1], color="blue", linewidth=0.4)
        items.sort(key=lambda item: item[1].area)
        _numbers(axes, items, low, high, scale, 5.0, avoid=engraved)
        pdf.savefig(figure)


def assembly_guide(plan: FabricationPlan, sheets: Sheets, problems=None, paper: str = "a4",
                   motor: str | None = None) -> bytes:
    """The assembly guide of a plan as PDF bytes on ``paper`` (``"a4"`` or ``"letter"``).

    ``problems`` are listed on the first page (the plan's errors when None); ``motor`` (lines of text) says
    what motor to buy.
    """
    import matplotlib

    if paper not in PAPERS:
        raise ValueError(f"paper: must be one of {', '.join(PAPERS)}, got {paper!r}")
    stream = io.BytesIO()
    # a part named in a script the font lacks (首) shows as a box in the guide: the core prints nothing to the
    # terminal about it (its ids are in the mechanism file and on the cut sheets)
    with matplotlib.rc_context({"pdf.fonttype": 3, "pdf.compression": 6}), warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r"Glyph \d+ .* missing from font", category=UserWarning)
        with PdfPages(stream, metadata={"Title": f"{plan.mechanism.character}: assembly guide",
                                        "Creator": "chacra", "CreationDate": None}) as pdf:
            _text_pages(pdf, guide_lines(plan, sheets, problems, _columns(paper), motor), paper)
            _pose_page(pdf, plan, paper)
            _sheet_pages(pdf, plan, sheets, paper)
    return stream.getvalue()
