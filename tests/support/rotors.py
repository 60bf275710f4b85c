"""Random rotors driven by arms turning on a rocker, as the search's ``evaluate_arms`` builds them."""

from __future__ import annotations

import numpy as np

__all__ = ["random_rotors"]


def random_rotors(seed: int, count: int, samples: int = 121, short_couplers: float = 0.0):
    """``count`` rotors: (pivot (n,), x_a (n,), x_b (n,), arm_end (n, samples), coupler (n,), half), all complex
    but the couplers; with ``short_couplers``, that fraction of the couplers is cut to 0.3 of its length (some
    rotors never close)."""
    rng = np.random.default_rng(seed)
    pivot = rng.normal(size=count) * 20 + 1j * rng.normal(size=count) * 20
    x_a = pivot + rng.uniform(3, 30, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    x_b = pivot + (x_a - pivot) * np.exp(1j * rng.uniform(-1, 1, count))
    o = rng.normal(size=count) * 10 + 1j * rng.normal(size=count) * 10
    arm = rng.uniform(3, 20, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    half = samples // 2
    swing = np.exp(1j * rng.uniform(0.2, 1.2) * np.concatenate([np.linspace(0, 1, half + 1),
                                                                 np.linspace(1, 0, samples - half)[1:]]))
    arm_end = o[:, None] + arm[:, None] * swing[None, :]
    coupler = np.abs(arm_end[:, 0] - x_a)
    if short_couplers:
        coupler = coupler * np.where(rng.uniform(size=count) < short_couplers, 0.3, 1.0)
    return pivot, x_a, x_b, arm_end, coupler, half
