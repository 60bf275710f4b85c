"""End to end, with the mouse, as a person would: sketch, connect, pose, build, play, export; gallery; undo."""

import json
import math

import pytest

from chacra.formats import parse_character, parse_mechanism
from support.browser import wait_built

#: the page has saved its last edit into the projects folder
SAVED = ("window.chacra.project && !window.chacra.autosave.dirty && !window.chacra.autosave.saving "
         "&& !window.chacra.autosave.conflict && window.chacra.store.pending === 0")

BODY = [(200, 450), (420, 450), (420, 300), (200, 300)]
ARM_CENTRE, ARM_RADII = (480, 330), (110, 28)


def arm_stroke():
    cx, cy = ARM_CENTRE
    rx, ry = ARM_RADII
    return [(cx + rx * math.cos(2 * math.pi * i / 64), cy + ry * math.sin(2 * math.pi * i / 64)) for i in range(65)]


def draw_two_parts(tab, shots=True):
    tab.new_character()
    if shots:
        tab.shot("01-empty")
    tab.click_polygon(BODY)
    tab.page.click(".tool[data-tool=freehand]")
    tab.stroke(arm_stroke())
    tab.page.wait_for_function("window.chacra.store.doc.components.length === 2")
    tab.wait_idle()
    assert tab.parts() == ["part-1", "part-2"]
    if shots:
        tab.shot("02-sketched")


def connect_them(tab):
    tab.page.click(".stage[data-stage=connect]")
    tab.click_canvas(260, 400)
    tab.click_canvas(560, 330)
    tab.page.wait_for_function("window.chacra.store.doc.connections.length === 1")
    tab.wait_idle()


def badge(tab):
    return tab.page.locator("#badges [data-conn='part-1->part-2']")


def test_sketch_connect_pose_build_play_export(tab, tmp_path):
    tab.open()
    draw_two_parts(tab)
    outline = tab.js("window.chacra.store.doc.components[1].outline")
    assert 6 <= len(outline) <= 30  # the freehand stroke was simplified, not 65 points

    connect_them(tab)
    assert tab.js("window.chacra.store.doc.connections") == [{"parent": "part-1", "child": "part-2"}]
    assert tab.page.locator("#layer-regions .region.parent").count() >= 1  # the default region is shown
    tab.shot("03-connected")

    tab.page.click(".stage[data-stage=pose]")
    tab.click_canvas(560, 330)
    assert badge(tab).get_attribute("data-state") == "unposed"
    handle = tab.page.locator("[data-handle=rotate]").bounding_box()
    hx, hy = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
    mouse = tab.page.mouse
    mouse.move(hx, hy)
    mouse.down()
    for i in range(1, 25):
        mouse.move(hx - 2 * i, hy - 5 * i)
    tab.page.wait_for_selector("#badges [data-conn='part-1->part-2'][data-state=ok]")  # green while dragging
    tab.shot("04-posing-live")
    mouse.up()
    tab.wait_idle()
    assert badge(tab).get_attribute("data-state") == "ok"
    assert "pin" in badge(tab).text_content()
    assert tab.js("window.chacra.store.doc.poses.b['part-2'].rotation_deg") > 10
    assert tab.js("window.chacra.metrics.feedback.length") > 0
    tab.shot("05-posed")

    tab.page.click("#build")
    wait_built(tab)
    tab.page.wait_for_selector("#player.playing")
    first = tab.page.inner_text("#motor-angle")
    tab.page.wait_for_function(f"document.querySelector('#motor-angle').textContent !== {json.dumps(first)}")
    assert tab.page.locator("#layer-mechanism [data-role=crank]").count() >= 1
    assert tab.page.locator("#report .report-item").count() == 1
    tab.shot("06-built-playing")

    tab.page.keyboard.press("Space")  # pause
    tab.page.wait_for_selector("#player:not(.playing)")
    slider = tab.page.locator("#scrub").bounding_box()
    tab.page.mouse.click(slider["x"] + slider["width"] * 0.5, slider["y"] + slider["height"] / 2)
    angle = int(tab.page.inner_text("#motor-angle").split()[1].rstrip("°"))
    assert 150 <= angle <= 210
    tab.shot("07-scrubbed")

    with tab.page.expect_download() as download:
        tab.page.click("#export-menu .menu-button")
        tab.page.click("#export-menu [data-export=mechanism]")
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    assert path.name.endswith(".mechanism.json")
    mechanism = parse_mechanism(path.read_bytes())
    assert mechanism.ground == "part-1"
    assert {b.id for b in mechanism.components} == {"part-1", "part-2"}
    assert any(b.role == "crank" for b in mechanism.bodies) and mechanism.motor

    with tab.page.expect_download() as download:
        tab.page.click("#report ~ .card [data-export=svg]")
    svg = tmp_path / download.value.suggested_filename
    download.value.save_as(svg)
    assert svg.read_bytes().lstrip().startswith(b"<") and b"animateTransform" in svg.read_bytes()
    tab.shot("08-exported")


