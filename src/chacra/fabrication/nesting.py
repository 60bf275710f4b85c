"""Nesting: laying the parts on as few sheets as is reasonable, never overlapping, inside the margins.

Each sheet is a grid of ``nesting_resolution`` cells. A part, grown by half the
spacing, is drawn onto the grid conservatively (every cell it touches is
taken), so two parts whose cells do not meet are at least ``part_spacing``
apart, whatever the grid. All the positions where a part fits on a sheet come
from one FFT correlation of the sheet's taken cells with the part's cells; the
part goes where its top edge is lowest, then leftmost (bottom-left fill), in
the best of four turns of its smallest enclosing rectangle. Parts are laid
largest first, each on the first sheet where it fits (first-fit decreasing);
a part that does not fit on an empty sheet is an error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely
from scipy import fft
from shapely import affinity
from shapely.geometry import Polygon, box

from chacra.fabrication.errors import FabricationError
from chacra.fabrication.settings import FabricationSettings

__all__ = ["Placement", "Sheet", "Layout", "nest", "REFERENCE_LENGTH", "reference_box"]

#: Length of the reference bar engraved on every sheet (mm).
REFERENCE_LENGTH = 100.0
_REFERENCE_HEIGHT = 9.0


@dataclass(frozen=True)
class Placement:
    """Where an item lies on a sheet: ``sheet = R(rotation_deg) p + translation`` for a point p of the item.

    Attributes
    ----------
    item : int
        Index of the item in the list given to :func:`nest`.
    rotation_deg : float
    translation : tuple of float
    """

    item: int
    rotation_deg: float
    translation: tuple[float, float]

    def apply(self, points) -> np.ndarray:
        """Item points, shape (n, 2), on the sheet."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        angle = math.radians(self.rotation_deg)
        cos, sin = math.cos(angle), math.sin(angle)
        return points @ np.array([[cos, sin], [-sin, cos]]) + np.asarray(self.translation)


@dataclass(eq=False)
class Sheet:
    """One sheet: its placements and the box reserved for the reference bar (or None)."""

    index: int
    width: float
    height: float
    placements: list[Placement] = field(default_factory=list)
    reference: tuple[float, float, float, float] | None = None


@dataclass(frozen=True, eq=False)
class Layout:
    """Every sheet, with the cell size used."""

    sheets: tuple[Sheet, ...]
    resolution: float

    def sheet_of(self, item: int) -> int:
        for sheet in self.sheets:
            if any(p.item == item for p in sheet.placements):
                return sheet.index
        raise KeyError(item)

    def placement_of(self, item: int) -> Placement:
        for sheet in self.sheets:
            for placement in sheet.placements:
                if placement.item == item:
                    return placement
        raise KeyError(item)


def reference_box(settings: FabricationSettings) -> tuple[float, float, float, float] | None:
    """``(xmin, ymin, xmax, ymax)`` of the reference bar in the sheet's bottom-left corner, None when it cannot fit."""
    margin = settings.sheet_margin
    if settings.sheet_width - 2 * margin < REFERENCE_LENGTH + 2 or settings.sheet_height - 2 * margin < 20:
        return None
    return (margin, margin, margin + REFERENCE_LENGTH, margin + _REFERENCE_HEIGHT)


