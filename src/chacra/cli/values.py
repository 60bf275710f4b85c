"""The command line's number options (argparse types): one usage error, in one wording, for a value that is no
number."""

from __future__ import annotations

import argparse

__all__ = ["number", "whole"]


def number(text: str) -> float:
    """An option's number, or ``expected a number, got 'x'``."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None


def whole(text: str) -> int:
    """An option's whole number, or ``expected a whole number, got '1.5'``."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
