"""Tests of chacra.cli.main: the command line, run as a subprocess (``python -m chacra``) and in process."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from chacra.cli.main import main
from chacra.examples.linkages import braced_four_bar, four_bar, geared_coupler
from chacra.formats import load, parse_mechanism, parse_motion, schema
from chacra.geometry import Transform
from chacra.model import MechanismBuilder
from support.cli import cli

MECHANISM = "two-links.mechanism.json"
CHARACTER = "two-links.chacra.json"


def run(folder, *arguments, timeout=120):
    environment = dict(os.environ, MPLBACKEND="Agg")
    environment.pop("CHACRA_DEBUG", None)
    return subprocess.run([sys.executable, "-m", "chacra", *map(str, arguments)], cwd=folder, capture_output=True,
                          text=True, timeout=timeout, env=environment)


def assert_one_error_line(result, name):
    assert "Traceback" not in result.stderr and "Traceback" not in result.stdout
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    assert name in lines[0]


@pytest.fixture
def folder(tmp_path, shared_examples):
    for name in (MECHANISM, CHARACTER):
        shutil.copyfile(shared_examples / name, tmp_path / name)
    return tmp_path


class Background:
    """A command started when the module starts, so that it runs while the other tests do."""

    def __init__(self, folder, *arguments):
        self.folder = folder
        environment = dict(os.environ, MPLBACKEND="Agg")
        environment.pop("CHACRA_DEBUG", None)
        self.process = subprocess.Popen([sys.executable, "-m", "chacra", *map(str, arguments)], cwd=folder,
                                        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=environment)
        self._result = None

    def result(self):
        if self._result is None:
            stdout, stderr = self.process.communicate(timeout=180)
            self._result = subprocess.CompletedProcess(self.process.args, self.process.returncode, stdout, stderr)
        return self._result


@pytest.fixture(scope="module", autouse=True)
def background(tmp_path_factory, shared_examples):
    """``chacra simulate two-links.mechanism.json -o out`` (360 steps) and ``chacra demo -o demo-out --no-serve``."""
    simulate_folder = tmp_path_factory.mktemp("simulate")
    shutil.copyfile(shared_examples / MECHANISM, simulate_folder / MECHANISM)
    demo_folder = tmp_path_factory.mktemp("demo")
    jobs = {"simulate": Background(simulate_folder, "simulate", MECHANISM, "-o", "out"),
            "demo": Background(demo_folder, "demo", "-o", "demo-out", "--no-serve")}
    yield jobs
    for job in jobs.values():
        if job.process.poll() is None:
            job.process.kill()
        job.process.communicate()


@pytest.fixture
def simulated(background):
    job = background["simulate"]
    return job.folder, job.result()


def write_mechanism(folder, name, mechanism):
    path = folder / name
    path.write_bytes(mechanism.to_json())
    return path


def files_in(folder):
    return sorted(p.name for p in Path(folder).iterdir())


# ------------------------------------------------------------ verify


def test_verify_valid(folder):
    result = run(folder, "verify", MECHANISM)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    assert result.stdout.splitlines()[0] == f"{MECHANISM}: valid"
    assert "closest at motor angle 195.14 degrees" in result.stdout


def test_verify_valid_with_character(folder):
    result = run(folder, "verify", MECHANISM, "--character", CHARACTER)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(f"{MECHANISM}: valid")
    assert "degrees of freedom: 1" in result.stdout


def test_verify_invalid_mechanism_exits_1(folder):
    write_mechanism(folder, "locks.mechanism.json", four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0))
    result = run(folder, "verify", "locks.mechanism.json")
    assert result.returncode == 1
    assert result.stdout.splitlines()[0] == "locks.mechanism.json: not valid"
    assert "locks at motor angle 52.41 degrees" in result.stdout
    assert "Traceback" not in result.stderr


def test_verify_wrong_pose_b_exits_1(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    document = json.loads((folder / MECHANISM).read_text())
    next(b for b in document["bodies"] if b["id"] == "C2")["pose_b"]["rotation_deg"] = 10.0
    (folder / "wrong.mechanism.json").write_text(json.dumps(document))
    code, out, err = cli(["verify", "wrong.mechanism.json"], capsys)
    assert code == 1 and err == ""
    assert "pose B is not reached" in out


def test_verify_dynamics_without_mujoco_says_so_before_any_report(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    monkeypatch.setitem(sys.modules, "mujoco", None)  # an install that lost it: import mujoco fails
    code, out, err = cli(["verify", MECHANISM, "--dynamics"], capsys)
    assert code == 1 and out == ""
    assert err == "error: verify --dynamics needs MuJoCo, which chacra installs: pip install mujoco\n"


def test_mujoco_is_a_dependency_of_chacra_itself():
    # a design drives a floppy design's alternatives in MuJoCo: without it, what is designed would depend on
    # whether the test extra was installed
    import tomllib

    project = tomllib.loads((Path(__file__).parents[2] / "pyproject.toml").read_text())["project"]
    assert any(d.startswith("mujoco") for d in project["dependencies"])


@pytest.mark.parametrize("command", [["simulate", "-o", "out"], ["export", "-o", "cut"], ["analyze"]])
def test_a_mechanism_that_cannot_turn_is_named_with_what_to_run(folder, capsys, monkeypatch, command):
    monkeypatch.chdir(folder)
    write_mechanism(folder, "locks.mechanism.json", four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0))
    code, out, err = cli([command[0], "locks.mechanism.json", *command[1:]], capsys)
    assert code == 1
    assert err.startswith("error: locks.mechanism.json: the mechanism locks at motor angle 52.41 degrees")
    assert err.endswith("; chacra verify locks.mechanism.json lists what is wrong with it\n")
    assert err.count("\n") == 1


# ------------------------------------------------------------ invalid files


def not_json(folder):
    (folder / "bad.mechanism.json").write_text("{\"format\": \"chacra-mechanism\",")
    return "bad.mechanism.json"


def missing_key(folder):
    document = json.loads((folder / MECHANISM).read_text())
    del document["ground"]
    (folder / "nokey.mechanism.json").write_text(json.dumps(document))
    return "nokey.mechanism.json"


def unknown_body(folder):
    document = json.loads((folder / MECHANISM).read_text())
    document["joints"][2]["body_b"] = "ghost"
    (folder / "ghost.mechanism.json").write_text(json.dumps(document))
    return "ghost.mechanism.json"


def too_large(folder):
    text = (folder / MECHANISM).read_text()
    padding = 20 * 1024 * 1024 + 1 - len(text.encode())
    (folder / "huge.mechanism.json").write_text(text[:-1] + " " * padding + "}")
    return "huge.mechanism.json"


def missing_file(folder):
    return "absent.mechanism.json"


def a_directory(folder):
    (folder / "dir.mechanism.json").mkdir()
    return "dir.mechanism.json"


def wrong_kind(folder):
    return CHARACTER


INVALID = {"not-json": not_json, "missing-key": missing_key, "unknown-body": unknown_body, "too-large": too_large,
           "missing-file": missing_file, "directory": a_directory, "character-not-mechanism": wrong_kind}
REASONS = {"not-json": "not valid JSON", "missing-key": "missing key 'ground'", "unknown-body": "unknown body 'ghost'",
           "too-large": "larger than 20 MB", "missing-file": "no such file", "directory": "is a directory",
           "character-not-mechanism": "expected 'chacra-mechanism'"}


@pytest.mark.parametrize("case", ["not-json", "missing-key", "unknown-body", "too-large", "missing-file"])
def test_verify_invalid_file_exits_2(folder, case):
    name = INVALID[case](folder)
    result = run(folder, "verify", name)
    assert result.returncode == 2
    assert_one_error_line(result, name)
    assert REASONS[case] in result.stderr
    assert result.stdout == ""


def test_simulate_invalid_file_exits_2_and_writes_nothing(folder):
    name = unknown_body(folder)
    before = files_in(folder)
    result = run(folder, "simulate", name, "-o", "out", "--steps", "12")
    assert result.returncode == 2
    assert_one_error_line(result, name)
    assert files_in(folder) == before


class Captured:
    def __init__(self, code, out, err):
        self.returncode, self.stdout, self.stderr = code, out, err


IN_PROCESS_CASES = [(command, case) for command in ("verify", "simulate", "validate") for case in INVALID
                    if not (command == "validate" and case == "character-not-mechanism")]


@pytest.mark.parametrize("command, case", IN_PROCESS_CASES)
def test_invalid_files_in_process(folder, capsys, monkeypatch, command, case):
    monkeypatch.chdir(folder)
    name = INVALID[case](folder)
    before = files_in(folder)
    arguments = [command, name] + (["-o", "out", "--steps", "6"] if command == "simulate" else [])
    result = Captured(*cli(arguments, capsys))
    assert result.returncode == 2
    assert_one_error_line(result, name)
    assert REASONS[case] in result.stderr
    assert result.stdout == ""
    assert files_in(folder) == before


@pytest.mark.parametrize("command", ["verify", "export", "analyze", "simulate"])
def test_a_character_given_for_a_mechanism_says_design_it_first(folder, capsys, monkeypatch, command):
    monkeypatch.chdir(folder)
    result = Captured(*cli([command, CHARACTER, "-o", "out"] if command in ("export", "simulate") else
                           [command, CHARACTER], capsys))
    assert result.returncode == 2
    assert result.stderr == (f"error: {CHARACTER}: format: expected 'chacra-mechanism', got 'chacra-character'; "
                             f"it is a character: design it first (chacra design {CHARACTER} -o "
                             "two-links.mechanism.json)\n")


def test_a_mechanism_given_for_a_character_says_it_is_designed(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    result = Captured(*cli(["design", MECHANISM, "-o", "again.json"], capsys))
    assert result.returncode == 2
    assert result.stderr == (f"error: {MECHANISM}: format: expected 'chacra-character', got 'chacra-mechanism'; "
                             "it is a mechanism, already designed: export, verify, simulate or analyze it\n")


def test_verify_invalid_character_exits_2(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    (folder / "bad.chacra.json").write_text("[1, 2")
    result = Captured(*cli(["verify", MECHANISM, "--character", "bad.chacra.json"], capsys))
    assert result.returncode == 2
    assert_one_error_line(result, "bad.chacra.json")


# ------------------------------------------------------------ every invalid input of the engine issue, end to end
#
# Each case edits the shared example and names the exact one-line message that every command reading the
# file prints: "error: FILE: JSON-PATH: reason", exit code 2, nothing on stdout and no file written.


def edit_set(*path_and_value):
    *path, value = path_and_value

    def edit(document):
        *parents, last = path
        for key in parents:
            document = document[key]
        document[last] = value

    return edit


def edit_delete(*path):
    def edit(document):
        *parents, last = path
        for key in parents:
            document = document[key]
        del document[last]

    return edit


def edit_append(*path_and_value):
    *path, value = path_and_value

    def edit(document):
        for key in path:
            document = document[key]
        document.append(value)

    return edit


BOW_TIE = [[0, 0], [30, 0], [0, 10], [10, 10]]

MECHANISM_REFUSALS = {
    "not-json": (None, "not valid JSON: expecting property name enclosed in double quotes at line 1, column 31"),
    "wrong-format": (edit_set("format", "chacra-character"), "format: expected 'chacra-mechanism', got 'chacra-character'; "
                     "it is a character: design it first (chacra design wrong-format.mechanism.json -o "
                     "wrong-format.designed.json)"),
    "wrong-version": (edit_set("version", 2), "version: only version 1 is supported, got 2"),
    "missing-key": (edit_delete("joints"), "missing key 'joints'"),
    "wrong-type": (edit_set("bodies", 1, "pose_a", "rotation_deg", "25"),
                   "bodies[1].pose_a.rotation_deg: expected a number, got a string"),
    "nan": (edit_set("bodies", 3, "pose_a", "translation", 0, float("nan")),
            "bodies[3].pose_a.translation[0]: NaN and infinite numbers are not allowed"),
    "infinite": (edit_set("joints", 0, "point_a", 1, float("inf")),
                 "joints[0].point_a[1]: NaN and infinite numbers are not allowed"),
    "duplicate-id": (edit_set("bodies", 4, "id", "crank01"), "bodies[4].id: duplicate id 'crank01' (also used by bodies[3])"),
    "empty-id": (edit_set("joints", 0, "id", ""), "joints[0].id: an id must not be empty"),
    "unknown-ground": (edit_set("ground", "base"), "ground: unknown body 'base'"),
    "unknown-joint-body": (edit_set("joints", 2, "body_b", "ghost"), "joints[2].body_b: unknown body 'ghost'"),
    "unknown-gear-joint": (edit_set("gears", [{"joint_a": "j1", "joint_b": "jx", "ratio": 2}]),
                           "gears[0].joint_b: unknown joint 'jx'"),
    "unknown-motor-joint": (edit_set("motor", "joint", "j99"), "motor.joint: unknown joint 'j99'"),
    "few-vertices": (edit_set("bodies", 1, "outline", [[0, 0], [1, 0]]),
                     "bodies[1].outline: a polygon needs at least 3 vertices, got 2"),
    "zero-area": (edit_set("bodies", 1, "outline", [[0, 0], [10, 0], [20, 0]]), "bodies[1].outline: polygon has zero area"),
    "self-intersection": (edit_set("bodies", 2, "outline", BOW_TIE),
                          "bodies[2].outline: polygon intersects itself at (7.5, 7.5)"),
    "motor-off-the-ground": (edit_set("motor", "joint", "j3"),
                             "motor.joint: the motor joint 'j3' must hold the ground 'C0' (it joins 'L01' and 'C1')"),
    "over-20-MB": ("huge", "file is larger than 20 MB"),
}

CHARACTER_REFUSALS = {
    "not-json": (None, "not valid JSON: expecting property name enclosed in double quotes at line 1, column 31"),
    "wrong-format": (edit_set("format", "chacra-mechanism"), "format: expected 'chacra-character', got 'chacra-mechanism'; "
                     "it is a mechanism, already designed: export, verify, simulate or analyze it"),
    "wrong-version": (edit_set("version", "1"), "version: only version 1 is supported, got '1'"),
    "missing-key": (edit_delete("root"), "missing key 'root'"),
    "wrong-type": (edit_set("components", 0, "outline", 1, 0, "12"),
                   "components[0].outline[1][0]: expected a number, got a string"),
    "nan": (edit_set("poses", "b", "C1", "rotation_deg", float("nan")),
            "poses.b.C1.rotation_deg: NaN and infinite numbers are not allowed"),
    "infinite": (edit_set("components", 1, "outline", 2, 1, float("-inf")),
                 "components[1].outline[2][1]: NaN and infinite numbers are not allowed"),
    "duplicate-id": (edit_set("components", 2, "id", "C1"), "components[2].id: duplicate id 'C1' (also used by components[1])"),
    "empty-id": (edit_set("components", 1, "id", ""), "components[1].id: an id must not be empty"),
    "unknown-root": (edit_set("root", "C9"), "root: unknown component 'C9'"),
    "unknown-connection-parent": (edit_set("connections", 1, "parent", "wing"),
                                  "connections[1].parent: unknown component 'wing'"),
    "unknown-connection-child": (edit_set("connections", 1, "child", "wing"),
                                 "connections[1].child: unknown component 'wing'"),
    "unknown-pose-component": (edit_set("poses", "b", "boom", {"rotation_deg": 25, "translation": [0, 0]}),
                               "poses.b.boom: unknown component 'boom'"),
    "cycle": (edit_set("connections", [{"parent": "C2", "child": "C1"}, {"parent": "C1", "child": "C2"}]),
              "connections[1]: the connections form a cycle (C2 -> C1 -> C2) that the root 'C0' does not reach"),
    "orphan": (edit_delete("connections", 1),
               "components[2]: component 'C2' is not connected to the root 'C0' (no connection has it as child)"),
    "second-parent": (edit_append("connections", {"parent": "C0", "child": "C2"}),
                      "connections[2].child: second parent for 'C2': 'C0' here and 'C1' in connections[1]"),
    "few-vertices": (edit_set("components", 1, "outline", [[0, 0], [1, 0]]),
                     "components[1].outline: a polygon needs at least 3 vertices, got 2"),
    "zero-area": (edit_set("components", 1, "outline", [[1, 1]] * 4), "components[1].outline: polygon has zero area"),
    "self-intersection": (edit_set("components", 2, "outline", BOW_TIE),
                          "components[2].outline: polygon intersects itself at (7.5, 7.5)"),
    "symmetric-bow-tie": (edit_set("components", 2, "outline", [[0, 0], [10, 10], [10, 0], [0, 10]]),
                          "components[2].outline: polygon intersects itself at (5.0, 5.0)"),
    "root-moves": (edit_set("poses", "b", "C0", {"rotation_deg": 10, "translation": [0, 0]}),
                   "poses.b.C0: the root 'C0' must not move: its pose a and pose b differ"),
    "over-20-MB": ("huge", "file is larger than 20 MB"),
}


def refused_file(folder, original, name, edit):
    """Write the shared example ``original`` changed by ``edit`` (None: broken JSON; "huge": padded past 20 MB)."""
    text = (folder / original).read_text()
    if edit is None:
        kind = "chacra-character" if original == CHARACTER else "chacra-mechanism"
        (folder / name).write_text('{"format": "%s",' % kind)  # cut off after the first key
    elif edit == "huge":
        (folder / name).write_text(text[:-1] + " " * (20 * 1024 * 1024 + 1 - len(text.encode())) + "}")
    else:
        document = json.loads(text)
        edit(document)
        (folder / name).write_text(json.dumps(document))
    return name


def assert_refused(result, name, reason):
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert result.stderr == f"error: {name}: {reason}\n"
    assert result.stdout == ""


@pytest.mark.parametrize("case", list(MECHANISM_REFUSALS))
def test_every_invalid_mechanism_is_refused_by_every_command(folder, capsys, monkeypatch, case):
    monkeypatch.chdir(folder)
    edit, reason = MECHANISM_REFUSALS[case]
    name = refused_file(folder, MECHANISM, f"{case}.mechanism.json", edit)
    before = files_in(folder)
    for arguments in (["verify", name], ["simulate", name, "-o", "out", "--steps", "6"]):
        assert_refused(Captured(*cli(arguments, capsys)), name, reason)
    # validate reads whatever format a file names: this one is then checked, and refused, as a character
    validated = "missing key 'name'" if case == "wrong-format" else reason
    assert_refused(Captured(*cli(["validate", name], capsys)), name, validated)
    assert files_in(folder) == before


@pytest.mark.parametrize("case", list(CHARACTER_REFUSALS))
def test_every_invalid_character_is_refused_by_every_command(folder, capsys, monkeypatch, case):
    monkeypatch.chdir(folder)
    edit, reason = CHARACTER_REFUSALS[case]
    name = refused_file(folder, CHARACTER, f"{case}.chacra.json", edit)
    before = files_in(folder)
    # validate reads whatever format a file names: this one is then checked, and refused, as a mechanism
    validated = "missing key 'character'" if case == "wrong-format" else reason
    assert_refused(Captured(*cli(["validate", name], capsys)), name, validated)
    assert_refused(Captured(*cli(["verify", MECHANISM, "--character", name], capsys)), name, reason)
    assert files_in(folder) == before


def test_validate_refuses_an_unknown_format(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    name = refused_file(folder, CHARACTER, "drawing.chacra.json", edit_set("format", "chacra-drawing"))
    assert_refused(Captured(*cli(["validate", name], capsys)), name,
                   "format: expected 'chacra-character', 'chacra-mechanism' or 'chacra-motion', got 'chacra-drawing'")


@pytest.mark.parametrize("case", ["wrong-version", "root-moves"])
def test_invalid_character_exits_2_as_a_process(folder, case):
    """The same refusals through ``python -m chacra``: the process exit code and no traceback."""
    edit, reason = CHARACTER_REFUSALS[case]
    name = refused_file(folder, CHARACTER, f"{case}.chacra.json", edit)
    result = run(folder, "verify", MECHANISM, "--character", name)
    assert_refused(result, name, reason)


# ------------------------------------------------------------ usage errors


USAGE_ERRORS = [
    [], ["frobnicate"], ["verify"], ["simulate", MECHANISM], ["schema", "bogus"], ["schema"], ["verify", MECHANISM, "--bogus"], ["validate"],
]


@pytest.mark.parametrize("arguments", [[], ["simulate", MECHANISM, "-o", "x", "--steps", "0"]])
def test_usage_errors_exit_2(folder, arguments):
    result = run(folder, *arguments)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert result.stderr.splitlines()[-1].startswith("error: ")
    assert not (folder / "x.motion.json").exists()


@pytest.mark.parametrize("arguments", USAGE_ERRORS)
def test_usage_errors_in_process(folder, capsys, monkeypatch, arguments):
    monkeypatch.chdir(folder)
    code, out, err = cli(arguments, capsys)
    assert code == 2
    assert err.splitlines()[-1].startswith("error: ")
    assert err.splitlines()[0].startswith("usage: chacra")
    assert not (folder / "x.motion.json").exists()


def test_help_exits_0(capsys):
    code, out, _ = cli(["--help"], capsys)
    assert code == 0
    for command in ("simulate", "verify", "schema", "validate", "demo"):
        assert command in out


# ------------------------------------------------------------ simulate


def test_simulate_writes_the_files(simulated, shared_examples):
    folder, result = simulated
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    for suffix in (".motion.json", ".svg", ".gif"):
        assert (folder / f"out{suffix}").stat().st_size > 0
    if (folder / "out.mp4").exists():
        assert (folder / "out.mp4").stat().st_size > 0
        assert "out.mp4" in result.stdout
    else:
        assert "no .mp4" in result.stdout
    assert (folder / "out.svg").read_text().lstrip().startswith(("<?xml", "<svg"))
    assert (folder / "out.gif").read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    assert not [name for name in files_in(folder) if name.endswith(".tmp")]


def test_simulate_motion_file(simulated):
    folder, result = simulated
    assert result.returncode == 0, result.stderr
    motion = parse_motion((folder / "out.motion.json").read_bytes(), "out.motion.json")
    mechanism = parse_mechanism((folder / MECHANISM).read_bytes())
    assert motion.steps == 360
    assert np.allclose(motion.motor_deg, np.arange(360.0))
    assert set(motion.poses) == {body.id for body in mechanism.bodies}
    for body in mechanism.bodies:
        rows = motion.poses[body.id]
        assert rows.shape == (360, 3)
        assert Transform.from_row(rows[0]).is_close(body.pose_a, 1e-9)
    document = json.loads((folder / "out.motion.json").read_text())
    assert document["format"] == "chacra-motion" and document["version"] == 1 and document["steps"] == 360
    assert document["mechanism"] == "two-links"


def test_simulate_steps(folder):
    result = run(folder, "simulate", MECHANISM, "--steps", "36", "-o", "short")
    assert result.returncode == 0, result.stderr
    motion = parse_motion((folder / "short.motion.json").read_bytes())
    assert motion.steps == 36
    assert np.allclose(motion.motor_deg, np.arange(36) * 10.0)


def test_simulate_output_in_a_new_folder(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["simulate", MECHANISM, "--steps", "8", "-o", "sub/dir/anim"], capsys)
    assert code == 0, err
    assert (folder / "sub" / "dir" / "anim.motion.json").exists()
    # a line per file, each said as it is written (the animations take a while), the motion first
    prefix = os.path.join("sub", "dir", "anim")
    expected = [f"wrote {prefix}{suffix}" for suffix in (".motion.json", ".svg", ".gif", ".mp4")]
    assert out.splitlines() == expected[:len(out.splitlines())] and len(out.splitlines()) >= 3


def test_simulate_locking_mechanism_exits_1_and_writes_nothing(folder):
    write_mechanism(folder, "locks.mechanism.json", four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0))
    before = files_in(folder)
    result = run(folder, "simulate", "locks.mechanism.json", "-o", "locked")
    assert result.returncode == 1
    assert_one_error_line(result, "locks at motor angle 52.41 degrees")
    assert files_in(folder) == before


def test_simulate_undetermined_mechanism_exits_1(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    document = json.loads((folder / MECHANISM).read_text())
    document["joints"] = [j for j in document["joints"] if j["id"] != "j9"]  # C2 now swings freely
    (folder / "loose.mechanism.json").write_text(json.dumps(document))
    result = Captured(*cli(["simulate", "loose.mechanism.json", "-o", "loose"], capsys))
    assert result.returncode == 1
    assert_one_error_line(result, "degrees of freedom")
    assert result.stderr == ("error: loose.mechanism.json: the mechanism has 3 degrees of freedom, not 1: the motor "
                             "does not determine every body; free to move: C2, L12; chacra verify loose.mechanism.json "
                             "lists what is wrong with it\n")
    assert not (folder / "loose.motion.json").exists()
    code, out, err = cli(["verify", "loose.mechanism.json"], capsys)
    assert code == 1 and err == ""
    assert "  problem: the mechanism has 3 degrees of freedom, not 1" in out.splitlines()
    assert "  degrees of freedom: 3" in out.splitlines()


# ------------------------------------------------------------ valid mechanisms that fail: exit 1, with the motor angle


def triad():
    """A plate held by two rockers and pushed from the crank: an Assur triad, which only Newton's method solves."""
    builder = MechanismBuilder("triad", ground="frame")
    axle, left_pivot, right_pivot = np.array([-30.0, 30.0]), np.array([-10.0, 80.0]), np.array([30.0, 85.0])
    tip, left, right, push = np.array([-25.0, 30.0]), np.array([-10.0, 50.0]), np.array([30.0, 50.0]), np.array([5.0, 30.0])
    builder.add_body("frame", "component", Transform(), Transform(), outline=[[-50, 0], [50, 0], [50, 100], [-50, 100]])
    builder.add_bar("crank", "crank", axle, tip)
    builder.add_body("plate", "component", Transform(0.0, tuple(push)), Transform(0.0, tuple(push)),
                     outline=[left - push, right - push, [0.0, -5.0]])
    builder.add_bar("left", "rocker", left_pivot, left)
    builder.add_bar("right", "rocker", right_pivot, right)
    builder.add_bar("push", "bar", tip, push)
    builder.motor(builder.pin("frame", "crank", axle, "motor"))
    for pair, point in ((("frame", "left"), left_pivot), (("left", "plate"), left), (("frame", "right"), right_pivot),
                        (("right", "plate"), right), (("crank", "push"), tip), (("push", "plate"), push)):
        builder.pin(*pair, point)
    return builder.build()


