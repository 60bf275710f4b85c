"""Fixtures shared by every test folder."""

import os
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def shared_examples() -> Path:
    """The folder of the shared example files (``shared/spec/examples``).

    Looked up in the environment variable ``CHACRA_SHARED`` (either the
    ``shared`` folder or the examples folder itself), then beside the
    repository, in ``<repo>/../shared/spec/examples``.
    """
    candidates = []
    configured = os.environ.get("CHACRA_SHARED")
    if configured:
        candidates += [Path(configured) / "spec" / "examples", Path(configured)]
    candidates.append(Path(__file__).resolve().parent.parent.parent / "shared" / "spec" / "examples")
    for candidate in candidates:
        if candidate.is_dir() and any(candidate.glob("*.json")):
            return candidate
    pytest.fail("shared examples not found: set CHACRA_SHARED to the shared folder")
