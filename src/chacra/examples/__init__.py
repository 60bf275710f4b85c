"""Built-in examples: classic linkages (and, with synthesis, characters)."""

from chacra.examples.chains import chain_character
from chacra.examples.characters import EXAMPLES, example, example_names
from chacra.examples.linkages import JANSEN_LENGTHS, four_bar, gear_pair, jansen_leg

__all__ = ["EXAMPLES", "example", "example_names", "chain_character", "JANSEN_LENGTHS", "four_bar", "gear_pair", "jansen_leg"]