FAILING = {
    # name: (mechanism, verify arguments, the problem line, the simulate error line or None when it simulates)
    "singular-on-a-step": (lambda: four_bar(20.0, 40.0, 30.0, 50.0, input_deg=0.0), [],
                           "the mechanism passes a singular configuration at motor angle 180.00 degrees (rocker, coupler)",
                           None),
    "singular-between-steps": (lambda: four_bar(20.0, 40.0, 30.0, 50.0, input_deg=0.5), [],
                               "the mechanism passes a singular configuration at motor angle 179.50 degrees "
                               "(rocker, coupler)", None),
    "lock": (lambda: four_bar(40.0, 30.0, 45.0, 50.0, input_deg=60.0), [],
             "the mechanism locks at motor angle 52.41 degrees (rocker, coupler)",
             "the mechanism locks at motor angle 52.41 degrees (rocker, coupler cannot follow)"),
    "lock-between-steps": (lambda: four_bar(20.0, 40.0, 29.9999, 50.0, input_deg=0.5), [],
                           "the mechanism locks at motor angle 179.29 degrees (rocker, coupler)",
                           "the mechanism locks at motor angle 179.29 degrees (rocker, coupler cannot follow)"),
    "no-degree-of-freedom": (braced_four_bar, [], "the mechanism has 0 degrees of freedom, not 1",
                             "the mechanism has 0 degrees of freedom, not 1: its constraints leave the motor no room "
                             "to turn"),
}


