"""Reusable numpy buffers for the closed-form solver's large arrays.

One revolution of a 300-component chain fills some 40 MB of (bodies x steps)
arrays. Freshly allocated memory of that size comes from the operating
system page by page (glibc returns freed blocks this large to it), and
touching it the first time costs about as much as the arithmetic written
into it. The pool below keeps arrays that their owners gave back, so a
program that simulates again and again reuses warm memory.

Ownership is explicit: :func:`take` hands an array to the caller, who owns
it; :func:`release` gives it back, and the caller promises that nothing (no
view, no result) uses it any more. An array that is never released is simply
an array: results handed to the user are never released, so they are never
overwritten. (Asking the interpreter whether anything still refers to an
array, its reference count, depends on how the interpreter counts.)
"""

from __future__ import annotations

import math
import threading

import numpy as np

__all__ = ["take", "release", "clear", "free_bytes", "POOL_BYTES"]

#: Most memory (bytes) that the pool keeps for reuse; the arrays given back longest ago are dropped beyond it.
POOL_BYTES = 64 * 1024 * 1024
#: Arrays smaller than this (bytes) are left to numpy's own allocator, which recycles them well.
_SMALLEST = 128 * 1024

_lock = threading.Lock()
_free: list[np.ndarray] = []  # arrays given back and not handed out since, most recently given back last
_free_bytes = 0


def take(shape: tuple[int, ...], dtype=float) -> np.ndarray:
    """An uninitialised array of ``shape`` and ``dtype``, owned by the caller; reused from the pool when it can.

    Parameters
    ----------
    shape : tuple of int
    dtype : numpy dtype

    Returns
    -------
    ndarray
        Contents undefined, as from :func:`numpy.empty`. Give it back with
        :func:`release` once nothing uses it, or keep it.
    """
    global _free_bytes
    size = math.prod(shape) * (16 if dtype is complex else 8 if dtype is float else np.dtype(dtype).itemsize)
    if size < _SMALLEST or size > POOL_BYTES:  # the common small case first, as cheaply as it can be told
        return np.empty(shape, dtype)
    dtype = np.dtype(dtype)
    shape = tuple(int(n) for n in shape)
    with _lock:
        for index in range(len(_free) - 1, -1, -1):  # the warmest first
            if _free[index].shape == shape and _free[index].dtype == dtype:
                array = _free.pop(index)
                _free_bytes -= array.nbytes
                return array
    return np.empty(shape, dtype)


def release(*arrays: np.ndarray | None) -> None:
    """Give arrays from :func:`take` back to the pool: nothing may use them, or any view of them, afterwards.

    ``None`` and arrays too small or too large for the pool are ignored.

    Raises
    ------
    ValueError
        For a view (its memory belongs to another array), or an array given
        back twice.
    """
    global _free_bytes
    for array in arrays:
        if array is None or array.nbytes < _SMALLEST or array.nbytes > POOL_BYTES:
            continue
        if array.base is not None or not array.flags.c_contiguous:
            raise ValueError("only an array from workspace.take can be released, not a view")
        with _lock:
            if any(free is array for free in _free):
                raise ValueError("this array was released already")
            _free.append(array)
            _free_bytes += array.nbytes
            while _free_bytes > POOL_BYTES:  # forget the coldest
                _free_bytes -= _free.pop(0).nbytes


def free_bytes() -> int:
    """Memory (bytes) of the arrays in the pool, ready to be handed out."""
    return _free_bytes


def clear() -> None:
    """Forget every pooled array (numpy frees the memory)."""
    global _free_bytes
    with _lock:
        _free.clear()
        _free_bytes = 0
