"""Tests of chacra.formats.documents: the shape of the three formats."""

import json
import math

import pytest
from pydantic import ValidationError

from chacra.formats.documents import (
    BodyDocument,
    CharacterDocument,
    ComponentDocument,
    ConnectionDocument,
    GearDocument,
    MechanismDocument,
    MotionDocument,
    PosesDocument,
    TransformDocument,
    describe_value,
)

IDENTITY = {"rotation_deg": 0, "translation": [0, 0]}
SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


def first_error(model, data):
    """Type and location of the first validation error."""
    with pytest.raises(ValidationError) as caught:
        model.model_validate(data)
    error = caught.value.errors()[0]
    return error["type"], error["loc"]


@pytest.fixture(scope="module")
def character_example(shared_examples):
    return json.loads((shared_examples / "two-links.chacra.json").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def mechanism_example(shared_examples):
    return json.loads((shared_examples / "two-links.mechanism.json").read_text(encoding="utf-8"))


def test_shared_examples_validate(character_example, mechanism_example):
    character = CharacterDocument.model_validate(character_example)
    assert character.units == "mm" and len(character.components) == 3
    mechanism = MechanismDocument.model_validate(mechanism_example)
    assert mechanism.gears == [] and mechanism.motor.joint == "j1"


def test_integers_are_numbers():
    transform = TransformDocument.model_validate({"rotation_deg": 3, "translation": [1, -2]})
    assert transform.rotation_deg == 3.0 and transform.translation == (1.0, -2.0)


@pytest.mark.parametrize("value", [True, "1.5", None, [1.0], {"x": 1}])
def test_non_numbers_are_refused(value):
    assert first_error(TransformDocument, {"rotation_deg": value, "translation": [0, 0]}) == (
        "float_type", ("rotation_deg",)
    )


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_numbers_are_refused(value):
    assert first_error(GearDocument, {"joint_a": "a", "joint_b": "b", "ratio": value}) == ("finite_number", ("ratio",))


@pytest.mark.parametrize("point", [[1], [1, 2, 3], "12", 5])
def test_points_have_exactly_two_numbers(point):
    assert first_error(TransformDocument, {"rotation_deg": 0, "translation": point}) == (
        "chacra_shape", ("translation",)
    )


def test_point_shape_message():
    with pytest.raises(ValidationError) as caught:
        TransformDocument.model_validate({"rotation_deg": 0, "translation": [1, 2, 3]})
    assert caught.value.errors()[0]["msg"] == "expected a list of 2 numbers, got 3 items"


def test_unknown_keys_are_ignored():
    transform = TransformDocument.model_validate({**IDENTITY, "scale": 2})
    assert not hasattr(transform, "scale")


def test_component_optional_keys():
    component = ComponentDocument.model_validate({"id": "a", "outline": SQUARE})
    assert (component.name, component.color, component.layer) == (None, None, None)
    component = ComponentDocument.model_validate(
        {"id": "a", "outline": SQUARE, "name": "Arm", "color": "red", "layer": 3}
    )
    assert (component.name, component.color, component.layer) == ("Arm", "red", 3)


@pytest.mark.parametrize("layer", [1.0, "1", True])
def test_layer_is_a_strict_integer(layer):
    assert first_error(ComponentDocument, {"id": "a", "outline": SQUARE, "layer": layer}) == ("int_type", ("layer",))


def test_empty_id_is_refused():
    assert first_error(ComponentDocument, {"id": "", "outline": SQUARE}) == ("string_too_short", ("id",))


def test_connection_regions_are_optional():
    connection = ConnectionDocument.model_validate({"parent": "a", "child": "b"})
    assert connection.parent_region is None and connection.child_region is None


def test_both_poses_are_required():
    assert first_error(PosesDocument, {"a": {}}) == ("missing", ("b",))
    assert PosesDocument.model_validate({"a": {}, "b": {}}).b == {}


def test_units_default_and_refusal(character_example, mechanism_example):
    document = dict(mechanism_example)
    del document["units"]
    assert MechanismDocument.model_validate(document).units == "mm"
    assert first_error(MechanismDocument, {**mechanism_example, "units": "cm"}) == ("literal_error", ("units",))
    assert first_error(CharacterDocument, {**character_example, "units": "in"}) == ("literal_error", ("units",))


def test_component_body_needs_outline_and_pose_b():
    body = {"id": "c", "role": "component", "pose_a": IDENTITY}
    assert first_error(BodyDocument, body) == ("chacra_component", ())
    assert first_error(BodyDocument, {**body, "outline": SQUARE}) == ("chacra_component", ())
    assert BodyDocument.model_validate({**body, "outline": SQUARE, "pose_b": IDENTITY}).pose_b is not None


def test_other_bodies_need_only_pose_a():
    body = BodyDocument.model_validate({"id": "bar", "role": "connector", "pose_a": IDENTITY})
    assert body.outline is None and body.pose_b is None and body.layer is None
    assert first_error(BodyDocument, {"id": "bar", "role": "connector"}) == ("missing", ("pose_a",))


def test_motion_document():
    motion = MotionDocument.model_validate(
        {"format": "chacra-motion", "version": 1, "mechanism": "m", "steps": 2,
         "motor_deg": [0, 180], "poses": {"b": [[0, 1, 2], [3, 4, 5]]}}
    )
    assert motion.poses["b"][1] == (3.0, 4.0, 5.0)


@pytest.mark.parametrize(("steps", "kind"), [(0, "greater_than"), (-1, "greater_than"), (2.0, "int_type")])
def test_motion_steps_are_positive_integers(steps, kind):
    document = {"format": "chacra-motion", "version": 1, "mechanism": "m", "steps": steps,
                "motor_deg": [], "poses": {}}
    assert first_error(MotionDocument, document) == (kind, ("steps",))


def test_motion_rows_have_three_numbers():
    document = {"format": "chacra-motion", "version": 1, "mechanism": "m", "steps": 1,
                "motor_deg": [0], "poses": {"b": [[0, 1]]}}
    assert first_error(MotionDocument, document) == ("chacra_shape", ("poses", "b", 0))


@pytest.mark.parametrize(
    ("value", "described"),
    [(True, "a boolean"), (1, "a number"), (1.5, "a number"), ("x", "a string"), ([], "a list"),
     ({}, "an object"), (None, "null")],
)
def test_describe_value(value, described):
    assert describe_value(value) == described
