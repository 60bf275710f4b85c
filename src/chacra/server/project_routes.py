"""Routes of the projects folder: list, open, save (autosave), create, delete."""

from __future__ import annotations

from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import Response
from starlette.routing import Route

from chacra.app.designer import file_bytes, open_file
from chacra.errors import FormatError
from chacra.server.documents import document_of
from chacra.server.limits import read_json
from chacra.server.projects import SUFFIX, ProjectStore, slug
from chacra.server.responses import api, json_response

__all__ = ["routes", "project_view"]


def _store(request: Request) -> ProjectStore:
    return request.app.state.projects


def project_view(store: ProjectStore, name: str) -> dict:
    """Project ``name`` as the page opens it: the checked document and its revision."""
    data, revision = store.read(name)
    view = open_file(data, f"{name}{SUFFIX}")
    view["project"] = {"name": name, "revision": revision, "file": f"{name}{SUFFIX}"}
    return view


def _revision(value) -> str | None:
    if value is not None and not isinstance(value, str):
        raise FormatError("request", "base", "expected the revision string or null")
    return value


@api
async def list_projects(request: Request) -> Response:
    store = _store(request)
    projects = await run_in_threadpool(store.list)
    return json_response({"folder": str(store.folder), "projects": projects})


@api
async def read_project(request: Request) -> Response:
    store = _store(request)
    return json_response(await run_in_threadpool(project_view, store, request.path_params["name"]))


@api
async def save_project(request: Request) -> Response:
    store = _store(request)
    name = request.path_params["name"]
    store.path(name)  # refuse a bad name before reading anything
    body = await read_json(request)
    data = await run_in_threadpool(file_bytes, document_of(body), f"{name}{SUFFIX}")
    saved = await run_in_threadpool(store.write, name, data, _revision(body.get("base")), bool(body.get("force")))
    return json_response({"name": saved.name, "revision": saved.revision, "file": f"{saved.name}{SUFFIX}"})


@api
async def create_project(request: Request) -> Response:
    store = _store(request)
    body = await read_json(request)
    document = document_of(body)
    wanted = body.get("name")
    if not isinstance(wanted, str) or not wanted.strip():
        wanted = slug(document.get("name") if isinstance(document.get("name"), str) else "untitled")
    data = await run_in_threadpool(file_bytes, document, "<new project>")
    saved = await run_in_threadpool(store.create, wanted.strip(), data)
    return json_response({"name": saved.name, "revision": saved.revision, "file": f"{saved.name}{SUFFIX}"}, 201)


@api
async def delete_project(request: Request) -> Response:
    store = _store(request)
    await run_in_threadpool(store.delete, request.path_params["name"])
    return json_response({"deleted": request.path_params["name"]})


routes = [
    Route("/api/projects", list_projects, methods=["GET"]),
    Route("/api/projects", create_project, methods=["POST"]),
    Route("/api/projects/{name}", read_project, methods=["GET"]),
    Route("/api/projects/{name}", save_project, methods=["PUT"]),
    Route("/api/projects/{name}", delete_project, methods=["DELETE"]),
]
