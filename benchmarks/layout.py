"""Benchmark: the fabrication layout and check alone (what ``chacra.design`` does after the synthesis).

Run ``python benchmarks/layout.py`` (``--help`` for options). Every case (the
built-in examples and a chain of 100 parts, ``CHAIN_LINK`` as in
``benchmarks/design.py``) is synthesized once, outside the timing, by
:func:`chacra.app.design.design_checked` without the fabrication; then
:func:`chacra.fabrication.plan_fabrication` and
:func:`chacra.fabrication.check.check_plan` (together what
:func:`chacra.app.design.fabricate_checked` does) are timed: the CPU time
(``time.process_time``, this process's own whatever the machine's load),
median of the repeats after one warm-up run, with the plan's stages (parts,
simulate, collisions, layers, the rest of the plan: pins and spacers) and the
check.

Targets (CPU, layout + check): Dragon neck <= 35 ms, Ballerina <= 60 ms, the
chain of 100 <= 0.6 s (issue 11's 2 s is for design + layout), and growth
near linear: ``t(100) / t(30) <= 100 / 30`` (printed when both chains are run,
e.g. ``--chains 30 100``).

With ``--against SRC`` (a ``src`` folder of another checkout, e.g. the code
before a change), the same cases are also timed by that code in a child
process, one round each in turn (so that both see the same load), and the
ratio of the medians is printed: baseline / this code, above 1 when this code
is faster.

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

__all__ = ["main", "time_rounds"]

#: The chains' links, as benchmarks/design.py's CHAIN_LINK: 80 mm long, 30 mm wide, turning 20 degrees.
CHAIN_LINK = {"link_length": 80.0, "link_width": 30.0, "turn_deg": 20.0}
#: CPU targets of layout + check, milliseconds.
TARGETS_MS = {"dragon-neck": 35.0, "ballerina": 60.0, "chain-100": 600.0}
STAGES = ("parts", "simulate", "collisions", "layers", "pins", "check")


def _cases(names: list[str], chains: list[int]):
    from chacra.examples import chain_character, example

    for name in names:
        yield name, example(name)
    for size in chains:
        yield f"chain-{size}", chain_character(size, **CHAIN_LINK)


def _mechanisms(names: list[str], chains: list[int]) -> dict:
    """Every case's synthesized mechanism, and the fabrication settings ``design_checked`` lays it out with."""
    from chacra.app.design import design_checked
    from chacra.fabrication import FabricationSettings

    found = {}
    for name, character in _cases(names, chains):
        mechanism, _, _ = design_checked(character, fabricate=False, allow_unbuildable=True)
        found[name] = mechanism, FabricationSettings()
    return found


def _one_run(mechanism, settings) -> dict[str, float]:
    """CPU milliseconds of one layout and check, in all and by stage."""
    from chacra.fabrication import plan_fabrication
    from chacra.fabrication.check import check_plan

    started = time.process_time()
    plan = plan_fabrication(mechanism, settings)
    planned = time.process_time()
    check_plan(plan)
    ended = time.process_time()
    timings = {key: plan.timings.get(key, 0.0) * 1e3 for key in ("parts", "simulate", "collisions", "layers")}
    timings["pins"] = max(plan.timings.get("total", 0.0) * 1e3 - sum(timings.values()), 0.0)
    timings["check"] = (ended - planned) * 1e3
    timings["total"] = (ended - started) * 1e3
    return timings


def time_rounds(mechanisms: dict, repeats: int) -> dict[str, list[dict[str, float]]]:
    """``repeats`` timed runs of every case (after one untimed warm-up), by case."""
    runs: dict[str, list[dict[str, float]]] = {}
    for name, (mechanism, settings) in mechanisms.items():
        _one_run(mechanism, settings)
        runs[name] = [_one_run(mechanism, settings) for _ in range(repeats)]
    return runs


def _medians(runs: list[dict[str, float]]) -> dict[str, float]:
    return {key: statistics.median(run[key] for run in runs) for key in runs[0]}


