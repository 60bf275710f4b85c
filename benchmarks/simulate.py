"""Benchmark: one motor revolution of 360 steps with chacra's solver, against scipy and pylinkage.

Run ``python benchmarks/simulate.py`` from the repository root (``--help`` for
options). Everything is timed in this one process, so the ratios compare like
with like on whatever the machine is doing (the load average is printed).

Chains of 6, 30, 100 and 300 components: the design of
:func:`chacra.examples.chain_character` (each link pinned to the next and
driven through a two-bar trimmer and a propagator, as in the paper; made by
:func:`chacra.synthesis.design`, which is :func:`chacra.design` without the
fabrication layout). The designs are cached as mechanism files (``--cache``,
default ``~/.cache/chacra/benchmarks``; ``--redesign`` rebuilds them), since
designing the longer chains takes far longer than simulating them. For each
chain:

- ``simulate``: :func:`chacra.simulate` (the public call: compile and plan the
  mechanism, solve every step, check for locks and singular configurations
  at and between the steps, build the :class:`~chacra.model.Motion`);
- ``solve``: :meth:`chacra.kinematics.Kinematics.trace` on a prepared
  mechanism (every body's pose at every step, with the same checks); ``+angles``
  adds the conversion of the rotations to continuous angles;
- ``least_squares``: :func:`scipy.optimize.least_squares` with ``method="lm"``
  on the same constraint system (:class:`chacra.kinematics.ConstraintSystem`:
  its residual, and its sparse analytic Jacobian made dense, as ``lm``
  requires), each step warm-started from the previous solution, to the same
  residual as chacra's Newton solver. Dense Levenberg-Marquardt costs O(n^3)
  per iteration: chains beyond ``--lm-full`` components are timed over a few
  steps and the revolution extrapolated (marked ``~``), and beyond
  ``--lm-max`` not at all.

The four-bar (:func:`chacra.examples.four_bar`) and Jansen's leg
(:func:`chacra.examples.jansen_leg`) are also timed against pylinkage 1.x,
built as the same linkages: its plain ``Linkage.step()`` (a generator, one
Python call per joint per step) and its fastest mode ``Linkage.step_fast()``
(numba-compiled, timed after its first call has compiled it).

Each figure is the minimum and the median over repeats (``timeit``); the
ratios use the minima. Targets (the engine issue), printed with the figures:

- 30 components: ``simulate`` at most 20 ms per revolution, and at least 30x
  faster than the least-squares baseline;
- faster than pylinkage's fastest mode on the four-bar and on the Jansen leg;
- growth no faster than linear: 300 components at most 12x the time of 30.

This is a script, not a test: timings depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import gc
import hashlib
import math
import os
import statistics
import sys
import time
import timeit
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import least_squares

import chacra
from chacra.examples import JANSEN_LENGTHS, chain_character, four_bar, jansen_leg
from chacra.kinematics import Kinematics, motor_angles
from chacra.synthesis import design as synthesis_design
from chacra.threads import single_threaded
from chacra.tolerances import NEWTON_RESIDUAL

__all__ = ["Timing", "measure", "chain_mechanism", "least_squares_revolution", "main"]

STEPS = 360
CHAIN_SIZES = (6, 30, 100, 300)
#: Per revolution, milliseconds, and the least ratios asked for.
SIMULATE_30_MS = 20.0
LEAST_SQUARES_RATIO = 30.0
GROWTH_LIMIT = 12.0


@dataclass(frozen=True)
class Timing:
    """Seconds per call: the smallest and the median of the repeats."""

    best: float
    median: float

    @property
    def best_ms(self) -> float:
        return 1e3 * self.best

    @property
    def median_ms(self) -> float:
        return 1e3 * self.median


def measure(call, repeat: int, least_seconds: float = 0.02) -> Timing:
    """Time ``call()`` like ``timeit``: enough calls per sample to last ``least_seconds``, ``repeat`` samples."""
    gc.collect()  # start each figure with no garbage from the ones before (timeit turns collection off)
    timer = timeit.Timer(call)
    number, elapsed = 1, 0.0
    while True:  # as timeit.Timer.autorange, with a shorter least time
        elapsed = timer.timeit(number)
        if elapsed >= least_seconds or number >= 10_000:
            break
        number *= 2 if elapsed == 0 else max(2, min(10, int(least_seconds / elapsed) + 1))
    samples = [elapsed / number] + [t / number for t in timer.repeat(repeat=max(repeat - 1, 1), number=number)]
    return Timing(min(samples), statistics.median(samples))


# ------------------------------------------------------------------ chains


def chain_mechanism(count: int, cache: Path, redesign: bool = False) -> chacra.Mechanism:
    """The design of ``chain_character(count)``, from the cache when it holds one for this character.

    A missing design is made by :func:`chacra.synthesis.design`: the mechanism
    of :func:`chacra.design` without the fabrication layout (part outlines and
    layers), which does not change its kinematics and, for the longest chain,
    takes far longer than the synthesis.
    """
    character = chain_character(count)
    key = hashlib.sha256(character.to_json()).hexdigest()[:12]
    path = cache / f"chain-{count}-{key}.mechanism.json"
    if path.exists() and not redesign:
        return chacra.load(path)
    started = time.perf_counter()
    mechanism = synthesis_design(character)
    cache.mkdir(parents=True, exist_ok=True)
    mechanism.save(path)
    print(f"  (designed chain-{count} in {time.perf_counter() - started:.1f} s; cached in {path})", flush=True)
    return mechanism


@single_threaded
def least_squares_revolution(kinematics: Kinematics, motor_rad: np.ndarray) -> tuple[float, float, int]:
    """Solve the steps ``motor_rad`` with Levenberg-Marquardt, each from the previous solution.

    Returns
    -------
    seconds : float
    worst_residual : float
        Largest constraint residual over the steps (mm or radians).
    evaluations : int
        Residual evaluations over the steps.
    """
    system = kinematics.system
    state = system.state_from_poses(kinematics.compiled.angle_a, kinematics.compiled.position_a)

    def jacobian(x, motor):
        return system.jacobian(x).toarray()

    worst, evaluations = 0.0, 0
    started = time.perf_counter()
    for motor in motor_rad:
        # scipy's default tolerances: the residual ends far below chacra's NEWTON_RESIDUAL (printed below)
        result = least_squares(system.residual, state, jac=jacobian, method="lm", args=(float(motor),))
        state = result.x
        worst = max(worst, float(np.max(np.abs(result.fun))))
        evaluations += result.nfev
    return time.perf_counter() - started, worst, evaluations


@dataclass
class ChainRow:
    count: int
    bodies: int
    unknowns: int
    simulate: Timing
    solve: Timing
    solve_angles: Timing
    least_squares_s: float | None = None
    least_squares_estimated: bool = False
    least_squares_residual: float | None = None
    least_squares_error: float | None = None


def time_chain(count: int, cache: Path, redesign: bool, repeat: int, lm_full: int, lm_max: int,
               lm_steps: int) -> ChainRow:
    mechanism = chain_mechanism(count, cache, redesign)
    motor = np.radians(motor_angles(STEPS))
    kinematics = Kinematics(mechanism)
    reference = kinematics.trace(motor)
    if reference.findings or len(reference.motor_rad) != STEPS:
        raise SystemExit(f"chain-{count} does not turn cleanly: {[f.describe() for f in reference.findings]}")

    def solve_with_angles():
        result = kinematics.trace(motor)
        return result.angles, result.positions

    row = ChainRow(count, len(mechanism.bodies), kinematics.system.n_variables,
                   simulate=measure(lambda: chacra.simulate(mechanism, steps=STEPS), repeat),
                   solve=measure(lambda: kinematics.trace(motor), repeat),
                   solve_angles=measure(solve_with_angles, repeat))
    if count <= lm_max:
        steps = STEPS if count <= lm_full else min(lm_steps, STEPS)
        seconds, worst, _ = least_squares_revolution(kinematics, motor[:steps])
        row.least_squares_s = seconds * STEPS / steps
        row.least_squares_estimated = steps < STEPS
        row.least_squares_residual = worst
        # the baseline solves the same problem: compare its poses with chacra's
        row.least_squares_error = _least_squares_agreement(kinematics, reference, motor[:steps])
    return row


def _least_squares_agreement(kinematics: Kinematics, reference, motor: np.ndarray) -> float:
    """Largest difference (mm or radians) between least_squares' and chacra's states over the first steps."""
    system = kinematics.system
    state = system.state_from_poses(kinematics.compiled.angle_a, kinematics.compiled.position_a)
    worst = 0.0
    for step, angle in enumerate(motor[: min(len(motor), 5)]):
        state = least_squares(system.residual, state, jac=lambda x, m: system.jacobian(x).toarray(), method="lm",
                              args=(float(angle),)).x
        expected = system.state_from_poses(reference.angles[step], reference.positions[step])
        worst = max(worst, float(np.max(np.abs(state - expected))))
    return worst


# ------------------------------------------------------------------ pylinkage


def pylinkage_four_bar(crank: float, coupler: float, rocker: float, frame: float, input_deg: float):
    """The four-bar of :func:`chacra.examples.four_bar` in pylinkage (the elbow on the same branch)."""
    import pylinkage as pl

    mechanism = four_bar(crank, coupler, rocker, frame, input_deg=input_deg)
    elbow = mechanism.body("rocker").pose_a.apply([rocker, 0.0])
    axle, pivot = pl.Ground(0.0, 0.0), pl.Ground(frame, 0.0)
    driver = pl.Crank(anchor=axle, radius=crank, angular_velocity=2 * math.pi / STEPS,
                      initial_angle=math.radians(input_deg))
    dyad = pl.RRRDyad(driver.output, pivot, distance1=coupler, distance2=rocker, x=elbow[0], y=elbow[1])
    return pl.Linkage([axle, pivot, driver, dyad], name="four-bar"), mechanism


def pylinkage_jansen():
    """Jansen's leg of :func:`chacra.examples.jansen_leg` in pylinkage, every joint on the same branch."""
    import pylinkage as pl

    n = JANSEN_LENGTHS
    mechanism = jansen_leg()

    def joint_between(first: str, second: str) -> np.ndarray:
        joint = next(j for j in mechanism.joints if {j.body_a, j.body_b} == {first, second})
        return mechanism.body(joint.body_a).pose_a.apply(joint.point_a)

    upper, lower = joint_between("upper-bar", "back-triangle"), joint_between("lower-bar", "hip-bar")
    back, knee = joint_between("back-triangle", "knee-bar"), joint_between("knee-bar", "foot")
    foot = mechanism.body("foot").pose_a.apply(mechanism.body("foot").outline[2])
    axle, fixed = pl.Ground(0.0, 0.0), pl.Ground(-n["a"], -n["l"])
    crank = pl.Crank(anchor=axle, radius=n["m"], angular_velocity=2 * math.pi / STEPS, initial_angle=0.0)
    upper_joint = pl.RRRDyad(crank.output, fixed, distance1=n["j"], distance2=n["b"], x=upper[0], y=upper[1])
    lower_joint = pl.RRRDyad(crank.output, fixed, distance1=n["k"], distance2=n["c"], x=lower[0], y=lower[1])
    back_joint = pl.RRRDyad(upper_joint, fixed, distance1=n["e"], distance2=n["d"], x=back[0], y=back[1])
    knee_joint = pl.RRRDyad(back_joint, lower_joint, distance1=n["f"], distance2=n["g"], x=knee[0], y=knee[1])
    foot_joint = pl.RRRDyad(knee_joint, lower_joint, distance1=n["h"], distance2=n["i"], x=foot[0], y=foot[1])
    linkage = pl.Linkage([axle, fixed, crank, upper_joint, lower_joint, back_joint, knee_joint, foot_joint],
                         name="jansen-leg")
    return linkage, mechanism


