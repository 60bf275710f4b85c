"""What the designer exports: the mechanism file, its animation (SVG, GIF) and its cut sheets (zip).

Each takes the mechanism document that the page received from the build and
checks it again with the command line's reader, :func:`chacra.formats.parse_mechanism`.
"""

from __future__ import annotations

import io
import json
import logging
import re
import threading
import zipfile
from typing import Any

import numpy as np

from chacra.app.jobs import Cancelled, JobOutput
from chacra.app.pictures import drawn_as_cut
from chacra.errors import ChacraError, FormatError
from chacra.fabrication.outputs import slug
from chacra.fabrication.plan import plan_fabrication
from chacra.fabrication.settings import FabricationSettings
from chacra.formats import mechanism_to_json, parse_mechanism
from chacra.kinematics import simulate
from chacra.model import Mechanism
from chacra.render import animated_svg, gif_bytes

# the raster module's scene builder and GIF encoder, shared so that the page's GIF looks like the command line's
from chacra.render.raster import build_scene, encode_gif, frame_steps, show_step

__all__ = [
    "EXPORT_NAMES",
    "ExportUnavailable",
    "animation_gif",
    "animation_svg",
    "cut_sheet_outputs",
    "CHECKED_EXPORTS",
    "cut_sheets",
    "fabrication_settings",
    "refuse_unbuildable",
    "export_work",
    "file_stem",
    "gif_frames_bytes",
    "mechanism_file",
    "parse_mechanism_document",
]

log = logging.getLogger(__name__)

#: Motor steps of the exported animations.
EXPORT_STEPS = 360
#: Raster animations are drawn one at a time (they take a few seconds and much memory).
_RASTER = threading.Lock()


class ExportUnavailable(ChacraError):
    """An export whose module is not installed (the cut sheets before the fabrication module lands)."""


def parse_mechanism_document(document: dict[str, Any] | bytes | str, source: str = "<mechanism>") -> Mechanism:
    """The mechanism in ``document``, checked with the command line's reader."""
    if isinstance(document, dict):
        try:
            document = json.dumps(document)
        except (TypeError, ValueError, RecursionError):
            raise FormatError(source, "", "not valid JSON: the document cannot be encoded") from None
    return parse_mechanism(document, source)


def file_stem(mechanism: Mechanism) -> str:
    """A file name for the mechanism's character: lower case, dashes, no path characters."""
    stem = re.sub(r"[^a-z0-9]+", "-", (mechanism.character or "").lower()).strip("-")
    return stem[:60] or "character"


def mechanism_file(mechanism: Mechanism) -> bytes:
    """The ``.mechanism.json`` file, as ``chacra design`` writes it."""
    return mechanism_to_json(mechanism)


def animation_svg(mechanism: Mechanism) -> bytes:
    """One motor turn as an animated SVG (plays in a browser, no script)."""
    return animated_svg(drawn_as_cut(mechanism), simulate(mechanism, steps=EXPORT_STEPS))


def animation_gif(mechanism: Mechanism) -> bytes:
    """One motor turn as an animated GIF."""
    motion = simulate(mechanism, steps=EXPORT_STEPS)
    with _RASTER:
        return gif_bytes(drawn_as_cut(mechanism), motion)


def cut_sheets(mechanism: Mechanism, settings: dict[str, Any] | None = None, allow_unbuildable: bool = False) -> bytes:
    """The cut sheets of the fabrication export, as a zip (:func:`chacra.app.export.export_archive`).

    Raises
    ------
    UnbuildableError
        When the fabrication check finds problems and ``allow_unbuildable`` is False, as ``chacra export``.
    ExportUnavailable
        When the fabrication export (``chacra.app.export``) is not installed.
    """
    try:
        from chacra.app.export import export_archive
    except ImportError:
        raise ExportUnavailable("fabrication export is not available") from None
    chosen = fabrication_settings(settings)
    with _RASTER:
        return export_archive(mechanism, chosen, allow_unbuildable=allow_unbuildable)


def fabrication_settings(settings: dict[str, Any] | None) -> FabricationSettings | None:
    """The page's fabrication settings (``pin``, ``hole``, ``thickness``, ...), checked; None for the defaults."""
    if not settings:
        return None
    try:
        return FabricationSettings(**settings)
    except (TypeError, ValueError) as error:
        raise FormatError("settings", "", f"not valid fabrication settings ({error})") from None


