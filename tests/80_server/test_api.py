"""The designer's API: the page's documents, checked with the CLI's readers; building, simulating, exporting."""

import io
import json
import zipfile

import pytest

from chacra.formats import parse_character, parse_mechanism


def test_the_page_and_its_files_are_served(client):
    page = client.get("/")
    assert page.status_code == 200 and "chacra designer" in page.text
    assert "script-src 'self'" in page.headers["content-security-policy"]
    assert page.headers["x-content-type-options"] == "nosniff"
    script = client.get("/static/js/main.js")
    assert script.status_code == 200 and "javascript" in script.headers["content-type"]
    assert client.get("/static/css/designer.css").status_code == 200
    # no file that the page would load from elsewhere (no CDN, no network)
    for path in ("/", "/static/js/main.js", "/static/css/designer.css"):
        text = client.get(path).text
        assert "http://" not in text.replace("http://www.w3.org", "") and "https://" not in text


def test_the_session_opens_the_example(client):
    session = client.get("/api/session").json()
    initial = session["initial"]
    assert initial["document"]["name"] == "Dragon neck"
    assert initial["project"] is None and initial["complete"]
    assert len(initial["connections"]) == 5
    assert session["limits"]["json_bytes"] > 0


def test_check_answers_regions_and_feasibility(client, two_parts):
    view = client.post("/api/check", json={"document": two_parts()}).json()
    assert view["complete"] and view["unconnected"] == []
    [connection] = view["connections"]
    assert connection["feasibility"]["state"] == "ok" and connection["feasibility"]["connector"] == "pin"
    # the default region is where the two parts overlap: x from 80 to 100
    [ring] = connection["regions"]["parent"]
    xs = [x for x, _ in ring]
    assert min(xs) == pytest.approx(80) and max(xs) == pytest.approx(100)
    assert connection["regions"]["default_parent"] and connection["regions"]["default_child"]


def test_a_region_off_its_part_is_red_with_the_reason_build_gives(client, two_parts):
    """While drawing, a region that misses its part marks its connection red, in the words chacra design uses."""
    document = two_parts()
    document["connections"][0]["child_region"] = [[240, 20], [260, 20], [260, 40], [240, 40]]
    feasibility = client.post("/api/check", json={"document": document}).json()["connections"][0]["feasibility"]
    assert (feasibility["state"], feasibility["feasible"]) == ("fail", False)
    assert feasibility["message"] == ("body -> arm: the child region lies 40.0 mm outside 'arm'; draw it over the "
                                      "part (in its sketch frame), where the connector may attach")


def test_an_unposed_connection_is_neither_green_nor_red(client, two_parts):
    view = client.post("/api/check", json={"document": two_parts(posed=False)}).json()
    assert view["connections"][0]["feasibility"]["state"] == "unposed"


def test_an_infeasible_pose_says_why(client, two_parts):
    document = two_parts()
    document["poses"]["b"]["arm"] = {"rotation_deg": 70, "translation": [400, -300]}
    feasibility = client.post("/api/check", json={"document": document}).json()["connections"][0]["feasibility"]
    assert feasibility["state"] == "fail" and not feasibility["feasible"]
    assert feasibility["reason"].startswith("no connector reaches pose b")
    assert feasibility["hint"]


def test_loose_parts_are_checked_too(client, two_parts):
    document = two_parts()
    document["components"].append({"id": "loose", "outline": [[300, 0], [340, 0], [340, 30]]})
    view = client.post("/api/check", json={"document": document}).json()
    assert view["unconnected"] == ["loose"] and not view["complete"]
    assert view["document"]["components"][-1]["id"] == "loose"


