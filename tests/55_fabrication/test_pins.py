import numpy as np
import pytest

from chacra.fabrication import FabricationSettings
from chacra.fabrication.pins import layers_crossed, pin_groups, plan_pins
from chacra.geometry import Transform
from chacra.model import MechanismBuilder


def _three_on_one_pin():
    builder = MechanismBuilder("test", ground="plate")
    builder.add_body("plate", "component", Transform(), outline=[[0, 0], [100, 0], [100, 40], [0, 40]])
    builder.add_bar("crank", "crank", [20, 20], [40, 20])
    builder.motor(builder.pin("plate", "crank", [20, 20]))
    builder.add_bar("left", "trimmer", [40, 20], [80, 30])
    builder.add_bar("right", "trimmer", [40, 20], [80, 10])
    builder.pin("crank", "left", [40, 20])
    builder.pin("crank", "right", [40, 20])  # same point of the crank: one pin through three parts
    return builder.build()


def test_joints_at_one_point_of_a_body_share_a_pin():
    groups = pin_groups(_three_on_one_pin())
    assert [g.id for g in groups] == ["motor shaft", "pin 1"]
    assert groups[0].motor and groups[0].bodies == ("plate", "crank")
    assert groups[1].joints == ("j2", "j3") and set(groups[1].bodies) == {"crank", "left", "right"}


def test_pin_length_stack_and_spacers():
    settings = FabricationSettings()  # 4 mm layers, 0.5 mm gaps, 0.5 mm overhang
    mechanism = _three_on_one_pin()
    layers = {"plate": 0, "crank": 1, "left": 2, "right": 5}
    pins = {pin.id: pin for pin in plan_pins(mechanism, pin_groups(mechanism), layers, settings)}
    pin = pins["pin 1"]
    assert pin.length == pytest.approx((5 - 1) * 4.5 + 4 + 2 * 0.5)
    assert [(e.layer, e.body) for e in pin.stack] == [(1, "crank"), (2, "left"), (3, None), (4, None), (5, "right")]
    assert len(pin.spacers) == 1 and pin.spacers[0].layers == (3, 4) and pin.spacers[0].rings == 2
    assert pin.spacers[0].length == pytest.approx(2 * 4 + 3 * 0.5)
    assert pin.describe_stack() == "L1 crank | L2 left | L3 spacer | L4 spacer | L5 right"
    shaft = pins["motor shaft"]
    assert shaft.motor and shaft.holder == "crank" and shaft.length == pytest.approx(4.5 + 4 + 0.5)
    np.testing.assert_allclose(shaft.position, [20, 20])


def test_press_fit_holds_the_pin_in_the_ground_or_the_back_part():
    settings = FabricationSettings(press_fit=True)
    mechanism = _three_on_one_pin()
    layers = {"plate": 0, "crank": 3, "left": 2, "right": 5}
    pins = {pin.id: pin for pin in plan_pins(mechanism, pin_groups(mechanism), layers, settings)}
    assert pins["pin 1"].holder == "left"
    assert [e.holds_pin for e in pins["pin 1"].stack] == [True, False, False, False]


def test_layers_a_pin_passes_through():
    settings = FabricationSettings()
    assert list(layers_crossed(1, 4, settings)) == [1, 2, 3, 4]
    long_ends = FabricationSettings(pin_overhang=2.0)  # the ends reach into the neighbouring layers
    assert list(layers_crossed(1, 4, long_ends)) == [0, 1, 2, 3, 4, 5]


def test_every_pin_of_the_examples_spans_its_parts(plans):
    settings = FabricationSettings()
    for name, plan in plans.items():
        assert sum(1 for pin in plan.pins if pin.motor) == 1, name
        for pin in plan.pins:
            layers = [plan.layers[body] for body in pin.bodies]
            assert pin.back == min(layers) and pin.front == max(layers)
            depth = (pin.front - pin.back) * settings.pitch + settings.thickness
            assert pin.length == pytest.approx(depth + (1 if pin.motor else 2) * settings.pin_overhang, abs=1e-3)
            rings = [e.layer for e in pin.stack if e.body is None and e.ring]
            assert sorted(layer for s in pin.spacers for layer in s.layers) == rings
            for spacer in pin.spacers:  # a ring run fills the whole gap between two parts of the pin
                assert spacer.layers[0] - 1 in layers and spacer.layers[-1] + 1 in layers
            for entry in pin.stack:  # no ring where a part of its layer comes near it
                if entry.ring:
                    near = plan.constraints.passes.get(pin.id, set())
                    assert not [body for body in near if plan.layers[body] == entry.layer], (name, pin.id)


@pytest.mark.parametrize("seed", range(10))
def test_closest_approaches_with_the_paths_boxes_are_those_worked_out_for_every_pair(seed):
    # with the paths stacked and boxed, a pair whose boxes lie beyond the reach gets inf (its figure is beyond
    # the reach too), every other pair the figure worked out without them, to the bit
    from chacra.fabrication.pins import _closest_approaches, _Tracks

    rng = np.random.default_rng(seed)
    paths = {f"pin {k}": rng.normal(rng.uniform(-200, 200, 2), rng.uniform(1, 30), (36, 2)) for k in range(40)}
    names = list(paths)
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:]]
    reach = 12.0
    plain, boxed = {}, {}
    _closest_approaches(pairs, paths, plain)
    _closest_approaches(pairs, paths, boxed, _Tracks.of(paths, reach))
    assert set(plain) == set(boxed) == set(pairs)
    far = [pair for pair in pairs if boxed[pair] == float("inf")]
    assert far and len(far) < len(pairs)
    for pair in pairs:
        if pair in far:
            assert plain[pair] > reach
        else:
            assert boxed[pair] == plain[pair]
