"""Tests of chacra.formats.files: reading limits and errors, atomic writes."""

import os
import stat
import time

import numpy as np
import pytest

from chacra.errors import FormatError
from chacra.formats import files
from chacra.formats.files import (load, load_any, load_character, load_mechanism, load_motion, read_bytes,
                                 write_atomic)
from chacra.model import Character, Mechanism, Motion
from chacra.tolerances import MAX_FILE_BYTES


def message(function, *arguments):
    with pytest.raises(FormatError) as caught:
        function(*arguments)
    return str(caught.value)


# ------------------------------------------------------------ reading


def test_read_bytes(tmp_path):
    path = tmp_path / "a.json"
    path.write_bytes(b"{}")
    assert read_bytes(path) == b"{}"
    assert read_bytes(str(path)) == b"{}"


def test_missing_file(tmp_path):
    path = tmp_path / "missing.chacra.json"
    assert message(read_bytes, path) == f"{path}: no such file"


def test_directory(tmp_path):
    assert message(read_bytes, tmp_path) == f"{tmp_path}: is a directory, not a file"


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() == 0, reason="root reads every file")
def test_unreadable_file(tmp_path):
    path = tmp_path / "secret.json"
    path.write_bytes(b"{}")
    path.chmod(0)
    try:
        assert message(read_bytes, path) == f"{path}: permission denied"
    finally:
        path.chmod(stat.S_IRUSR | stat.S_IWUSR)


def test_file_larger_than_the_limit_is_refused(tmp_path):
    """(How long the refusal takes: ``python benchmarks/stages.py``.)"""
    path = tmp_path / "huge.chacra.json"
    with open(path, "wb") as stream:
        stream.truncate(21 * 1024 * 1024)
    assert message(read_bytes, path) == f"{path}: file is larger than 20 MB"


def test_file_at_the_limit_is_read(tmp_path):
    path = tmp_path / "big.json"
    with open(path, "wb") as stream:
        stream.truncate(MAX_FILE_BYTES)
    assert len(read_bytes(path)) == MAX_FILE_BYTES


def test_load_dispatches_on_format(shared_examples):
    assert isinstance(load(shared_examples / "two-links.chacra.json"), Character)
    assert isinstance(load(shared_examples / "two-links.mechanism.json"), Mechanism)
    assert isinstance(load_character(shared_examples / "two-links.chacra.json"), Character)
    assert isinstance(load_mechanism(str(shared_examples / "two-links.mechanism.json")), Mechanism)


