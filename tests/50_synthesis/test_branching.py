"""Branching characters (issue: branching): several limbs on the root geared to one motor, forks inside limbs."""

import cmath
import math

import numpy as np
import pytest
import shapely

import chacra
from chacra.errors import DesignError, FormatError
from chacra.examples import example
from chacra.geometry import Transform, pitch_radius
from chacra.model import Character, Component, Connection
from chacra.synthesis import DesignOptions, synthesize
from chacra.synthesis.assembly import assemble
from chacra.synthesis.report import out_of_phase_character

BRANCHING = ["ballerina", "flapping-bird"]


# ------------------------------------------------------------------ characters


def _square(centre, half: float) -> np.ndarray:
    x, y = centre
    return np.array([[x - half, y - half], [x + half, y - half], [x + half, y + half], [x - half, y + half]])


def _link(start, end, width: float) -> np.ndarray:
    start, end = np.asarray(start, float), np.asarray(end, float)
    axis = (end - start) / np.linalg.norm(end - start)
    normal = np.array([-axis[1], axis[0]])
    a, b = start - 8 * axis, end + 8 * axis
    return np.array([a - width * normal, b - width * normal, b + width * normal, a + width * normal])


def random_tree(seed: int) -> Character:
    """A 220 x 150 mm torso with 2-3 limbs around it; limbs are chains of 1-3 links, some forking in two.

    In pose b every link turns by 15-40 degrees (random sign) about its pin, carrying its children.
    """
    rng = np.random.default_rng(seed)
    width, height = 220.0, 150.0
    components = [Component("torso", np.array([[0, 0], [width, 0], [width, height], [0, height]], float))]
    pins, turns, parents, regions = {}, {}, {}, {}

    def chain(parent: str, start: np.ndarray, direction: float, depth: int) -> None:
        length, thickness = rng.uniform(45, 80), rng.uniform(8, 14)
        end = start + length * np.array([math.cos(direction), math.sin(direction)])
        part = f"p{len(pins) + 1}"
        components.append(Component(part, _link(start, end, thickness)))
        pins[part], parents[part] = complex(*start), parent
        turns[part] = math.radians(rng.uniform(15, 40) * rng.choice([-1, 1]))
        regions[part] = (_square(start, 12), _square(start, 12))
        if depth > 1:
            chain(part, end, direction + rng.uniform(-0.5, 0.5), depth - 1)
        if depth == 2 and rng.random() < 0.4:  # a fork: a second child in the middle of this link
            chain(part, 0.5 * (start + end), direction + rng.choice([-1, 1]) * rng.uniform(0.7, 1.1), 1)

    centre = np.array([width / 2, height / 2])
    limbs = int(rng.integers(2, 4))
    for angle in np.linspace(0, 2 * math.pi, limbs, endpoint=False) + rng.uniform(0, 2 * math.pi):
        ray = np.array([math.cos(angle), math.sin(angle)])
        reach = min(width / 2 / max(abs(ray[0]), 1e-9), height / 2 / max(abs(ray[1]), 1e-9))
        chain("torso", centre + 0.85 * reach * ray, angle + rng.uniform(-0.4, 0.4), int(rng.integers(1, 4)))
    frames = {"torso": (1 + 0j, 0j)}
    for part in pins:
        rotation, translation = frames[parents[part]]
        pin = translation + rotation * pins[part]
        turned = rotation * cmath.exp(1j * turns[part])
        frames[part] = (turned, pin - turned * pins[part])
    pose_b = {part: Transform(math.degrees(cmath.phase(r)), (t.real, t.imag))
              for part, (r, t) in frames.items() if part != "torso"}
    connections = tuple(Connection(parents[part], part, *regions[part]) for part in pins)
    return Character(f"tree-{seed}", "torso", tuple(components), connections, {}, pose_b)


@pytest.fixture(scope="module", params=BRANCHING)
def branching(request):
    character = example(request.param)
    structure = synthesize(character, DesignOptions())
    return character, structure, assemble(character, structure)


def _gear_bodies(mechanism):
    return [body for body in mechanism.bodies if body.role == "gear"]


def _world_polygon(body, pose: Transform) -> shapely.Polygon:
    return shapely.Polygon(pose.apply(body.outline))


# ------------------------------------------------------------------ examples


def test_branching_examples_design_and_verify_on_one_motor(branching):
    character, structure, mechanism = branching
    assert len(character.children(character.root)) >= 2
    report = chacra.verify(mechanism, character)
    assert report.ok, report.problems
    assert report.degrees_of_freedom == 1
    assert mechanism.motor in {joint.id for joint in mechanism.joints}  # the one motor
    assert mechanism.gears, "limbs on the root are linked by gears"
    assert len(_gear_bodies(mechanism)) == len(structure.gear_train.gears)


