"""In Chromium: the View folder's camera (issue 23, item 6): *Reset view* after the user orbits,
the presets (front, side, top, follow the kick foot), and the simulated robot drawn beside the
preview, not in front of it, from the framing view and every preset."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from server.editor.camera import PRESETS, preset_direction

from ...conftest import wait_for
from .test_browser import browser, designer, locked, open_editor, page, pick_option, project

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _looks_along(camera: Any, direction: np.ndarray) -> bool:
    """True when the camera looks from ``direction`` (unit, look-at point → camera)."""
    seen = np.asarray(camera.position) - np.asarray(camera.look_at)
    return bool(np.dot(seen / np.linalg.norm(seen), direction) > 0.999)


def _screen_boxes(page: Any, tab: Any) -> tuple[np.ndarray, np.ndarray]:
    """The pixel boxes (x0, y0, x1, y1) of the preview robot's bodies and of the simulated
    robot's (the same pose drawn at the simulated robot's place), as the camera shows them."""
    view = tab.view
    data = mujoco.MjData(view.model)
    data.qpos[:] = view.qpos_at(tab.session.preview(validate=False).traj, 0)
    mujoco.mj_kinematics(view.model, data)
    bodies = data.xpos[1:]
    boxes = []
    for offset in (np.zeros(3), view.sim_offset):
        px = np.array([project(page, tab.client.camera, p + offset) for p in bodies])
        boxes.append(np.array([*px.min(axis=0), *px.max(axis=0)]))
    return boxes[0], boxes[1]


def _apart(a: np.ndarray, b: np.ndarray) -> bool:
    """True when two pixel boxes do not overlap."""
    return bool(a[2] < b[0] or b[2] < a[0] or a[3] < b[1] or b[3] < a[1])


def test_reset_view_presets_and_the_simulated_robot_beside_the_preview(
    designer: Any, page: Any
) -> None:
    tab = open_editor(designer, page)
    camera = tab.client.camera
    framed = (camera.position.copy(), camera.look_at.copy())
    # the framing view: the simulated robot's place is beside the preview on the screen
    wait_for(lambda: _apart(*_screen_boxes(page, tab)), "the two robots apart (framing view)")
    # the user orbits with the mouse: the view changes; Reset view gives the framing back
    box = page.locator("canvas").first.bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.3, box["y"] + box["height"] * 0.5)
    page.mouse.down()
    for i in range(1, 8):
        page.mouse.move(box["x"] + box["width"] * (0.3 + 0.04 * i), box["y"] + box["height"] * 0.4)
    page.mouse.up()
    wait_for(lambda: np.linalg.norm(camera.position - framed[0]) > 0.05, "the camera orbited", 60)
    page.get_by_role("button", name="Reset view", exact=True).click()
    wait_for(
        lambda: (
            np.allclose(camera.position, framed[0], atol=2e-3)
            and np.allclose(camera.look_at, framed[1], atol=2e-3)
        ),
        "the framing view back",
        state=lambda: f"camera at {camera.position}, looking at {camera.look_at}",
    )
    # the presets: from the front, the kick foot's side (right: −y) and above; from each the
    # simulated robot stands beside the preview
    for preset in ("front", "side", "top"):
        pick_option(page, "Camera", preset)
        direction = preset_direction(preset, "right")
        wait_for(lambda d=direction: _looks_along(camera, d), f"the {preset} view")  # type: ignore[misc]
        wait_for(lambda: _apart(*_screen_boxes(page, tab)), f"the robots apart ({preset})")
    assert preset_direction("side", "right")[1] < -0.9  # the right foot's side
    # follow the kick foot: the camera looks at the kick foot as the time moves
    pick_option(page, "Camera", "follow kick foot")
    assert PRESETS[-1] == "follow kick foot"
    traj = tab.session.preview(validate=False).traj
    with tab.lock:
        tab.select(3)  # the strike's end: the right foot far forward
    foot = traj.right_foot[round(tab.player.t * traj.rate), :2]
    wait_for(
        lambda: locked(tab, lambda: np.allclose(camera.look_at[:2], foot, atol=1e-3)),
        "the camera on the kick foot",
        state=lambda: f"looking at {camera.look_at}, the foot at {foot}",
    )
    assert abs(foot[0] - traj.right_foot[0, 0]) > 0.03  # it moved with the foot
    assert _looks_along(camera, preset_direction("follow kick foot", "right"))
    pick_option(page, "Camera", "front right")
    page.get_by_role("button", name="Reset view", exact=True).click()
    wait_for(lambda: tab.view_options.h.camera.value == "front right", "the picker reset")
    assert camera.look_at == pytest.approx(framed[1], abs=2e-3)
