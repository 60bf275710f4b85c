"""Turn a :class:`~chacra.synthesis.design.Structure` into a mechanism, body by body and pin by pin."""

from __future__ import annotations

import cmath
import functools
import math

import numpy as np

from chacra.geometry import Transform, spur_gear_outline
from chacra.model import Character, Mechanism, MechanismBuilder
from chacra.synthesis.connectors import relative_frames
from chacra.synthesis.design import Placement, Structure
from chacra.synthesis.frames import apply, compose, frame_of, transform_of

__all__ = ["assemble", "body_ids"]


def body_ids(parent: str, child: str) -> dict[str, str]:
    """Ids of the bodies chacra adds for one connection (and for the child's rocker)."""
    stem = f"{parent}/{child}"
    return {"crank": f"{stem}:crank", "trimmer": f"{stem}:trimmer", "bar1": f"{stem}:connector-1",
            "bar2": f"{stem}:connector-2", "rocker": f"{child}:rocker", "propagator": f"{child}:propagator"}


class _World:
    """World positions, in pose A and pose B, of points given in a component's sketch frame.

    Pose A is the character's pose a; pose B is where the mechanism takes the
    components (the character's pose b when every connector is exact, within
    the tolerance of verify when some are approximate).
    """

    def __init__(self, character: Character, structure: Structure) -> None:
        self.frames = {"a": {c.id: frame_of(character.transform(c.id, "a")) for c in character.components},
                       "b": {character.root: frame_of(character.transform(character.root, "b"))}}
        self.relative_b: dict[str, tuple] = {}  # child id -> its reached frame in its parent's frame
        frontier = [character.root]
        while frontier:  # parents before children
            parent = frontier.pop(0)
            for connection in character.children(parent):
                rotation, translation = structure.placements[connection.child].frames
                reached = (complex(rotation[structure.pose_b_index]), complex(translation[structure.pose_b_index]))
                self.relative_b[connection.child] = reached
                self.frames["b"][connection.child] = compose(self.frames["b"][parent], reached)
                frontier.append(connection.child)

    def point(self, component: str, pose: str, point: complex) -> np.ndarray:
        value = apply(self.frames[pose][component], point)
        return np.array([value.real, value.imag])


def _add_components(builder: MechanismBuilder, character: Character, world: _World) -> None:
    for component in character.components:
        builder.add_body(component.id, "component", character.transform(component.id, "a"),
                         transform_of(world.frames["b"][component.id]), outline=component.outline,
                         name=component.name, color=component.color)


class _Builder(MechanismBuilder):
    """A :class:`MechanismBuilder` whose pins invert each body's pose A once, not once per pin (the same
    inverse, the same local points)."""

    def __init__(self, character: str, ground: str) -> None:
        super().__init__(character, ground)
        self._inverses: dict[str, tuple] = {}  # body id -> (the body, the inverse of its pose A)

    def local(self, body_id: str, world_point) -> np.ndarray:
        body = self.bodies[body_id]
        found = self._inverses.get(body_id)
        if found is None or found[0] is not body:
            found = self._inverses[body_id] = (body, body.pose_a.inverse())
        return found[1].apply(np.asarray(world_point, dtype=float))


