"""Build options, the shared joint check and the report, through the API (what the page sends and receives)."""

import json
import math

import pytest

from chacra.app.designer.options import OPTIONS, defaults, read_options
from chacra.errors import DesignError, FormatError


def _turn(angle_deg, centre, before=None):
    """The transform turning by ``angle_deg`` about ``centre``, after ``before`` (both as pose dicts)."""
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    cx, cy = centre
    rotation, (tx, ty) = (0.0, (0.0, 0.0)) if before is None else (before["rotation_deg"], before["translation"])
    # apply before, then the turn about centre
    nx, ny = c * (tx - cx) - s * (ty - cy) + cx, s * (tx - cx) + c * (ty - cy) + cy
    return {"rotation_deg": rotation + angle_deg, "translation": [nx, ny]}


def arm(hand_posed=False):
    """Body, upper arm, forearm and hand in a row; pose b turns the upper arm and the forearm, the hand maybe."""
    bars = {"body": [[0, 0], [100, 0], [100, 60], [0, 60]],
            "upper": [[80, 20], [200, 20], [200, 40], [80, 40]],
            "fore": [[180, 20], [300, 20], [300, 40], [180, 40]],
            "hand": [[280, 15], [340, 15], [340, 45], [280, 45]]}
    document = {"format": "chacra-character", "version": 1, "name": "Arm", "units": "mm", "root": "body",
                "components": [{"id": k, "outline": v} for k, v in bars.items()],
                "connections": [{"parent": "body", "child": "upper"}, {"parent": "upper", "child": "fore"},
                                {"parent": "fore", "child": "hand"}],
                "poses": {"a": {}, "b": {}}}
    upper = _turn(25, (90, 30))
    fore_joint = (190 * 1.0, 30.0)
    # the forearm's joint moves with the upper arm, then the forearm turns 25 more about it
    c, s = math.cos(math.radians(25)), math.sin(math.radians(25))
    jx, jy = c * (fore_joint[0] - 90) - s * (fore_joint[1] - 30) + 90, s * (fore_joint[0] - 90) + c * (fore_joint[1] - 30) + 30
    fore = _turn(25, (jx, jy), upper)
    hand = fore
    if hand_posed:
        c2, s2 = math.cos(math.radians(50)), math.sin(math.radians(50))
        kx, ky = 290 - 90, 0.0
        hx = c2 * kx - s2 * ky + 90
        hy = s2 * kx + c2 * ky + 30
        hand = _turn(20, (hx, hy), fore)
    document["poses"]["b"] = {"upper": upper, "fore": fore, "hand": hand}
    return document


def test_every_option_is_checked_against_its_range():
    assert {k: read_options(None)[k] for k in ("alpha", "min_transmission", "seed")} == {"alpha": 35.0, "min_transmission": 25.0, "seed": 0}
    assert read_options({"alpha": 30})["alpha"] == 30.0
    with pytest.raises(FormatError) as error:
        read_options({"alpha": 60})
    assert str(error.value) == "options: alpha: must be from 20° to 50°, got 60"
    with pytest.raises(FormatError) as error:
        read_options({"alpha": "30"})
    assert str(error.value) == "options: alpha: expected a number"
    with pytest.raises(FormatError) as error:
        read_options({"seed": 1.5})
    assert str(error.value) == "options: seed: expected a whole number"
    with pytest.raises(FormatError) as error:
        read_options({"colour": 1})
    assert str(error.value) == f"options: colour: not a Build option; choose from {', '.join(defaults())}"
    assert {option.key for option in OPTIONS} >= {"alpha", "seed", "min_transmission", "pin", "hole", "thickness"}


def test_session_sends_the_option_table(client):
    table = client.get("/api/options").json()["options"]
    alpha = next(option for option in table if option["key"] == "alpha")
    assert (alpha["minimum"], alpha["maximum"], alpha["default"], alpha["unit"]) == (20, 50, 35.0, "°")


def test_the_build_uses_the_documents_options(client):
    document = client.get("/api/examples/nodding-bird").json()["document"]
    document["designer"] = {"options": {"alpha": 30, "seed": 3}}
    checked = client.post("/api/check", json={"document": document}).json()
    assert checked["document"]["designer"]["options"] == {**defaults(), "alpha": 30.0, "seed": 3}
    result = client.post("/api/build", json={"document": checked["document"]}).json()
    assert result["options"] == {**defaults(), "alpha": 30.0, "seed": 3}
    # the options sent with the request win over the document's
    result = client.post("/api/build", json={"document": checked["document"], "options": {"alpha": 40}}).json()
    assert result["options"]["alpha"] == 40.0
    # saved and read back with the file
    saved = client.post("/api/download", json={"document": checked["document"]}).content
    assert json.loads(saved)["designer"]["options"]["alpha"] == 30.0
    opened = client.post("/api/open?name=bird.chacra.json", content=saved,
                         headers={"Content-Type": "application/json"}).json()
    assert opened["document"]["designer"]["options"]["seed"] == 3


