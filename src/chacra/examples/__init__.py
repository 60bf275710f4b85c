"""Built-in examples: classic linkages (and, with synthesis, characters)."""

from chacra.examples.linkages import JANSEN_LENGTHS, four_bar, gear_pair, jansen_leg

__all__ = ["JANSEN_LENGTHS", "four_bar", "gear_pair", "jansen_leg"]
