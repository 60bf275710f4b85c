"""The page tells the command line's truth: a build whose parts fail the fabrication check says so at the top,
in red, with the problems first; the cut sheets are refused as ``chacra export`` refuses them, unless
'Build anyway' is ticked (amber), when their guide lists the problems.

The check is made to fail (or pass) on the server's side, so that these flows do not depend on which
built-in examples pass it (the server runs in this process).
"""

import io
import json
import subprocess
import zipfile

import pytest

import chacra.fabrication.check as check_module
import chacra.fabrication.outputs as outputs_module
from chacra.fabrication.problems import Problem

PROBLEM = Problem("part boom", "in layer 1 passes over motor shaft at motor angle 0.0 degrees",
                  "the mechanism needs longer arms there so that its pins stand apart, or a thinner {pin}",
                  kind="pin", parts=("boom",), pin="motor shaft", motor_deg=0.0)
PAGE_TEXT = ("part boom: in layer 1 passes over motor shaft at motor angle 0.0 degrees; the mechanism needs longer "
             "arms there so that its pins stand apart, or a thinner the pin size in Build options")


@pytest.fixture
def failing(monkeypatch):
    real = check_module.check_plan

    def check_plan(plan):
        found = real(plan)
        return check_module.FabricationCheck((PROBLEM, PROBLEM), found.plan, found.seconds)

    monkeypatch.setattr(check_module, "check_plan", check_plan)
    monkeypatch.setattr(outputs_module, "check_plan", check_plan)


@pytest.fixture
def passing(monkeypatch):
    def check_plan(plan):
        return check_module.FabricationCheck((), plan, 0.0)

    monkeypatch.setattr(check_module, "check_plan", check_plan)
    monkeypatch.setattr(outputs_module, "check_plan", check_plan)


def _small(new_tab):
    """A tab of 1280 x 720 on the Excavator, built (the Build step builds at once)."""
    tab = new_tab(1280, 720)
    tab.open()
    builds = []
    tab.page.on("request", lambda r: builds.append(json.loads(r.post_data)) if r.url.endswith("/api/build") else None)
    tab.page.click(".stage[data-stage=build]")
    tab.page.wait_for_selector("#build-result")
    return tab, builds


def _in_view(tab, selector):
    box = tab.page.locator(selector).first.bounding_box()
    assert box is not None, selector
    assert 0 <= box["y"] and box["y"] + box["height"] <= 720 - 30, (selector, box)  # above the status bar
    assert box["x"] + box["width"] <= 1280, (selector, box)


