"""The services behind the interactive designer: plain data in, plain data out.

The web server (:mod:`chacra.server`) only moves bytes; everything it shows
comes from here, checked with the command line's readers:

- :mod:`~chacra.app.designer.drafts`: the page's document, a character whose
  tree may not reach every part yet;
- :mod:`~chacra.app.designer.documents`: check a document and describe it for
  the page (default regions, live feasibility of every connection), open and
  write character files;
- :mod:`~chacra.app.designer.options`: the Build options, one table of ranges and defaults;
- :mod:`~chacra.app.designer.building`: design, simulate and draw the mechanism;
- :mod:`~chacra.app.designer.exports`: mechanism file, animations, cut sheets;
- :mod:`~chacra.app.designer.svg_import`: parts from an SVG drawing;
- :mod:`~chacra.app.designer.brushing`: connection regions brushed by hand;
- :mod:`~chacra.app.designer.gallery`: the built-in examples.
"""

from chacra.app.designer.brushing import brush_region
from chacra.app.designer.building import BuildOptions, build, simulate_view
from chacra.app.designer.documents import (
    MAX_PARTS,
    MAX_VERTICES,
    check_document,
    connection_feedback,
    empty_document,
    file_bytes,
    open_file,
)
from chacra.app.designer.drafts import Draft, draft_file_bytes, draft_from_file, parse_draft
from chacra.app.designer.exports import (
    ExportUnavailable,
    animation_gif,
    animation_svg,
    cut_sheets,
    mechanism_file,
    parse_mechanism_document,
)
from chacra.app.designer.gallery import example_view, gallery
from chacra.app.designer.options import OPTIONS, Option, options_table, read_options
from chacra.app.designer.svg_import import parts_from_svg

__all__ = [
    "MAX_PARTS",
    "MAX_VERTICES",
    "OPTIONS",
    "Option",
    "BuildOptions",
    "Draft",
    "ExportUnavailable",
    "animation_gif",
    "animation_svg",
    "brush_region",
    "build",
    "check_document",
    "connection_feedback",
    "cut_sheets",
    "draft_file_bytes",
    "draft_from_file",
    "empty_document",
    "example_view",
    "file_bytes",
    "gallery",
    "mechanism_file",
    "open_file",
    "options_table",
    "parse_draft",
    "parse_mechanism_document",
    "parts_from_svg",
    "read_options",
    "simulate_view",
]
