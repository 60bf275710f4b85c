"""Export jobs: a mechanism's cut sheets, assembly guide and printable parts, to a folder or as a zip.

The fabrication check (:mod:`chacra.fabrication.check`) runs first: a problem
refuses the export, writing nothing, unless ``allow_unbuildable`` asks for the
files anyway (the problems are then listed in the report and in the guide).
An output that fails is reported by name; the others are still written.
"""

from __future__ import annotations

import contextlib

import io
import zipfile
from dataclasses import dataclass
from pathlib import Path

from chacra.fabrication import FabricationSettings, Problem
from chacra.fabrication.check import FabricationCheck, check_fabrication
from chacra.fabrication.errors import UnbuildableError
from chacra.fabrication.outputs import Export, export_files, slug
from chacra.formats.files import load_mechanism, write_atomic
from chacra.model import Mechanism

__all__ = ["ExportReport", "check_mechanism", "check_mechanism_file", "export_archive", "export_mechanism", "export_to_directory", "motor_text",
           "PAPERS", "recorded_settings"]

_ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # fixed, so that the same mechanism gives the same archive

#: Paper sizes the assembly guide is laid out for.
PAPERS = ("a4", "letter")


@dataclass(frozen=True)
class ExportReport:
    """What an export wrote and found.

    Attributes
    ----------
    directory : Path
    files : tuple of Path
    sheets : int
    layers : int
    lower_bound : int
        Fewest layers possible for the motion.
    parts : int
    pins : int
    problems : tuple of Problem
        What makes the parts unbuildable (written only with ``allow_unbuildable``), then the notes.
    timings : dict of str to float
        Seconds per stage.
    failures : tuple of Problem
        Outputs that could not be made, by file name.
    spacer_rings : int
    removed : tuple of Path
        Files an earlier export of the same mechanism left in the folder that this one did not write again
        (a sheet fewer, a part renamed): removed, so that the folder holds one set of parts to cut.
    """

    directory: Path
    files: tuple[Path, ...]
    sheets: int
    layers: int
    lower_bound: int
    parts: int
    pins: int
    problems: tuple[Problem, ...]
    timings: dict[str, float]
    failures: tuple[Problem, ...] = ()
    spacer_rings: int = 0
    removed: tuple[Path, ...] = ()

    @property
    def ok(self) -> bool:
        """Every output written and no problem found."""
        return not self.failures and not any(p.severity == "error" for p in self.problems)

    def describe(self) -> str:
        stl = sum(1 for f in self.files if f.suffix == ".stl")
        svg = sum(1 for f in self.files if f.suffix == ".svg")
        dxf = sum(1 for f in self.files if f.suffix == ".dxf")
        guide = "the assembly guide" if any(f.suffix == ".pdf" for f in self.files) else "no assembly guide"
        return (f"{self.parts} parts in {self.layers} layers (at least {self.lower_bound} needed), {self.pins} pins, "
                f"{self.spacer_rings} spacer rings, {self.sheets} sheet(s): wrote {svg} SVG and {dxf} DXF sheet(s), "
                f"{guide} and {stl} STL part(s) into {self.directory}{self._removed()}")

    def _removed(self) -> str:
        if not self.removed:
            return ""
        names = ", ".join(path.name for path in self.removed[:3]) + (", ..." if len(self.removed) > 3 else "")
        return f"; removed {len(self.removed)} file(s) an earlier export left there ({names})"


def _refuse(export: Export, allow_unbuildable: bool) -> None:
    if export.problems and not allow_unbuildable:
        raise UnbuildableError(export.problems)


def motor_text(mechanism: Mechanism, settings: FabricationSettings) -> str:
    """The motor to buy, for the guide: :func:`chacra.analyze` with the export's plywood and pins.

    A mechanism that cannot be analysed (friction locks it, say) gets that sentence instead of figures.
    """
    from chacra.analysis.motor import motor_requirement
    from chacra.app.analysis import analyze
    from chacra.errors import ChacraError

    try:
        analysis = analyze(mechanism, thickness=settings.thickness, pin=settings.pin, hole=settings.hole)
    except ChacraError as error:
        return f"Motor torque: not predicted: {error}."
    return motor_requirement(analysis)


def recorded_settings(mechanism: Mechanism) -> FabricationSettings:
    """The fabrication settings of the pins and plates the mechanism file says it was designed for (else the
    defaults): what the file is exported and checked with unless other settings are given."""
    if mechanism.hardware is None:
        return FabricationSettings()
    return FabricationSettings.from_hardware(mechanism.hardware)