class _Grid:
    def __init__(self, settings: FabricationSettings) -> None:
        self.cell = settings.nesting_resolution
        self.nx = int(math.floor(settings.sheet_width / self.cell))
        self.ny = int(math.floor(settings.sheet_height / self.cell))
        half = settings.part_spacing / 2
        low = settings.sheet_margin - half
        high_x, high_y = settings.sheet_width - low, settings.sheet_height - low
        i = np.arange(self.nx)
        j = np.arange(self.ny)
        inside_x = (i * self.cell >= low - 1e-9) & ((i + 1) * self.cell <= high_x + 1e-9)
        inside_y = (j * self.cell >= low - 1e-9) & ((j + 1) * self.cell <= high_y + 1e-9)
        self.base = ~(inside_x[:, None] & inside_y[None, :])  # (nx, ny): True where taken
        self.half_spacing = half
        self.reach = self.cell / math.sqrt(2)

    def cells(self, geometry) -> tuple[np.ndarray, np.ndarray]:
        """Cells (kernel mask, shape (kx, ky)) touched by ``geometry`` grown by half the spacing, and the origin.

        The origin is where the mask's cell (0, 0) starts, in the geometry's own coordinates.
        """
        # circumscribed arcs and a hair more, so that rounding the drawing to 0.001 mm keeps the spacing
        grow = self.half_spacing / math.cos(math.pi / 16) + 0.002
        grown = geometry.buffer(grow, quad_segs=4)
        low_x, low_y, high_x, high_y = grown.bounds
        origin = np.array([low_x - self.cell, low_y - self.cell])
        kx = int(math.ceil((high_x - origin[0]) / self.cell)) + 1
        ky = int(math.ceil((high_y - origin[1]) / self.cell)) + 1
        xs = origin[0] + (np.arange(kx) + 0.5) * self.cell
        ys = origin[1] + (np.arange(ky) + 0.5) * self.cell
        grid_x, grid_y = np.meshgrid(xs, ys, indexing="ij")
        shapely.prepare(grown)
        mask = shapely.dwithin(grown, shapely.points(grid_x.ravel(), grid_y.ravel()), self.reach).reshape(kx, ky)
        return mask, origin

    def taken_box(self, taken: np.ndarray, bounds) -> None:
        """Mark the cells that a box (grown by half the spacing) touches."""
        region = box(*bounds).buffer(self.half_spacing, join_style="mitre")
        low_x, low_y, high_x, high_y = region.bounds
        i0, j0 = max(int(math.floor(low_x / self.cell)), 0), max(int(math.floor(low_y / self.cell)), 0)
        i1, j1 = min(int(math.ceil(high_x / self.cell)), self.nx), min(int(math.ceil(high_y / self.cell)), self.ny)
        taken[i0:i1, j0:j1] = True


def _turns(geometry: Polygon) -> list[float]:
    """Four turns (degrees) that lay the part's smallest enclosing rectangle square to the sheet."""
    rectangle = np.asarray(geometry.minimum_rotated_rectangle.exterior.coords)[:2]
    edge = rectangle[1] - rectangle[0]
    base = -math.degrees(math.atan2(edge[1], edge[0])) if np.hypot(*edge) > 0 else 0.0
    return [round((base + quarter) % 360.0, 6) for quarter in (0.0, 90.0, 180.0, 270.0)]


class _Kernel:
    """A part in one turn: its cells, and their spectrum on the sheet's grid (computed once, on first use)."""

    def __init__(self, grid: _Grid, geometry: Polygon, rotation: float) -> None:
        self.rotation = rotation
        turned = affinity.rotate(geometry, rotation, origin=(0, 0))
        self.mask, self.origin = grid.cells(turned)
        self.count = int(self.mask.sum())
        self.fits_sheet = self.mask.shape[0] <= grid.nx and self.mask.shape[1] <= grid.ny
        self._spectrum = None

    def spectrum(self, shape: tuple[int, int]) -> np.ndarray:
        if self._spectrum is None:
            self._spectrum = np.conj(fft.rfft2(self.mask.astype(np.float32), shape, workers=-1))
        return self._spectrum


class _SheetCells:
    """The taken cells of a sheet and their spectrum (recomputed only after a placement)."""

    def __init__(self, taken: np.ndarray) -> None:
        self.taken = taken
        self._spectrum = None

    def spectrum(self) -> np.ndarray:
        if self._spectrum is None:
            self._spectrum = fft.rfft2(self.taken.astype(np.float32), workers=-1)
        return self._spectrum

    def mark(self, u: int, v: int, mask: np.ndarray) -> None:
        self.taken[u:u + mask.shape[0], v:v + mask.shape[1]] |= mask
        self._spectrum = None


def _kernels(grid: _Grid, geometry: Polygon) -> list[_Kernel]:
    """The part's kernels in its four turns, less those whose cells repeat another's (a disc needs one)."""
    kernels = []
    for turn in _turns(geometry):
        kernel = _Kernel(grid, geometry, turn)
        if not any(k.mask.shape == kernel.mask.shape and np.array_equal(k.mask, kernel.mask) for k in kernels):
            kernels.append(kernel)
    return kernels