def test_an_infeasible_pose_shows_its_reason_and_undo_takes_it_back(tab):
    tab.open()
    draw_two_parts(tab, shots=False)
    connect_them(tab)
    tab.page.click(".stage[data-stage=pose]")
    tab.drag((560, 330), (820, 160), steps=15)  # slide the arm far away, without turning it
    tab.page.wait_for_selector("#badges [data-conn='part-1->part-2'][data-state=fail]")
    reason = tab.page.locator("#connections li[data-conn='part-1->part-2'] .conn-reason")
    assert "no connector reaches pose b" in reason.inner_text()
    assert "enlarge the regions or bring pose b closer" in reason.inner_text()
    tab.shot("09-infeasible-reason")

    tab.page.click("#build")
    tab.page.wait_for_selector("#build-error")
    assert "connection part-1 -> part-2" in tab.status() or "part-1 → part-2" in tab.page.inner_text("#build-error")
    tab.shot("10-build-failed")

    tab.page.click(".stage[data-stage=pose]")
    tab.page.keyboard.press("Control+z")
    tab.page.wait_for_selector("#badges [data-conn='part-1->part-2'][data-state=unposed]")
    tab.page.keyboard.press("Control+Shift+z")
    tab.page.wait_for_selector("#badges [data-conn='part-1->part-2'][data-state=fail]")


def test_undo_and_redo_every_edit(tab):
    tab.open()
    tab.new_character()
    tab.click_polygon([(300, 300), (450, 300), (450, 420), (300, 420)])
    tab.page.click(".tool[data-tool=select]")
    start = tab.js("window.chacra.store.doc.components[0].outline[0]")
    tab.drag((370, 360), (470, 260))
    moved = tab.js("window.chacra.store.doc.components[0].outline[0]")
    assert moved[0] == pytest.approx(start[0] + 50, abs=1) and moved[1] == pytest.approx(start[1] + 50, abs=1)
    # rename and recolour from the panel
    tab.page.fill("#part-name", "body")
    tab.page.keyboard.press("Enter")
    tab.page.wait_for_function("window.chacra.store.doc.components[0].id === 'body'")
    tab.shot("11-edited")
    history = []
    for _ in range(3):
        tab.page.click("#undo")
        tab.wait_idle()
        history.append((tab.parts(), tab.js("window.chacra.store.doc.components.length && window.chacra.store.doc.components[0].outline[0]")))
    assert history[0][0] == ["part-1"] and history[0][1] == moved
    assert history[1][1] == start
    assert history[2][0] == []
    assert tab.page.is_disabled("#undo")
    for _ in range(3):
        tab.page.keyboard.press("Control+Shift+z")
        tab.wait_idle()
    assert tab.parts() == ["body"] and tab.js("window.chacra.store.doc.components[0].outline[0]") == moved
    # delete with the keyboard, and bring it back
    tab.page.click("#panel li[data-part=body]")
    tab.page.locator("#canvas").focus()
    tab.page.keyboard.press("Delete")
    tab.page.wait_for_function("window.chacra.store.doc.components.length === 0")
    tab.page.keyboard.press("Control+z")
    tab.page.wait_for_function("window.chacra.store.doc.components.length === 1")


