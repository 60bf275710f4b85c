"""Benchmark: latency of :func:`chacra.feasibility` while a person drags a part into pose b.

Run ``python benchmarks/feasibility.py`` (``--help`` for options). For every
built-in example and every connection it replays a drag of the child: pose b
of the child (relative to its parent) starts where pose a has it, travels in
small steps to the example's pose b along a slightly wavy path, wiggles
around pose b (small translations and turns, as a hand does while aiming),
then overshoots: it is pulled on past pose b, twice as far and 40 mm aside,
where most connections can no longer be built (the slow path: no exact
connector, the approximate fallback, and the reason why not).
Each step is one mouse move: a new character with the child's pose b moved
(:meth:`chacra.Character.with_pose_b`, built outside the timing) and one timed
call of ``chacra.feasibility(character, parent, child)``.

Printed per connection and over all of them: median, 99th percentile and
largest latency (wall clock), the 99th percentile of the CPU time the call
itself used (what the code costs, whatever else the machine is doing), the
first call (empty caches), the fraction of moves found feasible and the
connectors chosen (``parallel~`` and ``cross~`` are approximate couplings,
the fallback when no exact connector exists; ``none``: not feasible). Targets (issue 3, point 7): median at most 2 ms, 99th
percentile at most 10 ms, of the wall-clock latency.

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures).
"""

from __future__ import annotations

import argparse
import cmath
import collections
import math
import os
import time

import numpy as np

import chacra
from chacra.examples import example, example_names
from chacra.geometry import Transform

__all__ = ["drag_path", "time_drag", "main"]

MEDIAN_TARGET_MS = 2.0
P99_TARGET_MS = 10.0


def _frame(transform: Transform) -> tuple[complex, complex]:
    return cmath.exp(1j * math.radians(transform.rotation_deg)), complex(*transform.translation)


def _transform(rotation: complex, translation: complex) -> Transform:
    return Transform(math.degrees(cmath.phase(rotation)), (translation.real, translation.imag))


def drag_path(character, parent: str, child: str, moves: int, rng: np.random.Generator) -> list[Transform]:
    """World poses b of ``child`` along a drag: from its pose a (relative to the parent) to its pose b, then around.

    Returns ``moves`` transforms (sketch frame to world). The first half
    interpolates the child's pose relative to its parent from pose a to pose b
    (angle and translation, plus a sideways wave of a few millimetres); the
    next quarter wiggles around pose b by up to 3 mm and 4 degrees; the last
    quarter pulls the child on past pose b (up to twice its turn and shift
    from pose a, and 40 mm aside).
    """
    parent_a, parent_b = _frame(character.transform(parent, "a")), _frame(character.transform(parent, "b"))
    child_a, child_b = _frame(character.transform(child, "a")), _frame(character.transform(child, "b"))

    def relative(parent_frame, child_frame):  # child frame in the parent frame
        rotation = child_frame[0] / parent_frame[0]
        return rotation, (child_frame[1] - parent_frame[1]) / parent_frame[0]

    start, end = relative(parent_a, child_a), relative(parent_b, child_b)
    turn = cmath.phase(end[0] / start[0])
    shift = end[1] - start[1]
    normal = 1j * shift / abs(shift) if abs(shift) > 1e-9 else 1j
    approach, aiming = moves // 2, (3 * moves) // 4
    poses = []
    for k in range(moves):
        if k < approach:
            t = (k + 1) / approach
            rotation = start[0] * cmath.exp(1j * turn * t)
            translation = start[1] + shift * t + normal * 3.0 * math.sin(math.pi * t)
        elif k < aiming:
            s = (k - approach) / max(aiming - approach, 1)
            rotation = end[0] * cmath.exp(1j * math.radians(4.0) * math.sin(2 * math.pi * 3 * s))
            translation = end[1] + 3.0 * complex(math.sin(2 * math.pi * 2 * s), math.sin(2 * math.pi * 5 * s))
            translation += complex(*rng.normal(0.0, 0.05, 2))  # a hand's tremor
        else:
            s = (k - aiming + 1) / max(moves - aiming, 1)
            rotation = end[0] * cmath.exp(1j * turn * s)
            translation = end[1] + shift * s + normal * 40.0 * s
        world_rotation = parent_b[0] * rotation
        world_translation = parent_b[1] + parent_b[0] * translation
        poses.append(_transform(world_rotation, world_translation))
    return poses


