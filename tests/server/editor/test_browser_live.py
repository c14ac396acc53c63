"""The Live tab in Chromium: the W key drives the robot forward in the server's simulation;
a click on the ground places the ball; a walk-kick file picked from the library is aligned to
the ball (the robot walks there) and kicked, its result shown as the ball comes to rest; a
stationary kick file picked there stops the walk, kicks and reports its result.
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np
import pytest

from server.editor.live import KEY_FRACTION
from server.editor.markdown import text as md_text

from ...conftest import wait_for
from .test_browser import browser, designer, open_editor, page

__all__ = ["browser", "designer", "page"]


def live_state(tab: Any) -> Any:
    """The live simulation's state, read under its lock: the live thread steps MuJoCo's data
    under it, and a read between two of its steps' writes crashed the process (a segfault)."""
    with tab.live.lock:
        return tab.live.sim.state()


def go_live(designer: Any, page: Any) -> Any:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Live").click(timeout=120000)
    page.get_by_role("button", name="Start live").click(timeout=120000)
    wait_for(lambda: tab.live.running.is_set() and tab.live.frames > 3, "the live walk", 120)
    return tab


def test_w_key_walks_the_robot_forward(designer: Any, page: Any) -> None:
    tab = go_live(designer, page)
    try:
        x0 = live_state(tab).torso[0]
        page.get_by_role("tab", name="Live").focus()
        step = KEY_FRACTION * tab.session.robot.spec.walk.velocity_limits[1][0]
        for i in range(1, 4):  # each press a quarter of the limit faster
            page.keyboard.press("w")
            want = i * step - 1e-6
            wait_for(lambda: tab.live.h.vx.value >= want, f"W press {i}")  # noqa: B023
        wait_for(lambda: tab.live.sim.command[0] == pytest.approx(3 * step), "vx commanded")
        wait_for(lambda: live_state(tab).torso[0] - x0 > 0.05, "the robot to walk", 180)
        assert abs(live_state(tab).torso[1]) < 0.1
        # Follow robot (on by default): the camera looks at the torso as it walks; the page
        # reports the camera it was sent a frame later
        assert tab.live.h.follow.value
        look0 = tab.client.camera.look_at.copy()
        wait_for(lambda: live_state(tab).torso[0] - x0 > 0.12, "the robot to walk on", 180)

        def camera_on_torso() -> bool:
            torso = live_state(tab).torso
            return bool(np.abs(tab.client.camera.look_at[:2] - torso[:2]).max() < 0.02)

        wait_for(camera_on_torso, "the camera to follow the robot")
        assert tab.client.camera.look_at[0] - look0[0] > 0.04
        page.keyboard.press("x")
        wait_for(lambda: tab.live.sim.command == (0.0, 0.0, 0.0), "X to stop")
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")
    wait_for(lambda: designer.context.jobs.running == 0, "the slot to be given back")


def test_click_places_ball_and_aligned_library_kick_shows_result(designer: Any, page: Any) -> None:
    tab = go_live(designer, page)
    try:
        ball0 = live_state(tab).ball.copy()
        page.mouse.move(400, 800)  # the ground in front of the robot, left of the GUI panel

        def click_moves_ball() -> bool:
            page.mouse.down()
            page.wait_for_timeout(100)
            page.mouse.up()
            page.wait_for_timeout(1000)
            return bool(abs(live_state(tab).ball[0] - ball0[0]) > 0.5)

        wait_for(click_moves_ball, "a click on the ground to place the ball", 120)
        ball = live_state(tab).ball.copy()
        # the picker lists the library's walk-kick files of the robot
        picker = page.get_by_label("Kick", exact=True)
        picker.click()
        page.get_by_role("option", name="walk_front_left (walk-kick, front)").click()
        wait_for(lambda: tab.live.h.kick_file.value.startswith("walk_front_left"), "the pick")
        assert set(tab.live.h.kick_file.options) >= {
            "walk_front_left (walk-kick, front)",
            "walk_side_right (walk-kick, side)",
            "front_right (stationary)",
            "preview_front_right (preview)",
        }
        page.get_by_role("button", name="Kick the ball").click(timeout=60000)
        wait_for(lambda: live_state(tab).aligning == "walk_front_left", "the alignment")
        wait_for(lambda: tab.live.results, "the kick's result", 300)
        assert md_text("walk_front_left (walk_kick)") + ": ball rolled" in tab.live.results[0]
        text = page.get_by_text(re.compile(r"walk_front_left \(walk_kick\): ball rolled")).first
        text.wait_for(timeout=60000)
        metres = float(re.search(r"([0-9.]+) m", text.inner_text()).group(1))  # type: ignore[union-attr]
        assert "aligned after" in text.inner_text()
        k = tab.live.sim.kick_outcome
        assert k is not None and k.done and k.kick == "walk_front_left" and not k.failed
        assert k.distance_m > 0.05 and metres == round(k.distance_m, 2)
        # the robot walked to the ball where the click put it, and kicked it from there
        assert k.start[0] == pytest.approx(ball[0], abs=0.01)
        assert k.start[1] == pytest.approx(ball[1], abs=0.01)
        # the rolling plots: the COM and measured ZMP over the last seconds, inside the support
        # polygon's bounds most of the time (relative to the torso)
        t, com_x, zmp_x, lo_x, hi_x = (np.asarray(a) for a in tab.live.h.plot_x.data)
        assert len(t) > 20 and t[-1] - t[0] > 2.0 and np.all(np.diff(t) > 0)
        assert np.isfinite(com_x).all() and np.abs(com_x).max() < 0.1
        assert np.isfinite(zmp_x).all() and np.mean((lo_x <= zmp_x) & (zmp_x <= hi_x)) > 0.8
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")


def test_a_stationary_kick_from_the_live_tab_shows_its_result(designer: Any, page: Any) -> None:
    """The ball placed (server side: the click is the test above), the stationary front_right
    picked and kicked from the page: the walk stops, kicks, walks on; the result's line."""
    tab = go_live(designer, page)
    try:
        with tab.lock:
            tab.live.place_ball((0.2, -0.03))
        picker = page.get_by_label("Kick", exact=True)
        picker.click()
        page.get_by_role("option", name="front_right (stationary)").click()
        wait_for(lambda: tab.live.h.kick_file.value == "front_right (stationary)", "the pick")
        page.get_by_role("button", name="Kick the ball").click(timeout=60000)
        wait_for(lambda: tab.live.sim.request is not None, "the kick request", 60)
        wait_for(lambda: tab.live.results, "the kick's result", 300)
        assert md_text("front_right (stationary)") + ": ball rolled" in tab.live.results[0]
        text = page.get_by_text(re.compile(r"front_right \(stationary\): ball rolled")).first
        text.wait_for(timeout=60000)
        line = text.inner_text()
        metres = float(re.search(r"([0-9.]+) m", line).group(1))  # type: ignore[union-attr]
        assert "aligned after" in line and "met the ball" in line and "walking again" in line
        k = tab.live.sim.kick_outcome
        assert k is not None and k.done and k.kick == "front_right" and not k.failed
        assert k.type == "stationary" and not tab.live.sim.fell
        assert k.distance_m > 1.0 and abs(k.direction_deg) < 15.0
        assert metres == round(k.distance_m, 2)
        assert k.start_time_s is not None and k.start_time_s > 2.0
    finally:
        page.get_by_role("button", name="Pause live").click()
        wait_for(lambda: not tab.live.running.is_set(), "pause")
