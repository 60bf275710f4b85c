"""``python -m chacra``."""

import sys

from chacra.cli.main import main

sys.exit(main())
