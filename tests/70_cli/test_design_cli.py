"""``chacra design``: writes a verified mechanism, or exits 1 naming the connection and writes nothing."""

import cmath
import dataclasses
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import chacra
from chacra.errors import DesignError
from chacra.formats import load
from chacra.geometry import Transform
from chacra.model import Character, Component, Connection, Mechanism
from support.cli import cli

SLIDE_AWAY = ("error: connection base -> arm: no connector reaches pose b: the child slides 400 mm without turning, "
              "and no two parallel bars fit in the regions; enlarge the regions or bring pose b closer")


def rect(x0, y0, x1, y1):
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def turn_about(point, degrees: float) -> Transform:
    turn = cmath.exp(1j * math.radians(degrees))
    centre = complex(*point)
    shift = centre - turn * centre
    return Transform(degrees, (shift.real, shift.imag))


def slide_away() -> Character:
    """A plate and an arm whose pose b is 400 mm away, far beyond any coupling between 10 mm regions."""
    region = rect(90, -5, 100, 5)
    return Character("slide-away", "base", (Component("base", rect(0, -30, 100, 30)),
                                            Component("arm", rect(90, -10, 180, 10))),
                     (Connection("base", "arm", region, region),), {}, {"arm": Transform(0.0, (400.0, 0.0))})


def barely_turning() -> Character:
    """Three parts: the first link turns 30 degrees, the second only 3 more: too little for any 3 mm pin's arm."""
    square = lambda x: rect(x - 14, -14, x + 14, 14)  # noqa: E731
    pose_b = turn_about((40.0, 0.0), 30.0)
    return Character("three", "base", (Component("base", rect(-40, -30, 40, 30)), Component("a", rect(30, -8, 110, 8)),
                                       Component("b", rect(100, -8, 180, 8))),
                     (Connection("base", "a", square(40), square(40)), Connection("a", "b", square(110), square(110))),
                     {}, {"a": pose_b, "b": pose_b.compose(turn_about((110.0, 0.0), 3.0))})


SHORT_ARM = ("error: connection a -> b: it turns 3 degrees, and with 3 mm pins in 3.2 mm holes no arm reaches the "
             "5.2 mm two holes need (2.3 mm at best); it needs at least 7 degrees or a part about 2.3 times longer")


def run(folder, *arguments, timeout=180):
    environment = dict(os.environ, MPLBACKEND="Agg")
    environment.pop("CHACRA_DEBUG", None)
    return subprocess.run([sys.executable, "-m", "chacra", *map(str, arguments)], cwd=folder, capture_output=True,
                          text=True, timeout=timeout, env=environment)


