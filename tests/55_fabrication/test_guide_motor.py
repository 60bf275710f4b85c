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
