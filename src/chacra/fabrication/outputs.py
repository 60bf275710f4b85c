"""Every file of an export, as bytes keyed by file name: the layered mechanism, sheets, guide and parts.

Each output is made on its own: one that fails (a sheet's SVG or DXF, the
guide, a part's STL) is reported by name among the export's failures and
never loses the others.
"""

from __future__ import annotations

import re
import time
from dataclasses import dataclass

from chacra.fabrication.check import FabricationCheck, check_plan
from chacra.fabrication.dxf import sheet_dxf
from chacra.fabrication.pdf import assembly_guide
from chacra.fabrication.plan import FabricationPlan, plan_fabrication
from chacra.fabrication.problems import Problem
from chacra.fabrication.settings import FabricationSettings
from chacra.fabrication.sheets import Sheets, sheet_drawings
from chacra.fabrication.stl import SolidError, part_stl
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
    check : FabricationCheck
        The fabrication check of the plan.
    problems : tuple of Problem
        What makes the parts unbuildable: the check's problems, then the
        labels that found no room and the parts that cannot be made solid.
    failures : tuple of Problem
        Outputs that could not be made (kind ``"output"``), by file name.
    timings : dict of str to float
        Seconds per stage.
    """

    files: dict[str, bytes]
    plan: FabricationPlan
    sheets: Sheets
    check: FabricationCheck
    problems: tuple[Problem, ...]
    failures: tuple[Problem, ...]
    timings: dict[str, float]

    def names(self, ending: str) -> list[str]:
        return [name for name in self.files if name.endswith(ending)]

    @property
    def notes(self) -> tuple[Problem, ...]:
        """Changes made to make the parts (widened parts, new layers)."""
        return tuple(p for p in self.plan.problems if p.severity != "error")


def _failure(name: str, error: Exception) -> Problem:
    return Problem(f"file {name}", f"could not be made ({type(error).__name__}: {error})", kind="output")


def export_files(mechanism: Mechanism, settings: FabricationSettings | None = None,
                 plan: FabricationPlan | None = None, *, paper: str = "a4", motor: str | None = None) -> Export:
    """All the outputs of a mechanism.

    ``NAME.mechanism.json`` (with layers and physical outlines), ``NAME-sheet-K.svg``
    and ``NAME-sheet-K.dxf`` per sheet, ``NAME-assembly.pdf`` (on ``paper``,
    ``"a4"`` or ``"letter"``; ``motor``, lines on the motor to buy, goes into it), and
    ``stl/NAME-part-NN-BODY.stl`` per part (plus one spacer ring).

    Raises
    ------
    FabricationError
        When a part does not fit on a sheet or no layers can be found.
    chacra.KinematicsError
        When the mechanism cannot be moved through its cycle.
    """
    settings = settings or (plan.settings if plan is not None else FabricationSettings())
    timings: dict[str, float] = {}
    started = time.perf_counter()
    plan = plan or plan_fabrication(mechanism, settings)
    timings["plan"] = time.perf_counter() - started
    mark = time.perf_counter()
    check = check_plan(plan)
    timings["check"] = time.perf_counter() - mark
    mark = time.perf_counter()
    sheets = sheet_drawings(plan)
    timings["nesting"] = time.perf_counter() - mark
    problems = list(check.problems) + list(sheets.problems)
    failures: list[Problem] = []
    name = slug(plan.mechanism.character)
    files: dict[str, bytes] = {f"{name}.mechanism.json": plan.mechanism.to_json()}
    mark = time.perf_counter()
    colours = settings.palette
    for writer, ending in ((sheet_svg, "svg"), (sheet_dxf, "dxf")):
        for drawing in sheets.drawings:
            file = f"{name}-sheet-{drawing.index}.{ending}"
            try:
                files[file] = writer(drawing, colours)
            except Exception as error:  # one output never loses the others: report it by name
                failures.append(_failure(file, error))
    timings["sheets"] = time.perf_counter() - mark
    mark = time.perf_counter()
    width = max(2, len(str(len(plan.parts))))
    stl = {}
    solid_parts = [(f"stl/{name}-part-{number:0{width}d}-{slug(part.body)}.stl", part)
                   for number, part in enumerate(plan.parts, start=1)]
    if plan.spacers:
        solid_parts.append((f"stl/{name}-spacer-ring.stl", plan.spacers[0]))
    known = {p.parts[0] for p in check.problems if p.kind in ("solid", "rim") and p.parts}
    for file, part in solid_parts:
        try:
            stl[file] = part_stl(part, settings)
        except SolidError as error:
            if part.body not in known:
                problems.append(Problem(f"part {part.body}", f"cannot be made as one solid for 3D printing: {error}",
                                        "the mechanism needs a longer arm there, or thinner pins ({pin}, {hole})",
                                        kind="solid", parts=(part.body,)))
        except Exception as error:  # one output never loses the others: report it by name
            failures.append(_failure(file, error))
    timings["stl"] = time.perf_counter() - mark
    mark = time.perf_counter()
    guide = f"{name}-assembly.pdf"
    try:
        files[guide] = assembly_guide(plan, sheets, problems=tuple(problems), paper=paper, motor=motor)
    except Exception as error:  # one output never loses the others: report it by name
        failures.append(_failure(guide, error))
    timings["guide"] = time.perf_counter() - mark
    files.update(stl)
    timings["total"] = time.perf_counter() - started
    return Export(files, plan, sheets, check, tuple(problems), tuple(failures), timings)
