"""Build the page's character: design its mechanism, simulate one turn and say how to draw it."""

from __future__ import annotations

import dataclasses
import json
import re
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from chacra.analysis.statics import FrictionLockError
from chacra.app.analysis import analyze
from chacra.app.design import design_with_report
from chacra.app.designer.documents import checked_draft
from chacra.app.designer.drafts import EXTENSION
from chacra.formats import check_designable
from chacra.app.designer.options import check_together, defaults, design_keywords, read_options
from chacra.errors import FormatError, KinematicsError
from chacra.fabrication.plan import plan_fabrication
from chacra.fabrication.settings import FabricationSettings
from chacra.formats import mechanism_to_json
from chacra.kinematics import simulate
from chacra.model import Mechanism, Motion
from chacra.render import style
from chacra.render.shapes import body_shapes, place, pose_rows
from chacra.synthesis import DesignReport
from chacra.wording import OPTION_WORDS, phrase

__all__ = ["STEPS", "BuildOptions", "build", "cut_views", "motor_view", "report_view", "scene_view", "simulate_view"]

#: Options that both the design and the fabrication take (the hardware the arms are sized for).
_BOTH = frozenset({"pin", "hole", "thickness"})
#: Motor steps of the animation shown in the page.
STEPS = 360
#: Most vertices of an outline as cut sent to the page (a part's outline is simplified down to it).
CUT_VERTICES = 400


@dataclass(frozen=True)
class BuildOptions:
    """Checked Build options (see :mod:`chacra.app.designer.options`): ``values`` by design keyword."""

    values: dict[str, Any] = field(default_factory=defaults)

    @classmethod
    def from_json(cls, value: Any, source: str = "options") -> BuildOptions:
        """Read the page's options (every key optional), each checked against its range."""
        return cls(read_options(value, source))

    def keywords(self) -> dict[str, Any]:
        """The keywords of :func:`chacra.app.design.design`."""
        return design_keywords(self.values)


def _round(value: float | None, digits: int = 2) -> float | None:
    return None if value is None else round(float(value), digits)


def _connection_parts(mechanism: Mechanism | None, parent: str, child: str) -> list[str]:
    """The parts built for one connection: its two parts and the bars added between them."""
    parts = [parent, child]
    if mechanism is not None:
        prefixes = (f"{parent}/{child}:", f"{child}:")
        parts += [body.id for body in mechanism.bodies if body.id.startswith(prefixes)]
    return parts


def page_words(text: str) -> str:
    """``text`` in the page's words: options in braces, and any command-line flag, named as Build options."""
    text = phrase(text, "page")
    for flag, words in sorted(OPTION_WORDS.values(), key=lambda pair: -len(pair[0])):
        if flag.startswith("--"):
            text = re.sub(rf"{re.escape(flag)}(?![\w-])", words, text)
    return text


def _item(kind: str, text: str, parts=(), pins=(), severity: str = "warning") -> dict[str, Any]:
    """One line of the report's list of warnings and problems, with what it concerns (to highlight)."""
    return {"kind": kind, "text": page_words(text), "parts": list(parts), "pins": list(pins),
            "severity": severity}


def _pin_joints(mechanism: Mechanism) -> dict[str, tuple[str, ...]]:
    """The fabrication's pin names (``pin 3``, ``motor shaft``) -> the mechanism's joints each pin realizes."""
    from chacra.fabrication.pins import pin_groups

    return {group.id: tuple(group.joints) for group in pin_groups(mechanism)}


