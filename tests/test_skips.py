"""A test skips only for a reason listed in tests/conftest.py; any other skip fails the run."""

from pathlib import Path

import pytest

pytest_plugins = ["pytester"]

CONFTEST = Path(__file__).resolve().parent / "conftest.py"


@pytest.fixture
def skip_allowed():
    import importlib.util

    spec = importlib.util.spec_from_file_location("chacra_tests_conftest", CONFTEST)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.skip_allowed


def test_listed_reasons_are_allowed(skip_allowed):
    assert skip_allowed("root reads every file", in_ci=True)
    assert skip_allowed("the shared folder is not beside this clone", in_ci=True)
    assert skip_allowed("/usr/bin/chromium is missing (bash scripts/install-chromium.sh installs it)", in_ci=False)


def test_other_reasons_are_refused(skip_allowed):
    assert not skip_allowed("could not import 'jsonschema': No module named 'jsonschema'", in_ci=False)
    assert not skip_allowed("ffmpeg is not available", in_ci=False)
    assert not skip_allowed("root reads every file, and more", in_ci=False)  # the whole reason must match


def test_the_browser_may_not_be_missing_in_ci(skip_allowed):
    assert not skip_allowed("/usr/bin/chromium is missing (bash scripts/install-chromium.sh installs it)", in_ci=True)


def test_a_run_with_an_unlisted_skip_fails(pytester, monkeypatch):
    monkeypatch.delenv("CI", raising=False)
    pytester.makeconftest(CONFTEST.read_text())
    pytester.makepyfile(test_sample="""
        import pytest

        def test_passes():
            pass

        @pytest.mark.skipif(True, reason="root reads every file")
        def test_listed():
            pass

        def test_unlisted():
            pytest.skip("something is missing")

        def test_missing_module():
            pytest.importorskip("no_such_module_for_chacra")

        @pytest.fixture
        def browser():
            pytest.skip("/usr/bin/chromium is missing (bash scripts/install-chromium.sh installs it)")

        def test_browser(browser):
            pass
    """)
    result = pytester.runpytest("-rs", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=1, skipped=2, failed=2)
    result.stdout.fnmatch_lines(["*unexpected skip: 'something is missing' is not an allowed reason*"])
    assert result.ret == pytest.ExitCode.TESTS_FAILED


def test_in_ci_a_missing_browser_fails(pytester, monkeypatch):
    monkeypatch.setenv("CI", "true")
    pytester.makeconftest(CONFTEST.read_text())
    pytester.makepyfile(test_sample="""
        import pytest

        @pytest.fixture
        def browser():
            pytest.skip("/usr/bin/chromium is missing (bash scripts/install-chromium.sh installs it)")

        def test_browser(browser):
            pass
    """)
    result = pytester.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(errors=1)
