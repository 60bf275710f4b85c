"""``chacra export``: cut sheets, DXF, STL and the assembly guide of a mechanism."""

from __future__ import annotations

import argparse

__all__ = ["add_parser", "run"]


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add the ``export`` sub-command to the command line's sub-parsers."""


def run(arguments: argparse.Namespace) -> int:
    """Run ``chacra export``; returns the exit code."""
    raise NotImplementedError
