"""In Chromium: via poses (issue 23, item 1): *Add via at time* adds one where the kick foot is
at the timeline's time (the path stays), its handle is drawn there, dragging the handle's z
arrow lifts the pose and the drawn path (one undo step), Save writes it as format 4, *Delete
via* removes it; a torso's via pose gets the torso's path drawn over the element."""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np
import pytest

from server.editor.via_handles import VIA_SCALE

from ...conftest import wait_for
from .test_browser import browser, designer, locked, open_editor, page, pick_option, project

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _vias(tab: Any) -> list[Any]:
    return list(locked(tab, lambda: tab.session.kick.elements[1].via))


def _path(tab: Any) -> np.ndarray:
    return np.array(locked(tab, lambda: tab.view.path.points), dtype=float)


def _drag_z_arrow(page: Any, tab: Any, pixels: float) -> None:
    """Drag via handle 0 by its z arrow ``pixels`` up the screen."""
    g = tab.view.vias.controls[0]
    scale = VIA_SCALE * max(tab.session.robot.leg_length, 0.1)
    camera = tab.client.camera
    a = np.array(project(page, camera, g.position))
    up = np.array([0.0, 0.0, 0.6 * scale])
    grab = np.array(project(page, camera, np.asarray(g.position) + up))
    way = (grab - a) / np.linalg.norm(grab - a)
    page.mouse.move(*grab)
    page.mouse.down()
    for i in range(1, 6):
        page.mouse.move(*(grab + way * pixels * i / 5))
        time.sleep(0.2)
    page.mouse.up()


def test_add_drag_undo_save_and_delete_a_via_pose(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    # element 1 (lift the kick foot, left support), the timeline inside it
    with tab.lock:
        tab.select(1)
        traj = tab.session.preview(validate=False).traj
        start, end = float(traj.boundaries[1]), float(traj.boundaries[2])
        tab.player.t = round((start + 0.4 * (end - start)) * traj.rate) / traj.rate
        tab.refresh(validate=False)
        k = round(tab.player.t * traj.rate)
        foot = traj.right_foot[k].copy()
    before = _path(tab)
    page.get_by_role("button", name="Add via at time", exact=True).click()
    wait_for(lambda: len(_vias(tab)) == 1, "the via pose added")
    via = _vias(tab)[0]
    assert via.body == "right_foot" and via.t == pytest.approx(0.4, abs=1e-3)
    assert [via.pose.x, via.pose.y, via.pose.z] == pytest.approx(foot[:3], abs=1e-5)
    assert locked(tab, lambda: tab.session.kick.format) == "kick-designer.kick/4"
    # the path passes it already: adding it leaves the path as it was; the handle is on it
    np.testing.assert_allclose(_path(tab), before, atol=2e-4)
    wait_for(lambda: locked(tab, lambda: tab.view.vias.controls[0].visible), "the handle shown")
    assert np.asarray(tab.view.vias.controls[0].position) == pytest.approx(foot[:3], abs=1e-5)
    page.get_by_text("0 · right foot · t=0.40").first.wait_for(timeout=30000)
    # the torso's gizmo, away from the via handle; from the side, drag the handle's z arrow up
    pick_option(page, "Gizmo", "torso")
    pick_option(page, "Camera", "side")
    time.sleep(1.0)
    undo_depth = locked(tab, lambda: len(tab.session._undo))
    _drag_z_arrow(page, tab, 40)
    wait_for(
        lambda: locked(tab, lambda: not tab.view.dragging) and _vias(tab)[0].pose.z > via.pose.z,
        "the drag applied",
    )
    moved = _vias(tab)[0]
    assert moved.pose.z - via.pose.z > 0.005
    assert (moved.pose.x, moved.pose.y) == (via.pose.x, via.pose.y)  # z only
    assert np.abs(_path(tab) - before).max() > 0.003  # the drawn path follows
    assert locked(tab, lambda: len(tab.session._undo)) == undo_depth + 1  # one step a drag
    page.get_by_role("button", name="Undo", exact=True).click()
    wait_for(lambda: _vias(tab)[0].pose.z == via.pose.z, "the drag undone")
    page.get_by_role("button", name="Redo", exact=True).click()
    wait_for(lambda: _vias(tab)[0].pose.z == moved.pose.z, "the drag redone")
    # Save: the file holds the via pose, format 4
    page.get_by_role("button", name="Save", exact=True).first.click()
    path = designer.kicks_dir / "darwin_op" / "front_right.json"
    wait_for(lambda: '"via"' in path.read_text(), "the saved file")
    saved = json.loads(path.read_text())
    assert saved["format"] == "kick-designer.kick/4"
    assert saved["elements"][1]["via"][0]["pose"]["z"] == pytest.approx(moved.pose.z)
    # Delete via: gone, its handle hidden
    page.get_by_role("button", name="Delete via", exact=True).click()
    wait_for(lambda: _vias(tab) == [], "the via pose deleted")
    wait_for(lambda: locked(tab, lambda: not tab.view.vias.controls[0].visible), "handle hidden")
    # with the torso's gizmo shown, Add via adds the torso's: its path over the element is drawn
    page.get_by_role("button", name="Add via at time", exact=True).click()
    wait_for(lambda: [v.body for v in _vias(tab)] == ["torso"], "the torso's via pose")
    wait_for(lambda: locked(tab, lambda: tab.view.via_path.visible), "the torso's path drawn")
    points = np.array(locked(tab, lambda: tab.view.via_path.points), dtype=float).reshape(-1, 3)
    p = _vias(tab)[0].pose
    assert np.linalg.norm(points - [p.x, p.y, p.z], axis=1).min() < 0.003
