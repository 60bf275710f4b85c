"""chacra design --max-torque comes through the one design path: hardware, pre-check and fabrication check apply."""

import importlib.util
from pathlib import Path

import chacra
from chacra.examples import example
from chacra.model import Character
from support.cli import cli

_spec = importlib.util.spec_from_file_location("design_cases", Path(__file__).with_name("test_design_cli.py"))
cases = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cases)


def test_the_pins_asked_for_size_the_arms_as_without_a_budget(tmp_path, capsys):
    cases.barely_turning().save(tmp_path / "three.chacra.json")
    output = tmp_path / "three.mechanism.json"
    # 3 mm pins: no arm reaches their holes' distance, with or without a budget (the same message)
    code, out, err = cli(["design", tmp_path / "three.chacra.json", "-o", output, "--max-torque", "1000"], capsys)
    assert code == 1 and out == ""
    assert err.splitlines() == [cases.SHORT_ARM]
    assert not output.exists()
    # 1 mm pins in 1.2 mm holes need only 3.2 mm: the budget's design is sized for them
    code, out, err = cli(["design", tmp_path / "three.chacra.json", "-o", output, "--max-torque", "1000",
                          "--pin", "1", "--clearance", "0.2", "--no-fabricate"], capsys)
    assert code == 0, err
    assert "(1 mm pins in 1.2 mm holes need 3.2 mm)" in out
    assert "problem:" not in out
    analysis = chacra.analyze(chacra.load(output), pin=1, hole=1.2)
    assert out.splitlines()[-2].startswith(f"motor: peak torque {analysis.peak_torque_nmm:.1f} N*mm (RMS "
                                           f"{analysis.rms_torque_nmm:.1f} N*mm)")


def test_a_joint_not_posed_is_refused_by_the_pre_check(tmp_path, capsys):
    three = cases.barely_turning()
    unposed = Character(three.name, three.root, three.components, three.connections, {},
                        {"a": three.pose_b["a"], "b": three.pose_b["a"]})
    unposed.save(tmp_path / "unposed.chacra.json")
    output = tmp_path / "unposed.mechanism.json"
    code, out, err = cli(["design", tmp_path / "unposed.chacra.json", "-o", output, "--max-torque", "100"], capsys)
    assert code == 1 and out == ""
    assert err.splitlines() == ["error: connection a -> b: not posed yet: b does not move relative to a between "
                                "pose a and pose b; give b a place in poses.b other than its place in poses.a: every joint "
                                "must move"]
    assert not output.exists()


def test_the_budget_design_is_cut_and_analysed_with_the_hardware_asked_for(tmp_path, capsys):
    example("excavator").save(tmp_path / "excavator.chacra.json")
    output = tmp_path / "excavator.mechanism.json"
    code, out, err = cli(["design", tmp_path / "excavator.chacra.json", "-o", output, "--max-torque", "5000",
                          "--pin", "2", "--hole", "2.2", "--thickness", "3"], capsys)
    assert code == 0, err
    assert "2 mm pins in 2.2 mm holes need 4.2 mm" in out
    assert "  fabrication: " in out  # the fabrication check ran on the parts as cut
    mechanism = chacra.load(output)
    assert all(body.layer is not None for body in mechanism.bodies)
    analysis = chacra.analyze(mechanism, pin=2, hole=2.2, thickness=3)
    assert out.splitlines()[-2].startswith(f"motor: peak torque {analysis.peak_torque_nmm:.1f} N*mm (RMS "
                                           f"{analysis.rms_torque_nmm:.1f} N*mm)")
    assert out.splitlines()[-1] == f"wrote {output}"


def test_the_motor_line_without_a_budget_weighs_the_plate_asked_for(tmp_path, capsys):
    example("excavator").save(tmp_path / "excavator.chacra.json")
    output = tmp_path / "excavator.mechanism.json"
    code, out, err = cli(["design", tmp_path / "excavator.chacra.json", "-o", output, "--thickness", "6"], capsys)
    assert code == 0, err
    analysis = chacra.analyze(chacra.load(output), thickness=6)
    assert out.splitlines()[-2].startswith(f"motor: peak torque {analysis.peak_torque_nmm:.1f} N*mm (RMS "
                                           f"{analysis.rms_torque_nmm:.1f} N*mm)")


def test_every_candidate_is_designed_cut_and_checked_with_the_hardware():
    from chacra.app.steering import design_steered
    from chacra.hardware import Hardware

    hardware = Hardware(thickness=3)
    steered = design_steered(example("fish-tail"), max_torque=1000, hardware=hardware)
    assert len(steered.candidates) >= 2
    for candidate in steered.candidates:
        assert candidate.check is not None and candidate.buildable  # the fabrication check ran on each
        assert all(body.layer is not None for body in candidate.mechanism.bodies)
        assert candidate.analysis.settings.thickness == 3
    assert steered.check is not None and not steered.check.problems
    assert steered.mechanism in [c.mechanism for c in steered.candidates]
    bare = design_steered(example("fish-tail"), max_torque=1000, fabricate=False)
    assert all(c.check is None and c.buildable for c in bare.candidates)
    assert all(body.layer is None for body in bare.mechanism.bodies)
