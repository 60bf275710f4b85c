"""Answers of the API: JSON, and every error as one line the page shows (never a traceback)."""

from __future__ import annotations

import functools
import logging
from collections.abc import Awaitable, Callable
from typing import Any

from starlette.requests import Request
from starlette.responses import JSONResponse, Response

from chacra.app.designer import ExportUnavailable
from chacra.errors import ChacraError, DesignError, FormatError
from chacra.wording import phrase
from chacra.server.limits import TooLarge, UnsupportedType

__all__ = ["api", "error_body", "error_response", "json_response", "NotFound", "Conflict", "download"]

log = logging.getLogger("chacra.server")


class NotFound(Exception):
    """Something the request names that does not exist (404)."""


class Conflict(Exception):
    """A save over a project changed elsewhere since the page read it (409)."""

    def __init__(self, message: str, revision: str | None) -> None:
        self.revision = revision
        super().__init__(message)


def json_response(content: Any, status: int = 200) -> JSONResponse:
    return JSONResponse(content, status_code=status, headers={"Cache-Control": "no-store"})


def error_body(error: BaseException) -> tuple[int, dict[str, Any]]:
    """The status and JSON body of an error; unexpected errors are logged and named, not shown."""
    if isinstance(error, FormatError):
        return 400, {"error": str(error), "kind": "format", "source": error.source, "path": error.path,
                     "reason": error.reason}
    if isinstance(error, DesignError):
        # the page names its own controls, not the command line's flags (chacra.wording)
        return 422, {"error": error.in_terms("page"), "kind": "design", "parent": error.parent,
                     "child": error.child, "reason": phrase(error.reason, "page"), "hint": phrase(error.hint, "page")}
    if isinstance(error, ExportUnavailable):
        return 501, {"error": str(error), "kind": "unavailable"}
    if isinstance(error, ChacraError):
        return 422, {"error": str(error), "kind": "failed"}
    if isinstance(error, TooLarge):
        return 413, {"error": str(error), "kind": "too-large"}
    if isinstance(error, UnsupportedType):
        return 415, {"error": str(error), "kind": "unsupported-type"}
    if isinstance(error, NotFound):
        return 404, {"error": str(error), "kind": "not-found"}
    if isinstance(error, Conflict):
        return 409, {"error": str(error), "kind": "conflict", "revision": error.revision}
    log.error("unexpected error", exc_info=error)
    return 500, {"error": f"internal error ({type(error).__name__}); the server log has the details",
                 "kind": "internal"}


def error_response(error: BaseException) -> JSONResponse:
    status, body = error_body(error)
    return json_response(body, status)


def api(endpoint: Callable[[Request], Awaitable[Response]]) -> Callable[[Request], Awaitable[Response]]:
    """Wrap an endpoint so that every error it raises becomes a JSON answer with the right status."""

    @functools.wraps(endpoint)
    async def wrapped(request: Request) -> Response:
        try:
            return await endpoint(request)
        except Exception as error:  # noqa: BLE001 - the page gets one line, the log the traceback
            return error_response(error)

    return wrapped


def download(data: bytes, filename: str, media_type: str) -> Response:
    """A file for the browser to save."""
    safe = "".join(ch for ch in filename if ch.isalnum() or ch in "-_.") or "download"
    return Response(data, media_type=media_type,
                    headers={"Content-Disposition": f'attachment; filename="{safe}"', "Cache-Control": "no-store"})
