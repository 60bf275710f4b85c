"""Every input limit of chacra, in one place.

The readers of :mod:`chacra.formats` enforce them for every caller (the command
line, the Python API and the designer's server), so a document that the reader
accepts can be designed, verified and simulated in bounded memory and time.
The command line checks its options against the same numbers.

Why these numbers (measured on a 2-core machine, see ``docs/formats.md``,
section "Limits"):

- coordinates: 1e6 mm is a kilometre, far beyond any sheet of plywood, while
  leaving the solvers' and shapely's arithmetic many digits of precision;
- vertices: the designer, the solver and the fabrication layout take time and
  memory in proportion to the vertices; 100,000 vertices in all design and
  verify in a few seconds and well under a gigabyte;
- parts: the synthesis and the simulation are near linear in the parts; 500
  components design without the fabrication layout in well under a minute;
- steps: a motion of 100,000 steps is simulated in about a minute and its
  motion file stays within the file size limit for a few bodies.
"""

from __future__ import annotations

import numbers

from chacra.errors import FormatError
from chacra.tolerances import MAX_FILE_BYTES

__all__ = [
    "MAX_FILE_BYTES",
    "MAX_COORDINATE",
    "MAX_ANGLE_DEG",
    "MAX_GEAR_RATIO",
    "MAX_POLYGON_VERTICES",
    "MAX_TOTAL_VERTICES",
    "MAX_COMPONENTS",
    "MAX_CONNECTIONS",
    "MAX_BODIES",
    "MAX_JOINTS",
    "MAX_GEARS",
    "MAX_STEPS",
    "MAX_SEED",
    "MAX_TEXT_LENGTH",
    "MIN_LARGEST_PART",
    "check_steps",
    "check_seed",
    "check_count",
    "text_problem",
]

#: Largest magnitude of a coordinate, a translation or a joint point (mm).
MAX_COORDINATE = 1e6
#: Largest magnitude of an angle in a document: a rotation or a motor angle (degrees).
MAX_ANGLE_DEG = 1e6
#: Largest magnitude of a gear ratio.
MAX_GEAR_RATIO = 1000.0
#: Most vertices of one polygon (an outline or a region).
MAX_POLYGON_VERTICES = 20_000
#: Most vertices of all the polygons of one document together.
MAX_TOTAL_VERTICES = 100_000
#: Most components of a character.
MAX_COMPONENTS = 500
#: Most connections of a character.
MAX_CONNECTIONS = 500
#: Most bodies of a mechanism or a motion (the components and the parts the design adds).
MAX_BODIES = 5_000
#: Most joints of a mechanism.
MAX_JOINTS = 10_000
#: Most gear pairs of a mechanism.
MAX_GEARS = 5_000
#: Most motor steps of a simulation, a verification or a motion file.
MAX_STEPS = 100_000
#: Largest sampling seed (seeds are whole numbers from 0 to this, 2**32 - 1).
MAX_SEED = 2**32 - 1
#: Longest text (an id, a name, a colour) in characters.
MAX_TEXT_LENGTH = 10_000
#: Smallest size (mm) of a character's largest part: below it the lengths are surely not in millimetres (a
#: figure drawn in metres, say). It is a limit of the input, not of the pins: a part this small holds no two
#: holes of any pin, and chacra's characters have parts of 20 to 300 mm.
MIN_LARGEST_PART = 5.0


def check_count(count: int, limit: int, what: str, source: str, path: str) -> None:
    """Refuse more than ``limit`` items.

    Raises
    ------
    FormatError
        ``SOURCE: PATH: too many WHAT: COUNT, at most LIMIT``.
    """
    if count > limit:
        raise FormatError(source, path, f"too many {what}: {count:,}, at most {limit:,}")


def check_steps(steps: object, source: str = "--steps") -> int:
    """The number of motor steps, refused unless a whole number from 1 to :data:`MAX_STEPS`.

    Raises
    ------
    FormatError
        ``--steps: must be a whole number from 1 to 100,000, got 0``.
    """
    if isinstance(steps, bool) or not isinstance(steps, numbers.Integral) or not 1 <= steps <= MAX_STEPS:
        raise FormatError(source, "", f"must be a whole number from 1 to {MAX_STEPS:,}, got {_shown(steps)}")
    return int(steps)


def check_seed(seed: object, source: str = "--seed") -> int:
    """The sampling seed, refused unless a whole number from 0 to :data:`MAX_SEED`.

    Raises
    ------
    FormatError
        ``--seed: must be a whole number from 0 to 4294967295, got -1``.
    """
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= seed <= MAX_SEED:
        raise FormatError(source, "", f"must be a whole number from 0 to {MAX_SEED}, got {_shown(seed)}")
    return int(seed)


def text_problem(text: str) -> str | None:
    """Why ``text`` cannot be written as UTF-8 or is too long, or None when it is fine.

    A lone surrogate (``\\ud800``, which JSON's ``\\u`` escapes can produce) is no
    character: it cannot be written to a file, shown or sent to a browser.
    """
    if len(text) > MAX_TEXT_LENGTH:
        return f"text is too long: {len(text):,} characters, at most {MAX_TEXT_LENGTH:,}"
    if text.isascii():
        return None
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as error:
        code = ord(text[error.start])
        return f"text is not valid Unicode (a lone surrogate \\u{code:04x} at character {error.start})"
    return None


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."