def _problem_item(problem: Any, mechanism: Mechanism, pins_of: dict[str, tuple[str, ...]]) -> dict[str, Any]:
    """A fabrication problem as a report item: its parts (``part X``) and the joints of the pins it names."""
    bodies = {body.id for body in mechanism.bodies}
    joints = {joint.id for joint in mechanism.joints}
    parts = [p for p in (getattr(problem, "parts", None) or getattr(problem, "bodies", None) or ()) if p in bodies]
    named = list(getattr(problem, "pins", None) or ())
    if getattr(problem, "pin", None) is not None:
        named.append(problem.pin)
    subject = str(getattr(problem, "subject", ""))
    if subject.startswith("part ") and subject[5:] in bodies:
        parts.append(subject[5:])
    text = problem.describe("page") if hasattr(problem, "describe") else str(problem)
    named += re.findall(r"\b(pin \d+|motor shaft)\b", text)
    pins = []
    for name in named:
        name = str(name)
        pins += [name] if name in joints else list(pins_of.get(name, ()))
    severity = "problem" if getattr(problem, "severity", "error") == "error" else "note"
    return _item("fabrication", text, dict.fromkeys(parts), dict.fromkeys(pins), severity)


def fabrication_checked(mechanism: Mechanism, planned=None):
    """The one fabrication check (:func:`chacra.fabrication.check.check_fabrication`) of the mechanism: its
    :class:`chacra.fabrication.check.FabricationCheck`, or None for a mechanism without layers.

    With ``planned`` (a :class:`chacra.fabrication.plan.FabricationPlan` already laid out) the plan is checked
    as it is, without laying it out again.
    """
    from chacra.fabrication.check import check_fabrication, check_plan

    if planned is not None and hasattr(planned, "parts"):
        return check_plan(planned)
    return check_fabrication(mechanism)


def fabrication_problems(mechanism: Mechanism, planned=None) -> list[Any]:
    """What the one fabrication check (:func:`fabrication_checked`) finds in the mechanism."""
    check = fabrication_checked(mechanism, planned)
    return [] if check is None else list(check.problems)


def outside_outline(mechanism: Mechanism, motion: Motion, samples: int = 12,
                    tolerance_mm2: float = 4.0) -> list[dict[str, Any]]:
    """Added bars that leave the character's outline somewhere in the cycle (they would show in front).

    Returns report items, the largest excursion first.
    """
    import shapely

    shapes = body_shapes(mechanism)
    rows = pose_rows(mechanism, motion)
    components = [body.id for body in mechanism.bodies if body.role == "component"]
    added = [body.id for body in mechanism.bodies if body.role != "component"]
    steps = np.unique(np.linspace(0, max(motion.steps - 1, 0), samples).astype(int))
    worst: dict[str, tuple[float, float]] = {}
    for step in steps:
        outline = shapely.union_all([shapely.Polygon(place(shapes[c], rows[c][step])).buffer(0) for c in components])
        for body_id in added:
            bar = shapely.Polygon(place(shapes[body_id], rows[body_id][step])).buffer(0)
            out = bar.difference(outline).area
            if out > worst.get(body_id, (0.0, 0.0))[0]:
                worst[body_id] = (out, float(motion.motor_deg[step]) if motion.steps else 0.0)
    items = []
    for body_id, (area, motor) in sorted(worst.items(), key=lambda item: -item[1][0]):
        if area > tolerance_mm2:
            items.append(_item("outside", f"{body_id} runs outside the character's outline ({area:.0f} mm² at "
                                          f"motor {motor:.0f}°): it shows in front of the character",
                               [body_id], severity="note"))
    return items


def _series(values, digits: int = 2) -> list[float]:
    return np.round(np.asarray(values, dtype=float), digits).tolist()


def _finite(value: float, digits: int = 2) -> float | None:
    """``value`` rounded, or None when infinite (a bar that never carries compression cannot buckle)."""
    return _round(value, digits) if np.isfinite(value) else None


