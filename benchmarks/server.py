"""Benchmark: can one tab freeze the designer's server for everyone? (issue 14)

Run ``python benchmarks/server.py`` (``--help`` for options). It starts the real
server (``chacra serve``, in its own process, on a free port of 127.0.0.1) and measures:

1. **flood**: client A opens the live WebSocket and sends ``--drags`` (1,000)
   drag messages back to back, each the whole document of a chain of
   ``--parts`` parts (150 connections) with its last link moved a little; it
   then waits for the answer to its last message. Meanwhile client B sends a
   small document over its own WebSocket and waits for each answer, and
   client C asks ``GET /api/session`` in a loop. B's and C's latencies
   (median, p99) are printed next to the same measured with no flood first.
   Target: B's and C's p99 at most 50 ms while A floods.
2. **concurrency**: ``--clients`` (50) clients at once, each asking
   ``GET /api/session`` ``--requests`` times: throughput (requests per second)
   and latency p99.

Loopback only, every loop bounded. This is a script, not a test: timings depend on
the machine and its load (the load average is printed). Nothing is asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path


def _percentile(values, fraction):
    ordered = sorted(values)
    if not ordered:
        return float("nan")
    return ordered[min(len(ordered) - 1, max(0, round(fraction * (len(ordered) - 1))))]


def _figures(values_ms):
    if not values_ms:
        return "no samples"
    return (f"n={len(values_ms):5d}  median {statistics.median(values_ms):7.1f} ms  "
            f"p99 {_percentile(values_ms, 0.99):7.1f} ms  max {max(values_ms):7.1f} ms")


def _start_server(folder: Path):
    """``chacra serve FILE --no-browser --port 0`` in its own process; returns (process, base URL)."""
    from chacra.examples import example

    character = folder / "dragon-neck.chacra.json"
    example("dragon-neck").save(character)
    process = subprocess.Popen([sys.executable, "-m", "chacra", "serve", str(character), "--no-browser",
                                "--port", "0"], stdout=subprocess.PIPE, text=True)
    line = process.stdout.readline()
    found = re.search(r"http://127\.0\.0\.1:\d+/", line)
    if not found:
        process.kill()
        raise SystemExit(f"the server did not start: {line!r}")
    base = found.group(0).rstrip("/")
    import httpx

    for _ in range(200):  # the address is printed just before the server listens
        try:
            httpx.get(f"{base}/api/session", timeout=5).raise_for_status()
            break
        except httpx.HTTPError:
            time.sleep(0.05)
    with _connect(base) as socket:  # the live checks' worker processes start: wait for the first answer
        socket.send(json.dumps({"seq": 0, "document": _small_document()}))
        socket.recv(timeout=120)
    return process, base


def _chain_document(parts: int) -> dict:
    from chacra.examples import chain_character
    from chacra.formats import character_to_json

    return json.loads(character_to_json(chain_character(parts)))


def _small_document() -> dict:
    from chacra.examples import example
    from chacra.formats import character_to_json

    return json.loads(character_to_json(example("nodding-bird")))


def _connect(base: str):
    from websockets.sync.client import connect

    host = base.removeprefix("http://")
    return connect(f"ws://{host}/api/live", origin=base, max_size=None, open_timeout=10)


class _Prober(threading.Thread):
    """Client B (live WebSocket round trips) or C (``GET /api/session``) until told to stop, bounded."""

    def __init__(self, base: str, kind: str, limit: int = 5000) -> None:
        super().__init__(daemon=True)
        self.base, self.kind, self.limit = base, kind, limit
        self.stop = threading.Event()
        self.latencies: list[float] = []
        self.started: list[float] = []  # when each probe was sent (time.perf_counter)

    def run(self) -> None:
        if self.kind == "live":
            document = _small_document()
            with _connect(self.base) as socket:
                for seq in range(self.limit):
                    if self.stop.is_set():
                        return
                    started = time.perf_counter()
                    socket.send(json.dumps({"seq": seq, "document": document}))
                    while json.loads(socket.recv(timeout=60)).get("seq") != seq:
                        pass
                    self.latencies.append((time.perf_counter() - started) * 1000)
                    self.started.append(started)
                    time.sleep(0.01)
        else:
            import httpx

            with httpx.Client(base_url=self.base, timeout=60) as client:
                for _ in range(self.limit):
                    if self.stop.is_set():
                        return
                    started = time.perf_counter()
                    client.get("/api/session").raise_for_status()
                    self.latencies.append((time.perf_counter() - started) * 1000)
                    self.started.append(started)
                    time.sleep(0.01)


def _probe(base: str, seconds: float) -> tuple[list[float], list[float]]:
    """B's and C's latencies over ``seconds`` with nothing else going on."""
    probers = [_Prober(base, "live"), _Prober(base, "session")]
    for prober in probers:
        prober.start()
    time.sleep(seconds)
    for prober in probers:
        prober.stop.set()
        prober.join(timeout=60)
    return probers[0].latencies, probers[1].latencies


def _flooder(base: str, drags: int, parts: int, results) -> None:
    """Client A, in a process of its own (its JSON and framing work must not slow the probes' measurements)."""
    document = _chain_document(parts)
    last = document["components"][-1]["id"]
    messages = []
    for seq in range(drags):
        pose = document["poses"]["b"].setdefault(last, {"rotation_deg": 0.0, "translation": [0.0, 0.0]})
        pose["rotation_deg"] = 5.0 + 10.0 * (seq % 100) / 100
        messages.append(json.dumps({"seq": seq, "document": document}))
    results.put("ready")
    results.get()  # the probes run: go
    answers = 0
    with _connect(base) as socket:
        started = time.perf_counter()
        for message in messages:
            socket.send(message)
        while True:
            answers += 1
            if json.loads(socket.recv(timeout=600)).get("seq") == drags - 1:
                break
        results.put((time.perf_counter() - started, answers))


def _flood(base: str, drags: int, parts: int) -> tuple[list[float], list[float], float, int]:
    """A floods; returns B's and C's latencies meanwhile, A's time to its last answer and its answer count."""
    import multiprocessing

    context = multiprocessing.get_context("spawn")
    results = context.Queue()
    flooder = context.Process(target=_flooder, args=(base, drags, parts, results))
    flooder.start()
    assert results.get(timeout=300) == "ready"
    probers = [_Prober(base, "live"), _Prober(base, "session")]
    for prober in probers:
        prober.start()
    time.sleep(0.5)
    went = time.perf_counter()
    results.put("go")
    flood_seconds, answers = results.get(timeout=900)
    ended = time.perf_counter()
    flooder.join(timeout=60)
    for prober in probers:
        prober.stop.set()
        prober.join(timeout=60)
    # only the probes sent while A was sending or waiting for its last answer
    during = [[ms for ms, at in zip(p.latencies, p.started) if went <= at <= ended] for p in probers]
    return during[0], during[1], flood_seconds, answers


def _concurrent(base: str, clients: int, requests: int) -> tuple[float, list[float]]:
    """``clients`` at once, each ``requests`` times ``GET /api/session``: (requests per second, latencies).

    Each client is a kept-alive HTTP/1.1 connection written to by hand: a Python HTTP library would cost the
    client more time than the server spends on a request, and the figures would measure the client.
    """
    import asyncio

    host = base.removeprefix("http://")
    address, port = host.rsplit(":", 1)
    request = f"GET /api/session HTTP/1.1\r\nHost: {host}\r\nAccept: application/json\r\n\r\n".encode()

    async def one(latencies: list[float]) -> None:
        reader, writer = await asyncio.open_connection(address, int(port))
        try:
            for _ in range(requests):
                started = time.perf_counter()
                writer.write(request)
                head = await reader.readuntil(b"\r\n\r\n")
                if not head.startswith(b"HTTP/1.1 200"):
                    raise SystemExit(f"unexpected answer: {head[:60]!r}")
                length = int(re.search(rb"content-length: *([0-9]+)", head, re.IGNORECASE).group(1))
                await reader.readexactly(length)
                latencies.append((time.perf_counter() - started) * 1000)
        finally:
            writer.close()

    async def run() -> tuple[float, list[float]]:
        latencies: list[float] = []
        await one([])  # warm up
        started = time.perf_counter()
        await asyncio.gather(*(one(latencies) for _ in range(clients)))
        return len(latencies) / (time.perf_counter() - started), latencies

    return asyncio.run(run())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--drags", type=int, default=1000, help="drag messages client A sends (default 1000)")
    parser.add_argument("--parts", type=int, default=151, help="parts of A's chain document (default 151)")
    parser.add_argument("--clients", type=int, default=50, help="concurrent clients on /api/session (default 50)")
    parser.add_argument("--requests", type=int, default=20, help="requests per concurrent client (default 20)")
    parser.add_argument("--quiet-seconds", type=float, default=3.0, help="baseline probing time (default 3 s)")
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        process, base = _start_server(Path(folder))
        try:
            print(f"server {base}; load average {os.getloadavg()[0]:.2f}")
            size = len(json.dumps({"seq": 0, "document": _chain_document(arguments.parts)}))
            live, session = _probe(base, arguments.quiet_seconds)
            print(f"no flood:    B live    {_figures(live)}")
            print(f"             C session {_figures(session)}")
            live, session, seconds, answers = _flood(base, arguments.drags, arguments.parts)
            print(f"flood: A sent {arguments.drags} drags of {size / 1024:.0f} KB ({arguments.parts - 1} connections)"
                  f" back to back; its last answer after {seconds:.2f} s ({answers} answers: the rest coalesced)")
            print(f"during flood: B live    {_figures(live)}  target p99 <= 50 ms: "
                  f"{'pass' if _percentile(live, 0.99) <= 50 else 'FAIL'}")
            print(f"              C session {_figures(session)}  target p99 <= 50 ms: "
                  f"{'pass' if _percentile(session, 0.99) <= 50 else 'FAIL'}")
            rate, latencies = _concurrent(base, arguments.clients, arguments.requests)
            print(f"{arguments.clients} clients x {arguments.requests} GET /api/session: {rate:.0f} requests/s, "
                  f"{_figures(latencies)}")
            print(f"load average {os.getloadavg()[0]:.2f}")
        finally:
            process.terminate()
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()


if __name__ == "__main__":
    main()
