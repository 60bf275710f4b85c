"""The error of a mechanism that cannot be made with the materials and settings asked for."""

from __future__ import annotations

from chacra.errors import ChacraError

__all__ = ["FabricationError", "UnbuildableError"]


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


class UnbuildableError(FabricationError):
    """The fabrication check found problems: the parts, as cut, cannot be assembled or will not move.

    The message is the first problem, with how many more there are.

    Parameters
    ----------
    problems : tuple of Problem
        Every problem found (errors only), in the check's order.
    """

    def __init__(self, problems) -> None:
        self.problems = tuple(problems)
        first = self.problems[0]
        super().__init__(first.subject, first.reason, first.hint)

    def in_terms(self, audience: str) -> str:
        """The message with its advice named for ``audience`` (``"cli"`` or ``"page"``)."""
        from chacra.wording import phrase

        first = self.problems[0].describe(audience)
        more = len(self.problems) - 1
        tail = f" (and {more} more problem(s))" if more else ""
        return f"{first}{tail}; {phrase('{allow_unbuildable}', audience)} writes the files with the problems listed"

    def __str__(self) -> str:
        if not hasattr(self, "problems"):
            return super().__str__()
        return self.in_terms("cli")