#: The exports that ``chacra export`` refuses for parts that fail the fabrication check (the mechanism
#: file is what the build made, shown with its problems; the animations cut nothing).
CHECKED_EXPORTS = ("cutsheets",)


def refuse_unbuildable(mechanism: Mechanism, kinds: list[str], settings: dict[str, Any] | None = None,
                       allow_unbuildable: bool = False) -> None:
    """Refuse, as the command line does, to export parts that the fabrication check finds cannot be cut.

    Only for the exports of :data:`CHECKED_EXPORTS` and without ``allow_unbuildable``; the check is the
    one the export runs (:func:`chacra.fabrication.check.check_plan` of the export's plan).

    Raises
    ------
    UnbuildableError
        The problems; its :meth:`~UnbuildableError.in_terms` names 'Build anyway' for the page.
    """
    from chacra.fabrication.check import check_plan
    from chacra.fabrication.errors import UnbuildableError

    if allow_unbuildable or not set(kinds) & set(CHECKED_EXPORTS):
        return
    with _RASTER:
        problems = check_plan(plan_fabrication(mechanism, fabrication_settings(settings) or FabricationSettings())).problems
    if problems:
        raise UnbuildableError(problems)


# ---------------------------------------------------------------------------------------------------------------
# Exports as jobs (progress, cancel): every output is made on its own, so that one failing loses no other.

#: Frames and size of the page's GIF export: one turn in 36 frames of 600 x 400 (a second or two to render).
GIF_FRAMES = 36
GIF_SIZE = (600, 400)
GIF_SECONDS = 6.0
#: The names of the exports, for the person.
EXPORT_NAMES = {"mechanism": "mechanism file", "svg": "SVG animation", "gif": "GIF animation",
                "cutsheets": "cut sheets"}


def _failure(error: BaseException) -> str:
    """One line saying why an output failed (a chacra error's own words; else the error's type and text)."""
    if isinstance(error, ChacraError):  # in the page's words where the error has them (options by their names)
        return error.in_terms("page") if hasattr(error, "in_terms") else str(error)
    log.error("export output failed", exc_info=error)
    text = str(error).strip().splitlines()[0] if str(error).strip() else ""
    return f"internal error ({type(error).__name__}{': ' + text if text else ''})"


def _make(job, name: str, filename: str, media_type: str, make) -> bytes | None:
    """Make one output and add it to the job, made or failed; returns its bytes (None when it failed)."""
    try:
        data = make()
    except Cancelled:
        raise
    except Exception as error:  # one failing output never loses the others
        job.add(JobOutput(name, filename, media_type, None, _failure(error)))
        return None
    job.add(JobOutput(name, filename, media_type, data))
    return data


def _blitted_frames(mechanism: Mechanism, motion, steps, size_px, job=None) -> np.ndarray:
    """Frames drawn as :func:`chacra.render.raster.render_frames` draws them, with what does not move drawn once.

    The title, legend and pin trails are drawn once and copied under every frame;
    only the parts, the pins and the angle label are drawn again (blitting): half
    the time of drawing every frame whole, the same picture but for the trails,
    which lie under every part here.
    """
    scene = build_scene(drawn_as_cut(mechanism), motion, size_px)
    moving = [*scene.polygons.values(), *(pin.rim for pin in scene.pins), *(pin.centre for pin in scene.pins)]
    for artist in (*moving, scene.angle_text):
        artist.set_animated(True)
    scene.canvas.draw()
    background = scene.canvas.copy_from_bbox(scene.figure.bbox)
    axes = scene.figure.axes[0]
    frames = []
    for index, step in enumerate(steps):
        if job is not None and index % 4 == 0:
            job.step(0.05 + 0.85 * index / len(steps), f"rendering frame {index + 1} of {len(steps)}")
        show_step(scene, int(step))
        scene.canvas.restore_region(background)
        for artist in moving:
            axes.draw_artist(artist)
        scene.figure.draw_artist(scene.angle_text)
        frames.append(np.asarray(scene.canvas.buffer_rgba())[..., :3].copy())
    return np.stack(frames)


def gif_frames_bytes(mechanism: Mechanism, job=None, frames: int = GIF_FRAMES, size_px=GIF_SIZE) -> bytes:
    """The page's GIF: one turn in ``frames`` frames (progress, and cancel, between frames)."""
    motion = simulate(mechanism, steps=EXPORT_STEPS)
    steps = frame_steps(motion.steps, frames)
    with _RASTER:
        rendered = _blitted_frames(mechanism, motion, steps, size_px, job)
        if job is not None:
            job.step(0.92, "encoding the GIF")
        return encode_gif(rendered, len(steps) / GIF_SECONDS)


