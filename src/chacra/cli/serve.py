"""``chacra serve``: the interactive designer in the browser."""

from __future__ import annotations

import argparse

__all__ = ["add_parser", "run"]


def add_parser(commands: argparse._SubParsersAction) -> None:
    """Add the ``serve`` sub-command to the command line's sub-parsers."""


def run(arguments: argparse.Namespace) -> int:
    """Run ``chacra serve``; returns the exit code."""
    raise NotImplementedError
