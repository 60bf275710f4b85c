"""Issue 13, item 7 and the minor points: old errors clear, long messages are whole, the empty-state text goes
when drawing starts, the status names the part drawn, a reload keeps the step and the undo history, and the
top bar fits at 1024x700."""

SAVED = ("window.chacra.project && !window.chacra.autosave.dirty && !window.chacra.autosave.saving "
         "&& !window.chacra.autosave.conflict && window.chacra.store.pending === 0")

SQUARE = [(300, 300), (450, 300), (450, 420), (300, 420)]


def test_old_errors_clear_and_long_messages_are_shown_whole(tab):
    tab.open()
    tab.new_character()
    tab.page.click(".tool[data-tool=freehand]")
    tab.stroke([(300, 300), (303, 302), (305, 300)])
    assert tab.page.get_attribute("#status", "data-kind") == "error"
    assert "too small to be a part" in tab.status()
    tab.click_polygon(SQUARE)
    assert tab.page.get_attribute("#status", "data-kind") != "error"
    assert tab.status().startswith("Drew part-1, the root")

    # a long message (a build refused) is shown whole, on two lines if need be: never cut with an ellipsis
    tab.click_polygon([(500, 300), (700, 300), (700, 330), (500, 330)])
    tab.page.click(".stage[data-stage=build]")
    tab.page.keyboard.press("Control+Enter")
    tab.page.wait_for_function("document.querySelector('#status').dataset.kind === 'error'")
    message = tab.page.locator("#status .msg")
    assert message.inner_text() == tab.page.get_attribute("#status", "title")
    assert len(message.inner_text()) > 80
    assert tab.js("(() => { const m = document.querySelector('#status .msg'); return m.scrollWidth <= m.clientWidth + 1; })()")
    assert tab.page.eval_on_selector("#status .msg", "m => getComputedStyle(m).textOverflow") != "ellipsis"
    tab.page.click(".stage[data-stage=sketch]")  # another step: the old error goes
    assert tab.page.get_attribute("#status", "data-kind") != "error"


def test_the_empty_state_goes_when_drawing_starts_and_the_status_names_each_part(tab):
    tab.open()
    tab.new_character()
    assert tab.page.is_visible("#empty-state")
    tab.page.click(".tool[data-tool=polygon]")
    tab.click_canvas(300, 300)
    assert not tab.page.is_visible("#empty-state")  # not over the first corners
    tab.page.keyboard.press("Escape")
    tab.click_polygon(SQUARE)
    tab.page.click("#part-name", click_count=3)
    tab.page.keyboard.type("body")
    tab.page.keyboard.press("Enter")
    tab.page.wait_for_function("window.chacra.store.doc.components[0].id === 'body'")
    tab.click_polygon([(500, 300), (700, 300), (700, 330), (500, 330)])
    assert tab.status().startswith("Drew part-2 ")
    assert tab.page.input_value("#part-name") == "part-2"


def test_a_reload_keeps_the_step_and_the_undo_history(tab):
    tab.open()
    tab.page.click(".stage[data-stage=pose]")
    before = tab.js("window.chacra.store.doc.poses.b.bucket")
    start = tab.part_point("bucket")
    tab.page.mouse.click(*start)
    mouse = tab.page.mouse
    mouse.move(*start)
    mouse.down()
    mouse.move(start[0] + 30, start[1] + 20, steps=8)
    mouse.up()
    tab.wait_idle()
    moved = tab.js("window.chacra.store.doc.poses.b.bucket")
    assert moved != before
    tab.page.wait_for_function(SAVED)
    tab.page.wait_for_timeout(400)
    tab.page.reload()
    tab.page.wait_for_selector("body[data-ready=true]")
    assert tab.page.get_attribute(".stage.active", "data-stage") == "pose"
    assert not tab.page.is_disabled("#undo")
    tab.page.locator("#canvas").focus()
    tab.page.keyboard.press("Control+z")
    tab.wait_idle()
    assert tab.js("window.chacra.store.doc.poses.b.bucket") == before


def test_the_top_bar_fits_at_1024x700(new_tab):
    tab = new_tab(1024, 700)
    tab.open()
    for selector in ("#open-help", "#doc-name", "#export-menu", ".stage[data-stage=build]"):
        box = tab.page.locator(selector).bounding_box()
        assert box["x"] >= 0 and box["x"] + box["width"] <= 1024, selector
    assert tab.page.locator("#doc-name").bounding_box()["width"] >= 90
    assert tab.page.input_value("#doc-name") == "Excavator"
    tab.page.click("#open-help")
    tab.page.wait_for_selector("#help")