def test_a_build_whose_parts_cannot_be_cut_says_so_first(new_tab, failing, tmp_path):
    tab, builds = _small(new_tab)
    assert builds and builds[-1]["options"]["allow_unbuildable"] is False
    headline = tab.page.locator("#build-blocked")
    assert headline.is_visible() and not tab.page.locator("#build-ok").count()
    assert "Cannot be cut yet: 2 problems" in headline.inner_text()
    _in_view(tab, "#build-blocked")
    rows = tab.page.locator("#build-result .report-row.problem")
    assert rows.count() == 2
    assert rows.nth(0).inner_text().strip().endswith(PAGE_TEXT)
    _in_view(tab, "#build-result .report-row.problem >> nth=1")  # every problem seen without scrolling
    status = tab.status()
    assert "cannot be cut yet: 2 problems" in status and "warning" not in status.split("cannot be cut")[1]
    tab.shot("fab-1-blocked-1280x720")
    rows.nth(0).click()
    tab.page.wait_for_function("window.chacra.ui.highlight && window.chacra.ui.highlight.parts.includes('boom')")
    assert tab.page.locator("#build-result .report-row.problem.selected").count() == 1
    assert "Showing boom" in tab.status()
    tab.shot("fab-2-problem-clicked")

    # the cut sheets are refused, as chacra export refuses them: a dialog names the problems
    downloads = []
    tab.page.on("download", lambda d: downloads.append(d))
    with tab.page.expect_request(lambda r: r.url.endswith("/api/jobs/export")) as sent:
        tab.page.click("#export-menu .menu-button")
        tab.page.click("#export-menu [data-export=cutsheets]")
    body = json.loads(sent.value.post_data)
    assert body["outputs"] == ["cutsheets"] and body["allow_unbuildable"] is False
    dialog = tab.page.wait_for_selector("#export-refused")
    text = dialog.inner_text()
    assert "Cannot make the cut sheets yet: 2 problems" in text and PAGE_TEXT in text and "Build anyway" in text
    assert "--" not in text
    tab.shot("fab-3-export-refused")
    tab.page.click("#export-refused [data-close].btn")
    assert "The cut sheets were not made" in tab.status()
    tab.page.wait_for_timeout(300)
    assert not downloads and tab.page.locator("#job").is_hidden()

    # built anyway: amber, and the cut sheets come with the problems in their guide
    tab.page.check("input[data-option=allow_unbuildable]")
    tab.wait_idle()
    tab.page.click("#build")
    tab.page.wait_for_selector("#build-anyway")
    assert builds[-1]["options"]["allow_unbuildable"] is True
    assert "Built with 2 problems" in tab.page.inner_text("#build-anyway")
    assert not tab.page.locator("#build-blocked").count()
    _in_view(tab, "#build-anyway")
    assert tab.status().startswith("Built Excavator anyway:") and "2 problems in the report" in tab.status()
    tab.shot("fab-4-built-anyway")
    with tab.page.expect_download(timeout=90000) as download:
        with tab.page.expect_request(lambda r: r.url.endswith("/api/jobs/export")) as sent:
            tab.page.click("#export-menu .menu-button")
            tab.page.click("#export-menu [data-export=cutsheets]")
    assert json.loads(sent.value.post_data)["allow_unbuildable"] is True
    archive = zipfile.ZipFile(io.BytesIO(download.value.path().read_bytes()))
    guide = tmp_path / "guide.pdf"
    guide.write_bytes(archive.read(next(n for n in archive.namelist() if n.endswith("-assembly.pdf"))))
    text = subprocess.run(["pdftotext", str(guide), "-"], capture_output=True, text=True).stdout
    assert "Problems to fix before cutting" in text and "passes over motor shaft" in text


def test_a_build_that_can_be_cut_is_green(new_tab, passing):
    tab, _ = _small(new_tab)
    headline = tab.page.locator("#build-ok")
    assert "Built and verified" in headline.inner_text()
    _in_view(tab, "#build-ok")
    assert not tab.page.locator("#build-blocked, #build-anyway").count()
    assert tab.status().startswith("Built Excavator:") and "problem" not in tab.status()
    tab.shot("fab-5-verified")


def test_the_bars_outside_the_outline_are_one_line_that_opens(new_tab, passing):
    tab, _ = _small(new_tab)
    folded = tab.page.locator("#report-items .report-row[data-kind=outside]")
    assert folded.count() == 1
    count = tab.js("window.chacra.ui.mechanism.result.report.items.find(i => i.kind === 'outside').details.length")
    assert f"{count} added parts run outside the character's outline" in folded.inner_text()
    assert tab.page.locator("#report-items .report-row").last.get_attribute("data-kind") == "outside"
    assert not tab.page.locator(".report-detail").first.is_visible()
    folded.locator("summary").click()
    tab.page.wait_for_selector(".report-detail", state="visible")
    assert tab.page.locator(".report-detail").count() == count
    parts = tab.js("window.chacra.ui.highlight.parts")
    assert len(parts) == count
    tab.page.locator(".report-detail").nth(0).click()
    tab.page.wait_for_function("window.chacra.ui.highlight && window.chacra.ui.highlight.parts.length === 1")
    assert tab.page.locator(".report-detail").first.is_visible()  # stays open
    tab.shot("fab-6-outside-opened")
