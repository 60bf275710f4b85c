"""``chacra demo``: the main job on a built-in example."""

from __future__ import annotations

from pathlib import Path

from chacra.analysis import verify
from chacra.app.jobs import write_motion_outputs
from chacra.examples import jansen_leg
from chacra.kinematics import simulate

__all__ = ["run_demo"]


def run_demo(folder: Path) -> list[str]:
    """Simulate and verify a built-in mechanism; write its files into ``folder``. Returns report lines."""
    folder.mkdir(parents=True, exist_ok=True)
    mechanism = jansen_leg()
    mechanism.save(folder / "jansen-leg.mechanism.json")
    report = verify(mechanism)
    motion = simulate(mechanism)
    outputs = write_motion_outputs(mechanism, motion, folder / "jansen-leg")
    lines = [report.describe("jansen-leg"), f"wrote {folder / 'jansen-leg.mechanism.json'}"]
    lines += [f"wrote {path}" for path in (outputs.motion, outputs.svg, outputs.gif, outputs.mp4) if path]
    return lines
