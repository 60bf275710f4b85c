#!/usr/bin/env bash
# Install Debian's Chromium (and a font) for the browser tests when /usr/bin/chromium is missing.
# Playwright's own browser download cannot work here: the tests drive this Chromium instead.
set -euo pipefail
if [[ -x /usr/bin/chromium ]]; then
  exit 0
fi
if ! command -v apt-get >/dev/null 2>&1; then
  echo "warning: no apt-get here: install Chromium as /usr/bin/chromium to run the browser tests" >&2
  exit 0
fi
sudo=""
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo="sudo -n"
  else
    echo "warning: not root: run 'apt-get install chromium' as root to run the browser tests" >&2
    exit 0
  fi
fi
echo "installing Debian's chromium for the browser tests..." >&2
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq chromium fonts-dejavu-core >/dev/null
test -x /usr/bin/chromium
