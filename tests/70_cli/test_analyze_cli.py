"""chacra analyze: the JSON contract, the report, and every error in full with its exit code."""

import json

import numpy as np
import pytest

import chacra
from chacra.examples import example, four_bar
from chacra.examples.linkages import braced_four_bar
from support.cli import cli


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("analyze")
    paths = {"bird": folder / "bird.mechanism.json", "four-bar": folder / "four-bar.mechanism.json",
             "locks": folder / "locks.mechanism.json", "braced": folder / "braced.mechanism.json"}
    chacra.design(example("nodding-bird"), allow_unbuildable=True).save(paths["bird"])
    four_bar(20, 50, 40, 50).save(paths["four-bar"])
    four_bar(40, 30, 45, 50, input_deg=60).save(paths["locks"])
    braced_four_bar().save(paths["braced"])
    return paths


def test_the_json_object(files, capsys):
    code, out, err = cli(["analyze", files["bird"], "--json"], capsys)
    assert code == 0, err
    data = json.loads(out)
    mechanism = chacra.load(files["bird"])
    motion = chacra.simulate(mechanism)
    assert data["motor_deg"] == pytest.approx(list(motion.motor_deg))
    for key in ("gravity_torque_nmm", "torque_nmm"):
        assert len(data[key]) == len(data["motor_deg"]) and all(isinstance(v, float) for v in data[key])
    assert data["peak_torque_nmm"] == pytest.approx(max(data["torque_nmm"]), abs=1e-6)
    assert data["rms_torque_nmm"] == pytest.approx(float(np.sqrt(np.mean(np.square(data["torque_nmm"])))), abs=1e-6)
    assert set(data["parts"]) == {b.id for b in mechanism.bodies}
    for part in data["parts"].values():
        assert {"mass_g", "play_mm"} <= set(part)
    assert data["bars"]
    for bar in data["bars"].values():
        assert {"max_tension_n", "max_compression_n", "buckling_safety"} <= set(bar)
    same = chacra.analyze(mechanism).to_dict()
    assert data["torque_nmm"] == same["torque_nmm"]


def test_the_options_reach_the_analysis(files, capsys):
    code, out, _ = cli(["analyze", files["four-bar"], "--json", "--steps", "36", "--thickness", "6", "--density",
                        "0.5", "--friction", "0", "--pin", "2", "--hole", "2.4", "--modulus", "4000"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["motor_deg"] == [10.0 * k for k in range(36)]
    assert data["torque_nmm"] == data["gravity_torque_nmm"]
    assert data["settings"] == {"thickness_mm": 6.0, "density_g_cm3": 0.5, "friction": 0.0, "pin_mm": 2.0,
                                "hole_mm": 2.4, "modulus_mpa": 4000.0, "steps": 36}
    assert data["clearance_mm"] == pytest.approx(0.2)
    reference = chacra.analyze(chacra.load(files["four-bar"]), steps=36, thickness=6, density=0.5, friction=0,
                               pin=2, hole=2.4, modulus=4000)
    assert data["bars"]["coupler"]["buckling_safety"] == pytest.approx(reference.bars["coupler"].buckling_safety)


def test_the_hole_follows_the_pin_as_in_design_and_export(files, capsys):
    # a user who designed with --pin 4 analyses with --pin 4 alone: its holes are 4.2 mm, not the default 3.2
    code, out, _ = cli(["analyze", files["four-bar"], "--json", "--steps", "12", "--pin", "4"], capsys)
    assert code == 0
    data = json.loads(out)
    assert data["settings"]["pin_mm"] == 4.0 and data["settings"]["hole_mm"] == pytest.approx(4.2)
    assert data["clearance_mm"] == pytest.approx(0.1)
    code, out, _ = cli(["analyze", files["four-bar"], "--json", "--steps", "12"], capsys)
    assert json.loads(out)["settings"]["hole_mm"] == pytest.approx(3.2)


def test_the_report(files, capsys):
    code, out, err = cli(["analyze", files["bird"]], capsys)
    assert code == 0 and err == ""
    analysis = chacra.analyze(chacra.load(files["bird"]))
    lines = out.splitlines()
    assert lines[0] == f"bird.mechanism.json: {analysis.mass_g:.1f} g of plywood (4 mm, 0.68 g/cm^3)"
    assert lines[1].startswith(f"  motor torque: peak {analysis.peak_torque_nmm:.1f} N*mm at motor angle ")
    assert any(line.startswith("  play: ") for line in lines)
    assert lines[-2].startswith("  Motor torque: at least ")
    assert lines[-1].startswith("  Speed: ")


@pytest.mark.parametrize("arguments, message", [
    (["--hole", "2.9"], "error: --hole: must be larger than the pin (3 mm) to turn on it, got 2.9"),
    (["--pin", "3.2", "--hole", "3.2"], "error: --hole: must be larger than the pin (3.2 mm) to turn on it, got 3.2"),
    (["--thickness", "0"], "error: --thickness: must be from 1 mm to 20 mm, got 0"),
    (["--pin", "0.5"], "error: --pin: must be from 1 mm to 10 mm, got 0.5"),
    (["--density", "-1"], "error: --density: must be more than 0, got -1"),
    (["--modulus", "nan"], "error: --modulus: must be more than 0, got nan"),
    (["--friction", "-0.1"], "error: --friction: must be at least 0, got -0.1"),
    (["--steps", "0"], "error: --steps: must be a whole number of at least 1, got 0"),
    (["--thickness", "x"], "error: argument --thickness: expected a number, got 'x'"),
    (["--steps", "1.5"], "error: argument --steps: expected a whole number, got '1.5'"),
])
def test_invalid_options_exit_2(files, capsys, arguments, message):
    code, out, err = cli(["analyze", files["four-bar"], *arguments], capsys)
    assert code == 2 and out == ""
    assert err.splitlines()[-1] == message


def test_a_missing_file_exits_2(tmp_path, capsys):
    code, _, err = cli(["analyze", tmp_path / "none.mechanism.json"], capsys)
    assert code == 2
    assert err.splitlines() == [f"error: {tmp_path / 'none.mechanism.json'}: no such file"]


def test_a_mechanism_that_locks_exits_1(files, capsys):
    code, out, err = cli(["analyze", files["locks"]], capsys)
    assert code == 1 and out == ""
    assert err.splitlines() == ["error: locks.mechanism.json: the mechanism locks at motor angle 52.41 degrees (rocker, "
                                "coupler cannot follow); chacra verify locks.mechanism.json lists what is wrong with it"]


def test_a_mechanism_that_cannot_move_exits_1(files, capsys):
    code, _, err = cli(["analyze", files["braced"], "--json"], capsys)
    assert code == 1
    assert err.splitlines() == [("error: braced.mechanism.json: the mechanism has 0 degrees of freedom, not 1: its "
                                 "constraints leave the motor no room to turn; chacra verify braced.mechanism.json "
                                 "lists what is wrong with it")]


def test_friction_that_locks_exits_1(files, capsys):
    code, out, err = cli(["analyze", files["bird"], "--friction", "3"], capsys)
    assert code == 1 and out == ""
    largest = chacra.analyze(chacra.load(files["bird"]), friction=0).joint_force_n.max()
    assert err.splitlines() == [(
        "error: friction at the pins locks the mechanism near motor angle 0.0 degrees: with friction 3 on 3 mm pins "
        f"no motor torque turns it (the weight alone puts up to {largest:.2g} N on a pin); its driving arms are too "
        "short for their loads: raise --alpha, or use smoother pins")]