def test_check_refuses_invalid_documents_with_the_readers_message(client, two_parts, one_line_error):
    document = two_parts()
    document["components"][1]["outline"] = [[0, 0], [10, 10], [10, 0], [0, 10]]
    body = one_line_error(client.post("/api/check", json={"document": document, "source": "arm.chacra.json"}), 400,
                          "arm.chacra.json: components[1].outline: polygon intersects itself")
    assert body["kind"] == "format" and body["path"] == "components[1].outline"
    document = two_parts()
    document["connections"][0]["child"] = "nobody"
    one_line_error(client.post("/api/check", json={"document": document}), 400, "connections[0].child: unknown component 'nobody'")
    document = two_parts()
    document["units"] = "inch"
    one_line_error(client.post("/api/check", json={"document": document}), 400, "units: only 'mm' is supported")
    one_line_error(client.post("/api/check", json={"document": "text"}), 400, "request: document")
    one_line_error(client.post("/api/check", json={}), 400, "missing key 'document'")


def test_too_many_parts_are_refused(client, two_parts, one_line_error):
    document = two_parts()
    document["components"] = [{"id": f"p{i}", "outline": [[i, 0], [i + 1, 0], [i, 1]]} for i in range(201)]
    one_line_error(client.post("/api/check", json={"document": document}), 400, "too many parts")


def test_examples(client):
    gallery = client.get("/api/examples").json()
    names = [item["name"] for item in gallery]
    assert "dragon-neck" in names and "excavator" in names
    for item in gallery:
        parse_character(json.dumps(item["document"]))
        assert item["parts"] == len(item["document"]["components"]) and item["description"]
    view = client.get("/api/examples/excavator").json()
    assert view["document"]["name"] == "Excavator"
    assert client.get("/api/examples/unicorn").status_code == 400


def test_build_designs_simulates_and_reports(client):
    document = client.get("/api/examples/dragon-neck").json()["document"]
    result = client.post("/api/build", json={"document": document, "options": {"alpha": 35, "seed": 0}}).json()
    mechanism = parse_mechanism(json.dumps(result["mechanism"]))
    assert mechanism.character == "Dragon neck"
    report = result["report"]
    assert report["verification"]["ok"] and len(report["connections"]) == 5
    for connection in report["connections"]:
        assert connection["connector"] in ("pin", "parallel", "cross")
        assert connection["smallest_transmission_deg"] >= 25
        assert "moment_arm_mm" in connection and isinstance(connection["warnings"], list)
    scene = result["scene"]
    assert scene["motion"]["steps"] == 360
    roles = {body["role"] for body in scene["bodies"]}
    assert {"component", "crank", "trimmer"} <= roles
    assert all(len(scene["motion"]["poses"][body["id"]]) == 360 for body in scene["bodies"])
    assert any(pin["motor"] for body in scene["bodies"] for pin in body["pins"])
    assert {entry["label"] for entry in scene["legend"]} >= {"character part", "crank", "motor"}


def test_build_options_are_checked_like_the_cli(client, two_parts, one_line_error):
    one_line_error(client.post("/api/build", json={"document": two_parts(), "options": {"alpha": 95}}), 400,
                   "options: alpha: must be from 20° to 50°, got 95")
    one_line_error(client.post("/api/build", json={"document": two_parts(), "options": {"seed": -1}}), 400, "seed")


def test_build_refuses_unconnected_and_unbuildable_characters(client, two_parts, one_line_error):
    document = two_parts()
    document["components"].append({"id": "loose", "outline": [[300, 0], [340, 0], [340, 30]]})
    one_line_error(client.post("/api/build", json={"document": document}), 400, "not every part is connected yet (loose)")
    document = two_parts()
    document["poses"]["b"]["arm"] = {"rotation_deg": 70, "translation": [400, -300]}
    body = one_line_error(client.post("/api/build", json={"document": document}), 422, "connection body -> arm: ")
    assert body["kind"] == "design" and body["parent"] == "body" and body["child"] == "arm" and body["hint"]
    off = two_parts()  # a region that misses its part: the same sentence as chacra design's, naming the field
    off["connections"][0]["child_region"] = [[240, 20], [260, 20], [260, 40], [240, 40]]
    body = one_line_error(client.post("/api/build", json={"document": off}), 400,
                          "connections[0].child_region: the region lies 40.0 mm outside 'arm': draw it over the part "
                          "(in its sketch frame), where the connector may attach")
    assert body["kind"] == "format" and body["path"] == "connections[0].child_region"
    metres = two_parts()  # drawn in metres: the units, not a joint, are to blame
    for component in metres["components"]:
        component["outline"] = [[x / 1000.0, y / 1000.0] for x, y in component["outline"]]
    body = one_line_error(client.post("/api/build", json={"document": metres}), 400,
                          "components: the largest part, ")
    assert "lengths are in millimetres" in body["error"] and body["kind"] == "format"
    single = two_parts()
    single["components"], single["connections"], single["poses"] = single["components"][:1], [], {"a": {}, "b": {}}
    one_line_error(client.post("/api/build", json={"document": single}), 400, "nothing moves yet")


