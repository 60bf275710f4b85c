"""The layer search's quick scoring of every place at once (greedy runs and repairs) gives the places that scoring
them one by one gives."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from chacra.fabrication.layers import _LARGE_REPAIR_PLACES, _REPAIR_MOVES, Constraints, _Search, assign_layers


def _random_constraints(rng: np.random.Generator, bodies: int) -> Constraints:
    names = tuple(f"b{index}" for index in range(bodies))
    conflicts = {}
    for a in range(bodies):
        for b in range(a + 1, bodies):
            if rng.random() < 0.3:
                conflicts[(names[a], names[b])] = 0
    seats, obstacles, weights = {}, {}, {}
    for pin in range(bodies + bodies // 2):
        on = rng.choice(bodies, size=int(rng.integers(2, 4)), replace=False)
        seats[f"pin {pin}"] = tuple(names[index] for index in on)
        over = {names[index] for index in rng.choice(bodies, size=int(rng.integers(0, 5)), replace=True)}
        obstacles[f"pin {pin}"] = over - set(seats[f"pin {pin}"])
        for body in obstacles[f"pin {pin}"]:
            if rng.random() < 0.3:
                weights[(f"pin {pin}", body)] = 1000
    same = ((names[1], names[2]),) if (names[1], names[2]) not in conflicts and bodies > 4 else ()
    return Constraints(names, names[0], conflicts, same, seats, obstacles, reach=0, weights=weights)


class _OneByOne(_Search):
    """The search with every place scored one by one (the general way, valid for any reach)."""

    def _quick(self):
        return False


@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("compact", [False, True])
def test_every_place_scored_at_once_is_the_place_scored_one_by_one(seed, compact):
    rng = np.random.default_rng(seed)
    constraints = _random_constraints(rng, int(rng.integers(5, 30)))
    quick, general = _Search(constraints), _OneByOne(constraints)
    orders = general.orders(np.random.default_rng(seed))
    for _ in range(4):
        order = next(orders)
        placed = quick.run(order, compact=compact)
        assert placed == general.run(order, compact=compact)
        assert quick.repair(placed[0], 40) == general.repair(placed[0], 40)


@pytest.mark.parametrize("seed", range(30))
@pytest.mark.parametrize("budget", [30, 150, 600, 20000])
def test_a_repair_that_skips_parts_with_no_better_place_moves_as_the_one_scoring_every_place(seed, budget):
    # the quick repair leaves out the parts where no place they may go to blocks fewer pins, and remembers them
    # until a part they share a pin with or meet moves; the one-by-one repair scores every place of every part
    # it tries, every move: the same moves, and (counting the places of the parts left out as tried) the same
    # budget spent, so it stops at the same move
    rng = np.random.default_rng(1000 + seed)
    constraints = _random_constraints(rng, int(rng.integers(8, 40)))
    quick, general = _Search(constraints), _OneByOne(constraints)
    orders = general.orders(np.random.default_rng(seed))
    for compact in (True, False):
        placed = quick.run(next(orders), compact=compact)[0]
        assert quick.repair(placed, 200, budget) == general.repair(placed, 200, budget)


@pytest.mark.parametrize("seed", range(3))
def test_a_large_mechanisms_repair_runs_until_no_move_unblocks_a_pin(seed):
    # above 60 bodies the one repair is not stopped by the places it tries: it ends where no move unblocks a
    # pin (a second repair moves nothing), or at its bound on moves (with 20000 places, as for fewer bodies,
    # these stop with many pins left that further moves unblock)
    rng = np.random.default_rng(2000 + seed)
    constraints = _random_constraints(rng, 200)
    found = assign_layers(constraints, seed=seed)
    search = _Search(constraints)
    layer_of = {node: found.layers[node] for node in search.nodes}
    moves = _REPAIR_MOVES + 2 * len(search.nodes)
    assert search.repair(layer_of, moves, _LARGE_REPAIR_PLACES) == layer_of


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("compact", [False, True])
def test_places_among_many_layers_are_the_places_scored_one_by_one(seed, compact, monkeypatch):
    # with every layer count taken as many (the running sums of the spans, ties found among the least
    # blocked), large mechanisms' layers on small ones: the places the general way scores one by one
    from chacra.fabrication import layers

    monkeypatch.setattr(layers, "_MANY_LAYERS", 0)
    rng = np.random.default_rng(500 + seed)
    constraints = _random_constraints(rng, int(rng.integers(5, 40)))
    quick, general = _Search(constraints), _OneByOne(constraints)
    orders = general.orders(np.random.default_rng(seed))
    for _ in range(3):
        order = next(orders)
        assert quick.run(order, compact=compact) == general.run(order, compact=compact)


@settings(max_examples=200, deadline=None)
@given(count=st.integers(1, 60), ends=st.lists(st.tuples(st.integers(0, 59), st.integers(0, 59)), max_size=8))
def test_spans_at_every_place_are_the_sums_place_by_place(count, ends):
    from chacra.fabrication.layers import _spans

    ranges = [(min(a, b) % count, max(a, b) % count) for a, b in ends]
    ranges = [(min(low, high), max(low, high)) for low, high in ranges]
    in_layer, before = _spans(ranges, count)
    assert in_layer == [sum(max(low - v, 0) + max(v - high, 0) for low, high in ranges) for v in range(count + 1)]
    assert before[1:] == [sum(max(low - v + 1, v - high, 1) for low, high in ranges) for v in range(1, count + 1)]