@pytest.mark.parametrize("case", list(FAILING))
def test_valid_mechanism_that_fails_exits_1(folder, capsys, monkeypatch, case):
    monkeypatch.chdir(folder)
    make, extra, problem, simulate_error = FAILING[case]
    name = write_mechanism(folder, f"{case}.mechanism.json", make()).name
    code, out, err = cli(["verify", name, *extra], capsys)
    assert (code, err) == (1, "")
    lines = out.splitlines()
    assert lines[0] == f"{name}: not valid"
    assert f"  problem: {problem}" in lines
    before = files_in(folder)
    code, out, err = cli(["simulate", name, "-o", case, "--steps", "360"], capsys)
    if simulate_error is None:  # a singular configuration does not stop the motion: the files are written
        assert code == 0 and (folder / f"{case}.motion.json").exists()
        assert err.startswith("warning: singular configuration at motor angle ")  # ... with a warning
        assert err.rstrip().endswith("; run chacra verify for the report")
    else:
        assert (code, out, err) == (1, "", f"error: {name}: {simulate_error}; chacra verify {name} lists what is "
                                           f"wrong with it\n")
        assert files_in(folder) == before


def test_branch_jump_exits_1_with_its_angle(folder, capsys, monkeypatch):
    """Newton's method allowed no halving (monkeypatched) cannot follow the triad in 30-degree steps."""
    import chacra.kinematics.newton as newton

    monkeypatch.chdir(folder)
    name = write_mechanism(folder, "triad.mechanism.json", triad()).name
    assert cli(["verify", name, "--steps", "12"], capsys)[0] == 0  # with halving it follows its branch
    monkeypatch.setattr(newton, "NEWTON_MAX_HALVINGS", 0)
    code, out, err = cli(["verify", name, "--steps", "12"], capsys)
    assert (code, err) == (1, "")
    assert "  problem: the mechanism jumps to another assembly branch at motor angle 30.00 degrees" in out.splitlines()
    assert "  branch jumps: 30.00 degrees" in out.splitlines()


