"""Every file of an export, as bytes keyed by file name: the layered mechanism, sheets, guide and parts."""

from __future__ import annotations

import re
import time
from dataclasses import dataclass

from chacra.fabrication.dxf import sheet_dxf
from chacra.fabrication.pdf import assembly_guide
from chacra.fabrication.plan import FabricationPlan, plan_fabrication
from chacra.fabrication.settings import FabricationSettings
from chacra.fabrication.sheets import Sheets, sheet_drawings
from chacra.fabrication.stl import part_stl
from chacra.fabrication.svg import sheet_svg
from chacra.model import Mechanism

__all__ = ["Export", "export_files", "slug"]


def slug(text: str) -> str:
    """A file-name-safe version of a name: ``"Dragon neck"`` -> ``"dragon-neck"``."""
    word = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return word or "part"


@dataclass(frozen=True, eq=False)
class Export:
    """The files of an export and what they were made from.

    Attributes
    ----------
    files : dict of str to bytes
        Relative file names (``"stl/..."`` for the parts) to contents, in a stable order.
    plan : FabricationPlan
    sheets : Sheets
    timings : dict of str to float
        Seconds per stage.
    """

    files: dict[str, bytes]
    plan: FabricationPlan
    sheets: Sheets
    timings: dict[str, float]

    def names(self, ending: str) -> list[str]:
        return [name for name in self.files if name.endswith(ending)]


def export_files(mechanism: Mechanism, settings: FabricationSettings | None = None,
                 plan: FabricationPlan | None = None) -> Export:
    """All the outputs of a mechanism.

    ``NAME.mechanism.json`` (with layers and physical outlines), ``NAME-sheet-K.svg``
    and ``NAME-sheet-K.dxf`` per sheet, ``NAME-assembly.pdf``, and
    ``stl/NAME-part-NN-BODY.stl`` per part (plus one spacer ring).

    Raises
    ------
    FabricationError
        When a part does not fit on a sheet or no layers can be found.
    chacra.KinematicsError
        When the mechanism cannot be moved through its cycle.
    """
    settings = settings or FabricationSettings()
    timings: dict[str, float] = {}
    started = time.perf_counter()
    plan = plan or plan_fabrication(mechanism, settings)
    timings["plan"] = time.perf_counter() - started
    mark = time.perf_counter()
    sheets = sheet_drawings(plan)
    timings["nesting"] = time.perf_counter() - mark
    name = slug(plan.mechanism.character)
    files: dict[str, bytes] = {f"{name}.mechanism.json": plan.mechanism.to_json()}
    mark = time.perf_counter()
    colours = settings.palette
    for drawing in sheets.drawings:
        files[f"{name}-sheet-{drawing.index}.svg"] = sheet_svg(drawing, colours)
    for drawing in sheets.drawings:
        files[f"{name}-sheet-{drawing.index}.dxf"] = sheet_dxf(drawing, colours)
    timings["sheets"] = time.perf_counter() - mark
    mark = time.perf_counter()
    files[f"{name}-assembly.pdf"] = assembly_guide(plan, sheets)
    timings["guide"] = time.perf_counter() - mark
    mark = time.perf_counter()
    width = max(2, len(str(len(plan.parts))))
    for number, part in enumerate(plan.parts, start=1):
        files[f"stl/{name}-part-{number:0{width}d}-{slug(part.body)}.stl"] = part_stl(part, settings)
    if plan.spacers:
        files[f"stl/{name}-spacer-ring.stl"] = part_stl(plan.spacers[0], settings)
    timings["stl"] = time.perf_counter() - mark
    timings["total"] = time.perf_counter() - started
    return Export(files, plan, sheets, timings)
