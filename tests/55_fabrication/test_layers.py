"""The layers, checked independently: re-simulate the layered mechanism and test every pair with shapely."""

from dataclasses import replace

import numpy as np
import pytest
import shapely

import chacra
from chacra.fabrication import FabricationSettings, plan_fabrication
from chacra.fabrication.check import _local, check_plan
from chacra.fabrication.collisions import MotionShapes, collision_outline, pose_rows, sweep
from chacra.fabrication.layers import assign_layers, layer_constraints, meshing_groups
from chacra.fabrication.parts import physical_parts
from chacra.fabrication.pins import pin_groups
from chacra.formats.reading import parse_mechanism

_STEPS = 360  # twice as fine as the layers were worked out at


@pytest.fixture(scope="module")
def resimulated(plans):
    """name -> (mechanism read back from its file, its motion at 360 steps, physical parts by body)."""
    result = {}
    for name, plan in plans.items():
        mechanism = parse_mechanism(plan.mechanism.to_json(), f"{name}.mechanism.json")
        motion = chacra.simulate(mechanism, steps=_STEPS)
        result[name] = (mechanism, motion, {part.body: part for part in plan.parts})
    return result


def _placed(outline, rows):
    return shapely.polygons(sweep(np.asarray(outline, dtype=float), rows))


def test_no_two_parts_of_a_layer_ever_overlap(resimulated):
    for name, (mechanism, motion, parts) in resimulated.items():
        rows = pose_rows(mechanism, motion)
        meshing = {frozenset((a, b)) for group in meshing_groups(mechanism) for a in group for b in group if a != b}
        bodies = [body.id for body in mechanism.bodies]
        placed = {body: _placed(parts[body].outline, rows[body]) for body in bodies}
        layer = {body.id: body.layer for body in mechanism.bodies}
        for i, first in enumerate(bodies):
            for second in bodies[i + 1:]:
                if layer[first] != layer[second]:
                    continue
                if frozenset((first, second)) in meshing:  # teeth in mesh may touch, never overlap
                    area = shapely.area(shapely.intersection(placed[first], placed[second]))
                    assert area.max() < 0.5, (name, first, second, area.max())
                    continue
                touching = shapely.intersects(placed[first], placed[second])
                assert not touching.any(), (name, first, second, int(np.argmax(touching)))


def test_layers_read_back_from_the_file(resimulated, plans):
    for name, (mechanism, _, _) in resimulated.items():
        assert {b.id: b.layer for b in mechanism.bodies} == plans[name].layers
        assert mechanism.body(mechanism.ground).layer == 0


def test_meshing_gears_share_a_layer(plans):
    for name, plan in plans.items():
        for group in meshing_groups(plan.mechanism):
            assert len({plan.layers[body] for body in group}) == 1, name


def test_every_part_over_a_pin_is_reported(resimulated, plans):
    """A part in a layer that a pin passes through must never come over the pin, or the plan says so."""
    for name, (mechanism, motion, parts) in resimulated.items():
        plan = plans[name]
        reported = [p for p in check_plan(plan).problems if p.kind in ("pin", "spacer")]
        rows = pose_rows(mechanism, motion)
        for pin in plan.pins:
            seat = pin.bodies[0]
            joint_point = next(s.point for g in pin_groups(mechanism) if g.id == pin.id for s in g.seats
                               if s.body == seat)
            path = shapely.points(sweep(np.asarray(joint_point).reshape(1, 2), rows[seat])[:, 0, :])
            for body in mechanism.bodies:
                if body.id in pin.bodies or not pin.back < body.layer < pin.front:
                    continue
                part = parts[body.id]
                if any(slot.pin == pin.id for slot in part.slots):  # the pin runs in a slot: the material
                    material = shapely.Polygon(part.outline, holes=[slot.outline for slot in part.slots])
                    local = _local(shapely.get_coordinates(path), rows[body.id])
                    distance = shapely.distance(material, shapely.points(local))
                else:
                    distance = shapely.distance(_placed(collision_outline(part.outline, body.role), rows[body.id]),
                                                path)
                if distance.min() < pin.diameter / 2:
                    assert any(p.subject == f"part {body.id}" and p.pin == pin.id and p.motor_deg is not None
                               and p.describe().startswith(f"part {body.id}: in layer {body.layer} passes over")
                               for p in reported), (name, pin.id)