def test_verify_two_links_report(folder, capsys, monkeypatch):
    """The shared example: valid, one degree of freedom, pose B reached at about 195 degrees, back in pose A."""
    monkeypatch.chdir(folder)
    code, out, err = cli(["verify", MECHANISM, "--character", CHARACTER], capsys)
    assert (code, err) == (0, "")
    lines = out.splitlines()
    assert lines[0] == f"{MECHANISM}: valid"
    assert "  degrees of freedom: 1" in lines
    assert any(line.startswith("  pose B: reached, closest at motor angle 195.14 degrees, error 0.00")
               and line.endswith("(tolerance 1.00 mm)") for line in lines)
    assert "  back in pose A after a full turn: yes (error 0.0000 mm)" in lines
    assert {"  lock: none", "  singular configurations: none", "  branch jumps: none"} <= set(lines)
    assert not any("problem" in line for line in lines)


def test_simulate_two_links_reaches_pose_b(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["simulate", MECHANISM, "-o", "two"], capsys)
    assert (code, err) == (0, "")
    motion = parse_motion((folder / "two.motion.json").read_bytes())
    mechanism = parse_mechanism((folder / MECHANISM).read_bytes())
    assert motion.steps == 360 and np.allclose(motion.motor_deg, np.arange(360.0))
    # at the step nearest 195 degrees every component is next to its pose B
    for body in mechanism.components:
        near = Transform.from_row(motion.poses[body.id][195])
        assert np.max(np.abs(near.apply(body.outline) - body.pose_b.apply(body.outline))) < 1.5


