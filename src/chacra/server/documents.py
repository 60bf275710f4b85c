"""Routes for the page's document: check it, open and download files, import SVG, brush regions, examples."""

from __future__ import annotations

import re
from typing import Any

from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import Response
from starlette.routing import Route

from chacra.app.designer import brush_region, check_document, example_view, file_bytes, gallery, open_file, parts_from_svg
from chacra.errors import FormatError
from chacra.server.limits import MAX_UPLOAD_BYTES, read_body, read_json
from chacra.server.projects import slug
from chacra.server.responses import api, download, json_response

__all__ = ["routes", "source_name", "document_of", "export_request"]

_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


def source_name(value: Any, default: str = "<document>") -> str:
    """A name to use in messages (never as a path): printable, at most 120 characters."""
    if not isinstance(value, str) or not value.strip():
        return default
    value = value.encode("utf-8", "replace").decode("utf-8")  # a lone surrogate becomes '?'
    return _CONTROL.sub("", value).strip()[:120] or default


def export_request(body: dict[str, Any]) -> tuple[dict[str, Any] | None, bool]:
    """An export request's fabrication ``settings`` (an object, or None) and its ``allow_unbuildable`` flag."""
    settings = body.get("settings")
    if settings is not None and not isinstance(settings, dict):
        raise FormatError("request", "settings", "expected an object")
    allow = body.get("allow_unbuildable", False)
    if not isinstance(allow, bool):
        raise FormatError("request", "allow_unbuildable", "expected true or false")
    return settings, allow


def document_of(body: dict[str, Any], key: str = "document") -> dict[str, Any]:
    value = body.get(key)
    if not isinstance(value, dict):
        raise FormatError("request", key, "expected the document, a JSON object" if key in body else f"missing key '{key}'")
    return value


@api
async def check(request: Request) -> Response:
    body = await read_json(request)
    view = await run_in_threadpool(check_document, document_of(body), source_name(body.get("source")))
    return json_response(view)


@api
async def open_upload(request: Request) -> Response:
    source = source_name(request.query_params.get("name"), "upload.chacra.json")
    data = await read_body(request, MAX_UPLOAD_BYTES)
    return json_response(await run_in_threadpool(open_file, data, source))


@api
async def download_document(request: Request) -> Response:
    body = await read_json(request)
    document = document_of(body)
    data = await run_in_threadpool(file_bytes, document, source_name(body.get("source")))
    name = document.get("name") if isinstance(document.get("name"), str) else "character"
    return download(data, f"{slug(name)}.chacra.json", "application/json")


@api
async def import_svg(request: Request) -> Response:
    source = source_name(request.query_params.get("name"), "drawing.svg")
    data = await read_body(request, MAX_UPLOAD_BYTES)
    return json_response(await run_in_threadpool(parts_from_svg, data, source))


@api
async def brush(request: Request) -> Response:
    body = await read_json(request)
    view = await run_in_threadpool(brush_region, document_of(body), body.get("parent"), body.get("child"),
                                   body.get("side"), body.get("stroke"), body.get("radius"),
                                   bool(body.get("erase", False)), source_name(body.get("source")))
    return json_response(view)


@api
async def examples(request: Request) -> Response:
    return json_response(await run_in_threadpool(gallery))


@api
async def one_example(request: Request) -> Response:
    return json_response(await run_in_threadpool(example_view, request.path_params["name"]))


routes = [
    Route("/api/check", check, methods=["POST"]),
    Route("/api/open", open_upload, methods=["POST"]),
    Route("/api/download", download_document, methods=["POST"]),
    Route("/api/import/svg", import_svg, methods=["POST"]),
    Route("/api/brush", brush, methods=["POST"]),
    Route("/api/examples", examples, methods=["GET"]),
    Route("/api/examples/{name}", one_example, methods=["GET"]),
]
