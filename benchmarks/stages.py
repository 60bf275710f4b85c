"""Benchmark: single stages that once had wall-clock asserts in the unit tests.

Run ``python benchmarks/stages.py`` (``--repeats N``). Each stage is timed
``N`` times after a warm-up; the best and the median are printed next to the
target that the unit test used to assert:

- a 120-frame GIF of the designed Excavator over 360 motor steps: at most 10 s;
- layering the Ballerina's bodies (collisions over the cycle and the search): at most 150 ms (about 75 ms
  measured on an idle machine);
- refusing a file larger than the 20 MB limit: at most 0.5 s (the size is checked before reading).

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import chacra
from chacra.errors import FormatError
from chacra.examples import example
from chacra.fabrication import FabricationSettings
from chacra.fabrication.collisions import MotionShapes, collision_outline, pose_rows
from chacra.fabrication.layers import assign_layers, layer_constraints
from chacra.fabrication.parts import physical_parts
from chacra.fabrication.pins import pin_groups
from chacra.formats import read_bytes
from chacra.render import gif_bytes

__all__ = ["gif_stage", "layering_stage", "oversized_file_stage", "main"]

#: Targets in milliseconds.
TARGETS_MS = {"GIF, Excavator, 120 frames": 10_000.0, "layering, Ballerina": 150.0, "refusing a 21 MB file": 500.0}


def gif_stage() -> Callable[[], object]:
    """The Excavator's animation: 360 motor steps shown in 120 frames of 640 x 480."""
    mechanism = chacra.design(example("excavator"))
    motion = chacra.simulate(mechanism, steps=360)
    return lambda: gif_bytes(mechanism, motion)


def layering_stage() -> Callable[[], object]:
    """The Ballerina's layers: collision shapes over the cycle, the constraints and the search."""
    mechanism = chacra.design(example("ballerina"))
    settings = FabricationSettings()
    groups = pin_groups(mechanism)
    parts, _ = physical_parts(mechanism, groups, settings)
    rows = pose_rows(mechanism, chacra.simulate(mechanism, steps=settings.check_steps))
    outlines = {part.body: collision_outline(part.outline, part.role) for part in parts}
    gears = frozenset(part.body for part in parts if part.role == "gear")

    def layer():
        shapes = MotionShapes.build(outlines, rows, clearance=settings.motion_clearance, reach=10.0,
                                    round_bodies=gears)
        return assign_layers(layer_constraints(mechanism, groups, shapes, settings))

    return layer


def oversized_file_stage(folder: Path) -> Callable[[], object]:
    """Reading a sparse 21 MB file, which is refused for its size."""
    path = folder / "huge.chacra.json"
    with open(path, "wb") as stream:
        stream.truncate(21 * 1024 * 1024)

    def refuse():
        try:
            read_bytes(path)
        except FormatError as error:
            return error
        raise AssertionError("a 21 MB file was read")

    return refuse


def _times_ms(run: Callable[[], object], repeats: int) -> list[float]:
    run()  # warm-up
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        run()
        times.append((time.perf_counter() - started) * 1e3)
    return times


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed runs of each stage (default 5)")
    options = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        stages = {"GIF, Excavator, 120 frames": gif_stage(), "layering, Ballerina": layering_stage(),
                  "refusing a 21 MB file": oversized_file_stage(Path(folder))}
        print(f"{'stage':<28} {'best ms':>10} {'median ms':>10} {'target ms':>10}")
        for name, run in stages.items():
            times = _times_ms(run, max(1, options.repeats))
            verdict = "pass" if min(times) <= TARGETS_MS[name] else "FAIL"
            print(f"{name:<28} {min(times):>10.1f} {statistics.median(times):>10.1f} {TARGETS_MS[name]:>10.0f}  {verdict}")
    load = os.getloadavg()
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} after the runs")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
