"""Live feedback while dragging: the page sends its document, the server answers for every connection.

Protocol (JSON text messages)::

    page   -> {"seq": 12, "document": {...}}          the document as it is under the mouse
    server -> {"seq": 12, "connections": [...]}       one fast feasibility answer per connection
    server -> {"seq": 12, "error": "SOURCE: PATH: REASON"}   when the document is invalid

The page keeps at most one message in flight and sends the newest state when
the answer comes, so the server never falls behind the mouse. Each tab has its
own connection and nothing is shared between them.
"""

from __future__ import annotations

import json
import time
from typing import Any

from starlette.concurrency import run_in_threadpool
from starlette.routing import WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect

from chacra.app.designer import connection_feedback
from chacra.app.designer.documents import checked_draft
from chacra.errors import FormatError
from chacra.server.limits import MAX_WS_MESSAGE_BYTES, parse_json_object
from chacra.server.responses import error_body

__all__ = ["routes", "answer"]

#: Messages up to this size are answered on the event loop (a few milliseconds), larger ones in a worker thread.
_INLINE_BYTES = 64 * 1024


def answer(text: str | bytes) -> dict[str, Any]:
    """The answer to one message of the page."""
    started = time.perf_counter()
    seq = None
    try:
        if len(text) > MAX_WS_MESSAGE_BYTES:
            raise FormatError("message", "", f"larger than {MAX_WS_MESSAGE_BYTES // (1024 * 1024)} MB")
        message = parse_json_object(text, "message")
        seq = message.get("seq")
        if not isinstance(seq, int) or isinstance(seq, bool):
            seq = None
        document = message.get("document")
        if not isinstance(document, dict):
            raise FormatError("message", "document", "expected the document, a JSON object")
        source = message.get("source") if isinstance(message.get("source"), str) else "<document>"
        draft = checked_draft(document, source[:120], normalise=False)
        reply = {"seq": seq, "connections": connection_feedback(draft), "unconnected": list(draft.unconnected)}
    except Exception as error:  # noqa: BLE001 - the page shows one line; unexpected errors are logged
        _, body = error_body(error)
        reply = {"seq": seq, "error": body["error"], "kind": body["kind"]}
    reply["server_ms"] = round((time.perf_counter() - started) * 1000, 2)
    return reply


async def live(websocket: WebSocket) -> None:
    await websocket.accept()
    try:
        while True:
            message = await websocket.receive()
            if message["type"] == "websocket.disconnect":
                return
            text = message.get("text")
            if text is None:
                text = message.get("bytes") or b""
            # a drag's document is small and answered in a few milliseconds: answering it right here saves
            # the hop to a worker thread; a large one goes to a worker so that it never holds up other tabs
            reply = answer(text) if len(text) <= _INLINE_BYTES else await run_in_threadpool(answer, text)
            await websocket.send_text(json.dumps(reply))
    except WebSocketDisconnect:
        return


routes = [WebSocketRoute("/api/live", live)]
