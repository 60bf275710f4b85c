"""A missing input file is refused by every command with the readers' one line, before anything heavy is loaded."""

from __future__ import annotations

import subprocess
import sys

import pytest

from support.cli import cli


@pytest.mark.parametrize("arguments", [
    ["verify", "nope.json"], ["verify", "nope.json", "--character", "nope.json"], ["simulate", "nope.json", "-o", "x"],
    ["design", "nope.json", "-o", "x.json"], ["export", "nope.json", "-o", "cut"], ["analyze", "nope.json"],
    ["validate", "nope.json"],
])
def test_a_missing_input_exits_2_naming_it(arguments, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = cli(arguments, capsys)
    assert (code, out, err) == (2, "", "error: nope.json: no such file\n")
    assert list(tmp_path.iterdir()) == []


def test_it_is_told_before_the_app_is_loaded(tmp_path):
    code = ("import sys; from chacra.cli.main import main; code = main(['verify', 'nope.json']); "
            "print(code, 'chacra.app' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, check=True)
    assert result.stdout.split() == ["2", "False"]
