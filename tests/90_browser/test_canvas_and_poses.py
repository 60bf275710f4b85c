"""Issue 13, items 5 and 6: handles never drift out of reach (auto-pan, Fit with a margin, no text selected);
pose B in the parent's terms, and Back to pose A keeps a part on its parent."""


import pytest


def open_excavator_pose(tab):
    tab.open()
    tab.page.click("#open-gallery")
    tab.page.click("#gallery [data-example=excavator]")
    tab.page.wait_for_function("window.chacra.store.doc.name === 'Excavator'")
    tab.page.click(".stage[data-stage=pose]")
    settled(tab)


def settled(tab, part="cab"):
    """Wait until the view stops moving (the stage's panels laid out and the view fitted): on a busy machine it
    may still move after the click, which a test measuring the view's own panning would take for its pan."""
    last = None
    for _ in range(50):
        tab.page.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        point = tab.part_point(part)
        if point == last:
            return
        last = point
        tab.page.wait_for_timeout(50)


def relative_turn(doc, child, parent):
    b, a = doc["poses"]["b"], doc["poses"]["a"]
    def rot(poses, part):
        return poses.get(part, {"rotation_deg": 0})["rotation_deg"]

    turn = (rot(b, child) - rot(b, parent)) - (rot(a, child) - rot(a, parent))
    return (turn + 180) % 360 - 180


def test_pose_b_is_shown_relative_to_the_parent_and_back_to_a_keeps_it_attached(tab):
    open_excavator_pose(tab)
    tab.page.mouse.click(*tab.part_point("bucket"))
    tab.page.wait_for_selector("#pose-inspector")
    assert tab.page.inner_text("#pose-frame") == "relative to stick, from pose A"
    doc = tab.js("window.chacra.store.doc")
    shown = float(tab.page.input_value("[data-pose-field=r]"))
    assert shown == pytest.approx(relative_turn(doc, "bucket", "stick"), abs=0.01)
    assert shown != pytest.approx(doc["poses"]["b"]["bucket"]["rotation_deg"], abs=0.5)  # not the world angle
    assert not tab.page.is_visible("#pose-world")
    tab.page.hover("#pose-inspector")
    assert tab.page.inner_text("#pose-world").startswith("in the world: turned")

    # type a turn relative to the parent: the parent stays, the bucket turns that far from its pose A
    tab.page.click("[data-pose-field=r]", click_count=3)
    tab.page.keyboard.type("20")
    tab.page.keyboard.press("Enter")
    tab.page.wait_for_function("window.chacra.store.undoStack.at(-1)?.label === 'set pose B of bucket'")
    tab.wait_idle()
    assert tab.page.input_value("[data-pose-field=r]") == "20"
    after = tab.js("window.chacra.store.doc")
    assert after["poses"]["b"]["stick"] == doc["poses"]["b"]["stick"]
    assert relative_turn(after, "bucket", "stick") == pytest.approx(20, abs=0.01)

    # Back to pose A: still on the stick (not posed, not torn off); so are the stick's children when it goes back
    tab.page.click("#pose-inspector [data-action=reset-pose]")
    tab.page.wait_for_selector("#badges [data-conn='stick->bucket'][data-state=unposed]")
    assert [tab.page.input_value(f"[data-pose-field={k}]") for k in "rxy"] == ["0", "0", "0"]
    tab.page.keyboard.press("Control+z")
    tab.page.wait_for_selector("#badges [data-conn='stick->bucket']:not([data-state=unposed])")
    bucket = tab.page.get_attribute("#badges [data-conn='stick->bucket']", "data-state")
    tab.page.mouse.click(*tab.part_point("stick"))
    tab.page.wait_for_function("document.querySelector('#pose-inspector h3').textContent.includes('stick')")
    tab.page.click("#pose-inspector [data-action=reset-pose]")
    tab.page.wait_for_selector("#badges [data-conn='boom->stick'][data-state=unposed]")
    # the child followed its parent: its own joint is as it was
    assert tab.page.get_attribute("#badges [data-conn='stick->bucket']", "data-state") == bucket
    tab.shot("13-6-back-to-pose-a")


