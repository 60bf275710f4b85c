"""Issue 14 on the server: no 500 on plausible input, no failing error handler, no lost save, a cached list."""

import json
import os
import threading
from pathlib import Path

import pytest
from starlette.applications import Starlette
from starlette.middleware import Middleware
from starlette.routing import Route
from starlette.testclient import TestClient

import chacra.server.projects as projects_module
from chacra.server.responses import Guard, error_response

REPRO = Path(__file__).resolve().parent.parent / "data" / "repro"
JSON = {"content-type": "application/json"}


def raw(document, **extra):
    """A request body as a browser sends it: JSON text, lone surrogates escaped as \\ud800."""
    return json.dumps(dict(extra, document=document)).encode("ascii")


@pytest.fixture
def surrogate():
    return json.loads((REPRO / "lone-surrogate-name.chacra.json").read_text())


@pytest.fixture
def huge():
    return json.loads((REPRO / "huge-coordinates.chacra.json").read_text())


@pytest.mark.parametrize(("method", "url"), [("post", "/api/check"), ("post", "/api/download"),
                                             ("post", "/api/projects"), ("put", "/api/projects/bird")])
def test_a_lone_surrogate_is_a_400_naming_the_field(client, projects, surrogate, one_line_error, method, url):
    response = getattr(client, method)(url, content=raw(surrogate, base=None), headers=JSON)
    body = one_line_error(response, 400, "name: text is not valid Unicode (a lone surrogate \\ud800 at character 0)")
    assert body["kind"] == "format" and body["path"] == "name"
    assert list(projects.iterdir()) == []


def test_a_surrogate_in_the_source_name_is_harmless(client, bird):
    response = client.post("/api/check", content=raw(bird, source="bird\ud800.json"), headers=JSON)
    assert response.status_code == 200
    bird["root"] = "nobody"
    response = client.post("/api/check", content=raw(bird, source="bird\ud800.json"), headers=JSON)
    assert response.status_code == 400 and response.json()["error"].startswith("bird?.json: root")


@pytest.mark.parametrize(("method", "url"), [("post", "/api/check"), ("post", "/api/build"),
                                             ("post", "/api/projects")])
def test_a_huge_coordinate_is_a_400(client, huge, one_line_error, method, url):
    response = getattr(client, method)(url, content=raw(huge), headers=JSON)
    one_line_error(response, 400, "components[1].outline[0][0]: a coordinate (mm) must be from -1e+06 to 1e+06")


def test_a_folder_in_the_way_of_a_save_is_a_4xx(client, projects, bird, one_line_error):
    (projects / "bird.chacra.json").mkdir()
    for base in (None, "0123456789abcdef"):
        response = client.put("/api/projects/bird", json={"document": bird, "base": base})
        body = one_line_error(response, 400, "'bird.chacra.json' in the projects folder is a folder")
        assert body["kind"] == "format"
    response = client.put("/api/projects/bird", json={"document": bird, "base": None, "force": True})
    assert response.status_code == 400
    created = client.post("/api/projects", json={"document": bird, "name": "bird"})
    assert created.status_code == 201 and created.json()["name"] == "bird-2"  # the folder is never replaced
    assert (projects / "bird.chacra.json").is_dir()


def test_create_racing_a_save_with_no_base_never_loses_a_document(client, projects, bird):
    """POST /api/projects and PUT /api/projects/NAME (base null) at once, 30 times: every success is on disk."""
    for race in range(30):
        name = f"race-{race}"
        results = {}
        start = threading.Barrier(2)

        def create():
            start.wait()
            results["create"] = client.post("/api/projects", json={"document": dict(bird, name="created"), "name": name})

        def save():
            start.wait()
            results["save"] = client.put(f"/api/projects/{name}", json={"document": dict(bird, name="saved"), "base": None})

        threads = [threading.Thread(target=create), threading.Thread(target=save)]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(timeout=30)
        created, saved = results["create"], results["save"]
        assert created.status_code == 201 and saved.status_code in (200, 409)
        if saved.status_code == 200:  # the save got the name first: the create took the next one
            assert created.json()["name"] == f"{name}-2"
            assert json.loads((projects / f"{name}.chacra.json").read_text())["name"] == "saved"
            assert json.loads((projects / f"{name}-2.chacra.json").read_text())["name"] == "created"
        else:  # the create got the name: the save was told, nothing was replaced
            assert saved.json()["kind"] == "conflict"
            assert created.json()["name"] == name
            assert json.loads((projects / f"{name}.chacra.json").read_text())["name"] == "created"