def test_open_an_example_from_the_gallery_and_build_it(tab):
    tab.open()
    tab.page.click("#open-gallery")
    tab.page.wait_for_selector("#gallery .gallery-card")
    assert tab.page.locator("#gallery .gallery-card").count() >= 4
    tab.shot("12-gallery")
    tab.page.click("#gallery [data-example=dragon-neck]")
    tab.page.wait_for_function("window.chacra.store.doc.name === 'Dragon neck'")
    assert tab.page.locator("#layer-parts [data-part]").count() == 6
    tab.shot("13-dragon-sketch")
    tab.page.click(".stage[data-stage=pose]")
    assert tab.page.locator("#badges .badge.ok").count() == 5
    tab.shot("14-dragon-pose")
    tab.page.click(".stage[data-stage=build]")  # entering the step builds it
    wait_built(tab)
    tab.page.wait_for_selector("#player.playing")
    assert tab.page.locator("#report .report-item").count() == 5
    tab.shot("15-dragon-built")


def test_an_invalid_edit_shows_the_readers_message(tab):
    tab.open()
    tab.new_character()
    tab.page.click(".tool[data-tool=freehand]")
    # a figure of eight crosses itself: the reader refuses it, the page says why
    eight = [(400 + 150 * math.sin(2 * math.pi * i / 80), 350 + 80 * math.sin(4 * math.pi * i / 80)) for i in range(81)]
    tab.stroke(eight)
    tab.page.wait_for_selector("#status.error")
    assert "polygon intersects itself" in tab.status()
    assert "Traceback" not in tab.status()
    assert tab.parts() == []
    tab.shot("16-invalid-edit")


def test_save_open_and_autosave(tab, tmp_path, new_tab):
    tab.open()
    draw_two_parts(tab, shots=False)
    tab.page.wait_for_function(SAVED)
    project = tab.js("window.chacra.project.name")
    assert (tab.designer.projects / f"{project}.chacra.json").is_file()
    assert f"#project={project}" in tab.page.url

    with tab.page.expect_download() as download:
        tab.page.click("#file-menu .menu-button")
        tab.page.click("#file-menu [data-action=download]")
    saved = tmp_path / download.value.suggested_filename
    download.value.save_as(saved)
    data = saved.read_bytes()
    parse_character(data)  # a valid character file; the loose arm is kept beside it
    assert json.loads(data)["designer"]["unconnected"]["components"][0]["id"] == "part-2"

    # a reload opens the same project
    tab.page.reload()
    tab.page.wait_for_selector("body[data-ready=true]")
    assert tab.parts() == ["part-1", "part-2"]

    # another tab on the same project: the first save wins, the second is told, not overwritten
    other = new_tab().open(f"#project={project}")
    other.page.click(".tool[data-tool=select]")
    other.drag((300, 380), (320, 380))
    other.page.wait_for_function(SAVED)
    tab.page.click(".tool[data-tool=select]")
    tab.drag((300, 380), (300, 330))
    tab.page.wait_for_selector("#saved.conflict")
    assert "was changed in another tab or program" in tab.status()
    tab.shot("17-conflict")
    tab.page.click("#status [data-conflict=copy]")
    tab.page.wait_for_function(SAVED)
    assert tab.js("window.chacra.project.name") != project

    # open the downloaded file back
    with tab.page.expect_file_chooser() as chooser:
        tab.page.click("#file-menu .menu-button")
        tab.page.click("#file-menu [data-action=open-file]")
    chooser.value.set_files(str(saved))

    tab.page.wait_for_function("window.chacra.store.doc.components.length === 2 && window.chacra.project === null")
    assert "loose" not in tab.status()


