"""Issue 10, item 3: a lever is drawn in the designer. In Build, a character part cut otherwise than sketched
shows its outline as cut: the lever's tab in the part's colour, dashed, moving with the part; hovering the part
or the report's lever row tells of it and highlights it."""

import io

import numpy as np
import shapely
from PIL import Image
from support.browser import open_built


def _lever_pin(tab, part="neck2"):
    """The pin that a tab of ``part`` carries farthest beyond its sketch, in the part's frame, and how far (mm)."""
    body = tab.js(f"window.chacra.ui.mechanism.result.scene.bodies.find(b => b.id === {part!r})")
    sketch = shapely.Polygon(body["shape"])
    outside = [w for w in body["cut"]["widened"] if w["outside"]]
    far = max(outside, key=lambda w: sketch.exterior.distance(shapely.Point(w["at"])))
    return far, sketch.exterior.distance(shapely.Point(far["at"]))


def _on_screen(tab, part, point):
    """Where ``point`` of ``part``'s frame is drawn (page pixels), and whether the tab's fill holds it there."""
    return tab.js(f"""(() => {{
      const path = document.querySelector('#layer-mechanism [data-cut="{part}"] .mech-tab');
      const at = new DOMPoint({point[0]}, {point[1]});
      const screen = at.matrixTransform(path.getScreenCTM());
      const hit = document.elementsFromPoint(screen.x, screen.y).includes(path);
      return {{x: screen.x, y: screen.y, fill: path.isPointInFill(at), hit}}; }})()""")


def _pixels(tab, x, y, half=14):
    shot = tab.page.screenshot(clip={"x": x - half, "y": y - half, "width": 2 * half, "height": 2 * half})
    return np.asarray(Image.open(io.BytesIO(shot)).convert("RGB"), dtype=int)


def _tab_changes_pixels(tab, part, x, y):
    """How many pixels around (x, y) the drawn tab changes (shown, then hidden for a moment)."""
    shown = _pixels(tab, x, y)
    tab.js(f"document.querySelector('[data-cut=\"{part}\"]').style.display = 'none'")
    hidden = _pixels(tab, x, y)
    tab.js(f"document.querySelector('[data-cut=\"{part}\"]').style.display = ''")
    return int((np.abs(shown - hidden).sum(axis=2) > 30).sum())


def test_the_dragon_necks_lever_tab_is_drawn_and_moves_with_its_part(tab):
    open_built(tab)
    if tab.page.locator("#player.playing").count():
        tab.page.click("#play")  # pause: pose A
    tab.page.wait_for_selector("#player:not(.playing)")
    tab.page.fill("#scrub", "0")
    tab.page.dispatch_event("#scrub", "input")
    # the parts cut with a boss or a tab are drawn as cut; the lever's part among them
    drawn = tab.page.locator("#layer-mechanism .mech-cut")
    assert drawn.count() >= 2
    cut = tab.page.locator("#layer-mechanism [data-body=neck2] > [data-cut=neck2]")
    assert cut.count() == 1 and cut.locator(".mech-tab").count() == 1 and cut.locator(".mech-cut-edge").count() == 1
    # the tab in the part's colour, the outline as cut dashed
    fill = tab.js("window.chacra.ui.mechanism.result.scene.bodies.find(b => b.id === 'neck2').fill")
    assert cut.locator(".mech-tab").get_attribute("fill") == fill
    assert tab.js("getComputedStyle(document.querySelector('[data-cut=neck2] .mech-cut-edge')).strokeDasharray") not in ("", "none")

    far, beyond = _lever_pin(tab)
    assert 9.0 < beyond < 10.5  # "bar L holds neck2 9.8 mm beyond its outline"
    at_a = _on_screen(tab, "neck2", far["at"])
    assert at_a["fill"] and at_a["hit"], at_a  # the pin lies on the drawn tab
    assert _tab_changes_pixels(tab, "neck2", at_a["x"], at_a["y"]) > 40
    tab.shot("10-3-lever-tab-pose-a")

    # scrubbed half a turn: the tab moves with the part, the pin still on it
    slider = tab.page.locator("#scrub").bounding_box()
    tab.page.mouse.click(slider["x"] + slider["width"] * 0.5, slider["y"] + slider["height"] / 2)
    angle = int(tab.page.inner_text("#motor-angle").split()[1].rstrip("°"))
    assert 150 <= angle <= 210
    at_half = _on_screen(tab, "neck2", far["at"])
    assert at_half["fill"] and at_half["hit"], at_half
    assert np.hypot(at_half["x"] - at_a["x"], at_half["y"] - at_a["y"]) > 3  # it moved
    assert _tab_changes_pixels(tab, "neck2", at_half["x"], at_half["y"]) > 40
    # its outline as cut is drawn again above the bars (a bar pinned on the tab hides it), moving along
    over = tab.page.locator("#layer-mechanism > .mech-cut-over[data-cut-over=neck2]")
    assert over.count() == 1
    assert over.get_attribute("transform") == tab.page.locator("#layer-mechanism [data-body=neck2].mech").get_attribute("transform")
    tab.shot("10-3-lever-tab-scrubbed")

    # hovering the part tells how it is cut
    tab.page.dispatch_event("#layer-mechanism [data-body=neck2] > .mech-body", "pointerover")
    assert f"cut with a tab carrying {far['pin']}" in tab.page.inner_text("#hover-info")
    assert f"cut with a tab carrying {far['pin']}" in cut.locator("title").text_content()

    # the report's lever row highlights the part, its tab with it
    tab.page.click("#report-items .report-row:has-text('neck1 -> neck2: lever')")
    tab.page.wait_for_selector("#layer-mechanism.highlighting [data-body=neck2].highlight [data-cut=neck2]")
    assert tab.js("getComputedStyle(document.querySelector('[data-cut=neck2] .mech-cut-edge')).strokeWidth") == "2.5px"
    assert over.get_attribute("class") == "mech-cut-over highlight"
    assert tab.page.locator("#layer-mechanism > .mech-cut-over[data-cut-over=head].highlight").count() == 0
    tab.shot("10-3-lever-row-highlighted")
