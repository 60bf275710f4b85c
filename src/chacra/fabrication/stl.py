"""Parts for 3D printing: each part extruded to the material's thickness, as a binary STL (mm).

The solid is built with manifold3d, so it is always closed and manifold;
holes are polygons fine enough for ``arc_tolerance``.
"""

from __future__ import annotations

import struct

import manifold3d
import numpy as np

from chacra.fabrication.parts import Part, ring
from chacra.fabrication.settings import FabricationSettings
from chacra.fabrication.sheets import cut_hole, cut_slot

__all__ = ["part_solid", "part_stl", "stl_bytes", "closed_manifold", "SolidError"]

_WELD = 1e-3  # mm: contour points closer than this are one


class SolidError(ValueError):
    """A part whose extrusion is not one closed, 2-manifold solid (the reason says why)."""


def _section(points: np.ndarray) -> manifold3d.CrossSection:
    """One closed contour as a cross-section, counter-clockwise whatever its drawn direction."""
    x, y = points[:, 0], points[:, 1]
    if np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) < 0:
        points = points[::-1]
    return manifold3d.CrossSection([points.tolist()])


def part_solid(part: Part, settings: FabricationSettings) -> tuple[np.ndarray, np.ndarray]:
    """The extruded part at its nominal size (no kerf): vertices (n, 3) and triangles (m, 3) of int.

    The part is its outline less the union of its holes and clearance slots. Boolean operations,
    not a fill rule, decide what is material: two holes that merge make one
    larger hole instead of the floating chip an even-odd fill leaves, and the
    API is the same in manifold3d 3.x and 4.x (4.0 dropped ``FillRule``).
    """
    nominal = settings.with_options(kerf=0.0, compensate_kerf=False) if settings.kerf_offset else settings
    section = _section(np.asarray(part.outline, dtype=float))
    for hole in part.holes:
        cut = cut_hole(hole, nominal)
        if cut.points is None:
            points = ring(cut.centre, cut.radius, settings.arc_segments(cut.radius) * 2)
        else:
            points = np.asarray(cut.points, dtype=float)
        section = section - _section(points)
    for slot in part.slots:  # clearance slots for the pins of other joints
        section = section - _section(np.asarray(cut_slot(slot, nominal).points, dtype=float))
    if section.is_empty() or section.area() <= 0:
        raise SolidError("nothing is left of it once its holes are cut")
    pieces = len(section.decompose())
    if pieces > 1:
        raise SolidError(f"falls apart into {pieces} pieces once its holes are cut")
    # points closer than a micrometre (where a hole's arc meets the outline) would merge once written as
    # float32: drop them first, so that the file as written is as closed as the solid
    section = section.simplify(_WELD)
    solid = manifold3d.Manifold.extrude(section, settings.thickness)
    if solid.status() != manifold3d.Error.NoError:
        raise SolidError(f"its solid could not be built ({solid.status()})")
    mesh = solid.to_mesh()
    vertices = np.asarray(mesh.vert_properties, dtype=float)[:, :3]
    triangles = np.asarray(mesh.tri_verts, dtype=np.int64)
    return vertices, triangles


def closed_manifold(triangles: np.ndarray) -> bool:
    """Whether a triangle mesh (m, 3) is closed and 2-manifold with consistent faces.

    Every edge must be used by exactly two triangles, once in each direction.
    """
    triangles = np.asarray(triangles, dtype=np.int64)
    if len(triangles) == 0:
        return False
    directed = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    unique, counts = np.unique(directed, axis=0, return_counts=True)
    if np.any(counts != 1):
        return False  # an edge used twice in one direction: faces flipped or more than two on an edge
    reverse = unique[:, ::-1]
    found = np.unique(np.concatenate([unique, reverse]), axis=0, return_counts=True)[1]
    return bool(np.all(found == 2))


def stl_bytes(vertices: np.ndarray, triangles: np.ndarray, name: str = "chacra part") -> bytes:
    """A binary STL of a triangle mesh: vertices (n, 3), triangles (m, 3), counter-clockwise seen from outside."""
    corners = vertices[triangles]  # (m, 3, 3)
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, lengths, out=np.zeros_like(normals), where=lengths > 0)
    record = np.dtype([("normal", "<f4", 3), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
    data = np.zeros(len(triangles), dtype=record)
    data["normal"] = normals
    data["corners"] = corners
    header = name.encode("ascii", "replace")[:80].ljust(80, b" ")
    return header + struct.pack("<I", len(triangles)) + data.tobytes()


def part_stl(part: Part, settings: FabricationSettings) -> bytes:
    """The part as a binary STL, extruded to ``settings.thickness`` (mm).

    Raises
    ------
    SolidError
        When the part cannot be made as one closed, 2-manifold solid.
    """
    vertices, triangles = part_solid(part, settings)
    # the mesh as the file holds it: float32 corners, welded where they coincide
    written = np.round(vertices[triangles].astype(np.float32).reshape(-1, 3), 4)
    _, welded = np.unique(written, axis=0, return_inverse=True)
    if not closed_manifold(triangles) or not closed_manifold(welded.reshape(-1, 3)):
        raise SolidError("its solid is not closed and 2-manifold")
    return stl_bytes(vertices, triangles, f"chacra {part.body}")
