"""Making an export slow enough to cancel."""

from __future__ import annotations

import time

__all__ = ["slow_frames"]


def slow_frames(monkeypatch, seconds: float = 0.2) -> None:
    """Every animation frame of the designer's exports takes ``seconds`` longer."""
    from chacra.app.designer import exports

    real = exports.show_step

    def slow(*args, **kwargs):
        time.sleep(seconds)
        return real(*args, **kwargs)

    monkeypatch.setattr(exports, "show_step", slow)