@dataclass
class LinkageRow:
    name: str
    simulate: Timing
    solve: Timing
    solve_angles: Timing
    plain: Timing
    fast: Timing
    path_error_mm: float


def time_linkage(name: str, linkage, mechanism, tracked_point, repeat: int) -> LinkageRow:
    motor = np.radians(motor_angles(STEPS))
    kinematics = Kinematics(mechanism)
    body, local = tracked_point
    linkage.step_fast(iterations=STEPS)  # compiles the numba solver; not timed
    path = linkage.step_fast(iterations=STEPS)[:, -1, :]
    result = kinematics.trace(motor)
    index = kinematics.compiled.body_ids.index(body)
    placed = (result.positions[:, index, 0] + 1j * result.positions[:, index, 1]
              + np.exp(1j * result.angles[:, index]) * complex(*local))
    # pylinkage yields each step after turning the crank: its step k is chacra's step k + 1
    ours = np.roll(np.column_stack([placed.real, placed.imag]), -1, axis=0)
    error = float(np.max(np.abs(ours - path)))

    def solve_with_angles():
        trace = kinematics.trace(motor)
        return trace.angles, trace.positions

    return LinkageRow(
        name,
        simulate=measure(lambda: chacra.simulate(mechanism, steps=STEPS), repeat),
        solve=measure(lambda: kinematics.trace(motor), repeat),
        solve_angles=measure(solve_with_angles, repeat),
        plain=measure(lambda: sum(1 for _ in linkage.step(iterations=STEPS)), max(3, repeat // 3), 0.05),
        fast=measure(lambda: linkage.step_fast(iterations=STEPS), repeat),
        path_error_mm=error,
    )


# ------------------------------------------------------------------ report


def _time(timing: Timing | None) -> str:
    if timing is None:
        return "-"
    return f"{_ms(timing.best)} / {_ms(timing.median)}"


def _ms(seconds: float) -> str:
    milliseconds = 1e3 * seconds
    if milliseconds >= 100:
        return f"{milliseconds:.0f}"
    if milliseconds >= 1:
        return f"{milliseconds:.2f}"
    return f"{milliseconds:.3f}"


def _verdict(passed: bool) -> str:
    return "pass" if passed else "FAIL"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=list(CHAIN_SIZES), help="chain lengths (components)")
    parser.add_argument("--repeat", type=int, default=15, help="timing samples per figure (default 15)")
    parser.add_argument("--lm-full", type=int, default=30,
                        help="least_squares over the whole revolution up to this many components (default 30)")
    parser.add_argument("--lm-max", type=int, default=100,
                        help="least_squares at all up to this many components (default 100)")
    parser.add_argument("--lm-steps", type=int, default=6, help="steps timed beyond --lm-full (default 6)")
    parser.add_argument("--cache", type=Path, default=Path(os.environ.get(
        "CHACRA_BENCHMARK_CACHE", Path.home() / ".cache" / "chacra" / "benchmarks")), help="where designs are cached")
    parser.add_argument("--redesign", action="store_true", help="design the chains again instead of loading them")
    parser.add_argument("--skip-pylinkage", action="store_true", help="leave out the pylinkage comparison")
    arguments = parser.parse_args(argv)

    print(f"chacra simulate benchmark: one revolution of {STEPS} steps; ms per revolution as best / median "
          f"of {arguments.repeat} samples")
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}, {os.cpu_count()} cores, "
          f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} at the start")
    print()

    rows = []
    for count in arguments.sizes:
        rows.append(time_chain(count, arguments.cache, arguments.redesign, arguments.repeat, arguments.lm_full,
                               arguments.lm_max, arguments.lm_steps))
    header = (f"{'chain':>6} {'bodies':>6} {'unknowns':>8}   {'simulate':>15}   {'solve':>15}   {'+angles':>15}   "
              f"{'least_squares':>13}   {'ratio':>6}   {'ratio':>6}")
    print(header)
    print(f"{'':>6} {'':>6} {'':>8}   {'chacra.simulate':>15}   {'Kinematics.trace':>15}   {'':>15}   "
          f"{'lm, per rev.':>13}   {'/simul.':>6}   {'/solve':>6}")
    print("-" * len(header))
    for row in rows:
        if row.least_squares_s is None:
            lm, ratio_simulate, ratio_solve = "-", "-", "-"
        else:
            mark = "~" if row.least_squares_estimated else ""
            lm = f"{mark}{_ms(row.least_squares_s)}"
            ratio_simulate = f"{mark}{row.least_squares_s / row.simulate.best:.0f}x"
            ratio_solve = f"{mark}{row.least_squares_s / row.solve.best:.0f}x"
        print(f"{row.count:>6} {row.bodies:>6} {row.unknowns:>8}   {_time(row.simulate):>15}   {_time(row.solve):>15}   "
              f"{_time(row.solve_angles):>15}   {lm:>13}   {ratio_simulate:>6}   {ratio_solve:>6}")
    print()
    for row in rows:
        if row.least_squares_residual is not None:
            print(f"  least_squares on chain-{row.count}: largest residual {row.least_squares_residual:.1e} "
                  f"(chacra's Newton stops below {NEWTON_RESIDUAL:.0e}); largest state difference from chacra "
                  f"over the first steps {row.least_squares_error:.1e}")
    if any(row.least_squares_estimated for row in rows):
        print(f"  ~ extrapolated from {arguments.lm_steps} steps: dense Levenberg-Marquardt costs O(n^3) per iteration")
    print()

    checks = []
    by_count = {row.count: row for row in rows}
    if 30 in by_count:
        row = by_count[30]
        checks.append((f"30 components: simulate {row.simulate.best_ms:.2f} ms <= {SIMULATE_30_MS:.0f} ms",
                       row.simulate.best_ms <= SIMULATE_30_MS))
        if row.least_squares_s is not None:
            ratio = row.least_squares_s / row.simulate.best
            checks.append((f"30 components: {ratio:.0f}x faster than least_squares >= {LEAST_SQUARES_RATIO:.0f}x",
                           ratio >= LEAST_SQUARES_RATIO))
    if 30 in by_count and 300 in by_count:
        small, large = by_count[30], by_count[300]
        for label, small_timing, large_timing in (("simulate", small.simulate, large.simulate),
                                                  ("solve", small.solve, large.solve),
                                                  ("solve+angles", small.solve_angles, large.solve_angles)):
            best = large_timing.best / small_timing.best
            median = large_timing.median / small_timing.median
            checks.append((f"growth 300 vs 30 components, {label}: {best:.1f}x (medians {median:.1f}x) "
                           f"<= {GROWTH_LIMIT:.0f}x (bodies {large.bodies / small.bodies:.1f}x)", best <= GROWTH_LIMIT))

    if not arguments.skip_pylinkage:
        import pylinkage

        linkages = []
        four, four_mechanism = pylinkage_four_bar(20.0, 50.0, 40.0, 50.0, 30.0)
        linkages.append(time_linkage("four-bar", four, four_mechanism, ("rocker", (40.0, 0.0)), arguments.repeat))
        jansen, jansen_mechanism = pylinkage_jansen()
        linkages.append(time_linkage("jansen-leg", jansen, jansen_mechanism,
                                     ("foot", tuple(jansen_mechanism.body("foot").outline[2])), arguments.repeat))
        print(f"against pylinkage {pylinkage.__version__} (same linkage, same branch; ms per revolution, "
              f"best / median)")
        header = (f"{'linkage':<11} {'simulate':>13}   {'solve':>13}   {'+angles':>13}   {'pl step()':>13}   "
                  f"{'pl step_fast()':>14}   {'step/solve':>10}   {'fast/solve':>10}   {'fast/+angl':>10}   "
                  f"{'fast/simul':>10}")
        print(header)
        print("-" * len(header))
        for row in linkages:
            print(f"{row.name:<11} {_time(row.simulate):>13}   {_time(row.solve):>13}   {_time(row.solve_angles):>13}   "
                  f"{_time(row.plain):>13}   {_time(row.fast):>14}   {row.plain.best / row.solve.best:>9.1f}x   "
                  f"{row.fast.best / row.solve.best:>9.2f}x   {row.fast.best / row.solve_angles.best:>9.2f}x   "
                  f"{row.fast.best / row.simulate.best:>9.2f}x")
        print("  (paths agree: largest difference of the tracked joint "
              + ", ".join(f"{row.name} {row.path_error_mm:.1e} mm" for row in linkages) + ")")
        print()
        for row in linkages:
            checks.append((f"{row.name}: solve {row.solve.best_ms:.3f} ms faster than pylinkage step_fast "
                           f"{row.fast.best_ms:.3f} ms", row.solve.best < row.fast.best))

    print("targets:")
    for text, passed in checks:
        print(f"  {_verdict(passed)}  {text}")
    print(f"load average {' '.join(f'{x:.2f}' for x in os.getloadavg())} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
