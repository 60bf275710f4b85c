"""The gallery: the built-in example characters, ready to open in the designer."""

from __future__ import annotations

import inspect
import json
from typing import Any

from chacra.app.designer.documents import check_document
from chacra.errors import FormatError
from chacra.examples import EXAMPLES, example, example_names
from chacra.formats import character_to_json

__all__ = ["gallery", "example_view", "example_document"]


def _description(name: str) -> str:
    text = inspect.getdoc(EXAMPLES[name]) or ""
    return text.splitlines()[0].rstrip(".") if text else ""


def example_document(name: str) -> dict[str, Any]:
    """The example ``name`` as a character document.

    Raises
    ------
    FormatError
        When there is no such example.
    """
    if name not in example_names():
        raise FormatError(str(name), "", f"no such example; choose one of {', '.join(example_names())}")
    return json.loads(character_to_json(example(name)))


def gallery() -> list[dict[str, Any]]:
    """Every example: its name, title, one-line description, number of parts and document."""
    items = []
    for name in example_names():
        document = example_document(name)
        items.append({"name": name, "title": document["name"], "description": _description(name),
                      "parts": len(document["components"]), "document": document})
    return items


def example_view(name: str) -> dict[str, Any]:
    """The example ``name``, checked and described as the page shows a document."""
    return check_document(example_document(name), f"{name}.chacra.json")
