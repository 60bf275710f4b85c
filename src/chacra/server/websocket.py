"""Live feedback while dragging: the page sends its document, the server answers for every connection.

Protocol (JSON text messages)::

    page   -> {"seq": 12, "document": {...}}          the document as it is under the mouse
    server -> {"seq": 12, "connections": [...]}       one fast feasibility answer per connection
    server -> {"seq": 12, "error": "SOURCE: PATH: REASON"}   when the document is invalid

The page keeps at most one message in flight and sends the newest state when
the answer comes. The server does not trust it to: each connection keeps only
the newest message that waits for an answer (a flood of drags is coalesced:
the older ones are dropped unanswered and the answer says how many in
``skipped``), and the checks run in :data:`LIVE_WORKERS` worker processes,
never on the event loop, at most one at a time per connection. A check of a
large document holds Python's lock for hundreds of milliseconds; in a worker
process it cannot hold up the event loop, so one tab that floods cannot hold
up the other tabs nor the HTTP routes. Where no process can be started the
checks run in worker threads. Each tab has its own connection and nothing is
shared between them.
"""

from __future__ import annotations

import asyncio
import atexit
import concurrent.futures
import contextlib
import os
import json
import logging
import multiprocessing
import threading
import time
from concurrent.futures.process import BrokenProcessPool
from typing import Any

import anyio
from starlette.routing import WebSocketRoute
from starlette.websockets import WebSocket, WebSocketDisconnect, WebSocketState

from chacra.app.designer import connection_feedback
from chacra.app.designer.documents import checked_draft
from chacra.errors import FormatError
from chacra.server.limits import MAX_WS_MESSAGE_BYTES, parse_json_object
from chacra.server.responses import error_body

__all__ = ["routes", "answer", "answer_text", "LIVE_WORKERS", "start_workers", "stop_workers"]

log = logging.getLogger("chacra.server")

#: Worker processes of the live checks: most checks running at once, over every connection.
LIVE_WORKERS = 2
#: How much lower the workers' scheduling priority is than the server's (``os.nice``).
WORKER_NICENESS = 5
_pool: concurrent.futures.Executor | None = None
_pool_lock = threading.Lock()
#: The warm-up of each worker process: until they are done, checks run in threads (no wait for the start).
_warming: list[concurrent.futures.Future] = []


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


def answer_text(text: str | bytes, skipped: int = 0) -> str:
    """The answer to one message as JSON text (made in the worker thread too: large answers take time)."""
    reply = answer(text)
    if skipped:
        reply["skipped"] = skipped
    return json.dumps(reply)


_watching = False


def _warm() -> None:
    """Import what a check needs, once per worker process, before the first message comes.

    The worker also watches the server: when the server process ends, however it ends (killed
    included), the worker ends too instead of living on, orphaned. It runs at a lower priority
    than the server, so that the event loop gets the CPU first when checks keep the cores busy.
    """
    global _watching
    import chacra.app.designer  # noqa: F401

    parent = multiprocessing.parent_process()
    if parent is not None and not _watching:
        _watching = True
        with contextlib.suppress(OSError, AttributeError):
            os.nice(WORKER_NICENESS)  # the server's own process answers first: a flood cannot starve it of CPU
        threading.Thread(target=_exit_with, args=(parent.sentinel,), daemon=True, name="chacra-parent").start()


def _exit_with(sentinel: int) -> None:
    import multiprocessing.connection

    multiprocessing.connection.wait([sentinel])
    os._exit(0)


