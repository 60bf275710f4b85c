"""The page from 1024x700 to 2560x1440: every step laid out clearly, no control overlapping another."""

import itertools

import pytest
from support.browser import wait_built

SIZES = [(1024, 700), (1280, 800), (1440, 900), (1920, 1080), (2560, 1440)]

# groups of elements that sit side by side and must never overlap each other
GROUPS = {
    "top bar": [".brand", "#doc-name", ".stages", "#undo", "#redo", "#build", "#open-gallery", "#file-menu", "#export-menu",
                "#open-help"],
    "steps": [".stage[data-stage=sketch]", ".stage[data-stage=connect]", ".stage[data-stage=pose]", ".stage[data-stage=build]"],
    "regions": [".topbar", ".rail", ".hint", ".canvas-wrap", "#panel", ".statusbar"],
    "status bar": ["#status", "#saved", "#coords", ".zoom"],
    "player": ["#play", ".scrub", "#motor-angle", ".speed", "#torque", "#torque-now"],
}

RECTS = """(selectors) => selectors.map((selector) => {
  const node = document.querySelector(selector);
  if (!node) return null;
  const r = node.getBoundingClientRect();
  const style = getComputedStyle(node);
  if (r.width === 0 || r.height === 0 || style.display === "none" || style.visibility === "hidden") return null;
  return [selector, r.left, r.top, r.right, r.bottom];
}).filter(Boolean)"""


def overlaps(a, b):
    return min(a[3], b[3]) - max(a[1], b[1]) > 0.5 and min(a[4], b[4]) - max(a[2], b[2]) > 0.5


def check_layout(tab, width, height, where):
    for name, selectors in GROUPS.items():
        rects = tab.page.evaluate(RECTS, selectors)
        for rect in rects:
            assert rect[1] >= -0.5 and rect[2] >= -0.5 and rect[3] <= width + 0.5 and rect[4] <= height + 0.5, \
                f"{where}: {rect[0]} is outside the {width}x{height} window: {rect[1:]}"
        for a, b in itertools.combinations(rects, 2):
            assert not overlaps(a, b), f"{where}: {a[0]} overlaps {b[0]} ({name}): {a[1:]} and {b[1:]}"
    # nothing in the side panel is cut off sideways
    clipped = tab.page.evaluate("""() => [...document.querySelectorAll('#panel button, #panel input, #panel .chip')]
        .filter((n) => { const r = n.getBoundingClientRect(), p = document.querySelector('#panel').getBoundingClientRect();
                         return r.width > 0 && (r.left < p.left - 0.5 || r.right > p.right + 0.5); })
        .map((n) => n.outerHTML.slice(0, 80))""")
    assert clipped == [], f"{where}: cut off in the panel: {clipped}"


@pytest.mark.parametrize("width,height", SIZES, ids=[f"{w}x{h}" for w, h in SIZES])
def test_every_step_is_laid_out_cleanly(new_tab, width, height):
    tab = new_tab(width, height)
    tab.open(dismiss_help=False)
    tab.page.wait_for_selector("#help")
    tab.shot(f"layout-{width}x{height}-0-help")
    tab.page.click("#help-start")
    tab.page.click("#open-gallery")
    tab.page.click("#gallery [data-example=dragon-neck]")
    tab.page.wait_for_function("window.chacra.store.doc.name === 'Dragon neck'")
    tab.page.click("#layer-parts [data-part=neck2]")
    for index, stage in enumerate(["sketch", "connect", "pose", "build"], start=1):
        tab.page.click(f".stage[data-stage={stage}]")
        if stage == "pose":
            tab.page.click("#layer-parts [data-part=neck3]")
            tab.page.wait_for_selector("#badges .badge.ok")
        if stage == "build":
            wait_built(tab)
            tab.page.wait_for_selector("#player.playing")
        tab.page.mouse.move(width / 2, height / 2)
        check_layout(tab, width, height, f"{width}x{height} {stage}")
        tab.shot(f"layout-{width}x{height}-{index}-{stage}")
    tab.page.click("#file-menu .menu-button")
    check_layout(tab, width, height, f"{width}x{height} file menu")
    tab.shot(f"layout-{width}x{height}-5-file-menu")
