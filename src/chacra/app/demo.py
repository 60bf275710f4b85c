"""``chacra demo``: the main job on a built-in example.

It designs the Excavator, verifies it, and writes the character, the
mechanism ready to cut, its animation and its cut sheets; the command line
then opens the designer on it.
"""

from __future__ import annotations

from pathlib import Path

from chacra.app.export import export_mechanism
from chacra.app.jobs import write_motion_outputs
from chacra.fabrication import fabricate
from chacra.examples import example
from chacra.kinematics import simulate
from chacra.synthesis import design_with_report

__all__ = ["run_demo", "demo_character_path"]


def demo_character_path(folder: Path) -> Path:
    """The character file that the demo writes into ``folder`` (and the designer then opens)."""
    return Path(folder) / "excavator.chacra.json"


def run_demo(folder: Path) -> list[str]:
    """Design, verify, animate and export the Excavator into ``folder``; returns the lines to print."""
    folder.mkdir(parents=True, exist_ok=True)
    character = example("excavator")
    character_path = demo_character_path(folder)
    mechanism_path = folder / "excavator.mechanism.json"
    character.save(character_path)
    mechanism, report = design_with_report(character)
    mechanism = fabricate(mechanism)
    mechanism.save(mechanism_path)
    outputs = write_motion_outputs(mechanism, simulate(mechanism), folder / "excavator")
    cut = export_mechanism(mechanism, folder / "cut")
    lines = ["designed the Excavator:", report.describe(), report.verification.describe("excavator"),
             f"wrote {character_path}", f"wrote {mechanism_path}"]
    lines += [f"wrote {path}" for path in (outputs.motion, outputs.svg, outputs.gif, outputs.mp4) if path]
    lines.append(f"wrote {len(cut.files)} cut and assembly files into {cut.directory} "
                 f"({cut.sheets} sheet(s), {cut.layers} layers, {cut.pins} pins)")
    return lines