def start_workers() -> concurrent.futures.Executor:
    """The pool of live checks, started when first needed (``chacra serve`` starts it before serving)."""
    global _pool
    with _pool_lock:
        if _pool is None:
            try:
                _pool = concurrent.futures.ProcessPoolExecutor(
                    LIVE_WORKERS, mp_context=multiprocessing.get_context("spawn"), initializer=_warm)
                _warming[:] = [_pool.submit(_warm) for _ in range(LIVE_WORKERS)]
            except (OSError, ImportError, NotImplementedError, ValueError):  # no processes here: threads
                log.warning("live checks run in threads: no worker process could be started", exc_info=True)
                _pool = concurrent.futures.ThreadPoolExecutor(LIVE_WORKERS, thread_name_prefix="chacra-live")
        return _pool


@atexit.register
def stop_workers() -> None:
    """Stop the worker processes (the next check starts them again); also run at exit."""
    global _pool
    with _pool_lock:
        pool, _pool = _pool, None
    if pool is not None:  # waits for the checks running (a fraction of a second), so that no worker outlives us
        pool.shutdown(wait=True, cancel_futures=True)


def _broken(pool: concurrent.futures.Executor) -> None:
    """Forget a pool whose worker died (killed, out of memory): the next check starts a new one."""
    global _pool
    with _pool_lock:
        if _pool is pool:
            _pool = None
    pool.shutdown(wait=False, cancel_futures=True)


async def _check(text: str | bytes, dropped: int) -> str:
    """The answer text, made in a worker process (in a thread while the processes start)."""
    pool = start_workers()
    if not all(future.done() for future in list(_warming)):
        return await anyio.to_thread.run_sync(answer_text, text, dropped, abandon_on_cancel=True)
    try:
        return await asyncio.get_running_loop().run_in_executor(pool, answer_text, text, dropped)
    except BrokenProcessPool:
        log.error("a live check worker died; starting new ones")
        _broken(pool)
        return json.dumps({"seq": None, "error": "internal error in live check: the worker stopped; please report",
                           "kind": "internal"})


class _Mailbox:
    """The newest message of one connection that waits for an answer (older ones are dropped)."""

    def __init__(self) -> None:
        self.message: str | bytes | None = None
        self.dropped = 0
        self.arrived = anyio.Event()
        self.closed = False

    def put(self, message: str | bytes) -> None:
        if self.message is not None:
            self.dropped += 1
        self.message = message
        self.arrived.set()

    def close(self) -> None:
        self.closed = True
        self.arrived.set()

    async def take(self) -> tuple[str | bytes, int] | None:
        while self.message is None:
            if self.closed:
                return None
            await self.arrived.wait()
            self.arrived = anyio.Event()
        message, dropped = self.message, self.dropped
        self.message, self.dropped = None, 0
        return message, dropped


async def _receive(websocket: WebSocket, mailbox: _Mailbox) -> None:
    try:
        while True:
            message = await websocket.receive()
            if message["type"] == "websocket.disconnect":
                return
            text = message.get("text")
            mailbox.put(text if text is not None else message.get("bytes") or b"")
    except (WebSocketDisconnect, RuntimeError):
        return
    finally:
        mailbox.close()


async def _answer(websocket: WebSocket, mailbox: _Mailbox) -> None:
    while (taken := await mailbox.take()) is not None:
        text, dropped = taken
        reply = await _check(text, dropped)
        if websocket.client_state != WebSocketState.CONNECTED:
            return
        try:
            await websocket.send_text(reply)
        except (WebSocketDisconnect, RuntimeError, OSError):  # the page went away meanwhile
            return


async def live(websocket: WebSocket) -> None:
    start_workers()  # a page opens its socket on load: the workers are ready by its first drag
    await websocket.accept()
    mailbox = _Mailbox()
    try:
        async with anyio.create_task_group() as tasks:
            tasks.start_soon(_answer, websocket, mailbox)
            await _receive(websocket, mailbox)
            tasks.cancel_scope.cancel()  # the page has gone: its pending check is not needed
    except (WebSocketDisconnect, RuntimeError, OSError):
        return
    except Exception:  # the socket's task must end quietly; the log keeps the details
        log.exception("live feedback failed")


routes = [WebSocketRoute("/api/live", live)]
