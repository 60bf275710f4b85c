#!/usr/bin/env bash
# Install what the tests need and run them all. Used by the README and by CI (.ci/run).
# Extra arguments go to pytest (e.g. `bash scripts/test.sh -x tests/20_formats`).
set -euo pipefail
cd "$(dirname "$0")/.."
# the newest versions pyproject.toml allows, dependencies of dependencies too: what a fresh install gets
python -m pip install --quiet --disable-pip-version-check --upgrade --upgrade-strategy eager -e '.[test]'
bash scripts/install-chromium.sh  # Debian's Chromium for the designer's browser tests (tests/90_browser)
python -m ruff check .
set +e
python -m pytest -rs "$@"
status=$?
set -e
if [[ $status -eq 5 ]]; then
  echo "error: no tests were collected" >&2
  exit 1
fi
exit $status
