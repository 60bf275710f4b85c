"""Fixtures shared by every test folder, and the rule that no test skips silently."""

import os
import re
from pathlib import Path

import pytest


#: Copies of the specification's example files, so that a clean clone tests without the shared folder.
SPEC_EXAMPLES = Path(__file__).resolve().parent / "data" / "spec-examples"

#: The only reasons a test may skip for, as regular expressions matched against the whole reason, each with
#: whether it is allowed in CI (``CI`` set) too. Any other skip fails the test: a missing test dependency or
#: a missing browser must not pass unnoticed.
ALLOWED_SKIPS = {
    r"root reads every file": True,  # tests/20_formats/test_files.py: CI runs as root
    r"the shared folder is not beside this clone": True,  # tests/test_spec_copies.py
    r"/usr/bin/chromium is missing \(.*\)": False,  # tests/90_browser: the test command installs it
}


def skip_allowed(reason: str, in_ci: bool) -> bool:
    """Whether a test may skip for ``reason`` (the text given to ``pytest.skip``, without "Skipped: ")."""
    return any(re.fullmatch(pattern, reason) and (allowed_in_ci or not in_ci)
               for pattern, allowed_in_ci in ALLOWED_SKIPS.items())


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if not report.skipped or hasattr(report, "wasxfail") or not isinstance(report.longrepr, tuple):
        return
    reason = str(report.longrepr[2]).removeprefix("Skipped: ")
    if not skip_allowed(reason, in_ci=bool(os.environ.get("CI"))):
        report.outcome = "failed"
        report.longrepr = f"unexpected skip: {reason!r} is not an allowed reason (ALLOWED_SKIPS in tests/conftest.py)"


@pytest.fixture(scope="session")
def shared_examples() -> Path:
    """The folder of the specification's example files (``shared/spec/examples``).

    The copies in ``tests/data/spec-examples``; ``tests/test_spec_copies.py``
    checks them against the shared folder when it is there (``CHACRA_SHARED``
    or ``<repo>/../shared``).
    """
    return SPEC_EXAMPLES
