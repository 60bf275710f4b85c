"""Options compared in batches, best first, evaluated only as far as the ranking needs.

The search tries a part's rocker options in batches (:meth:`chacra.synthesis.design._Designer.rocker_options`):
options come in the order they are found, and a batch holds up to ``size`` options that count, ending early
with an option whose value reaches ``enough``. Each batch is yielded ranked by value, then by a tie-breaker
known before evaluation, then in the order found; the next batch is started only when the caller asks for more.

Evaluating an option is the costly step, and an upper bound of its value is cheap. :func:`ranked_batches`
evaluates an option only when the ranking needs its value: those whose bound reaches ``enough`` in the order
found (the first that does reach it ends the batch), then the others by their bounds. It yields an option
once no option left in its batch could rank before it, nor any of the options that would take the places of
those left if they did not count. An option evaluates to nothing when it does not count (the rocker whose
children find no candidates), and an option never evaluated counts: so when options left unevaluated would
not have counted, a batch holds fewer options than ranking it whole would (the plain ranking of
the tests). When every option counts, the two yield the same.
"""

from __future__ import annotations

import collections
import itertools
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from typing import Any

__all__ = ["ranked_batches"]


@dataclass(frozen=True)
class _Option:
    item: Any
    order: int  # in the order found
    bound: float  # no less than the value
    tie: float  # ranks options of equal value (higher first)


@dataclass(frozen=True)
class _Evaluated:
    option: _Option
    value: float
    result: Any

    def rank(self) -> tuple:
        return self.value, self.option.tie, -self.option.order

    def beats(self, other: _Option) -> bool:
        """Whether it ranks before anything ``other`` (not evaluated) can turn out to be."""
        return self.rank() > (other.bound, other.tie, -other.order)


def ranked_batches(found: Iterable, evaluate: Callable, bound: Callable, size: int,
                   enough: float) -> Iterator[tuple[Any, Any]]:
    """The options of ``found`` batch by batch, each batch best first, evaluating no more than the ranking needs.

    Parameters
    ----------
    found : iterable
        The options, in the order found (read lazily).
    evaluate : callable
        ``evaluate(option)`` gives ``(value, result)``, or None for an option that does not count.
    bound : callable
        ``bound(option)`` gives ``(upper bound of its value, tie-breaker)``.
    size : int
        Options that count in a batch at most (an option not evaluated counts).
    enough : float
        A value that ends its batch.

    Yields
    ------
    (option, result)
    """
    found, ahead = iter(found), collections.deque()
    taken = 0  # options taken into batches so far

    def peek(count: int) -> list:
        """The next ``count`` options not in a batch yet (fewer at the end)."""
        ahead.extend(itertools.islice(found, max(0, count - len(ahead))))
        return list(itertools.islice(ahead, count))

    def promise(option: _Option) -> tuple:  # the order of evaluation
        return -min(option.bound, enough), option.order

    while peek(1):
        room, closed = size, False  # options the batch may still take; whether an option ended it
        pending: list[_Option] = []  # not evaluated, by promise
        evaluated: list[_Evaluated] = []
        while pending or evaluated or (room and not closed and peek(1)):
            best = max(evaluated, key=_Evaluated.rank, default=None)
            hopeful = bool(pending) and pending[0].bound >= enough  # the next could end the batch
            if best is not None and best.value >= enough and not closed:
                # it ends the batch: the options found after it belong to the next one
                later = sorted((p for p in pending if p.order > best.option.order), key=lambda p: p.order)
                ahead.extendleft(reversed([p.item for p in later]))
                taken -= len(later)
                pending = [p for p in pending if p.order < best.option.order]
                closed = True
            elif room and not closed and not hopeful and peek(1):
                room, taken = room - 1, taken + 1
                item = ahead.popleft()
                pending.append(_Option(item, taken, *bound(item)))
                pending.sort(key=promise)
            elif best is not None and not hopeful and all(best.beats(p) for p in pending) and (
                    closed or all(best.beats(_Option(item, taken + k, *bound(item)))
                                  for k, item in enumerate(peek(len(pending)), start=1))):
                # nothing left in the batch can rank before it, nor can the options that would take the
                # places of those left if they did not count
                evaluated.remove(best)
                yield best.option.item, best.result
            elif pending:
                option = pending.pop(0)
                answer = evaluate(option.item)
                if answer is None:
                    room += 1  # it does not count: one more option may join the batch
                else:
                    evaluated.append(_Evaluated(option, *answer))
            else:  # (not reached: with nothing pending the best is yielded above)
                break