def test_messages_name_the_path_as_given(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bird.chacra.json").write_text('{"format": "chacra-character", "version": 3}', encoding="utf-8")
    assert message(load, "bird.chacra.json") == "bird.chacra.json: version: only version 1 is supported, got 3"
    assert message(load_mechanism, "bird.chacra.json") == (
        "bird.chacra.json: format: expected 'chacra-mechanism', got 'chacra-character'"
    )
    assert message(load_character, "nest.chacra.json") == "nest.chacra.json: no such file"


def test_load_motion(tmp_path):
    motion = Motion("m", np.array([0.0, 180.0]), {"crank": np.array([[0.0, 0.0, 0.0], [180.0, 0.0, 0.0]])})
    path = tmp_path / "m.motion.json"
    motion.save(path)
    loaded = load_motion(path)
    assert loaded.steps == 2 and np.array_equal(loaded.poses["crank"], motion.poses["crank"])


def test_load_any_reads_all_three_formats(tmp_path, shared_examples):
    motion = Motion("m", np.array([0.0, 180.0]), {"crank": np.array([[0.0, 0.0, 0.0], [180.0, 0.0, 0.0]])})
    motion.save(tmp_path / "m.motion.json")
    assert isinstance(load_any(tmp_path / "m.motion.json"), Motion)
    assert isinstance(load_any(shared_examples / "two-links.chacra.json"), Character)
    assert isinstance(load_any(shared_examples / "two-links.mechanism.json"), Mechanism)
    (tmp_path / "x.json").write_text('{"format": "chacra-drawing", "version": 1}', encoding="utf-8")
    assert message(load_any, tmp_path / "x.json") == (
        f"{tmp_path / 'x.json'}: format: expected 'chacra-character', 'chacra-mechanism' or 'chacra-motion', "
        "got 'chacra-drawing'")
    assert message(load_any, tmp_path / "absent.json") == f"{tmp_path / 'absent.json'}: no such file"


# ------------------------------------------------------------ writing


def leftovers(directory):
    return sorted(path.name for path in directory.iterdir() if path.name.endswith(".tmp"))


def test_write_atomic_creates_and_replaces(tmp_path):
    path = tmp_path / "out.json"
    write_atomic(path, b"first")
    assert path.read_bytes() == b"first"
    write_atomic(str(path), b"second")
    assert path.read_bytes() == b"second"
    assert leftovers(tmp_path) == []


def test_write_atomic_keeps_the_permissions(tmp_path):
    path = tmp_path / "out.json"
    path.write_bytes(b"old")
    path.chmod(0o640)
    write_atomic(path, b"new")
    assert stat.S_IMODE(path.stat().st_mode) == 0o640


def test_new_file_follows_the_umask(tmp_path):
    previous = os.umask(0o022)
    try:
        write_atomic(tmp_path / "out.json", b"x")
    finally:
        os.umask(previous)
    assert stat.S_IMODE((tmp_path / "out.json").stat().st_mode) == 0o644


@pytest.mark.parametrize("failing", ["fsync", "replace"])
def test_failed_write_leaves_the_old_file(tmp_path, monkeypatch, failing):
    path = tmp_path / "bird.chacra.json"
    path.write_bytes(b"old content")

    def fail(*arguments):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, failing, fail)
    with pytest.raises(OSError, match="No space left"):
        write_atomic(path, b"new content that never lands")
    monkeypatch.undo()
    assert path.read_bytes() == b"old content"
    assert leftovers(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bird.chacra.json"]


def test_interrupted_write_leaves_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "bird.chacra.json"
    path.write_bytes(b"old content")
    real_fdopen = os.fdopen

    class Interrupted:
        def __init__(self, stream):
            self.stream = stream

        def __enter__(self):
            return self

        def __exit__(self, *exception):
            self.stream.close()

        def write(self, data):
            self.stream.write(data[:3])
            raise KeyboardInterrupt

    monkeypatch.setattr(files.os, "fdopen", lambda *arguments: Interrupted(real_fdopen(*arguments)))
    with pytest.raises(KeyboardInterrupt):
        write_atomic(path, b"new content")
    monkeypatch.undo()
    assert path.read_bytes() == b"old content"
    assert leftovers(tmp_path) == []


def test_write_into_a_missing_directory(tmp_path):
    with pytest.raises(FileNotFoundError):
        write_atomic(tmp_path / "no" / "out.json", b"x")


def test_model_save_writes_atomically(tmp_path, shared_examples):
    character = load_character(shared_examples / "two-links.chacra.json")
    path = tmp_path / "copy.chacra.json"
    character.save(path)
    assert path.read_bytes() == (shared_examples / "two-links.chacra.json").read_bytes()
    assert leftovers(tmp_path) == []


def test_the_formats_layer_saves_every_document(shared_examples, tmp_path):
    from chacra.formats import save, to_json

    for name in ("two-links.chacra.json", "two-links.mechanism.json"):
        document = load(shared_examples / name)
        save(document, tmp_path / name)
        assert (tmp_path / name).read_bytes() == to_json(document)
        document.save(tmp_path / f"method-{name}")  # the model's method is a thin call to it
        assert (tmp_path / f"method-{name}").read_bytes() == to_json(document)
    with pytest.raises(TypeError, match="not a chacra document: dict"):
        to_json({})


# ------------------------------------------------------------ issue 14: stale temporaries, errors naming the target


def test_stale_temporaries_of_killed_saves_are_removed_on_the_next_save(tmp_path):
    old = time.time() - files.STALE_TEMPORARY_SECONDS - 60
    stale = tmp_path / ".bird.chacra.json.0123456789ab.tmp"
    fresh = tmp_path / ".bird.chacra.json.ba9876543210.tmp"  # a save that may be in progress
    foreign = [tmp_path / ".notes.tmp", tmp_path / "bird.0123456789ab.tmp", tmp_path / ".x.0123456789AB.tmp"]
    for path in [stale, fresh, *foreign]:
        path.write_bytes(b"x" * 100)
        os.utime(path, (old, old))
    os.utime(fresh, None)
    write_atomic(tmp_path / "other.json", b"{}")
    assert not stale.exists()
    assert fresh.exists() and all(path.exists() for path in foreign)


def test_an_unwritable_target_is_named_not_the_temporary(tmp_path):
    missing = tmp_path / "no-such-folder" / "out.mechanism.json"
    with pytest.raises(OSError) as caught:
        write_atomic(missing, b"{}")
    assert caught.value.filename == str(missing)
    target = tmp_path / "a-folder"
    target.mkdir()
    with pytest.raises(OSError) as caught:
        write_atomic(target, b"{}")
    assert caught.value.filename == str(target)
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")] == []


def test_a_full_disk_names_the_target(tmp_path, monkeypatch):
    def full(descriptor):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(files.os, "fsync", full)
    target = tmp_path / "out.json"
    with pytest.raises(OSError) as caught:
        write_atomic(target, b"{}")
    assert caught.value.filename == str(target) and caught.value.strerror == "No space left on device"
    assert list(tmp_path.iterdir()) == []
