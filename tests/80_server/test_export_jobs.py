"""Exports as jobs: progress, cancel, and one failing output that loses no other."""

import io
import time
import zipfile

import pytest

import chacra.fabrication.outputs as outputs
from support.jobs import finish
from support.slow import slow_frames


def _mechanism(client, name="excavator"):
    document = client.get(f"/api/examples/{name}").json()["document"]
    return client.post("/api/build", json={"document": document}).json()["mechanism"]


def test_an_export_job_reports_progress_and_gives_each_output(client):
    started = client.post("/api/jobs/export", json={"mechanism": _mechanism(client), "outputs": ["svg", "gif", "cutsheets"]})
    assert started.status_code == 202
    job = finish(client, started.json())
    assert job["state"] == "done" and job["progress"] == 1.0
    names = [o["name"] for o in job["outputs"]]
    assert names[:2] == ["SVG animation", "GIF animation"]
    assert names[2] == "cut sheets: cut sheets (SVG), cut sheets (DXF), assembly guide (PDF), STL parts"
    gif = client.get(f"/api/jobs/{job['id']}/outputs/1")
    assert gif.headers["content-type"] == "image/gif" and gif.content.startswith(b"GIF8")
    archive = zipfile.ZipFile(io.BytesIO(client.get(f"/api/jobs/{job['id']}/outputs/2").content))
    suffixes = {name.rsplit(".", 1)[-1] for name in archive.namelist()}
    assert suffixes >= {"svg", "dxf", "pdf", "stl", "json"}


def test_one_failing_output_loses_no_other(client, monkeypatch):
    def broken(part, settings):
        raise AttributeError("'Part' object has no attribute 'solid'")

    monkeypatch.setattr(outputs, "part_stl", broken)  # the export chacra export makes (one path)
    job = finish(client, client.post("/api/jobs/export", json={"mechanism": _mechanism(client),
                                                                "outputs": ["cutsheets"]}).json())
    assert job["state"] == "done"
    failed = [o for o in job["outputs"] if not o["ok"]]
    assert [(o["name"], o["error"]) for o in failed] == [
        ("STL parts", "file stl/excavator-part-01-cab.stl: could not be made "
                      "(AttributeError: 'Part' object has no attribute 'solid')")]
    made = next(o for o in job["outputs"] if o["ok"])
    archive = zipfile.ZipFile(io.BytesIO(client.get(f"/api/jobs/{job['id']}/outputs/{made['index']}").content))
    assert not [n for n in archive.namelist() if n.endswith(".stl")]
    assert [n for n in archive.namelist() if n.endswith(".pdf")] and [n for n in archive.namelist() if n.endswith(".dxf")]
    missing = client.get(f"/api/jobs/{job['id']}/outputs/{failed[0]['index']}")
    assert missing.status_code == 404 and "STL parts was not made" in missing.json()["error"]


def test_a_job_can_be_cancelled(client, monkeypatch):
    slow_frames(monkeypatch)
    job = client.post("/api/jobs/export", json={"mechanism": _mechanism(client), "outputs": ["gif"]}).json()
    time.sleep(0.1)
    assert client.delete(f"/api/jobs/{job['id']}").status_code == 200
    job = finish(client, job)
    assert job["state"] == "cancelled" and not job["outputs"]


@pytest.mark.parametrize("body, fragment", [({"outputs": ["stl"]}, "outputs: choose from mechanism, svg, gif, cutsheets"),
                                            ({"outputs": "gif"}, "outputs: expected a list")])
def test_export_jobs_refuse_unknown_outputs(client, one_line_error, body, fragment):
    body = dict(body, mechanism=_mechanism(client))
    one_line_error(client.post("/api/jobs/export", json=body), 400, fragment)


def test_unknown_jobs_are_not_found(client):
    assert client.get("/api/jobs/nope").status_code == 404