def test_an_out_of_range_option_in_the_document_is_refused(client, one_line_error):
    document = client.get("/api/examples/nodding-bird").json()["document"]
    document["designer"] = {"options": {"alpha": 70}}
    one_line_error(client.post("/api/check", json={"document": document, "source": "bird.chacra.json"}), 400,
                   "bird.chacra.json: designer.options: alpha: must be from 20° to 50°, got 70")


def test_options_that_disagree_are_refused_by_the_build_not_the_check(client, one_line_error):
    document = client.get("/api/examples/nodding-bird").json()["document"]
    document["designer"] = {"options": {"pin": 5}}  # each in range, but the hole (3.2) is no larger than the pin
    assert client.post("/api/check", json={"document": document}).status_code == 200  # typing passes through this
    one_line_error(client.post("/api/build", json={"document": document}), 400,
                   "options: hole: must be larger than the pin (5 mm) to turn on it, got 3.2")
    one_line_error(client.post("/api/build", json={"document": document, "options": {"alpha_min": 45, "alpha_max": 30}}),
                   400, "options: alpha_min: must not be above the largest safety angle (30°), got 45")


def test_an_unposed_joint_is_flagged_and_build_names_it(client, one_line_error):
    view = client.post("/api/check", json={"document": arm()}).json()
    states = {(c["parent"], c["child"]): c["feasibility"]["state"] for c in view["connections"]}
    assert states == {("body", "upper"): "ok", ("upper", "fore"): "ok", ("fore", "hand"): "unposed"}
    hand = next(c["feasibility"] for c in view["connections"] if c["child"] == "hand")
    assert hand["hint"] == "drag hand (or turn its handle) in pose B: every joint must move"
    body = one_line_error(client.post("/api/build", json={"document": arm()}), 422,
                          "connection fore -> hand: not posed yet: hand does not move relative to fore between "
                          "pose a and pose b; drag hand (or turn its handle) in pose B: every joint must move")
    assert (body["parent"], body["child"]) == ("fore", "hand")
    assert "--" not in body["error"]


def test_the_command_line_names_the_same_joint(tmp_path):
    from chacra.app.jobs import design_to_file

    path = tmp_path / "arm.chacra.json"
    path.write_text(json.dumps(arm()))
    with pytest.raises(DesignError) as error:
        design_to_file(path, tmp_path / "arm.mechanism.json")
    assert (error.value.parent, error.value.child) == ("fore", "hand")
    assert str(error.value).startswith("connection fore -> hand: not posed yet")


def test_the_report_lists_the_command_lines_warnings_with_their_parts(client):
    document = client.get("/api/examples/dragon-neck").json()["document"]
    report = client.post("/api/build", json={"document": document}).json()["report"]
    # arms are at least 5.2 mm by construction (no short-arm warnings); the lever added is listed, as
    # `chacra design` lists it, with the parts of its connection
    levers = [item for item in report["items"] if item["kind"] == "lever"]
    assert [item["text"] for item in levers] == [
        "neck1 -> neck2: lever: bar L holds neck2 9.8 mm beyond its outline, on a tab of the part",
        "neck2 -> neck3: lever: the rocker of neck3 turns 5.4 mm beyond its outline, on a tab of the part"]
    assert levers[0]["severity"] == "note"
    assert {"neck1", "neck2", "neck1/neck2:trimmer"} <= set(levers[0]["parts"])
    neck2 = next(c for c in report["connections"] if c["child"] == "neck2")
    assert neck2["levers"] == ["bar L holds neck2 9.8 mm beyond its outline"]
    assert "lever: bar L holds neck2 9.8 mm beyond its outline, on a tab of the part" in report["text"]
    # only what the command line prints: no warning of the page's own (a low transmission angle is the
    # design's minimum transmission angle to enforce, not a second threshold to warn about)
    assert not [item for item in report["items"] if "low transmission angle" in item["text"]]
    fabrication = [item for item in report["items"] if item["kind"] == "fabrication"]
    assert all(item["parts"] or item["pins"] for item in fabrication)
    assert not any("--" in item["text"] for item in report["items"])
    assert any(item["kind"] == "outside" for item in report["items"])


