"""Benchmark: ``chacra.analyze`` over one revolution of 360 steps, and the figures of every example.

Run ``python benchmarks/analyze.py`` from the repository root (``--help`` for
options). Timed in this one process (the load average is printed with the
figures):

- the Dragon neck (``chacra.design(example("dragon-neck"))``, ready to cut), the
  whole :func:`chacra.analyze` call: the masses of the parts as cut, the
  motion, the equilibrium with gravity and pin friction, the bar loads and the
  play; target at most 50 ms;
- a chain of 30 parts (:func:`chacra.examples.chain_character` with the links of
  ``benchmarks/design.py``, 80 x 30 mm turning 20 degrees: the default links are
  too narrow for 3 mm pins), designed the same way; target at most 200 ms. When
  friction locks it, the analysis ends in a
  :class:`~chacra.analysis.statics.FrictionLockError`, which is timed as it is
  (it has done all the work but the bars and the play); the frictionless
  analysis, which does everything, is timed too;
- as a baseline in the same process, the gravity multipliers alone: one dense
  ``numpy.linalg.solve`` of the transposed Jacobian per step, against the
  batched block-triangular solve that replaces it (both with the motion and
  the Jacobian).

Each time is the best and the median of ``--repeat`` runs, wall clock and CPU.
Then, for every built-in example (designed with :func:`chacra.design`): mass,
peak and RMS torque, the most loaded bar and its buckling safety, the worst play.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time

import numpy as np

import chacra
from chacra.analysis.statics import FrictionLockError, jacobians
from chacra.examples import chain_character, example, example_names
from design import CHAIN_LINK  # the benchmarks' one chain (benchmarks/design.py, run from this folder)
from chacra.kinematics import Kinematics, motor_angles
from chacra.threads import single_threaded

DRAGON_MS = 50.0
CHAIN_MS = 200.0


def _timed(function, repeat: int) -> tuple[float, float, float]:
    """Best wall, median wall and best CPU time of ``function()``, ms."""
    walls, cpus = [], []
    for _ in range(repeat):
        wall, cpu = time.perf_counter(), time.process_time()
        try:
            function()
        except FrictionLockError:
            pass
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return 1000 * min(walls), 1000 * statistics.median(walls), 1000 * min(cpus)


@single_threaded
def _dense_baseline(mechanism) -> None:
    """Gravity's multipliers with one dense solve of J^T per step."""
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.radians(motor_angles(360)))
    dense = jacobians(kinematics, trace.angles).dense()
    rhs = np.random.default_rng(0).standard_normal(dense.shape[:2])
    for step in range(len(dense)):
        np.linalg.solve(dense[step].T, rhs[step])


@single_threaded
def _batched_gravity_solve(mechanism) -> None:
    """The same multipliers with the batched block-triangular solve (the Jacobian built and ordered included)."""
    kinematics = Kinematics(mechanism)
    trace = kinematics.trace(np.radians(motor_angles(360)))
    jacobian = jacobians(kinematics, trace.angles)
    rhs = np.random.default_rng(0).standard_normal((len(trace.motor_rad), jacobian.shape[1]))
    jacobian.solve_transposed(rhs)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="runs per timing (default 7)")
    parser.add_argument("--no-examples", action="store_true", help="skip the table of the examples")
    arguments = parser.parse_args(argv)

    print(f"load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} ({os.cpu_count()} cores)")
    dragon = chacra.design(example("dragon-neck"))
    # such a chain is refused as too floppy to drive (issue 10): written anyway, it is the size to time
    chain = chacra.design(chain_character(30, **CHAIN_LINK), allow_unbuildable=True)
    chacra.analyze(dragon)  # imports and first-call set-up

    rows = []
    best, median, cpu = _timed(lambda: chacra.analyze(dragon), arguments.repeat)
    rows.append(("Dragon neck, friction 0.3", best, median, cpu, DRAGON_MS))
    for friction in (0.3, 0.0):
        best, median, cpu = _timed(lambda f=friction: chacra.analyze(chain, friction=f), arguments.repeat)
        rows.append((f"chain of 30, friction {friction:g}", best, median, cpu, CHAIN_MS))
    baseline = {name: (_timed(lambda m=m: _dense_baseline(m), max(arguments.repeat // 2, 1)),
                       _timed(lambda m=m: _batched_gravity_solve(m), arguments.repeat))
                for name, m in (("Dragon neck", dragon), ("chain of 30", chain))}
    print(f"{'analysis, 360 steps':32s} {'best ms':>8s} {'median':>8s} {'cpu ms':>8s} {'target':>7s}")
    for name, best, median, cpu, target in rows:
        verdict = "pass" if best <= target else "FAIL"
        print(f"{name:32s} {best:8.1f} {median:8.1f} {cpu:8.1f} {target:7.0f}  {verdict}")
    for name, (dense, batched) in baseline.items():
        print(f"gravity multipliers alone, {name}: dense solve per step {dense[0]:.1f} ms, batched block-triangular "
              f"{batched[0]:.1f} ms ({dense[0] / batched[0]:.0f}x faster)")
    try:
        chacra.analyze(chain)
    except FrictionLockError as error:
        print(f"chain of 30: {error}")

    if arguments.no_examples:
        return 0
    print()
    print(f"{'example':14s} {'mass g':>7s} {'peak N*mm':>9s} {'RMS N*mm':>9s}  {'most loaded bar':26s} {'load N':>7s} "
          f"{'buckling':>9s}  {'weakest against buckling':26s} {'safety':>7s}  worst play")
    for name in example_names():
        analysis = chacra.analyze(chacra.design(example(name)))
        bar = analysis.most_loaded_bar
        load = max(bar.max_tension_n, bar.max_compression_n)
        safety = "never" if math.isinf(bar.buckling_safety) else f"{bar.buckling_safety:.0f}x"
        worst, weakest = analysis.worst_play, analysis.weakest_bar
        print(f"{name:14s} {analysis.mass_g:7.1f} {analysis.peak_torque_nmm:9.2f} {analysis.rms_torque_nmm:9.2f}  "
              f"{bar.body:26s} {load:7.2f} {safety:>9s}  {weakest.body:26s} {weakest.buckling_safety:6.0f}x  "
              f"{worst.play_mm:.2f} mm ({worst.body})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
