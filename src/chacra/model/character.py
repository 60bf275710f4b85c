"""The character: what the person drew and posed."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from chacra.geometry import Transform

__all__ = ["Component", "Connection", "Character"]


@dataclass(frozen=True, eq=False)
class Component:
    """A rigid part of the character.

    Attributes
    ----------
    id : str
    outline : ndarray, shape (n, 2)
        Simple polygon in the part's sketch frame (mm).
    name, color : str or None
    layer : int or None
        Drawing order.
    """

    id: str
    outline: np.ndarray
    name: str | None = None
    color: str | None = None
    layer: int | None = None


@dataclass(frozen=True, eq=False)
class Connection:
    """A joint between a parent and a child part, with optional attachment regions.

    ``parent_region`` and ``child_region`` are polygons of shape (n, 2) in the
    sketch frames of the parent and child, or None for the default region.
    """

    parent: str
    child: str
    parent_region: np.ndarray | None = None
    child_region: np.ndarray | None = None


@dataclass(frozen=True, eq=False)
class Character:
    """A sketched, twice-posed character.

    Attributes
    ----------
    name : str
    root : str
        The main body: fixed, carries the motor.
    components : tuple of Component
    connections : tuple of Connection
        A tree rooted at ``root``.
    pose_a, pose_b : dict of str to Transform
        Sketch frame to world for each listed component; others are at the identity.
    """

    name: str
    root: str
    components: tuple[Component, ...]
    connections: tuple[Connection, ...]
    pose_a: dict[str, Transform] = field(default_factory=dict)
    pose_b: dict[str, Transform] = field(default_factory=dict)

    def component(self, component_id: str) -> Component:
        for component in self.components:
            if component.id == component_id:
                return component
        raise KeyError(component_id)

    def transform(self, component_id: str, pose: str) -> Transform:
        """Transform of a component in pose ``"a"`` or ``"b"``."""
        poses = self.pose_a if pose == "a" else self.pose_b
        return poses.get(component_id, Transform())

    def children(self, component_id: str) -> list[Connection]:
        return [c for c in self.connections if c.parent == component_id]

    def parent_connection(self, component_id: str) -> Connection | None:
        for connection in self.connections:
            if connection.child == component_id:
                return connection
        return None

    def connection(self, parent: str, child: str) -> Connection:
        for connection in self.connections:
            if connection.parent == parent and connection.child == child:
                return connection
        raise KeyError(f"{parent} -> {child}")

    def outline_in_pose(self, component_id: str, pose: str) -> np.ndarray:
        """World outline of a component in pose ``"a"`` or ``"b"``, shape (n, 2)."""
        return self.transform(component_id, pose).apply(self.component(component_id).outline)

    def largest_extent(self) -> float:
        """Largest side of the bounding box of all outlines in pose a (mm)."""
        points = np.vstack([self.outline_in_pose(c.id, "a") for c in self.components])
        return float(np.max(points.max(axis=0) - points.min(axis=0)))

    def descendants(self, component_id: str) -> list[str]:
        """``component_id`` and every part below it in the connection tree, parents first."""
        found = [component_id]
        for part in found:
            found += [c.child for c in self.children(part)]
        return found

    def with_poses_swapped(self, component_ids) -> Character:
        """The character with pose a and pose b exchanged for the listed components."""
        swapped = set(component_ids)
        pose_a = {c.id: self.transform(c.id, "b" if c.id in swapped else "a") for c in self.components}
        pose_b = {c.id: self.transform(c.id, "a" if c.id in swapped else "b") for c in self.components}
        return Character(self.name, self.root, self.components, self.connections, pose_a, pose_b)

    def with_pose_b(self, pose_b: dict[str, Transform]) -> Character:
        return Character(self.name, self.root, self.components, self.connections, dict(self.pose_a), dict(pose_b))

    def to_json(self) -> bytes:
        """The character file's bytes (:func:`chacra.formats.to_json`)."""
        from chacra.formats.writing import to_json  # the formats layer writes; imported on first use

        return to_json(self)

    def save(self, path: str | Path) -> None:
        """Write the character file atomically (:func:`chacra.formats.save`)."""
        from chacra.formats.files import save

        save(self, path)