def test_an_impossible_character_exits_1_naming_the_connection_and_writes_nothing(tmp_path):
    slide_away().save(tmp_path / "slide.chacra.json")
    result = run(tmp_path, "design", "slide.chacra.json", "-o", "slide.mechanism.json")
    assert result.returncode == 1
    assert "Traceback" not in result.stderr + result.stdout
    assert result.stderr.splitlines() == [SLIDE_AWAY]
    assert not (tmp_path / "slide.mechanism.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["slide.chacra.json"]


def test_a_failing_design_keeps_an_existing_output(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    slide_away().save("slide.chacra.json")
    (tmp_path / "slide.mechanism.json").write_bytes(b"an older file")
    code, out, err = cli(["design", "slide.chacra.json", "-o", "slide.mechanism.json"], capsys)
    assert code == 1
    assert err.splitlines() == [SLIDE_AWAY]
    assert (tmp_path / "slide.mechanism.json").read_bytes() == b"an older file"


def test_the_failing_connection_further_down_is_named(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    barely_turning().save("three.chacra.json")
    code, out, err = cli(["design", "three.chacra.json", "-o", "three.mechanism.json"], capsys)
    assert code == 1
    assert err.splitlines() == [SHORT_ARM]
    assert not (tmp_path / "three.mechanism.json").exists()


def test_without_levers_the_message_offers_them(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    barely_turning().save("three.chacra.json")
    code, out, err = cli(["design", "three.chacra.json", "-o", "three.mechanism.json", "--no-levers"], capsys)
    assert code == 1
    # without levers the best arm is shorter, and the fixes larger
    assert err.splitlines() == [SHORT_ARM.replace("(2.3 mm at best); it needs at least 7 degrees or a part about 2.3 "
                                                  "times longer", "(2.0 mm at best); it needs at least 8 degrees, a "
                                                  "part about 2.5 times longer, or levers (drop --no-levers)")]
    assert not (tmp_path / "three.mechanism.json").exists()


def test_allow_unbuildable_writes_the_best_design_with_its_problems(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    barely_turning().save("three.chacra.json")
    code, out, err = cli(["design", "three.chacra.json", "-o", "three.mechanism.json", "--allow-unbuildable"],
                         capsys)
    assert code == 0, err
    # each problem once: the fabrication check's, on the parts as cut (the synthesis saw the same holes),
    # and one warning where errors go
    assert err.splitlines() == ["warning: three.mechanism.json is written with 4 problems (listed above): its parts "
                                "cannot all be cut and assembled as they are"]
    assert not any(line.strip().startswith(("problem: ", "warning: ")) for line in out.splitlines())
    walls = [line for line in out.splitlines() if "they merge into one" in line]
    assert walls and all(out.count(line) == 1 for line in walls)
    assert "  fabrication: 4 problem(s)" in out
    assert out.splitlines()[-1] == "wrote three.mechanism.json"
    # without the layout, the synthesis's problems: each once, beside its connection
    code, out, err = cli(["design", "three.chacra.json", "-o", "bare.mechanism.json", "--allow-unbuildable",
                          "--no-fabricate"], capsys)
    assert code == 0, err
    warnings = [line.strip() for line in out.splitlines() if line.strip().startswith("warning: ")]
    assert warnings and len(set(warnings)) == len(warnings)
    assert "less than the 5.2 mm that 3 mm pins in 3.2 mm holes need" in warnings[0]
    assert "problem: " not in out
    assert err.splitlines() == [f"warning: bare.mechanism.json is written with {len(warnings)} problem"
                                f"{'s' if len(warnings) > 1 else ''} (listed above): its parts cannot all be cut "
                                "and assembled as they are"]
    assert isinstance(load(tmp_path / "three.mechanism.json"), Mechanism)


def test_thinner_pins_make_a_short_arm_enough(tmp_path, capsys, monkeypatch):
    # 1 mm pins in 1.2 mm holes with 2 mm of wall need only 3.2 mm: the 3 degree turn can be built with them
    monkeypatch.chdir(tmp_path)
    barely_turning().save("three.chacra.json")
    # the synthesis's arms are under test (the bare mechanism); the layers have their own tests
    code, out, err = cli(["design", "three.chacra.json", "-o", "three.mechanism.json", "--pin", "1",
                          "--clearance", "0.2", "--no-fabricate"], capsys)
    assert code == 0, err
    assert err == ""
    assert "(1 mm pins in 1.2 mm holes need 3.2 mm)" in out
    assert "problem:" not in out


def test_design_takes_the_hardware_of_export_and_the_file_exports_with_it(tmp_path):
    assert run(tmp_path, "examples", "excavator", "-o", "bird.chacra.json").returncode == 0
    result = run(tmp_path, "design", "bird.chacra.json", "-o", "bird.mechanism.json", "--pin", "2", "--hole", "2.2",
                 "--thickness", "3")
    assert result.returncode == 0, result.stderr
    assert "2 mm pins in 2.2 mm holes need 4.2 mm" in result.stdout
    exported = run(tmp_path, "export", "bird.mechanism.json", "-o", "cut", "--pin", "2", "--hole", "2.2",
                   "--thickness", "3")
    assert exported.returncode == 0, exported.stderr
    assert "closer than" not in exported.stderr


@pytest.mark.parametrize("options, message", [
    (["--pin", "-1"], "error: --pin: must be from 1 mm to 10 mm, got -1"),
    (["--pin", "0"], "error: --pin: must be from 1 mm to 10 mm, got 0"),
    (["--hole", "2.9"], "error: --hole: must be larger than the pin (3 mm) to turn on it, got 2.9"),
    (["--clearance", "0"], "error: --clearance: must be more than 0 mm, got 0"),
    (["--thickness", "0"], "error: --thickness: must be from 1 mm to 20 mm, got 0"),
    (["--alpha", "45", "--alpha-max", "40"], "error: --alpha: must not be above --alpha-max (40°), got 45"),
    (["--alpha", "22", "--alpha-min", "25"], "error: --alpha: must not be below --alpha-min (25°), got 22"),
    (["--alpha-max", "95"], "error: --alpha-max: must be from 20° to 80°, got 95"),
    (["--pin", "0.5"], "error: --pin: must be from 1 mm to 10 mm, got 0.5"),
    (["--thickness", "25"], "error: --thickness: must be from 1 mm to 20 mm, got 25"),
    (["--alpha-min", "40", "--alpha-max", "30"], "error: --alpha-min: must not be above --alpha-max (30°), got 40"),
])
def test_out_of_range_hardware_and_alpha_range_exit_2(tmp_path, capsys, monkeypatch, options, message):
    monkeypatch.chdir(tmp_path)
    assert cli(["examples", "nodding-bird", "-o", "bird.chacra.json"], capsys)[0] == 0
    code, out, err = cli(["design", "bird.chacra.json", "-o", "out.mechanism.json", *options], capsys)
    assert code == 2
    assert err.splitlines() == [message]
    assert not (tmp_path / "out.mechanism.json").exists()


def test_hole_and_clearance_are_exclusive(tmp_path, capsys):
    code, out, err = cli(["design", "x.chacra.json", "-o", "x.mechanism.json", "--hole", "3.2", "--clearance", "0.2"],
                         capsys)
    assert code == 2
    assert "not allowed with argument" in err


def test_design_writes_a_mechanism_that_verifies(tmp_path):
    assert run(tmp_path, "examples", "excavator", "-o", "excavator.chacra.json").returncode == 0
    result = run(tmp_path, "design", "excavator.chacra.json", "-o", "excavator.mechanism.json")
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout.splitlines()[-1] == "wrote excavator.mechanism.json"
    mechanism = load(tmp_path / "excavator.mechanism.json")
    assert isinstance(mechanism, Mechanism)
    assert mechanism.ground == "cab"
    checked = run(tmp_path, "verify", "excavator.mechanism.json", "--character", "excavator.chacra.json")
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_same_seed_same_file(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli(["examples", "excavator", "-o", "bird.chacra.json"], capsys)[0] == 0
    for name in ("first", "second"):
        code, _, err = cli(["design", "bird.chacra.json", "-o", f"{name}.mechanism.json", "--seed", "7"], capsys)
        assert code == 0, err
    assert (tmp_path / "first.mechanism.json").read_bytes() == (tmp_path / "second.mechanism.json").read_bytes()


@pytest.mark.parametrize("option, value, message", [
    ("--alpha", "95", "error: --alpha: must be from 20° to 50°, got 95"),
    ("--alpha", "0", "error: --alpha: must be from 20° to 50°, got 0"),
    ("--alpha", "80", "error: --alpha: must be from 20° to 50°, got 80"),
    ("--min-transmission", "90", "error: --min-transmission: must be from 0° to 60°, got 90"),
])
def test_out_of_range_options_exit_2_and_write_nothing(tmp_path, capsys, monkeypatch, option, value, message):
    monkeypatch.chdir(tmp_path)
    assert cli(["examples", "excavator", "-o", "excavator.chacra.json"], capsys)[0] == 0
    code, out, err = cli(["design", "excavator.chacra.json", "-o", "out.mechanism.json", option, value], capsys)
    assert code == 2
    assert err.splitlines() == [message]
    assert not (tmp_path / "out.mechanism.json").exists()


def test_a_missing_character_file_exits_2(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(["design", "nowhere.chacra.json", "-o", "out.mechanism.json"], capsys)
    assert code == 2
    assert err.splitlines() == ["error: nowhere.chacra.json: no such file"]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("limb, message", [
    # its own crank cannot be geared out of phase: it is named, and so is the way out
    ("thigh-left", "error: connection torso -> thigh-left: no crank for this limb can be geared to the motor without "
                   "two gears clashing; move the limbs' joints apart on the root, or run thigh-left in phase with "
                   "the others (leave it out of --out-of-phase)"),
    ("thigh-right", "error: connection torso -> thigh-right: no crank for this limb can be geared to the motor "
                    "without two gears clashing; move the limbs' joints apart on the root, or run thigh-right in "
                    "phase with the others (leave it out of --out-of-phase)"),
    # another limb fails, but the limb asked out of phase is what stops the design: the message says so
    ("upper-arm-right", "error: connection torso -> thigh-left: it turns 20 degrees, and with 3 mm pins in 3.2 mm "
                        "holes no arm reaches the 5.2 mm two holes need (5.1 mm at best); it needs at least 21 "
                        "degrees, a part about 1.1 times longer, or --pin 2.5; with upper-arm-right in phase with "
                        "the others a mechanism is found (leave it out of --out-of-phase)"),
])
def test_a_limb_out_of_phase_that_stops_the_design_is_named(tmp_path, capsys, monkeypatch, limb, message):
    monkeypatch.chdir(tmp_path)
    assert cli(["examples", "ballerina", "-o", "ballerina.chacra.json"], capsys)[0] == 0
    code, out, err = cli(["design", "ballerina.chacra.json", "-o", "b.mechanism.json", "--out-of-phase", limb], capsys)
    assert code == 1
    assert err.splitlines() == [message]
    assert not (tmp_path / "b.mechanism.json").exists()


def test_levers_forbidden_that_stop_the_design_are_named(tmp_path, capsys, monkeypatch):
    """Without levers the Ballerina's thigh finds no crank whose gears clear the others; with them it does: the
    message says so, with the option to drop."""
    monkeypatch.chdir(tmp_path)
    assert cli(["examples", "ballerina", "-o", "ballerina.chacra.json"], capsys)[0] == 0
    code, out, err = cli(["design", "ballerina.chacra.json", "-o", "b.mechanism.json", "--no-levers"], capsys)
    assert code == 1
    assert err.splitlines() == ["error: connection torso -> thigh-left: no crank for this limb can be geared to the "
                                "motor without two gears clashing; move the limbs' joints apart on the root; a "
                                "mechanism with levers (drop --no-levers) is found"]
    assert not (tmp_path / "b.mechanism.json").exists()


def test_a_part_loose_enough_to_see_is_a_warning_of_design_and_analyze(tmp_path, capsys, monkeypatch):
    """The play of the pins lets the Dragon's neck4 sit 11 degrees off pose B: both commands say it, in the same
    words, with what to change."""
    monkeypatch.chdir(tmp_path)
    assert cli(["examples", "dragon-neck", "-o", "dragon.chacra.json"], capsys)[0] == 0
    code, out, err = cli(["design", "dragon.chacra.json", "-o", "dragon.mechanism.json"], capsys)
    assert code == 0, err
    warning = ("  warning: at pose B neck4 may sit up to 11 degrees off its pose through the play of the pins (at "
               "worst, with 0.1 mm of clearance per pin): it looks loose and falls short of the motion drawn; holes "
               "of 3.1 mm (--hole 3.1) halve the play")
    lines = out.splitlines()
    assert lines[-3].startswith("motor: peak torque ") and lines[-2] == warning
    code, out, err = cli(["analyze", "dragon.mechanism.json"], capsys)
    assert code == 0 and warning in out.splitlines()


def region_off_the_arm() -> Character:
    """The slide-away plate and arm, with the arm's region drawn 30 mm beyond the arm's end."""
    character = slide_away()
    connection = character.connections[0]
    far = Connection(connection.parent, connection.child, connection.parent_region, rect(210, -5, 220, 5))
    return dataclasses.replace(character, connections=(far,))


def test_a_region_off_its_part_exits_2_naming_the_field_and_writes_nothing(tmp_path, capsys, monkeypatch):
    """A region that misses its part is a wrong input (exit 2), said before any search; the file still reads."""
    monkeypatch.chdir(tmp_path)
    region_off_the_arm().save("off.chacra.json")
    assert load("off.chacra.json").connections[0].child_region is not None  # a file may hold it: it reads
    code, out, err = cli(["design", "off.chacra.json", "-o", "off.mechanism.json"], capsys)
    assert code == 2
    assert err.splitlines() == ["error: off.chacra.json: connections[0].child_region: the region lies 30.0 mm "
                                "outside 'arm': draw it over the part (in its sketch frame), where the connector "
                                "may attach"]
    assert not (tmp_path / "off.mechanism.json").exists()


def test_a_character_drawn_in_metres_exits_2_saying_lengths_are_millimetres(tmp_path, capsys, monkeypatch):
    """Every length a thousand times too small: not a design failure to blame on a joint, but the units."""
    monkeypatch.chdir(tmp_path)
    character = slide_away()
    metres = dataclasses.replace(character, components=tuple(
        dataclasses.replace(c, outline=c.outline / 1000.0) for c in character.components))
    metres = dataclasses.replace(metres, connections=tuple(
        Connection(c.parent, c.child) for c in character.connections))
    metres.save("metres.chacra.json")
    code, out, err = cli(["design", "metres.chacra.json", "-o", "metres.mechanism.json"], capsys)
    assert code == 2 and out == ""
    largest = max(character.components, key=lambda c: np.ptp(c.outline, axis=0).max())
    size = np.ptp(largest.outline, axis=0).max() / 1000.0
    assert err.splitlines() == [f"error: metres.chacra.json: components: the largest part, '{largest.id}', is only "
                                f"{size:.2g} mm across: lengths are in millimetres (parts are usually 20 to 300 mm "
                                f"across); scale the drawing up (if it was drawn in metres, multiply every coordinate "
                                f"by 1000)"]
    assert not (tmp_path / "metres.mechanism.json").exists()


def test_a_small_part_in_a_character_of_ordinary_size_is_not_refused_for_its_units():
    from chacra.formats import check_size
    from chacra.limits import MIN_LARGEST_PART

    character = slide_away()
    check_size(character, "x.chacra.json")  # no error
    tiny = dataclasses.replace(character.components[1], outline=np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]]))
    check_size(dataclasses.replace(character, components=(character.components[0], tiny)), "x.chacra.json")
    assert MIN_LARGEST_PART == 5.0


def test_the_python_api_names_a_region_off_its_part():
    """chacra.design is given no file: the shared check of the joint names the region and what to do."""
    with pytest.raises(DesignError) as error:
        chacra.design(region_off_the_arm())
    assert str(error.value) == ("connection base -> arm: the child region lies 30.0 mm outside 'arm'; draw it over "
                                "the part (in its sketch frame), where the connector may attach")


def test_a_part_too_small_for_its_pins_is_noted_with_the_size_it_is_cut(tmp_path, capsys, monkeypatch):
    """A new user's robot with a 4 x 4 mm hand: it designs (its holes get bosses), and the report says the hand is
    cut far larger than drawn, and why."""
    import shutil
    from pathlib import Path

    monkeypatch.chdir(tmp_path)
    repro = Path(__file__).resolve().parent.parent / "data" / "repro"
    shutil.copyfile(repro / "tiny-hand.chacra.json", "robot.chacra.json")
    code, out, err = cli(["design", "robot.chacra.json", "-o", "robot.mechanism.json"], capsys)
    assert code == 0, err
    notes = [line for line in out.splitlines() if line.startswith("    note: ")]
    assert len(notes) == 1
    assert notes[0].startswith("    note: hand is drawn 4 x 4 mm, too small around its pins (a 3.2 mm hole needs "
                               "6.2 mm of plywood across): it is cut ")
    assert notes[0].endswith(" mm; draw it larger to choose its shape")
