"""Where a connector may attach: the connection regions and their default.

Default (no region in the file): where the two outlines overlap in pose a;
when they overlap by less than 1 mm², the part of each outline within
``DEFAULT_REACH`` mm (or the gap between them plus that reach) of the other
outline, in pose a.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from chacra.model import Character, Connection

__all__ = ["DEFAULT_REACH", "ConnectionRegions", "connection_regions"]

#: How far (mm) into each part the default region reaches when the outlines do not overlap.
DEFAULT_REACH = 15.0
_OVERLAP_AREA = 1.0  # mm^2


@dataclass(frozen=True, eq=False)
class ConnectionRegions:
    """The parent's and the child's regions, each in its own sketch frame (shapely geometry)."""

    parent: BaseGeometry
    child: BaseGeometry
    default: bool


def _world_polygon(character: Character, component_id: str) -> Polygon:
    return Polygon(character.outline_in_pose(component_id, "a")).buffer(0)


def _to_sketch(character: Character, component_id: str, geometry: BaseGeometry) -> BaseGeometry:
    from shapely.affinity import affine_transform

    inverse = character.transform(component_id, "a").inverse()
    rotation = np.radians(inverse.rotation_deg)
    c, s = np.cos(rotation), np.sin(rotation)
    return affine_transform(geometry, [c, -s, s, c, inverse.translation[0], inverse.translation[1]])


def connection_regions(character: Character, connection: Connection) -> ConnectionRegions:
    """The regions of a connection, the file's or the documented default (cached on the geometry)."""
    key = (_geometry_key(character, connection.parent), _geometry_key(character, connection.child),
           _array_key(connection.parent_region), _array_key(connection.child_region))
    cached = _CACHE.get(key)
    if cached is None:
        cached = _compute_regions(character, connection)
        if len(_CACHE) > 512:
            _CACHE.clear()
        _CACHE[key] = cached
    return cached


_CACHE: dict[tuple, ConnectionRegions] = {}


def _array_key(array) -> bytes | None:
    return None if array is None else np.ascontiguousarray(array, dtype=float).tobytes()


def _geometry_key(character: Character, component_id: str) -> tuple:
    """What the default region depends on: the outline and pose a (not pose b)."""
    return _array_key(character.component(component_id).outline), character.transform(component_id, "a")


def _compute_regions(character: Character, connection: Connection) -> ConnectionRegions:
    if connection.parent_region is not None and connection.child_region is not None:
        return ConnectionRegions(Polygon(connection.parent_region).buffer(0),
                                 Polygon(connection.child_region).buffer(0), False)
    parent = _world_polygon(character, connection.parent)
    child = _world_polygon(character, connection.child)
    overlap = parent.intersection(child)
    if overlap.area >= _OVERLAP_AREA:
        parent_world = child_world = overlap
    else:
        reach = parent.distance(child) + DEFAULT_REACH
        parent_world = parent.intersection(child.buffer(reach))
        child_world = child.intersection(parent.buffer(reach))
    parent_region = (Polygon(connection.parent_region).buffer(0) if connection.parent_region is not None
                     else _to_sketch(character, connection.parent, parent_world))
    child_region = (Polygon(connection.child_region).buffer(0) if connection.child_region is not None
                    else _to_sketch(character, connection.child, child_world))
    return ConnectionRegions(parent_region, child_region, True)
