"""Benchmark: time to design and to verify the built-in examples and serial chains.

Run ``python benchmarks/design.py`` (``--help`` for options). For every case it
times :func:`chacra.design` (the public call: it synthesizes, assembles and
verifies the mechanism itself, then lays it out ready to cut), then
:func:`chacra.verify` of the result against the character. To show where the
time goes it also times :func:`chacra.synthesis.design` (synthesis, assembly
and verification, without the fabrication layout) and
:func:`chacra.synthesis.synthesize` alone (the search). Each figure is the
median of a few repeats after one warm-up run (its time is printed as
"first"); a case whose single run is slow gets fewer repeats so that the
whole benchmark stays within a few minutes.

Targets (issues 3, 4, 10 and 11), printed next to the figures, with the fabrication layout included:

- Dragon neck: design + verify + layout at most 150 ms;
- Ballerina: design + verify + layout at most 300 ms;
- 30-part chain: design + verify + layout at most 1 s;
- 100-part chain: design + verify + layout at most 2 s (issue 11).

The chains of 80 x 30 mm links turning 20 degrees are too floppy to drive (0.1 mm of play in the pins lets
the last link wander far beyond the pose tolerance), and :func:`chacra.design` refuses them with a
:class:`DesignError`: a correct verdict. So for a chain two figures are printed against its target: the
time to the answer a user gets (the refusal, ``chacra.design(character)`` raising, or the design when it
is built), in a table of its own with the search's share of it; and the design made anyway
(``allow_unbuildable=True``) + verify + layout, in the main table like the examples.

For every case it also prints the shortest arm (the two closest holes of any one part; with the default
3 mm pins at least 5.2 mm) and the count of levers.
- growth no faster than linear: the 100-part chain's time per part at most
  the 30-part chain's, i.e. ``t(100) / t(30) <= 100 / 30``.

A built-in example that the fabrication check refuses (``UnbuildableError``) is still timed: every run
passes ``allow_unbuildable=True``, which does the same work and returns the design with its problems;
the problems are counted in the "fab" column.

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures).
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from dataclasses import dataclass

import chacra
from chacra.app.design import design_checked
from chacra.examples import chain_character, example, example_names
from chacra.errors import DesignError
from chacra.synthesis import design as synthesis_design
from chacra.synthesis import design_with_report, synthesize
from chacra.synthesis.report import design_options

__all__ = ["Answer", "Timing", "time_answer", "time_case", "main"]

#: The chains' links: 80 mm long and 30 mm wide, turning 20 degrees. chain_character's default links
#: (60 x 16 mm) are too narrow for a propagator with 3 mm pins: such a chain is refused (issue 10).
CHAIN_LINK = {"link_length": 80.0, "link_width": 30.0, "turn_deg": 20.0}

#: Design + verify (+ layout) targets in milliseconds; for a chain also the target of the time to its answer.
TARGETS_MS = {"dragon-neck": 150.0, "ballerina": 300.0, "chain-30": 1000.0, "chain-100": 2000.0}
CHAIN_SIZES = (6, 30, 100)


@dataclass(frozen=True)
class Timing:
    """Median times of one case, milliseconds.

    Attributes
    ----------
    name : str
    parts : int
        Components of the character (the root included).
    design_ms, verify_ms : float
        Medians of :func:`chacra.design` and of :func:`chacra.verify` of its result.
    unfabricated_ms, synthesize_ms : float
        Medians of :func:`chacra.synthesis.design` (no fabrication layout) and of the search alone.
    first_ms : float
        The untimed warm-up run of design + verify (caches empty, code cold).
    repeats : int
    ok : bool
        Whether the designed mechanism verifies against the character.
    shortest_arm_mm : float
        The two closest holes of any one part (at least 5.2 mm with the default 3 mm pins).
    levers : int
        Levers added (tabs carrying a pin beyond a part's outline).
    fabrication_problems : int
        Problems the fabrication check found in the design (0: it can be cut and assembled).
    cpu_ms : float
        Median CPU time of design + verify in this process (less sensitive to the machine's load).
    """

    name: str
    parts: int
    design_ms: float
    verify_ms: float
    unfabricated_ms: float
    synthesize_ms: float
    first_ms: float
    repeats: int
    ok: bool
    shortest_arm_mm: float = float("nan")
    levers: int = 0
    fabrication_problems: int = 0
    cpu_ms: float = float("nan")
    verify_anew_ms: float = float("nan")

    @property
    def total_ms(self) -> float:
        return self.design_ms + self.verify_ms

    @property
    def total_anew_ms(self) -> float:
        """Design + verify with verify's work done anew, as ``chacra verify`` of the file in a new process."""
        return self.design_ms + self.verify_anew_ms


def _forgotten(function):
    """``function`` run with no verification remembered (:func:`chacra.verify` remembers its last reports: the
    design's own check answers the verify of its result)."""
    import sys

    getattr(sys.modules["chacra.analysis.verify"], "forget_reports", lambda: None)()  # older code remembers none
    return function()


def _milliseconds(function) -> tuple[float, object]:
    start = time.perf_counter()
    result = function()
    return (time.perf_counter() - start) * 1e3, result


def time_case(name: str, character, repeats: int, budget_s: float) -> Timing:
    """Time one character: a warm-up run, then up to ``repeats`` runs or ``budget_s`` seconds of them."""
    design_first, mechanism = _milliseconds(lambda: chacra.design(character, allow_unbuildable=True))
    verify_first, report = _milliseconds(lambda: chacra.verify(mechanism, character))
    first = design_first + verify_first
    # a slow case gets fewer repeats (at least one): the budget bounds the whole case
    count = max(1, min(repeats, int(budget_s * 1e3 // max(first, 1e-3))))
    designs, verifies, unfabricated, searches, cpus, anew = [], [], [], [], [], []
    for _ in range(count):
        cpu = time.process_time()
        elapsed, mechanism = _milliseconds(lambda: chacra.design(character, allow_unbuildable=True))
        designs.append(elapsed)
        elapsed, report = _milliseconds(lambda: chacra.verify(mechanism, character))
        verifies.append(elapsed)
        cpus.append((time.process_time() - cpu) * 1e3)
        anew.append(_milliseconds(lambda: _forgotten(lambda: chacra.verify(mechanism, character)))[0])
        unfabricated.append(_milliseconds(lambda: synthesis_design(character, allow_unbuildable=True))[0])
        searches.append(_milliseconds(lambda: synthesize(character))[0])
    # allow_unbuildable: a chain too floppy to drive is refused without it (timed by time_answer)
    _, built = design_with_report(character, design_options(allow_unbuildable=True))
    _, _, check = design_checked(character, allow_unbuildable=True)
    return Timing(name, len(character.components), statistics.median(designs), statistics.median(verifies),
                  statistics.median(unfabricated), statistics.median(searches), first, count, bool(report.ok),
                  built.shortest_arm_mm, len(built.levers), len(check.problems) if check is not None else 0,
                  statistics.median(cpus), statistics.median(anew))


@dataclass(frozen=True)
class Answer:
    """The time to the answer a user gets from :func:`chacra.design` (no ``allow_unbuildable``), milliseconds.

    Attributes
    ----------
    name : str
    parts : int
    refused : str or None
        The refusal (the DesignError's message) or None when the design was built.
    wall_ms, cpu_ms : float
        Medians of the call, until it returns or raises.
    search_ms : float
        Median CPU time of the search alone (:func:`chacra.synthesis.synthesize`): the rest of the answer
        is assembly, verification and the robustness check (and the layout when it is built).
    repeats : int
    """

    name: str
    parts: int
    refused: str | None
    wall_ms: float
    cpu_ms: float
    search_ms: float
    repeats: int


def time_answer(name: str, character, repeats: int, budget_s: float) -> Answer:
    """Time ``chacra.design(character)`` to its answer, the design or its refusal, and the search alone."""
    def answer():
        try:
            chacra.design(character)
        except DesignError as error:
            return str(error)
        return None

    start = time.process_time()
    refused = answer()  # warm-up
    first = (time.process_time() - start) * 1e3
    count = max(1, min(repeats, int(budget_s * 1e3 // max(first, 1e-3))))
    walls, cpus, searches = [], [], []
    for _ in range(count):
        cpu = time.process_time()
        walls.append(_milliseconds(answer)[0])
        cpus.append((time.process_time() - cpu) * 1e3)
        cpu = time.process_time()
        synthesize(character)
        searches.append((time.process_time() - cpu) * 1e3)
    return Answer(name, len(character.components), refused, statistics.median(walls), statistics.median(cpus),
                  statistics.median(searches), count)


def _print_answers(answers: list[Answer]) -> None:
    header = (f"{'case':<16}{'parts':>6}{'answer':>10}{'wall':>9}{'cpu':>9}{'search':>9}{'rest':>9}{'runs':>6}  "
              f"target (cpu to the answer)")
    print(header)
    print("-" * len(header))
    for a in answers:
        target = TARGETS_MS.get(a.name)
        note = _verdict(a.cpu_ms, target) if target is not None else ""
        print(f"{a.name:<16}{a.parts:>6}{'refused' if a.refused else 'designed':>10}{a.wall_ms:>9.1f}{a.cpu_ms:>9.1f}"
              f"{a.search_ms:>9.1f}{a.cpu_ms - a.search_ms:>9.1f}{a.repeats:>6}  {note}")
    for a in answers:
        if a.refused:
            print(f"  {a.name}: {a.refused}")


def _verdict(value: float, target: float) -> str:
    return f"{'PASS' if value <= target else 'FAIL'} (target <= {target:g})"


def _print_table(timings: list[Timing]) -> None:
    header = (f"{'case':<16}{'parts':>6}{'design':>9}{'verify':>9}{'anew':>8}{'d+v':>9}{'cpu':>8}{'d+v/part':>10}{'no fab':>9}"
              f"{'search':>9}{'first':>9}{'runs':>6}{'arm mm':>8}{'levers':>7}{'fab':>5}  {'ok':<4}"
              f"target (design + verify + layout; then with verify anew)")
    print(header)
    print("-" * len(header))
    for t in timings:
        target = TARGETS_MS.get(t.name)
        # chacra.synthesis.design verifies what it builds: "no fab" is design + verify; the
        # fabrication layout (layers, physical parts) is a later stage, timed in "design"
        # issue 10: the targets include the fabrication layout (d+v = chacra.design + chacra.verify)
        note = (f"{_verdict(t.total_ms, target)}; anew {t.total_anew_ms:.1f} "
                f"{'PASS' if t.total_anew_ms <= target else 'FAIL'}") if target is not None else ""
        print(f"{t.name:<16}{t.parts:>6}{t.design_ms:>9.1f}{t.verify_ms:>9.1f}{t.verify_anew_ms:>8.1f}"
              f"{t.total_ms:>9.1f}{t.cpu_ms:>8.1f}"
              f"{t.total_ms / t.parts:>10.2f}{t.unfabricated_ms:>9.1f}{t.synthesize_ms:>9.1f}{t.first_ms:>9.1f}"
              f"{t.repeats:>6}{t.shortest_arm_mm:>8.2f}{t.levers:>7}{t.fabrication_problems:>5}  "
              f"{'yes' if t.ok else 'NO':<4}{note}")


def _print_growth(chains: dict[int, Timing]) -> None:
    if 30 not in chains or 100 not in chains:
        return
    small, large = chains[30], chains[100]
    limit = 100 / 30
    print()
    print("growth (chains of 30 and 100 parts):")
    for label, value in (("design + verify", lambda t: t.total_ms), ("cpu, d + v", lambda t: t.cpu_ms),
                         ("design", lambda t: t.design_ms),
                         ("verify", lambda t: t.verify_ms), ("no fabrication", lambda t: t.unfabricated_ms),
                         ("search alone", lambda t: t.synthesize_ms)):
        ratio = value(large) / value(small)
        print(f"  {label:<16} per part {value(small) / 30:8.2f} -> {value(large) / 100:8.2f} ms;  "
              f"t(100)/t(30) = {ratio:6.2f} vs 100/30 = {limit:.2f}  "
              f"{'PASS' if ratio <= limit else 'FAIL'} (no faster than linear)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed runs per case (default 5)")
    parser.add_argument("--budget", type=float, default=20.0,
                        help="seconds of timed runs per case at most; slow cases get fewer repeats (default 20)")
    parser.add_argument("--chains", type=int, nargs="*", default=list(CHAIN_SIZES),
                        help="chain sizes (default 6 30 100)")
    parser.add_argument("--examples", nargs="*", default=None, help="example names (default: all)")
    arguments = parser.parse_args(argv)

    names = example_names() if arguments.examples is None else arguments.examples
    timings = [time_case(name, example(name), arguments.repeats, arguments.budget) for name in names]
    chains, answers = {}, []
    for n in arguments.chains:
        character = chain_character(n, **CHAIN_LINK)
        # the answer a user gets (a floppy chain's refusal), then the design made anyway, verified and laid out
        answers.append(time_answer(f"chain-{n}", character, arguments.repeats, arguments.budget))
        chains[n] = time_case(f"chain-{n}", character, arguments.repeats, arguments.budget)
    load = os.getloadavg()
    print("chacra design + verify (median of the timed runs, after one warm-up run)")
    print(f"{os.cpu_count()} cores, load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} after the runs")
    print("milliseconds; design = chacra.design (search, assembly, its own verification, fabrication layout); "
          "verify = chacra.verify of the result;")
    print("no fab = chacra.synthesis.design (the same without the fabrication layout); search = synthesize alone;")
    print("cpu = CPU time of design + verify in this process (less sensitive to the load than the wall-clock figures);")
    print("anew = chacra.verify of the result with no report remembered (chacra.verify remembers its last reports, so "
          "the design's own check answers the verify after it; anew is what chacra verify of the file does alone)")
    print("every run passes allow_unbuildable=True: a chain too floppy to drive is designed anyway (its answer "
          "without it, the refusal, is timed below)")
    print()
    _print_table(timings + list(chains.values()))
    _print_growth(chains)
    if answers:
        print()
        print("chains: time to the answer a user gets, chacra.design(character) without allow_unbuildable "
              "(the refusal of a chain too floppy to drive, or the design);")
        print("wall and cpu = medians of the call until it returns or raises; search = CPU of the search alone "
              "(synthesize); rest = cpu - search (assembly, verification, robustness, layout)")
        print()
        _print_answers(answers)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