# ------------------------------------------------------------ schema, validate, demo


@pytest.mark.parametrize("kind", ["character", "mechanism"])
def test_schema(folder, kind):
    result = run(folder, "schema", kind)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout) == schema(kind)


@pytest.mark.parametrize("kind", ["character", "mechanism", "motion"])
def test_schema_in_process(capsys, kind):
    code, out, _ = cli(["schema", kind], capsys)
    assert code == 0
    assert json.loads(out) == schema(kind)


def test_validate_valid_file(folder):
    result = run(folder, "validate", MECHANISM)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == f"{MECHANISM}: a valid mechanism file"


@pytest.mark.parametrize("name, kind", [(MECHANISM, "mechanism"), (CHARACTER, "character")])
def test_validate_valid_files_in_process(folder, capsys, monkeypatch, name, kind):
    monkeypatch.chdir(folder)
    code, out, err = cli(["validate", name], capsys)
    assert code == 0, err
    assert out.strip() == f"{name}: a valid {kind} file"


def test_validate_a_motion_file(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    assert cli(["simulate", MECHANISM, "--steps", "6", "-o", "small"], capsys)[0] == 0
    code, out, err = cli(["validate", "small.motion.json"], capsys)
    assert code == 0, err
    assert out.strip() == "small.motion.json: a valid motion file"


def test_demo(background):
    job = background["demo"]
    tmp_path, result = job.folder, job.result()
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    written = files_in(tmp_path / "demo-out")
    suffixes = {suffix for suffix in (".mechanism.json", ".motion.json", ".svg", ".gif")
                if any(name.endswith(suffix) for name in written)}
    assert suffixes == {".mechanism.json", ".motion.json", ".svg", ".gif"}
    assert "cut" in written, "the demo writes its cut sheets into cut/"
    cut = tmp_path / "demo-out" / "cut"
    assert any(p.suffix == ".svg" for p in cut.iterdir()) and any(p.suffix == ".pdf" for p in cut.iterdir())
    assert f"cut and assembly files into {Path('demo-out') / 'cut'}" in result.stdout
    for name in written:
        path = tmp_path / "demo-out" / name
        if path.is_dir():
            continue
        assert path.stat().st_size > 0
        assert f"wrote {Path('demo-out') / name}" in result.stdout
        if name.endswith((".mechanism.json", ".chacra.json")):
            load(path)
        if name.endswith(".motion.json"):
            assert parse_motion(path.read_bytes()).steps == 360
    assert "valid" in result.stdout


# ------------------------------------------------------------ in process: atomic writes


def test_main_in_process(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    assert main(["verify", MECHANISM, "--steps", "90"]) == 0
    assert capsys.readouterr().out.startswith(f"{MECHANISM}: valid")
    assert main(["verify", "absent.json"]) == 2
    assert capsys.readouterr().err == "error: absent.json: no such file\n"


def test_rendering_failure_leaves_no_partial_file(folder, capsys, monkeypatch):
    import chacra.render as render  # the jobs load the renderers when they write pictures

    monkeypatch.chdir(folder)
    assert main(["simulate", MECHANISM, "--steps", "12", "-o", "anim"]) == 0
    capsys.readouterr()
    old = {name: (folder / name).read_bytes() for name in ("anim.motion.json", "anim.svg", "anim.gif")}

    def broken_gif(mechanism, motion):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(render, "gif_bytes", broken_gif)
    assert main(["simulate", MECHANISM, "--steps", "24", "-o", "anim"]) == 1
    error = capsys.readouterr().err
    assert error.startswith("error: ") and "No space left on device" in error and len(error.splitlines()) == 1
    # the GIF is the old one, whole; no temporary file is left behind
    assert (folder / "anim.gif").read_bytes() == old["anim.gif"]
    assert not [name for name in files_in(folder) if name.endswith(".tmp") or name.startswith(".")]
    # the files written before the failure are complete documents
    assert parse_motion((folder / "anim.motion.json").read_bytes()).steps == 24


def test_failure_during_a_write_keeps_the_old_file(folder, capsys, monkeypatch):
    import chacra.formats.files as files

    monkeypatch.chdir(folder)
    assert main(["simulate", MECHANISM, "--steps", "12", "-o", "anim"]) == 0
    capsys.readouterr()
    old = (folder / "anim.motion.json").read_bytes()
    written = []

    def fail_after_writing(target, temporary):
        written.append(Path(temporary).stat().st_size)  # the data is in the temporary file already
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(files, "_copy_mode", fail_after_writing)
    assert main(["simulate", MECHANISM, "--steps", "24", "-o", "anim"]) == 1
    assert "Input/output error" in capsys.readouterr().err
    assert written and written[0] > 0
    assert (folder / "anim.motion.json").read_bytes() == old
    assert not [name for name in files_in(folder) if name.endswith(".tmp")]


def test_failure_on_a_new_file_creates_nothing(folder, capsys, monkeypatch):
    import chacra.formats.files as files

    monkeypatch.chdir(folder)

    def fail(target, temporary):
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(files, "_copy_mode", fail)
    assert main(["simulate", MECHANISM, "--steps", "12", "-o", "fresh"]) == 1
    capsys.readouterr()
    assert files_in(folder) == sorted([MECHANISM, CHARACTER])


# ------------------------------------------------------------ valid files that crash (bugs in src)


def change_point_file(folder):
    return write_mechanism(folder, "change.mechanism.json", four_bar(20.0, 40.0, 30.0, 50.0, input_deg=0.0)).name


def geared_coupler_file(folder):
    return write_mechanism(folder, "geared.mechanism.json", geared_coupler()).name
def test_verify_change_point_gives_a_report(folder, capsys, monkeypatch):
    """A change point sampled exactly at a step (crank angle 180 degrees) is reported, not a numpy traceback."""
    monkeypatch.chdir(folder)
    code, out, err = cli(["verify", change_point_file(folder)], capsys)
    assert code == 1 and err == ""
    assert "passes a singular configuration at motor angle 180.00 degrees (rocker, coupler)" in out


def test_simulate_gear_on_a_coupler(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["simulate", geared_coupler_file(folder), "--steps", "12", "-o", "geared"], capsys)
    assert code == 0, err
    motion = parse_motion((folder / "geared.motion.json").read_bytes())
    # the gear turns twice the motor relative to the coupler that carries it
    relative = motion.poses["gear"][:, 0] - motion.poses["coupler"][:, 0]
    assert np.allclose(relative - relative[0], 2.0 * motion.motor_deg, atol=1e-6)


# ------------------------------------------------------------ issue 14: limits, the top-level guard, files

REPRO = Path(__file__).resolve().parent.parent / "data" / "repro"


@pytest.mark.parametrize(("name", "reason"), [
    ("huge-coordinates.chacra.json", "components[1].outline[0][0]: a coordinate (mm) must be from -1e+06 to 1e+06, got 1e+308"),
    ("lone-surrogate-name.chacra.json", "name: text is not valid Unicode (a lone surrogate \\ud800 at character 0)"),
])
def test_repro_files_are_refused_by_every_command(tmp_path, name, reason):
    shutil.copyfile(REPRO / name, tmp_path / name)
    for arguments in (["validate", name], ["design", name, "-o", "x.mechanism.json"],
                      ["design", name, "--no-fabricate", "-o", "x.mechanism.json"]):
        result = run(tmp_path, *arguments)
        assert result.returncode == 2, result.stderr
        assert result.stderr == f"error: {name}: {reason}\n"
    assert not (tmp_path / "x.mechanism.json").exists()


@pytest.mark.parametrize(("arguments", "message"), [
    (["design", CHARACTER, "-o", "x.json", "--seed", "-1"], "argument --seed: must be a whole number from 0 to 4294967295, got -1"),
    (["design", CHARACTER, "-o", "x.json", "--seed", str(2**32)], "argument --seed: must be a whole number from 0 to 4294967295"),
    (["design", CHARACTER, "-o", "x.json", "--pin", "x"], "error: argument --pin: expected a number, got 'x'"),
    (["export", MECHANISM, "-o", "x.json", "--thickness", "thick"],
     "error: argument --thickness: expected a number, got 'thick'"),
    (["verify", MECHANISM, "--steps", "1000000000000"], "argument --steps: must be a whole number from 1 to 100,000, got 1000000000000"),
    (["simulate", MECHANISM, "-o", "x", "--steps", "100001"], "argument --steps: must be a whole number from 1 to 100,000"),
    (["design", CHARACTER, "-o", ""], "error: -o: the output name is empty"),
    (["simulate", MECHANISM, "-o", " "], "error: -o: the output name is empty"),
    (["examples", "dragon-neck", "-o", ""], "error: -o: the output name is empty"),
])
def test_options_out_of_range_are_usage_errors(folder, capsys, monkeypatch, arguments, message):
    monkeypatch.chdir(folder)
    code, out, err = cli(arguments, capsys)
    assert code == 2 and "Traceback" not in err
    assert message in err.splitlines()[-1]
    assert not (folder / "x.json").exists()


def test_seed_minus_one_as_a_process(folder):
    result = run(folder, "design", CHARACTER, "-o", "x.json", "--seed", "-1")
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.splitlines()[-1] == "error: argument --seed: must be a whole number from 0 to 4294967295, got -1"


def test_the_output_may_not_replace_the_input(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    before = (folder / CHARACTER).read_bytes()
    for output in (CHARACTER, f"./{CHARACTER}", str(folder / CHARACTER)):
        code, out, err = cli(["design", CHARACTER, "-o", output], capsys)
        assert code == 2
        assert err == f"error: {output}: the output would replace the input file {CHARACTER}; choose another -o\n"
    os.link(folder / CHARACTER, folder / "hard-link.json")
    assert cli(["design", CHARACTER, "-o", "hard-link.json"], capsys)[0] == 2
    assert (folder / CHARACTER).read_bytes() == before
    # simulate writes PREFIX.motion.json and friends: a prefix that would overwrite its input is refused
    shutil.copyfile(folder / MECHANISM, folder / "m.motion.json")
    code, out, err = cli(["simulate", "m.motion.json", "-o", "m"], capsys)
    assert code == 2 and "would replace the input file m.motion.json" in err


def test_an_unexpected_error_is_one_line_exit_3(folder, capsys, monkeypatch):
    import chacra.app.design as design_path

    def broken(mechanism, settings=None):  # as the collinear-pins crash of issue 14 did
        raise AttributeError("'GeometryCollection' object has no attribute 'exterior'")

    monkeypatch.chdir(folder)
    monkeypatch.delenv("CHACRA_DEBUG", raising=False)
    monkeypatch.setattr(design_path, "plan_fabrication", broken)
    code, out, err = cli(["design", CHARACTER, "-o", "x.mechanism.json"], capsys)
    assert code == 3
    assert err == "error: internal error in design (app.design): AttributeError; please report\n"
    assert not (folder / "x.mechanism.json").exists()
    monkeypatch.setenv("CHACRA_DEBUG", "1")  # for a developer: the traceback
    with pytest.raises(AttributeError):
        main(["design", CHARACTER, "-o", "x.mechanism.json"])


def test_internal_error_as_a_process_has_no_traceback(folder, tmp_path):
    # a sitecustomize that breaks the solver: the process must still print one line and exit 3
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(
        "import chacra.kinematics as k\n"
        "def broken(*a, **o):\n    raise ZeroDivisionError('boom')\n"
        "import chacra.app.jobs as jobs\njobs.simulate = broken\n")
    environment = dict(os.environ, MPLBACKEND="Agg", PYTHONPATH=f"{hook}{os.pathsep}{os.environ.get('PYTHONPATH', '')}")
    environment.pop("CHACRA_DEBUG", None)
    result = subprocess.run([sys.executable, "-m", "chacra", "simulate", MECHANISM, "-o", "x", "--steps", "6"],
                            cwd=folder, capture_output=True, text=True, timeout=120, env=environment)
    assert result.returncode == 3, result.stderr
    assert result.stderr == "error: internal error in simulate (app.jobs): ZeroDivisionError; please report\n"


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="named pipes")
def test_a_named_pipe_as_input_does_not_hang(folder):
    os.mkfifo(folder / "pipe.chacra.json")
    result = run(folder, "design", "pipe.chacra.json", "-o", "x.json", timeout=60)
    assert result.returncode == 2
    assert result.stderr == "error: pipe.chacra.json: is a named pipe, not a regular file\n"


def test_an_unwritable_output_names_the_target(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    import chacra.formats.files as files

    def refused(target):
        raise OSError(13, "Permission denied", str(target))

    monkeypatch.setattr(files, "_create_temporary", refused)  # (as root here, no folder refuses a file)
    code, out, err = cli(["examples", "dragon-neck", "-o", "x.chacra.json"], capsys)
    assert code == 1
    assert err == "error: x.chacra.json: Permission denied\n"
    assert ".tmp" not in err


def test_a_reader_that_goes_away_gets_no_error_line():
    # `chacra examples | head -1`: the pipe closes before chacra has written; no "error: Broken pipe"
    environment = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    process = subprocess.Popen([sys.executable, "-m", "chacra", "examples"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, env=environment)
    process.stdout.close()
    error = process.stderr.read().decode()
    assert process.wait(timeout=120) == 1
    assert error == ""


# ------------------------------------------------------------ -o naming a folder


def test_an_output_folder_gets_the_files_usual_name(folder, capsys, monkeypatch):
    """As cp does: -o naming a folder (that exists, or ending in a slash) writes the usual name into it."""
    monkeypatch.chdir(folder)
    (folder / "kept").mkdir()
    code, out, _ = cli(["examples", "nodding-bird", "-o", "kept"], capsys)
    assert code == 0 and out.splitlines() == [f"wrote {os.path.join('kept', 'nodding-bird.chacra.json')}"]
    code, out, _ = cli(["examples", "Nodding bird", "-o", "new/"], capsys)
    assert code == 0 and (folder / "new" / "nodding-bird.chacra.json").is_file()
    code, out, err = cli(["design", CHARACTER, "-o", "designs/", "--no-fabricate"], capsys)
    assert code == 0, err
    assert out.splitlines()[-1] == f"wrote {os.path.join('designs/', 'two-links.mechanism.json')}"
    assert (folder / "designs" / "two-links.mechanism.json").is_file()
    assert not (folder / "designs.json").exists()


def test_an_output_folder_inside_a_file_is_refused(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["design", CHARACTER, "-o", f"{CHARACTER}/"], capsys)
    assert code == 2
    assert err.splitlines() == [f"error: {CHARACTER}/: cannot be the folder to write into: it is a file; "
                                "choose another -o"]


def test_verify_against_another_character_is_a_mix_up_of_files(folder, capsys, monkeypatch):
    """None of the character's parts is in the mechanism: the wrong file was given (exit 2, one line), not a
    mechanism that misses its poses (exit 1, the report)."""
    monkeypatch.chdir(folder)
    assert cli(["examples", "nodding-bird", "-o", "bird.chacra.json"], capsys)[0] == 0
    code, out, err = cli(["verify", MECHANISM, "--character", "bird.chacra.json"], capsys)
    assert code == 2 and out == ""
    from chacra.formats import load

    mechanism = load(folder / MECHANISM)
    designed = ", ".join(body.id for body in mechanism.bodies if body.role == "component")
    assert err.splitlines() == [f"error: bird.chacra.json: not the character of {MECHANISM}: none of its parts "
                                f"(body, neck, head) is in the mechanism, whose character has {designed}: give the "
                                "character it was designed from"]


@pytest.mark.parametrize(("arguments", "message"), [
    (["design", CHARACTER, "-o", "x.json", "--seed", "abc"], "error: argument --seed: expected a whole number, got 'abc'"),
    (["simulate", MECHANISM, "-o", "x", "--steps", "1.5"], "error: argument --steps: expected a whole number, got '1.5'"),
    (["design", CHARACTER, "-o", "x.json", "--alpha", "abc"], "error: argument --alpha: expected a number, got 'abc'"),
    (["export", MECHANISM, "-o", "x", "--kerf", "k"], "error: argument --kerf: expected a number, got 'k'"),
    (["serve", "--port", "http"], "error: argument --port: expected a whole number, got 'http'"),
    (["simulate", MECHANISM, "-o", "x", "--steps", "0"], "error: argument --steps: must be a whole number from 1 to "
                                                        "100,000, got 0"),
    (["simulate", MECHANISM, "-o", "x", "--steps", "abc"], "error: argument --steps: expected a whole number, got 'abc'"),
    (["simulate", MECHANISM, "-o", "x", "--steps", "-3"], "error: argument --steps: must be a whole number from 1 to "
                                                         "100,000, got -3"),
    (["design", CHARACTER, "-o", "x.json", "--seed", "-1"],
     "error: argument --seed: must be a whole number from 0 to 4294967295, got -1"),
])
def test_a_value_that_is_no_number_or_out_of_range_is_one_line(folder, capsys, monkeypatch, arguments, message):
    """In the words of every other invalid input, without argparse's usage block or its type names."""
    monkeypatch.chdir(folder)
    code, out, err = cli(arguments, capsys)
    assert code == 2
    assert err.splitlines() == [message]


def test_an_example_never_replaces_a_file_of_its_name_without_force(folder, capsys, monkeypatch):
    """The file written last time may hold the user's edits: refused (exit 2) unless --force or -o names it."""
    monkeypatch.chdir(folder)
    (folder / "fish-tail.chacra.json").write_text('{"edited": true}')
    code, out, err = cli(["examples", "fish-tail"], capsys)
    assert code == 2 and out == ""
    assert err.splitlines() == ["error: fish-tail.chacra.json: is there already (your edits, maybe): give -o to write "
                                "the example elsewhere, or --force to replace it"]
    assert (folder / "fish-tail.chacra.json").read_text() == '{"edited": true}'
    assert cli(["examples", "fish-tail", "--force"], capsys)[0] == 0
    assert (folder / "fish-tail.chacra.json").read_text() != '{"edited": true}'


@pytest.mark.parametrize("command", [["design", CHARACTER, "--no-fabricate"], ["examples", "fish-tail"],
                                     ["simulate", MECHANISM, "--steps", "8"]])
def test_an_output_in_a_missing_folder_makes_the_folder(folder, capsys, monkeypatch, command):
    """As simulate and export always did, design and examples make the folders their file goes into."""
    monkeypatch.chdir(folder)
    code, out, err = cli([*command, "-o", os.path.join("missing", "deeper", "out.json")], capsys)
    assert code == 0, err
    written = "out.json" + (".motion.json" if command[0] == "simulate" else "")
    assert (folder / "missing" / "deeper" / written).is_file()


@pytest.mark.parametrize("command", [["design", CHARACTER], ["examples", "fish-tail"], ["simulate", MECHANISM]])
def test_an_output_inside_a_file_is_refused_before_the_work(folder, capsys, monkeypatch, command):
    monkeypatch.chdir(folder)
    output = os.path.join(CHARACTER, "out.json")
    code, out, err = cli([*command, "-o", output], capsys)
    assert code == 2 and out == ""
    written = output + (".motion.json" if command[0] == "simulate" else "")
    assert err.splitlines() == [f"error: {written}: cannot be written: its folder is a file; choose another -o"]


def test_simulate_into_a_folder_names_its_files_after_the_mechanism(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    (folder / "sim").mkdir()
    code, out, err = cli(["simulate", MECHANISM, "-o", "sim", "--steps", "12"], capsys)
    assert code == 0, err
    assert (folder / "sim" / "two-links.motion.json").is_file()
    assert not (folder / "sim.motion.json").exists()


def test_verify_against_a_character_posed_again_says_to_design_it_again(folder, capsys, monkeypatch):
    """Pose b moved after the design: the report fails, and its last line names the likely cause and the fix."""
    monkeypatch.chdir(folder)
    document = json.loads((folder / CHARACTER).read_text())
    pose_b = document["poses"]["b"]
    moved = next(iter(part for part in pose_b if part != document["root"]))
    pose_b[moved]["rotation_deg"] = pose_b[moved].get("rotation_deg", 0.0) + 25.0
    (folder / "posed.chacra.json").write_text(json.dumps(document))
    code, out, err = cli(["verify", MECHANISM, "--character", "posed.chacra.json"], capsys)
    assert code == 1 and err == ""
    assert "pose B is not reached" in out
    assert out.splitlines()[-1] == (f"{MECHANISM}: if posed.chacra.json was changed after the design, design it "
                                    f"again (chacra design posed.chacra.json -o {MECHANISM})")


def test_verify_out_of_phase_needs_the_character(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["verify", MECHANISM, "--out-of-phase", "C1"], capsys)
    assert code == 2 and out == ""
    assert err.splitlines() == ["error: --out-of-phase: needs --character: the limbs out of phase are checked "
                                "against the character's poses"]
