"""One check of every joint, shared by the designer's page and the design itself.

The page shows, joint by joint, whether a connection can reach pose b; the
design refuses what this check refuses, and names the same joint:

- a joint whose child does not move relative to its parent between the poses
  is *not posed*: no connector can carry a motion that is not there, so the
  design refuses it before it starts (:func:`require_posed`);
- a joint for which :func:`chacra.feasibility` finds no connector is
  *infeasible*: when the design fails, the first such joint in tree order is
  the one it names (:func:`blame`), not a joint above it whose propagator
  could not carry a motion on to it.
"""

from __future__ import annotations

from dataclasses import dataclass

from chacra.errors import DesignError
from chacra.formats.reading import REGION_ADVICE, region_missing_part
from chacra.model import Character, Connection
from chacra.options import DESIGN_DEFAULTS
from chacra.synthesis.feasibility import Feasibility, feasibility

__all__ = [
    "UNPOSED_MM",
    "JointCheck",
    "blame",
    "check_joint",
    "check_joints",
    "is_unposed",
    "require_posed",
    "unposed_error",
]

#: A child that moves less than this (mm, and degrees) relative to its parent is not posed yet.
UNPOSED_MM = 1e-3

_UNPOSED_REASON = "not posed yet: {child} does not move relative to {parent} between pose a and pose b"
_UNPOSED_HINT = "{{move_part}} {child} {{in_pose_b}}: every joint must move"  # (chacra.wording)


@dataclass(frozen=True)
class JointCheck:
    """What the shared check says of one joint.

    Attributes
    ----------
    parent, child : str
    state : str
        ``"ok"`` (a connector reaches pose b), ``"fail"`` (none does) or
        ``"unposed"`` (the child does not move relative to its parent: the
        design refuses it too).
    reason, hint : str or None
        Why not and what to change, when not ``"ok"`` (hints name options in braces).
    feasibility : Feasibility or None
        The connector found, when one was looked for.
    """

    parent: str
    child: str
    state: str
    reason: str | None = None
    hint: str | None = None
    feasibility: Feasibility | None = None

    @property
    def buildable(self) -> bool:
        return self.state == "ok"

    def error(self) -> DesignError:
        """The design's error for this joint (only when not ``"ok"``)."""
        return DesignError(self.parent, self.child, self.reason or "cannot be built", self.hint or "")


def is_unposed(character: Character, connection: Connection) -> bool:
    """Whether the child keeps its place relative to its parent between the poses."""
    relative = [character.transform(connection.parent, pose).inverse().compose(
        character.transform(connection.child, pose)) for pose in ("a", "b")]
    return relative[0].is_close(relative[1], UNPOSED_MM)


def unposed_error(connection: Connection) -> DesignError:
    """The design's error for a joint not posed yet."""
    names = {"parent": connection.parent, "child": connection.child}
    return DesignError(connection.parent, connection.child, _UNPOSED_REASON.format(**names),
                       _UNPOSED_HINT.format(**names))


def check_joint(character: Character, connection: Connection, *, seed: int = 0,
                min_transmission_deg: float = DESIGN_DEFAULTS.min_transmission) -> JointCheck:
    """The shared check of one joint (fast: connectors only, see :func:`chacra.feasibility`)."""
    missing = region_missing_part(character, connection)
    if missing is not None:  # nothing to attach to: said before any search, as chacra design's reader says it
        key, part, gap = missing
        return JointCheck(connection.parent, connection.child, "fail",
                          f"the {key.replace('_', ' ')} lies {gap:.1f} mm outside '{part}'", REGION_ADVICE)
    if is_unposed(character, connection):
        error = unposed_error(connection)
        return JointCheck(connection.parent, connection.child, "unposed", error.reason, error.hint)
    answer = feasibility(character, connection.parent, connection.child, seed=seed,
                         min_transmission_deg=min_transmission_deg)
    if answer.feasible:
        return JointCheck(connection.parent, connection.child, "ok", feasibility=answer)
    return JointCheck(connection.parent, connection.child, "fail", answer.reason, answer.hint, answer)


def _tree_order(character: Character) -> list[Connection]:
    order, pending = [], [character.root]
    while pending:
        for connection in character.children(pending.pop(0)):
            order.append(connection)
            pending.append(connection.child)
    return order


def check_joints(character: Character, *, seed: int = 0, min_transmission_deg: float = DESIGN_DEFAULTS.min_transmission) -> list[JointCheck]:
    """The shared check of every joint, in tree order (root first)."""
    return [check_joint(character, connection, seed=seed, min_transmission_deg=min_transmission_deg)
            for connection in _tree_order(character)]


def require_posed(character: Character) -> None:
    """Refuse a character with a joint not posed yet, naming the first in tree order.

    Raises
    ------
    DesignError
        ``connection P -> C: not posed yet: ...``.
    """
    for connection in _tree_order(character):
        if is_unposed(character, connection):
            raise unposed_error(connection)


def blame(character: Character, error: DesignError, *, seed: int = 0,
          min_transmission_deg: float = DESIGN_DEFAULTS.min_transmission) -> DesignError:
    """The error a failed design should give: the first joint (tree order) the shared check refuses, else ``error``.

    The design may fail on a joint above the one that cannot move (its propagator
    has nothing to carry on to); the person must hear of the joint to change.
    """
    for check in check_joints(character, seed=seed, min_transmission_deg=min_transmission_deg):
        if not check.buildable:
            return check.error()
    return error
