"""How long the server waits for a slow client, and how many it serves at once.

uvicorn times out an idle kept-alive connection but not one that sends its
request headers slowly (or not at all): :func:`timed_protocol` adds that. A
body that trickles in is timed out by :func:`chacra.server.limits.read_body`.
:func:`uvicorn_options` gathers what ``chacra serve`` gives uvicorn.
"""

from __future__ import annotations

import time
from typing import Any

__all__ = ["HEADER_TIMEOUT_SECONDS", "BODY_TIMEOUT_SECONDS", "KEEP_ALIVE_SECONDS", "MAX_HEADER_BYTES",
           "MAX_CONNECTIONS", "timed_protocol", "uvicorn_options"]

#: A connection that has not sent its complete request headers within this time is closed.
HEADER_TIMEOUT_SECONDS = 10.0
#: A request body that has not arrived whole within this time is refused (408).
BODY_TIMEOUT_SECONDS = 30.0
#: An idle kept-alive connection is closed after this time.
KEEP_ALIVE_SECONDS = 5
#: Largest request head (the request line and the headers) with uvicorn's h11 parser.
MAX_HEADER_BYTES = 64 * 1024
#: Most connections and tasks at once; more are answered 503 (a browser opens a few per tab).
MAX_CONNECTIONS = 200


def timed_protocol(base: type) -> type:
    """``base`` (a uvicorn HTTP protocol class) that closes a connection whose request headers are too slow.

    A request in progress, or a connection handed over to the WebSocket
    protocol, is left alone: the body timeout and the WebSocket pings govern them.
    """

    class Timed(base):
        header_timeout = HEADER_TIMEOUT_SECONDS

        def connection_made(self, transport) -> None:
            super().connection_made(transport)
            self._waiting_since = time.monotonic()
            self._schedule()

        def _schedule(self) -> None:
            self._header_timer = self.loop.call_later(min(self.header_timeout, 1.0), self._check_headers)

        def _check_headers(self) -> None:
            transport = self.transport
            if transport.is_closing() or transport.get_protocol() is not self:
                return
            cycle = getattr(self, "cycle", None)
            if cycle is not None and not cycle.response_complete:
                self._waiting_since = time.monotonic()  # a request is being answered
            elif time.monotonic() - self._waiting_since > self.header_timeout:
                transport.close()
                return
            self._schedule()

        def connection_lost(self, exc) -> None:
            timer = getattr(self, "_header_timer", None)
            if timer is not None:
                timer.cancel()
            super().connection_lost(exc)

    Timed.__name__ = Timed.__qualname__ = f"Timed{base.__name__}"
    return Timed


def uvicorn_options(ws_max_size: int) -> dict[str, Any]:
    """The keyword arguments of :class:`uvicorn.Config` for the designer (log, limits, timeouts)."""
    from uvicorn.protocols.http.auto import AutoHTTPProtocol

    return {"log_level": "warning", "ws_max_size": ws_max_size, "ws_per_message_deflate": False,
            "lifespan": "off", "access_log": False, "http": timed_protocol(AutoHTTPProtocol),
            "timeout_keep_alive": KEEP_ALIVE_SECONDS, "h11_max_incomplete_event_size": MAX_HEADER_BYTES,
            "limit_concurrency": MAX_CONNECTIONS, "ws_ping_interval": 20.0, "ws_ping_timeout": 20.0}