def test_a_joint_torn_off_is_the_one_build_names(client, one_line_error):
    document = arm()
    document["poses"]["b"]["hand"] = {"rotation_deg": 80.0, "translation": [400.0, -300.0]}
    view = client.post("/api/check", json={"document": document}).json()
    hand = next(c["feasibility"] for c in view["connections"] if c["child"] == "hand")
    assert hand["state"] == "fail"
    body = one_line_error(client.post("/api/build", json={"document": document}), 422, "connection fore -> hand: ")
    assert body["reason"] == hand["reason"] and body["hint"] == hand["hint"]


def test_chacra_design_refuses_the_unposed_joint_with_exit_1(tmp_path, capsys):
    from chacra.cli.main import main

    path = tmp_path / "arm.chacra.json"
    path.write_text(json.dumps(arm()))
    code = main(["design", str(path), "-o", str(tmp_path / "arm.mechanism.json")])
    out = capsys.readouterr()
    assert code == 1
    assert out.err.strip().endswith("connection fore -> hand: not posed yet: hand does not move relative to fore "
                                    "between pose a and pose b; give hand a place in poses.b other than its place "
                                    "in poses.a: every joint must move")  # the file's terms, not the page's
    assert not (tmp_path / "arm.mechanism.json").exists()


def test_the_report_gives_the_motor_torque_and_the_worst_play(client):
    from chacra.app.analysis import analyze
    from chacra.app.designer import parse_mechanism_document

    document = client.get("/api/examples/excavator").json()["document"]
    result = client.post("/api/build", json={"document": document}).json()
    analysis = analyze(parse_mechanism_document(result["mechanism"], "<mechanism>"))  # what `chacra analyze` says
    motor = result["report"]["motor"]
    assert motor["peak_torque_nmm"] == round(analysis.peak_torque_nmm, 1) > 0
    assert motor["worst_play"] == {"body": analysis.worst_play.body, "play_mm": round(analysis.worst_play.play_mm, 2)}
    assert motor["locked"] is None
    torque = [item for item in result["report"]["items"] if item["kind"] == "torque"]
    assert len(torque) == 1 and torque[0]["severity"] == "note"
    assert torque[0]["text"] == (
        f"motor: peak torque {analysis.peak_torque_nmm:.1f} N·mm at motor {analysis.peak_motor_deg:.0f}° "
        f"(RMS {analysis.rms_torque_nmm:.1f} N·mm), worst play {analysis.worst_play.play_mm:.2f} mm "
        f"({analysis.worst_play.body}); the parts weigh {analysis.mass_g:.0f} g")
    assert torque[0]["parts"] == [analysis.worst_play.body]
    assert motor["play_warning"] is None  # the bucket's 4 degrees of play at pose B pass
    # the analysis uses the build's hardware: a thicker plate weighs more
    thick = client.post("/api/build", json={"document": document, "options": {"thickness": 8}}).json()
    assert thick["report"]["motor"]["mass_g"] > motor["mass_g"]


def test_a_part_loose_enough_to_see_is_a_warning_of_the_report_in_page_words(client):
    """The Dragon's neck4 may sit 11 degrees off pose B: the sentence chacra design prints, in the page's words."""
    from chacra.app.analysis import analyze
    from chacra.app.designer import parse_mechanism_document
    from chacra.app.designer.building import page_words

    document = client.get("/api/examples/dragon-neck").json()["document"]
    result = client.post("/api/build", json={"document": document}).json()
    analysis = analyze(parse_mechanism_document(result["mechanism"], "<mechanism>"))
    motor = result["report"]["motor"]
    assert motor["play_warning"] == page_words(analysis.play_warning())
    assert "holes of 3.1 mm (the hole size in Build options set to 3.1)" in motor["play_warning"]
    assert "--" not in motor["play_warning"]
    torque = [item for item in result["report"]["items"] if item["kind"] == "torque"]
    assert len(torque) == 1 and torque[0]["severity"] == "warning" and torque[0]["parts"] == ["neck4"]
    assert torque[0]["text"].endswith(motor["play_warning"])


