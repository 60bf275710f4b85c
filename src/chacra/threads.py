"""Native thread pools: chacra's linear algebra runs on one BLAS thread.

chacra's matrices are small (a few hundred columns at most), and a
multi-threaded BLAS spins its threads on every call: on a shared two-core
machine a 111 x 111 SVD took 460 ms with OpenBLAS's default threads and
1 ms with one. The public entry points run under :func:`single_threaded`,
which limits BLAS while chacra runs only, so a program that imports chacra
keeps its own settings.

The limit belongs to the whole process, while calls may run at once in
several threads (the designer's server runs each request in a thread pool).
So the limit is counted, not nested: the first call to enter sets it, the
last to leave restores what was there before, and calls in between leave it
alone. (Restoring on every exit would lift the limit under a call still
running, and a call entering under another's limit would later "restore"
the limit itself.) Other threads of the program run under the limit while
any chacra call is running.

threadpoolctl (3.8 and later) lets only one thread, the first to set a
limit, change a process-wide OpenBLAS pool, and silently ignores the others;
the first and the last chacra call may run in different threads, so each
change here takes that control for itself and hands it back at once (the
lock above keeps chacra's changes in order).
"""

from __future__ import annotations

import functools
import sys
import threading
from collections.abc import Callable
from typing import TypeVar

from threadpoolctl import ThreadpoolController

try:  # threadpoolctl >= 3.8: only the "controlling thread" may change OpenBLAS's shared pool
    from threadpoolctl import OpenBLASController as _OpenBLAS

    _clear_control = getattr(_OpenBLAS, "clear_controlling_thread", None)
except ImportError:  # older threadpoolctl: any thread may set the limit
    _clear_control = None

__all__ = ["single_threaded", "active_calls"]

_Function = TypeVar("_Function", bound=Callable)

_lock = threading.Lock()
_controller: ThreadpoolController | None = None
_modules_seen = 0  # len(sys.modules) when the controller looked for the BLAS libraries
_active = 0  # calls running under the limit, in every thread
_limiter = None  # threadpoolctl's limiter while _active > 0: it restores the original limits


def _blas() -> ThreadpoolController:
    """The controller of the loaded BLAS libraries, looked for again when modules were imported since.

    Inspecting the loaded libraries takes a few ms, so it is done once, and
    again only when imports may have brought a library of their own (scipy's
    wheels bundle their own OpenBLAS).
    """
    global _controller, _modules_seen
    if _controller is None or len(sys.modules) != _modules_seen:
        _controller = ThreadpoolController()
        _modules_seen = len(sys.modules)
    return _controller


def _in_control(change: Callable):
    """Run ``change`` (a limit set or restored) from this thread, whichever thread set a limit before."""
    if _clear_control is not None:
        _clear_control(force=True)
    try:
        return change()
    finally:
        if _clear_control is not None:
            _clear_control(force=True)


def _enter() -> None:
    global _active, _limiter
    with _lock:
        if _active == 0:
            controller = _blas()
            _limiter = _in_control(lambda: controller.limit(limits=1, user_api="blas"))
        _active += 1


def _leave() -> None:
    global _active, _limiter
    with _lock:
        _active -= 1
        if _active == 0:
            limiter, _limiter = _limiter, None
            _in_control(limiter.restore_original_limits)


def active_calls() -> int:
    """How many calls decorated with :func:`single_threaded` are running now, in every thread."""
    return _active


def single_threaded(function: _Function) -> _Function:
    """Decorate ``function`` to run with BLAS limited to one thread (see the module's notes on threads)."""

    @functools.wraps(function)
    def limited(*arguments, **options):
        _enter()
        try:
            return function(*arguments, **options)
        finally:
            _leave()

    return limited  # type: ignore[return-value]
