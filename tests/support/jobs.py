"""Waiting for the server's jobs in tests."""

from __future__ import annotations

import time

__all__ = ["finish"]


def finish(client, job: dict, timeout: float = 60) -> dict:
    """The job (as ``GET /api/jobs/ID`` gives it) once it is no longer running; fails after ``timeout`` seconds."""
    deadline = time.monotonic() + timeout
    while job["state"] == "running":
        assert time.monotonic() < deadline, job
        time.sleep(0.05)
        job = client.get(f"/api/jobs/{job['id']}").json()
    return job
