"""The search does less work for the same designs: large calls in small pieces, simulations only a message needs
run when it asks, the robustness check of a hopeless chain answered from its far end."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import chacra
from chacra.analysis import verify
from chacra.errors import DesignError
from chacra.hardware import Hardware
from chacra.examples import chain_character, example
from chacra.synthesis.design import DesignOptions, _crank_ends, _Designer, _half_turn_samples, _HalfTurns
from support.rotors import random_rotors
from chacra.synthesis.dyads import CHUNK_ROWS, elided, meet_rotor


def _rotors(seed: int, count: int, samples: int = 121):
    return random_rotors(seed, count, samples)


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 400), st.booleans())
def test_meet_rotor_in_pieces_gives_the_numbers_of_the_whole_call(seed, count, both_ways):
    """Where the meeting point is computed whole, numpy multiplies its large temporary in place (operands swapped):
    the pieces give those numbers, bit for bit."""
    pivot, x_a, x_b, arm_end, coupler, half = _rotors(seed, count)
    met = meet_rotor(pivot, x_a, x_b, arm_end, coupler, half, min_margin_deg=20.0, both_ways=both_ways)
    # the plain computation of the offsets, whole (as meet_rotor did before it went by pieces)
    p, a = pivot[:, None], x_a[:, None]
    span = arm_end - p
    span_squared = np.abs(span) ** 2
    radius_squared = np.abs(a - p) ** 2
    branch = np.where((np.conj(span[:, :1]) * (a - p)).imag >= 0, 1.0, -1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        along = (0.5 * (radius_squared - coupler[:, None] ** 2)) / span_squared + 0.5
        height = np.sqrt(np.maximum(radius_squared / span_squared - along ** 2, 0.0))
        x = p + span * (along + 1j * branch * height)
    assert (x - p).tobytes() == met.offsets.tobytes()
    for rows in (slice(0, count), slice(count // 3, count)):  # any rows: each row's numbers are its own
        part = meet_rotor(pivot[rows], x_a[rows], x_b[rows], arm_end[rows], coupler[rows], half,
                          min_margin_deg=20.0, both_ways=both_ways)
        if elided(arm_end.shape) == elided(arm_end[rows].shape):
            assert part.offsets.tobytes() == met.offsets[rows].tobytes()
        assert np.array_equal(part.hopeful, met.hopeful[rows])
        assert part.margin_deg.tobytes() == met.margin_deg[rows].tobytes()


def test_a_large_call_is_met_in_pieces_small_enough_to_reuse_memory():
    assert not elided((CHUNK_ROWS, 121)) and CHUNK_ROWS * 121 * 16 < 128 * 1024
    assert elided((136, 121)) and not elided((135, 121))


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 500))
def test_crank_ends_and_half_turns_are_those_of_the_whole_arrays(seed, count):
    rng = np.random.default_rng(seed)
    o = rng.normal(size=count) * 10 + 1j * rng.normal(size=count) * 10
    reach = (rng.uniform(3, 15, count) * np.exp(1j * rng.uniform(0, 6.3, count)))[:, None]
    turn = np.where(rng.normal(size=count) > 0, 1.0, -1.0)
    motor_b = rng.uniform(0.01, 6.28, count)
    whole = _half_turn_samples(motor_b, 120)
    rows = _HalfTurns(motor_b, 120)
    assert rows.shape == whole.shape and rows[:].tobytes() == whole.tobytes()
    assert rows[count // 2].tobytes() == whole[count // 2].tobytes()
    plain = o[:, None] + reach * np.exp(1j * turn[:, None] * whole)
    assert _crank_ends(o, reach, turn, rows).tobytes() == plain.tobytes()
    assert _crank_ends(o, reach, turn, whole).tobytes() == plain.tobytes()
    shared = np.broadcast_to(whole[0], whole.shape)  # a geared limb's motor samples, one row for all
    assert (_crank_ends(o, reach, turn, shared).tobytes()
            == (o[:, None] + reach * np.exp(1j * turn[:, None] * shared)).tobytes())


class _Now(list):
    def append(self, simulate):
        simulate()


class _RunAtOnce(dict):
    def setdefault(self, key, default=None):
        return _Now()


class _EagerDesigner(_Designer):
    """Simulates too short arms at once, as the search did before it left them to a message that asks."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.short_pending = _RunAtOnce()


def _outcome(designer):
    try:
        structure = designer.run()
        outcome = sorted((k, p.arm_length, p.coupler_length, p.score) for k, p in structure.placements.items())
    except DesignError as error:
        outcome = str(error)
    for child in list(designer.short_pending):
        designer.shortfall(child)
    return outcome, {child: entry.longest for child, entry in designer.short.items()}


@pytest.mark.parametrize("character, options", [
    (example("fish-tail"), DesignOptions(levers=False)),
    (example("fish-tail"), DesignOptions(hardware=Hardware(pin=5.0, hole=5.2))),
    (example("ballerina"), DesignOptions(hardware=Hardware(pin=5.0, hole=5.2))),
    (chain_character(6, link_length=80.0, link_width=30.0, turn_deg=20.0), DesignOptions()),
    (chain_character(8, link_length=80.0, link_width=30.0, turn_deg=8.0), DesignOptions()),
    (chain_character(6, link_length=80.0, link_width=30.0, turn_deg=20.0),
     DesignOptions(hardware=Hardware(pin=5.0, hole=5.2))),
])
def test_short_arms_simulated_when_a_message_asks_tell_what_they_told_at_once(character, options):
    """The design or its error, and how short each connection's arms fall, are those of the eager search."""
    lazy = _outcome(_Designer(character, options))
    assert lazy == _outcome(_EagerDesigner(character, options))


