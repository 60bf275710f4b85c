"""The hardware defaults and their derived sizes (chacra.hardware)."""

import pytest

from chacra.fabrication.settings import FabricationSettings
from chacra.hardware import DEFAULT_HARDWARE, Hardware, HardwareError


def test_defaults():
    assert (DEFAULT_HARDWARE.pin, DEFAULT_HARDWARE.hole, DEFAULT_HARDWARE.wall, DEFAULT_HARDWARE.rim,
            DEFAULT_HARDWARE.thickness) == (3.0, 3.2, 2.0, 1.5, 4.0)
    assert DEFAULT_HARDWARE.min_hole_distance == 5.2
    assert DEFAULT_HARDWARE.min_arm == 5.2
    assert DEFAULT_HARDWARE.boss_radius == 3.1
    assert DEFAULT_HARDWARE.clearance == pytest.approx(0.1)
    assert DEFAULT_HARDWARE.describe() == "3 mm pins in 3.2 mm holes"


def test_clearance_gives_the_hole():
    hardware = Hardware.with_clearance(0.3, pin=2.0)
    assert hardware.hole == pytest.approx(2.3)
    assert hardware.describe() == "2 mm pins in 2.3 mm holes"


@pytest.mark.parametrize(("changes", "text"), [
    ({"pin": 0}, "pin: must be a positive number of mm (at most 1000), got 0"),
    ({"hole": float("nan")}, "hole: must be a positive number of mm (at most 1000), got nan"),
    ({"hole": 3.0}, "hole: must be larger than the pin (3 mm) to turn on it, got 3"),
    ({"wall": True}, "wall: must be a positive number of mm (at most 1000), got True"),
])
def test_refused(changes, text):
    with pytest.raises(HardwareError) as caught:
        DEFAULT_HARDWARE.with_options(**changes)
    assert str(caught.value) == text


def test_fabrication_settings_read_the_same_hardware():
    settings = FabricationSettings()
    assert settings.hardware == DEFAULT_HARDWARE
    assert settings.min_hole_distance == DEFAULT_HARDWARE.min_hole_distance
    assert FabricationSettings.from_hardware(Hardware(pin=2.0, hole=2.2)).hardware.pin == 2.0


def test_the_motor_shaft_needs_its_own_distance():
    from chacra.hardware import MOTOR_SHAFT, default_hole

    # 3 mm pins in 3.2 mm holes: the shaft's 3.2 mm running hole is a pin's, no more room needed
    assert DEFAULT_HARDWARE.motor_hole_distance == DEFAULT_HARDWARE.min_hole_distance == 5.2
    # 2 mm pins: (3.2 + 2.2) / 2 + 2 = 4.7 from the shaft, 4.2 between two pins
    thin = Hardware(pin=2.0, hole=2.2)
    assert (thin.min_hole_distance, thin.motor_hole_distance) == (4.2, 4.7)
    # 4 mm pins: the pins' holes are the wider ones
    assert Hardware(pin=4.0, hole=4.2).motor_hole_distance == 6.2
    # one truth: the fabrication cuts the shaft the synthesis made room for
    assert FabricationSettings().motor_shaft == MOTOR_SHAFT == 3.0
    assert default_hole(2.0) == 2.2 and default_hole(DEFAULT_HARDWARE.pin) == DEFAULT_HARDWARE.hole