def test_a_mechanism_friction_locks_is_a_problem_of_the_report_in_page_words(client, monkeypatch):
    from chacra.analysis.statics import FrictionLockError
    from chacra.app.designer import building

    def locked(mechanism, **settings):
        raise FrictionLockError(120.0, 0.3, settings.get("pin", 3.0), 2.5)

    monkeypatch.setattr(building, "analyze", locked)
    document = client.get("/api/examples/excavator").json()["document"]
    report = client.post("/api/build", json={"document": document}).json()["report"]
    torque = [item for item in report["items"] if item["kind"] == "torque"]
    assert [item["severity"] for item in torque] == ["problem"]
    assert torque[0]["text"].startswith("motor: friction at the pins locks the mechanism near motor angle 120.0 "
                                        "degrees: with friction 0.3 on 3 mm pins no motor torque turns it")
    assert "the safety angle in Build options" in torque[0]["text"] and "--" not in torque[0]["text"]
    assert report["motor"] == {"locked": torque[0]["text"]}


def test_the_build_gives_the_torque_curve_play_and_load_the_page_shows(client):
    import json as json_module

    from chacra.app.analysis import analyze
    from chacra.app.designer import parse_mechanism_document
    from chacra.app.export import motor_text
    from chacra.fabrication.settings import FabricationSettings
    from chacra.hardware import Hardware

    document = client.get("/api/examples/excavator").json()["document"]
    result = client.post("/api/build", json={"document": document}).json()
    mechanism = parse_mechanism_document(result["mechanism"], "<mechanism>")
    analysis = analyze(mechanism)
    motor = result["report"]["motor"]
    # the curve has the player's steps: step i of the curve is step i of the animation
    assert motor["motor_deg"] == result["scene"]["motion"]["motor_deg"]
    assert len(motor["torque_nmm"]) == len(motor["gravity_torque_nmm"]) == result["scene"]["motion"]["steps"] == 360
    assert motor["torque_nmm"] == [round(float(v), 2) for v in analysis.torque_nmm]
    assert motor["gravity_torque_nmm"] == [round(float(v), 2) for v in analysis.gravity_torque_nmm]
    assert round(max(motor["torque_nmm"]), 1) == motor["peak_torque_nmm"]
    # every part's play, every bar's load
    assert set(motor["parts"]) == {body.id for body in mechanism.bodies}
    for body, part in analysis.parts.items():
        assert motor["parts"][body] == {"play_mm": round(part.play_mm, 3), "mass_g": round(part.mass_g, 2)}
    assert set(motor["bars"]) == set(analysis.bars)
    for body, bar in analysis.bars.items():
        shown = motor["bars"][body]
        assert shown["load_n"] == round(max(bar.max_tension_n, bar.max_compression_n), 3)
        assert shown["max_tension_n"] == round(bar.max_tension_n, 3)
        assert shown["buckling_safety"] == (None if bar.buckling_safety == float("inf")
                                            else round(bar.buckling_safety, 1))
    assert motor["largest_play_mm"] == max(p["play_mm"] for p in motor["parts"].values())
    assert motor["largest_load_n"] == max(b["load_n"] for b in motor["bars"].values())
    # the motor to buy: the assembly guide's sentences, for the build's plywood and pins
    assert motor["requirement"] == motor_text(mechanism, FabricationSettings())
    assert motor["requirement"].startswith("Motor torque: at least ")
    thick = client.post("/api/build", json={"document": document, "options": {"thickness": 8}}).json()
    thick_mechanism = parse_mechanism_document(thick["mechanism"], "<mechanism>")
    assert thick["report"]["motor"]["requirement"] == motor_text(
        thick_mechanism, FabricationSettings.from_hardware(Hardware(thickness=8)))
    assert thick["report"]["motor"]["requirement"] != motor["requirement"]
    # bounded: the figures add a few kilobytes to the build, whatever the mechanism
    assert len(json_module.dumps(motor)) < 16_000


def test_a_part_too_small_for_its_pins_is_a_note_of_the_report_with_its_cut_size(client):
    """The page says what chacra design notes: the 4 x 4 mm hand is cut far larger than drawn."""
    from pathlib import Path

    document = json.loads((Path(__file__).resolve().parent.parent / "data" / "repro" / "tiny-hand.chacra.json")
                          .read_text())
    response = client.post("/api/build", json={"document": document})
    assert response.status_code == 200, response.text
    notes = [item for item in response.json()["report"]["items"] if item["kind"] == "part"]
    assert len(notes) == 1 and notes[0]["parts"] == ["hand"] and notes[0]["severity"] == "note"
    assert notes[0]["text"].startswith("hand is drawn 4 x 4 mm, too small around its pins (a 3.2 mm hole needs "
                                       "6.2 mm of plywood across): it is cut ")
