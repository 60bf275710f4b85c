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
from chacra.examples import four_bar
from chacra.formats import load, parse_mechanism, parse_motion, schema
from chacra.geometry import Transform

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
    """``chacra simulate two-links.mechanism.json -o out`` (360 steps) and ``chacra demo -o demo-out``."""
    simulate_folder = tmp_path_factory.mktemp("simulate")
    shutil.copyfile(shared_examples / MECHANISM, simulate_folder / MECHANISM)
    demo_folder = tmp_path_factory.mktemp("demo")
    jobs = {"simulate": Background(simulate_folder, "simulate", MECHANISM, "-o", "out"),
            "demo": Background(demo_folder, "demo", "-o", "demo-out")}
    yield jobs
    for job in jobs.values():
        if job.process.poll() is None:
            job.process.kill()
        job.process.communicate()


@pytest.fixture
def simulated(background):
    job = background["simulate"]
    return job.folder, job.result()


def cli(arguments, capsys):
    """Run ``main`` in process; returns (exit code, stdout, stderr)."""
    capsys.readouterr()
    try:
        code = main([str(a) for a in arguments])
    except SystemExit as stop:  # argparse
        code = stop.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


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


def test_verify_invalid_character_exits_2(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    (folder / "bad.chacra.json").write_text("[1, 2")
    result = Captured(*cli(["verify", MECHANISM, "--character", "bad.chacra.json"], capsys))
    assert result.returncode == 2
    assert_one_error_line(result, "bad.chacra.json")


# ------------------------------------------------------------ usage errors


USAGE_ERRORS = [
    [], ["frobnicate"], ["verify"], ["simulate", MECHANISM], ["simulate", MECHANISM, "-o", "x", "--steps", "0"],
    ["simulate", MECHANISM, "-o", "x", "--steps", "abc"], ["simulate", MECHANISM, "-o", "x", "--steps", "-3"],
    ["schema", "bogus"], ["schema"], ["verify", MECHANISM, "--bogus"], ["validate"],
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
    assert out.startswith("wrote ")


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
    assert not (folder / "loose.motion.json").exists()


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


@pytest.mark.xfail(strict=True, reason="cli/main.py _validate uses formats.load, which reads only characters and "
                                      "mechanisms: a motion file that chacra wrote itself is refused with exit 2")
def test_validate_a_motion_file(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    assert cli(["simulate", MECHANISM, "--steps", "6", "-o", "small"], capsys)[0] == 0
    code, out, err = cli(["validate", "small.motion.json"], capsys)
    assert code == 0, err


def test_demo(background):
    job = background["demo"]
    tmp_path, result = job.folder, job.result()
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    written = files_in(tmp_path / "demo-out")
    suffixes = {suffix for suffix in (".mechanism.json", ".motion.json", ".svg", ".gif")
                if any(name.endswith(suffix) for name in written)}
    assert suffixes == {".mechanism.json", ".motion.json", ".svg", ".gif"}
    for name in written:
        path = tmp_path / "demo-out" / name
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
    import chacra.app.jobs as jobs

    monkeypatch.chdir(folder)
    assert main(["simulate", MECHANISM, "--steps", "12", "-o", "anim"]) == 0
    capsys.readouterr()
    old = {name: (folder / name).read_bytes() for name in ("anim.motion.json", "anim.svg", "anim.gif")}

    def broken_gif(mechanism, motion):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(jobs, "gif_bytes", broken_gif)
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
    from chacra.geometry import circle_intersection
    from chacra.model import MechanismBuilder

    builder = MechanismBuilder("geared-coupler", ground="frame")
    tip, pivot = np.array([20.0, 0.0]), np.array([50.0, 0.0])
    elbow = circle_intersection(tip, 50.0, pivot, 40.0, 1.0)
    middle = 0.5 * (tip + elbow)
    builder.add_body("frame", "component", Transform(), Transform(), outline=[[-10, -10], [60, -10], [60, 10], [-10, 10]])
    builder.add_bar("crank", "crank", [0.0, 0.0], tip)
    builder.add_bar("coupler", "coupler", tip, elbow)
    builder.add_bar("rocker", "rocker", pivot, elbow)
    builder.add_body("gear", "gear", Transform(0.0, tuple(middle)))
    motor = builder.pin("frame", "crank", [0.0, 0.0], "motor")
    builder.motor(motor)
    builder.pin("crank", "coupler", tip)
    builder.pin("coupler", "rocker", elbow)
    builder.pin("frame", "rocker", pivot)
    builder.gear(motor, builder.pin("coupler", "gear", middle, "gear-axle"), 2.0)
    return write_mechanism(folder, "geared.mechanism.json", builder.build()).name


@pytest.mark.xfail(strict=True, raises=np.linalg.LinAlgError,
                   reason="verify of a change-point four-bar sampled at its collinear step: NaN closed-form poses, "
                          "numpy 'SVD did not converge' escapes main() as a traceback")
def test_verify_change_point_gives_a_report(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["verify", change_point_file(folder)], capsys)
    assert code == 1 and "singular" in out


@pytest.mark.xfail(strict=True, raises=KeyError,
                   reason="simulate of a valid mechanism with a gear carried by a coupler: KeyError in "
                          "plan.linear_angle escapes main() as a traceback")
def test_simulate_gear_on_a_coupler(folder, capsys, monkeypatch):
    monkeypatch.chdir(folder)
    code, out, err = cli(["simulate", geared_coupler_file(folder), "--steps", "12", "-o", "geared"], capsys)
    assert code == 0, err