def time_drag(character, parent: str, child: str, moves: int, seed: int = 0):
    """Replay a drag; returns latencies and CPU times in ms (moves,), the first call (ms), feasible flags, kinds."""
    rng = np.random.default_rng(seed)
    characters = []
    for pose in drag_path(character, parent, child, moves, rng):
        pose_b = dict(character.pose_b)
        pose_b[child] = pose
        characters.append(character.with_pose_b(pose_b))
    latencies, cpu, feasible, kinds = np.empty(moves), np.empty(moves), np.empty(moves, dtype=bool), collections.Counter()
    first = None
    for k, moved in enumerate(characters):
        start, start_cpu = time.perf_counter(), time.process_time()
        answer = chacra.feasibility(moved, parent, child)
        latencies[k], cpu[k] = (time.perf_counter() - start) * 1e3, (time.process_time() - start_cpu) * 1e3
        first = latencies[k] if first is None else first
        feasible[k] = answer.feasible
        # an approximate connector (no exact one exists) is counted apart: "parallel~", "cross~"
        kinds[("none" if not answer.feasible else answer.connector if answer.exact else f"{answer.connector}~")] += 1
    return latencies, cpu, first, feasible, kinds


def _row(label: str, latencies: np.ndarray, cpu: np.ndarray, first: float | None, feasible: np.ndarray,
         kinds) -> str:
    median, p99 = float(np.median(latencies)), float(np.percentile(latencies, 99))
    first_text = f"{first:9.2f}" if first is not None else f"{'':9}"
    mix = " ".join(f"{kind}:{count}" for kind, count in sorted(kinds.items()))
    return (f"{label:<30}{len(latencies):>6}{median:>9.3f}{p99:>9.3f}{float(latencies.max()):>9.2f}"
            f"{float(np.percentile(cpu, 99)):>9.3f}{first_text}{feasible.mean():>10.0%}  {mix}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=300, help="mouse moves per connection (default 300)")
    parser.add_argument("--examples", nargs="*", default=None, help="example names (default: all)")
    parser.add_argument("--seed", type=int, default=0)
    arguments = parser.parse_args(argv)
    names = example_names() if arguments.examples is None else arguments.examples

    header = (f"{'connection':<30}{'calls':>6}{'median':>9}{'p99':>9}{'max':>9}{'cpu p99':>9}{'first':>9}"
              f"{'feasible':>10}  connectors")
    print(f"chacra.feasibility while dragging ({arguments.moves} moves per connection; times in ms)")
    load = os.getloadavg()
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at the start")
    print()
    print(header)
    print("-" * (len(header) + 20))
    every, every_cpu, every_feasible, every_kind = [], [], [], collections.Counter()
    for name in names:
        character = example(name)
        for connection in character.connections:
            latencies, cpu, first, feasible, kinds = time_drag(character, connection.parent, connection.child,
                                                               arguments.moves, arguments.seed)
            label = f"{name}: {connection.parent}->{connection.child}"
            print(_row(label[:29], latencies, cpu, first, feasible, kinds))
            every.append(latencies)
            every_cpu.append(cpu)
            every_feasible.append(feasible)
            every_kind.update(kinds)
    latencies, feasible = np.concatenate(every), np.concatenate(every_feasible)
    print("-" * (len(header) + 20))
    print(_row("all connections", latencies, np.concatenate(every_cpu), None, feasible, every_kind))
    median, p99 = float(np.median(latencies)), float(np.percentile(latencies, 99))
    print()
    print(f"median {median:.3f} ms: {'PASS' if median <= MEDIAN_TARGET_MS else 'FAIL'} (target <= {MEDIAN_TARGET_MS:g} ms)")
    print(f"p99    {p99:.3f} ms: {'PASS' if p99 <= P99_TARGET_MS else 'FAIL'} (target <= {P99_TARGET_MS:g} ms)")
    load = os.getloadavg()
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} at the end")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
