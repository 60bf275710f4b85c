"""How each design option (and posing a part) is called where a person meets it: on the command line or in the
designer.

A message that gives advice names options by key in braces (``"raise {alpha}
(now 25)"``); :func:`phrase` fills them in for one audience, so the command
line and the page give the same advice, each in its own terms.

>>> phrase("raise {alpha} (now 25)", "cli")
'raise --alpha (now 25)'
>>> phrase("raise {alpha} (now 25)", "page")
'raise the safety angle in Build options (now 25)'

An option given a value is written ``{key=value}``:

>>> phrase("holes of 3.1 mm ({hole=3.1}) halve the play", "cli")
'holes of 3.1 mm (--hole 3.1) halve the play'
>>> phrase("holes of 3.1 mm ({hole=3.1}) halve the play", "page")
'holes of 3.1 mm (the hole size in Build options set to 3.1) halve the play'
"""

from __future__ import annotations

import re

__all__ = ["AUDIENCES", "OPTION_WORDS", "phrase"]

AUDIENCES = ("cli", "page")

#: option key -> (command-line flag, the designer's control)
OPTION_WORDS: dict[str, tuple[str, str]] = {
    "alpha": ("--alpha", "the safety angle in Build options"),
    "alpha_min": ("--alpha-min", "the smallest safety angle in Build options"),
    "alpha_max": ("--alpha-max", "the largest safety angle in Build options"),
    "min_transmission": ("--min-transmission", "the minimum transmission angle in Build options"),
    "seed": ("--seed", "the seed in Build options"),
    "pin": ("--pin", "the pin size in Build options"),
    "hole": ("--hole", "the hole size in Build options"),
    "clearance": ("--clearance", "the hole clearance in Build options"),
    "thickness": ("--thickness", "the plate thickness in Build options"),
    "levers": ("levers (drop --no-levers)", "levers in Build options"),
    "allow_unbuildable": ("--allow-unbuildable", "'Build anyway' in Build options"),
    "max_torque": ("--max-torque", "the torque budget in Build options"),
    "out_of_phase": ("--out-of-phase", "the out-of-phase limbs in Build options"),
    "steps": ("--steps", "the number of steps"),
    # not options, but how a part is posed: in the file's poses, or by hand on the page
    "move_part": ("give", "drag"),
    "in_pose_b": ("a place in poses.b other than its place in poses.a", "(or turn its handle) in pose B"),
}


def phrase(template: str, audience: str = "cli") -> str:
    """``template`` with every ``{option}`` named for ``audience`` (``"cli"`` or ``"page"``).

    Braces that name no known option are left as they are, so any text is safe to pass.
    """
    if audience not in AUDIENCES:
        raise ValueError(f"audience: must be one of {', '.join(AUDIENCES)}, got {audience!r}")
    column = AUDIENCES.index(audience)

    def valued(match: re.Match) -> str:
        words = OPTION_WORDS.get(match.group(1))
        if words is None:
            return match.group(0)
        return f"{words[0]} {match.group(2)}" if column == 0 else f"{words[1]} set to {match.group(2)}"

    text = _VALUED.sub(valued, template)
    for key, words in OPTION_WORDS.items():
        text = text.replace("{" + key + "}", words[column])
    return text


_VALUED = re.compile(r"\{(\w+)=([^{}]+)\}")  # {hole=3.1}
