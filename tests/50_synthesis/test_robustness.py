"""Robust, not only valid: how far the pins' play lets a design wander, and what the design does about it."""

import math
import sys

import pytest

import chacra
from chacra.analysis import verify
from chacra.analysis.dynamics import DynamicsReport
from chacra.errors import DesignError
from chacra.examples import example, example_names
from chacra.synthesis import design_with_report
from chacra.synthesis.report import _stiffer_alphas, design_options
from chacra.synthesis.robustness import WANDER_LIMIT, wander_ratio, worst_wander
from chacra.wording import phrase


def _conftest():
    import importlib.util
    from pathlib import Path

    spec = importlib.util.spec_from_file_location("synthesis_tests_conftest_robust", Path(__file__).with_name(
        "conftest.py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


random_chain = _conftest().random_chain


def test_the_wander_is_linear_in_the_clearance_and_names_a_part_of_the_character():
    character = example("fish-tail")
    mechanism = chacra.design(character, fabricate=False)
    once, part = worst_wander(mechanism, 0.1)
    twice, same = worst_wander(mechanism, 0.2)
    assert once > 0 and twice == pytest.approx(2 * once, rel=1e-9)  # the play is linearized
    assert part == same and part in {c.id for c in character.components}
    assert part != character.root  # the root is held: it does not wander


@pytest.mark.parametrize("name", example_names())
def test_no_built_in_example_is_floppy(name):
    """The examples keep their first design: none wanders past the limit (so none pays for a second design)."""
    character = example(name)
    mechanism = chacra.design(character, fabricate=False)
    report = verify(mechanism, character)
    ratio, _ = wander_ratio(mechanism, report.tolerance_mm)
    assert ratio <= WANDER_LIMIT


def test_the_stiffer_safety_angles_tried_lie_in_the_range():
    assert _stiffer_alphas(design_options()) == [42.5, 50.0, 27.5]
    assert _stiffer_alphas(design_options(alpha=50.0)) == [35.0]
    assert _stiffer_alphas(design_options(alpha=30.0, alpha_min=30.0, alpha_max=40.0)) == [35.0, 40.0]


def _floppy(monkeypatch, drives: bool, ratio: float = WANDER_LIMIT + 5.0):
    """Every design counts as floppy (``ratio``); MuJoCo says ``drives`` of each."""
    report = sys.modules["chacra.synthesis.report"]
    monkeypatch.setattr(report, "wander_ratio", lambda mechanism, tolerance, motor_b=None: (ratio, "part2"))
    runs = []

    def driven(character, mechanism):
        runs.append(mechanism)
        return DynamicsReport(drives, 0.5, 0.0, 0.0, 1.0, () if drives else ("missed",))

    monkeypatch.setattr(report, "_driven", driven)
    return runs


def test_a_floppy_design_is_driven_in_mujoco_with_its_alternatives_and_one_that_drives_is_kept(monkeypatch):
    runs = _floppy(monkeypatch, drives=True)
    character = random_chain(5001, count=3)
    mechanism, report = design_with_report(character)
    assert report.verification.ok
    assert len(runs) == 1 + len(_stiffer_alphas(design_options()))  # the first design and every alternative


def test_when_no_design_drives_it_is_refused_naming_the_connection_of_the_floppiest_part(monkeypatch):
    _floppy(monkeypatch, drives=False)
    character = random_chain(5001, count=3)
    with pytest.raises(DesignError) as raised:
        design_with_report(character)
    error = raised.value
    assert (error.parent, error.child) == ("part1", "part2")
    tolerance = verify(chacra.design(character, fabricate=False, allow_unbuildable=True), character).tolerance_mm
    assert str(error) == (
        f"connection part1 -> part2: every mechanism found is too floppy to drive: 0.1 mm of play in the pins lets "
        f"part2 wander {(WANDER_LIMIT + 5.0) * tolerance:.0f} mm, and driven it leaves its motion by more than the "
        f"{tolerance:.1f} mm tolerance; turn the parts more between the poses, use fewer parts in the chain, or "
        f"raise --alpha")
    assert phrase(error.hint, "page").endswith("or raise the safety angle in Build options")
    # --allow-unbuildable writes it anyway
    mechanism, report = design_with_report(character, design_options(allow_unbuildable=True))
    assert report.verification.ok and math.isfinite(report.shortest_arm_mm)


def test_a_hopeless_design_is_refused_without_driving_it(monkeypatch):
    from chacra.synthesis.report import HOPELESS_WANDER

    runs = _floppy(monkeypatch, drives=True, ratio=HOPELESS_WANDER + 1.0)
    character = random_chain(5001, count=3)
    with pytest.raises(DesignError) as raised:
        design_with_report(character)
    assert runs == []  # a long chain's MuJoCo run would take minutes
    tolerance = verify(chacra.design(character, fabricate=False, allow_unbuildable=True), character).tolerance_mm
    assert str(raised.value) == (
        f"connection part1 -> part2: every mechanism found is too floppy to drive: 0.1 mm of play in the pins lets "
        f"part2 wander {(HOPELESS_WANDER + 1.0) * tolerance:.0f} mm, {HOPELESS_WANDER + 1.0:.0f} times the "
        f"{tolerance:.1f} mm tolerance; turn the parts more between the poses, use fewer parts in the chain, or "
        f"raise --alpha")


def test_the_bodies_driven_are_bounded(monkeypatch):
    from chacra.synthesis import report

    monkeypatch.setattr(report, "DRIVEN_BODIES", 1)
    runs = _floppy(monkeypatch, drives=True)
    with pytest.raises(DesignError):
        design_with_report(random_chain(5001, count=3))
    assert runs == []
