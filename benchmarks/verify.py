"""Benchmark: chacra.verify and the part of the design that is not the search, for the examples and chains.

Run ``python benchmarks/verify.py`` (``--help`` for options). For every case the
mechanism is designed once (``allow_unbuildable=True``: the chains of 80 x 30 mm
links turning 20 degrees are too floppy to drive and refused without it), then,
in CPU time (``time.process_time``), median of a few runs:

- verify: :func:`chacra.verify` of the mechanism against the character, with no
  report remembered (verify remembers its last few: the same mechanism verified again
  against the same character gets its report at once);
- no search: :func:`chacra.synthesis.design_with_report` with its search
  (:func:`chacra.synthesis.synthesize`) answered from a cache filled by an untimed
  run: assembly, the hole gaps, its own verification, the robustness check and
  the report;
- +verify: no search, then :func:`chacra.verify` of the mechanism it returns (what a
  user's design and verify cost besides the search: the verification is done once);
- robustness: :func:`chacra.synthesis.robustness.wander_ratio` alone;
- singular values: the smallest singular value of the Jacobian at verify's
  samples (:func:`chacra.analysis.verify.smallest_of`), against the
  baseline of one SVD per sample in this process (one
  :func:`~chacra.kinematics.newton.smallest_singular_value` each), with the ratio;
- worst play: the worst part's play as robustness measures it
  (:func:`chacra.analysis.play.worst_play`) against the baseline
  :func:`chacra.analysis.play.play` of every body (the parts and the bars chacra adds), with the ratio.

Goals (the verify branch): verify and the non-search part of the design at half their time at the start
(Dragon neck 27 and 39 ms, Ballerina 43 and 61 ms CPU), the robustness check of a 100-part chain well
under 0.5 s; (the rest3 branch) the Dragon neck's +verify at most 25 ms. The baselines in the same process
show the two measures that changed most.

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures).
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from dataclasses import dataclass
from unittest import mock

import numpy as np

import chacra
from chacra.analysis.play import play, worst_play
from chacra.analysis.statics import jacobians
from chacra.examples import chain_character, example, example_names
from chacra.kinematics import Kinematics, motor_angles
from chacra.analysis.verify import smallest_of
from chacra.kinematics.newton import smallest_singular_value
from chacra.synthesis import design_with_report, synthesize
from chacra.synthesis import report as report_module
from chacra.synthesis.report import design_options
from chacra.synthesis.robustness import character_parts, wander_ratio
from chacra.threads import single_threaded

verify_module = sys.modules["chacra.analysis.verify"]  # the module (chacra.analysis.verify is the function)

__all__ = ["Figures", "measure", "main"]

#: The chains' links, as benchmarks/design.py's CHAIN_LINK: 80 mm long, 30 mm wide, turning 20 degrees.
CHAIN_LINK = {"link_length": 80.0, "link_width": 30.0, "turn_deg": 20.0}
#: CPU times at the start of the verify branch (commit c316dd3), ms, for the goals: verify, no search.
START_MS = {"dragon-neck": (27.0, 39.0), "ballerina": (43.0, 61.0)}
#: the rest of the design and chacra.verify of its mechanism (no search), ms: the goal of issues 10 / 11
REST_AND_VERIFY_MS = {"dragon-neck": 25.0}
_SAMPLES = 36  # verify's evenly spread singular-value samples


@dataclass(frozen=True)
class Figures:
    """Median CPU times of one case, milliseconds."""

    name: str
    parts: int
    columns: int
    verify_ms: float
    no_search_ms: float
    robustness_ms: float
    singular_ms: float
    singular_baseline_ms: float
    worst_play_ms: float
    play_baseline_ms: float
    repeats: int
    rest_and_verify_ms: float = math.nan


def _cpu(function, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.process_time()
        function()
        times.append((time.process_time() - start) * 1e3)
    return statistics.median(times)


def _cached_search():
    """``synthesize`` answering from a cache (keyed by the character and the options) once it has answered."""
    cache = {}

    def search(character, options=None):
        key = (id(character), options)
        if key not in cache:
            cache[key] = synthesize(character, options)
        return cache[key]

    return search


def _forgotten(function):
    """``function`` run with no verification remembered (:func:`chacra.verify` remembers its last reports)."""
    def run():
        getattr(verify_module, "forget_reports", lambda: None)()  # (older code, --against: nothing remembered)
        return function()

    return run


@single_threaded
def measure(name: str, character, repeats: int) -> Figures:
    """The figures of one case."""
    options = design_options(allow_unbuildable=True)
    mechanism, built = design_with_report(character, options)
    verify_ms = _cpu(_forgotten(lambda: chacra.verify(mechanism, character)), repeats)

    with mock.patch.object(report_module, "synthesize", _cached_search()):
        design_with_report(character, options)  # fills the cache
        no_search_ms = _cpu(_forgotten(lambda: design_with_report(character, options)), repeats)
        # the rest of the design and then chacra.verify of its mechanism, as a user's design and verify
        rest_and_verify_ms = _cpu(_forgotten(lambda: chacra.verify(design_with_report(character, options)[0],
                                                                   character)), repeats)

    tolerance = built.verification.tolerance_mm
    motor_b = math.radians(built.motor_deg_at_pose_b)
    robustness_ms = _cpu(lambda: wander_ratio(mechanism, tolerance, motor_b), repeats)

    kinematics = Kinematics(mechanism)
    system = kinematics.system
    trace = kinematics.trace(np.radians(motor_angles(360, full_turn=True)))
    samples = np.linspace(0, len(trace.motor_rad) - 1, _SAMPLES).round().astype(int)
    states = np.array([system.state_from_poses(trace.angles[k], trace.positions[k]) for k in samples])
    singular_ms = _cpu(lambda: smallest_of(system, states), repeats)
    singular_baseline_ms = _cpu(lambda: min(smallest_singular_value(system.jacobian(s)) for s in states), repeats)

    motor = np.sort(np.append(np.linspace(0.0, 2.0 * math.pi, 48, endpoint=False), motor_b % (2.0 * math.pi)))
    angles = kinematics.trace(motor).angles
    compiled = kinematics.compiled
    parts, vertices = character_parts(mechanism, compiled)
    jacobian = jacobians(kinematics, angles).factorize()
    worst_play_ms = _cpu(lambda: worst_play(jacobian, system, compiled, angles, vertices, 0.1, parts), repeats)
    play_baseline_ms = _cpu(lambda: play(jacobian, system, compiled, angles, vertices, 0.1, None, parts), repeats)
    return Figures(name, len(character.components), system.n_variables, verify_ms, no_search_ms, robustness_ms,
                   singular_ms, singular_baseline_ms, worst_play_ms, play_baseline_ms, repeats, rest_and_verify_ms)


def _goal(name: str, index: int, value: float) -> str:
    start = START_MS.get(name)
    if start is None:
        return ""
    half = start[index] / 2
    return f"{'PASS' if value <= half else 'FAIL'} (<= {half:g})"


def _rest_goal(name: str, value: float) -> str:
    goal = REST_AND_VERIFY_MS.get(name)
    return "" if goal is None else f"{'PASS' if value <= goal else 'FAIL'} (<= {goal:g})"


def _print_table(figures: list[Figures]) -> None:
    header = (f"{'case':<14}{'parts':>6}{'cols':>6}{'verify':>9}{'goal':>15}{'no search':>11}{'goal':>15}"
              f"{'+verify':>9}{'goal':>15}"
              f"{'robust':>9}{'sing.':>8}{'1/sample':>9}{'ratio':>7}{'worst':>8}{'play()':>8}{'ratio':>7}{'runs':>6}")
    print(header)
    print("-" * len(header))
    for f in figures:
        print(f"{f.name:<14}{f.parts:>6}{f.columns:>6}{f.verify_ms:>9.1f}{_goal(f.name, 0, f.verify_ms):>15}"
              f"{f.no_search_ms:>11.1f}{_goal(f.name, 1, f.no_search_ms):>15}{f.rest_and_verify_ms:>9.1f}"
              f"{_rest_goal(f.name, f.rest_and_verify_ms):>15}{f.robustness_ms:>9.1f}"
              f"{f.singular_ms:>8.2f}{f.singular_baseline_ms:>9.2f}{f.singular_baseline_ms / f.singular_ms:>7.1f}"
              f"{f.worst_play_ms:>8.1f}{f.play_baseline_ms:>8.1f}{f.play_baseline_ms / f.worst_play_ms:>7.1f}"
              f"{f.repeats:>6}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7, help="timed runs of each figure (default 7)")
    parser.add_argument("--chains", type=int, nargs="*", default=[30, 100], help="chain sizes (default 30 100)")
    parser.add_argument("--examples", nargs="*", default=None, help="example names (default: all)")
    arguments = parser.parse_args(argv)
    names = example_names() if arguments.examples is None else arguments.examples
    cases = [(name, example(name)) for name in names]
    cases += [(f"chain-{n}", chain_character(n, **CHAIN_LINK)) for n in arguments.chains]
    figures = []
    for name, character in cases:
        repeats = arguments.repeats if len(character.components) <= 30 else max(1, arguments.repeats // 2)
        figures.append(measure(name, character, repeats))
    load = os.getloadavg()
    print("chacra.verify and the design without its search (CPU time, median of the timed runs)")
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} after the runs")
    print("milliseconds; verify = chacra.verify (nothing remembered); no search = design_with_report with the "
          "search answered from a cache; +verify = no search, then chacra.verify of its mechanism; robust = "
          "wander_ratio;")
    print(f"sing. = the smallest singular value at {_SAMPLES} samples (verify's smallest_of), 1/sample = one SVD "
          "per sample (the baseline), ratio = baseline / new;")
    print("worst = worst_play (robustness's figure), play() = play of every body (the baseline), ratio = "
          "baseline / new; goals: half the CPU time at the start of the branch")
    print()
    _print_table(figures)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
