"""Export jobs: a mechanism's cut sheets, assembly guide and printable parts, to a folder or as a zip."""

from __future__ import annotations

import io
import zipfile
from dataclasses import dataclass
from pathlib import Path

from chacra.fabrication import FabricationError, FabricationSettings, Problem
from chacra.fabrication.outputs import Export, export_files, slug
from chacra.formats.files import load_mechanism, write_atomic
from chacra.model import Mechanism

__all__ = ["ExportReport", "export_archive", "export_mechanism", "export_to_directory"]

_ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # fixed, so that the same mechanism gives the same archive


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
    timings : dict of str to float
        Seconds per stage.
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

    def describe(self) -> str:
        stl = sum(1 for f in self.files if f.suffix == ".stl")
        return (f"{self.parts} parts in {self.layers} layers (at least {self.lower_bound} needed), {self.pins} pins, "
                f"{self.sheets} sheet(s): wrote {self.sheets} SVG and {self.sheets} DXF sheet(s), the assembly guide "
                f"and {stl} STL part(s) into {self.directory}")


def _checked(export: Export, strict: bool) -> None:
    errors = export.plan.errors
    if strict and errors:
        first = errors[0]
        more = f" (and {len(errors) - 1} more problem(s), listed without --strict)" if len(errors) > 1 else ""
        raise FabricationError(first.subject, first.reason + more, first.hint)


def export_mechanism(mechanism: Mechanism, output_dir: str | Path, settings: FabricationSettings | None = None, *,
                     strict: bool = False) -> ExportReport:
    """Write every fabrication output of ``mechanism`` into ``output_dir`` (created when missing), atomically.

    Raises
    ------
    FabricationError
        When a part does not fit on a sheet, or with ``strict`` when a part cannot be made as drawn
        (then nothing is written).
    """
    settings = settings or FabricationSettings()
    export = export_files(mechanism, settings)
    _checked(export, strict)
    directory = Path(output_dir)
    written = []
    for name, data in export.files.items():
        path = directory / name
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, data)
        written.append(path)
    plan = export.plan
    return ExportReport(directory, tuple(written), len(export.sheets.drawings), plan.layering.count,
                        plan.layering.lower_bound, len(plan.parts), len(plan.pins), plan.problems,
                        dict(export.timings))


def export_to_directory(mechanism_path: str | Path, output_dir: str | Path,
                        settings: FabricationSettings | None = None, *, strict: bool = False) -> ExportReport:
    """Read a mechanism file and write its cut sheets (SVG, DXF), assembly guide (PDF) and parts (STL).

    Raises
    ------
    FormatError
        When the file is not a valid mechanism file.
    FabricationError
        See :func:`export_mechanism`.
    """
    return export_mechanism(load_mechanism(mechanism_path), output_dir, settings, strict=strict)


def export_archive(mechanism: Mechanism, settings: FabricationSettings | None = None) -> bytes:
    """Every fabrication output of ``mechanism`` as the bytes of a zip archive.

    The files sit in one folder, ``NAME-fabrication/``, as :func:`export_to_directory` writes them.

    Raises
    ------
    FabricationError
        When a part does not fit on a sheet.
    """
    export = export_files(mechanism, settings or FabricationSettings())
    folder = f"{slug(export.plan.mechanism.character)}-fabrication"
    stream = io.BytesIO()
    with zipfile.ZipFile(stream, "w", compression=zipfile.ZIP_DEFLATED) as archive:
        for name, data in export.files.items():
            info = zipfile.ZipInfo(f"{folder}/{name}", date_time=_ZIP_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, data)
    return stream.getvalue()
