"""What keeps a local designer local: known hosts only, same-origin WebSockets, strict page headers.

The server binds to 127.0.0.1 by default, but any web page open in the same
browser could still send it requests. So:

- a request whose ``Host`` is not one of the server's own names is refused
  (a rebinding attack reaches the server under a foreign name); the header is
  parsed strictly (``127.0.0.1:8822@evil.com`` is no host of ours);
- a WebSocket opened from another origin is refused (browsers do not apply
  CORS to WebSockets), and so is a request that changes something (POST, PUT,
  DELETE, PATCH) sent by a page of another origin (its ``Origin`` header, or
  ``Sec-Fetch-Site: cross-site``): the JSON content type already makes the
  browser ask first, this does not rest on it alone;
- JSON and upload endpoints take only content types that a cross-site form
  cannot send without the browser asking first (see :mod:`chacra.server.limits`);
- pages are served with a content security policy that allows nothing from
  elsewhere (the designer needs no network).
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable
from urllib.parse import urlsplit

from starlette.types import ASGIApp, Message, Receive, Scope, Send

__all__ = ["LocalOnly", "LOOPBACK_HOSTS", "CONTENT_SECURITY_POLICY", "host_name", "same_origin"]

LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "::1")

CONTENT_SECURITY_POLICY = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
                           "img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; "
                           "base-uri 'none'; form-action 'none'; frame-ancestors 'none'")

_HEADERS = [
    (b"content-security-policy", CONTENT_SECURITY_POLICY.encode()),
    (b"x-content-type-options", b"nosniff"),
    (b"referrer-policy", b"no-referrer"),
    (b"x-frame-options", b"DENY"),
    (b"cross-origin-opener-policy", b"same-origin"),
    (b"cross-origin-resource-policy", b"same-origin"),
]


#: A ``Host`` header: a name or an IPv4 address, or an IPv6 address in brackets, then an optional port.
_HOST = re.compile(r"(?:\[(?P<ip6>[0-9a-f:.]+)\]|(?P<name>[a-z0-9](?:[a-z0-9.-]{0,252}[a-z0-9])?))(?::(?P<port>[0-9]{1,5}))?")
#: Methods that change something: a page of another origin may not send them.
_CHANGING = {"POST", "PUT", "DELETE", "PATCH"}


def host_name(value: str) -> str | None:
    """The name part of a ``Host`` header (``[::1]:8765`` -> ``::1``), or None when it is not a plain host[:port]."""
    found = _HOST.fullmatch(value.strip().lower())
    if found is None or (found.group("port") is not None and int(found.group("port")) > 65535):
        return None
    return found.group("ip6") or found.group("name")


def same_origin(origin: str, host: str) -> bool:
    """Whether an ``Origin`` header names this server (the address the ``Host`` header gives)."""
    try:
        parts = urlsplit(origin.strip())
    except ValueError:
        return False
    return parts.scheme in ("http", "https") and parts.netloc.lower() == host.strip().lower() and not parts.path


class LocalOnly:
    """ASGI middleware: refuse foreign hosts and cross-origin WebSockets; add the security headers.

    Parameters
    ----------
    hosts : iterable of str or None
        The host names the server answers to; None answers to any (when bound to
        a public address on purpose with ``--host``).
    """

    def __init__(self, app: ASGIApp, hosts: Iterable[str] | None = LOOPBACK_HOSTS) -> None:
        self.app = app
        self.hosts = None if hosts is None else {h.lower().strip("[]") for h in hosts}

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] not in ("http", "websocket"):
            await self.app(scope, receive, send)
            return
        headers = {key.decode("latin-1").lower(): value.decode("latin-1") for key, value in scope["headers"]}
        host = headers.get("host", "")
        name = host_name(host)
        if name is None or (self.hosts is not None and name not in self.hosts):
            await self._refuse(scope, receive, send, 421, "unknown host: the designer answers only on its own address")
            return
        origin = headers.get("origin")
        if scope["type"] == "websocket":
            if origin is not None and not same_origin(origin, host):
                await self._refuse(scope, receive, send, 403, "cross-origin WebSocket refused")
                return
            await self.app(scope, receive, send)
            return
        if scope.get("method", "GET").upper() in _CHANGING and (
                (origin is not None and not same_origin(origin, host))
                or headers.get("sec-fetch-site", "").strip().lower() == "cross-site"):
            await self._refuse(scope, receive, send, 403,
                               "cross-origin request refused: only the designer's own page may change things")
            return

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                message = dict(message)
                message["headers"] = list(message.get("headers", [])) + _HEADERS
            await send(message)

        await self.app(scope, receive, send_with_headers)

    @staticmethod
    async def _refuse(scope: Scope, receive: Receive, send: Send, status: int, reason: str) -> None:
        if scope["type"] == "websocket":
            await receive()  # websocket.connect
            await send({"type": "websocket.close", "code": 1008, "reason": reason})
            return
        body = json.dumps({"error": reason, "kind": "refused"}).encode()
        await send({"type": "http.response.start", "status": status,
                    "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode())]
                    + _HEADERS})
        await send({"type": "http.response.body", "body": body})