def test_dragging_near_the_edge_pans_slowly_stops_when_the_pointer_stops_and_selects_no_text(tab):
    open_excavator_pose(tab)
    start = tab.part_point("bucket")
    cab_before = tab.part_point("cab")
    box = tab.page.locator("#canvas").bounding_box()
    mouse = tab.page.mouse
    mouse.move(*start)
    mouse.down()
    edge = (box["x"] + box["width"] - 6, box["y"] + box["height"] / 2)
    mouse.move(*edge, steps=12)
    for step in range(30):  # moving along the edge pans the view towards it, a little
        mouse.move(edge[0], edge[1] + (step % 2) * 4)
        tab.page.wait_for_timeout(16)
    edge = (edge[0], edge[1] + 4 * (29 % 2))
    cab_during = tab.part_point("cab")
    panned = cab_before[0] - cab_during[0]
    assert 5 < panned <= 300  # the fixed root is drawn further left: the view moved, slowly and bounded
    # held still at the edge for a second (the trial's runaway: 485 px/s): the view stays
    offset = tab.js("[window.chacra.viewport.ox, window.chacra.viewport.oy]")
    tab.page.wait_for_timeout(1000)
    assert tab.js("[window.chacra.viewport.ox, window.chacra.viewport.oy]") == offset
    # the dragged part stays under the pointer
    under = tab.page.evaluate(f"document.elementsFromPoint({edge[0]}, {edge[1]}).map(n => n.dataset?.part).filter(Boolean)")
    assert "bucket" in under
    tab.shot("edge-drag-held")
    # however long the drag goes on along the edge, the view pans at most 300 px
    for step in range(200):
        mouse.move(edge[0] + (step % 2), edge[1])
    assert cab_before[0] - tab.part_point("cab")[0] <= 300 + 1
    # up into the hint bar and the top bar: no text of the page is selected
    mouse.move(box["x"] + box["width"] / 2, box["y"] - 30, steps=8)
    mouse.up()
    tab.wait_idle()
    assert tab.js("window.getSelection().toString()") == ""
    assert tab.page.eval_on_selector(".hint", "n => getComputedStyle(n).userSelect") == "none"
    moved = tab.js("window.chacra.store.doc.poses.b.bucket.translation")
    assert moved is not None


def test_fit_keeps_the_handles_inside_with_a_margin(tab):
    open_excavator_pose(tab)
    for _ in range(8):
        tab.page.keyboard.press("+")
    tab.page.locator("#canvas").focus()
    tab.page.keyboard.press("f")
    tab.page.mouse.click(*tab.part_point("bucket"))
    tab.wait_idle()
    tab.page.wait_for_timeout(200)
    canvas = tab.page.locator("#canvas").bounding_box()
    handle = tab.page.locator("[data-handle=rotate]").bounding_box()
    assert handle["x"] >= canvas["x"] + 10 and handle["y"] >= canvas["y"] + 10
    assert handle["x"] + handle["width"] <= canvas["x"] + canvas["width"] - 10
    assert handle["y"] + handle["height"] <= canvas["y"] + canvas["height"] - 10
    # nothing is drawn over the handle (a joint's badge sat on it)
    centre = (handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2)
    on_top = tab.page.evaluate(f"document.elementFromPoint({centre[0]}, {centre[1]}).getAttribute('class')")
    assert on_top in ("rotate-handle", "rotate-glyph")
    for badge in tab.page.locator("#badges .badge rect").all():
        b = badge.bounding_box()
        assert canvas["y"] <= b["y"] and b["y"] + b["height"] <= canvas["y"] + canvas["height"]
    tab.shot("13-5-fit-with-handles")
