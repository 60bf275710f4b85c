"""Steps the browser tests share."""

from __future__ import annotations

__all__ = ["open_built"]


def open_built(tab, name: str = "dragon-neck") -> None:
    """The example ``name`` opened from the gallery and built (verified; cut or not: the check decides)."""
    tab.open()
    tab.page.click("#open-gallery")
    tab.page.click(f"#gallery [data-example={name}]")
    tab.page.wait_for_function("window.chacra.store.doc.components.length > 0")
    tab.page.click(".stage[data-stage=build]")
    # a bound on waiting, not a speed target: a build on the busy shared machine (CI beside other jobs) has taken
    # over 15 s once
    tab.page.wait_for_selector("#build-result:not([data-state=fail])", timeout=60_000)
