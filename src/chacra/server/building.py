"""Routes that build and export: design + simulate, and the mechanism file, animations and cut sheets."""

from __future__ import annotations

from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import Response
from starlette.routing import Route

from chacra.app.designer import (
    BuildOptions,
    animation_gif,
    animation_svg,
    build,
    cut_sheets,
    mechanism_file,
    parse_mechanism_document,
    simulate_view,
)
from chacra.app.designer.exports import file_stem
from chacra.app.designer.options import options_table
from chacra.errors import FormatError
from chacra.server.documents import document_of, export_request, source_name
from chacra.server.limits import read_json
from chacra.server.responses import NotFound, api, download, json_response

__all__ = ["routes"]

_EXPORTS = {
    "mechanism": (lambda m, s: mechanism_file(m), ".mechanism.json", "application/json"),
    "svg": (lambda m, s: animation_svg(m), ".svg", "image/svg+xml"),
    "gif": (lambda m, s: animation_gif(m), ".gif", "image/gif"),
    "cutsheets": (cut_sheets, "-cut-sheets.zip", "application/zip"),
}
#: The exports that take ``allow_unbuildable`` (refused, as by the command line, for parts that cannot be cut).
_CHECKED = {"cutsheets": lambda m, s, allow: cut_sheets(m, s, allow)
}


@api
async def build_route(request: Request) -> Response:
    body = await read_json(request)
    # no options given: the build uses the ones the document keeps (designer.options)
    options = None if body.get("options") is None else BuildOptions.from_json(body["options"])
    result = await run_in_threadpool(build, document_of(body), source_name(body.get("source")), options)
    return json_response(result)


@api
async def simulate_route(request: Request) -> Response:
    body = await read_json(request)
    steps = body.get("steps", 360)
    if isinstance(steps, bool) or not isinstance(steps, int) or not 2 <= steps <= 3600:
        raise FormatError("request", "steps", "expected a whole number from 2 to 3600")
    mechanism = await run_in_threadpool(parse_mechanism_document, document_of(body, "mechanism"), "<mechanism>")
    return json_response(await run_in_threadpool(simulate_view, mechanism, steps))


@api
async def export_route(request: Request) -> Response:
    kind = request.path_params["kind"]
    if kind not in _EXPORTS:
        raise NotFound(f"no export named '{kind}'; choose one of {', '.join(_EXPORTS)}")
    body = await read_json(request)
    settings, allow = export_request(body)
    mechanism = await run_in_threadpool(parse_mechanism_document, document_of(body, "mechanism"), "<mechanism>")
    make, suffix, media_type = _EXPORTS[kind]
    if kind in _CHECKED:
        data = await run_in_threadpool(_CHECKED[kind], mechanism, settings, allow)
    else:
        data = await run_in_threadpool(make, mechanism, settings)
    return download(data, file_stem(mechanism) + suffix, media_type)


@api
async def options_route(request: Request) -> Response:
    return json_response({"options": options_table()})


routes = [
    Route("/api/options", options_route, methods=["GET"]),
    Route("/api/build", build_route, methods=["POST"]),
    Route("/api/simulate", simulate_route, methods=["POST"]),
    Route("/api/export/{kind}", export_route, methods=["POST"]),
]
