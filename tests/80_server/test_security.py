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


# ------------------------------------------------------------------ issue 14: strict Host, Origin, slow clients


@pytest.mark.parametrize("host", ["127.0.0.1:8822@evil.com", "evil.com@127.0.0.1", "127.0.0.1:99999", "127.0.0.1:",
                                  "127.0.0.1 evil.com", "127.0.0.1/x", "[::1]x", "localhost.:8765", ""])
def test_the_host_header_is_parsed_strictly(client, host):
    response = client.get("/api/session", headers={"host": host})
    assert response.status_code == 421 and response.json()["kind"] == "refused"


def test_host_names_that_are_ours(client):
    from chacra.server.security import host_name

    assert host_name("127.0.0.1:8765") == "127.0.0.1" and host_name("[::1]:8765") == "::1"
    assert host_name("LOCALHOST") == "localhost" and host_name("127.0.0.1:8822@evil.com") is None


@pytest.mark.parametrize(("headers", "status"), [
    ({}, 200),
    ({"origin": f"http://{HOST}"}, 200),
    ({"origin": "http://attacker.example"}, 403),
    ({"origin": "null"}, 403),
    ({"origin": f"http://{HOST}.attacker.example"}, 403),
    ({"origin": "http://127.0.0.1:9999"}, 403),
    ({"sec-fetch-site": "cross-site"}, 403),
    ({"sec-fetch-site": "same-origin", "origin": f"http://{HOST}"}, 200),
])
def test_changes_from_other_origins_are_refused(client, bird, projects, headers, status):
    response = client.post("/api/projects", json={"document": bird}, headers=headers)
    assert response.status_code in ((201,) if status == 200 else (status,)), response.text
    if status == 403:
        assert response.json()["error"].startswith("cross-origin request refused")
        for method, url in (("put", "/api/projects/x"), ("delete", "/api/projects/x"), ("post", "/api/check")):
            assert client.request(method, url, json={"document": bird, "base": None}, headers=headers).status_code == 403
        assert list(projects.iterdir()) == []


def test_reading_from_another_origin_is_left_to_the_browser(client):
    assert client.get("/api/session", headers={"origin": "http://attacker.example"}).status_code == 200


def test_a_body_that_trickles_in_is_timed_out(monkeypatch):
    import anyio
    from starlette.requests import Request

    from chacra.server import timeouts
    from chacra.server.limits import TooSlow, read_json
    from chacra.server.responses import error_body

    monkeypatch.setattr(timeouts, "BODY_TIMEOUT_SECONDS", 0.3)
    chunks = [b'{"document": ', None, b"{}}"]

    async def receive():
        chunk = chunks.pop(0)
        if chunk is None:  # the client stalls
            await anyio.sleep(5)
            chunk = chunks.pop(0)
        return {"type": "http.request", "body": chunk, "more_body": bool(chunks)}

    scope = {"type": "http", "method": "POST", "path": "/api/check", "headers": [(b"content-type", b"application/json")]}

    async def run():
        with pytest.raises(TooSlow) as caught:
            await read_json(Request(scope, receive))
        return caught.value

    error = anyio.run(run)
    assert error_body(error) == (408, {"error": "the request body did not arrive within 0.3 seconds", "kind": "too-slow"})


def test_slow_request_headers_are_timed_out():
    """A real uvicorn server with the designer's options: a client that never finishes its headers is cut off."""
    import socket
    import threading
    import time as clock

    import uvicorn

    from chacra.server import timeouts

    options = timeouts.uvicorn_options(1024 * 1024)
    options["http"].header_timeout = 0.5
    app = create_app("unused-projects")
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    port = listener.getsockname()[1]
    server = uvicorn.Server(uvicorn.Config(app, **options))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [listener]}, daemon=True)
    thread.start()
    try:
        while not server.started:
            clock.sleep(0.02)
        with socket.create_connection(("127.0.0.1", port), timeout=10) as slow:
            slow.sendall(b"GET /api/session HTTP/1.1\r\nHost: 127.0.0.1\r\n")  # and nothing more
            started = clock.monotonic()
            assert slow.recv(100) == b""  # closed by the server
            assert clock.monotonic() - started < 5
        with socket.create_connection(("127.0.0.1", port), timeout=10) as quick:
            quick.sendall(f"GET /api/session HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
            assert quick.recv(12) == b"HTTP/1.1 200"
        assert options["timeout_keep_alive"] == timeouts.KEEP_ALIVE_SECONDS
        assert options["limit_concurrency"] == timeouts.MAX_CONNECTIONS
        assert options["h11_max_incomplete_event_size"] == timeouts.MAX_HEADER_BYTES
    finally:
        server.should_exit = True
        thread.join(timeout=10)
        listener.close()
