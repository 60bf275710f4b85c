"""Steps the browser tests share."""

from __future__ import annotations

__all__ = ["BUILD_WAIT_MS", "open_built", "wait_built"]

#: a bound on waiting for a build, not a speed target: a build on the busy shared machine (CI beside other jobs)
#: has taken over 15 s
BUILD_WAIT_MS = 60_000


def open_built(tab, name: str = "dragon-neck") -> None:
    """The example ``name`` opened from the gallery and built (verified; cut or not: the check decides)."""
    tab.open()
    tab.page.click("#open-gallery")
    tab.page.click(f"#gallery [data-example={name}]")
    tab.page.wait_for_function("window.chacra.store.doc.components.length > 0")
    tab.page.click(".stage[data-stage=build]")
    wait_built(tab)


def wait_built(tab) -> None:
    """Until the build has answered: built and verified (cut or not: the check decides)."""
    tab.page.wait_for_selector("#build-result:not([data-state=fail])", timeout=BUILD_WAIT_MS)
