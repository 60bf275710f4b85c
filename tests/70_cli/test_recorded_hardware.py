"""A mechanism file says which pins it was designed for: export, verify and analyze take them unless told."""

import json

from chacra.cli.main import main
from chacra.examples import chain_character
from chacra.formats import load_mechanism, save


def designed_for_thin_pins(tmp_path, capsys):
    # links of 30 mm turning 20 degrees: arms of 4.7 mm, long enough for 2 mm pins only
    save(chain_character(3, link_length=30.0, link_width=10.0, turn_deg=20.0), tmp_path / "chain.chacra.json")
    written = tmp_path / "chain.mechanism.json"
    assert main(["design", str(tmp_path / "chain.chacra.json"), "-o", str(written), "--pin", "2",
                 "--thickness", "3"]) == 0
    capsys.readouterr()
    return written


def test_design_writes_the_hardware(tmp_path, capsys):
    written = designed_for_thin_pins(tmp_path, capsys)
    assert json.loads(written.read_text())["hardware"] == {"pin": 2.0, "hole": 2.2, "wall": 2.0, "rim": 1.5,
                                                           "thickness": 3.0}


def test_verify_and_export_take_the_files_pins(tmp_path, capsys):
    written = designed_for_thin_pins(tmp_path, capsys)
    assert main(["verify", str(written)]) == 0
    assert "  fabrication: buildable: " in capsys.readouterr().out
    assert main(["export", str(written), "-o", str(tmp_path / "cut")]) == 0
    capsys.readouterr()
    sheet = (tmp_path / "cut" / "chain-3-sheet-1.svg").read_text()
    assert sheet.count('r="1.025"') >= 8  # 2.2 mm holes less the 0.15 mm kerf
    exported = load_mechanism(tmp_path / "cut" / "chain-3.mechanism.json")
    assert (exported.hardware.pin, exported.hardware.hole, exported.hardware.thickness) == (2.0, 2.2, 3.0)


def test_pins_given_override_the_files(tmp_path, capsys):
    written = designed_for_thin_pins(tmp_path, capsys)
    # with 3 mm pins its 3.2 mm holes sit too close: the check says so, exit 1
    assert main(["verify", str(written), "--pin", "3"]) == 1
    assert capsys.readouterr().out.splitlines()[-1] == (
        "chain.mechanism.json: moves as designed, but its parts cannot be cut and assembled as laid out "
        "(the problems above)")
    # a hole given alone keeps the file's pin
    assert main(["verify", str(written), "--hole", "2.3"]) == 0
    capsys.readouterr()
    assert main(["export", str(written), "-o", str(tmp_path / "cut"), "--pin", "3", "--allow-unbuildable"]) == 0
    capsys.readouterr()
    assert 'r="1.025"' not in (tmp_path / "cut" / "chain-3-sheet-1.svg").read_text()
    assert load_mechanism(tmp_path / "cut" / "chain-3.mechanism.json").hardware.pin == 3.0


def test_analyze_takes_the_files_plates(tmp_path, capsys):
    written = designed_for_thin_pins(tmp_path, capsys)
    assert main(["analyze", str(written)]) == 0
    recorded = capsys.readouterr().out
    assert main(["analyze", str(written), "--thickness", "4"]) == 0
    four = capsys.readouterr().out
    assert "(3 mm, 0.68 g/cm^3)" in recorded.splitlines()[0] and "(4 mm, 0.68 g/cm^3)" in four.splitlines()[0]


def test_the_file_names_its_limbs_out_of_phase_and_verify_takes_them(tmp_path, capsys):
    from chacra.examples import example

    save(example("ballerina"), tmp_path / "ballerina.chacra.json")
    written = tmp_path / "ballerina.mechanism.json"
    assert main(["design", str(tmp_path / "ballerina.chacra.json"), "-o", str(written),
                 "--out-of-phase", "upper-arm-left"]) == 0
    capsys.readouterr()
    assert json.loads(written.read_text())["out_of_phase"] == ["upper-arm-left"]
    assert load_mechanism(written).out_of_phase == ("upper-arm-left",)
    # checked against the character with that limb in its pose b, without being told again
    assert main(["verify", str(written), "--character", str(tmp_path / "ballerina.chacra.json")]) == 0
    assert capsys.readouterr().out.startswith("ballerina.mechanism.json: valid")
