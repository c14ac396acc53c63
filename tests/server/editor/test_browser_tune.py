"""Real-browser tests (Debian's Chromium, Playwright) of the Simulate tab's Tune view
(server/editor/panels/tune.py): start a study, its progress, the Pareto front shown, a point
loaded as an unsaved edit that Undo takes back, and cancel. Same set-up as
``tests/server/editor/test_browser.py`` (its fixtures)."""

from __future__ import annotations

from typing import Any

import pytest

from ...conftest import wait_for
from .test_browser import PAGE_WAIT_MS, browser, designer, locked, open_editor, page
from .test_browser_results import choose

__all__ = ["browser", "designer", "page"]  # the fixtures, imported for pytest

SLOWER = "elements[3].duration=0.24:0.32"
"""Slower strikes than the shipped 0.2198 s (within the joints' speeds): every candidate is
another kick than the one open."""


@pytest.fixture(autouse=True)
def patient(page: Any) -> None:
    """A hang guard, not a timing bar (software WebGL on 2 loaded cores)."""
    page.set_default_timeout(PAGE_WAIT_MS)


def tune_view(page: Any) -> None:
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_text("Tune", exact=True).first.click()  # open the folder
    page.get_by_role("button", name="Tune", exact=True).wait_for()


def test_tune_shows_progress_and_the_front_and_loads_a_point(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    original = tab.session.kick
    with tab.lock:
        tab.tune.h.knobs.value = SLOWER
        tab.tune.h.objectives.value = "distance,total_time"
        tab.tune.h.candidates.value = "4"
        tab.tune.h.trials.value = "0"
    tune_view(page)
    page.get_by_role("button", name="Tune", exact=True).click()
    page.get_by_text("running 4 candidates").first.wait_for()  # the progress
    wait_for(lambda: tab.tune.outcome is not None, "the study", timeout=300)
    outcome = tab.tune.outcome
    page.get_by_text("Tune study").first.wait_for()
    assert outcome.summary["candidates"] == 4 and outcome.summary["pareto"]
    assert locked(tab, lambda: tab.tune.h.image.visible)
    assert tab.tune.h.image.image.shape[0] > 100  # the scatter plot, not the placeholder
    labels = locked(tab, lambda: tuple(tab.tune.h.point.options))
    assert len(labels) == len(outcome.summary["pareto"])
    choose(page, "Pareto point", labels[-1])
    wait_for(lambda: tab.tune.h.point.value == labels[-1], "the point chosen")
    page.get_by_role("button", name="Load point", exact=True).click()
    wait_for(lambda: tab.session.kick == outcome.kicks[-1], "the point loaded")
    assert tab.session.kick != original and tab.session.dirty
    page.get_by_text("unsaved; Undo takes it back").first.wait_for()
    page.get_by_role("button", name="Undo", exact=True).click()
    wait_for(lambda: tab.session.kick == original, "the edit undone")


def test_a_tune_run_can_be_cancelled(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    with tab.lock:
        tab.tune.h.knobs.value = SLOWER
        tab.tune.h.candidates.value = "16"
        tab.tune.h.trials.value = "1"  # 32 runs: within the work bound
    tune_view(page)
    page.get_by_role("button", name="Tune", exact=True).click()
    page.get_by_role("button", name="Cancel tune", exact=True).click()
    page.get_by_text("tune cancelled").first.wait_for(timeout=120000)
    assert tab.tune.outcome is None
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot to be released")
