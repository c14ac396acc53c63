"""Real-browser tests (Debian's Chromium, Playwright) of the Simulate tab's ball and surface
pickers and its distance with the uncertainty (server.editor.panels.simulate): the ball picked
reaches the simulation (its result names it, and the distance moves), and the uncertainty line
(``simulate --uncertainty``'s) appears with its range. Fixtures and helpers from
``tests/server/editor/test_browser.py``."""

from __future__ import annotations

import re
from typing import Any

import pytest

from designer.robot.playing_field import load_balls
from designer.sim.run import SimOptions, simulate
from server.editor.sim_markdown import ball_label

from ...conftest import wait_for
from .test_browser import (
    PAGE_WAIT_MS,
    browser,
    designer,
    locked,
    open_editor,
    page,
    pick_option,
    set_number,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, imported for pytest

pytestmark = pytest.mark.slow

RANGE = re.compile(r"(\d+\.\d\d) m \((\d+\.\d\d)–(\d+\.\d\d) m; most from ([a-z ]+)\)")
"""The uncertainty line: nominal (low–high m; most from the figure that moves it most)."""


@pytest.fixture(autouse=True)
def patient(page: Any) -> None:
    """A hang guard, not a timing bar (software WebGL on 2 loaded cores)."""
    page.set_default_timeout(PAGE_WAIT_MS)


def simulated(designer: Any, page: Any, tab: Any) -> Any:
    """Press Simulate and wait for a new outcome; return it."""
    before = tab.simulate.outcome
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome not in (None, before)),
        "the simulation",
        timeout=300,
    )
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot given back")
    return tab.simulate.outcome


def test_another_ball_reaches_the_simulation(designer: Any, page: Any) -> None:
    """The pickers start on the robot's own ball and surface; a size-1 football (150 mm,
    210 g) instead of darwin_op's tennis ball (67 mm, 58 g) goes into the run: the result names
    it, the simulated ball is drawn its size, and the kick sends it another distance, the one
    ``simulate --ball`` gives."""
    tab = open_editor(designer, page)
    robot = tab.session.robot
    page.get_by_role("tab", name="Simulate").click()
    h = tab.simulate.h
    assert h.ball.value == ball_label(robot.ball) and robot.ball.id == "hl_kidsize_tennis"
    assert h.surface.value == robot.surface.name
    own = simulated(designer, page, tab)
    assert own.field_ball == robot.ball
    page.get_by_text(f"Ball: {robot.ball.name}", exact=False).first.wait_for()
    football = load_balls(robot.folder.parent)["hl_kidsize_fifa1"]
    pick_option(page, "Ball", ball_label(football))
    wait_for(lambda: h.ball.value == ball_label(football), "the football picked")
    other = simulated(designer, page, tab)
    assert other.field_ball == football and other.field_surface == robot.surface
    page.get_by_text(f"Ball: {football.name}", exact=False).first.wait_for()
    assert "150 mm, 210 g" in h.result.content
    assert tab.view.sim_ball_radius == pytest.approx(football.radius_m)
    assert abs(other.result.distance_m - own.result.distance_m) > 0.1
    # the same run as the command's (simulate --ball hl_kidsize_fifa1)
    cli = simulate(tab.session.kick, robot.field_named("hl_kidsize_fifa1"), SimOptions())
    assert other.result.distance_m == pytest.approx(cli.result.distance_m, abs=1e-9)


def test_the_uncertainty_line_appears_with_its_range(designer: Any, page: Any) -> None:
    """*Distance with its uncertainty* can be cancelled; run through, it shows the kick's
    distance with the low and high ends (``simulate --uncertainty``'s line) and each figure's
    row, gives its compute slot back, and is marked out of date after an edit."""
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    button = page.get_by_role("button", name="Distance with its uncertainty", exact=True)
    button.click()
    cancel = page.get_by_role("button", name="Cancel uncertainty", exact=True)
    cancel.wait_for(state="visible")
    cancel.dispatch_event("click")  # under a moving progress bar: no wait for a still layout
    page.get_by_text("uncertainty cancelled").first.wait_for(timeout=300000)
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot given back")
    button.click()
    line = page.get_by_text("Distance with its uncertainty:").first
    line.wait_for(timeout=900000)
    found = RANGE.search(line.inner_text())
    assert found is not None, line.inner_text()
    nominal, low, high = (float(found.group(i)) for i in (1, 2, 3))
    assert low <= nominal <= high and high - low > 0.05
    assert found.group(4) in tab.simulate.h.spread_result.content
    assert "rolling deceleration" in tab.simulate.h.spread_result.content
    wait_for(lambda: designer.context.jobs.running == 0, "the compute slot given back")
    # an edit leaves it of the kick before: said so
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.65)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.65, "the edit")
    assert "of the kick before your edits" in tab.simulate.h.stale.content
