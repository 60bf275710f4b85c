"""Issue 12, item 4: in Build, the torque curve under the player with a cursor at the motor angle, the parts coloured
by their play and the bars by their load (with a legend), and a line on the motor it needs: the guide's sentences."""

import json

import pytest

from chacra.app.analysis import analyze
from chacra.app.designer import parse_mechanism_document
from chacra.app.export import motor_text
from chacra.fabrication.settings import FabricationSettings
from support.browser import wait_built

NO_VALUE_FILL = "#e9e3d9"  # forces.js: a part the load view says nothing of (not a bar)


def built_excavator(tab):
    """Open the designer on the Excavator and build it, returning the build request the page sent and its answer."""
    tab.open()
    tab.page.wait_for_function("window.chacra.store.doc.name === 'Excavator'")
    with tab.page.expect_response("**/api/build") as answer:
        tab.page.click(".stage[data-stage=build]")
    wait_built(tab)
    response = answer.value
    return json.loads(response.request.post_data), response.json()


def fills(tab):
    return tab.js("""Object.fromEntries([...document.querySelectorAll('#layer-mechanism [data-body]')]
        .map((g) => [g.dataset.body, g.querySelector('.mech-body').getAttribute('fill')]))""")


def test_the_torque_curve_follows_the_player_and_the_parts_show_play_and_load(tab):
    sent, result = built_excavator(tab)
    # the page sends its document and Build options, and gets the figures with the build (one request)
    assert set(sent) == {"document", "options", "source"}
    assert sent["document"]["name"] == "Excavator"
    assert sent["options"]["thickness"] == 4 and sent["options"]["pin"] == 3
    mechanism = parse_mechanism_document(result["mechanism"], "<mechanism>")
    analysis = analyze(mechanism)  # what `chacra analyze` says of the mechanism built
    later = []  # scrubbing and colouring are the page's own: they ask the server nothing
    tab.page.on("request", lambda request: later.append(request.url) if "/api/" in request.url else None)

    # the curve, with the analysis's peak
    chart = tab.page.locator("#torque")
    assert chart.is_visible()
    assert float(chart.get_attribute("data-peak")) == round(analysis.peak_torque_nmm, 1)
    assert tab.page.inner_text("[data-peak-label]") == (
        f"peak {analysis.peak_torque_nmm:.1f} N·mm at {analysis.peak_motor_deg:.0f}°")
    assert tab.page.locator("#torque [data-curve=torque]").count() == 1
    assert tab.page.locator("#torque [data-curve=gravity]").count() == 1
    # it spans the scrub slider: motor angle x is drawn under the slider's x
    plot, slider = chart.bounding_box(), tab.page.locator("#scrub").bounding_box()
    assert abs(plot["x"] - slider["x"]) < 12 and abs(plot["width"] - slider["width"]) < 24
    tab.page.wait_for_selector("#player.playing")
    first = chart.get_attribute("data-cursor-deg")
    tab.page.wait_for_function(f"document.querySelector('#torque').dataset.cursorDeg !== {json.dumps(first)}")
    tab.shot("12-4-torque-curve-playing")

    # paused and scrubbed: the cursor and the torque shown are those of the motor angle
    tab.page.keyboard.press("Space")
    tab.page.wait_for_selector("#player:not(.playing)")
    box = tab.page.locator("#scrub").bounding_box()
    tab.page.mouse.click(box["x"] + box["width"] * 0.25, box["y"] + box["height"] / 2)
    angle = int(tab.page.inner_text("#motor-angle").split()[1].rstrip("°"))
    assert 60 <= angle <= 120
    assert float(chart.get_attribute("data-cursor-deg")) == angle
    assert float(tab.page.locator("#torque [data-cursor]").get_attribute("x1")) == angle
    step = int(tab.js("window.chacra.player.step"))
    assert tab.page.inner_text("#torque-value") == (f"torque {analysis.torque_nmm[step]:.1f} N·mm (gravity only "
                                                    f"{analysis.gravity_torque_nmm[step]:.1f})")
    dot = tab.page.locator("#torque .torque-dot").bounding_box()
    assert abs(dot["x"] + dot["width"] / 2 - (plot["x"] + plot["width"] * angle / 360)) < 3
    tab.page.keyboard.press("ArrowRight")  # the slider has the focus: one step on
    tab.page.wait_for_function(f"document.querySelector('#torque').dataset.cursorDeg === '{angle + 1}'")

    # the motor to buy: the assembly guide's sentences
    tab.page.locator("#motor-card").scroll_into_view_if_needed()
    guide = motor_text(mechanism, FabricationSettings())
    lines = tab.page.locator("#motor-line p")
    assert [lines.nth(i).inner_text() for i in range(lines.count())] == guide.splitlines()
    assert f"peak {analysis.peak_torque_nmm:.1f} N·mm" in tab.page.inner_text("#motor-card")
    tab.shot("12-4-motor-card")

    # colours: building blocks, play, load
    normal = fills(tab)
    assert not tab.page.is_visible("#force-legend")
    tab.page.click("#colouring [data-colouring=play]")
    tab.page.wait_for_selector("#force-legend[data-mode=play]", state="visible")
    legend = tab.page.inner_text("#force-legend")
    largest = max(part.play_mm for part in analysis.parts.values())
    assert f"{largest:.1f} mm" in legend and "0.0" in legend
    worst = analysis.worst_play
    assert f"most: {worst.body}, {worst.play_mm:.2f} mm" in legend
    play = fills(tab)
    assert set(play) == set(normal) and play != normal
    assert NO_VALUE_FILL not in play.values()  # every part has its play
    assert play["cab"] != play[worst.body]  # the root does not wander, the bucket most
    tab.page.hover(f"#layer-mechanism [data-body='{worst.body}']")
    assert f"play {worst.play_mm:.2f} mm" in tab.page.inner_text("#hover-info")
    tab.shot("12-4-coloured-by-play")

    tab.page.click("#colouring [data-colouring=load]")
    tab.page.wait_for_selector("#force-legend[data-mode=load]", state="visible")
    load = fills(tab)
    bars = set(analysis.bars)
    assert {body for body, fill in load.items() if fill == NO_VALUE_FILL} == set(load) - bars
    most = max(analysis.bars.values(), key=lambda bar: max(bar.max_tension_n, bar.max_compression_n))
    assert f"most: {most.body}" in tab.page.inner_text("#force-legend")
    assert " N" in tab.page.inner_text("#force-legend .legend-ticks")
    assert tab.js("document.querySelector('#colouring [data-colouring=load]').getAttribute('aria-pressed')") == "true"
    tab.shot("12-4-coloured-by-load")

    tab.page.click("#colouring [data-colouring=parts]")
    tab.page.wait_for_selector("#force-legend", state="hidden")
    assert fills(tab) == normal
    assert [url for url in later if "/api/build" in url or "/api/simulate" in url] == []


