"""Domain errors. Each carries the facts that a one-line message needs.

The command line turns a :class:`FormatError` into exit code 2 (invalid input)
and every other :class:`ChacraError` into exit code 1 (a valid input that
cannot be built or does not work).
"""

from __future__ import annotations

__all__ = [
    "ChacraError",
    "FormatError",
    "KinematicsError",
    "OpenJointsError",
    "LockError",
    "DegreesOfFreedomError",
    "DesignError",
]


class ChacraError(Exception):
    """Base class of every error that chacra reports to a person."""


class FormatError(ChacraError):
    """A file or document that does not follow the chacra formats.

    Parameters
    ----------
    source : str
        The file name (or ``"<input>"``) as the person gave it.
    path : str
        The JSON path of the offending value, e.g. ``components[2].outline``;
        empty when the whole document is at fault.
    reason : str
        What is wrong, as a short sentence fragment.
    """

    def __init__(self, source: str, path: str, reason: str) -> None:
        self.source = source
        self.path = path
        self.reason = reason
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f"{self.source}: {self.path}" if self.path else self.source
        return f"{where}: {self.reason}"


class KinematicsError(ChacraError):
    """A mechanism that cannot be moved as asked."""


class LockError(KinematicsError):
    """The mechanism has no configuration near the previous one.

    Parameters
    ----------
    motor_deg : float
        The motor angle (from pose A) at which the motion stops.
    bodies : tuple of str
        The bodies whose constraints cannot be met there.
    """

    def __init__(self, motor_deg: float, bodies: tuple[str, ...] = ()) -> None:
        self.motor_deg = motor_deg
        self.bodies = tuple(bodies)
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f" ({', '.join(self.bodies)} cannot follow)" if self.bodies else ""
        return f"the mechanism locks at motor angle {self.motor_deg:.2f} degrees{where}"


class OpenJointsError(KinematicsError):
    """Joints whose two points do not meet in the mechanism's stored pose A: it cannot be assembled there.

    Parameters
    ----------
    gaps : dict of str to float
        The open joints and how far apart their points are (mm), the widest first.
    """

    def __init__(self, gaps: dict[str, float]) -> None:
        self.gaps = dict(sorted(gaps.items(), key=lambda item: -item[1]))
        super().__init__(str(self))

    def __str__(self) -> str:
        listed = ", ".join(f"{joint} ({gap:.3g} mm apart)" for joint, gap in list(self.gaps.items())[:5])
        more = f" and {len(self.gaps) - 5} more" if len(self.gaps) > 5 else ""
        return f"joints do not meet in pose A: {listed}{more}"


class DegreesOfFreedomError(KinematicsError):
    """The motor does not determine the mechanism: it has ``dof`` degrees of freedom, not 1."""

    def __init__(self, dof: int, free_bodies: tuple[str, ...] = ()) -> None:
        self.dof = dof
        self.free_bodies = tuple(free_bodies)
        super().__init__(str(self))

    def __str__(self) -> str:
        if self.dof > 1:
            extra = f"; free to move: {', '.join(self.free_bodies)}" if self.free_bodies else ""
            return (f"the mechanism has {self.dof} degrees of freedom, not 1: "
                    f"the motor does not determine every body{extra}")
        return (f"the mechanism has {self.dof} degrees of freedom, not 1: "
                "its constraints leave the motor no room to turn")


class DesignError(ChacraError):
    """A connection of the character that chacra cannot build.

    Parameters
    ----------
    parent, child : str
        The connection's parts.
    reason : str
        Why, e.g. ``"no connector reaches pose b: the parts move 430 mm apart"``.
    hint : str
        What the person could change, e.g. ``"enlarge the regions or bring pose b closer"``. It may name
        design options by key in braces (``"raise {alpha} (now 25)"``, see :mod:`chacra.wording`): ``str()``
        names them as the command line does, :meth:`in_terms` as the designer's page does.
    """

    def __init__(self, parent: str, child: str, reason: str, hint: str = "") -> None:
        self.parent = parent
        self.child = child
        self.reason = reason
        self.hint = hint
        super().__init__(str(self))

    def __str__(self) -> str:
        return self.in_terms("cli")

    def in_terms(self, audience: str) -> str:
        """The message with its advice named for ``audience``: ``"cli"`` (flags) or ``"page"`` (the designer)."""
        from chacra.wording import phrase

        hint = f"; {phrase(self.hint, audience)}" if self.hint else ""
        return f"connection {self.parent} -> {self.child}: {phrase(self.reason, audience)}{hint}"
