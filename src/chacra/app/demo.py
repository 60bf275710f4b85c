"""``chacra demo``: the main job on a built-in example: design the Excavator, verify it, write it and its animation."""

from __future__ import annotations

from pathlib import Path

from chacra.app.jobs import write_motion_outputs
from chacra.examples import example
from chacra.kinematics import simulate
from chacra.synthesis import design_with_report

__all__ = ["run_demo", "demo_character_path"]


def demo_character_path(folder: Path) -> Path:
    """The character file that the demo writes into ``folder`` (and the designer then opens)."""
    return Path(folder) / "excavator.chacra.json"


def run_demo(folder: Path) -> list[str]:
    """Design, verify and animate the Excavator into ``folder``; returns the lines to print."""
    folder.mkdir(parents=True, exist_ok=True)
    character = example("excavator")
    character_path = demo_character_path(folder)
    mechanism_path = folder / "excavator.mechanism.json"
    character.save(character_path)
    mechanism, report = design_with_report(character)
    mechanism.save(mechanism_path)
    outputs = write_motion_outputs(mechanism, simulate(mechanism), folder / "excavator")
    lines = ["designed the Excavator:", report.describe(), report.verification.describe("excavator"),
             f"wrote {character_path}", f"wrote {mechanism_path}"]
    lines += [f"wrote {path}" for path in (outputs.motion, outputs.svg, outputs.gif, outputs.mp4) if path]
    return lines
