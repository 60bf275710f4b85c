"""Jobs that read files, run the engine and write results atomically."""

from __future__ import annotations

import dataclasses
import logging
import threading
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from chacra.analysis import DynamicsReport, VerifyReport, verify, verify_dynamics
from chacra.errors import ChacraError, FormatError
from chacra.formats.files import load_character, load_mechanism, write_atomic
from chacra.kinematics import simulate
from chacra.model import Character, Mechanism, Motion
from chacra.options import DESIGN_DEFAULTS
from chacra.synthesis import DesignReport
from chacra.synthesis.report import out_of_phase_character

__all__ = ["Cancelled", "Job", "JobBoard", "JobOutput", "SimulationOutputs", "design_to_file", "simulate_to_files", "unrelated_character", "verify_dynamics_files", "verify_dynamics_mechanism", "verify_files", "verify_mechanism",
           "write_motion_outputs"]


@dataclass(frozen=True)
class SimulationOutputs:
    """The files a simulation wrote (``mp4`` is None where no ffmpeg is available)."""

    motion: Path
    svg: Path
    gif: Path
    mp4: Path | None
    findings: tuple = ()  # what the simulation met: locks, singular configurations, branch jumps


def write_motion_outputs(mechanism: Mechanism, motion: Motion, prefix: str | Path,
                         written: Callable[[Path], None] | None = None) -> SimulationOutputs:
    """Write ``PREFIX.motion.json``, ``PREFIX.svg``, ``PREFIX.gif`` and, when possible, ``PREFIX.mp4``.

    ``written`` is told each path as soon as its file is written: the animations take many seconds, and a
    person waiting should see the files come.
    """
    told = written or (lambda path: None)
    # the renderers (matplotlib) load here, not with the module: designing and verifying do not need them
    from chacra.app.pictures import drawn_as_cut
    from chacra.render import animated_svg, gif_bytes, mp4_bytes

    prefix = Path(prefix)
    prefix.parent.mkdir(parents=True, exist_ok=True)
    paths = {suffix: prefix.with_name(prefix.name + suffix) for suffix in (".motion.json", ".svg", ".gif", ".mp4")}
    write_atomic(paths[".motion.json"], motion.to_json())
    told(paths[".motion.json"])
    drawn = drawn_as_cut(mechanism)  # a lever's pin on its tab, not beside its part
    write_atomic(paths[".svg"], animated_svg(drawn, motion))
    told(paths[".svg"])
    write_atomic(paths[".gif"], gif_bytes(drawn, motion))
    told(paths[".gif"])
    video = mp4_bytes(drawn, motion)
    if video is not None:
        write_atomic(paths[".mp4"], video)
        told(paths[".mp4"])
    return SimulationOutputs(paths[".motion.json"], paths[".svg"], paths[".gif"],
                             paths[".mp4"] if video is not None else None)


def simulate_to_files(mechanism_path: str | Path, prefix: str | Path, steps: int = 360,
                      written: Callable[[Path], None] | None = None) -> SimulationOutputs:
    """Simulate the mechanism file for one motor revolution and write its motion and animations
    (``written``: see :func:`write_motion_outputs`)."""
    mechanism = load_mechanism(mechanism_path)
    motion = simulate(mechanism, steps=steps)
    outputs = write_motion_outputs(mechanism, motion, prefix, written)
    return dataclasses.replace(outputs, findings=tuple(motion.findings))


def verify_files(mechanism_path: str | Path, character_path: str | Path | None = None,
                 steps: int = 360, out_of_phase=()) -> VerifyReport:
    """Verify a mechanism file, against a character file when one is given (see :func:`verify_mechanism`)."""
    character = load_character(character_path) if character_path is not None else None
    return verify_mechanism(load_mechanism(mechanism_path), character, steps, out_of_phase)


def verify_mechanism(mechanism: Mechanism, character: Character | None = None, steps: int = 360,
                     out_of_phase=()) -> VerifyReport:
    """Verify a mechanism, against its character when one is given.

    ``out_of_phase`` names the limbs the mechanism was designed to run half a
    turn out of phase: they are checked against the character with their poses exchanged.
    Left empty, they are those the mechanism names (``Mechanism.out_of_phase``).
    """
    if character is not None:
        character = out_of_phase_character(character, tuple(out_of_phase) or mechanism.out_of_phase)
    return verify(mechanism, character, steps=steps)


def verify_dynamics_files(mechanism_path: str | Path, character_path: str | Path | None = None,
                          out_of_phase=()) -> DynamicsReport:
    """Drive the mechanism file in MuJoCo (see :func:`verify_dynamics_mechanism`)."""
    character = load_character(character_path) if character_path is not None else None
    return verify_dynamics_mechanism(load_mechanism(mechanism_path), character, out_of_phase)


def verify_dynamics_mechanism(mechanism: Mechanism, character: Character | None = None,
                              out_of_phase=()) -> DynamicsReport:
    """Drive the mechanism in MuJoCo (see :func:`chacra.analysis.verify_dynamics`), its out-of-phase limbs as
    :func:`verify_mechanism` takes them."""
    if character is not None:
        character = out_of_phase_character(character, tuple(out_of_phase) or mechanism.out_of_phase)
    return verify_dynamics(mechanism, character)


def unrelated_character(mechanism: Mechanism, character: Character) -> str | None:
    """Why ``character`` cannot be the one ``mechanism`` was designed for: none of its parts is a body of the
    mechanism (a mix-up of files, not a mechanism that fails its poses); None when some are."""
    bodies = {body.id for body in mechanism.bodies}
    parts = [component.id for component in character.components]
    if any(part in bodies for part in parts):
        return None
    designed = [body.id for body in mechanism.bodies if body.role == "component"]
    return (f"none of its parts ({', '.join(parts)}) is in the mechanism, whose character has "
            f"{', '.join(designed)}: give the character it was designed from")


