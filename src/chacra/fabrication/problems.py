"""What the fabrication found that a person should fix or know."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["Problem", "PROBLEM_KINDS"]

#: The kinds of problem the fabrication check reports, and what each means.
PROBLEM_KINDS: dict[str, str] = {
    "wall": "too little wall between two holes of a part",
    "rim": "too little material around a hole, to the outline or to a gear's tooth roots",
    "pin": "a part passes over a pin that crosses its layer",
    "spacer": "a part passes over a spacer ring, or two spacer rings meet",
    "layer": "two parts of one layer come too close during the motion",
    "solid": "a part that cannot be made as one solid piece",
    "label": "a part without a label of the smallest height on the cut sheets",
    "output": "an output file that could not be made",
}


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
        What to change; may name options by key in braces (``{pin}``, see :mod:`chacra.wording`).
    severity : str
        ``"error"`` (the part will not work as cut) or ``"note"`` (a change made, e.g. a widened part).
    kind : str
        A key of :data:`PROBLEM_KINDS` for errors ("" for notes).
    parts : tuple of str
        The bodies involved.
    pin : str or None
        The pin involved (``"pin 4"``, ``"motor shaft"``).
    motor_deg : float or None
        The motor angle (degrees from pose A) where it happens first, for problems of the motion.
    """

    subject: str
    reason: str
    hint: str = ""
    severity: str = "error"
    kind: str = ""
    parts: tuple[str, ...] = ()
    pin: str | None = None
    motor_deg: float | None = None

    def describe(self, audience: str = "cli") -> str:
        """One line: ``"part crank: the holes of ... ; what to change"``, options named for ``audience``."""
        from chacra.wording import phrase

        hint = f"; {phrase(self.hint, audience)}" if self.hint else ""
        return f"{self.subject}: {phrase(self.reason, audience)}{hint}"
