"""In Chromium: the Simulate tab's results belong to the kick they were computed on (issue 19,
item 13), a walk-kick's readout names the step being played (14), and *Follow ball* keeps the
ball in view and gives the view back when it is unticked (15)."""

from __future__ import annotations

import re
import time
from typing import Any

import numpy as np

from ...conftest import wait_for
from .test_browser import (
    PAGE_WAIT_MS,
    browser,
    designer,
    file_tab,
    in_view,
    locked,
    longest_out_of_view,
    open_editor,
    open_path,
    page,
    set_number,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def test_opening_another_kick_clears_the_simulation_results(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    set_number(page, "Trials", 1)
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: tab.simulate.outcome is not None), "the simulation", timeout=300
    )
    shown = wait_for(lambda: locked(tab, lambda: tab.simulate.h.result.content), "the result")
    first_line = re.sub(r"<[^>]+>", "", shown.splitlines()[0]).replace("*", "")  # as shown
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


def _time_to(page: Any, tab: Any, t: float) -> None:
    """Type ``t`` (s) into the timeline's time box; wait until the tab's time is near it."""
    box = page.locator(
        "xpath=//label[normalize-space()='Time (s)']"
        "/following::input[contains(@class, 'mantine-NumberInput-input')][1]"
    )
    box.click()
    box.fill(f"{t:.2f}")
    box.press("Enter")
    wait_for(
        lambda: abs(tab.player.t - t) < 0.02,
        f"the timeline at {t:.2f} s",
        state=lambda: f"at {tab.player.t:.2f} s of {tab.player.h.scrubber.max:.2f} s",
    )


def test_a_walk_kick_plays_readout_names_the_plays_own_step(designer: Any, page: Any) -> None:
    tab = open_path(designer, page, "/kick/darwin_op/walk_front_right")
    page.get_by_text("darwin_op / walk_front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(lambda: locked(tab, tab.sim_visible), "the play shown", timeout=300)
    o = tab.simulate.outcome
    align, contact = o.result.align_time_s, o.result.align_time_s + o.result.start_time_s
    steps = o.steps
    assert steps is not None and align > 1.0
    for wanted, phase in ((0.5 * align, "walking to the ball"), (contact - 0.1, "kicking")):
        _time_to(page, tab, wanted)
        with tab.lock:
            t, text = tab.player.t, tab.player.h.now.content
        # the step the play's walk was in at t, from its recorded step starts
        i = int(np.searchsorted(steps.t, t, side="right")) - 1
        assert f"play: {phase} · step **{i}** {steps.names[i]}" in text.replace("\\", ""), text
        page.get_by_text(f"{phase} · step {i} {steps.names[i]}").first.wait_for(timeout=30000)
    assert steps.names[i] != "close-up step"  # the robot has not met the ball yet


STILL_S = 3.0
"""How long (s) the page's camera must hold still to be taken as settled: a page drawing software
WebGL on 2 loaded cores draws (and reports its camera) only every second or two, so half a
second of polls fell between two frames of the wheel's easing (a fresh-clone CI run at 5d2e827:
the settled zoom differed from the one kept in the playback)."""


def held_still(camera: Any, what: str) -> tuple[np.ndarray, np.ndarray]:
    """The page's camera (position, look-at) once it has held still for :data:`STILL_S`: a view
    the page eases into is not the view it settles on."""
    seen: list[tuple[float, np.ndarray]] = []

    def still() -> bool:
        now, view = time.monotonic(), np.concatenate([camera.position, camera.look_at])
        if not seen or not np.allclose(view, seen[-1][1], atol=1e-4):
            seen.append((now, view))  # the view changed: its time starts now
        return now - seen[-1][0] >= STILL_S

    wait_for(still, what, state=lambda: f"{[v for _, v in seen[-5:]]}")
    return seen[-1][1][:3].copy(), seen[-1][1][3:].copy()


def test_follow_ball_keeps_the_ball_in_view_at_the_users_zoom(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(lambda: locked(tab, tab.sim_visible), "the simulation shown", timeout=180)
    o = tab.simulate.outcome
    camera = tab.client.camera
    before = held_still(camera, "the view before Follow ball")
    follow = page.locator(
        "xpath=//label[normalize-space()='Follow ball']/following::input[@type='checkbox'][1]"
    )
    follow.check()
    wait_for(lambda: tab.player.following, "Follow ball on")
    # zoom out with the mouse wheel over the scene, as a user does
    distance = float(np.linalg.norm(camera.position - camera.look_at))
    box = page.locator("canvas").first.bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    for _ in range(5):
        page.mouse.wheel(0, 400)
    wait_for(
        lambda: np.linalg.norm(camera.position - camera.look_at) > 1.5 * distance, "zoomed out"
    )
    # the wheel's zoom eases out over several frames: wait until the page's camera holds still
    position, look_at = held_still(camera, "the zoom settled")
    with tab.lock:
        tab.player.t = 0.0
    page.get_by_role("button", name="Play", exact=True).click()
    samples: list[tuple[float, bool, float, int]] = []

    def sample() -> bool:
        if tab.player.playing:
            with tab.lock:
                ball = tab.view.sim_ball.position.copy()
                seen = in_view(camera, ball, margin=1.0)
                d = float(np.linalg.norm(camera.position - camera.look_at))
            samples.append((tab.player.t, seen, d, tab.player.frame))
        return not tab.player.playing and tab.player.t > o.t[-1] - 0.02

    wait_for(sample, "the playback to the simulation's end", timeout=120)
    # the camera is the page's report, which may come a frame after the ball moved: the ball
    # may be out of that view until the next frame, never longer
    assert samples and samples[-1][1], samples
    assert longest_out_of_view(samples) <= 1, samples
    zoomed = float(np.linalg.norm(position - look_at))  # the zoom as it settled
    assert zoomed > 1.5 * distance  # the user's zoom, not the view from before it
    assert all(abs(d - zoomed) < 0.05 * zoomed for _, _, d, _ in samples), samples  # kept
    ball_end = o.ball[-1] + tab.view.sim_offset
    # the page reports its camera a frame after the ball's last move
    wait_for(
        lambda: np.allclose(camera.look_at[:2], ball_end[:2], atol=0.01),
        "the camera on the ball at its end",
        state=lambda: f"looking at {camera.look_at}, the ball at {ball_end}",
    )
    # unticked: the camera goes back to the view from before Follow ball was ticked
    follow.uncheck()
    wait_for(lambda: not tab.player.following, "Follow ball off")
    wait_for(
        lambda: (
            np.allclose(camera.position, before[0], atol=1e-3)
            and np.allclose(camera.look_at, before[1], atol=1e-3)
        ),
        "the view from before",
        state=lambda: f"{camera.position} {camera.look_at}, before {before}",
    )
