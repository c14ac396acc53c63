"""The Live tab in Chromium: the W key drives the robot forward in the server's simulation;
a click on the ground places the ball; a walk-kick's result is shown as the ball comes to rest.
"""

from __future__ import annotations

import re
from typing import Any

import pytest

from server.editor.live import KEY_FRACTION

from .conftest import wait_for
from .test_browser import browser, designer, open_editor, page

__all__ = ["browser", "designer", "page"]


def go_live(designer: Any, page: Any) -> Any:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Live").click(timeout=120000)
    page.get_by_role("button", name="Start live").click(timeout=120000)
    wait_for(lambda: tab.live.running.is_set() and tab.live.frames > 3, "the live walk", 120)
    return tab


def test_w_key_walks_the_robot_forward(designer: Any, page: Any) -> None:
    tab = go_live(designer, page)
    try:
        x0 = tab.live.sim.state().torso[0]
        page.get_by_role("tab", name="Live").focus()
        step = KEY_FRACTION * tab.session.robot.spec.walk.velocity_limits[1][0]
        for i in range(1, 4):  # each press a quarter of the limit faster
            page.keyboard.press("w")
            want = i * step - 1e-6
            wait_for(lambda: tab.live.h.vx.value >= want, f"W press {i}")  # noqa: B023
        wait_for(lambda: tab.live.sim.command[0] == pytest.approx(3 * step), "vx commanded")
        wait_for(lambda: tab.live.sim.state().torso[0] - x0 > 0.05, "the robot to walk", 180)
        assert abs(tab.live.sim.state().torso[1]) < 0.1
        page.keyboard.press("x")
        wait_for(lambda: tab.live.sim.command == (0.0, 0.0, 0.0), "X to stop")
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")
    wait_for(lambda: designer.context.jobs.running == 0, "the slot to be given back")


def test_click_places_ball_and_walk_kick_shows_result(designer: Any, page: Any) -> None:
    tab = go_live(designer, page)
    try:
        ball0 = tab.live.sim.state().ball.copy()
        page.mouse.move(400, 800)  # the ground in front of the robot, left of the GUI panel

        def click_moves_ball() -> bool:
            page.mouse.down()
            page.wait_for_timeout(100)
            page.mouse.up()
            page.wait_for_timeout(1000)
            return bool(abs(tab.live.sim.state().ball[0] - ball0[0]) > 0.5)

        wait_for(click_moves_ball, "a click on the ground to place the ball", 120)
        page.get_by_role("button", name="Kick right").click(timeout=60000)
        text = page.get_by_text(re.compile(r"right walk-kick: ball rolled")).first
        text.wait_for(timeout=240000)
        metres = float(re.search(r"([0-9.]+) m", text.inner_text()).group(1))  # type: ignore[union-attr]
        k = tab.live.sim.kick_outcome
        assert k is not None and k.done and k.distance_m > 0.05
        assert metres == round(k.distance_m, 2)
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")
