"""Running the command line in process."""

from __future__ import annotations

from chacra.cli.main import main

__all__ = ["cli"]


def cli(arguments, capsys) -> tuple[int, str, str]:
    """Run ``main`` in process on ``arguments`` (anything ``str`` takes); returns (exit code, stdout, stderr)."""
    capsys.readouterr()
    try:
        code = main([str(argument) for argument in arguments])
    except SystemExit as stop:  # argparse
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err