@pytest.fixture(scope="module")
def built_mechanism():
    from chacra.app.designer import build, example_view

    return build(example_view("nodding-bird")["document"])["mechanism"]


def test_simulate(client, built_mechanism, one_line_error):
    scene = client.post("/api/simulate", json={"mechanism": built_mechanism, "steps": 90}).json()
    assert scene["motion"]["steps"] == 90
    one_line_error(client.post("/api/simulate", json={"mechanism": built_mechanism, "steps": 10**6}), 400, "steps")
    broken = dict(built_mechanism, motor={"joint": "nope"})
    one_line_error(client.post("/api/simulate", json={"mechanism": broken}), 400, "<mechanism>: motor.joint")


def test_export_the_mechanism_file(client, built_mechanism):
    response = client.post("/api/export/mechanism", json={"mechanism": built_mechanism})
    assert response.status_code == 200
    assert 'filename="nodding-bird.mechanism.json"' in response.headers["content-disposition"]
    assert parse_mechanism(response.content).character == "Nodding bird"


def test_export_the_animations(client, built_mechanism):
    svg = client.post("/api/export/svg", json={"mechanism": built_mechanism})
    assert svg.status_code == 200 and svg.headers["content-type"].startswith("image/svg+xml")
    assert b"<svg" in svg.content[:400] and b"animateTransform" in svg.content
    gif = client.post("/api/export/gif", json={"mechanism": built_mechanism})
    assert gif.status_code == 200 and gif.content[:6] in (b"GIF89a", b"GIF87a")


def test_export_unknown_kind(client, built_mechanism, one_line_error):
    one_line_error(client.post("/api/export/stl", json={"mechanism": built_mechanism}), 404, "no export named 'stl'")


def test_cut_sheets_without_the_fabrication_module(client, built_mechanism, monkeypatch, one_line_error):
    import builtins

    real_import = builtins.__import__

    def without_export(name, *args, **kwargs):
        if name == "chacra.app.export":
            raise ImportError("not here")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", without_export)
    one_line_error(client.post("/api/export/cutsheets", json={"mechanism": built_mechanism}), 501,
                   "fabrication export is not available")


def test_cut_sheets_zip(client, built_mechanism):
    pytest.importorskip("chacra.app.export")
    # built anyway: the zip whether or not the example passes the fabrication check (test_unbuildable refuses)
    response = client.post("/api/export/cutsheets", json={"mechanism": built_mechanism, "allow_unbuildable": True})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/zip"
    archive = zipfile.ZipFile(io.BytesIO(response.content))
    assert archive.namelist() and archive.testzip() is None


def test_download_and_open_a_character_file(client, two_parts):
    document = two_parts()
    document["components"].append({"id": "loose", "outline": [[300, 0], [340, 0], [340, 30]]})
    response = client.post("/api/download", json={"document": document})
    assert response.status_code == 200
    assert 'filename="arm.chacra.json"' in response.headers["content-disposition"]
    assert [c.id for c in parse_character(response.content).components] == ["body", "arm"]
    opened = client.post("/api/open?name=arm.chacra.json", content=response.content,
                         headers={"content-type": "application/json"}).json()
    assert opened["unconnected"] == ["loose"]


