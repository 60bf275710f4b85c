"""The projects folder: autosave, conflicts between tabs, atomic saves."""

import json
import os
import threading

import pytest

from chacra.formats import parse_character
from chacra.server.projects import ProjectStore, revision_of


def test_create_save_list_open_delete(client, projects, bird):
    created = client.post("/api/projects", json={"document": bird})
    assert created.status_code == 201
    name, revision = created.json()["name"], created.json()["revision"]
    assert name == "nodding-bird" and (projects / "nodding-bird.chacra.json").is_file()
    parse_character((projects / "nodding-bird.chacra.json").read_bytes())  # a valid file for the command line

    bird["name"] = "Nodding bird, renamed"
    saved = client.put(f"/api/projects/{name}", json={"document": bird, "base": revision}).json()
    assert saved["revision"] != revision
    listed = client.get("/api/projects").json()
    assert listed["folder"] == str(projects.resolve())
    assert [(p["name"], p["title"], p["parts"]) for p in listed["projects"]] == [("nodding-bird", "Nodding bird, renamed", 3)]
    opened = client.get(f"/api/projects/{name}").json()
    assert opened["document"]["name"] == "Nodding bird, renamed"
    assert opened["project"] == {"name": name, "revision": saved["revision"], "file": "nodding-bird.chacra.json"}
    assert client.delete(f"/api/projects/{name}").status_code == 200
    assert client.get(f"/api/projects/{name}").status_code == 404
    assert client.delete(f"/api/projects/{name}").status_code == 404


def test_a_second_project_of_the_same_name_gets_a_number(client, bird):
    names = [client.post("/api/projects", json={"document": bird}).json()["name"] for _ in range(3)]
    assert names == ["nodding-bird", "nodding-bird-2", "nodding-bird-3"]
    assert client.post("/api/projects", json={"document": bird, "name": "My bird"}).json()["name"] == "My bird"


def test_an_invalid_document_is_never_saved(client, projects, bird, one_line_error):
    bird["components"][0]["outline"] = [[0, 0], [1, 1]]
    one_line_error(client.post("/api/projects", json={"document": bird}), 400, "components[0].outline")
    one_line_error(client.put("/api/projects/x", json={"document": bird, "base": None}), 400, "x.chacra.json: components[0].outline")
    assert list(projects.iterdir()) == []


def test_drafts_with_loose_parts_are_saved_and_opened(client, bird):
    bird["components"].append({"id": "wing", "outline": [[0, 0], [30, 0], [30, 10]]})
    name = client.post("/api/projects", json={"document": bird}).json()["name"]
    opened = client.get(f"/api/projects/{name}").json()
    assert opened["unconnected"] == ["wing"]


def test_two_tabs_never_silently_overwrite_each_other(client, bird, one_line_error):
    created = client.post("/api/projects", json={"document": bird}).json()
    name, base = created["name"], created["revision"]
    first = dict(bird, name="first tab")
    second = dict(bird, name="second tab")
    assert client.put(f"/api/projects/{name}", json={"document": first, "base": base}).status_code == 200
    body = one_line_error(client.put(f"/api/projects/{name}", json={"document": second, "base": base}), 409,
                          f"the project '{name}' was changed elsewhere")
    assert body["kind"] == "conflict" and body["revision"]
    assert client.get(f"/api/projects/{name}").json()["document"]["name"] == "first tab"
    # the second tab may still choose to overwrite
    assert client.put(f"/api/projects/{name}", json={"document": second, "base": base, "force": True}).status_code == 200
    assert client.get(f"/api/projects/{name}").json()["document"]["name"] == "second tab"
    # and a save that names no base cannot overwrite an existing project
    one_line_error(client.put(f"/api/projects/{name}", json={"document": first, "base": None}), 409, "already exists")


def test_concurrent_saves_over_one_revision_let_exactly_one_win(client, bird):
    created = client.post("/api/projects", json={"document": bird}).json()
    name, base = created["name"], created["revision"]
    statuses = []

    def save(index):
        response = client.put(f"/api/projects/{name}", json={"document": dict(bird, name=f"tab {index}"), "base": base})
        statuses.append(response.status_code)

    threads = [threading.Thread(target=save, args=(i,)) for i in range(8)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert sorted(statuses) == [200] + [409] * 7


def test_a_save_killed_mid_write_leaves_the_last_save_whole(projects, bird, monkeypatch):
    store = ProjectStore(projects)
    data = json.dumps(bird).encode()
    saved = store.write("bird", data, None)
    import chacra.formats.files as files

    def killed(*args, **kwargs):
        raise KeyboardInterrupt  # as if the server were stopped between writing and renaming

    monkeypatch.setattr(files.os, "replace", killed)
    with pytest.raises(KeyboardInterrupt):
        store.write("bird", b'{"half": ', saved.revision)
    monkeypatch.undo()
    assert (projects / "bird.chacra.json").read_bytes() == data
    assert [p.name for p in projects.iterdir()] == ["bird.chacra.json"]  # no temporary file left
    assert store.revision("bird") == revision_of(data)


def test_temporary_and_foreign_files_are_not_listed(client, projects, bird):
    (projects / ".bird.chacra.json.123.tmp").write_text("{")
    (projects / "notes.txt").write_text("hello")
    (projects / "broken.chacra.json").write_text("{")
    listed = {p["name"]: p for p in client.get("/api/projects").json()["projects"]}
    assert set(listed) == {"broken"} and "unreadable" in listed["broken"]["title"]
    response = client.get("/api/projects/broken")
    assert response.status_code == 400 and "broken.chacra.json: not valid JSON" in response.json()["error"]


def test_the_session_opens_a_project_afresh(tmp_path, bird):
    from starlette.testclient import TestClient

    from chacra.server import Initial, create_app

    folder = tmp_path / "p"
    folder.mkdir()
    (folder / "bird.chacra.json").write_text(json.dumps(bird))
    with TestClient(create_app(folder, initial=Initial(project="bird")), base_url="http://127.0.0.1:8765") as client:
        session = client.get("/api/session").json()
        assert session["initial"]["project"]["name"] == "bird"
        (folder / "bird.chacra.json").write_text(json.dumps(dict(bird, name="changed in another tab")))
        assert client.get("/api/session").json()["initial"]["document"]["name"] == "changed in another tab"
        os.remove(folder / "bird.chacra.json")
        assert client.get("/api/session").json()["initial"]["document"]["name"] == "Excavator"
