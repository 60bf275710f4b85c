"""Benchmark: the designer's GIF export of the Dragon neck, against the command line's GIF in the same process.

Run ``python benchmarks/gif.py`` (``--repeat N``). It designs the Dragon neck
once, then times

- the baseline: ``chacra.render.gif_bytes`` as ``chacra simulate`` writes it
  (120 frames of 640 x 480), and
- the page's export: :func:`chacra.app.designer.exports.gif_frames_bytes`
  (36 frames of 600 x 400, the parts redrawn over a background drawn once, so that the job shows its
  progress and can be cancelled), which is what ``Export → Animation (GIF)``
  runs;

and prints the median seconds of each, their ratio and the size of each GIF.

Target (issue 13, point 7): the page's GIF of the Dragon neck in at most 3 s.
This is a script, not a test: timings depend on the machine and its load (the
load average is printed with the figures). Nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time


def _timed(make, repeat: int) -> tuple[float, int]:
    seconds, size = [], 0
    for _ in range(repeat):
        started = time.perf_counter()
        size = len(make())
        seconds.append(time.perf_counter() - started)
    return statistics.median(seconds), size


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs of each (default 3); the median is printed")
    arguments = parser.parse_args(argv)

    from chacra.app.design import design
    from chacra.app.designer.exports import GIF_FRAMES, GIF_SIZE, gif_frames_bytes
    from chacra.examples import example
    from chacra.kinematics import simulate
    from chacra.render import gif_bytes

    mechanism = design(example("dragon-neck"))
    baseline, baseline_size = _timed(lambda: gif_bytes(mechanism, simulate(mechanism, steps=360)), arguments.repeat)
    page, page_size = _timed(lambda: gif_frames_bytes(mechanism), arguments.repeat)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"Dragon neck GIF, median of {arguments.repeat} (load average {load:.2f})")
    print(f"  baseline  chacra simulate GIF (120 frames, 640x480): {baseline:6.2f} s  {baseline_size / 1e6:5.2f} MB")
    print(f"  page      Export -> GIF ({GIF_FRAMES} frames, {GIF_SIZE[0]}x{GIF_SIZE[1]}):    {page:6.2f} s  "
          f"{page_size / 1e6:5.2f} MB")
    print(f"  ratio     {baseline / page:.1f}x faster; target: page <= 3 s: {'met' if page <= 3.0 else 'NOT met'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
