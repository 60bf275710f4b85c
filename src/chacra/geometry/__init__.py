"""Plane geometry: rigid transforms and polygons. Pure, no I/O."""

from chacra.geometry.circles import circle_intersection
from chacra.geometry.gears import MIN_TEETH, mesh_phase, pitch_radius, spur_gear_outline
from chacra.geometry.polygons import (
    polygon_area,
    polygon_centroid,
    polygon_gap,
    polygon_problem,
    regular_samples,
)
from chacra.geometry.transforms import Transform, rotation_matrix

__all__ = [
    "MIN_TEETH",
    "mesh_phase",
    "pitch_radius",
    "spur_gear_outline",
    "circle_intersection",
    "Transform",
    "rotation_matrix",
    "polygon_area",
    "polygon_centroid",
    "polygon_gap",
    "polygon_problem",
    "regular_samples",
]
