"""Design a character ready to cut: the mechanism, with every body's layer and physical outline."""

from __future__ import annotations

from chacra.fabrication import FabricationSettings
from chacra.fabrication import fabricate as fabricate_mechanism
from chacra.limits import check_seed
from chacra.model import Character, Mechanism
from chacra.synthesis import design as synthesize_design

__all__ = ["design"]


def design(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
           fabricate: bool = True, fabrication: FabricationSettings | None = None, **options) -> Mechanism:
    """The mechanism that moves ``character`` between its poses on one motor, ready to cut.

    Parameters
    ----------
    character : Character
    alpha : float
        Safety angle of the propagators, degrees.
    seed : int
        Sampling seed: the same input and seed give the same mechanism.
    min_transmission : float
        Smallest transmission angle (degrees) any driven dyad may have over the cycle.
    fabricate : bool
        Give every body a ``layer`` and every added body the outline of its
        physical part (rounded slots, plates, gear teeth), so that no two
        parts of a layer ever collide (see :mod:`chacra.fabrication`).
    fabrication : FabricationSettings, optional
        Material and pins the layers are worked out for.
    **options
        Further :class:`chacra.synthesis.DesignOptions`.

    Raises
    ------
    DesignError
        When a connection cannot be built.
    FormatError
        When ``seed`` is not a whole number from 0 to ``chacra.limits.MAX_SEED``.
    """
    seed = check_seed(seed, "seed")  # numpy takes no negative seed: a one-line refusal, not its traceback
    mechanism = synthesize_design(character, alpha=alpha, seed=seed, min_transmission=min_transmission, **options)
    if not fabricate:
        return mechanism
    return fabricate_mechanism(mechanism, fabrication)
