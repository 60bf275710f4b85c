"""Reusable numpy buffers for the closed-form solver's large arrays.

One revolution of a 300-component chain fills some 40 MB of (bodies x steps)
arrays. Freshly allocated memory of that size comes from the operating
system page by page (glibc returns freed blocks this large to it), and
touching it the first time costs about as much as the arithmetic written
into it. The pool below hands out arrays that earlier calls have let go of,
so a program that simulates again and again reuses warm memory.

A pooled array is free again exactly when nothing else refers to it, which
CPython's reference count tells: views hold their base, so an array stays
taken while any trace, motion or view made from it is alive.
"""

from __future__ import annotations

import math
import sys
import threading

import numpy as np

__all__ = ["take", "clear", "POOL_BYTES"]

#: Most memory (bytes) that the pool keeps for reuse; the arrays let go of longest ago are dropped beyond it.
POOL_BYTES = 64 * 1024 * 1024
#: Arrays smaller than this (bytes) are left to numpy's own allocator, which recycles them well.
_SMALLEST = 128 * 1024

_lock = threading.Lock()
_pool: list[np.ndarray] = []  # most recently handed out last
_pooled_bytes = 0


def take(shape: tuple[int, ...], dtype=float) -> np.ndarray:
    """An uninitialised array of ``shape`` and ``dtype``, reused from the pool when one is free.

    Parameters
    ----------
    shape : tuple of int
    dtype : numpy dtype

    Returns
    -------
    ndarray
        Contents undefined, as from :func:`numpy.empty`.
    """
    global _pooled_bytes
    size = math.prod(shape) * (16 if dtype is complex else 8 if dtype is float else np.dtype(dtype).itemsize)
    if size < _SMALLEST or size > POOL_BYTES:  # the common small case first, as cheaply as it can be told
        return np.empty(shape, dtype)
    dtype = np.dtype(dtype)
    shape = tuple(int(n) for n in shape)
    with _lock:
        for index in range(len(_pool)):
            if _pool[index].shape == shape and _pool[index].dtype == dtype and _is_free(index):
                array = _pool.pop(index)
                _pool.append(array)
                return array
        # make room by dropping the free arrays used longest ago
        index = 0
        while _pooled_bytes + size > POOL_BYTES and index < len(_pool):
            if _is_free(index):
                _pooled_bytes -= _pool.pop(index).nbytes
            else:
                index += 1
        array = np.empty(shape, dtype)
        if _pooled_bytes + size <= POOL_BYTES:
            _pool.append(array)
            _pooled_bytes += size
        return array


def _is_free(index: int) -> bool:
    """Whether nothing but the pool refers to ``_pool[index]`` (its list slot and getrefcount's argument)."""
    return sys.getrefcount(_pool[index]) == 2


def clear() -> None:
    """Forget every pooled array (the memory is freed once nothing else refers to it)."""
    global _pooled_bytes
    with _lock:
        _pool.clear()
        _pooled_bytes = 0
