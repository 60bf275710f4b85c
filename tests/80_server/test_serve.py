"""``chacra serve``: arguments, start-up checks, and a real server on a free port."""

import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

from chacra.cli.main import build_parser, main


def test_the_arguments_and_their_defaults():
    arguments = build_parser().parse_args(["serve"])
    assert (arguments.file, arguments.port, arguments.host, arguments.no_browser, arguments.projects) == \
        (None, None, "127.0.0.1", False, None)
    arguments = build_parser().parse_args(["serve", "bird.chacra.json", "--port", "9000", "--host", "0.0.0.0",
                                           "--no-browser", "--projects", "work"])
    assert (arguments.file, arguments.port, arguments.host, arguments.no_browser, arguments.projects) == \
        ("bird.chacra.json", 9000, "0.0.0.0", True, "work")
    demo = build_parser().parse_args(["demo", "--no-serve"])
    assert demo.no_serve


def test_an_invalid_file_stops_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.chacra.json"
    bad.write_text('{"format": "chacra-character", "version": 1, "name": "x", "units": "mm", "root": "a", '
                   '"components": [{"id": "a", "outline": [[0, 0], [1, 1]]}], "connections": [], "poses": {"a": {}, "b": {}}}')
    assert main(["serve", str(bad), "--no-browser"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith(f"error: {bad}: components[0].outline:") and "\n" not in error
    assert main(["serve", str(tmp_path / "missing.chacra.json"), "--no-browser"]) == 2
    assert "no such file" in capsys.readouterr().err


def test_a_taken_port_is_named(capsys):
    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen()
    try:
        port = taken.getsockname()[1]
        assert main(["serve", "--no-browser", "--port", str(port)]) == 2
        assert f"port {port} is already in use" in capsys.readouterr().err
    finally:
        taken.close()


def test_a_bad_port_is_named(capsys):
    assert main(["serve", "--no-browser", "--port", "70000"]) == 2
    assert "--port" in capsys.readouterr().err


@pytest.fixture
def running(tmp_path, shared_examples):
    """``chacra serve two-links.chacra.json --no-browser --port 0`` in its own process."""
    character = tmp_path / "two-links.chacra.json"
    character.write_bytes((shared_examples / "two-links.chacra.json").read_bytes())
    environment = dict(os.environ, MPLBACKEND="Agg")
    process = subprocess.Popen([sys.executable, "-m", "chacra", "serve", str(character), "--no-browser", "--port", "0"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=environment, cwd=tmp_path)
    try:
        line = process.stdout.readline()
        found = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        assert found, line + process.stderr.read() if process.poll() is not None else line
        yield int(found.group(1)), tmp_path, process
    finally:
        if process.poll() is None:
            process.send_signal(signal.SIGINT)
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        process.stdout.close()
        process.stderr.close()


def test_serve_opens_the_file_and_saves_next_to_it(running):
    port, folder, process = running
    base = f"http://127.0.0.1:{port}"
    for _ in range(100):
        try:
            session = json.load(urllib.request.urlopen(f"{base}/api/session", timeout=5))
            break
        except OSError:
            time.sleep(0.05)
    assert session["initial"]["project"]["name"] == "two-links"
    assert session["projects_folder"] == str(folder.resolve())
    page = urllib.request.urlopen(f"{base}/", timeout=5).read().decode()
    assert "/static/js/main.js" in page
    # it listens on the loopback address only
    with pytest.raises(OSError):
        other = [a for a in socket.gethostbyname_ex(socket.gethostname())[2] if not a.startswith("127.")]
        if not other:
            raise OSError("no other address to try")
        urllib.request.urlopen(f"http://{other[0]}:{port}/", timeout=2)
    process.send_signal(signal.SIGINT)
    assert process.wait(timeout=10) == 0


def test_kill_stops_the_designer_as_ctrl_c_does(running):
    """``kill PID`` (SIGTERM): the worker processes shut down, no leaked semaphores, exit 0."""
    port, folder, process = running
    base = f"http://127.0.0.1:{port}"
    for _ in range(100):
        try:
            urllib.request.urlopen(f"{base}/api/session", timeout=5)
            break
        except OSError:
            time.sleep(0.05)
    time.sleep(2)  # the live checks' workers are up
    process.send_signal(signal.SIGTERM)
    assert process.wait(timeout=20) == 0
    out = process.stdout.read()
    err = process.stderr.read()  # at EOF once every process holding it (the workers, their tracker) has ended
    assert "chacra designer stopped" in out
    assert "leaked" not in err and "resource_tracker" not in err, err
