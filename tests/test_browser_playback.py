"""In Chromium: the Simulate tab's results belong to the kick they were computed on (issue 19,
item 13), a walk-kick's readout names the step being played (14), and *Follow ball* keeps the
ball in view and gives the view back when it is unticked (15)."""

from __future__ import annotations

from typing import Any

from .conftest import wait_for
from .test_browser import browser, designer, file_tab, locked, open_editor, page, set_number

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with tests/test_browser.py


def test_opening_another_kick_clears_the_simulation_results(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    set_number(page, "Trials", 1)
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None), "the simulation", timeout=300
    )
    shown = wait_for(lambda: locked(tab, lambda: tab.simulate.h.result.content), "the result")
    first_line = shown.splitlines()[0].replace("*", "")
    page.get_by_text(first_line[:30]).first.wait_for(timeout=30000)
    assert not tab.simulate.h.render.disabled  # a video of it may be rendered

    file_tab(page)
    page.get_by_label("Kick", exact=True).click()
    page.get_by_role("option", name="preview_front_right", exact=True).click()
    page.get_by_role("button", name="Open", exact=True).click()
    wait_for(lambda: tab.session.kick.name == "preview_front_right", "the preview kick opened")
    page.get_by_text("darwin_op / preview_front_right").first.wait_for(timeout=30000)
    page.get_by_role("tab", name="Simulate").click()
    # nothing of front_right's run is left: its figures, runs, video and Show toggle
    wait_for(lambda: locked(tab, lambda: tab.simulate.h.result.content == ""), "result cleared")
    assert tab.simulate.outcome is None and tab.simulate.h.runs.content == ""
    assert tab.simulate.h.render.disabled and not tab.simulate.h.video.visible
    assert tab.simulate.h.show.value is False
    page.get_by_text(first_line[:30]).first.wait_for(state="detached", timeout=30000)