def test_open_refuses_what_the_cli_refuses(client, built_mechanism, one_line_error):
    headers = {"content-type": "application/json"}
    one_line_error(client.post("/api/open?name=m.json", content=json.dumps(built_mechanism), headers=headers), 400,
                   "m.json: format: expected 'chacra-character'")
    one_line_error(client.post("/api/open?name=bad.chacra.json", content=b"{nope", headers=headers), 400,
                   "bad.chacra.json: not valid JSON")
    one_line_error(client.post("/api/open?name=bin.chacra.json", content=b"\xff\xfe", headers=headers), 400, "not UTF-8")


SVG = b"""<svg xmlns="http://www.w3.org/2000/svg" width="200mm" height="100mm" viewBox="0 0 200 100">
  <rect id="body" x="10" y="40" width="80" height="40" fill="#f0c05a"/>
  <circle id="head" cx="120" cy="30" r="20" style="fill:#5aa469"/>
  <path d="M 0 0 L 10 10"/>
  <path id="bowtie" d="M 150 10 L 190 50 L 190 10 L 150 50 Z"/>
</svg>"""


def test_svg_import_makes_a_part_of_each_closed_shape(client):
    response = client.post("/api/import/svg?name=drawing.svg", content=SVG, headers={"content-type": "image/svg+xml"})
    result = response.json()
    parts = {c["id"]: c for c in result["components"]}
    assert set(parts) == {"body", "head"}
    assert parts["body"]["color"] == "#f0c05a"
    xs = [x for x, _ in parts["body"]["outline"]]
    ys = [y for _, y in parts["body"]["outline"]]
    assert max(xs) - min(xs) == pytest.approx(80, abs=0.01) and max(ys) - min(ys) == pytest.approx(40, abs=0.01)
    # y points up: the body (lower in the drawing) is below the head
    assert max(ys) < max(y for _, y in parts["head"]["outline"])
    assert 8 <= len(parts["head"]["outline"]) <= 200
    assert any("bowtie" in note and "intersects itself" in note for note in result["notes"])
    assert any("open path" in note for note in result["notes"])


def test_svg_import_refuses_what_it_cannot_read(client, one_line_error):
    headers = {"content-type": "image/svg+xml"}
    one_line_error(client.post("/api/import/svg?name=x.svg", content=b"hello", headers=headers), 400, "x.svg: not an SVG file")
    bomb = b'<?xml version="1.0"?><!DOCTYPE s [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;">]><svg xmlns="http://www.w3.org/2000/svg">&b;</svg>'
    one_line_error(client.post("/api/import/svg?name=x.svg", content=bomb, headers=headers), 400, "entity")
    empty = b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 L 10 10"/></svg>'
    one_line_error(client.post("/api/import/svg?name=x.svg", content=empty, headers=headers), 400, "no closed shape")


def test_brushing_a_region(client, two_parts, one_line_error):
    document = two_parts()
    stroke = [[150, 30], [190, 30]]
    view = client.post("/api/brush", json={"document": document, "parent": "body", "child": "arm", "side": "child",
                                           "stroke": stroke, "radius": 5}).json()
    region = view["document"]["connections"][0]["child_region"]
    xs, ys = [x for x, _ in region], [y for _, y in region]
    assert 144 < min(xs) < 146 and 194 < max(xs) < 196 and min(ys) >= 25 - 1e-6 and max(ys) <= 35 + 1e-6
    assert not view["connections"][0]["regions"]["default_child"]
    # brushing outside the part is clipped to it; erasing it all goes back to the default region
    erased = client.post("/api/brush", json={"document": view["document"], "parent": "body", "child": "arm",
                                             "side": "child", "stroke": stroke, "radius": 30, "erase": True}).json()
    assert "child_region" not in erased["document"]["connections"][0]
    one_line_error(client.post("/api/brush", json={"document": document, "parent": "body", "child": "arm", "side": "x",
                                                   "stroke": stroke, "radius": 5}), 400, "side")
    one_line_error(client.post("/api/brush", json={"document": document, "parent": "arm", "child": "body", "side": "child",
                                                   "stroke": stroke, "radius": 5}), 400, "no connection arm -> body")
    one_line_error(client.post("/api/brush", json={"document": document, "parent": "body", "child": "arm", "side": "child",
                                                   "stroke": [[1, "x"]], "radius": 5}), 400, "stroke[0]")
