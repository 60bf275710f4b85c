"""Issue 13, items 1 and 2: the Build options are what gets built; the page's joint check is the build's."""

import json

from support.browser import wait_built

SAVED = ("window.chacra.project && !window.chacra.autosave.dirty && !window.chacra.autosave.saving "
         "&& !window.chacra.autosave.conflict && window.chacra.store.pending === 0")


def type_into(tab, selector, text):
    """Click a field, select what it holds and type over it, as a person does."""
    tab.page.click(selector, click_count=3)
    tab.page.keyboard.type(text)


def builds(tab):
    """The options of every /api/build request the page sends."""
    sent = []
    tab.page.on("request", lambda request: sent.append(json.loads(request.post_data)["options"])
                if request.url.endswith("/api/build") else None)
    return sent


def test_the_build_uses_the_options_typed_and_keeps_them(tab):
    tab.open()
    sent = builds(tab)
    tab.page.click(".stage[data-stage=build]")
    wait_built(tab)
    assert sent[-1]["alpha"] == 35

    # the toolbar's Build
    type_into(tab, "#opt-alpha", "30")
    with tab.page.expect_request("**/api/build") as request:
        tab.page.click("#build")
    assert json.loads(request.value.post_data)["options"]["alpha"] == 30
    wait_built(tab)
    assert tab.page.input_value("#opt-alpha") == "30"  # it does not snap back

    # Ctrl+Enter while still in the field
    type_into(tab, "#opt-alpha", "28")
    with tab.page.expect_request("**/api/build") as request:
        tab.page.keyboard.press("Control+Enter")
    assert json.loads(request.value.post_data)["options"]["alpha"] == 28
    wait_built(tab)

    # the panel's own button
    with tab.page.expect_request("**/api/build") as request:
        tab.page.click("#panel [data-action=build]")
    assert json.loads(request.value.post_data)["options"]["alpha"] == 28
    wait_built(tab)
    assert tab.page.input_value("#opt-alpha") == "28"

    # out of range: refused in the field, with its range, and nothing is built
    count = len(sent)
    type_into(tab, "#opt-alpha", "60")
    tab.page.keyboard.press("Tab")
    error = tab.page.locator("[data-option-error=alpha]")
    assert error.inner_text() == "Safety angle must be from 20° to 50° (not 60)"
    assert tab.page.get_attribute("#opt-alpha", "aria-invalid") == "true"
    tab.page.click("#build")
    tab.page.wait_for_timeout(400)
    assert len(sent) == count
    assert "Safety angle must be from 20° to 50°" in tab.status()
    tab.shot("13-1-option-refused")
    type_into(tab, "#opt-alpha", "45")
    tab.page.keyboard.press("Enter")
    tab.page.wait_for_selector("[data-option-error=alpha]", state="detached")
    tab.wait_idle()

    # undoable like any edit
    tab.page.locator("#canvas").focus()
    tab.page.keyboard.press("Control+z")
    tab.page.wait_for_function("document.querySelector('#opt-alpha').value === '28'")

    # saved with the document and read back
    tab.page.wait_for_function(SAVED)
    tab.page.reload()
    tab.page.wait_for_selector("body[data-ready=true]")
    tab.page.click(".stage[data-stage=build]")
    tab.page.wait_for_selector("#opt-alpha")
    assert tab.page.input_value("#opt-alpha") == "28"


def test_an_unposed_joint_is_flagged_and_build_names_it(tab):
    tab.open()
    tab.page.click("#open-gallery")
    tab.page.click("#gallery [data-example=excavator]")
    tab.page.wait_for_function("window.chacra.store.doc.name === 'Excavator'")
    tab.page.click(".stage[data-stage=pose]")
    tab.page.mouse.click(*tab.part_point("bucket"))
    tab.page.wait_for_selector("#pose-inspector")
    # put the bucket back in pose A with the button: its joint is not posed any more
    tab.page.click("#pose-inspector [data-action=reset-pose]")
    badge = tab.page.locator("#badges [data-conn='stick->bucket']")
    tab.page.wait_for_selector("#badges [data-conn='stick->bucket'][data-state=unposed]")
    assert "not posed" in badge.text_content()
    colour = tab.page.eval_on_selector("#badges [data-conn='stick->bucket'] rect", "r => getComputedStyle(r).fill")
    assert colour not in ("rgb(255, 255, 255)", "rgb(30, 158, 90)")  # neither grey-white nor green
    reason = tab.page.locator("#connections li[data-child=bucket] .conn-reason").inner_text()
    assert "not posed yet: bucket does not move relative to stick" in reason
    assert "--" not in reason
    tab.shot("13-2-unposed-flagged")

    # flagged before Build: the Build step names the joint and does not send a build that would fail
    sent = builds(tab)
    tab.page.click(".stage[data-stage=build]")
    precheck = tab.page.wait_for_selector("#build-precheck")
    assert "Build will refuse this joint: stick → bucket: not posed yet" in precheck.inner_text()
    tab.page.wait_for_timeout(300)
    assert sent == []
    with tab.page.expect_response("**/api/build") as response:
        tab.page.keyboard.press("Control+Enter")
    body = response.value.json()
    assert (body["parent"], body["child"]) == ("stick", "bucket")
    tab.page.wait_for_selector("#build-error")
    assert "stick → bucket" in tab.page.inner_text("#build-error")
    assert "--" not in tab.page.inner_text("#build-error") and "--" not in tab.status()
    # said first in the panel, above the Build options: seen without scrolling
    assert tab.js("document.querySelector('#panel').firstElementChild.id") == "build-result"
    assert tab.page.locator("#build-error").bounding_box()["y"] < 300
    tab.shot("13-2-build-names-the-joint")
    # back in Pose, the joint Build refused is red
    tab.page.click(".stage[data-stage=pose]")
    tab.page.wait_for_selector("#badges [data-conn='stick->bucket'][data-state=fail]")
    assert tab.page.locator("#badges [data-conn='cab->boom'][data-state=ok]").count() == 1