def motor_view(mechanism: Mechanism, hardware: dict[str, Any] | None = None,
               steps: int = STEPS) -> tuple[dict[str, Any], dict[str, Any]]:
    """What the motor must give (:func:`chacra.analyze` of the built mechanism): a figure set and its report item.

    Parameters
    ----------
    mechanism : Mechanism
        The mechanism as laid out for cutting (physical outlines: the parts as they weigh).
    hardware : dict, optional
        ``pin``, ``hole`` and ``thickness`` (mm) of the build.
    steps : int
        Motor steps of the torque curve: the player's (:data:`STEPS`), so that step ``i`` of the curve
        is step ``i`` of the animation.

    Returns
    -------
    motor : dict
        ``peak_torque_nmm``, ``peak_motor_deg``, ``rms_torque_nmm``, ``mass_g``, ``worst_play``
        (``{body, play_mm}`` or None), ``locked`` (None, or why the motor cannot turn it), and for
        the page's torque curve and colours: ``motor_deg``, ``torque_nmm`` and ``gravity_torque_nmm``
        (``steps`` values each), ``parts`` (body -> ``play_mm``, ``mass_g``), ``bars`` (body ->
        ``max_tension_n``, ``max_compression_n``, ``load_n`` the larger of the two, ``buckling_safety``
        or None when it never buckles), ``largest_play_mm``, ``largest_load_n`` (the colour scales'
        ends) and ``requirement``: the motor to buy, the assembly guide's sentences
        (:func:`chacra.analysis.motor.motor_requirement`), one a line.
    item : dict
        The report's line, as ``chacra design`` prints it (``motor: peak torque ...``), in page words.
    """
    from chacra.analysis.motor import motor_requirement

    settings = {key: value for key, value in (hardware or {}).items() if key in _BOTH}
    try:
        analysis = analyze(mechanism, steps=steps, **settings)
    except FrictionLockError as error:
        locked = f"motor: {error.in_terms('page')}"
        return ({"locked": page_words(locked)}, _item("torque", locked, severity="problem"))
    except KinematicsError as error:  # a verified design turns: a safety net, said rather than raised
        locked = f"motor: the torque cannot be worked out: {error}"
        return ({"locked": page_words(locked)}, _item("torque", locked, severity="problem"))
    worst = analysis.worst_play
    bars = {bar.body: {"max_tension_n": _round(bar.max_tension_n, 3), "max_compression_n": _round(bar.max_compression_n, 3),
                       "load_n": _round(max(bar.max_tension_n, bar.max_compression_n), 3),
                       "buckling_safety": _finite(bar.buckling_safety, 1)} for bar in analysis.bars.values()}
    parts = {part.body: {"play_mm": _round(part.play_mm, 3), "mass_g": _round(part.mass_g, 2)}
             for part in analysis.parts.values()}
    motor = {"peak_torque_nmm": _round(analysis.peak_torque_nmm, 1), "peak_motor_deg": _round(analysis.peak_motor_deg, 1),
             "rms_torque_nmm": _round(analysis.rms_torque_nmm, 1), "mass_g": _round(analysis.mass_g, 1),
             "worst_play": None if worst is None else {"body": worst.body, "play_mm": _round(worst.play_mm, 2)},
             "locked": None,
             "motor_deg": _series(analysis.motor_deg), "torque_nmm": _series(analysis.torque_nmm),
             "gravity_torque_nmm": _series(analysis.gravity_torque_nmm),
             "parts": parts, "bars": bars,
             "largest_play_mm": max((p["play_mm"] for p in parts.values()), default=0.0),
             "largest_load_n": max((b["load_n"] for b in bars.values()), default=0.0),
             "requirement": page_words(motor_requirement(analysis))}
    play = "" if worst is None else f", worst play {worst.play_mm:.2f} mm ({worst.body})"
    text = (f"motor: peak torque {analysis.peak_torque_nmm:.1f} N·mm at motor {analysis.peak_motor_deg:.0f}° "
            f"(RMS {analysis.rms_torque_nmm:.1f} N·mm){play}; the parts weigh {analysis.mass_g:.0f} g")
    warning = analysis.play_warning()  # the same sentence as chacra design and chacra analyze print
    motor["play_warning"] = None if warning is None else page_words(warning)
    if warning is not None:
        loose = analysis.most_range_lost.body
        return motor, _item("torque", f"{text}; {warning}", [loose], severity="warning")
    return motor, _item("torque", text, [worst.body] if worst is not None else [], severity="note")


