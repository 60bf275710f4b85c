"""Options ranked in batches: the lazy ranking yields what ranking each batch whole does, and evaluates less."""

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from chacra.synthesis.batches import ranked_batches

def ranked_batches_plainly(found, evaluate, bound, size: int, enough: float):
    """Ranking each batch whole: every option of a batch is evaluated, and a batch holds ``size`` options that
    count. :func:`ranked_batches` yields the same when every option counts."""
    batch = []
    for order, item in enumerate(found):
        answer = evaluate(item)
        if answer is None:
            continue
        batch.append(((answer[0], bound(item)[1], -order), item, answer[1]))
        if answer[0] >= enough or len(batch) >= size:
            batch.sort(key=lambda entry: entry[0], reverse=True)
            yield from ((item, result) for _, item, result in batch)
            batch = []
    batch.sort(key=lambda entry: entry[0], reverse=True)
    yield from ((item, result) for _, item, result in batch)


# an option: (bound, tie-breaker, value or None); values never exceed their bounds, and few distinct
# numbers make ties common (the search's bounds are often met exactly)
_NUMBERS = st.sampled_from([1.0, 2.0, 2.5, 3.0, 4.0, 5.0])


@st.composite
def _options(draw, none=True):
    count = draw(st.integers(0, 14))
    options = []
    for index in range(count):
        bound = draw(_NUMBERS)
        values = st.sampled_from([v for v in (1.0, 2.0, 2.5, 3.0, 4.0, 5.0) if v <= bound])
        value = draw(st.one_of(st.none(), values) if none else values)
        options.append((index, bound, draw(st.sampled_from([0.0, 1.0])), value))
    return options


def _run(ranking, options, size, enough, wanted=None):
    evaluated = []

    def evaluate(option):
        evaluated.append(option[0])
        return None if option[3] is None else (option[3], f"result {option[0]}")

    yielded = ranking(iter(options), evaluate, lambda option: (option[1], option[2]), size, enough)
    return list(itertools.islice(yielded, wanted)), evaluated


def _rank(option):
    return option[3], option[2], -option[0]


@settings(max_examples=400, deadline=None)
@given(options=_options(none=False), size=st.integers(1, 5), enough=st.sampled_from([2.5, 4.0, 9.0]),
       wanted=st.integers(1, 14))
def test_when_every_option_counts_the_lazy_ranking_yields_what_whole_batches_do(options, size, enough, wanted):
    """Option for option and in the same order, however many the caller takes."""
    lazy, lazy_evaluated = _run(ranked_batches, options, size, enough, wanted)
    assert lazy == _run(ranked_batches_plainly, options, size, enough, wanted)[0]
    assert len(set(lazy_evaluated)) == len(lazy_evaluated)  # no option evaluated twice
    assert _run(ranked_batches, options, size, enough)[0] == _run(ranked_batches_plainly, options, size, enough)[0]


@settings(max_examples=400, deadline=None)
@given(options=_options(), size=st.integers(1, 5), enough=st.sampled_from([2.5, 4.0, 9.0]))
def test_options_that_do_not_count(options, size, enough):
    """Every option that counts is yielded once; the first is the best of the first ``size`` options found (a
    batch holds at least those, unless one good enough ends it) and no better than ranking whole batches gives."""
    lazy, evaluated = _run(ranked_batches, options, size, enough)
    counting = [o for o in options if o[3] is not None]
    assert sorted(o for o, _ in lazy) == counting
    assert len(set(evaluated)) == len(evaluated)
    if counting:
        first = lazy[0][0]
        plain = _run(ranked_batches_plainly, options, size, enough)[0][0][0]
        assert _rank(first) <= _rank(plain)
        window = [o for o in options[:size] if o[3] is not None]
        enough_first = next((o for o in options if o[3] is not None and o[3] >= enough), None)
        if window and (enough_first is None or enough_first[0] >= size):
            assert _rank(first) >= max(_rank(o) for o in window)


def test_plain_ranking_known_answer():
    """Batches of two options that count, the 5.0 ending its batch; ties broken by the tie-breaker, then the order."""
    options = [(0, 3.0, 0.0, 2.0), (1, 3.0, 1.0, None), (2, 4.0, 0.0, 3.0),
               (3, 5.0, 0.0, 2.0), (4, 5.0, 1.0, 2.0), (5, 5.0, 0.0, 5.0), (6, 5.0, 0.0, 4.0)]
    plain, evaluated = _run(ranked_batches_plainly, options, 2, 5.0)
    assert [result for _, result in plain] == ["result 2", "result 0", "result 4", "result 3", "result 5",
                                               "result 6"]
    assert evaluated == list(range(7))
    ties = [(0, 2.0, 0.0, 2.0), (1, 2.0, 1.0, 2.0), (2, 2.0, 1.0, 2.0)]
    assert [r for _, r in _run(ranked_batches_plainly, ties, 3, 9.0)[0]] == ["result 1", "result 2", "result 0"]
    assert [r for _, r in _run(ranked_batches, ties, 3, 9.0)[0]] == ["result 1", "result 2", "result 0"]


def test_an_option_beaten_by_its_bound_is_not_evaluated():
    """The batch's best has the highest bound; the others cannot beat it and wait until asked for."""
    options = [(0, 2.0, 0.0, 2.0), (1, 2.0, 0.0, 1.0), (2, 4.0, 0.0, 3.0), (3, 2.5, 0.0, 2.5)]
    first, evaluated = _run(ranked_batches, options, 4, 9.0, wanted=1)
    assert first == [(options[2], "result 2")]
    assert evaluated == [2]
    # the first option that may be good enough is evaluated first, and being good enough ends the batch
    first, evaluated = _run(ranked_batches, [(0, 1.0, 0.0, 1.0), (1, 5.0, 0.0, 5.0), (2, 5.0, 0.0, 5.0)], 4, 4.0, 1)
    assert first[0][1] == "result 1" and evaluated == [1]


def test_an_option_that_does_not_count_lets_another_join_its_batch():
    """With a batch of one, the option evaluating to nothing makes room for the next, which wins."""
    options = [(0, 3.0, 0.0, None), (1, 4.0, 0.0, 4.0)]
    assert [r for _, r in _run(ranked_batches, options, 1, 9.0)[0]] == ["result 1"]
    options = [(0, 3.0, 0.0, 1.0), (1, 3.5, 0.0, None), (2, 4.0, 0.0, 4.0)]
    # a batch of two: options 0 and 1, which does not count, so option 2 joins it and ranks first
    assert [r for _, r in _run(ranked_batches, options, 2, 9.0)[0]] == ["result 2", "result 0"]
