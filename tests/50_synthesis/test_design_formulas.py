"""The formulas of §4 and §5 hold in every structure the search builds, to 1e-9.

Trimmers driven by a crank: ``K = |d_a - d_b| / 2``, ``L = (d_a + d_b) / 2``.
Trimmers driven by a rocker: L has the same length in both poses. Propagators:
``s = (d_far - d_near) / (2 cos alpha)``, M and N of equal length in both
poses, M at ``alpha`` from the line ``p r`` in the far pose and at
``pi - alpha`` in the near one, moment arm ``s sin alpha``. Exact two-bar
connectors: each bar of equal length in both poses.
"""

import cmath
import math

import numpy as np
import pytest

from chacra.examples import example, example_names
from chacra.synthesis import DesignOptions, synthesize
from chacra.synthesis.connectors import relative_frames
from chacra.synthesis.frames import apply

EXACT = 1e-9


@pytest.fixture(scope="module", params=example_names())
def structure(request):
    character = example(request.param)
    return character, synthesize(character)


def scale(*values) -> float:
    return max(1.0, *(abs(v) for v in values))


def test_crank_trimmers(structure):
    character, built = structure
    cranks = [p for p in built.placements.values() if p.arm_offset is None]
    assert len(cranks) == len(character.children(character.root))
    for placement in cranks:
        d_a = abs(placement.attach_a - placement.driver_pivot)
        d_b = abs(placement.attach_b - placement.driver_pivot)
        assert placement.arm_length == pytest.approx(abs(d_a - d_b) / 2, abs=EXACT * scale(d_a, d_b))
        assert placement.coupler_length == pytest.approx((d_a + d_b) / 2, abs=EXACT * scale(d_a, d_b))
        # collinear at both poses: stretched in the far one, folded back in the near one
        far, near = max(d_a, d_b), min(d_a, d_b)
        assert placement.coupler_length + placement.arm_length == pytest.approx(far, abs=EXACT * far)
        assert placement.coupler_length - placement.arm_length == pytest.approx(near, abs=EXACT * far)


def test_rocker_trimmers_have_l_equal_in_both_poses(structure):
    character, built = structure
    index = built.pose_b_index
    for placement in built.placements.values():
        if placement.arm_offset is None:
            continue
        rocker = built.rockers[placement.connection.parent]
        turn = cmath.exp(1j * placement.arm_offset)
        end_a = placement.driver_pivot + placement.arm_length * rocker.direction[0] * turn
        end_b = placement.driver_pivot + placement.arm_length * rocker.direction[index] * turn
        assert placement.arm_direction_a == pytest.approx(rocker.direction[0] * turn, abs=EXACT)
        length_a, length_b = abs(end_a - placement.attach_a), abs(end_b - placement.attach_b)
        assert length_a == pytest.approx(placement.coupler_length, abs=EXACT * scale(length_a))
        assert length_b == pytest.approx(placement.coupler_length, abs=EXACT * scale(length_a))


def test_propagators(structure):
    character, built = structure
    options = DesignOptions()
    index = built.pose_b_index
    for component, rocker in built.rockers.items():
        # each rocker's safety angle is chosen within the range, the default first
        assert options.alpha_min_deg <= rocker.alpha_deg <= options.alpha_max_deg
        alpha = math.radians(rocker.alpha_deg)
        placement = built.placements[component]
        rotation, translation = placement.frames
        p_a = complex(translation[0] + rotation[0] * placement.rocker_pivot)
        p_b = complex(translation[index] + rotation[index] * placement.rocker_pivot)
        r = rocker.anchor  # bar N's pivot on the parent: the driving arm's pivot, or a hole of its own
        bars = rocker.propagator
        d_a, d_b = abs(r - p_a), abs(r - p_b)
        size = scale(d_a, d_b, bars.length_m, bars.length_n)
        assert bars.length_m == pytest.approx(abs(d_a - d_b) / (2 * math.cos(alpha)), abs=EXACT * size)
        for p, q in ((p_a, bars.joint_a), (p_b, bars.joint_b)):
            assert abs(q - p) == pytest.approx(bars.length_m, abs=EXACT * size)
            assert abs(q - r) == pytest.approx(bars.length_n, abs=EXACT * size)
            # the moment arm, the distance from q to the line p r, is s sin(alpha) in both poses
            arm = abs(((q - p) * (r - p).conjugate()).imag) / abs(r - p)
            assert arm == pytest.approx(bars.moment_arm, abs=EXACT * size)
        assert bars.moment_arm == pytest.approx(bars.length_m * math.sin(alpha), abs=EXACT * size)
        far_is_a = d_a > d_b
        angle_a = abs(cmath.phase((bars.joint_a - p_a) / (r - p_a)))
        angle_b = abs(cmath.phase((bars.joint_b - p_b) / (r - p_b)))
        expected = (alpha, math.pi - alpha) if far_is_a else (math.pi - alpha, alpha)
        assert (angle_a, angle_b) == pytest.approx(expected, abs=1e-9)
        # the rocker's bar M turns with the propagator: its direction in the part's frame has unit length
        np.testing.assert_allclose(np.abs(rocker.direction), 1.0, atol=EXACT)


def test_exact_two_bar_connectors_keep_their_lengths(structure):
    character, built = structure
    for placement in built.placements.values():
        connector = placement.connector
        if connector.kind == "pin" or not connector.exact:
            continue
        frame_a, frame_b = relative_frames(character, placement.connection)
        for pivot, tip in ((connector.pivot, connector.tip), (connector.second_pivot, connector.second_tip)):
            length_a, length_b = abs(apply(frame_a, tip) - pivot), abs(apply(frame_b, tip) - pivot)
            assert length_a == pytest.approx(length_b, abs=EXACT * scale(length_a))


def test_pins_sit_at_the_pole(structure):
    character, built = structure
    for placement in built.placements.values():
        connector = placement.connector
        if connector.kind != "pin":
            continue
        frame_a, frame_b = relative_frames(character, placement.connection)
        assert apply(frame_a, connector.tip) == pytest.approx(connector.pivot, abs=EXACT * scale(connector.pivot))
        assert apply(frame_b, connector.tip) == pytest.approx(connector.pivot, abs=EXACT * scale(connector.pivot))
