"""Native thread pools: chacra's linear algebra runs on one BLAS thread.

chacra's matrices are small (a few hundred columns at most), and a
multi-threaded BLAS spins its threads on every call: on a shared two-core
machine a 111 x 111 SVD took 460 ms with OpenBLAS's default threads and
1 ms with one. The public entry points run under :func:`single_threaded`,
which limits BLAS for the duration of the call only, so a program that
imports chacra keeps its own settings.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TypeVar

from threadpoolctl import ThreadpoolController

__all__ = ["single_threaded"]

_Function = TypeVar("_Function", bound=Callable)
_controller: ThreadpoolController | None = None


def single_threaded(function: _Function) -> _Function:
    """Decorate ``function`` to run with BLAS limited to one thread."""

    @functools.wraps(function)
    def limited(*arguments, **options):
        global _controller
        if _controller is None:  # inspecting the loaded libraries takes a few ms: once
            _controller = ThreadpoolController()
        with _controller.limit(limits=1, user_api="blas"):
            return function(*arguments, **options)

    return limited  # type: ignore[return-value]
