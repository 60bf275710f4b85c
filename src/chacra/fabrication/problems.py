"""What the fabrication found that a person should fix or know, without stopping it."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Problem"]


@dataclass(frozen=True)
class Problem:
    """A part or pin that cannot be made as the mechanism draws it, or a change made to make it.

    Attributes
    ----------
    subject : str
        e.g. ``"part boom:rocker"`` or ``"pin 4"``.
    reason : str
        What is wrong, as a short sentence fragment.
    hint : str
        What to change.
    severity : str
        ``"error"`` (the part will not work as cut) or ``"note"`` (a change made, e.g. a widened part).
    """

    subject: str
    reason: str
    hint: str = ""
    severity: str = "error"

    def describe(self) -> str:
        hint = f"; {self.hint}" if self.hint else ""
        return f"{self.subject}: {self.reason}{hint}"
