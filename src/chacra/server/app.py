"""The designer's web application: the page, its API and its live WebSocket."""

from __future__ import annotations

import os
import threading
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.middleware import Middleware
from starlette.requests import Request
from starlette.responses import FileResponse, Response
from starlette.routing import Mount, Route
from starlette.staticfiles import StaticFiles

import chacra
from chacra.app.designer import MAX_PARTS, MAX_VERTICES, example_view
from chacra.errors import FormatError
from chacra.server import building, documents, job_routes, project_routes, websocket
from chacra.server.limits import MAX_JSON_BYTES, MAX_UPLOAD_BYTES, MAX_WS_MESSAGE_BYTES
from chacra.server.projects import ProjectStore
from chacra.server.responses import Guard, NotFound, api, json_response
from chacra.server.security import LOOPBACK_HOSTS, LocalOnly

__all__ = ["create_app", "Initial", "STATIC"]

#: The page's files, shipped inside the package (no build step).
STATIC = Path(chacra.__file__).resolve().parent / "static"


@dataclass(frozen=True)
class Initial:
    """What a new tab opens.

    Attributes
    ----------
    example : str
        A built-in example (when nothing else is given).
    project : str or None
        A project of the projects folder, read afresh for every new tab.
    view : dict or None
        A document read once at start-up (a file outside the projects folder).
    """

    example: str = "excavator"
    project: str | None = None
    view: dict[str, Any] | None = field(default=None)


class _Views:
    """What new tabs open, computed once per example and once per version of a project file.

    Checking and describing a document (its regions, the feasibility of every
    connection) takes milliseconds to seconds; every new tab asks for it, so the
    answer is kept until the project file's modification time or size changes.
    """

    def __init__(self) -> None:
        self._examples: dict[str, dict[str, Any]] = {}
        self._projects: dict[str, tuple[tuple[int, int], dict[str, Any]]] = {}
        self._lock = threading.Lock()

    def example(self, name: str) -> dict[str, Any]:
        with self._lock:
            view = self._examples.get(name)
        if view is None:
            view = dict(example_view(name), project=None)
            with self._lock:
                self._examples[name] = view
        return view

    def project(self, store: ProjectStore, name: str) -> dict[str, Any] | None:
        try:
            status = store.path(name).stat()
        except (OSError, FormatError):
            return None
        stamp = (status.st_mtime_ns, status.st_size)
        with self._lock:
            cached = self._projects.get(name)
        if cached is not None and cached[0] == stamp:
            return cached[1]
        try:
            view = project_routes.project_view(store, name)
        except NotFound:
            return None
        with self._lock:
            self._projects[name] = (stamp, view)
        return view


def _session(store: ProjectStore, initial: Initial, views: _Views) -> dict[str, Any]:
    opened: dict[str, Any] | None = None
    if initial.project is not None:
        opened = views.project(store, initial.project)
    if opened is None and initial.view is not None:
        opened = dict(initial.view, project=None)
    if opened is None:
        opened = views.example(initial.example)
    return {"initial": opened, "projects_folder": str(store.folder), "version": chacra.__version__,
            "limits": {"json_bytes": MAX_JSON_BYTES, "upload_bytes": MAX_UPLOAD_BYTES,
                       "ws_message_bytes": MAX_WS_MESSAGE_BYTES, "parts": MAX_PARTS, "vertices": MAX_VERTICES}}


def create_app(projects: str | os.PathLike = "chacra-projects", *, initial: Initial | None = None,
               hosts: Iterable[str] | None = LOOPBACK_HOSTS) -> Starlette:
    """The designer application.

    Parameters
    ----------
    projects : path
        The projects folder: the only place the server reads and writes files
        (created on the first save).
    initial : Initial
        What a new tab opens (default: the Excavator example).
    hosts : iterable of str or None
        Host names to answer to (default: the loopback names); None for any.
    """
    store = ProjectStore(projects)
    initial = initial or Initial()
    views = _Views()

    @api
    async def session(request: Request) -> Response:
        return json_response(await run_in_threadpool(_session, store, initial, views))

    async def index(request: Request) -> Response:
        return FileResponse(STATIC / "index.html", headers={"Cache-Control": "no-cache"})

    async def not_found(request: Request) -> Response:
        return json_response({"error": f"no such address: {request.url.path}", "kind": "not-found"}, 404)

    routes = [
        Route("/", index, methods=["GET"]),
        Route("/api/session", session, methods=["GET"]),
        *documents.routes,
        *building.routes,
        *job_routes.routes,
        *project_routes.routes,
        *websocket.routes,
        Mount("/static", app=StaticFiles(directory=STATIC), name="static"),
        Route("/api/{rest:path}", not_found, methods=["GET", "POST", "PUT", "DELETE"]),
    ]
    # Guard outermost: whatever escapes (a route, the static files, a middleware) is a JSON 500, not a text page
    app = Starlette(routes=routes, middleware=[Middleware(Guard), Middleware(LocalOnly, hosts=hosts)])
    app.state.projects = store
    app.state.initial = initial
    return app
