"""The page tells the command line's truth about parts that cannot be cut.

The fabrication check is made to fail (or pass) here on purpose, so that these tests do not depend on
whether the built-in examples pass it: the check is the one function every path calls,
``chacra.fabrication.check.check_plan`` (the export imports it as ``chacra.fabrication.outputs.check_plan``).
"""

import io
import zipfile

import pytest

import chacra.fabrication.check as check_module
import chacra.fabrication.outputs as outputs_module
from chacra.fabrication.problems import Problem
from support.jobs import finish

#: The problem the check is made to find: a real part of the Excavator, worded as the check words it.
PROBLEM = Problem("part boom", "in layer 1 passes over motor shaft at motor angle 0.0 degrees",
                  "the mechanism needs longer arms there so that its pins stand apart, or a thinner {pin}",
                  kind="pin", parts=("boom",), pin="motor shaft", motor_deg=0.0)
PAGE_TEXT = ("part boom: in layer 1 passes over motor shaft at motor angle 0.0 degrees; the mechanism needs longer "
             "arms there so that its pins stand apart, or a thinner the pin size in Build options")


def _failing(monkeypatch, problems=(PROBLEM,)):
    real = check_module.check_plan

    def check_plan(plan):
        found = real(plan)
        return check_module.FabricationCheck(tuple(problems), found.plan, found.seconds)

    monkeypatch.setattr(check_module, "check_plan", check_plan)
    monkeypatch.setattr(outputs_module, "check_plan", check_plan)


@pytest.fixture
def excavator(client):
    return client.get("/api/examples/excavator").json()["document"]


def test_a_build_whose_parts_fail_the_check_says_so(client, excavator, monkeypatch):
    _failing(monkeypatch, (PROBLEM, PROBLEM))
    report = client.post("/api/build", json={"document": excavator}).json()["report"]
    assert report["fabrication"] == {
        "ok": False, "count": 2, "allowed": False,
        "message": f"{PAGE_TEXT} (and 1 more problem(s)); 'Build anyway' in Build options writes the files with "
                   "the problems listed"}
    problems = [item for item in report["items"] if item["severity"] == "problem"]
    assert [item["text"] for item in problems] == [PAGE_TEXT, PAGE_TEXT]
    assert problems[0]["parts"] == ["boom"] and problems[0]["pins"]  # the motor shaft's joint, to highlight
    assert report["items"][:2] == problems  # problems come first


def test_built_anyway_is_a_build_with_problems(client, excavator, monkeypatch):
    _failing(monkeypatch)
    report = client.post("/api/build", json={"document": excavator, "options": {"allow_unbuildable": True}}).json()["report"]
    assert (report["fabrication"]["ok"], report["fabrication"]["count"], report["fabrication"]["allowed"]) == (False, 1, True)


def test_a_build_that_passes_the_check(client, excavator, monkeypatch):
    monkeypatch.setattr(check_module, "check_plan", lambda plan: check_module.FabricationCheck((), plan, 0.0))
    report = client.post("/api/build", json={"document": excavator}).json()["report"]
    assert report["fabrication"] == {"ok": True, "count": 0, "allowed": False, "message": None}


def test_the_report_has_only_the_command_lines_warnings_and_one_line_for_the_bars_outside(client, excavator):
    report = client.post("/api/build", json={"document": excavator}).json()["report"]
    texts = [item["text"] for item in report["items"]]
    assert not [t for t in texts if "low transmission angle" in t or "short moment arm" in t]
    outside = [item for item in report["items"] if item["kind"] == "outside"]
    assert len(outside) == 1
    folded = outside[0]
    assert report["items"][-1] is folded or report["items"][-1] == folded  # after problems and warnings
    assert len(folded["details"]) >= 2
    assert folded["text"] == (f"{len(folded['details'])} added parts run outside the character's outline at some "
                              "motor angle: they show in front of the character")
    assert set(folded["parts"]) == {part for detail in folded["details"] for part in detail["parts"]}
    assert all("runs outside the character's outline" in detail["text"] for detail in folded["details"])


def _built(client, document):
    return client.post("/api/build", json={"document": document}).json()["mechanism"]


@pytest.mark.parametrize("outputs", [["cutsheets"], ["svg", "cutsheets"]])
def test_an_export_job_of_parts_that_cannot_be_cut_is_refused(client, excavator, monkeypatch, outputs):
    mechanism = _built(client, excavator)
    _failing(monkeypatch)
    response = client.post("/api/jobs/export", json={"mechanism": mechanism, "outputs": outputs})
    assert response.status_code == 422, response.text
    assert response.json() == {
        "error": f"{PAGE_TEXT}; 'Build anyway' in Build options writes the files with the problems listed",
        "kind": "unbuildable", "problems": [PAGE_TEXT]}


@pytest.mark.parametrize("outputs", [["svg"], ["mechanism"]])
def test_the_animations_and_the_mechanism_file_are_not_refused(client, excavator, monkeypatch, outputs):
    mechanism = _built(client, excavator)
    _failing(monkeypatch)
    assert client.post("/api/jobs/export", json={"mechanism": mechanism, "outputs": outputs}).status_code == 202


def test_built_anyway_the_cut_sheets_list_the_problems_in_their_guide(client, excavator, monkeypatch, tmp_path):
    mechanism = _built(client, excavator)
    _failing(monkeypatch)
    started = client.post("/api/jobs/export", json={"mechanism": mechanism, "outputs": ["cutsheets"],
                                                   "allow_unbuildable": True})
    assert started.status_code == 202, started.text
    job = finish(client, started.json())
    assert job["state"] == "done" and all(o["ok"] for o in job["outputs"]), job
    archive = zipfile.ZipFile(io.BytesIO(client.get(f"/api/jobs/{job['id']}/outputs/0").content))
    guide = next(name for name in archive.namelist() if name.endswith("-assembly.pdf"))
    assert archive.namelist()[0].startswith("excavator-fabrication/")
    pdf = tmp_path / "guide.pdf"
    pdf.write_bytes(archive.read(guide))
    import subprocess

    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True).stdout
    assert "Problems to fix before cutting" in text
    assert "passes over motor shaft" in text  # the same guide as chacra export --allow-unbuildable writes


def test_the_cut_sheets_route_refuses_too(client, excavator, monkeypatch):
    mechanism = _built(client, excavator)
    _failing(monkeypatch)
    response = client.post("/api/export/cutsheets", json={"mechanism": mechanism})
    assert response.status_code == 422 and response.json()["kind"] == "unbuildable"
    assert response.json()["error"].endswith("'Build anyway' in Build options writes the files with the problems listed")
    allowed = client.post("/api/export/cutsheets", json={"mechanism": mechanism, "allow_unbuildable": True})
    assert allowed.status_code == 200 and allowed.headers["content-type"] == "application/zip"


def test_allow_unbuildable_must_be_true_or_false(client, excavator, one_line_error):
    mechanism = _built(client, excavator)
    one_line_error(client.post("/api/jobs/export", json={"mechanism": mechanism, "outputs": ["cutsheets"],
                                                        "allow_unbuildable": "yes"}), 400,
                   "request: allow_unbuildable: expected true or false")
