"""Jobs that read files, run the engine and write results atomically."""

from __future__ import annotations

import dataclasses

from dataclasses import dataclass
from pathlib import Path

from chacra.analysis import DynamicsReport, VerifyReport, verify, verify_dynamics
from chacra.errors import FormatError
from chacra.formats.files import load_character, load_mechanism, write_atomic
from chacra.kinematics import simulate
from chacra.model import Mechanism, Motion
from chacra.render import animated_svg, gif_bytes, mp4_bytes
from chacra.synthesis import DesignOptions, DesignReport, design_with_report
from chacra.synthesis.report import out_of_phase_character

__all__ = ["SimulationOutputs", "design_to_file", "simulate_to_files", "verify_dynamics_files", "verify_files",
           "write_motion_outputs"]


@dataclass(frozen=True)
class SimulationOutputs:
    """The files a simulation wrote (``mp4`` is None where no ffmpeg is available)."""

    motion: Path
    svg: Path
    gif: Path
    mp4: Path | None
    findings: tuple = ()  # what the simulation met: locks, singular configurations, branch jumps


def write_motion_outputs(mechanism: Mechanism, motion: Motion, prefix: str | Path) -> SimulationOutputs:
    """Write ``PREFIX.motion.json``, ``PREFIX.svg``, ``PREFIX.gif`` and, when possible, ``PREFIX.mp4``."""
    prefix = Path(prefix)
    prefix.parent.mkdir(parents=True, exist_ok=True)
    paths = {suffix: prefix.with_name(prefix.name + suffix) for suffix in (".motion.json", ".svg", ".gif", ".mp4")}
    write_atomic(paths[".motion.json"], motion.to_json())
    write_atomic(paths[".svg"], animated_svg(mechanism, motion))
    write_atomic(paths[".gif"], gif_bytes(mechanism, motion))
    video = mp4_bytes(mechanism, motion)
    if video is not None:
        write_atomic(paths[".mp4"], video)
    return SimulationOutputs(paths[".motion.json"], paths[".svg"], paths[".gif"],
                             paths[".mp4"] if video is not None else None)


def simulate_to_files(mechanism_path: str | Path, prefix: str | Path, steps: int = 360) -> SimulationOutputs:
    """Simulate the mechanism file for one motor revolution and write its motion and animations."""
    mechanism = load_mechanism(mechanism_path)
    motion = simulate(mechanism, steps=steps)
    outputs = write_motion_outputs(mechanism, motion, prefix)
    return dataclasses.replace(outputs, findings=tuple(motion.findings))


def verify_files(mechanism_path: str | Path, character_path: str | Path | None = None,
                 steps: int = 360, out_of_phase=()) -> VerifyReport:
    """Verify a mechanism file, against a character file when one is given.

    ``out_of_phase`` names the limbs the mechanism was designed to run half a
    turn out of phase: they are checked against the character with their poses exchanged.
    """
    mechanism = load_mechanism(mechanism_path)
    character = load_character(character_path) if character_path is not None else None
    if character is not None:
        character = out_of_phase_character(character, out_of_phase)
    return verify(mechanism, character, steps=steps)


def verify_dynamics_files(mechanism_path: str | Path, character_path: str | Path | None = None,
                          out_of_phase=()) -> DynamicsReport:
    """Drive the mechanism file in MuJoCo (see :func:`chacra.analysis.verify_dynamics`)."""
    mechanism = load_mechanism(mechanism_path)
    character = load_character(character_path) if character_path is not None else None
    if character is not None:
        character = out_of_phase_character(character, out_of_phase)
    return verify_dynamics(mechanism, character)


def design_to_file(character_path: str | Path, mechanism_path: str | Path, *, alpha: float = 35.0, seed: int = 0,
                   min_transmission: float = 25.0, out_of_phase=(), fabricate: bool = True,
                   allow_unbuildable: bool = False) -> DesignReport:
    """Design the character file's mechanism and write it; nothing is written when the design fails.

    With ``fabricate`` (the default) the file is ready to cut: every body has
    its ``layer`` and every added body the outline of its physical part
    (:func:`chacra.fabrication.fabricate`), and the fabrication check has
    passed (unless ``allow_unbuildable``; :func:`chacra.app.design.fabricate_checked`).
    """
    from chacra.app.design import fabricate_checked

    character = load_character(character_path)
    options = DesignOptions(alpha_deg=alpha, seed=seed, min_transmission_deg=min_transmission,
                            out_of_phase=tuple(out_of_phase))
    mechanism, report = design_with_report(character, options)
    if fabricate:
        mechanism = fabricate_checked(mechanism, allow_unbuildable=allow_unbuildable)[0]
    mechanism.save(mechanism_path)
    return report


def require_extension(path: str | Path, *endings: str) -> None:
    if not str(path).endswith(endings):
        raise FormatError(str(path), "", f"expected a file ending in {' or '.join(endings)}")
