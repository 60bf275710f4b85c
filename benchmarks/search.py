"""Benchmark: the synthesis search alone (:func:`chacra.synthesis.synthesize`), in CPU time.

Run ``python benchmarks/search.py`` (``--help`` for options). Times the search on the Dragon neck,
the Ballerina and a chain of 30 links (80 x 30 mm, turning 20 degrees, as ``design.py``): CPU time
(``time.process_time``, less sensitive to the load of a shared machine than the wall clock), median
of a few repeats after a warm-up run. For a before/after ratio, run it with ``PYTHONPATH`` pointing at
each tree in turn, alternating, under the same load; ``--baseline FILE`` prints the ratios against the
figures a previous run saved with ``--save FILE``.

Targets (the search's share of the design targets of ``design.py``, issues 10 and 11): Dragon neck
<= 55 ms, Ballerina <= 70 ms, a chain at most 13 ms per link (half the 26 ms of 2026-12-17; a chain of
100 parts, ``--chains 100``, then designs, verifies and is laid out within 2 s).

This is a script, not a test: timings depend on the machine and its load (printed with the figures).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time

from chacra.examples import chain_character, example
from chacra.synthesis import synthesize

__all__ = ["cases", "time_search", "main"]

TARGETS_MS = {"dragon-neck": 55.0, "ballerina": 70.0}
PER_LINK_TARGET_MS = 13.0  # chains
CHAIN_LINK = {"link_length": 80.0, "link_width": 30.0, "turn_deg": 20.0}


def cases(chains=(30,)):
    """The characters timed: (name, character); ``chains`` are the numbers of parts of the chains."""
    return [("dragon-neck", example("dragon-neck")), ("ballerina", example("ballerina"))] + [
        (f"chain-{parts}", chain_character(parts, **CHAIN_LINK)) for parts in chains]


def time_search(character, repeats: int) -> list[float]:
    """CPU times (ms) of ``repeats`` runs of :func:`synthesize` after one warm-up run."""
    synthesize(character)
    times = []
    for _ in range(repeats):
        start = time.process_time()
        synthesize(character)
        times.append(1e3 * (time.process_time() - start))
    return times


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=7, help="timed runs per case (default 7)")
    parser.add_argument("--save", help="write the medians to this JSON file")
    parser.add_argument("--baseline", help="print ratios against the medians saved in this JSON file")
    parser.add_argument("--chains", type=int, nargs="+", default=[30],
                        help="numbers of parts of the chains timed (default 30; issue 11 names 100)")
    args = parser.parse_args(argv)
    baseline = json.load(open(args.baseline)) if args.baseline else {}
    print(f"load average {os.getloadavg()[0]:.1f}; CPU ms, median of {args.repeats}")
    medians = {}
    for name, character in cases(args.chains):
        times = time_search(character, args.repeats)
        medians[name] = statistics.median(times)
        links = len(character.components) - 1
        line = (f"{name:12s} median {medians[name]:7.1f} ms  min {min(times):7.1f} ms  "
                f"per link {medians[name] / links:6.2f} ms")
        if name in TARGETS_MS:
            line += f"  target {TARGETS_MS[name]:.0f} ms {'pass' if medians[name] <= TARGETS_MS[name] else 'FAIL'}"
        elif name.startswith("chain-"):
            per_link = medians[name] / links
            line += f"  target {PER_LINK_TARGET_MS:.0f} ms per link {'pass' if per_link <= PER_LINK_TARGET_MS else 'FAIL'}"
        if name in baseline:
            line += f"  baseline {baseline[name]:7.1f} ms  ratio {baseline[name] / medians[name]:.2f}x"
        print(line, flush=True)
    if args.save:
        with open(args.save, "w") as handle:
            json.dump(medians, handle)


if __name__ == "__main__":
    main()