def test_as_few_layers_as_the_search_can_prove_or_close(plans):
    for name, plan in plans.items():
        layering = plan.layering
        # the search first avoids parts passing over pins, then saves layers: the Ballerina's many
        # crossing arms cost it 10 layers against a lower bound of 6
        assert layering.lower_bound <= layering.count <= layering.lower_bound + 5, name
        assert sorted(set(plan.layers.values())) == list(range(layering.count)), name


def test_the_repair_unblocks_pins_and_never_blocks_more(designed):
    """Moving parts after the greedy search leaves no more blocked pins than it found (timing: benchmarks/)."""
    from chacra.fabrication.layers import _Search

    for name in ("ballerina", "dragon-neck"):
        mechanism = designed[name]
        settings = FabricationSettings()
        groups = pin_groups(mechanism)
        parts, _ = physical_parts(mechanism, groups, settings)
        motion = chacra.simulate(mechanism, steps=settings.check_steps)
        rows = pose_rows(mechanism, motion)
        outlines = {part.body: collision_outline(part.outline, part.role) for part in parts}
        gears = frozenset(part.body for part in parts if part.role == "gear")
        shapes = MotionShapes.build(outlines, rows, clearance=settings.motion_clearance, reach=10.0,
                                    round_bodies=gears)
        constraints = layer_constraints(mechanism, groups, shapes, settings)
        search = _Search(constraints)
        greedy = search.run(next(search.orders(np.random.default_rng(0))))[0]
        repaired = search.repair(greedy, 200)
        assert search.score(repaired)[0] <= search.score(greedy)[0], name
        assert sorted(set(repaired.values())) == list(range(len(set(repaired.values()))))
        assert repaired[search.ground] == 0
        for a, b in constraints.conflicts:  # never two conflicting parts in one layer
            assert repaired[search.node_of[a]] != repaired[search.node_of[b]], (name, a, b)
        final = assign_layers(constraints)
        assert search.score({n: final.layers[search.members[n][0]] for n in search.nodes})[0] <= \
            search.score(greedy)[0]


def test_sound_layers_of_a_file_are_kept_and_unsound_ones_replaced(designed):
    mechanism = designed["nodding-bird"]
    kept = plan_fabrication(mechanism)
    assert kept.layers == {b.id: b.layer for b in mechanism.bodies}
    flat = replace(mechanism, bodies=tuple(replace(b, layer=0) for b in mechanism.bodies))
    redone = plan_fabrication(flat)
    assert redone.layers == kept.layers
    assert any(p.subject == "layers" and p.reason.startswith("laid out in new layers: the file's layers do not suit") for p in redone.problems)


def test_blocked_weighs_the_pairs_that_violations_list(plans):
    """The search's count of blocked pins is the weight of the (pin, obstacle) pairs found one by one."""
    from chacra.fabrication.layers import _Search

    for name in ("dragon-neck", "nodding-bird", "flapping-bird"):
        constraints = plans[name].constraints
        rng = np.random.default_rng(5)
        weights = {(pin, body): int(rng.integers(1, 4)) for pin, found in constraints.obstacles.items() for body in found}
        search = _Search(replace(constraints, weights=weights))
        for _ in range(20):
            layers = {node: int(rng.integers(0, 4)) for node in search.nodes}
            pairs = search._violations({node: float(value) for node, value in layers.items()})
            assert search.blocked(layers) == sum(search.weight.get(pair, 1) for pair in pairs)


def test_pin_paths_sweep_every_first_seat_as_sweep_does(designed):
    """All pins at once, the same values as sweeping each pin's first seat on its own."""
    from chacra.fabrication.layers import pin_paths
    from chacra.kinematics import simulate

    mechanism = designed["nodding-bird"]
    groups = pin_groups(mechanism)
    rows = pose_rows(mechanism, simulate(mechanism, steps=36))
    paths = pin_paths(mechanism, groups, rows)
    assert set(paths) == {group.id for group in groups}
    for group in groups:
        seat = group.seats[0]
        alone = sweep(np.asarray(seat.point, dtype=float).reshape(1, 2), rows[seat.body])[:, 0, :]
        assert paths[group.id].shape == (36, 2) and np.array_equal(paths[group.id], alone)
    assert pin_paths(mechanism, (), rows) == {}