def test_a_mechanism_the_motor_cannot_turn_shows_why_instead_of_a_curve(tab, monkeypatch):
    from chacra.analysis.statics import FrictionLockError
    from chacra.app.designer import building

    def locked(mechanism, **settings):  # the server runs in this process: its analysis is replaced
        raise FrictionLockError(120.0, 0.3, settings.get("pin", 3.0), 2.5)

    monkeypatch.setattr(building, "analyze", locked)
    _, result = built_excavator(tab)
    reason = result["report"]["motor"]["locked"]
    assert reason.startswith("motor: friction at the pins locks the mechanism near motor angle 120.0 degrees")
    assert not tab.page.is_visible("#torque")
    assert not tab.page.is_visible("#colouring")
    assert tab.page.inner_text("#torque-value") == "the motor cannot turn it: see the report"
    tab.page.locator("#motor-card").scroll_into_view_if_needed()
    assert tab.page.inner_text("#motor-line") == reason
    tab.shot("12-4-motor-locked")


@pytest.mark.parametrize("stage", ["pose"])
def test_the_colours_and_curve_leave_with_the_build_step(tab, stage):
    built_excavator(tab)
    tab.page.click("#colouring [data-colouring=play]")
    tab.page.click(f".stage[data-stage={stage}]")
    assert not tab.page.is_visible("#colouring")
    assert not tab.page.is_visible("#torque")
    tab.page.click(".stage[data-stage=build]")
    tab.page.wait_for_selector("#colouring", state="visible")
    assert tab.page.is_visible("#force-legend[data-mode=play]")  # the choice is kept
