"""chacra design --max-torque: steered by the motor's torque, refused naming the costliest connection."""

import numpy as np
import pytest

import chacra
from chacra.app.steering import connection_costs, design_steered
from chacra.examples import example
from chacra.wording import phrase
from support.cli import cli


@pytest.fixture(scope="module")
def fish(tmp_path_factory):
    path = tmp_path_factory.mktemp("torque") / "fish.chacra.json"
    example("fish-tail").save(path)
    return path


def test_a_budget_keeps_the_lightest_running_candidate(fish, tmp_path, capsys):
    output = tmp_path / "fish.mechanism.json"
    code, out, err = cli(["design", fish, "-o", output, "--max-torque", "100"], capsys)
    assert code == 0, err
    steered = design_steered(example("fish-tail"), max_torque=100)
    candidates = steered.candidates
    assert len(candidates) >= 2 and len({c.alpha for c in candidates}) == len(candidates)
    best_peak = min(c.peak_torque_nmm for c in candidates)
    best_play = min(c.worst_play_mm for c in candidates)
    scores = [c.peak_torque_nmm / best_peak + c.worst_play_mm / best_play for c in candidates]
    chosen = candidates[int(np.argmin(scores))]
    analysis = chacra.analyze(chacra.load(output))
    assert analysis.peak_torque_nmm <= 100
    # the file written is the chosen candidate, fabricated
    assert analysis.peak_torque_nmm == pytest.approx(chosen.peak_torque_nmm, rel=0.05)
    worst = analysis.worst_play
    # the fish's fin may sit 7 degrees off pose B: the play is judged on the line after the motor's
    motor = [line for line in out.splitlines() if line.startswith("motor: ")]
    assert motor == [(f"motor: peak torque {analysis.peak_torque_nmm:.1f} N*mm (RMS "
                      f"{analysis.rms_torque_nmm:.1f} N*mm), worst play {worst.play_mm:.2f} mm "
                      f"({worst.body}) (best of {len(candidates)} candidates)")]
    assert out.splitlines()[out.splitlines().index(motor[0]) + 1] == f"  warning: {phrase(analysis.play_warning())}"
    assert out.splitlines()[-1] == f"wrote {output}"
    # the default design (alpha 35) needs more here: the steering chose longer moment arms
    plain = chacra.analyze(chacra.design(example("fish-tail")))
    assert analysis.peak_torque_nmm < plain.peak_torque_nmm


def test_a_budget_that_cannot_be_met_names_the_costliest_connection(fish, tmp_path, capsys):
    output = tmp_path / "fish.mechanism.json"
    code, out, err = cli(["design", fish, "-o", output, "--max-torque", "1"], capsys)
    assert code == 1 and out == ""
    assert not output.exists()
    character = example("fish-tail")
    tried = design_steered(character, max_torque=1000).candidates
    best = min(tried, key=lambda c: c.peak_torque_nmm)
    step = int(np.argmax(best.analysis.torque_nmm))
    costs = connection_costs(character, best.analysis, step)
    (parent, child), cost = max(costs.items(), key=lambda item: item[1])
    assert err.splitlines() == [(
        f"error: connection {parent} -> {child}: the motor needs {best.peak_torque_nmm:.1f} N*mm at its peak "
        f"(motor angle {best.analysis.motor_deg[step]:.0f} degrees) even in the best of {len(tried)} candidates, "
        f"more than the 1 N*mm allowed; this connection costs most there ({cost:.1f} N*mm); lighten or shorten "
        f"{child}, pose it to hang nearer below its joint, or raise --max-torque (now 1)")]


def test_the_connections_share_the_whole_torque():
    character = example("fish-tail")
    mechanism = chacra.design(character)
    analysis = chacra.analyze(mechanism)
    for step in (0, 90, int(np.argmax(analysis.torque_nmm))):
        costs = connection_costs(character, analysis, step)
        assert sum(costs.values()) == pytest.approx(analysis.torque_nmm[step], abs=1e-9)


@pytest.mark.parametrize("value", ["0", "-5", "inf"])
def test_an_invalid_budget_exits_2(fish, tmp_path, capsys, value):
    code, out, err = cli(["design", fish, "-o", tmp_path / "x.mechanism.json", "--max-torque", value], capsys)
    assert code == 2 and out == ""
    assert err.splitlines() == [f"error: --max-torque: must be more than 0 N*mm, got {float(value):g}"]


def test_the_design_report_gives_the_motor_line(fish, tmp_path, capsys):
    output = tmp_path / "plain.mechanism.json"
    code, out, _ = cli(["design", fish, "-o", output], capsys)
    assert code == 0
    analysis = chacra.analyze(chacra.load(output))
    worst = analysis.worst_play
    assert out.splitlines()[-3] == (f"motor: peak torque {analysis.peak_torque_nmm:.1f} N*mm (RMS "
                                    f"{analysis.rms_torque_nmm:.1f} N*mm), worst play {worst.play_mm:.2f} mm "
                                    f"({worst.body})")
    assert out.splitlines()[-2] == f"  warning: {phrase(analysis.play_warning())}"


def test_a_character_that_cannot_be_built_fails_as_without_a_budget(tmp_path, capsys):
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("design_cases", Path(__file__).with_name("test_design_cli.py"))
    cases = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cases)
    SLIDE_AWAY, slide_away = cases.SLIDE_AWAY, cases.slide_away
    slide_away().save(tmp_path / "slide.chacra.json")
    code, out, err = cli(["design", tmp_path / "slide.chacra.json", "-o", tmp_path / "slide.mechanism.json",
                          "--max-torque", "50"], capsys)
    assert code == 1 and out == ""
    assert err.splitlines() == [SLIDE_AWAY]
    assert not (tmp_path / "slide.mechanism.json").exists()


def test_the_motor_line_says_why_there_is_no_torque():
    from chacra.app.steering import SteeredDesign

    line = SteeredDesign(None, None, None, (), "friction at the pins locks the mechanism").describe_motor()
    assert line == "motor: friction at the pins locks the mechanism"
