"""Tests of chacra.analysis.verify: the spec's validity rules and the report."""

import copy
import json

import pytest

from chacra.analysis import VerifyReport, verify
from chacra.analysis.verify import pose_b_tolerance
from chacra.examples.linkages import braced_four_bar, four_bar, gear_pair, jansen_leg
from chacra.formats import parse_character, parse_mechanism
from chacra.model import MechanismBuilder
from chacra.tolerances import SINGULAR_VALUE


@pytest.fixture(scope="module")
def mechanism_document(shared_examples):
    return json.loads((shared_examples / "two-links.mechanism.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def character_document(shared_examples):
    return json.loads((shared_examples / "two-links.chacra.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def shared_mechanism(mechanism_document):
    return parse_mechanism(json.dumps(mechanism_document), "two-links.mechanism.json")


@pytest.fixture(scope="module")
def shared_character(character_document):
    return parse_character(json.dumps(character_document), "two-links.chacra.json")


def edited(document, edit):
    copied = copy.deepcopy(document)
    edit(copied)
    return copied


def body(document, body_id):
    return next(b for b in document["bodies"] if b["id"] == body_id)


# ------------------------------------------------------------ the shared example is valid


@pytest.mark.parametrize("with_character", [False, True])
def test_shared_example_is_valid(shared_mechanism, shared_character, with_character):
    report = verify(shared_mechanism, shared_character if with_character else None)
    assert isinstance(report, VerifyReport)
    assert report.ok, report.problems
    assert report.problems == ()
    assert report.degrees_of_freedom == 1
    assert report.pose_b_motor_deg == pytest.approx(195.14, abs=0.05)
    assert report.pose_b_error_mm < 0.01
    assert report.pose_b_reached
    assert report.return_error_mm < 1e-6
    assert report.findings == ()
    assert report.tolerance_mm == pytest.approx(1.0)  # 0.5 % of the 200 mm extent
    assert report.smallest_singular_value > SINGULAR_VALUE
    assert 0.0 <= report.smallest_singular_value_motor_deg <= 360.0
    assert len(report.margins) == 3 and report.smallest_transmission is not None
    assert report.solver == "closed-form"


def test_pose_b_found_with_fewer_steps(shared_mechanism):
    report = verify(shared_mechanism, steps=90)
    assert report.ok
    assert report.pose_b_motor_deg == pytest.approx(195.14, abs=0.05)
    assert report.pose_b_error_mm < 0.01


def test_describe_has_the_figures(shared_mechanism, shared_character):
    report = verify(shared_mechanism, shared_character)
    text = report.describe("two-links.mechanism.json")
    lines = text.splitlines()
    assert lines[0] == "two-links.mechanism.json: valid"
    assert "  degrees of freedom: 1" in lines
    assert f"closest at motor angle {report.pose_b_motor_deg:.2f} degrees" in text
    assert "195.1" in text
    assert "pose B: reached" in text
    assert "(tolerance 1.00 mm)" in text
    assert "back in pose A after a full turn: yes" in text
    assert "  lock: none" in lines and "  singular configurations: none" in lines and "  branch jumps: none" in lines
    assert f"smallest singular value of the constraint Jacobian: {report.smallest_singular_value:.3g}" in text
    weakest = report.smallest_transmission
    assert f"smallest transmission angle: {weakest.smallest_angle_deg:.1f} degrees" in text
    assert "problem" not in text
    assert len(lines) <= 12  # a short report


def test_tolerance():
    assert pose_b_tolerance(10.0) == 0.5
    assert pose_b_tolerance(100.0) == 0.5
    assert pose_b_tolerance(400.0) == pytest.approx(2.0)


# ------------------------------------------------------------ invalid mechanisms


def test_wrong_pose_b_is_not_reached(mechanism_document):
    document = edited(mechanism_document, lambda d: body(d, "C2")["pose_b"].update(rotation_deg=-10.0))
    report = verify(parse_mechanism(json.dumps(document)))
    assert not report.ok
    assert not report.pose_b_reached
    assert report.pose_b_error_mm > report.tolerance_mm
    problems = [p for p in report.problems if p.startswith("pose B is not reached")]
    assert len(problems) == 1
    # the problem names the part that misses its pose, by how much, and where the motor comes closest
    assert problems[0] == (f"pose B is not reached: at best (motor angle {report.pose_b_motor_deg:.1f} degrees) "
                           f"C2 stays {report.pose_b_error_mm:.2f} mm from its pose B, C1 6.48 mm (tolerance 1.00 mm)")
    text = report.describe()
    assert text.count("not reached") == 1  # said once, by the problem; the figures follow without the verdict
    assert f"  pose B: closest at motor angle {report.pose_b_motor_deg:.2f} degrees" in text
    assert text.splitlines()[0].endswith("not valid")


def test_parts_off_pose_b_are_named_worst_first(character_document, shared_mechanism):
    """Every part beyond the tolerance is named, the furthest first, with its distance; past three, a count."""
    character = edited(character_document, lambda d: d["poses"]["b"]["C1"].update(rotation_deg=40.0))
    report = verify(shared_mechanism, parse_character(json.dumps(character)))
    [problem] = [p for p in report.problems if p.startswith("pose B is not reached")]
    named = problem.split("degrees) ", 1)[1].split(" (tolerance")[0]
    parts = named.replace(" stays", "").replace(" from its pose B", "").split(", ")
    distances = [float(part.split()[1]) for part in parts]
    assert distances == sorted(distances, reverse=True)
    assert distances[0] == pytest.approx(report.pose_b_error_mm, abs=0.005)
    assert all(d > report.tolerance_mm for d in distances)


def test_character_pose_b_is_the_target(mechanism_document, character_document, shared_mechanism):
    """With a character, pose B is the character's pose b, not the mechanism's stored pose_b."""
    character = edited(character_document, lambda d: d["poses"]["b"]["C1"].update(rotation_deg=40.0))
    report = verify(shared_mechanism, parse_character(json.dumps(character)))
    assert not report.ok
    assert any(p.startswith("pose B is not reached") for p in report.problems)
    assert verify(shared_mechanism).ok


def test_character_outline_must_be_kept(character_document, shared_mechanism):
    character = edited(character_document, lambda d: d["components"][2].update(
        outline=[[0, -9], [60, -9], [60, 9], [0, 9]]))
    report = verify(shared_mechanism, parse_character(json.dumps(character)))
    assert not report.ok
    assert "component 'C2' does not keep the character's outline" in report.problems


def test_character_root_must_be_the_ground(character_document, mechanism_document):
    mechanism = edited(mechanism_document, lambda d: d["bodies"][2].update(role="bar"))
    report = verify(parse_mechanism(json.dumps(mechanism)), parse_character(json.dumps(character_document)))
    assert "body 'C2' should have role 'component', not 'bar'" in report.problems


def test_locking_mechanism_fails_with_the_lock():
    report = verify(four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0))
    assert not report.ok
    assert [f.kind for f in report.findings] == ["lock"]
    assert report.findings[0].motor_deg == pytest.approx(52.411, abs=1e-3)
    assert "the mechanism locks at motor angle 52.41 degrees (rocker, coupler)" in report.problems
    assert report.return_error_mm is None
    assert "  lock: 52.41 degrees (rocker, coupler)" in report.describe().splitlines()


def test_joints_not_meeting_in_pose_a_are_reported(mechanism_document):
    document = edited(mechanism_document, lambda d: d["joints"][9]["point_b"].__setitem__(0, 16.0))
    report = verify(parse_mechanism(json.dumps(document)))
    assert not report.ok
    assert "joints do not meet in pose A: j9 (1 mm apart)" in report.problems
    assert "problem: joints do not meet in pose A: j9 (1 mm apart)" in report.describe()


def test_several_open_joints_are_listed(mechanism_document):
    def edit(d):
        d["joints"][9]["point_b"][0] += 2.0
        d["joints"][3]["point_b"][1] += 0.5

    report = verify(parse_mechanism(json.dumps(edited(mechanism_document, edit))))
    problem = next(p for p in report.problems if p.startswith("joints do not meet"))
    assert "j3 (0.5 mm apart)" in problem and "j9 (2 mm apart)" in problem


def test_two_degrees_of_freedom_is_a_problem():
    mechanism = four_bar(20.0, 50.0, 40.0, 50.0)
    builder = MechanismBuilder("dangling", ground="frame")
    for b in mechanism.bodies:
        builder.add_body(b.id, b.role, b.pose_a, b.pose_b, b.outline)
    builder.joints = list(mechanism.joints)
    builder.add_bar("dangler", "bar", [20.0, 0.0], [30.0, 0.0])
    builder.pin("crank", "dangler", [20.0, 0.0])
    builder.motor(mechanism.motor)
    report = verify(builder.build())
    assert not report.ok and report.degrees_of_freedom == 2
    assert report.problems == ("the mechanism has 2 degrees of freedom, not 1",)
    assert report.pose_b_error_mm is None and report.smallest_singular_value is None
    assert "degrees of freedom: 2" in report.describe()


def test_singular_configuration_is_a_problem():
    report = verify(four_bar(20.0, 40.0, 30.0, 50.0, input_deg=10.0))
    assert not report.ok
    assert [f.kind for f in report.findings] == ["singular"]
    assert any(p.startswith("the mechanism passes a singular configuration at motor angle 170.00 degrees")
               for p in report.problems)
    assert "singular configurations: 170.00 degrees" in report.describe()
    assert report.smallest_singular_value < 1e-5


@pytest.mark.parametrize("make", [jansen_leg, lambda: gear_pair(-0.5), lambda: four_bar(20.0, 50.0, 40.0, 50.0)])
def test_examples_are_valid(make):
    report = verify(make())
    assert report.ok, report.problems


# ------------------------------------------------------------ bugs found


def test_change_point_on_a_step_is_reported_not_raised():
    report = verify(four_bar(20.0, 40.0, 30.0, 50.0, input_deg=0.0))
    assert not report.ok


def test_change_point_between_steps_is_not_valid():
    report = verify(four_bar(20.0, 40.0, 30.0, 50.0, input_deg=0.5))
    assert not report.ok


def test_lock_between_steps_is_not_valid():
    report = verify(four_bar(20.0, 40.0, 29.9999, 50.0, input_deg=0.5))
    assert not report.ok


def test_change_point_between_steps_is_reported_with_its_angle():
    report = verify(four_bar(20.0, 40.0, 30.0, 50.0, input_deg=0.5))
    (finding,) = report.findings
    assert finding.kind == "singular" and finding.motor_deg == pytest.approx(179.5, abs=1e-3)
    assert "the mechanism passes a singular configuration at motor angle 179.50 degrees (rocker, coupler)" in (
        report.problems)
    # measured where it is singular, between two steps, not only at the steps
    assert report.smallest_singular_value < SINGULAR_VALUE
    assert report.smallest_singular_value_motor_deg == pytest.approx(179.5, abs=1e-3)
    assert report.smallest_transmission.smallest_angle_deg < 0.06


def test_lock_between_steps_is_reported_with_its_angle():
    report = verify(four_bar(20.0, 40.0, 29.9999, 50.0, input_deg=0.5))
    assert [f.kind for f in report.findings] == ["lock"]
    assert "the mechanism locks at motor angle 179.29 degrees (rocker, coupler)" in report.problems
    assert report.return_error_mm is None


def test_over_constrained_is_a_problem():
    report = verify(braced_four_bar())
    assert not report.ok and report.degrees_of_freedom == 0
    assert report.problems == ("the mechanism has 0 degrees of freedom, not 1",)


@pytest.mark.parametrize("steps", [36, 90, 360, 720])
def test_shared_example_pose_b_for_any_step_count(shared_mechanism, steps):
    report = verify(shared_mechanism, steps=steps)
    assert report.ok, report.problems
    assert report.pose_b_motor_deg == pytest.approx(195.14, abs=0.05)


def test_a_check_against_the_same_character_is_remembered(mechanism_document, shared_character):
    """Verified again (a copy, laid out on other layers), the same mechanism gets the report at once; a moved
    joint, another character object or no character are checked anew."""
    import dataclasses
    import sys

    sys.modules["chacra.analysis.verify"].forget_reports()
    first = parse_mechanism(json.dumps(mechanism_document), "m.json")
    report = verify(first, shared_character)
    layered = dataclasses.replace(first, bodies=tuple(dataclasses.replace(b, layer=k) for k, b in
                                                      enumerate(first.bodies)))
    assert verify(layered, shared_character) is report
    assert verify(first, shared_character, steps=180) is not report
    def move(document):
        document["joints"][-1]["point_a"][0] += 1.0

    moved = parse_mechanism(json.dumps(edited(mechanism_document, move)), "moved.json")
    assert verify(moved, shared_character) is not report
    other = copy.copy(shared_character)
    again = verify(first, other)
    assert again is not report and repr(again) == repr(report)
    assert verify(first) is not verify(first)


@pytest.mark.parametrize("name", ["dragon-neck", "ballerina"])
def test_the_bracketed_singular_value_is_that_of_every_svd(name, monkeypatch):
    """The block triangular brackets pick the states that get their SVD: the same value at the same angle as
    an SVD of every state."""
    import sys

    import chacra
    from chacra.examples import example

    module = sys.modules["chacra.analysis.verify"]
    character = example(name)
    mechanism = chacra.design(character, fabricate=False)
    columns = 3 * (len(mechanism.bodies) - 1)
    assert module._BRACKETED_FROM <= columns <= module._BRACKETED_UP_TO  # the brackets are used
    module.forget_reports()
    bracketed = verify(mechanism, character)
    monkeypatch.setattr(module, "_bracketed", lambda system, states: None)
    module.forget_reports()
    every = verify(mechanism, character)
    assert (bracketed.smallest_singular_value, bracketed.smallest_singular_value_motor_deg) == (
        every.smallest_singular_value, every.smallest_singular_value_motor_deg)


def test_a_verification_knows_validity_first_and_gives_the_report_when_asked(mechanism_document, character_document,
                                                                            shared_mechanism, shared_character):
    """A valid mechanism is known valid before its refined pose B and singular values are worked out; an invalid
    one gets its report at once; either way the report is verify's."""
    import sys

    from chacra.analysis.verify import verification

    module = sys.modules["chacra.analysis.verify"]
    module.forget_reports()
    valid = verification(shared_mechanism, shared_character)
    assert valid.ok and valid._report is None  # not worked out yet
    assert valid.tolerance_mm == pytest.approx(verify(shared_mechanism, copy.copy(shared_character)).tolerance_mm)
    assert repr(valid.report()) == repr(verify(shared_mechanism, copy.copy(shared_character)))
    assert verify(shared_mechanism, shared_character) is valid.report()  # remembered once worked out
    turned = parse_character(json.dumps(edited(character_document,
                                               lambda d: d["poses"]["b"]["C1"].update(rotation_deg=40.0))))
    invalid = verification(shared_mechanism, turned)
    assert not invalid.ok and invalid._report is not None
    assert repr(invalid.report()) == repr(verify(shared_mechanism, copy.copy(turned)))
