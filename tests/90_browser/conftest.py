"""The designer in a real browser: Debian's Chromium driven by Playwright, the real server in a thread.

Screenshots of each step go to ``tests/artifacts/`` (not kept in git).
"""

import json
import os
import socket
import threading
import time
from pathlib import Path

import pytest

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
ARTIFACTS = Path(__file__).resolve().parent.parent / "artifacts"


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


class Designer:
    """The designer's server, running in a thread of the test process."""

    def __init__(self, projects: Path) -> None:
        import uvicorn

        from chacra.server import Initial, create_app

        self.projects = projects
        self.port = _free_port()
        self.url = f"http://127.0.0.1:{self.port}/"
        app = create_app(projects, initial=Initial(example="excavator"))
        config = uvicorn.Config(app, host="127.0.0.1", port=self.port, log_level="warning", lifespan="off",
                                ws_per_message_deflate=False, access_log=False)
        self.server = uvicorn.Server(config)
        self.thread = threading.Thread(target=self.server.run, daemon=True)

    def __enter__(self):
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline or not self.thread.is_alive():
                raise RuntimeError("the designer's server did not start")
            time.sleep(0.02)
        return self

    def __exit__(self, *exc):
        self.server.should_exit = True
        self.thread.join(timeout=10)


@pytest.fixture(scope="session")
def designer(tmp_path_factory):
    with Designer(tmp_path_factory.mktemp("projects")) as running:
        yield running


@pytest.fixture(scope="session")
def browser():
    if not os.path.exists(CHROMIUM):
        if os.environ.get("CI"):
            pytest.fail(f"{CHROMIUM} is missing: scripts/install-chromium.sh installs it")
        pytest.skip(f"{CHROMIUM} is missing (bash scripts/install-chromium.sh installs it)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


@pytest.fixture(scope="session")
def artifacts():
    if ARTIFACTS.exists():
        for old in ARTIFACTS.glob("*.png"):
            old.unlink()
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


class Page:
    """A tab on the designer, with the helpers the tests share."""

    def __init__(self, page, designer, artifacts):
        self.page = page
        self.designer = designer
        self.artifacts = artifacts
        self.errors = []
        page.on("pageerror", lambda error: self.errors.append(str(error)))
        # a refused edit answers 4xx on purpose (the page shows why): the browser logs it, it is not a fault
        page.on("console", lambda message: self.errors.append(message.text)
                if message.type == "error" and "Failed to load resource" not in message.text else None)

    def open(self, path="", dismiss_help=True):
        self.page.goto(self.designer.url + path)
        self.page.wait_for_selector("body[data-ready=true]")
        if dismiss_help:
            self.page.click("#help-start")
            self.page.wait_for_selector("#modal-layer", state="hidden")
        return self

    def shot(self, name):
        self.page.screenshot(path=str(self.artifacts / f"{name}.png"))

    def canvas_origin(self):
        box = self.page.locator("#canvas").bounding_box()
        return box["x"], box["y"]

    def js(self, expression):
        return self.page.evaluate(expression)

    def parts(self):
        return self.js("window.chacra.store.doc.components.map(c => c.id)")

    def wait_idle(self):
        self.page.wait_for_function("window.chacra.store.pending === 0")

    def new_character(self):
        self.page.click("#file-menu .menu-button")
        self.page.click("#file-menu [data-action=new]")
        self.page.wait_for_function("window.chacra.store.doc.components.length === 0")

    def click_polygon(self, points):
        """Draw a part with the polygon tool, clicking its corners (canvas pixels), then the first again."""
        self.page.click(".tool[data-tool=polygon]")
        x0, y0 = self.canvas_origin()
        before = len(self.parts())
        for x, y in points + [points[0]]:
            self.page.mouse.click(x0 + x, y0 + y)
        self.page.wait_for_function(f"window.chacra.store.doc.components.length === {before + 1}")
        self.wait_idle()

    def stroke(self, points, steps_between=1):
        """Press, move through the points (canvas pixels) and release, like a hand on a mouse."""
        x0, y0 = self.canvas_origin()
        mouse = self.page.mouse
        mouse.move(x0 + points[0][0], y0 + points[0][1])
        mouse.down()
        for x, y in points[1:]:
            mouse.move(x0 + x, y0 + y, steps=steps_between)
        mouse.up()

    def drag(self, start, end, steps=12, pause=0.0):
        x0, y0 = self.canvas_origin()
        mouse = self.page.mouse
        mouse.move(x0 + start[0], y0 + start[1])
        mouse.down()
        for i in range(1, steps + 1):
            t = i / steps
            mouse.move(x0 + start[0] + (end[0] - start[0]) * t, y0 + start[1] + (end[1] - start[1]) * t)
            if pause:
                time.sleep(pause)
        mouse.up()
        self.wait_idle()

    def click_canvas(self, x, y):
        x0, y0 = self.canvas_origin()
        self.page.mouse.click(x0 + x, y0 + y)

    def part_point(self, part, pose="b"):
        """Where a part is drawn on the canvas (page pixels): the middle of its outline's corners."""
        x, y = self.js(f"""(() => {{ const a = window.chacra, d = a.store.doc, c = d.components.find(c => c.id === {json.dumps(part)});
          const t = d.poses.{pose}[c.id] || {{rotation_deg: 0, translation: [0, 0]}}, r = t.rotation_deg * Math.PI / 180;
          const pts = c.outline.map(([x, y]) => [Math.cos(r) * x - Math.sin(r) * y + t.translation[0], Math.sin(r) * x + Math.cos(r) * y + t.translation[1]]);
          const m = [pts.reduce((s, p) => s + p[0], 0) / pts.length, pts.reduce((s, p) => s + p[1], 0) / pts.length];
          return a.viewport.toScreen(m); }})()""")
        x0, y0 = self.canvas_origin()
        return x0 + x, y0 + y

    def status(self):
        return self.page.inner_text("#status")


@pytest.fixture
def tab(browser, designer, artifacts):
    context = browser.new_context(viewport={"width": 1280, "height": 800}, accept_downloads=True, bypass_csp=True)
    page = context.new_page()
    page.set_default_timeout(15000)
    wrapped = Page(page, designer, artifacts)
    yield wrapped
    context.close()
    assert not wrapped.errors, wrapped.errors


@pytest.fixture
def new_tab(browser, designer, artifacts):
    """More tabs, for the tests that need several (each its own context, so its own storage)."""
    contexts = []

    def make(width=1280, height=800):
        context = browser.new_context(viewport={"width": width, "height": height}, accept_downloads=True, bypass_csp=True)
        contexts.append(context)
        page = context.new_page()
        page.set_default_timeout(15000)
        return Page(page, designer, artifacts)

    yield make
    for context in contexts:
        context.close()

