"""Issue 13, items 4 and 8: the report lists what the command line warns about, each row highlights its parts
and pins; in Build the motor is marked, motion traces can be shown, parts are labelled and tell their layer."""

import re

from chacra.app.design import design_checked
from chacra.formats import load_character
from chacra.examples import example
from support.browser import open_built


def test_the_report_lists_every_warning_of_the_command_line(tab, tmp_path):
    character = tmp_path / "dragon.chacra.json"
    example("dragon-neck").save(character)
    # what `chacra design` says (its fabrication check as --allow-unbuildable lists it)
    mechanism, cli, check = design_checked(load_character(character), allow_unbuildable=True)
    warnings = [w for c in cli.connections for w in c.warnings]
    assert cli.levers == ("bar L holds neck2 9.8 mm beyond its outline",
                          "the rocker of neck3 turns 5.4 mm beyond its outline")  # arms are long enough by construction
    open_built(tab)
    rows = tab.page.locator("#report-items .report-row")
    texts = [rows.nth(i).inner_text() for i in range(rows.count())]
    for warning in warnings:
        assert any(warning.split(";")[0] in text for text in texts), warning
    lever = "neck1 -> neck2: lever: bar L holds neck2 9.8 mm beyond its outline, on a tab of the part"
    assert any(text.endswith(lever) for text in texts)
    assert tab.page.locator("#report-items .report-row[data-kind=lever]").count() == 2
    for problem in check.problems:  # the fabrication's problems too, in the page's words
        assert any(problem.describe("page").split(";")[0] in text for text in texts), problem
    assert not any("--" in text for text in texts)
    tab.shot("13-4-report-warnings")
    # the play that shows (neck4 may sit 11 degrees off pose B): a warning row, and a line of the motor card
    torque = tab.page.locator("#report-items .report-row[data-kind=torque]")
    assert "neck4 may sit up to 11 degrees off its pose" in torque.inner_text()
    tab.page.locator("#motor-card").scroll_into_view_if_needed()
    loose = tab.page.inner_text("#play-warning")
    assert loose.startswith("at pose B neck4 may sit up to 11 degrees off its pose through the play of the pins")
    assert "holes of 3.1 mm (the hole size in Build options set to 3.1) halve the play" in loose
    tab.shot("13-4-play-warning")

    # a row shows its parts on the canvas, everything else dimmed
    tab.page.click("#report-items .report-row:has-text('neck1 -> neck2: lever')")
    tab.page.wait_for_selector("#layer-mechanism.highlighting")
    assert tab.page.locator("#layer-mechanism [data-body='neck1/neck2:trimmer'].highlight").count() == 1
    assert tab.page.locator("#layer-mechanism [data-body='neck4/head:trimmer'].highlight").count() == 0
    assert "Showing neck1, neck2, neck1/neck2:trimmer" in tab.status()
    # a fabrication problem names its pins
    with_pins = [p for p in check.problems if getattr(p, "pins", None) or getattr(p, "pin", None) is not None]
    if with_pins:
        tab.page.click(f"#report-items .report-row:has-text({with_pins[0].describe('page').split(';')[0]!r})")
        tab.page.wait_for_selector("#layer-mechanism .mech-pin.highlight")
        tab.shot("13-4-report-row-highlighted")
    # a connection of the report too; a second click shows everything again
    tab.page.click("#report .report-item[data-report='body->neck1']")
    tab.page.wait_for_selector("#layer-mechanism [data-body='body/neck1:crank'].highlight")
    tab.page.click("#report .report-item[data-report='body->neck1']")
    tab.page.wait_for_selector("#layer-mechanism:not(.highlighting)")


def test_build_marks_the_motor_labels_parts_traces_and_tells_layers(tab):
    open_built(tab, "excavator")
    mark = tab.page.locator("[data-motor-mark]")
    assert mark.count() == 1 and mark.bounding_box()["width"] > 8
    assert "the motor" in tab.page.locator("[data-motor-mark] title").text_content()
    # drawn above every part
    assert tab.js("document.querySelector('#layer-mechanism').lastElementChild.hasAttribute('data-motor-mark')")

    labels = tab.page.locator("#build-labels text")
    assert sorted(labels.nth(i).text_content() for i in range(labels.count())) == ["boom", "bucket", "stick", "★ cab"]
    before = tab.page.locator("#build-labels [data-label=bucket]").bounding_box()
    tab.page.wait_for_timeout(700)
    after = tab.page.locator("#build-labels [data-label=bucket]").bounding_box()
    assert (before["x"], before["y"]) != (after["x"], after["y"])  # the labels follow the moving parts

    assert not tab.page.is_visible("[data-traces]")
    tab.page.click("#traces")
    tab.page.wait_for_selector("[data-traces]", state="visible")
    assert tab.page.locator("[data-traces] .mech-trace").count() >= 3

    tab.page.keyboard.press("Space")  # pause, then point at a bar
    tab.page.wait_for_selector("#player:not(.playing)")
    box = tab.page.locator("#layer-mechanism [data-body='boom:rocker'] .mech-body").bounding_box()
    tab.page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    tab.page.wait_for_function("document.querySelector('#hover-info').textContent.length > 0")
    assert re.search(r" · layer \d+$", tab.page.inner_text("#hover-info"))
    assert tab.page.locator("#layer-mechanism .mech.outside").count() >= 1  # bars outside the outline, pointed out
    assert tab.page.locator("#report-items .report-row[data-kind=outside]").count() >= 1
    tab.shot("13-8-build-traces-labels")

    # the torque the motor must give and the worst play, as `chacra design` prints them; the row shows the part
    torque = tab.page.locator("#report-items .report-row[data-kind=torque]")
    assert torque.count() == 1
    assert re.fullmatch(r"motor: peak torque \d+\.\d N·mm at motor \d+° \(RMS \d+\.\d N·mm\), worst play "
                        r"\d+\.\d\d mm \(bucket\); the parts weigh \d+ g", torque.locator(".text").inner_text())
    torque.click()
    tab.page.wait_for_selector("#layer-mechanism [data-body='bucket'].highlight")
    torque.scroll_into_view_if_needed()
    tab.shot("13-4-report-torque")
    torque.click()
    tab.page.wait_for_selector("#layer-mechanism:not(.highlighting)")
