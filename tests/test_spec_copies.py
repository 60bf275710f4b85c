"""The specification's example files copied into the tests match the shared originals, when those are here."""

import os
from pathlib import Path

import pytest

COPIES = Path(__file__).resolve().parent / "data" / "spec-examples"


def _shared_examples() -> Path | None:
    configured = os.environ.get("CHACRA_SHARED")
    candidates = [Path(configured) / "spec" / "examples"] if configured else []
    candidates.append(Path(__file__).resolve().parent.parent.parent / "shared" / "spec" / "examples")
    return next((c for c in candidates if c.is_dir()), None)


@pytest.mark.parametrize("name", sorted(p.name for p in COPIES.glob("*.json")))
def test_copy_matches_the_shared_original(name):
    shared = _shared_examples()
    if shared is None:
        pytest.skip("the shared folder is not beside this clone")
    assert (COPIES / name).read_bytes() == (shared / name).read_bytes()
