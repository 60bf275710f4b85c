"""The Build answer draws a lever: a character part's outline as cut (its tab) comes with the scene."""

import numpy as np
import shapely

from chacra.app.designer.building import CUT_VERTICES


def _bodies(client, example="dragon-neck"):
    document = client.get(f"/api/examples/{example}").json()["document"]
    answer = client.post("/api/build", json={"document": document}).json()
    return {body["id"]: body for body in answer["scene"]["bodies"]}, answer


def _beyond(body):
    """The pins of a body with their distance outside its sketched outline (mm), farthest first."""
    sketch = shapely.Polygon(body["shape"])
    rows = [(pin, sketch.exterior.distance(shapely.Point(pin["at"])) if not sketch.covers(shapely.Point(pin["at"]))
             else 0.0) for pin in body["pins"]]
    return sorted(rows, key=lambda row: -row[1])


def test_the_dragon_necks_lever_part_comes_with_its_outline_as_cut_holding_the_levers_pin(client):
    bodies, answer = _bodies(client)
    # the report says that bar L holds neck2 9.8 mm beyond its outline, on a tab of the part
    assert any(item["kind"] == "lever" and "neck2 9.8 mm beyond its outline" in item["text"]
               for item in answer["report"]["items"])
    neck2 = bodies["neck2"]
    cut = neck2["cut"]
    outline = shapely.Polygon(cut["outline"])
    assert outline.is_valid and len(cut["outline"]) <= CUT_VERTICES
    # the sketch is kept (the character's shape); the outline as cut holds it and more: the tab
    sketch = shapely.Polygon(neck2["shape"])
    assert sketch.difference(outline).area < 1.0
    assert outline.area > sketch.area + 20.0
    # the lever's pin lies outside the sketch (a pin drawn on neck2 or on the bar L it holds) and inside the cut,
    # with wall around its hole (3.2 mm hole, 1.5 mm of wall)
    lever = [widened for widened in cut["widened"] if widened["outside"]]
    far = max(lever, key=lambda widened: sketch.exterior.distance(shapely.Point(widened["at"])))
    assert 9.0 < sketch.exterior.distance(shapely.Point(far["at"])) < 10.5
    assert outline.covers(shapely.Point(far["at"]).buffer(1.6 + 1.5 - 0.05))
    assert far["pin"].startswith("pin ") and far["joints"]
    joints = {joint["id"]: joint for joint in answer["mechanism"]["joints"]}
    assert all("neck2" in (joints[j]["body_a"], joints[j]["body_b"]) for j in far["joints"])
    # every coordinate rounded to 0.01 mm
    assert all(round(value, 2) == value for point in cut["outline"] for value in point)


def test_every_widened_character_part_and_only_those_has_an_outline_as_cut(client):
    bodies, answer = _bodies(client)
    cut = {body_id for body_id, body in bodies.items() if "cut" in body}
    assert {"neck2", "neck3"} <= cut
    assert all(bodies[body_id]["role"] == "component" for body_id in cut)
    # the neck3's rocker turns 5.4 mm beyond its outline: a pin outside the sketch, inside the cut
    neck3 = bodies["neck3"]
    outside = [w for w in neck3["cut"]["widened"] if w["outside"]]
    assert outside and all(shapely.Polygon(neck3["cut"]["outline"]).covers(shapely.Point(w["at"])) for w in outside)
    # the mechanism file keeps the sketch: the component's outline there is the scene's shape
    components = {body["id"]: body for body in answer["mechanism"]["bodies"]}
    assert np.allclose(components["neck2"]["outline"], bodies["neck2"]["shape"], atol=1e-3)