def export_mechanism(mechanism: Mechanism, output_dir: str | Path, settings: FabricationSettings | None = None, *,
                     strict: bool = True, allow_unbuildable: bool = False, paper: str = "a4") -> ExportReport:
    """Write every fabrication output of ``mechanism`` into ``output_dir`` (created when missing), atomically.

    Parameters
    ----------
    strict : bool
        Kept for the command line's ``--strict``: refusing problems is the default.
    allow_unbuildable : bool
        Write the files even when the check finds problems (listed in the report and the guide).
    paper : str
        ``"a4"`` or ``"letter"``: the assembly guide's pages.

    Raises
    ------
    UnbuildableError
        When the fabrication check finds problems and ``allow_unbuildable`` is False (nothing is written).
    FabricationError
        When a part does not fit on a sheet (nothing is written).
    """
    settings = settings or recorded_settings(mechanism)
    export = export_files(mechanism, settings, paper=paper, motor=motor_text(mechanism, settings))
    _refuse(export, allow_unbuildable)
    directory = Path(output_dir)
    directory.mkdir(parents=True, exist_ok=True)  # a folder that cannot be made: one OSError, not one per file
    written = []
    failures = list(export.failures)
    for name, data in export.files.items():
        path = directory / name
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_atomic(path, data)
        except OSError as error:  # one file that cannot be written never loses the others
            failures.append(Problem(f"file {name}", f"could not be written ({error.strerror or error})",
                                    kind="output"))
            continue
        written.append(path)
    plan = export.plan
    removed = () if failures else _remove_stale(directory, slug(plan.mechanism.character), written)
    rings = sum(spacer.rings for pin in plan.pins for spacer in pin.spacers)
    return ExportReport(directory, tuple(written), len(export.sheets.drawings), plan.layering.count,
                        plan.layering.lower_bound, len(plan.parts), len(plan.pins),
                        export.problems + export.notes, dict(export.timings), tuple(failures), rings, removed)


#: the files an export names after the mechanism (chacra.fabrication.outputs): a later export replaces them all
_OWN_FILES = ("{name}-sheet-*.svg", "{name}-sheet-*.dxf", "stl/{name}-part-*.stl", "stl/{name}-spacer-ring.stl")


def _remove_stale(directory: Path, name: str, written: list[Path]) -> tuple[Path, ...]:
    """Remove the files an earlier export of ``name`` left in ``directory`` that this one did not write."""
    kept = {path.resolve() for path in written}
    stale = sorted({path for pattern in _OWN_FILES for path in directory.glob(pattern.format(name=name))
                    if path.is_file() and path.resolve() not in kept})
    removed = []
    for path in stale:
        with contextlib.suppress(OSError):  # one that cannot be removed stays, as the person left it
            path.unlink()
            removed.append(path)
    return tuple(removed)


def export_to_directory(mechanism_path: str | Path, output_dir: str | Path,
                        settings: FabricationSettings | None = None, *, strict: bool = True,
                        allow_unbuildable: bool = False, paper: str = "a4") -> ExportReport:
    """Read a mechanism file and write its cut sheets (SVG, DXF), assembly guide (PDF) and parts (STL).

    Raises
    ------
    FormatError
        When the file is not a valid mechanism file.
    FabricationError
        See :func:`export_mechanism`.
    """
    return export_mechanism(load_mechanism(mechanism_path), output_dir, settings, strict=strict,
                            allow_unbuildable=allow_unbuildable, paper=paper)


def export_archive(mechanism: Mechanism, settings: FabricationSettings | None = None, *,
                   allow_unbuildable: bool = True, paper: str = "a4") -> bytes:
    """Every fabrication output of ``mechanism`` as the bytes of a zip archive.

    The files sit in one folder, ``NAME-fabrication/``, as :func:`export_to_directory` writes them.
    The designer shows the check's problems itself, so by default they do not refuse the archive
    (they are listed in its guide).

    Raises
    ------
    UnbuildableError
        When the check finds problems and ``allow_unbuildable`` is False.
    FabricationError
        When a part does not fit on a sheet.
    """
    settings = settings or recorded_settings(mechanism)
    export = export_files(mechanism, settings, paper=paper, motor=motor_text(mechanism, settings))
    _refuse(export, allow_unbuildable)
    folder = f"{slug(export.plan.mechanism.character)}-fabrication"
    stream = io.BytesIO()
    with zipfile.ZipFile(stream, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, data in export.files.items():
            info = zipfile.ZipInfo(f"{folder}/{name}", date_time=_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, data)
    return stream.getvalue()


def check_mechanism_file(mechanism_path: str | Path,
                         settings: FabricationSettings | None = None) -> FabricationCheck | None:
    """The fabrication check of a mechanism file with its layers as they are; None when it has no layers.

    Raises
    ------
    FormatError
        When the file is not a valid mechanism file.
    chacra.KinematicsError
        When the mechanism cannot be moved through its cycle.
    """
    return check_mechanism(load_mechanism(mechanism_path), settings)


def check_mechanism(mechanism: Mechanism, settings: FabricationSettings | None = None) -> FabricationCheck | None:
    """The fabrication check of a mechanism with its layers as they are (with ``settings``, default the
    hardware the mechanism records); None when it has no layers."""
    if any(body.layer is None for body in mechanism.bodies):
        return None
    return check_fabrication(mechanism, settings or recorded_settings(mechanism))