def test_gear_pairs_mesh_at_the_sum_of_their_pitch_radii(branching):
    character, structure, mechanism = branching
    train = structure.gear_train
    joints = {joint.id: joint for joint in mechanism.joints}
    bodies = {body.id: body for body in mechanism.bodies}
    gear_index = {f"{character.root}:gear-{k + 1}": k for k in range(len(train.gears))}
    assert len(mechanism.gears) == len(train.meshes)
    for pair, mesh in zip(mechanism.gears, train.meshes):
        first, second = joints[pair.joint_a], joints[pair.joint_b]
        gears = [first.body_b if first.body_b in gear_index else first.body_a,
                 second.body_b if second.body_b in gear_index else second.body_a]
        assert [gear_index[g] for g in gears] == list(mesh)
        driver, driven = (train.gears[gear_index[g]] for g in gears)
        centres = [bodies[g].pose_a.translation for g in gears]
        distance = float(np.hypot(*(np.asarray(centres[0]) - np.asarray(centres[1]))))
        assert distance == pytest.approx(pitch_radius(driver.teeth, driver.module)
                                         + pitch_radius(driven.teeth, driven.module), abs=1e-9)
        assert pair.ratio == pytest.approx(-driver.teeth / driven.teeth, rel=1e-12)  # ratios as written
        # the outline is the gear that was planned: tips one module outside the pitch circle
        tips = np.hypot(*bodies[gears[1]].outline.T).max()
        assert tips == pytest.approx(pitch_radius(driven.teeth, driven.module) + driven.module)


def test_every_gear_turns_about_a_pin_on_the_root_and_sits_on_it(branching):
    character, structure, mechanism = branching
    root = shapely.Polygon(character.component(character.root).outline)
    for gear in structure.gear_train.gears:
        assert root.contains(shapely.Point(gear.centre.real, gear.centre.imag))
        assert gear.teeth >= 18  # no undercut at a 20-degree pressure angle
    for body in _gear_bodies(mechanism):
        pins = [j for j in mechanism.joints if body.id in (j.body_a, j.body_b) and character.root in (j.body_a, j.body_b)]
        assert len(pins) == 1


def test_gears_never_overlap_over_the_whole_cycle(branching):
    character, structure, mechanism = branching
    gears = _gear_bodies(mechanism)
    meshing = {tuple(sorted(m)) for m in structure.gear_train.meshes}
    motion = chacra.simulate(mechanism, steps=72)
    worst_mesh, closest_apart = 0.0, math.inf
    for step in range(motion.steps):
        polygons = []
        for body in gears:
            rotation, x, y = motion.poses[body.id][step]
            polygons.append(_world_polygon(body, Transform(float(rotation), (float(x), float(y)))))
        for i in range(len(polygons)):
            for j in range(i + 1, len(polygons)):
                if (i, j) in meshing:
                    worst_mesh = max(worst_mesh, polygons[i].intersection(polygons[j]).area)
                else:
                    closest_apart = min(closest_apart, polygons[i].distance(polygons[j]))
    assert worst_mesh < 1e-3  # mm^2: teeth interleave, they never cut into each other
    assert closest_apart > 0.0


def test_all_limbs_reach_pose_b_at_the_same_motor_angle(branching):
    character, structure, mechanism = branching
    report = chacra.verify(mechanism, character)
    assert report.pose_b_error_mm < 0.01  # exact connectors: every limb at once


# ------------------------------------------------------------------ out of phase


def test_a_limb_half_a_turn_out_of_phase():
    character = example("flapping-bird")
    mechanism = chacra.design(character, out_of_phase=["head"], fabricate=False)
    swapped = out_of_phase_character(character, ["head"])
    assert chacra.verify(mechanism, swapped).ok
    bodies = {body.id: body for body in mechanism.bodies}
    assert bodies["head"].pose_a == character.transform("head", "b")  # starts nodded
    assert bodies["wing-near"].pose_a == character.transform("wing-near", "a")
    # when the wings are in pose b, the head is back in pose a
    motion = chacra.simulate(mechanism, steps=360)
    wing_b = character.transform("wing-near", "b").rotation_deg
    step = int(np.argmin(np.abs(motion.poses["wing-near"][:, 0] - wing_b)))
    rotation, x, y = motion.poses["head"][step]
    head_a = character.transform("head", "a")
    assert float(rotation) == pytest.approx(head_a.rotation_deg, abs=0.05)
    assert (float(x), float(y)) == pytest.approx(tuple(head_a.translation), abs=0.05)