def fold_outside(items: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The notes of bars outside the character's outline as one line, the notes themselves under it."""
    if not items:
        return None
    if len(items) == 1:
        return items[0]
    parts = list(dict.fromkeys(part for item in items for part in item["parts"]))
    text = (f"{len(items)} added parts run outside the character's outline at some motor angle: they show in "
            "front of the character")
    return dict(_item("outside", text, parts, severity="note"), details=items)


def fabrication_view(report: DesignReport, problems, allow_unbuildable: bool = False) -> dict[str, Any]:
    """Whether the parts can be cut: what ``chacra design`` decides its exit code by.

    ``problems`` are the fabrication check's (:func:`fabrication_problems`); the design's own
    (holes too close for the pins, ``report.problems``) count too. Returns ``ok`` (nothing blocks
    cutting), ``count``, ``allowed`` (built anyway: ``allow_unbuildable``) and ``message``, the
    command line's refusal in the page's words (:meth:`UnbuildableError.in_terms`), or None.
    """
    from chacra.fabrication.errors import UnbuildableError
    from chacra.fabrication.problems import Problem

    blocking = [p for p in problems if getattr(p, "severity", "error") == "error"]
    design = [Problem(text.split(": ", 1)[0], text.split(": ", 1)[-1], kind="wall")
              for text in getattr(report, "problems", ())]
    everything = design + blocking
    message = page_words(UnbuildableError(everything).in_terms("page")) if everything else None
    return {"ok": not everything, "count": len(everything), "allowed": bool(allow_unbuildable and everything),
            "message": message}


def report_view(report: DesignReport, mechanism: Mechanism | None = None,
                motion: Motion | None = None, problems=None, motor=None,
                allow_unbuildable: bool = False) -> dict[str, Any]:
    """The design report as the page's report panel lists it.

    Every warning the command line prints (``chacra design``: arms too short for
    their pins, levers added, ...) is listed, in the page's words, with the
    parts and pins it concerns; so are the fabrication problems and the bars
    that leave the character's outline (when ``mechanism`` and ``motion`` are given).
    """
    connections, items = [], []
    if motor is not None:
        items.append(motor[1])
    for c in report.connections:
        parts = _connection_parts(mechanism, c.parent, c.child)
        # only what the command line prints (chacra design): one rule, one set of messages for both
        warnings = [page_words(w) for w in c.warnings]
        # a warning of the design (holes too close for the pins) is a problem for cutting: the CLI says "problem"
        items += [_item("connection", f"{c.parent} -> {c.child}: {w}", parts, severity="problem") for w in warnings]
        # a lever is a tab of a part's physical outline beyond the drawing: the user sees it when cutting
        items += [_item("lever", f"{c.parent} -> {c.child}: lever: {sentence}, on a tab of the part", parts,
                        severity="note") for sentence in getattr(c, "levers", ())]
        connections.append({"parent": c.parent, "child": c.child, "connector": c.connector,
                            "trimmer_mm": [_round(c.trimmer_mm[0], 1), _round(c.trimmer_mm[1], 1)],
                            "moment_arm_mm": _round(c.moment_arm_mm, 1),
                            "smallest_transmission_deg": _round(c.smallest_transmission_deg, 1),
                            "warnings": warnings, "levers": list(getattr(c, "levers", ())),
                            "parts": parts})
    verification = report.verification
    for finding in verification.findings:
        items.append(_item("motion", finding.describe(), getattr(finding, "bodies", ()) or ()))
    items += [_item("verification", problem, severity="problem") for problem in verification.problems]
    found: list[Any] = []
    if mechanism is not None:
        pins_of = _pin_joints(mechanism)
        check = fabrication_checked(mechanism, problems)
        found = [] if check is None else list(check.problems)
        items += [_problem_item(problem, mechanism, pins_of) for problem in found]
        # a part too small for its pins is cut larger than drawn: the command line notes it, so does the page
        items += [_item("part", note, (part,), severity="note") for part, note in
                  (check.small_parts() if check is not None else ())]
    # problems first, then warnings, then notes; the bars outside the outline folded into one last line
    order = {"problem": 0, "warning": 1, "note": 2}
    items.sort(key=lambda item: order.get(item["severity"], 1))
    if mechanism is not None and motion is not None:
        folded = fold_outside(outside_outline(mechanism, motion))
        if folded is not None:
            items.append(folded)
    return {
        "connections": connections,
        "items": items,
        "motor_deg_at_pose_b": _round(report.motor_deg_at_pose_b, 1),
        "motor": None if motor is None else motor[0],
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
        "text": page_words(report.describe()),
        "fabrication": fabrication_view(report, found, allow_unbuildable),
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
            pins[carrier].append({"at": _rounded(point), "motor": joint.id == mechanism.motor, "joint": joint.id,
                                  "bodies": [joint.body_a, joint.body_b]})
    rows = pose_rows(mechanism, motion)
    bodies = []
    for body in order:
        color = colors[body.id]
        bodies.append({"id": body.id, "role": body.role, "label": style.role_label(body.role),
                       "fill": color.fill, "edge": color.edge, "opacity": color.opacity, "layer": body.layer,
                       "shape": _rounded(shapes[body.id]), "pins": pins[body.id]})
    legend = [{"label": entry.label, "fill": entry.fill, "edge": entry.edge, "marker": entry.marker}
              for entry in style.legend_entries(mechanism)]
    return {"bodies": bodies, "legend": legend, "motor_color": style.MOTOR_COLOR, "motor": mechanism.motor,
            "motion": {"steps": motion.steps, "motor_deg": _rounded(motion.motor_deg, 2),
                       "poses": {body_id: _rounded(row, 3) for body_id, row in rows.items()},
                       "findings": [finding.describe() for finding in motion.findings]}}


def _bounded(outline: np.ndarray, limit: int = CUT_VERTICES) -> list:
    """``outline`` (shape (n, 2)) rounded to 0.01 mm, simplified until it has at most ``limit`` vertices."""
    import shapely

    points = np.asarray(outline, dtype=float)
    tolerance = 0.01
    while len(points) > limit:
        # the simplest shape within the tolerance; a looser one until it is small enough (a few steps at most)
        simpler = shapely.Polygon(points).simplify(tolerance, preserve_topology=True)
        points = np.asarray(simpler.exterior.coords, dtype=float)[:-1]
        tolerance *= 2
    return _rounded(points, 2)


def cut_views(plan, mechanism: Mechanism) -> dict[str, dict[str, Any]]:
    """The outline as cut of every character part that the cut sheets cut otherwise than sketched.

    A component keeps its sketched outline in the mechanism file (the character's shape); the
    fabrication widens it where a hole lies too near its edge or outside it (a lever's tab,
    :func:`chacra.fabrication.parts.physical_parts`) and may cut clearance slots through it.

    Parameters
    ----------
    plan : FabricationPlan
        The fabrication laid out (:func:`chacra.fabrication.plan.plan_fabrication`).
    mechanism : Mechanism
        ``plan.mechanism``: components with their sketched outline.

    Returns
    -------
    dict
        Body id -> ``outline`` (the outline as cut in the body's frame, at most :data:`CUT_VERTICES`
        vertices, 0.01 mm), ``slots`` (outlines of its clearance slots), ``widened`` (one entry a pin
        widened around: ``pin``, its ``joints``, ``at`` in the body's frame and ``outside``, whether the
        pin lies outside the sketch: a tab carries it). Only parts widened or slotted are listed.
    """
    import shapely

    joints_of = {pin.id: list(pin.joints) for pin in getattr(plan, "pins", ())}
    sketches = {body.id: body.outline for body in mechanism.bodies
                if body.role == "component" and body.outline is not None and len(body.outline) >= 3}
    views = {}
    for part in plan.parts:
        if part.body not in sketches or not (part.widened or part.slots):
            continue
        sketch = shapely.Polygon(np.asarray(sketches[part.body], dtype=float)).buffer(0)
        centres = {hole.pin: hole.centre for hole in part.holes}
        widened = [{"pin": pin, "joints": joints_of.get(pin, []), "at": _rounded(centres[pin], 2),
                    "outside": not sketch.covers(shapely.Point(centres[pin]))}
                   for pin in part.widened if pin in centres]
        views[part.body] = {"outline": _bounded(part.outline), "widened": widened,
                            "slots": [_bounded(slot.outline) for slot in part.slots]}
    return views


def simulate_view(mechanism: Mechanism, steps: int = STEPS) -> dict[str, Any]:
    """Simulate one turn of ``mechanism`` and describe how to draw it."""
    return scene_view(mechanism, simulate(mechanism, steps=steps))


def build(document: dict[str, Any] | bytes | str, source: str = "<document>",
          options: BuildOptions | None = None) -> dict[str, Any]:
    """Design the page's character with :func:`chacra.app.design.design`, simulate one turn and describe it all.

    Parameters
    ----------
    document
        The page's document; its Build options (``designer.options``) are used
        unless ``options`` is given.
    options : BuildOptions, optional

    Returns
    -------
    dict
        ``mechanism`` (the mechanism file's content, ready to cut), ``report``
        (:func:`report_view`), ``scene`` (:func:`scene_view`; a character part cut otherwise than
        sketched has its outline as cut under ``cut``, :func:`cut_views`) and ``options``
        (the options the build used).

    Raises
    ------
    FormatError
        When the document or an option is invalid, empty, or has parts not yet connected.
    DesignError
        When a connection cannot be built (``connection P -> C: reason; hint``).
    """
    draft = checked_draft(document, source)
    if options is None:
        options = BuildOptions(read_options(draft.document.get(EXTENSION, {}).get("options")))
    if draft.character is None:
        raise FormatError(source, "components", "nothing to build yet: draw a part first")
    if draft.unconnected:
        raise FormatError(source, "connections",
                          f"not every part is connected yet ({', '.join(draft.unconnected)}): "
                          "connect each part to the character or delete it")
    if not draft.character.connections:
        raise FormatError(source, "connections", "nothing moves yet: draw a second part and connect it to the root")
    check_designable(draft.character, source)
    check_together(options.values)
    keywords = options.keywords()
    # the fabrication is laid out once: its plan gives the mechanism ready to cut (layers, physical outlines)
    # and what it found, as chacra.app.design.design(fabricate=True) and the cut sheets lay it out
    settings_fields = {f.name for f in dataclasses.fields(FabricationSettings)}
    settings = FabricationSettings(**{k: v for k, v in keywords.items() if k in settings_fields})
    design_keywords_only = {k: v for k, v in keywords.items() if k not in settings_fields or k in _BOTH}
    mechanism, report = design_with_report(draft.character, fabricate=False, **design_keywords_only)
    plan = plan_fabrication(mechanism, settings)
    mechanism = plan.mechanism
    motion = simulate(mechanism, steps=STEPS)
    scene = scene_view(mechanism, motion)
    # the character's parts as they are cut (a lever's tab, bosses, slots): the scene draws the sketch
    cuts = cut_views(plan, mechanism)
    for body in scene["bodies"]:
        if body["id"] in cuts:
            body["cut"] = cuts[body["id"]]
    return {"mechanism": json.loads(mechanism_to_json(mechanism)),
            "report": report_view(report, mechanism, motion, problems=plan,
                                  motor=motor_view(mechanism, keywords),
                                  allow_unbuildable=bool(keywords.get("allow_unbuildable"))),
            "scene": scene, "options": dict(options.values)}
