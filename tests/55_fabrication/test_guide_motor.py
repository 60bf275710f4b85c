"""The assembly guide says what motor to buy: the analysis's peak torque with its margin, and the speeds."""

import io

import pypdf

import chacra
from chacra.analysis.motor import motor_requirement
from chacra.app.export import export_mechanism, motor_text
from chacra.examples import example
from chacra.fabrication import FabricationSettings


def test_the_guide_names_the_motor_the_analysis_asks_for(tmp_path):
    mechanism = chacra.design(example("excavator"))
    settings = FabricationSettings()
    expected = motor_requirement(chacra.analyze(mechanism, thickness=settings.thickness, pin=settings.pin,
                                                hole=settings.hole))
    assert motor_text(mechanism, settings) == expected
    assert expected.startswith("Motor torque: at least ")
    report = export_mechanism(mechanism, tmp_path)
    guide = next(path for path in report.files if path.suffix == ".pdf")
    text = " ".join(" ".join(page.extract_text().split()) for page in pypdf.PdfReader(io.BytesIO(guide.read_bytes())).pages)
    first_line = " ".join(expected.splitlines()[0].split())
    assert first_line[:60] in text


def test_a_mechanism_that_cannot_be_analysed_says_so_in_the_guide(monkeypatch):
    import chacra.app.analysis
    from chacra.errors import LockError

    def locked(mechanism, **options):
        raise LockError(42.0, ("bucket",))

    monkeypatch.setattr(chacra.app.analysis, "analyze", locked)
    text = motor_text(chacra.design(example("excavator")), FabricationSettings())
    assert text == ("Motor torque: not predicted: the mechanism locks at motor angle 42.00 degrees "
                    "(bucket cannot follow).")


def test_a_shaft_longer_than_an_n20s_is_said_with_what_to_buy():
    """The Excavator's shaft must stand out more than a standard N20's 10 mm: the guide says how to get there;
    with the motor's own lines the speed is given once (theirs)."""
    import math

    from chacra.fabrication.pdf import guide_lines
    from chacra.fabrication.plan import plan_fabrication
    from chacra.fabrication.sheets import sheet_drawings
    from chacra.hardware import MOTOR_SHAFT_LENGTH

    mechanism = chacra.design(example("excavator"))
    plan = plan_fabrication(mechanism)
    shaft = next(pin for pin in plan.pins if pin.motor)
    assert shaft.length > MOTOR_SHAFT_LENGTH == 10.0
    sheets = sheet_drawings(plan)
    motor = motor_text(mechanism, FabricationSettings())
    lines = guide_lines(plan, sheets, motor=motor)
    text = " ".join(lines)
    assert (f"A standard N20's shaft is about 10 mm long: take a motor with a shaft of at least "
            f"{math.ceil(shaft.length)} mm, or extend its shaft with a 3 mm shaft coupler and rod.") in text
    assert "10 to 60 rpm" not in text and "rpm keeps the motion smooth" in text
    assert "One geared motor (about 10 to 60 rpm) with a 3 mm D-shaft" in " ".join(guide_lines(plan, sheets))
