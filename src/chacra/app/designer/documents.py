"""Check the page's document and describe it for the page.

Every document the page sends is checked with :func:`~chacra.app.designer.drafts.parse_draft`
(the command line's reader, :func:`chacra.formats.parse_character`, underneath) and answered
with what the page shows beside it: the regions where each connection may attach (the
file's, or the default one) and whether each connection can reach pose b, and with which
connector (:func:`chacra.feasibility`, the fast check).
"""

from __future__ import annotations

import logging
from typing import Any

from shapely.geometry.base import BaseGeometry

from chacra.app.designer.drafts import EXTENSION, Draft, decode_json, draft_file_bytes, draft_from_file, parse_draft
from chacra.app.designer.options import defaults, read_options
from chacra.errors import FormatError
from chacra.model import Character, Connection
from chacra.synthesis.precheck import check_joint
from chacra.synthesis.regions import connection_regions
from chacra.wording import phrase

__all__ = ["MAX_PARTS", "MAX_VERTICES", "check_document", "connection_feedback", "empty_document", "file_bytes",
           "open_file", "document_view", "checked_draft"]

log = logging.getLogger(__name__)

#: Most parts a document may have.
MAX_PARTS = 200
#: Most vertices an outline or a region may have.
MAX_VERTICES = 5000
_DIGITS = 3


def empty_document(name: str = "Untitled") -> dict[str, Any]:
    """A new document with no part yet."""
    return {"format": "chacra-character", "version": 1, "name": name, "units": "mm", "root": None,
            "components": [], "connections": [], "poses": {"a": {}, "b": {}}}


def _check_size(document: dict[str, Any], source: str) -> None:
    """Refuse documents too large to edit live (before the reader walks them)."""
    components = document.get("components")
    if isinstance(components, list):
        if len(components) > MAX_PARTS:
            raise FormatError(source, "components", f"too many parts: {len(components)}, at most {MAX_PARTS}")
        for index, component in enumerate(components):
            outline = component.get("outline") if isinstance(component, dict) else None
            if isinstance(outline, list) and len(outline) > MAX_VERTICES:
                raise FormatError(source, f"components[{index}].outline",
                                  f"too many vertices: {len(outline)}, at most {MAX_VERTICES}")
    connections = document.get("connections")
    if isinstance(connections, list):
        if len(connections) > MAX_PARTS:
            raise FormatError(source, "connections", f"too many connections: {len(connections)}, at most {MAX_PARTS}")
        for index, connection in enumerate(connections):
            for key in ("parent_region", "child_region"):
                region = connection.get(key) if isinstance(connection, dict) else None
                if isinstance(region, list) and len(region) > MAX_VERTICES:
                    raise FormatError(source, f"connections[{index}].{key}",
                                      f"too many vertices: {len(region)}, at most {MAX_VERTICES}")


def checked_draft(document: dict[str, Any] | bytes | str, source: str, normalise: bool = True) -> Draft:
    """The draft in ``document``, checked with the command line's reader (see :func:`parse_draft`).

    Raises
    ------
    FormatError
        ``SOURCE: PATH: REASON`` for the first problem found.
    """
    document = decode_json(document, source)
    _check_size(document, source)
    return parse_draft(document, source, normalise)


def _rings(geometry: BaseGeometry) -> list[list[list[float]]]:
    """The outer rings of the polygons in ``geometry``, rounded, without the closing vertex."""
    if geometry is None or geometry.is_empty:
        return []
    polygons = getattr(geometry, "geoms", [geometry])
    rings = []
    for polygon in polygons:
        exterior = getattr(polygon, "exterior", None)
        if exterior is None or polygon.area <= 0:
            continue
        coordinates = list(exterior.coords)[:-1]
        rings.append([[round(x, _DIGITS), round(y, _DIGITS)] for x, y in coordinates])
    return rings


def _pair(whole: Character, connection: Connection) -> Character:
    """The two parts of one connection alone, the parent as a fixed root.

    The feasibility of a connection only depends on the relative motion of its
    two parts, so this answers for loose connections too (whose parent the
    root does not reach yet). The parent stays where it is in pose a in both
    poses; the child keeps its motion relative to the parent.
    """
    parent_a, parent_b = whole.transform(connection.parent, "a"), whole.transform(connection.parent, "b")
    child_a, child_b = whole.transform(connection.child, "a"), whole.transform(connection.child, "b")
    child_b_relative = parent_a.compose(parent_b.inverse()).compose(child_b)
    return Character(whole.name, connection.parent,
                     (whole.component(connection.parent), whole.component(connection.child)), (connection,),
                     {connection.parent: parent_a, connection.child: child_a},
                     {connection.parent: parent_a, connection.child: child_b_relative})