def test_a_create_never_replaces_a_file_that_appears(projects, bird):
    store = projects_module.ProjectStore(projects)
    (projects / "bird.chacra.json").write_text("written by another program")
    saved = store.create("bird", json.dumps(bird).encode())
    assert saved.name == "bird-2"
    assert (projects / "bird.chacra.json").read_text() == "written by another program"


def test_the_project_list_reads_only_changed_files(client, projects, bird, monkeypatch):
    for index in range(5):
        (projects / f"p{index}.chacra.json").write_text(json.dumps(dict(bird, name=f"Bird {index}")))
    reads = []
    original = projects_module.read_bytes

    def counted(path):
        reads.append(Path(path).name)
        return original(path)

    monkeypatch.setattr(projects_module, "read_bytes", counted)
    first = client.get("/api/projects").json()["projects"]
    assert len(reads) == 5 and {p["title"] for p in first} == {f"Bird {i}" for i in range(5)}
    reads.clear()
    assert client.get("/api/projects").json()["projects"] == first
    assert reads == []
    path = projects / "p3.chacra.json"
    path.write_text(json.dumps(dict(bird, name="Renamed elsewhere")))
    os.utime(path, ns=(path.stat().st_mtime_ns + 10**9, path.stat().st_mtime_ns + 10**9))
    listed = {p["name"]: p["title"] for p in client.get("/api/projects").json()["projects"]}
    assert reads == ["p3.chacra.json"] and listed["p3"] == "Renamed elsewhere"
    (projects / "p0.chacra.json").unlink()
    assert "p0" not in {p["name"] for p in client.get("/api/projects").json()["projects"]}


# ------------------------------------------------------------ the guards themselves


def test_the_guard_turns_any_escaping_error_into_json():
    async def broken(request):
        raise KeyError("inner")

    app = Starlette(routes=[Route("/x", broken)], middleware=[Middleware(Guard)])
    with TestClient(app, raise_server_exceptions=False) as client:
        response = client.get("/x")
    assert response.status_code == 500
    assert response.json() == {"error": "internal error in GET /x: KeyError; please report", "kind": "internal"}


def test_the_error_handler_never_fails():
    class Unprintable(Exception):
        def __str__(self):
            raise UnicodeEncodeError("utf-8", "\ud800", 0, 1, "surrogates not allowed")

    response = error_response(Unprintable())
    assert response.status_code == 500
    assert json.loads(response.body)["kind"] == "internal"

    from chacra.errors import FormatError

    response = error_response(FormatError("x\ud800.json", "name", "bad \udfff"))
    assert response.status_code == 400
    assert json.loads(response.body)["error"] == "x\ud800.json: name: bad \udfff"


def test_static_and_page_errors_are_json(client, monkeypatch):
    import chacra.server.app as app_module

    def broken(*arguments, **options):
        raise OSError("disk gone")

    monkeypatch.setattr(app_module, "FileResponse", broken)
    response = client.get("/", headers={"host": "127.0.0.1:8765"})
    assert response.status_code == 500 and response.json()["error"] == "internal error in GET /: OSError; please report"


def _svg(*paths):
    shapes = "".join(f'<path id="p{i}" d="{d}"/>' for i, d in enumerate(paths))
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" viewBox="0 0 100 100">{shapes}'
            '<rect id="ok" x="10" y="10" width="20" height="30"/></svg>').encode()


def test_an_svg_coordinate_like_1e400_is_skipped_with_a_note(client, one_line_error):
    response = client.post("/api/import/svg?name=x.svg", content=_svg("M0 0 L1e400 0 L0 10 Z", "M0 0 L1e300 0 L0 10 Z"),
                           headers={"content-type": "image/svg+xml"})
    assert response.status_code == 200, response.text
    body = response.json()
    assert [c["id"] for c in body["components"]] == ["ok"]
    assert body["components"][0]["outline"] == [[10.0, 30.0], [30.0, 30.0], [30.0, 0.0], [10.0, 0.0]]
    assert body["notes"] == ["skipped p0: a coordinate is out of range (at most 1e+06 mm)",
                             "skipped p1: a coordinate is out of range (at most 1e+06 mm)"]
    only_bad = b'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path id="b" d="M0 0 L1e400 0 L0 1 Z"/></svg>'
    response = client.post("/api/import/svg?name=x.svg", content=only_bad, headers={"content-type": "image/svg+xml"})
    one_line_error(response, 400, "x.svg: no usable closed shape: skipped b: a coordinate is out of range")
