"""Issue 13, items 3 and 7: every export is a job with progress and cancel; a failing output opens a dialog
naming it and why, and the outputs that were made still download."""

import io
import time
import zipfile

import chacra.fabrication.check as check_module
import chacra.fabrication.outputs as outputs
from support.slow import slow_frames
from support.browser import wait_built


def built(tab):
    tab.open()
    tab.page.click(".stage[data-stage=build]")
    wait_built(tab)


def test_a_failing_output_opens_a_dialog_and_the_others_download(tab, tmp_path, monkeypatch):
    def broken(part, settings):
        time.sleep(0.3)
        raise AttributeError("'Part' object has no attribute 'solid'")

    monkeypatch.setattr(outputs, "part_stl", broken)  # the export chacra export makes (one path)
    passing = lambda plan: check_module.FabricationCheck((), plan, 0.0)  # noqa: E731 - cut sheets not refused
    monkeypatch.setattr(check_module, "check_plan", passing)
    monkeypatch.setattr(outputs, "check_plan", passing)
    built(tab)
    with tab.page.expect_download(timeout=60000) as download:
        tab.page.click("#export-menu .menu-button")
        tab.page.click("#export-menu [data-export=cutsheets]")
        tab.page.wait_for_selector("#job:not([hidden])")
        assert "Cut sheets:" in tab.page.inner_text("#job .job-text")
        assert tab.page.is_visible("#job-cancel")
        tab.shot("13-3-export-progress")
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    assert path.name.endswith("-cut-sheets.zip")
    names = zipfile.ZipFile(io.BytesIO(path.read_bytes())).namelist()
    assert any(n.endswith(".svg") for n in names) and any(n.endswith(".pdf") for n in names)
    assert not any(n.endswith(".stl") for n in names)
    dialog = tab.page.wait_for_selector("#export-failed")
    text = dialog.inner_text()
    assert "STL parts could not be made" in text
    assert ("STL parts: file stl/excavator-part-01-cab.stl: could not be made "
            "(AttributeError: 'Part' object has no attribute 'solid')") in text
    assert path.name in text  # what was made is named too
    tab.shot("13-3-export-failed-dialog")
    tab.page.click("#export-failed [data-close].btn")
    assert "STL parts could not be made" in tab.status()
    assert "…" not in tab.status() and "..." not in tab.status()


def test_a_long_export_can_be_cancelled(tab, monkeypatch):
    slow_frames(monkeypatch)
    built(tab)
    downloads = []
    tab.page.on("download", lambda d: downloads.append(d))
    tab.page.click("#export-menu .menu-button")
    tab.page.click("#export-menu [data-export=gif]")
    tab.page.wait_for_function("document.querySelector('#job .job-text').textContent.includes('rendering frame')")
    progress = tab.page.inner_text("#job .job-text")
    assert progress.startswith("GIF animation: rendering frame") and progress.endswith("%")
    with tab.page.expect_request(lambda r: r.method == "DELETE" and "/api/jobs/" in r.url):
        tab.page.click("#job-cancel")
    tab.page.wait_for_selector("#job", state="hidden")
    assert tab.status() == "Cancelled the GIF animation."
    tab.page.wait_for_timeout(300)
    assert not downloads


def test_the_gif_export_is_quick(tab, tmp_path):
    built(tab)
    with tab.page.expect_download(timeout=30000) as download:
        tab.page.click("#export-menu .menu-button")
        tab.page.click("#export-menu [data-export=gif]")
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    assert path.read_bytes().startswith(b"GIF8")
    assert "Exported" in tab.status() and ".gif in " in tab.status()
