"""A mechanism whose joints do not meet in pose A is refused for that cause by every command, not as a lock."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

import chacra
from chacra.errors import LockError, OpenJointsError
from chacra.examples import four_bar
from chacra.kinematics import open_joints_in_pose_a, simulate
from support.cli import cli

MESSAGE = "joints do not meet in pose A: rocker-frame (7e+03 mm apart)"


def far_pin():
    """The four-bar with its rocker's pivot 7 m from the frame's."""
    mechanism = four_bar(20, 50, 40, 50)
    joints = list(mechanism.joints)
    joints[-1] = replace(joints[-1], point_a=np.asarray(joints[-1].point_a) + [7000.0, 0.0])
    return replace(mechanism, joints=tuple(joints))


def test_the_open_joints_and_how_far():
    gaps = open_joints_in_pose_a(far_pin())
    assert list(gaps) == ["rocker-frame"]
    assert gaps["rocker-frame"] == pytest.approx(7000.0, abs=1.0)
    assert open_joints_in_pose_a(four_bar(20, 50, 40, 50)) == {}


def test_simulate_and_analyze_name_the_cause():
    for run in (simulate, chacra.analyze):
        with pytest.raises(OpenJointsError) as error:
            run(far_pin())
        assert str(error.value) == MESSAGE
        assert not isinstance(error.value, LockError)


def test_a_long_list_is_cut_after_five():
    assert str(OpenJointsError({f"j{i}": float(i) for i in range(1, 8)})) == (
        "joints do not meet in pose A: j7 (7 mm apart), j6 (6 mm apart), j5 (5 mm apart), j4 (4 mm apart), "
        "j3 (3 mm apart) and 2 more")


@pytest.mark.parametrize("command", [["simulate", "-o", "out"], ["export", "-o", "cut"], ["analyze"]])
def test_every_command_says_it_in_one_line(command, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    far_pin().save(tmp_path / "far.mechanism.json")
    code, out, err = cli([command[0], "far.mechanism.json", *command[1:]], capsys)
    assert code == 1  # the file named, and what tells the rest
    assert err == (f"error: far.mechanism.json: {MESSAGE}; chacra verify far.mechanism.json lists what is wrong "
                   f"with it\n")
