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
    seeds_tried : tuple of int
        Further seeds whose designs were laid out and failed too (:func:`chacra.app.design.design_checked`).
    """

    def __init__(self, problems, seeds_tried: tuple[int, ...] = ()) -> None:
        self.problems = tuple(problems)
        self.seeds_tried = tuple(seeds_tried)
        first = self.problems[0]
        super().__init__(first.subject, first.reason, first.hint)

    def with_seeds_tried(self, seeds: tuple[int, ...]) -> UnbuildableError:
        """The same problems, saying that the designs of ``seeds`` cannot be laid out either."""
        return UnbuildableError(self.problems, seeds)

    def in_terms(self, audience: str) -> str:
        """The message with its advice named for ``audience`` (``"cli"`` or ``"page"``)."""
        from chacra.wording import phrase

        first = self.problems[0].describe(audience)
        more = len(self.problems) - 1
        tail = f" (and {more} more problem(s))" if more else ""
        seeds = self.seeds_tried
        others = ("" if not seeds else f"; the design of seed {seeds[0]} cannot be laid out either" if len(seeds) == 1
                  else f"; the designs of seeds {seeds[0]} to {seeds[-1]} cannot be laid out either")
        return (f"{first}{tail}{others}; {phrase('{allow_unbuildable}', audience)} writes the files with the "
                "problems listed")

    def __str__(self) -> str:
        if not hasattr(self, "problems"):
            return super().__str__()
        return self.in_terms("cli")