def test_import_svg_and_trace_an_image(tab, tmp_path):
    tab.open()
    tab.new_character()
    drawing = tmp_path / "puppet.svg"
    drawing.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="160mm" height="90mm" viewBox="0 0 160 90">'
                       '<rect id="torso" x="10" y="20" width="70" height="50" fill="#e58fb1"/>'
                       '<ellipse id="arm" cx="100" cy="40" rx="40" ry="9" fill="#f2b5cb"/></svg>')
    with tab.page.expect_file_chooser() as chooser:
        tab.page.click("#file-menu .menu-button")
        tab.page.click("#file-menu [data-action=import-svg]")
    chooser.value.set_files(str(drawing))
    tab.page.wait_for_function("window.chacra.store.doc.components.length === 2")
    assert tab.parts() == ["torso", "arm"]
    assert tab.js("window.chacra.store.doc.root") == "torso"

    from PIL import Image

    picture = tmp_path / "sketch.png"
    Image.new("RGB", (320, 200), (200, 220, 240)).save(picture)
    with tab.page.expect_file_chooser() as chooser:
        tab.page.click("#file-menu .menu-button")
        tab.page.click("#file-menu [data-action=background]")
    chooser.value.set_files(str(picture))
    tab.page.wait_for_selector("#layer-image image")
    assert tab.page.locator("#bg-opacity").count() == 1
    tab.shot("18-imported-and-tracing")


def test_the_page_works_under_its_content_security_policy(browser, designer):
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    page = context.new_page()
    errors = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.on("console", lambda message: errors.append(message.text) if message.type == "error" else None)
    page.goto(designer.url)
    page.wait_for_selector("body[data-ready=true]")
    page.wait_for_selector("#help")
    page.click("#help-start")
    page.click(".stage[data-stage=pose]")
    page.wait_for_selector("#badges .badge.ok")
    context.close()
    assert errors == []


def test_brush_regions_edit_corners_and_move_around(tab):
    tab.open()
    draw_two_parts(tab, shots=False)
    connect_them(tab)
    # brush where the arm may be joined: its far end
    tab.page.click(".tool[data-tool=brush]")
    tab.stroke([(540, 330), (560, 332), (580, 330)], steps_between=3)
    tab.page.wait_for_function("window.chacra.store.doc.connections[0].child_region !== undefined")
    region = tab.js("window.chacra.store.doc.connections[0].child_region")
    assert min(x for x, _ in region) > 20  # on the arm's far part, not in the default overlap
    assert tab.page.locator("#layer-regions .region.child:not(.default)").count() == 1
    tab.shot("19-brushed-region")
    tab.page.click("#connections [data-action=reset-regions]")
    tab.page.wait_for_function("window.chacra.store.doc.connections[0].child_region === undefined")

    # edit a corner of the body
    tab.page.click(".stage[data-stage=sketch]")
    tab.page.click(".tool[data-tool=vertices]")
    tab.click_canvas(260, 400)
    corner = tab.page.locator("[data-handle=vertex]").first.bounding_box()
    x0, y0 = tab.canvas_origin()
    start = (corner["x"] + corner["width"] / 2 - x0, corner["y"] + corner["height"] / 2 - y0)
    before = tab.js("window.chacra.store.doc.components[0].outline[0]")
    tab.drag(start, (start[0] - 40, start[1] + 30))
    after = tab.js("window.chacra.store.doc.components[0].outline[0]")
    assert after[0] == pytest.approx(before[0] - 20, abs=1.5) and after[1] == pytest.approx(before[1] - 15, abs=1.5)

    # zoom with the wheel, pan with the right button, fit with F, snap with G
    scale = tab.js("window.chacra.viewport.scale")
    tab.page.mouse.move(x0 + 400, y0 + 300)
    tab.page.mouse.wheel(0, -400)
    assert tab.js("window.chacra.viewport.scale") > scale
    ox = tab.js("window.chacra.viewport.ox")
    tab.page.mouse.down(button="right")
    tab.page.mouse.move(x0 + 500, y0 + 300, steps=5)
    tab.page.mouse.up(button="right")
    assert tab.js("window.chacra.viewport.ox") == pytest.approx(ox + 100, abs=2)
    tab.page.locator("#canvas").focus()
    tab.page.keyboard.press("f")
    tab.page.keyboard.press("g")
    assert tab.js("window.chacra.ui.snap") is True
    assert tab.page.locator("#toggle-snap.active").count() == 1