class _Assembler:
    def __init__(self, character: Character, structure: Structure) -> None:
        self.character = character
        self.structure = structure
        self.world = _World(character, structure)
        self.builder = _Builder(character.name, ground=character.root)
        self.gear_of: dict[str, str] = {}  # child of the root -> the gear that carries its crank

    def pair(self, component: str, point_a: complex, point_b: complex):
        return self.world.point(component, "a", point_a), self.world.point(component, "b", point_b)

    def bar(self, body_id: str, role: str, start, end) -> None:
        self.builder.add_bar(body_id, role, start[0], end[0], start[1], end[1])

    def connection(self, placement: Placement) -> None:
        connection, connector = placement.connection, placement.connector
        parent, child = connection.parent, connection.child
        ids = body_ids(parent, child)
        frame_a, _ = relative_frames(self.character, connection)
        frame_b = self.world.relative_b[child]  # where the connector takes the child: pose b, or near it
        index = self.structure.pose_b_index
        if placement.arm_offset is None:  # a crank on the root
            arm_b = placement.arm_direction_a * cmath.exp(1j * placement.arm_turn * self.structure.motor_b)
            pivot = self.pair(parent, placement.driver_pivot, placement.driver_pivot)
            end = self.pair(parent, placement.driver_pivot + placement.arm_length * placement.arm_direction_a,
                            placement.driver_pivot + placement.arm_length * arm_b)
            if child in self.gear_of:  # the crank is a gear of the train
                driver = self.gear_of[child]
            else:
                self.bar(ids["crank"], "crank", pivot, end)
                self.builder.motor(self.builder.pin(parent, ids["crank"], pivot[0]))
                driver = ids["crank"]
        else:  # an arm on the parent's rocker
            rocker = self.structure.rockers[parent]
            turn = cmath.exp(1j * placement.arm_offset)
            end = self.pair(parent, placement.driver_pivot + placement.arm_length * rocker.direction[0] * turn,
                            placement.driver_pivot + placement.arm_length * rocker.direction[index] * turn)
            driver = body_ids("", parent)["rocker"]
        attach = self.pair(parent, placement.attach_a, placement.attach_b)
        self.bar(ids["trimmer"], "trimmer", end, attach)
        self.builder.pin(driver, ids["trimmer"], end[0])
        if connector.kind == "pin":
            self.builder.pin(parent, child, self.world.point(parent, "a", connector.pivot))
            self.builder.pin(ids["trimmer"], child, attach[0])
            return
        for bar, pivot, tip in (("bar1", connector.pivot, connector.tip),
                                ("bar2", connector.second_pivot, connector.second_tip)):
            start = self.pair(parent, pivot, pivot)
            finish = self.pair(parent, apply(frame_a, tip), apply(frame_b, tip))
            self.bar(ids[bar], "connector", start, finish)
            self.builder.pin(parent, ids[bar], start[0])
            self.builder.pin(ids[bar], child, finish[0])
        self.builder.pin(ids["trimmer"], ids["bar1"], attach[0])

    def rocker(self, component: str) -> None:
        rocker = self.structure.rockers[component]
        placement = self.structure.placements[component]
        parent = placement.connection.parent
        ids = body_ids(parent, component)
        frame_a, _ = relative_frames(self.character, placement.connection)
        frame_b = self.world.relative_b[component]
        pivot = self.pair(parent, apply(frame_a, placement.rocker_pivot), apply(frame_b, placement.rocker_pivot))
        joint = self.pair(parent, rocker.propagator.joint_a, rocker.propagator.joint_b)
        anchor = self.pair(parent, rocker.anchor, rocker.anchor)
        self.bar(ids["rocker"], "rocker", pivot, joint)
        self.bar(ids["propagator"], "propagator", anchor, joint)
        self.builder.pin(component, ids["rocker"], pivot[0])
        self.builder.pin(parent, ids["propagator"], anchor[0])
        self.builder.pin(ids["rocker"], ids["propagator"], joint[0])

    def gears(self) -> None:
        """The gear train: a body per gear, pinned to the root at its centre, and a gear pair per mesh."""
        train = self.structure.gear_train
        root = self.character.root
        root_frame = self.world.frames["a"][root]
        rates = [1.0] + [0.0] * (len(train.gears) - 1)
        for driver, driven in train.meshes:
            rates[driven] = rates[driver] * train.ratio((driver, driven))
        joints = []
        for k, gear in enumerate(train.gears):
            body_id = f"{root}:gear-{k + 1}"
            centre = self.world.point(root, "a", gear.centre)
            turn_a = math.degrees(gear.rotation + cmath.phase(root_frame[0]))
            turn_b = turn_a + math.degrees(rates[k] * self.structure.motor_b)
            self.builder.add_body(body_id, "gear", Transform(turn_a, (float(centre[0]), float(centre[1]))),
                                  Transform(turn_b, (float(centre[0]), float(centre[1]))),
                                  outline=_gear_outline(gear.teeth, gear.module))
            joints.append(self.builder.pin(root, body_id, centre))
            if gear.limb is not None:
                self.gear_of[gear.limb] = body_id
        self.builder.motor(joints[0])
        for mesh in train.meshes:
            self.builder.gear(joints[mesh[0]], joints[mesh[1]], train.ratio(mesh))

    def run(self) -> Mechanism:
        _add_components(self.builder, self.character, self.world)
        if self.structure.gear_train is not None:
            self.gears()
        order = self.breadth_first()
        for child in order:
            self.connection(self.structure.placements[child])
            if child in self.structure.rockers:
                self.rocker(child)
        return self.builder.build()

    def breadth_first(self) -> list[str]:
        order, frontier = [], [self.character.root]
        while frontier:
            component = frontier.pop(0)
            for connection in self.character.children(component):
                order.append(connection.child)
                frontier.append(connection.child)
        return order


@functools.lru_cache(maxsize=256)
def _cached_gear_outline(teeth: int, module: float) -> np.ndarray:
    outline = spur_gear_outline(teeth, module)
    outline.flags.writeable = False
    return outline


def _gear_outline(teeth: int, module: float) -> np.ndarray:
    """:func:`spur_gear_outline` of a gear, drawn once per size (a few hundred points each): a copy."""
    return _cached_gear_outline(int(teeth), float(module)).copy()


def assemble(character: Character, structure: Structure) -> Mechanism:
    """Build the mechanism: components keep their ids, outlines and poses; added bodies are named by role."""
    return _Assembler(character, structure).run()
