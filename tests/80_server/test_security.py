"""What a local designer must refuse: path traversal, oversize and malformed requests, foreign hosts and origins."""

import json

import pytest
from starlette.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from chacra.server import create_app
from chacra.server.limits import MAX_JSON_BYTES, MAX_UPLOAD_BYTES

HOST = "127.0.0.1:8765"


# ------------------------------------------------------------------ path traversal

@pytest.mark.parametrize("name", ["..", "../outside", "..%2Foutside", "%2E%2E", "/etc/passwd", "a/b", ".hidden",
                                  "name.", "x" * 81, "na%00me", "C:\\windows", "dir\\file"])
def test_project_names_cannot_leave_the_folder(client, projects, bird, name):
    url = f"/api/projects/{name}"
    for response in (client.get(url), client.put(url, json={"document": bird, "base": None}), client.delete(url)):
        assert response.status_code in (400, 404), (name, response.status_code)
        assert "Traceback" not in response.text
    assert [p.name for p in projects.iterdir()] == []
    assert not (projects.parent / "outside.chacra.json").exists()


def test_a_symlink_out_of_the_folder_is_not_followed(client, projects, tmp_path, bird):
    secret = tmp_path / "secret.chacra.json"
    secret.write_text(json.dumps(bird))
    (projects / "link.chacra.json").symlink_to(secret)
    assert client.get("/api/projects/link").status_code == 400
    assert client.put("/api/projects/link", json={"document": bird, "base": None}).status_code == 400
    assert "link" not in [p["name"] for p in client.get("/api/projects").json()["projects"]]
    assert json.loads(secret.read_text()) == bird


def test_static_files_stay_in_the_static_folder(client):
    for path in ("/static/../app.py", "/static/%2e%2e/app.py", "/static/..%2f..%2fpyproject.toml", "/static//etc/passwd"):
        response = client.get(path)
        assert response.status_code == 404, path
        assert "def create_app" not in response.text


def test_unknown_api_addresses_are_json_404(client):
    response = client.get("/api/nothing/here")
    assert response.status_code == 404 and "no such address" in response.json()["error"]


# ------------------------------------------------------------------ sizes and formats

def test_oversize_json_is_refused_before_reading(client, one_line_error):
    body = b'{"document": "' + b"x" * (MAX_JSON_BYTES + 10) + b'"}'
    one_line_error(client.post("/api/check", content=body, headers={"content-type": "application/json"}), 413,
                   "larger than 4 MB")


def test_oversize_chunked_body_is_refused_while_reading(client, one_line_error):
    def chunks():
        for _ in range(MAX_UPLOAD_BYTES // 65536 + 2):
            yield b"x" * 65536

    response = client.post("/api/import/svg?name=big.svg", content=chunks(), headers={"content-type": "image/svg+xml"})
    one_line_error(response, 413, "larger than 8 MB")


def test_invalid_json_is_a_one_line_error(client, one_line_error):
    headers = {"content-type": "application/json"}
    one_line_error(client.post("/api/check", content=b'{"document": ', headers=headers), 400,
                   "request: not valid JSON: expecting value at line 1, column 14")
    one_line_error(client.post("/api/check", content=b"[1, 2]", headers=headers), 400, "expected a JSON object")
    one_line_error(client.post("/api/check", content=b"\xff\xfe", headers=headers), 400, "not UTF-8")
    one_line_error(client.post("/api/check", content=b"[" * 100000, headers=headers), 400, "request: not valid JSON")
    one_line_error(client.post("/api/build", content=b"{", headers=headers), 400, "not valid JSON")


def test_bad_formats_are_refused_with_the_readers_message(client, bird, one_line_error):
    for key, value, message in [("format", "chacra-mechanism", "format: expected 'chacra-character'"),
                                ("version", 2, "version: only version 1 is supported"),
                                ("root", "nobody", "root: unknown component 'nobody'")]:
        document = dict(bird, **{key: value})
        one_line_error(client.post("/api/check", json={"document": document}), 400, message)
    document = json.loads(json.dumps(bird))
    document["poses"]["b"]["neck"]["rotation_deg"] = "ten"
    one_line_error(client.post("/api/check", json={"document": document}), 400, "poses.b.neck.rotation_deg: expected a number")


def test_cross_site_forms_cannot_write(client, bird, projects, one_line_error):
    """A page elsewhere can post text/plain without asking the browser first: such requests are refused."""
    body = json.dumps({"document": bird})
    for path in ("/api/projects", "/api/check", "/api/download"):
        one_line_error(client.post(path, content=body, headers={"content-type": "text/plain"}), 415, "expected a request of type")
    one_line_error(client.post("/api/open?name=x", content=body, headers={"content-type": "multipart/form-data"}), 415, "expected")
    assert list(projects.iterdir()) == []


def test_foreign_hosts_are_refused(client):
    response = client.get("/api/session", headers={"host": "attacker.example:8765"})
    assert response.status_code == 421 and "unknown host" in response.json()["error"]
    assert client.get("/api/session", headers={"host": "localhost:8765"}).status_code == 200
    assert client.get("/api/session", headers={"host": "[::1]:8765"}).status_code == 200


def test_any_host_when_asked(projects):
    with TestClient(create_app(projects, hosts=None), base_url="http://192.168.1.20:8765") as open_client:
        assert open_client.get("/api/session").status_code == 200


def test_cross_origin_websockets_are_refused(client):
    with pytest.raises(WebSocketDisconnect) as caught:
        with client.websocket_connect("/api/live", headers={"host": HOST, "origin": "http://attacker.example"}) as socket:
            socket.receive_text()
    assert caught.value.code == 1008
    with pytest.raises(WebSocketDisconnect):  # and from a foreign host name
        with client.websocket_connect("/api/live", headers={"host": "attacker.example"}) as socket:
            socket.receive_text()
    with client.websocket_connect("/api/live", headers={"host": HOST, "origin": f"http://{HOST}"}) as socket:
        socket.send_text(json.dumps({"seq": 1, "document": {}}))
        assert socket.receive_json()["seq"] == 1


def test_an_unexpected_error_is_named_not_shown(client, monkeypatch, bird, one_line_error):
    import chacra.server.documents as documents

    def broken(*args, **kwargs):
        raise RuntimeError("secret internals at /home/someone")

    monkeypatch.setattr(documents, "check_document", broken)
    body = one_line_error(client.post("/api/check", json={"document": bird}), 500,
                          "internal error in check: RuntimeError; please report")
    assert "secret" not in body["error"] and body["kind"] == "internal"