def design_to_file(character_path: str | Path, mechanism_path: str | Path, *, alpha: float = DESIGN_DEFAULTS.alpha, seed: int = 0,
                   min_transmission: float = DESIGN_DEFAULTS.min_transmission, out_of_phase=(), fabricate: bool = True,
                   allow_unbuildable: bool = False, **options) -> DesignReport:
    """Design the character file's mechanism and write it; nothing is written when the design fails.

    With ``fabricate`` (the default) the file is ready to cut: every body has
    its ``layer`` and every added body the outline of its physical part, and
    the fabrication check has passed (unless ``allow_unbuildable``). The page's
    Build and ``chacra design`` share this path (:func:`chacra.app.design.design_file`).
    """
    from chacra.app.design import design_file

    return design_file(character_path, mechanism_path, alpha=alpha, seed=seed, min_transmission=min_transmission,
                       out_of_phase=tuple(out_of_phase), fabricate=fabricate, allow_unbuildable=allow_unbuildable,
                       **options)[0]


def require_extension(path: str | Path, *endings: str) -> None:
    if not str(path).endswith(endings):
        raise FormatError(str(path), "", f"expected a file ending in {' or '.join(endings)}")


# ---------------------------------------------------------------------------------------------------------------
# Jobs the designer runs in the background: progress, cancel, one result per output.


class Cancelled(Exception):
    """Raised inside a job's work when the person cancelled it."""


@dataclass
class JobOutput:
    """One output of a job: its bytes when it was made, else why not.

    Attributes
    ----------
    name : str
        What it is, for the person (``"STL parts"``).
    filename : str
    media_type : str
    data : bytes or None
    error : str or None
        One line: why this output failed (the others are kept).
    """

    name: str
    filename: str = ""
    media_type: str = "application/octet-stream"
    data: bytes | None = None
    error: str | None = None

    @property
    def ok(self) -> bool:
        return self.error is None and self.data is not None


class Job:
    """Work running in a thread that says how far it is and stops when cancelled.

    The work calls :meth:`step` as it goes (which raises :class:`Cancelled` once
    the person cancelled) and :meth:`add` for every output, made or failed.
    """

    def __init__(self, identifier: str, kind: str, label: str) -> None:

        self.id = identifier
        self.kind = kind
        self.label = label
        self.state = "running"  # running, done, cancelled, failed
        self.progress = 0.0
        self.message = "starting"
        self.error: str | None = None
        self.outputs: list[JobOutput] = []
        self.started = time.monotonic()
        self.finished: float | None = None
        self._cancel = threading.Event()
        self._lock = threading.Lock()

    def step(self, progress: float, message: str) -> None:
        """Say how far the work is (0 to 1); raises :class:`Cancelled` when the person cancelled."""
        if self._cancel.is_set():
            raise Cancelled()
        with self._lock:
            self.progress = max(self.progress, min(max(float(progress), 0.0), 1.0))
            self.message = message

    def add(self, output: JobOutput) -> None:
        with self._lock:
            self.outputs.append(output)

    def cancel(self) -> None:
        self._cancel.set()

    @property
    def cancelled(self) -> bool:
        return self._cancel.is_set()

    def run(self, work) -> None:
        """Run ``work(job)``; any error ends the job with one line (never a traceback)."""

        try:
            work(self)
            state, error = ("cancelled", None) if self._cancel.is_set() else ("done", None)
        except Cancelled:
            state, error = "cancelled", None
        except ChacraError as failure:
            state, error = "failed", str(failure)
        except Exception as failure:  # the page gets one line, the log the traceback
            logging.getLogger("chacra.jobs").error("job %s failed", self.id, exc_info=failure)
            state, error = "failed", f"internal error ({type(failure).__name__}: {failure})"
        with self._lock:
            self.state, self.error = state, error
            if state == "done":
                self.progress, self.message = 1.0, "done"
            self.finished = time.monotonic()

    def view(self) -> dict:
        """What the page shows: state, progress, message and every output (without its bytes)."""

        with self._lock:
            end = self.finished if self.finished is not None else time.monotonic()
            return {"id": self.id, "kind": self.kind, "label": self.label, "state": self.state,
                    "progress": round(self.progress, 3), "message": self.message, "error": self.error,
                    "seconds": round(end - self.started, 2),
                    "outputs": [{"index": index, "name": o.name, "filename": o.filename, "ok": o.ok,
                                 "error": o.error, "bytes": len(o.data) if o.data else 0}
                                for index, o in enumerate(self.outputs)]}


class JobBoard:
    """The jobs of one server: start, look up, cancel; finished jobs are forgotten after a while."""

    def __init__(self, keep: int = 16) -> None:

        self.keep = keep
        self.jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    def start(self, kind: str, label: str, work) -> Job:
        """Run ``work(job)`` in a new thread and return the job at once."""

        job = Job(uuid.uuid4().hex[:12], kind, label)
        with self._lock:
            finished = [j for j in self.jobs.values() if j.finished is not None]
            for old in sorted(finished, key=lambda j: j.finished)[:max(len(finished) - self.keep, 0)]:
                del self.jobs[old.id]
            self.jobs[job.id] = job
        threading.Thread(target=job.run, args=(work,), daemon=True, name=f"chacra-job-{job.id}").start()
        return job

    def get(self, identifier: str) -> Job | None:
        with self._lock:
            return self.jobs.get(identifier)
