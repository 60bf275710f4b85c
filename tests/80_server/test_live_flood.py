"""Issue 14: live feedback off the event loop; a flood of drags is coalesced and holds up no other tab."""

import json
import threading

import anyio
import pytest

from chacra.examples import chain_character
from chacra.formats import character_to_json
from chacra.server import websocket

HOST = {"host": "127.0.0.1:8765"}


@pytest.fixture(scope="module")
def chain():
    """A document whose live check takes a good fraction of a second (150 connections)."""
    return json.loads(character_to_json(chain_character(151)))


def test_the_mailbox_keeps_only_the_newest_message():
    async def run():
        mailbox = websocket._Mailbox()
        for seq in range(5):
            mailbox.put(f"message {seq}")
        assert await mailbox.take() == ("message 4", 4)
        mailbox.put("again")
        assert await mailbox.take() == ("again", 0)
        mailbox.close()
        assert await mailbox.take() is None

    anyio.run(run)


def test_a_flood_of_drags_is_coalesced(client, chain):
    with client.websocket_connect("/api/live", headers=HOST) as socket:
        for seq in range(300):
            chain["poses"]["b"]["link150"]["rotation_deg"] = 5 + seq / 100
            socket.send_text(json.dumps({"seq": seq, "document": chain}))
        replies = []
        while not replies or replies[-1]["seq"] != 299:
            replies.append(socket.receive_json())
    assert len(replies) < 100  # most drags were superseded before their turn came
    assert all(reply["connections"] for reply in replies)
    assert sum(reply.get("skipped", 0) for reply in replies) == 300 - len(replies)
    assert replies[-1]["connections"][0]["state"] in ("ok", "fail")


def test_another_tab_is_answered_while_one_floods(client, chain, two_parts):
    order = []
    flooding = threading.Event()

    def flood():
        with client.websocket_connect("/api/live", headers=HOST) as socket:
            for seq in range(50):
                chain["poses"]["b"]["link150"]["rotation_deg"] = 5 + seq / 10
                socket.send_text(json.dumps({"seq": seq, "document": chain}))
            flooding.set()
            while socket.receive_json()["seq"] != 49:
                pass
            order.append("flood answered")

    thread = threading.Thread(target=flood)
    thread.start()
    assert flooding.wait(timeout=60)
    with client.websocket_connect("/api/live", headers=HOST) as socket:
        for seq in range(3):
            socket.send_text(json.dumps({"seq": seq, "document": two_parts()}))
            assert socket.receive_json()["connections"][0]["state"] == "ok"
        order.append("other tab answered")
        assert client.get("/api/session").status_code == 200
        order.append("session answered")
    thread.join(timeout=120)
    # the flood still had whole checks of 150 connections to run when the other tab had all its answers
    assert order == ["other tab answered", "session answered", "flood answered"]


def test_a_page_that_goes_away_mid_check_ends_quietly(client, chain, two_parts):
    with client.websocket_connect("/api/live", headers=HOST) as socket:
        socket.send_text(json.dumps({"seq": 1, "document": chain}))
    with client.websocket_connect("/api/live", headers=HOST) as socket:  # the server still answers
        socket.send_text(json.dumps({"seq": 2, "document": two_parts()}))
        assert socket.receive_json()["seq"] == 2


def test_checks_run_in_worker_processes():
    pool = websocket.start_workers()
    import concurrent.futures

    assert isinstance(pool, concurrent.futures.ProcessPoolExecutor)
    reply = json.loads(pool.submit(websocket.answer_text, json.dumps({"seq": 5, "document": {}}), 2).result(timeout=120))
    assert reply["seq"] == 5 and reply["skipped"] == 2 and "missing key 'format'" in reply["error"]