def _number(value: float | None, digits: int = 2) -> float | None:
    return None if value is None else round(float(value), digits)


def _feasibility(pair: Character, connection: Connection, options: dict[str, Any] | None = None) -> dict[str, Any]:
    """The shared check of one connection (:mod:`chacra.synthesis.precheck`), as the page shows it.

    ``state`` is ``"ok"``, ``"fail"`` or ``"unposed"``; Build refuses both of the
    last two, with the same words.
    """
    options = options or defaults()
    try:
        check = check_joint(pair, connection, seed=options.get("seed", 0),
                            min_transmission_deg=options.get("min_transmission", 25.0))
    except Exception as error:  # the page must keep working; the log keeps the details
        log.exception("feasibility of %s -> %s failed", connection.parent, connection.child)
        return {"parent": connection.parent, "child": connection.child, "feasible": False, "state": "fail",
                "connector": None,
                "reason": f"cannot check this connection ({type(error).__name__})", "hint": "redraw its regions",
                "error_mm": None, "margin_deg": None,
                "message": f"{connection.parent} -> {connection.child}: cannot check this connection"}
    answer = check.feasibility
    reason = phrase(check.reason, "page") if check.reason else None
    hint = phrase(check.hint, "page") if check.hint else None
    if check.state == "ok":
        message = answer.describe()
    else:
        message = f"{connection.parent} -> {connection.child}: {reason}; {hint}"
    return {"parent": connection.parent, "child": connection.child,
            "feasible": None if check.state == "unposed" else check.buildable, "state": check.state,
            "connector": answer.connector if answer else None, "reason": reason, "hint": hint,
            "error_mm": _number(answer.error_mm, 3) if answer else None,
            "margin_deg": _number(answer.margin_deg, 1) if answer else None, "message": message}


def _options(draft: Draft) -> dict[str, Any]:
    return read_options(draft.document.get(EXTENSION, {}).get("options"))


def connection_feedback(draft: Draft) -> list[dict[str, Any]]:
    """Whether each connection of the draft can reach pose b, and with which connector (fast)."""
    if draft.whole is None:
        return []
    options = _options(draft)
    return [_feasibility(_pair(draft.whole, connection), connection, options)
            for connection in draft.whole.connections]


def document_view(draft: Draft) -> dict[str, Any]:
    """What the page shows for a checked draft."""
    connections = []
    options = _options(draft)
    if draft.whole is not None:
        for connection in draft.whole.connections:
            pair = _pair(draft.whole, connection)
            try:
                regions = connection_regions(pair, connection)
                shown = {"parent": _rings(regions.parent), "child": _rings(regions.child),
                         "default_parent": connection.parent_region is None,
                         "default_child": connection.child_region is None}
            except Exception:  # pragma: no cover - shapely refusing a region the reader accepted
                log.exception("regions of %s -> %s failed", connection.parent, connection.child)
                shown = {"parent": [], "child": [], "default_parent": True, "default_child": True}
            connections.append({"parent": connection.parent, "child": connection.child, "regions": shown,
                                "feasibility": _feasibility(pair, connection, options)})
    return {"document": draft.document, "unconnected": list(draft.unconnected), "complete": draft.complete,
            "connections": connections}


def check_document(document: dict[str, Any] | bytes | str, source: str = "<document>") -> dict[str, Any]:
    """Check a page document and describe it (see :func:`document_view`)."""
    return document_view(checked_draft(document, source))


def open_file(data: bytes | str, source: str) -> dict[str, Any]:
    """Read a ``.chacra.json`` file (its loose parts kept by the designer too) and describe it."""
    if isinstance(data, (bytes, bytearray)):
        document = decode_json(bytes(data), source)
        _check_size(document, source)
    return document_view(draft_from_file(data, source))


def file_bytes(document: dict[str, Any] | bytes | str, source: str = "<document>") -> bytes:
    """The document as a character file (loose parts under the ``designer`` key)."""
    return draft_file_bytes(checked_draft(document, source))