#: The outputs of the cut sheets, by how their file names end.
_CUT_SHEET_KINDS = (("cut sheets (SVG)", ".svg"), ("cut sheets (DXF)", ".dxf"), ("assembly guide (PDF)", ".pdf"),
                    ("STL parts", ".stl"))


def cut_sheet_outputs(mechanism: Mechanism, job, settings: FabricationSettings | None = None,
                      allow_unbuildable: bool = False) -> None:
    """The cut sheets as ``chacra export`` makes them (:func:`chacra.fabrication.outputs.export_files`).

    The same check refuses them (an :class:`UnbuildableError`) unless ``allow_unbuildable``, when the
    assembly guide lists the problems to fix before cutting. The outputs that were made are zipped
    (``NAME-cut-sheets.zip``, one folder ``NAME-fabrication/`` as :func:`chacra.app.export.export_archive`
    packs it); each kind of output that failed (SVG, DXF, guide, STL) is added to the job with its reason.
    """
    from chacra.app.export import motor_text
    from chacra.fabrication.errors import UnbuildableError
    from chacra.fabrication.outputs import export_files

    settings = settings or FabricationSettings()
    job.step(0.05, "laying out the parts, nesting them on sheets and writing the guide")
    with _RASTER:
        export = export_files(mechanism, settings, motor=motor_text(mechanism, settings))
    if export.problems and not allow_unbuildable:
        raise UnbuildableError(export.problems)
    failed: dict[str, str] = {}
    for failure in export.failures:
        for label, ending in _CUT_SHEET_KINDS:
            if failure.subject.endswith(ending):
                failed.setdefault(label, f"{failure.subject}: {failure.reason}")
    for label, error in failed.items():
        job.add(JobOutput(label, "", "", None, error))
    made = [label for label, ending in _CUT_SHEET_KINDS
            if label not in failed and any(name.endswith(ending) for name in export.files)]
    job.step(0.95, "packing the zip")
    if made:
        job.add(JobOutput(f"cut sheets: {', '.join(made)}", f"{file_stem(mechanism)}-cut-sheets.zip",
                          "application/zip", _zip(f"{slug(export.plan.mechanism.character)}-fabrication", export.files)))


def _zip(folder: str, files: dict[str, bytes]) -> bytes:
    stream = io.BytesIO()
    with zipfile.ZipFile(stream, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for path, data in files.items():
            info = zipfile.ZipInfo(f"{folder}/{path}", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, data)
    return stream.getvalue()


def export_work(mechanism: Mechanism, kinds: list[str], settings: dict[str, Any] | None = None,
                allow_unbuildable: bool = False):
    """The work of an export job: every output of ``kinds`` (``mechanism``, ``svg``, ``gif``, ``cutsheets``).

    ``allow_unbuildable`` writes the cut sheets of parts that fail the fabrication check (their guide
    lists the problems); callers refuse first with :func:`refuse_unbuildable`.
    """
    unknown = [kind for kind in kinds if kind not in EXPORT_NAMES]
    if unknown or not kinds:
        raise FormatError("request", "outputs", f"choose from {', '.join(EXPORT_NAMES)}")
    chosen = fabrication_settings(settings)
    stem = file_stem(mechanism)

    def work(job) -> None:
        for index, kind in enumerate(kinds):
            job.step(index / len(kinds), f"preparing the {EXPORT_NAMES[kind]}")
            if kind == "mechanism":
                _make(job, "mechanism file", f"{stem}.mechanism.json", "application/json",
                      lambda: mechanism_file(mechanism))
            elif kind == "svg":
                _make(job, "SVG animation", f"{stem}.svg", "image/svg+xml", lambda: animation_svg(mechanism))
            elif kind == "gif":
                _make(job, "GIF animation", f"{stem}.gif", "image/gif", lambda: gif_frames_bytes(mechanism, job))
            else:
                try:
                    cut_sheet_outputs(mechanism, job, chosen, allow_unbuildable)
                except Cancelled:
                    raise
                except Exception as error:  # the layout failed: no cut sheet can be made
                    job.add(JobOutput("cut sheets", "", "", None, _failure(error)))

    return work
