"""In Chromium: the gizmos (issue 23, item 8): only the chosen body's gizmo is shown (the
selected element's moving foot by default), a drag along the world x arrow changes x only,
snapping moves in whole millimetres, and in the body's own frame a drag along its x arrow moves
along the body's x axis only."""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pytest

from designer.frames import rpy_to_matrix
from designer.kick.io import BODIES

from ...conftest import wait_for
from .test_browser import browser, designer, locked, open_editor, page, pick_option, project

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _shown(tab: Any) -> set[str]:
    return {b for b in BODIES if locked(tab, lambda b=b: tab.view.gizmo(b).visible)}  # type: ignore[misc]


def _drag_x_arrow(page: Any, tab: Any, axis: np.ndarray, pixels: float) -> None:
    """Drag the right foot's gizmo by its arrow along ``axis`` (unit, world) ``pixels`` along
    the screen."""
    g = tab.view.gizmo("right_foot")
    scale = 0.6 * max(tab.session.robot.leg_length, 0.1)
    camera = tab.client.camera
    a = np.array(project(page, camera, g.position))
    grab = np.array(project(page, camera, np.asarray(g.position) + 0.6 * scale * axis))
    way = (grab - a) / np.linalg.norm(grab - a)
    page.mouse.move(*grab)
    page.mouse.down()
    for i in range(1, 6):
        page.mouse.move(*(grab + way * pixels * i / 5))
        time.sleep(0.2)
    page.mouse.up()


def _pose(tab: Any) -> np.ndarray:
    return np.array(locked(tab, lambda: tab.session.kick.elements[0].right_foot.as_tuple()))


def _settled(tab: Any, before: np.ndarray) -> np.ndarray:
    """The right foot's pose once a drag has changed it and its gesture has ended."""
    wait_for(
        lambda: locked(tab, lambda: not tab.view.dragging) and (_pose(tab) != before).any(),
        "the drag applied",
    )
    return _pose(tab)


def test_one_gizmo_world_and_local_frames_and_snapping(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    # element 0 (double support): the kick foot's gizmo only, not three overlapping ones
    assert tab.session.kick.elements[0].support == "double"
    wait_for(lambda: _shown(tab) == {"right_foot"}, "the kick foot's gizmo only")
    pick_option(page, "Gizmo", "torso")
    wait_for(lambda: _shown(tab) == {"torso"}, "the torso's gizmo only")
    pick_option(page, "Gizmo", "all")
    wait_for(lambda: _shown(tab) == set(BODIES), "all three")
    pick_option(page, "Gizmo", "right_foot")
    wait_for(lambda: _shown(tab) == {"right_foot"}, "the right foot's again")
    # from the side (x to the right on the screen), the world frame: the x arrow moves x only
    pick_option(page, "Camera", "side")
    time.sleep(1.0)
    assert tab.view.gizmo_frame == "world"
    before = _pose(tab)
    _drag_x_arrow(page, tab, np.array([1.0, 0.0, 0.0]), 40)
    after = _settled(tab, before)
    assert after[0] - before[0] > 0.01
    assert (after[1:] == before[1:]).all(), after - before  # y, z, roll, pitch, yaw unchanged
    # snapping: the move is a whole number of millimetres
    page.locator(
        "xpath=//label[normalize-space()='Snap (1 mm, 1°)']/following::input[@type='checkbox'][1]"
    ).check()
    wait_for(lambda: tab.view.snap, "snapping on")
    before = after
    _drag_x_arrow(page, tab, np.array([1.0, 0.0, 0.0]), 23)
    after = _settled(tab, before)
    moved_mm = 1000 * (after[0] - before[0])
    assert moved_mm >= 1 and moved_mm == pytest.approx(round(moved_mm), abs=1e-6)
    assert (after[1:] == before[1:]).all()
    # the local frame of a foot turned 30° (yaw): its x arrow moves along the foot's x axis
    with tab.lock:
        tab.session.set_field(0, "right_foot.yaw", 30.0)
        tab.refresh(validate=False)
    pick_option(page, "Gizmo frame", "local")
    wait_for(lambda: tab.view.gizmo_frame == "local", "the local frame")
    before = _pose(tab)
    axis = rpy_to_matrix(np.radians(before[3:6]))[:, 0]
    wait_for(
        lambda: (
            locked(
                tab, lambda: np.allclose(tab.view.gizmo("right_foot").wxyz[[1, 2]], 0.0, atol=1e-9)
            )
            and abs(tab.view.gizmo("right_foot").wxyz[3]) > 0.2
        ),
        "the gizmo turned with the foot",
    )
    _drag_x_arrow(page, tab, axis, 40)
    after = _settled(tab, before)
    local = rpy_to_matrix(np.radians(before[3:6])).T @ (after[:3] - before[:3])
    assert local[0] > 0.01 and local[1:] == pytest.approx(0.0, abs=1e-9), local
    assert abs(after[1] - before[1]) > 0.005  # world y moved with it: the foot's own axis
    assert (after[3:] == before[3:]).all()
