"""Live feedback while dragging, over the WebSocket."""

import json
import threading

from chacra.server.websocket import answer

HOST = {"host": "127.0.0.1:8765"}


def live(client):
    return client.websocket_connect("/api/live", headers=HOST)


def test_each_message_gets_the_feasibility_of_every_connection(client, two_parts):
    with live(client) as socket:
        socket.send_text(json.dumps({"seq": 7, "document": two_parts()}))
        reply = socket.receive_json()
        assert reply["seq"] == 7 and reply["unconnected"] == []
        [feedback] = reply["connections"]
        assert feedback["state"] == "ok" and feedback["connector"] == "pin" and feedback["message"] == "body -> arm: pin"
        document = two_parts()
        document["poses"]["b"]["arm"] = {"rotation_deg": 70, "translation": [400, -300]}
        socket.send_text(json.dumps({"seq": 8, "document": document}))
        reply = socket.receive_json()
        assert reply["seq"] == 8 and reply["connections"][0]["state"] == "fail"
        assert reply["connections"][0]["reason"].startswith("no connector reaches pose b")
        assert reply["server_ms"] >= 0


def test_invalid_messages_get_one_line_errors_and_the_socket_stays_open(client, two_parts):
    with live(client) as socket:
        socket.send_text("{not json")
        reply = socket.receive_json()
        assert reply["seq"] is None and reply["error"].startswith("message: not valid JSON")
        socket.send_text(json.dumps({"seq": 2, "document": "nope"}))
        assert socket.receive_json()["error"] == "message: document: expected the document, a JSON object"
        document = two_parts()
        document["components"][0]["outline"] = [[0, 0]]
        socket.send_text(json.dumps({"seq": 3, "document": document, "source": "arm.chacra.json"}))
        reply = socket.receive_json()
        assert reply["seq"] == 3 and reply["error"].startswith("arm.chacra.json: components[0].outline:")
        socket.send_bytes(b"\xff")
        assert "not UTF-8" in socket.receive_json()["error"]
        socket.send_text(json.dumps({"seq": 4, "document": two_parts()}))
        assert socket.receive_json()["connections"][0]["state"] == "ok"


def test_an_oversize_message_is_refused():
    reply = answer("x" * (4 * 1024 * 1024 + 1))
    assert "larger than 4 MB" in reply["error"]


def test_several_tabs_at_once(client, two_parts):
    results = {}

    def tab(index):
        with live(client) as socket:
            for seq in range(5):
                socket.send_text(json.dumps({"seq": seq, "document": two_parts(posed=index % 2 == 0)}))
                reply = socket.receive_json()
                assert reply["seq"] == seq
            results[index] = reply["connections"][0]["state"]

    threads = [threading.Thread(target=tab, args=(i,)) for i in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=30)
    assert results == {0: "ok", 1: "unposed", 2: "ok", 3: "unposed"}
