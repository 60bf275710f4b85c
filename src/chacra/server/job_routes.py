"""Routes of the background jobs: exports with progress and cancel, each output downloaded on its own.

    POST   /api/jobs/export       {"mechanism": {...}, "outputs": ["svg", "gif", "cutsheets"], "settings": {...},
                                   "allow_unbuildable": false}
                                  422 {"kind": "unbuildable", "error": ..., "problems": [...]} when the mechanism
                                  file or the cut sheets are asked for parts that fail the fabrication check
                                  (as ``chacra export`` refuses them), unless ``allow_unbuildable``
    GET    /api/jobs/{id}         state, progress, message, outputs (made, or why not)
    DELETE /api/jobs/{id}         cancel
    GET    /api/jobs/{id}/outputs/{index}   the bytes of one output that was made
"""

from __future__ import annotations

from starlette.concurrency import run_in_threadpool
from starlette.requests import Request
from starlette.responses import Response
from starlette.routing import Route

from chacra.app.designer import parse_mechanism_document
from chacra.app.designer.exports import EXPORT_NAMES, export_work, refuse_unbuildable
from chacra.app.jobs import JobBoard
from chacra.errors import FormatError
from chacra.server.documents import document_of, export_request
from chacra.server.limits import read_json
from chacra.server.responses import NotFound, api, download, json_response

__all__ = ["BOARD", "routes"]

#: The jobs of this server process.
BOARD = JobBoard()


def _job(request: Request):
    job = BOARD.get(request.path_params["job"])
    if job is None:
        raise NotFound(f"no job '{request.path_params['job']}' (finished jobs are kept for a while only)")
    return job


@api
async def start_export(request: Request) -> Response:
    body = await read_json(request)
    outputs = body.get("outputs")
    if not isinstance(outputs, list) or not all(isinstance(kind, str) for kind in outputs):
        raise FormatError("request", "outputs", f"expected a list of outputs from {', '.join(EXPORT_NAMES)}")
    settings, allow = export_request(body)
    mechanism = await run_in_threadpool(parse_mechanism_document, document_of(body, "mechanism"), "<mechanism>")
    work = export_work(mechanism, outputs, settings, allow)  # checks the outputs' names first
    await run_in_threadpool(refuse_unbuildable, mechanism, outputs, settings, allow)
    label = " and ".join(EXPORT_NAMES[kind] for kind in outputs)
    return json_response(BOARD.start("export", label, work).view(), 202)


@api
async def job_state(request: Request) -> Response:
    return json_response(_job(request).view())


@api
async def cancel_job(request: Request) -> Response:
    job = _job(request)
    job.cancel()
    return json_response(job.view())


@api
async def job_output(request: Request) -> Response:
    job = _job(request)
    try:
        output = job.outputs[int(request.path_params["index"])]
    except (ValueError, IndexError):
        raise NotFound(f"job {job.id} has no output {request.path_params['index']}") from None
    if not output.ok:
        raise NotFound(f"{output.name} was not made: {output.error}")
    return download(output.data, output.filename, output.media_type)


routes = [
    Route("/api/jobs/export", start_export, methods=["POST"]),
    Route("/api/jobs/{job}", job_state, methods=["GET"]),
    Route("/api/jobs/{job}", cancel_job, methods=["DELETE"]),
    Route("/api/jobs/{job}/outputs/{index}", job_output, methods=["GET"]),
]