def test_the_hardware_options_are_laid_out_and_checked_in_the_field(new_tab):
    tab = new_tab(1440, 900)
    tab.open()
    sent = builds(tab)
    tab.page.click(".stage[data-stage=build]")
    wait_built(tab)
    for key in ("pin", "hole", "thickness", "alpha_min", "alpha_max"):
        assert tab.page.is_visible(f"#opt-{key}"), key
    for key in ("levers", "allow_unbuildable"):
        assert tab.page.is_visible(f"#build-options input[type=checkbox][data-option={key}]"), key
    assert sent[-1]["pin"] == 3 and sent[-1]["hole"] == 3.2 and sent[-1]["levers"] is True
    # every field inside the panel, none overlapping another
    panel = tab.page.locator("#build-options").bounding_box()
    boxes = [tab.page.locator("#build-options .option").nth(i).bounding_box()
             for i in range(tab.page.locator("#build-options .option").count())]
    for box in boxes:
        assert panel["x"] - 1 <= box["x"] and box["x"] + box["width"] <= panel["x"] + panel["width"] + 1
    for i, a in enumerate(boxes):
        for b in boxes[i + 1:]:
            overlap_x = min(a["x"] + a["width"], b["x"] + b["width"]) - max(a["x"], b["x"])
            overlap_y = min(a["y"] + a["height"], b["y"] + b["height"]) - max(a["y"], b["y"])
            assert overlap_x <= 1 or overlap_y <= 1, (a, b)
    tab.shot("13-1-hardware-options-1440")

    # a pin of 0 mm is refused in the field with its range, and nothing is built
    count = len(sent)
    type_into(tab, "#opt-pin", "0")
    tab.page.keyboard.press("Tab")
    assert tab.page.locator("[data-option-error=pin]").inner_text() == "Pin size must be from 1 mm to 10 mm (not 0)"
    assert tab.page.get_attribute("#opt-pin", "aria-invalid") == "true"
    tab.page.click("#build")
    tab.page.wait_for_timeout(400)
    assert len(sent) == count
    tab.shot("13-1-pin-refused-1440")

    # a pin each in range but no smaller than its hole: Build refuses it in the hole's field, sends nothing
    type_into(tab, "#opt-pin", "5")
    tab.page.keyboard.press("Tab")
    tab.page.click("#build")
    error = tab.page.wait_for_selector("[data-option-error=hole]")
    assert error.inner_text() == "Hole size must be larger than the pin size (5 mm) for the parts to turn (not 3.2)"
    assert tab.page.get_attribute("#opt-hole", "aria-invalid") == "true"
    tab.page.wait_for_timeout(300)
    assert len(sent) == count
    assert "correct it in Build options, then build" in tab.status()
    tab.shot("13-1-hole-clash-1440")
    # changing either of the two takes the clash away
    type_into(tab, "#opt-pin", "3")
    tab.page.keyboard.press("Tab")
    tab.page.wait_for_selector("[data-option-error=hole]", state="detached")

    # a thicker plate and no levers: sent with the next build
    type_into(tab, "#opt-thickness", "6")
    tab.page.keyboard.press("Tab")
    tab.page.click("#build-options input[data-option=levers]")
    with tab.page.expect_request("**/api/build") as request:
        tab.page.click("#build")
    options = json.loads(request.value.post_data)["options"]
    assert (options["pin"], options["thickness"], options["levers"]) == (3, 6, False)
    wait_built(tab)