def test_out_of_phase_names_only_limbs_of_the_root():
    with pytest.raises(FormatError) as raised:
        chacra.design(example("flapping-bird"), out_of_phase=["beak"], fabricate=False)
    assert str(raised.value) == "out-of-phase: beak: not a part joined to the root; choose one of wing-near, wing-far, head"


def test_cli_out_of_phase(tmp_path, capsys):
    from chacra.cli.main import main

    character = tmp_path / "bird.chacra.json"
    example("flapping-bird").save(character)
    # the motion is under test here, not the layers (tests/55_fabrication): the bare mechanism
    assert main(["design", str(character), "-o", str(tmp_path / "bird.mechanism.json"), "--out-of-phase", "head",
                 "--no-fabricate"]) == 0
    assert main(["verify", str(tmp_path / "bird.mechanism.json")]) == 0
    mechanism = str(tmp_path / "bird.mechanism.json")
    assert main(["verify", mechanism, "--character", str(character), "--out-of-phase", "head", "--dynamics"]) == 0
    # the file names the head as out of phase: verify takes it without being told again
    assert main(["verify", mechanism, "--character", str(character)]) == 0
    import json
    from pathlib import Path

    document = json.loads(Path(mechanism).read_text())
    assert document.pop("out_of_phase") == ["head"]
    Path(mechanism).write_text(json.dumps(document))
    assert main(["verify", mechanism, "--character", str(character)]) == 1  # the head is half a turn behind
    capsys.readouterr()
    assert main(["design", str(character), "-o", str(tmp_path / "x.mechanism.json"), "--out-of-phase", "tail"]) == 2
    assert capsys.readouterr().err.strip().endswith("out-of-phase: tail: not a part joined to the root; "
                                                    "choose one of wing-near, wing-far, head")
    assert not (tmp_path / "x.mechanism.json").exists()


# ------------------------------------------------------------------ unseen trees


def test_random_trees_design_and_verify():
    """Characters never seen before: at least 9 in 10 build; the others name the connection that fails."""
    built, forks = 0, 0
    seeds = range(20)
    for seed in seeds:
        character = random_tree(seed)
        try:
            mechanism = chacra.design(character, fabricate=False)
        except DesignError as error:
            assert str(error).startswith("connection ") and " -> " in str(error)
            continue
        report = chacra.verify(mechanism, character)
        assert report.ok, (seed, report.problems)
        assert report.degrees_of_freedom == 1 and mechanism.gears
        built += 1
        forks += any(len(character.children(c.id)) >= 2 for c in character.components if c.id != character.root)
    assert built >= 18
    assert forks >= 3  # inner parts with two children were among them


def test_an_inner_part_drives_two_children_from_one_rocker():
    character = next(c for c in map(random_tree, range(20))
                     if any(len(c.children(p.id)) >= 2 for p in c.components if p.id != c.root))
    structure = synthesize(character, DesignOptions())
    fork = next(p.id for p in character.components if p.id != character.root and len(character.children(p.id)) >= 2)
    placements = [structure.placements[c.child] for c in character.children(fork)]
    assert fork in structure.rockers  # one propagator on the fork ...
    assert all(p.arm_offset is not None for p in placements)  # ... carries an arm K for each child
    assert chacra.verify(assemble(character, structure), character).ok



def test_an_idler_is_placed_only_where_its_teeth_clear_the_roots_pins():
    # a pin fixed on the root would go round inside a turning idler: no layer order or slot clears it
    from chacra.synthesis.gears import GearSpec, plan_gear_train, tip_radius

    spec = GearSpec()
    asked = []

    def anywhere(centre, tip):
        asked.append(tip)
        return True

    train = plan_gear_train(0j, "a", [("b", 80 + 0j, 1.0)], spec, on_root=anywhere)
    idlers = [gear for gear in train.gears if gear.limb is None]
    assert len(idlers) == 1 and asked[-1] == pytest.approx(tip_radius(idlers[0].teeth, spec.module))
    assert tip_radius(24, 1.5) == pytest.approx(pitch_radius(24, 1.5) + 1.5)
    pin = idlers[0].centre + 1j * (asked[-1] + 1.0)  # a root pin 1 mm beyond that idler's tips

    def clear_of_the_pin(centre, tip):
        return abs(centre - pin) >= tip + 3.6

    other = plan_gear_train(0j, "a", [("b", 80 + 0j, 1.0)], spec, on_root=clear_of_the_pin)
    assert other is not None
    assert all(abs(g.centre - pin) >= tip_radius(g.teeth, spec.module) + 3.6 for g in other.gears if g.limb is None)
