"""The error of a mechanism that cannot be made with the materials and settings asked for."""

from __future__ import annotations

from chacra.errors import ChacraError

__all__ = ["FabricationError"]


class FabricationError(ChacraError):
    """A part that cannot be cut, laid on a sheet or assembled as asked.

    The command line turns it into exit code 1 (a valid input that cannot be
    built); the message is one line naming the part and what to change.

    Parameters
    ----------
    subject : str
        The part, pin or sheet at fault, e.g. ``"part boom:rocker"``.
    reason : str
        What is wrong, as a short sentence fragment.
    hint : str
        What the person could change, e.g. ``"use a larger --sheet"``.
    """

    def __init__(self, subject: str, reason: str, hint: str = "") -> None:
        self.subject = subject
        self.reason = reason
        self.hint = hint
        super().__init__(str(self))

    def __str__(self) -> str:
        hint = f"; {self.hint}" if self.hint else ""
        return f"{self.subject}: {self.reason}{hint}"