def _fits(cells: _SheetCells, kernel: _Kernel) -> np.ndarray | None:
    """Overlap counts at every position of ``kernel`` on the sheet, shape (nx - kx + 1, ny - ky + 1).

    A circular correlation on the sheet's own grid: positions where the part
    lies wholly on the sheet never wrap around, so they are exact.
    """
    if not kernel.fits_sheet:
        return None
    nx, ny = cells.taken.shape
    kx, ky = kernel.mask.shape
    full = fft.irfft2(cells.spectrum() * kernel.spectrum((nx, ny)), (nx, ny), workers=-1)
    return full[:nx - kx + 1, :ny - ky + 1]


def _best_position(cells: _SheetCells, kernels: list[_Kernel]):
    best = None
    free = int((~cells.taken).sum())
    for kernel in kernels:
        if kernel.count > free:
            continue
        overlap = _fits(cells, kernel)
        if overlap is None:
            continue
        feasible = overlap < 0.5
        rows = feasible.any(axis=0)  # per v (bottom cell row of the part)
        if not rows.any():
            continue
        v = int(np.argmax(rows))
        u = int(np.argmax(feasible[:, v]))
        score = (v + kernel.mask.shape[1], u)
        if best is None or score < best[0]:
            best = (score, kernel, int(u), int(v))
    return best


def nest(geometries: list[Polygon], names: list[str], settings: FabricationSettings) -> Layout:
    """Lay the items on sheets.

    Parameters
    ----------
    geometries : list of shapely Polygon
        What each item's cut takes of the sheet (its outline grown by the kerf), in its own frame.
    names : list of str
        Item names, for error messages.
    settings : FabricationSettings

    Returns
    -------
    Layout

    Raises
    ------
    FabricationError
        When an item does not fit on an empty sheet in any turn.
    """
    grid = _Grid(settings)
    reference = reference_box(settings)
    order = sorted(range(len(geometries)), key=lambda k: (-geometries[k].area, k))
    sheets: list[Sheet] = []
    taken_cells: list[_SheetCells] = []
    for item in order:
        geometry = geometries[item]
        kernels = _kernels(grid, geometry)
        placed = False
        for sheet, taken in zip(sheets, taken_cells):
            best = _best_position(taken, kernels)
            if best is not None:
                _place(sheet, taken, item, best, grid)
                placed = True
                break
        if placed:
            continue
        sheet = Sheet(len(sheets) + 1, settings.sheet_width, settings.sheet_height, reference=reference)
        taken = grid.base.copy()
        if reference is not None:
            grid.taken_box(taken, reference)
        taken = _SheetCells(taken)
        best = _best_position(taken, kernels)
        if best is None and reference is not None:  # a sheet-sized part: give up the reference bar on its sheet
            sheet.reference = None
            taken = _SheetCells(grid.base.copy())
            best = _best_position(taken, kernels)
        if best is None:
            low_x, low_y, high_x, high_y = geometry.minimum_rotated_rectangle.bounds
            rectangle = geometry.minimum_rotated_rectangle
            sides = np.diff(np.asarray(rectangle.exterior.coords)[:3], axis=0)
            length, width = sorted(np.hypot(sides[:, 0], sides[:, 1]))[::-1]
            raise FabricationError(
                f"part {names[item]}", f"is {length:.0f} x {width:.0f} mm and does not fit on a "
                f"{settings.sheet_width:g} x {settings.sheet_height:g} mm sheet with {settings.sheet_margin:g} mm "
                "margins", "use a larger --sheet")
        sheets.append(sheet)
        taken_cells.append(taken)
        _place(sheet, taken, item, best, grid)
    for sheet in sheets:
        sheet.placements.sort(key=lambda p: p.item)
    return Layout(tuple(sheets), grid.cell)


def _place(sheet: Sheet, cells: _SheetCells, item: int, best, grid: _Grid) -> None:
    _, kernel, u, v = best
    cells.mark(u, v, kernel.mask)
    translation = (u * grid.cell - kernel.origin[0], v * grid.cell - kernel.origin[1])
    sheet.placements.append(Placement(item, kernel.rotation, (float(translation[0]), float(translation[1]))))
