"""Benchmark: the designer in headless Chromium: drag-to-feedback latency, and build-to-animation time.

Run ``python benchmarks/drag.py`` (``--help`` for options). It starts the real
server (``chacra serve``, in its own process, on a free port), opens the designer in Debian's
Chromium through Playwright, and, as a person would:

1. opens the Dragon neck, goes to pose B and turns parts by their round
   handles: every mouse move (about 60 a second, like a real mouse) goes out
   over the WebSocket and comes back as the live feasibility of every
   connection. The latency of a move is measured in the page, from the mouse
   event's time stamp to the first frame after the feedback for it (or for a
   later move) was drawn: what the person sees.
2. clicks Build on the Dragon neck several times: the time from the click
   to the first frame of the animation (design + simulate + transfer + draw).

Targets (issue 6, point 3): drag-to-feedback median at most 30 ms and 95th
percentile at most 60 ms; Dragon neck build-to-animation at most 1 s.

This is a script, not a test: timings depend on the machine and its load
(the load average is printed with the figures). Nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
        "--disable-component-update", "--disable-sync", "--no-first-run"]


def _percentile(values, fraction):
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    index = min(len(ordered) - 1, max(0, round(fraction * (len(ordered) - 1))))
    return ordered[index]


def _start_server(folder: Path):
    """``chacra serve dragon-neck.chacra.json --no-browser`` in its own process, as a person runs it."""
    import re
    import subprocess

    from chacra.examples import example

    character = folder / "dragon-neck.chacra.json"
    example("dragon-neck").save(character)
    process = subprocess.Popen([sys.executable, "-m", "chacra", "serve", str(character), "--no-browser", "--port", "0"],
                               stdout=subprocess.PIPE, text=True)
    line = process.stdout.readline()
    found = re.search(r"http://127\.0\.0\.1:\d+/", line)
    if not found:
        process.kill()
        raise RuntimeError(f"the designer did not start: {line}")
    return process, found.group(0)


def _drag_handle(page, part: str, moves: int, interval_s: float, radius_px: float) -> None:
    """Select ``part`` in pose B and swing its rotate handle back and forth along an arc."""
    import math

    page.click(f"#layer-parts [data-part={part}]")
    handle = page.locator("[data-handle=rotate]").bounding_box()
    hx, hy = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
    mouse = page.mouse
    mouse.move(hx, hy)
    mouse.down()
    for i in range(1, moves + 1):
        angle = 0.5 * math.sin(2 * math.pi * i / 90)  # sweep about the grab point
        mouse.move(hx + radius_px * (math.cos(angle) - 1) * 0.3 - radius_px * math.sin(angle) * 0.3,
                   hy - radius_px * math.sin(angle))
        time.sleep(interval_s)
    mouse.up()
    page.wait_for_function("window.chacra.store.pending === 0")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--moves", type=int, default=200, help="mouse moves per drag (default 200)")
    parser.add_argument("--drags", type=int, default=3, help="drags, each of another part (default 3)")
    parser.add_argument("--interval-ms", type=float, default=16.0, help="time between mouse moves (default 16 ms)")
    parser.add_argument("--builds", type=int, default=5, help="builds of the Dragon neck timed (default 5)")
    arguments = parser.parse_args(argv)

    if not os.path.exists(CHROMIUM):
        print(f"error: {CHROMIUM} is missing: bash scripts/install-chromium.sh installs it", file=sys.stderr)
        return 2
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as folder:
        server, url = _start_server(Path(folder))
        try:
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
                page = browser.new_page(viewport={"width": 1280, "height": 800}, bypass_csp=True)
                page.goto(url)
                page.wait_for_selector("body[data-ready=true]")
                page.click("#help-start")
                page.wait_for_function("window.chacra.store.doc.name === 'Dragon neck'")

                # 1. drag-to-feedback latency in pose B
                page.click(".stage[data-stage=pose]")
                page.wait_for_selector("#badges .badge")
                for part in ["neck1", "neck2", "neck3", "neck4", "head"][: arguments.drags]:
                    _drag_handle(page, part, arguments.moves, arguments.interval_ms / 1000, 120)
                    page.keyboard.press("Control+z")  # back to the example's pose b
                    page.wait_for_function("window.chacra.store.pending === 0")
                page.wait_for_timeout(300)
                feedback = page.evaluate("window.chacra.metrics.feedback")
                server_ms = page.evaluate("window.chacra.metrics.serverMs")
                round_trip = page.evaluate("window.chacra.metrics.roundTrip")
                to_send = page.evaluate("window.chacra.metrics.toSend")
                render = page.evaluate("window.chacra.metrics.render")

                # 2. build-to-animation
                builds, wall = [], []
                for _ in range(arguments.builds):
                    page.evaluate("window.chacra.metrics.build = []")
                    started = time.perf_counter()
                    page.click("#build")
                    page.wait_for_function("window.chacra.metrics.build.length > 0")
                    wall.append((time.perf_counter() - started) * 1000)
                    builds.append(page.evaluate("window.chacra.metrics.build[0]"))
                browser.close()
        finally:
            server.send_signal(2)
            try:
                server.wait(timeout=10)
            except Exception:
                server.kill()

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"designer benchmark (headless Chromium {CHROMIUM}; load average {load:.2f})")
    print(f"drag-to-feedback over {len(feedback)} mouse moves ({arguments.drags} drags of the Dragon neck in pose B, "
          f"one move every {arguments.interval_ms:g} ms):")
    print(f"  median {statistics.median(feedback):6.1f} ms   (target <= 30 ms)")
    print(f"  p95    {_percentile(feedback, 0.95):6.1f} ms   (target <= 60 ms)")
    print(f"  max    {max(feedback):6.1f} ms")
    if server_ms:
        print(f"  of which the server's check (parse + feasibility of 5 connections): median "
              f"{statistics.median(server_ms):.1f} ms, p95 {_percentile(server_ms, 0.95):.1f} ms")
    if round_trip:
        print(f"  mouse event to message sent: median {statistics.median(to_send):.1f} ms; WebSocket round trip: median "
              f"{statistics.median(round_trip):.1f} ms, p95 {_percentile(round_trip, 0.95):.1f} ms")
    if render:
        print(f"  drawing the moved parts in the page (script only): median {statistics.median(render):.1f} ms, "
              f"p95 {_percentile(render, 0.95):.1f} ms")
    print(f"Dragon neck build-to-animation over {len(builds)} builds (click to the first animation frame):")
    print(f"  median {statistics.median(builds):6.0f} ms, max {max(builds):6.0f} ms   (target <= 1000 ms)")
    print(f"  seen from outside the page (click to first frame, with Playwright's own round trips): median "
          f"{statistics.median(wall):.0f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