def _child(src: str, arguments: argparse.Namespace, repeats: int) -> dict:
    command = [sys.executable, os.path.abspath(__file__), "--json", "--repeats", str(repeats),
               "--chains", *map(str, arguments.chains), "--examples", *arguments.examples]
    environment = dict(os.environ, PYTHONPATH=src)
    output = subprocess.run(command, env=environment, capture_output=True, text=True, check=True).stdout
    return json.loads(output.strip().splitlines()[-1])


def _print_growth(ours: dict, theirs: dict | None) -> None:
    """t(100) / t(30) of the layout + check, against 100 / 30 (linear), when both chains were timed."""
    if not ours.get("chain-30") or not ours.get("chain-100"):
        return
    def growth(runs):
        return _medians(runs["chain-100"])["total"] / max(_medians(runs["chain-30"])["total"], 1e-9)
    line = f"growth t(chain-100) / t(chain-30): {growth(ours):.2f} (linear: {100 / 30:.2f}"
    line += f"; {'PASS' if growth(ours) <= 100 / 30 else 'FAIL'})"
    if theirs and theirs.get("chain-30") and theirs.get("chain-100"):
        line += f", baseline {growth(theirs):.2f}"
    print(line)


def main(argv: list[str] | None = None) -> int:
    from chacra.examples import example_names

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per case and round (default 5)")
    parser.add_argument("--rounds", type=int, default=2, help="rounds in turn with --against (default 2)")
    parser.add_argument("--chains", type=int, nargs="*", default=[100], help="chain sizes (default 100)")
    parser.add_argument("--examples", nargs="*", default=None, help="example names (default: all)")
    parser.add_argument("--against", default=None, help="the src folder of a baseline checkout")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # a child's output
    arguments = parser.parse_args(argv)
    arguments.examples = list(example_names()) if arguments.examples is None else arguments.examples
    mechanisms = _mechanisms(arguments.examples, arguments.chains)
    # a chain of 100 takes seconds a run: fewer repeats of it
    def repeats_of(name):
        return max(1, arguments.repeats // 3) if name.startswith("chain-") and int(name[6:]) > 30 else arguments.repeats

    def timed() -> dict:
        found = {}
        for name in mechanisms:
            found.update(time_rounds({name: mechanisms[name]}, repeats_of(name)))
        return found

    if arguments.json:
        print(json.dumps(timed()))
        return 0
    ours: dict[str, list] = {name: [] for name in mechanisms}
    theirs: dict[str, list] = {name: [] for name in mechanisms}
    for _ in range(arguments.rounds if arguments.against else 1):
        if arguments.against:
            for name, runs in _child(arguments.against, arguments, arguments.repeats).items():
                theirs[name] += runs
        for name, runs in timed().items():
            ours[name] += runs
    load = os.getloadavg()
    print("layout (plan_fabrication) + check (check_plan), CPU ms, median; synthesis outside the timing")
    print("stages: parts, simulate, collisions, layers and pins from plan.timings (wall clock), check in CPU")
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} after the runs")
    header = f"{'case':<15}{'total':>8}" + "".join(f"{stage:>11}" for stage in STAGES)
    if arguments.against:
        header += f"{'baseline':>10}{'ratio':>7}"
    print(header + "  target")
    print("-" * (len(header) + 16))
    for name in mechanisms:
        medians = _medians(ours[name])
        line = f"{name:<15}{medians['total']:>8.1f}" + "".join(f"{medians[stage]:>11.1f}" for stage in STAGES)
        if arguments.against:
            base = _medians(theirs[name])
            line += f"{base['total']:>10.1f}{base['total'] / max(medians['total'], 1e-9):>6.2f}x"
        target = TARGETS_MS.get(name)
        if target is not None:
            line += f"  {'PASS' if medians['total'] <= target else 'FAIL'} (<= {target:g})"
        print(line)
    _print_growth(ours, theirs if arguments.against else None)
    if arguments.against:
        print()
        print("baseline stages (CPU ms, median):")
        for name in mechanisms:
            base = _medians(theirs[name])
            print(f"{name:<15}{base['total']:>8.1f}" + "".join(f"{base[stage]:>11.1f}" for stage in STAGES))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
