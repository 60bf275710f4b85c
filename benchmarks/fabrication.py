"""Benchmark: design + fabrication layout + the fabrication check, for the built-in examples and serial chains.

Run ``python benchmarks/fabrication.py`` (``--help`` for options). For every
case it times, in one process, :func:`chacra.synthesis.design` (the bare
mechanism), then :func:`chacra.fabrication.plan_fabrication` (physical parts,
collisions over the cycle, layers and pins; "layout") and
:func:`chacra.fabrication.check.check_plan` (the fabrication check), and
prints the median of a few runs after a warm-up, the stages of the layout,
and the figures of the result: layers against their lower bound, pins,
spacer rings, and the check's problems by kind.

Targets (issues 11 and 14), printed next to the figures:

- Dragon neck: design + layout (+ check) at most 150 ms;
- chain of 100 parts: design + layout (+ check) at most 2 s;
- growth near linear: ``t(100) / t(30) <= 100 / 30`` for the chains.

The chains are those of ``benchmarks/design.py`` (``CHAIN_LINK``: links of 80 x 30 mm turning 20 degrees;
``chain_character``'s default links are too narrow for 3 mm pins and are refused), designed with
``allow_unbuildable=True`` as issue 11 measures them (``--strict-chains``: without). A case that cannot be
designed is reported as refused, never a stopped benchmark.

Memory (issue 14): after the timed runs, one more layout and check of each case run under
``tracemalloc``; its peak (the Python heap: numpy arrays and Python objects; GEOS's own allocations are
not traced) is printed in MB, with the peak per body.

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
import tracemalloc

from chacra.errors import DesignError
from chacra.examples import chain_character, example, example_names
from chacra.fabrication import plan_fabrication
from chacra.fabrication.check import check_plan
from chacra.synthesis import design as synthesis_design

__all__ = ["main", "time_case"]

#: Design + layout + check targets in milliseconds.
TARGETS_MS = {"dragon-neck": 150.0, "chain-100": 2000.0}


#: The chains' links, as benchmarks/design.py's CHAIN_LINK: 80 mm long, 30 mm wide, turning 20 degrees.
CHAIN_LINK = {"link_length": 80.0, "link_width": 30.0, "turn_deg": 20.0}


def peak_memory(mechanism) -> float:
    """Peak traced memory (MB) of one layout and check of ``mechanism`` (untimed: tracing slows it down)."""
    tracemalloc.start()
    try:
        check_plan(plan_fabrication(mechanism))
        return tracemalloc.get_traced_memory()[1] / 1e6
    finally:
        tracemalloc.stop()


_CPU: list[float] = []  # CPU milliseconds of the last timed runs (this process's own, whatever the load)


def _ms(function):
    start, cpu = time.perf_counter(), time.process_time()
    result = function()
    _CPU.append((time.process_time() - cpu) * 1e3)
    return (time.perf_counter() - start) * 1e3, result


def time_case(name: str, character, repeats: int, budget_s: float, allow_unbuildable: bool = False) -> dict:
    """Medians (ms) of design, layout and check, the layout's stages, and the figures of the last run.

    With ``allow_unbuildable``, the design goes on where the synthesis would refuse (issue 11 times the
    chains so: a long chain's last links are floppy, and the layout is what is measured).
    """
    def designed():
        return synthesis_design(character, allow_unbuildable=allow_unbuildable)

    first, mechanism = _ms(designed)
    layout_first, plan = _ms(lambda: plan_fabrication(mechanism))
    count = max(1, min(repeats, int(budget_s * 1e3 // max(first + layout_first, 1e-3))))
    designs, layouts, checks, stages, cpus = [], [], [], [], []
    check = None
    for _ in range(count):
        _CPU.clear()
        elapsed, mechanism = _ms(designed)
        designs.append(elapsed)
        elapsed, plan = _ms(lambda: plan_fabrication(mechanism))
        layouts.append(elapsed)
        stages.append(plan.timings)
        elapsed, check = _ms(lambda: check_plan(plan))
        checks.append(elapsed)
        cpus.append(sum(_CPU))
    stage = {key: statistics.median(s[key] for s in stages) * 1e3 for key in ("parts", "collisions", "layers")}
    return {"name": name, "bodies": len(mechanism.bodies), "design": statistics.median(designs),
            "layout": statistics.median(layouts), "check": statistics.median(checks), "stages": stage,
            "cpu": statistics.median(cpus),
            "figures": check.figures(), "problems": check.counts(), "runs": count, "peak_mb": peak_memory(mechanism)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="timed runs per case (default 3)")
    parser.add_argument("--budget", type=float, default=20.0, help="seconds of timed runs per case at most")
    parser.add_argument("--chains", type=int, nargs="*", default=[30, 100], help="chain sizes (default 30 100)")
    parser.add_argument("--examples", nargs="*", default=None, help="example names (default: all)")
    parser.add_argument("--strict-chains", action="store_true",
                        help="design the chains without allow_unbuildable (a floppy chain is then refused)")
    arguments = parser.parse_args(argv)
    names = example_names() if arguments.examples is None else arguments.examples
    cases = [(name, example(name)) for name in names]
    cases += [(f"chain-{n}", chain_character(n, **CHAIN_LINK)) for n in arguments.chains]
    results, refused = [], []
    for name, character in cases:
        try:
            results.append(time_case(name, character, arguments.repeats, arguments.budget,
                                     allow_unbuildable=name.startswith("chain-") and not arguments.strict_chains))
        except DesignError as error:  # reported, not timed: the benchmark goes on
            refused.append(f"{name}: refused: {error}")
    load = os.getloadavg()
    print("design (chacra.synthesis.design) + layout (plan_fabrication) + check (check_plan), ms, median")
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} after the runs")
    print("cpu = CPU time of design + layout + check in this process (less sensitive to the load than the rest)")
    header = (f"{'case':<15}{'bodies':>7}{'design':>9}{'layout':>9}{'check':>8}{'total':>9}{'cpu':>8}  "
              f"{'parts':>7}{'collide':>8}{'layers':>8}  {'layers/lb':>9}{'pins':>6}{'rings':>6}{'peak MB':>9}"
              f"{'kB/body':>8}  problems; target")
    print(header)
    print("-" * len(header))
    for r in results:
        total = r["design"] + r["layout"] + r["check"]
        target = TARGETS_MS.get(r["name"])
        verdict = "" if target is None else f"{'PASS' if total <= target else 'FAIL'} (<= {target:g})"
        figures, stages = r["figures"], r["stages"]
        problems = ", ".join(f"{k} {v}" for k, v in r["problems"].items()) or "none"
        print(f"{r['name']:<15}{r['bodies']:>7}{r['design']:>9.1f}{r['layout']:>9.1f}{r['check']:>8.1f}"
              f"{total:>9.1f}{r['cpu']:>8.1f}  {stages['parts']:>7.1f}{stages['collisions']:>8.1f}{stages['layers']:>8.1f}  "
              f"{figures['layers']:>4}/{figures['lower_bound']:<4}{figures['pins']:>6}{figures['spacer_rings']:>6}"
              f"{r['peak_mb']:>9.1f}{r['peak_mb'] * 1e3 / r['bodies']:>8.1f}  {problems}; {verdict}")
    for line in refused:
        print(line)
    _print_growth({r["name"]: r for r in results})
    return 0


def _print_growth(by_name: dict) -> None:
    """t(100) / t(30) of the chains, against 100 / 30 (no faster than linear), and the same for the peak memory."""
    small, large = by_name.get("chain-30"), by_name.get("chain-100")
    if small is None or large is None:
        return
    limit = 100 / 30
    print()
    print("growth (chains of 30 and 100 parts):")
    for label, value in (("total", lambda r: r["design"] + r["layout"] + r["check"]), ("cpu", lambda r: r["cpu"]),
                         ("design", lambda r: r["design"]), ("layout", lambda r: r["layout"]),
                         ("check", lambda r: r["check"]), ("peak memory", lambda r: r["peak_mb"])):
        ratio = value(large) / max(value(small), 1e-9)
        print(f"  {label:<12} {value(small):9.1f} -> {value(large):9.1f};  t(100)/t(30) = {ratio:5.2f} "
              f"vs 100/30 = {limit:.2f}  {'PASS' if ratio <= limit else 'FAIL'} (no faster than linear)")


if __name__ == "__main__":
    raise SystemExit(main())
