"""Answers of the API: JSON, and every error as one line the page shows (never a traceback)."""

from __future__ import annotations

import functools
import json
import logging
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import Any

from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from chacra.app.designer import ExportUnavailable
from chacra.errors import ChacraError, DesignError, FormatError
from chacra.fabrication.errors import UnbuildableError
from chacra.wording import phrase
from chacra.server.limits import TooLarge, TooSlow, UnsupportedType

__all__ = ["api", "error_body", "error_response", "json_response", "NotFound", "Conflict", "download", "Guard",
           "internal_message", "JSONAnswer"]

log = logging.getLogger("chacra.server")


class NotFound(Exception):
    """Something the request names that does not exist (404)."""


class Conflict(Exception):
    """A save over a project changed elsewhere since the page read it (409)."""

    def __init__(self, message: str, revision: str | None) -> None:
        self.revision = revision
        super().__init__(message)


class JSONAnswer(JSONResponse):
    """A JSON response that can always be encoded: text that is not UTF-8 (a lone surrogate) is escaped."""

    def render(self, content: Any) -> bytes:
        try:
            return super().render(content)
        except UnicodeEncodeError:  # \ud800 cannot be UTF-8, but JSON can escape it
            return json.dumps(content, ensure_ascii=True, allow_nan=False, separators=(",", ":")).encode("ascii")


def json_response(content: Any, status: int = 200) -> JSONResponse:
    return JSONAnswer(content, status_code=status, headers={"Cache-Control": "no-store"})


def internal_message(step: str, error: BaseException) -> str:
    """``internal error in STEP: TYPE; please report`` (the details go to the log, not to the page)."""
    return f"internal error in {step}: {type(error).__name__}; please report"


#: The body of the last resort, when even describing an error failed.
_LAST_RESORT = json.dumps({"error": "internal error; please report", "kind": "internal"}).encode()


def error_body(error: BaseException, step: str = "the server") -> tuple[int, dict[str, Any]]:
    """The status and JSON body of an error; unexpected errors are logged and named, not shown."""
    if isinstance(error, FormatError):
        return 400, {"error": str(error), "kind": "format", "source": error.source, "path": error.path,
                     "reason": error.reason}
    if isinstance(error, DesignError):
        # the page names its own controls, not the command line's flags (chacra.wording)
        return 422, {"error": error.in_terms("page"), "kind": "design", "parent": error.parent,
                     "child": error.child, "reason": phrase(error.reason, "page"), "hint": phrase(error.hint, "page")}
    if isinstance(error, UnbuildableError):
        # the command line's refusal (chacra export without --allow-unbuildable), in the page's words
        return 422, {"error": error.in_terms("page"), "kind": "unbuildable",
                     "problems": [problem.describe("page") for problem in error.problems]}
    if isinstance(error, ExportUnavailable):
        return 501, {"error": str(error), "kind": "unavailable"}
    if isinstance(error, ChacraError):
        return 422, {"error": str(error), "kind": "failed"}
    if isinstance(error, TooLarge):
        return 413, {"error": str(error), "kind": "too-large"}
    if isinstance(error, TooSlow):
        return 408, {"error": str(error), "kind": "too-slow"}
    if isinstance(error, UnsupportedType):
        return 415, {"error": str(error), "kind": "unsupported-type"}
    if isinstance(error, NotFound):
        return 404, {"error": str(error), "kind": "not-found"}
    if isinstance(error, Conflict):
        return 409, {"error": str(error), "kind": "conflict", "revision": error.revision}
    if isinstance(error, OSError) and error.filename:  # the disk: full, read-only, a folder in the way
        log.warning("cannot write %s: %s", error.filename, error)
        return 507, {"error": f"cannot save {Path(str(error.filename)).name}: {error.strerror or error}",
                     "kind": "storage"}
    log.error("unexpected error in %s", step, exc_info=error)
    return 500, {"error": internal_message(step, error), "kind": "internal"}


def error_response(error: BaseException, step: str = "the server") -> Response:
    """The JSON answer of an error; never fails (a last-resort body when describing the error fails)."""
    try:
        status, body = error_body(error, step)
        return json_response(body, status)
    except Exception:  # the error handler itself must not fail
        log.exception("cannot describe an error in %s", step)
        return Response(_LAST_RESORT, status_code=500, media_type="application/json")


def api(endpoint: Callable[[Request], Awaitable[Response]]) -> Callable[[Request], Awaitable[Response]]:
    """Wrap an endpoint so that every error it raises becomes a JSON answer with the right status."""

    step = endpoint.__name__.replace("_", " ")

    @functools.wraps(endpoint)
    async def wrapped(request: Request) -> Response:
        try:
            return await endpoint(request)
        except Exception as error:  # noqa: BLE001 - the page gets one line, the log the traceback
            return error_response(error, step)

    return wrapped


class Guard:
    """ASGI middleware, outermost: any exception that escapes a route becomes a JSON 500, never a text page.

    Once an answer has started only the log can be told (the status is sent already).
    """

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def watched(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, watched)
        except Exception as error:  # the last line of defence
            log.error("unexpected error in %s %s", scope.get("method"), scope.get("path"), exc_info=error)
            if started:
                return
            step = f"{scope.get('method', '')} {str(scope.get('path', ''))[:80]}".strip()
            body = json.dumps({"error": internal_message(step, error), "kind": "internal"}, ensure_ascii=True).encode()
            await send({"type": "http.response.start", "status": 500,
                        "headers": [(b"content-type", b"application/json"), (b"content-length", str(len(body)).encode()),
                                    (b"cache-control", b"no-store")]})
            await send({"type": "http.response.body", "body": body})


def download(data: bytes, filename: str, media_type: str) -> Response:
    """A file for the browser to save."""
    safe = "".join(ch for ch in filename if ch.isalnum() or ch in "-_.") or "download"
    return Response(data, media_type=media_type,
                    headers={"Content-Disposition": f'attachment; filename="{safe}"', "Cache-Control": "no-store"})
