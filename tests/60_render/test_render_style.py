"""The look: colours per role, drawing order, legend, pin size."""

from __future__ import annotations

from matplotlib.colors import to_rgb

from chacra.geometry import Transform
from chacra.model import Body
from chacra.render import style


def brightness(color: str) -> float:
    return sum(to_rgb(color))


def test_added_roles_have_distinct_colours():
    roles = ["crank", "connector", "propagator", "trimmer", "rocker", "gear"]
    assert len({style.role_color(role) for role in roles}) == len(roles)
    assert style.role_color("motor_crank") == style.role_color("crank")
    assert style.role_color("something new") == style.OTHER_ROLE_COLOR


def test_component_uses_own_colour_else_the_palette():
    own = Body("a", "component", Transform(), color="tomato")
    plain = Body("b", "component", Transform())
    broken = Body("c", "component", Transform(), color="not a colour")
    assert style.component_color(own, 0) == "#ff6347"
    assert style.component_color(plain, 0) == style.COMPONENT_PALETTE[0]
    assert style.component_color(plain, len(style.COMPONENT_PALETTE) + 1) == style.COMPONENT_PALETTE[1]
    assert style.component_color(broken, 2) == style.COMPONENT_PALETTE[2]


def test_edges_are_darker_than_fills(four_bar):
    mechanism, _ = four_bar
    for colors in style.body_colors(mechanism).values():
        assert brightness(colors.edge) < brightness(colors.fill)
        assert 0 < colors.opacity <= 1


def test_components_are_drawn_first_then_parts_by_layer(four_bar):
    mechanism, _ = four_bar
    order = [body.id for body in style.drawing_order(mechanism)]
    assert order == ["base", "flag", "coupler", "crank"]


def test_legend_lists_each_role_once_and_the_motor(four_bar):
    mechanism, _ = four_bar
    labels = [entry.label for entry in style.legend_entries(mechanism)]
    assert labels == ["character part", "crank", "connector", "motor"]


def test_pin_radius_stays_readable_on_screen():
    assert style.pin_radius_mm(4.0) * 4.0 == style.PIN_RADIUS_MM * 4.0
    low, high = style.PIN_RADIUS_PX_RANGE
    assert abs(style.pin_radius_mm(0.1) * 0.1 - low) < 1e-9
    assert abs(style.pin_radius_mm(100.0) * 100.0 - high) < 1e-9


def test_tint_and_shade_move_toward_light_and_dark():
    assert brightness(style.tint("#0072b2", 0.5)) > brightness("#0072b2")
    assert style.shade("#ffffff", 0.5) == "#808080"
