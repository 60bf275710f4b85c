"""A reload goes on with what was being edited: the project just edited, or the example opened, not the
welcome dialog and the start example again."""

SAVED = "document.querySelector('#saved').textContent.startsWith('Saved')"


def _open_example(tab, name, title):
    tab.page.click("#open-gallery")
    tab.page.click(f"#gallery [data-example={name}]")
    tab.page.wait_for_function(f"window.chacra.store.doc.name === {title!r}")


def test_a_reload_reopens_the_project_just_edited(new_tab):
    tab = new_tab()
    tab.open()
    _open_example(tab, "nodding-bird", "Nodding bird")
    tab.page.fill("#doc-name", "My bird")
    tab.page.keyboard.press("Enter")
    tab.page.wait_for_function(SAVED)
    project = tab.js("window.chacra.project.name")
    # the address without its #project= part, as typed again: the project edited last is opened
    tab.page.goto(tab.designer.url)
    tab.page.wait_for_selector("body[data-ready=true]")
    assert tab.js("window.chacra.store.doc.name") == "My bird"
    assert tab.js("window.chacra.project && window.chacra.project.name") == project
    assert tab.page.locator("#help").count() == 0  # no welcome again
    tab.page.reload()
    tab.page.wait_for_selector("body[data-ready=true]")
    assert tab.js("window.chacra.store.doc.name") == "My bird" and tab.page.locator("#help").count() == 0
    # a new tab of this browser opens it too (the project last edited)
    other = tab.page.context.new_page()
    other.goto(tab.designer.url)
    other.wait_for_selector("body[data-ready=true]")
    assert other.evaluate("window.chacra.store.doc.name") == "My bird"
    other.close()


def test_a_reload_reopens_an_example_not_yet_edited(new_tab):
    tab = new_tab()
    tab.open()
    _open_example(tab, "flapping-bird", "Flapping bird")
    tab.page.click(".stage[data-stage=connect]")
    tab.page.wait_for_timeout(400)  # the tab's session is written
    tab.page.reload()
    tab.page.wait_for_selector("body[data-ready=true]")
    assert tab.js("window.chacra.store.doc.name") == "Flapping bird"
    assert tab.js("window.chacra.project") is None
    assert tab.page.get_attribute(".stage.active", "data-stage") == "connect"
    assert tab.page.locator("#help").count() == 0
    assert "Reopened Flapping bird" in tab.status()
    tab.shot("reload-reopened-example")


def test_a_first_visit_still_welcomes(new_tab):
    tab = new_tab()
    tab.open(dismiss_help=False)
    tab.page.wait_for_selector("#help")
    assert tab.js("window.chacra.store.doc.name") == "Excavator"
