"""The Live tab in Chromium: the W key drives the robot forward in the server's simulation;
a click on the ground places the ball; a walk-kick's result is shown as the ball comes to rest.
"""

from __future__ import annotations

import re
from typing import Any

from .conftest import wait_for
from .test_browser import browser, designer, open_editor, page

__all__ = ["browser", "designer", "page"]


def go_live(designer: Any, page: Any) -> Any:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Live").click()
    page.get_by_role("button", name="Start live").click()
    wait_for(lambda: tab.live.running.is_set() and tab.live.frames > 3, "the live walk", 120)
    return tab


def test_w_key_walks_the_robot_forward(designer: Any, page: Any) -> None:
    tab = go_live(designer, page)
    try:
        x0 = tab.live.sim.state().torso[0]
        page.get_by_role("tab", name="Live").focus()
        for _ in range(3):
            page.keyboard.press("w")
        wait_for(lambda: tab.live.h.vx.value > 0.1, "W to raise vx")
        assert tab.live.sim.command[0] > 0.1
        wait_for(lambda: tab.live.sim.state().torso[0] - x0 > 0.05, "the robot to walk", 180)
        assert abs(tab.live.sim.state().torso[1]) < 0.1
        page.keyboard.press("x")
        wait_for(lambda: tab.live.sim.command == (0.0, 0.0, 0.0), "X to stop")
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")
    assert designer.context.jobs.running == 0  # the slot is given back


def test_click_places_ball_and_walk_kick_shows_result(designer: Any, page: Any) -> None:
    tab = go_live(designer, page)
    try:
        ball0 = tab.live.sim.state().ball.copy()
        box = page.locator("canvas").first.bounding_box()
        page.mouse.click(box["x"] + box["width"] * 0.5, box["y"] + box["height"] * 0.75)
        wait_for(
            lambda: abs(tab.live.sim.state().ball[0] - ball0[0]) > 0.5,
            "the click to place the ball",
        )
        page.get_by_role("button", name="Kick right").click()
        text = page.get_by_text(re.compile(r"right walk-kick: ball rolled")).first
        text.wait_for(timeout=240000)
        metres = float(re.search(r"([0-9.]+) m", text.inner_text()).group(1))  # type: ignore[union-attr]
        k = tab.live.sim.kick_outcome
        assert k is not None and k.done and k.distance_m > 0.05
        assert metres == round(k.distance_m, 2)
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")