def test_a_hopeless_chain_is_told_hopeless_from_its_far_end():
    from chacra.synthesis.robustness import wander_ratio

    character = chain_character(40, link_length=80.0, link_width=30.0, turn_deg=20.0)
    mechanism = chacra.design(character, allow_unbuildable=True, fabricate=False)
    tolerance = verify(mechanism, character).tolerance_mm
    ratio, part = wander_ratio(mechanism, tolerance)
    assert ratio > 80.0
    bound, far = wander_ratio(mechanism, tolerance, beyond=80.0)
    assert 80.0 < bound <= ratio and far == "link39"
    # not beyond: the whole figure, as without
    assert wander_ratio(mechanism, tolerance, beyond=10 * ratio) == (ratio, part)


def test_a_stiff_design_gets_its_whole_wander_figure():
    from chacra.synthesis.robustness import wander_ratio

    character = example("dragon-neck")
    mechanism = chacra.design(character, fabricate=False)
    tolerance = verify(mechanism, character).tolerance_mm
    assert wander_ratio(mechanism, tolerance, beyond=80.0) == wander_ratio(mechanism, tolerance)


def _driven_rotors(seed: int, count: int, samples: int = 121):
    """Rotors turning ``theta`` about their pivots, driven through bars L of equal length in both poses by arms K
    on a rocker swinging ``beta`` and back (as arm_grids finds K): many reach pose b."""
    rng = np.random.default_rng(seed)
    pivot = rng.normal(size=count) * 20 + 1j * rng.normal(size=count) * 20
    x_a = pivot + rng.uniform(5, 40, count) * np.exp(1j * rng.uniform(0, 6.3, count))
    x_b = pivot + (x_a - pivot) * np.exp(1j * rng.uniform(-0.8, 0.8, count))
    o = rng.normal(size=count) * 30 + 1j * rng.normal(size=count) * 30
    half = samples // 2
    beta = rng.uniform(-1.5, 1.5)
    swing = np.exp(1j * beta * np.concatenate([np.linspace(0, 1, half + 1), np.linspace(1, 0, samples - half)[1:]]))
    u_a = np.exp(1j * rng.uniform(0, 6.3, count))
    u_b = u_a * swing[half]
    v_a, v_b = x_a - o, x_b - o
    with np.errstate(divide="ignore", invalid="ignore"):
        arm = (np.abs(v_a) ** 2 - np.abs(v_b) ** 2) / (2.0 * ((np.conj(u_a) * v_a).real - (np.conj(u_b) * v_b).real))
    arm = np.nan_to_num(arm, nan=1.0, posinf=1.0, neginf=1.0)
    arm_end = o[:, None] + (arm * u_a)[:, None] * swing[None, :]
    return pivot, x_a, x_b, arm_end, np.abs(arm_end[:, 0] - x_a), half


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 300), st.sampled_from([10.0, 25.0, 40.0]))
def test_the_pose_screen_leaves_out_no_hopeful_rotor(seed, count, minimum):
    from chacra.synthesis.design import _pose_screen

    pivot, x_a, x_b, arm_end, coupler, half = _driven_rotors(seed, count)
    for pivot_value in (pivot[0],):  # one rotor pivot for all, as a connector has
        pivots = np.full(count, pivot_value)
        rotors = pivot_value + (x_a - pivot)
        turned = pivot_value + (x_b - pivot)
        whole = meet_rotor(pivots, rotors, turned, arm_end, coupler, half, min_margin_deg=minimum)
        kept = _pose_screen(arm_end, rotors, turned, pivot_value, half, minimum)
        assert set(np.flatnonzero(whole.hopeful)) <= set(kept.tolist())
        part = meet_rotor(pivots[kept], rotors[kept], turned[kept], arm_end[kept], coupler[kept], half,
                          min_margin_deg=minimum, call_rows=count)
        assert np.array_equal(part.hopeful, whole.hopeful[kept])
        assert part.margin_deg.tobytes() == whole.margin_deg[kept].tobytes()
        assert part.offsets.tobytes() == whole.offsets[kept].tobytes()


def test_wander_beyond_looks_at_long_designs_only():
    from chacra.synthesis.robustness import wander_beyond

    character = chain_character(40, link_length=80.0, link_width=30.0, turn_deg=20.0)
    mechanism = chacra.design(character, allow_unbuildable=True, fabricate=False)
    tolerance = verify(mechanism, character).tolerance_mm
    assert wander_beyond(mechanism, tolerance, None, 80.0)
    assert not wander_beyond(mechanism, tolerance, None, 1e9)
    fish = chacra.design(example("fish-tail"), fabricate=False)
    assert not wander_beyond(fish, verify(fish, example("fish-tail")).tolerance_mm, None, 0.0)  # too few parts
