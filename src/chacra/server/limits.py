"""How much the server reads: request sizes, and reading request bodies within them."""

from __future__ import annotations

import json
from typing import Any

import anyio
from starlette.requests import Request

from chacra.errors import FormatError

__all__ = ["MAX_JSON_BYTES", "MAX_UPLOAD_BYTES", "MAX_WS_MESSAGE_BYTES", "TooLarge", "TooSlow", "UnsupportedType",
           "read_body", "read_json", "parse_json_object", "JSON_TYPES", "UPLOAD_TYPES"]

#: Largest JSON request (a document, a mechanism, a brush stroke).
MAX_JSON_BYTES = 4 * 1024 * 1024
#: Largest uploaded file (a character file, an SVG drawing).
MAX_UPLOAD_BYTES = 8 * 1024 * 1024
#: Largest WebSocket message (a document while dragging).
MAX_WS_MESSAGE_BYTES = 4 * 1024 * 1024

#: Content types of JSON requests: a cross-site form cannot send them without asking first (CORS).
JSON_TYPES = ("application/json",)
#: Content types of uploads.
UPLOAD_TYPES = ("application/json", "application/octet-stream", "image/svg+xml")


class TooLarge(Exception):
    """A request larger than its limit (answered with 413)."""

    def __init__(self, limit: int) -> None:
        self.limit = limit
        super().__init__(f"the request is larger than {_size(limit)}")


class TooSlow(Exception):
    """A request body that did not arrive in time (answered with 408)."""

    def __init__(self, seconds: float) -> None:
        self.seconds = seconds
        super().__init__(f"the request body did not arrive within {seconds:g} seconds")


class UnsupportedType(Exception):
    """A request body of a content type the endpoint does not take (answered with 415)."""

    def __init__(self, allowed: tuple[str, ...]) -> None:
        super().__init__(f"expected a request of type {' or '.join(allowed)}")


def _size(limit: int) -> str:
    return f"{limit // (1024 * 1024)} MB" if limit >= 1024 * 1024 else f"{limit // 1024} kB"


def _check_type(request: Request, allowed: tuple[str, ...]) -> None:
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind not in allowed:
        raise UnsupportedType(allowed)


async def read_body(request: Request, limit: int, allowed: tuple[str, ...] = UPLOAD_TYPES) -> bytes:
    """The request's body, refused (:class:`TooLarge`) as soon as it passes ``limit`` bytes.

    A body that has not arrived whole within ``BODY_TIMEOUT_SECONDS`` (:mod:`chacra.server.timeouts`) is
    refused too (:class:`TooSlow`).
    """
    _check_type(request, allowed)
    declared = request.headers.get("content-length")
    if declared is not None:
        try:
            if int(declared) > limit:
                raise TooLarge(limit)
        except ValueError:
            raise FormatError("request", "", "invalid Content-Length") from None
    from chacra.server import timeouts  # read at call time: tests shorten it

    chunks, size = [], 0
    try:
        with anyio.fail_after(timeouts.BODY_TIMEOUT_SECONDS):
            async for chunk in request.stream():
                size += len(chunk)
                if size > limit:
                    raise TooLarge(limit)
                chunks.append(chunk)
    except TimeoutError:
        raise TooSlow(timeouts.BODY_TIMEOUT_SECONDS) from None
    return b"".join(chunks)


def parse_json_object(data: bytes | str, source: str = "request") -> dict[str, Any]:
    """A JSON object, or a :class:`FormatError` saying why not."""
    if isinstance(data, (bytes, bytearray)):
        try:
            data = bytes(data).decode("utf-8-sig")
        except UnicodeDecodeError as error:
            raise FormatError(source, "", f"not UTF-8 text (invalid byte at position {error.start})") from None
    try:
        value = json.loads(data)
    except RecursionError:
        raise FormatError(source, "", "not valid JSON: nested too deeply") from None
    except json.JSONDecodeError as error:
        message = error.msg[:1].lower() + error.msg[1:]
        raise FormatError(source, "", f"not valid JSON: {message} at line {error.lineno}, column {error.colno}") from None
    except ValueError as error:
        raise FormatError(source, "", f"not valid JSON: {error}") from None
    if not isinstance(value, dict):
        raise FormatError(source, "", "expected a JSON object")
    return value


async def read_json(request: Request, limit: int = MAX_JSON_BYTES) -> dict[str, Any]:
    """The request's JSON object (of type ``application/json``, at most ``limit`` bytes)."""
    return parse_json_object(await read_body(request, limit, JSON_TYPES))
