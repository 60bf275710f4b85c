"""chacra.threads.single_threaded: BLAS runs on one thread while any chacra call runs, in any thread."""

import random
import threading
import time

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from chacra import threads


class FakeBlas:
    """A process-wide thread limit, as threadpoolctl sets it, recording what is done to it."""

    def __init__(self, threads_now: int) -> None:
        self.threads = threads_now
        self.events: list[str] = []

    def limit(self, limits, user_api):
        assert user_api == "blas"
        blas, original = self, self.threads

        class Limiter:
            def restore_original_limits(self):
                blas.threads = original
                blas.events.append(f"restore {original}")

        self.threads = limits
        self.events.append(f"limit {limits}")
        return Limiter()


@pytest.fixture
def fake_blas(monkeypatch):
    blas = FakeBlas(4)
    monkeypatch.setattr(threads, "_blas", lambda: blas)
    return blas


def blas_threads() -> set[int]:
    return {library["num_threads"] for library in threadpool_info() if library["user_api"] == "blas"}


def test_the_limit_holds_until_the_last_overlapping_call_leaves(fake_blas):
    """A enters, B enters, A leaves while B still runs: B keeps one thread, and the limit is restored after B."""
    a_entered, b_entered, a_left, b_may_leave = (threading.Event() for _ in range(4))
    seen = {}

    @threads.single_threaded
    def call_a():
        a_entered.set()
        b_entered.wait(5)

    @threads.single_threaded
    def call_b():
        b_entered.set()
        a_left.wait(5)
        seen["b after a left"] = fake_blas.threads
        b_may_leave.wait(5)

    first = threading.Thread(target=call_a)
    first.start()
    a_entered.wait(5)
    second = threading.Thread(target=call_b)
    second.start()
    first.join(5)
    a_left.set()
    while "b after a left" not in seen:
        time.sleep(0.001)
    assert threads.active_calls() == 1
    b_may_leave.set()
    second.join(5)
    assert seen["b after a left"] == 1
    assert fake_blas.threads == 4
    assert fake_blas.events == ["limit 1", "restore 4"]  # set once by the first, restored once by the last
    assert threads.active_calls() == 0


def test_nested_calls_set_the_limit_once(fake_blas):
    @threads.single_threaded
    def inner():
        return fake_blas.threads

    @threads.single_threaded
    def outer():
        return inner(), fake_blas.threads

    assert outer() == (1, 1)
    assert fake_blas.events == ["limit 1", "restore 4"]


def test_an_error_still_restores_the_limit(fake_blas):
    @threads.single_threaded
    def failing():
        raise KeyError("x")

    with pytest.raises(KeyError):
        failing()
    assert fake_blas.threads == 4 and threads.active_calls() == 0


def test_many_threads_always_run_under_the_limit(fake_blas):
    inside: list[int] = []

    @threads.single_threaded
    def call(pause):
        time.sleep(pause)
        inside.append(fake_blas.threads)

    def worker(seed):
        rng = random.Random(seed)
        for _ in range(40):
            call(rng.random() * 0.002)
            time.sleep(rng.random() * 0.001)

    workers = [threading.Thread(target=worker, args=(seed,)) for seed in range(8)]
    for thread in workers:
        thread.start()
    for thread in workers:
        thread.join(30)
    assert len(inside) == 8 * 40 and set(inside) == {1}
    assert fake_blas.threads == 4 and threads.active_calls() == 0
    assert len(fake_blas.events) % 2 == 0 and fake_blas.events[-1] == "restore 4"


def test_the_real_blas_is_limited_inside_and_restored_after():
    np.linalg.svd(np.eye(3))  # numpy's BLAS is loaded
    untouched = blas_threads()
    with threadpool_limits(limits=2, user_api="blas"):
        before = blas_threads()
        results = []
        barrier = threading.Barrier(4)

        @threads.single_threaded
        def call(index):
            barrier.wait(10)  # all four inside at once
            time.sleep(0.005 * index)  # and leaving one after the other
            results.append(blas_threads())

        workers = [threading.Thread(target=call, args=(index,)) for index in range(4)]
        for thread in workers:
            thread.start()
        for thread in workers:
            thread.join(10)
        assert results == [{1}] * 4
        assert blas_threads() == before
    assert blas_threads() == untouched  # the program's own limit still works: chacra handed the control back
