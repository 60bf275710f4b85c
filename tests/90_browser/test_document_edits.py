"""The page's document edits (static/js/doc.js), run in the browser and checked with the command line's reader.

Each edit keeps the document a valid character draft, and the edits that reshape the tree (connect, make
root, delete) keep the motion of every part relative to its neighbours: what the person posed stays posed.
"""

import json

import numpy as np
import pytest

from chacra.app.designer.drafts import parse_draft
from chacra.geometry import Transform

SCRIPT = """async () => {
  const D = await import('/static/js/doc.js');
  const g = await import('/static/js/geometry.js');
  const out = {};
  const doc = D.emptyDocument('Chain');
  const a = D.addPart(doc, [[0, 0], [100, 0], [100, 60], [0, 60]]);
  const b = D.addPart(doc, [[80, 20], [200, 20], [200, 40], [80, 40]]);
  const c = D.addPart(doc, [[180, 20], [260, 20], [260, 40], [180, 40]]);
  out.connectRootSecond = D.connect(doc, b, a);          // the root clicked second is still the parent
  out.connectChain = D.connect(doc, b, c);
  D.movePose(doc, b, 'b', g.rotationAbout([90, 30], 25));  // b turns, c follows
  D.movePose(doc, c, 'b', g.rotationAbout(g.apply(D.pose(doc, c, 'b'), [190, 30]), -15));
  out.posed = D.clone(doc);
  const sketched = D.clone(doc);
  D.moveSketch(sketched, b, g.compose(g.translation(5, -3), g.rotationAbout([90, 30], 10)));
  out.sketchMoved = sketched;
  const rooted = D.clone(doc);
  D.setRoot(rooted, c);
  out.rooted = rooted;
  const deleted = D.clone(doc);
  D.deletePart(deleted, a);
  out.deleted = deleted;
  const renamed = D.clone(doc);
  D.rename(renamed, b, 'upper');
  out.renamed = renamed;
  const reset = D.clone(doc);
  D.resetPoseB(reset, b);
  out.reset = reset;
  const reparented = D.clone(doc);
  out.reparent = D.connect(reparented, a, c);            // c moves over from b to a
  out.reparented = reparented;
  return JSON.stringify(out);
}"""


def transform(document, part, pose):
    t = document["poses"][pose].get(part)
    return Transform(t["rotation_deg"], tuple(t["translation"])) if t else Transform()


def relative(document, parent, child, pose):
    return transform(document, parent, pose).inverse().compose(transform(document, child, pose))


def motion(document, parent, child):
    """The child's motion from pose a to pose b, seen from its parent."""
    return relative(document, parent, child, "b").compose(relative(document, parent, child, "a").inverse())


def same(t1, t2):
    return t1.is_close(t2, 1e-3)


@pytest.fixture(scope="module")
def edits(browser, designer):
    context = browser.new_context(bypass_csp=True)
    page = context.new_page()
    page.goto(designer.url)
    page.wait_for_selector("body[data-ready=true]")
    result = json.loads(page.evaluate(SCRIPT))
    context.close()
    return result


def test_connect_puts_the_root_first(edits):
    assert edits["connectRootSecond"] == ["part-1", "part-2"]
    assert edits["connectChain"] == ["part-2", "part-3"]
    assert parse_draft(edits["posed"]).complete


def rotation_about(pivot, degrees):
    turned = Transform(degrees, (0.0, 0.0)).apply(np.asarray(pivot, dtype=float))
    return Transform(degrees, (pivot[0] - turned[0], pivot[1] - turned[1]))


def test_moving_the_sketch_moves_the_part_in_both_poses(edits):
    before, after = edits["posed"], edits["sketchMoved"]
    assert parse_draft(after).complete
    moved = Transform(0, (5, -3)).compose(rotation_about((90, 30), 10))
    outline_before = np.asarray(before["components"][1]["outline"])
    outline_after = np.asarray(after["components"][1]["outline"])
    assert np.allclose(outline_after, moved.apply(outline_before), atol=2e-3)  # pose a: the sketch itself
    b_before = transform(before, "part-2", "b").apply(outline_before)
    b_after = transform(after, "part-2", "b").apply(outline_after)
    assert np.allclose(b_after, moved.apply(b_before), atol=2e-3)  # pose b moved along
    assert same(transform(after, "part-3", "b"), transform(before, "part-3", "b"))  # its child did not move


def test_a_new_root_turns_the_path_round_and_keeps_every_motion(edits):
    before, after = edits["posed"], edits["rooted"]
    assert after["root"] == "part-3"
    assert sorted((c["parent"], c["child"]) for c in after["connections"]) == [("part-2", "part-1"), ("part-3", "part-2")]
    assert parse_draft(after).complete  # the new root is fixed: its pose b is its pose a
    assert same(transform(after, "part-3", "a"), transform(after, "part-3", "b"))
    for parent, child in [("part-1", "part-2"), ("part-2", "part-3")]:
        # the relative pose of each pair in each pose is unchanged
        for pose in ("a", "b"):
            assert same(relative(before, parent, child, pose), relative(after, parent, child, pose))


def test_deleting_the_root_hands_over_to_its_child(edits):
    after = edits["deleted"]
    assert after["root"] == "part-2" and [c["id"] for c in after["components"]] == ["part-2", "part-3"]
    assert parse_draft(after).complete
    assert same(relative(edits["posed"], "part-2", "part-3", "b"), relative(after, "part-2", "part-3", "b"))


def test_rename_reset_and_reparent(edits):
    renamed = edits["renamed"]
    assert renamed["connections"] == [{"parent": "part-1", "child": "upper"}, {"parent": "upper", "child": "part-3"}]
    assert "upper" in renamed["poses"]["b"] and parse_draft(renamed).complete
    reset = edits["reset"]
    assert "part-2" not in reset["poses"]["b"]  # back in pose a
    assert same(relative(reset, "part-2", "part-3", "b"), relative(edits["posed"], "part-2", "part-3", "b"))  # c followed
    assert edits["reparent"] == ["part-1", "part-3"]
    assert sorted((c["parent"], c["child"]) for c in edits["reparented"]["connections"]) == [("part-1", "part-2"), ("part-1", "part-3")]
    assert parse_draft(edits["reparented"]).complete
