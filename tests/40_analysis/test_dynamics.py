"""verify --dynamics: the built-in examples, driven in MuJoCo, still reach pose B and come back."""

import pytest

pytest.importorskip("mujoco")

from chacra.analysis import verify_dynamics  # noqa: E402
from chacra.examples import example, example_names  # noqa: E402
from chacra.formats import load_mechanism  # noqa: E402
from chacra.synthesis import design  # noqa: E402


@pytest.mark.parametrize("name", example_names())
def test_every_example_passes_the_physics_run(name):
    character = example(name)
    report = verify_dynamics(design(character), character)
    assert report.ok, report.describe()
    assert report.pose_b_error_mm <= report.tolerance_mm
    assert report.return_error_mm <= report.tolerance_mm


def test_the_shared_example_passes(shared_examples):
    report = verify_dynamics(load_mechanism(shared_examples / "two-links.mechanism.json"))
    assert report.ok
    assert "dynamics (MuJoCo): passes" in report.describe()


def test_a_mechanism_that_locks_fails():
    from chacra.examples import four_bar

    report = verify_dynamics(four_bar(40, 30, 45, 50, input_deg=60))
    assert not report.ok
    assert "locks" in " ".join(report.problems)
