"""chacra: design moving planar characters.

Sketch the rigid parts of a character, mark where neighbours join, pose it
twice, and chacra builds the one-motor mechanism that swings it between the
poses, simulates it and writes the files to cut it.

>>> import chacra
>>> mechanism = chacra.load("two-links.mechanism.json")      # doctest: +SKIP
>>> motion = chacra.simulate(mechanism, steps=360)            # doctest: +SKIP
>>> chacra.verify(mechanism).ok                               # doctest: +SKIP
True
"""

from chacra.analysis import VerifyReport
from chacra.analysis import verify as _verify
from chacra.errors import ChacraError, DegreesOfFreedomError, DesignError, FormatError, KinematicsError, LockError
from chacra.formats import load
from chacra.kinematics import simulate as _simulate
from chacra.model import Character, Mechanism, Motion
from chacra.synthesis import feasibility

from chacra.threads import single_threaded

# small matrices: one BLAS thread is fastest, and far faster on a busy machine (see chacra.threads)
verify = single_threaded(_verify)
simulate = single_threaded(_simulate)


@single_threaded
def design(character: Character, *, alpha: float = 35.0, seed: int = 0, min_transmission: float = 25.0,
           fabricate: bool = True, **options) -> Mechanism:
    """The mechanism that moves ``character`` between its poses on one motor, layered and ready to cut.

    See :func:`chacra.app.design.design` (imported on first use, so that
    ``import chacra`` stays light). Raises :class:`DesignError` when a
    connection cannot be built.
    """
    from chacra.app.design import design as design_ready_to_cut

    return design_ready_to_cut(character, alpha=alpha, seed=seed, min_transmission=min_transmission,
                               fabricate=fabricate, **options)


@single_threaded
def analyze(mechanism: Mechanism, **options):
    """Motor torque, pin and bar forces and play of ``mechanism`` over one motor revolution.

    See :func:`chacra.app.analysis.analyze` (imported on first use) for the options;
    returns a :class:`chacra.analysis.statics.Analysis`.
    """
    from chacra.app.analysis import analyze as analyze_mechanism

    return analyze_mechanism(mechanism, **options)


__version__ = "0.1.0"

__all__ = [
    "load",
    "simulate",
    "verify",
    "design",
    "analyze",
    "feasibility",
    "Character",
    "Mechanism",
    "Motion",
    "VerifyReport",
    "ChacraError",
    "FormatError",
    "KinematicsError",
    "LockError",
    "DesignError",
    "DegreesOfFreedomError",
]
