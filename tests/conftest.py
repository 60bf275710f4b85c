"""Fixtures shared by every test folder."""

from pathlib import Path

import pytest


#: Copies of the specification's example files, so that a clean clone tests without the shared folder.
SPEC_EXAMPLES = Path(__file__).resolve().parent / "data" / "spec-examples"


@pytest.fixture(scope="session")
def shared_examples() -> Path:
    """The folder of the specification's example files (``shared/spec/examples``).

    The copies in ``tests/data/spec-examples``; ``tests/test_spec_copies.py``
    checks them against the shared folder when it is there (``CHACRA_SHARED``
    or ``<repo>/../shared``).
    """
    return SPEC_EXAMPLES
