"""What the command line prints of a design, shared by ``chacra design`` with and without a torque budget."""

from __future__ import annotations

import sys

__all__ = ["print_design"]


def print_design(report, check, motor: str, output: str) -> None:
    """What ``chacra design`` prints: the report, the fabrication check, the motor's line; each problem once
    (the check's, on the parts as cut, or without it the synthesis's), and for a design written with its problems
    (``--allow-unbuildable``) one warning where errors go."""
    print(report.describe(problems=check is None))
    if check is not None:
        print(check.describe("cli"))
    print(motor)
    count = len(report.problems) if check is None else len(check.problems)
    if count:
        print(f"warning: {output} is written with {count} problem{'s' if count > 1 else ''} (listed above): "
              "its parts cannot all be cut and assembled as they are", file=sys.stderr)
    print(f"wrote {output}")
