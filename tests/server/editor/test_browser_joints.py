"""In Chromium: an arm target typed in *Arms and head* (issue 23, item 2) moves the drawn
robot's arm, and the *Joints* picker's plots show the arm joint reaching it."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from ...conftest import wait_for
from .test_browser import (
    browser,
    designer,
    kick_plots,
    locked,
    open_editor,
    page,
    pick_option,
    plots_tab,
    set_number,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _hand(tab: Any) -> tuple[int, np.ndarray]:
    """The left forearm's body (the one l_el turns) and where the scene last drew it (m)."""
    view = tab.view
    body = int(
        view.model.jnt_bodyid[mujoco.mj_name2id(view.model, mujoco.mjtObj.mjOBJ_JOINT, "l_el")]
    )
    with view.mj._update_lock:
        return body, np.array(view.mj._last_body_xpos[0, body])


def _expected(tab: Any, body: int) -> np.ndarray:
    """Where the preview's trajectory puts ``body`` at the timeline's time (m)."""
    view = tab.view
    traj = tab.session.preview(validate=False).traj
    data = mujoco.MjData(view.model)
    data.qpos[:] = view.qpos_at(traj, round(tab.player.t * traj.rate))
    mujoco.mj_kinematics(view.model, data)
    return np.array(data.xpos[body])


def test_an_arm_target_moves_the_drawn_arm_and_the_joint_plots_show_it(
    designer: Any, page: Any
) -> None:
    tab = open_editor(designer, page)
    page.get_by_role("button", name="▶", exact=True).click()  # element 1: the time at its end
    wait_for(lambda: locked(tab, lambda: tab.session.selected == 1), "element 1 selected")
    body, before = _hand(tab)
    page.get_by_text("Arms and head", exact=True).click()  # unfold the folder
    set_number(page, "l_sho_pitch (°)", -60)
    wait_for(
        lambda: tab.session.kick.elements[1].joint_targets == {"l_sho_pitch": -60.0},
        "the arm target",
    )
    assert tab.session.kick.format == "kick-designer.kick/4"

    def arm_drawn() -> bool:
        with tab.lock:
            drawn, want = _hand(tab)[1], _expected(tab, body)
        return bool(np.allclose(drawn, want, atol=1e-6) and np.linalg.norm(drawn - before) > 0.02)

    wait_for(arm_drawn, "the forearm drawn where the arm target puts it")
    # the joint view: the arms and head, the shoulder at -60 degrees at element 1's end
    plots_tab(page)
    pick_option(page, "Joints", "arms and head")
    titles = kick_plots(page, "c.root.querySelector('.u-title').textContent")
    free = list(tab.session.robot.free_joints)

    def shown() -> bool:
        labels = kick_plots(page, "c.series.slice(2).map(s => s.label)")
        return labels[titles.index("Joints (°)")] == free

    wait_for(shown, "the arm and head joints plotted")
    k = 2 + free.index("l_sho_pitch")  # after the time and the element series
    drawn = kick_plots(page, f"Array.from(c.data[{k}])")[titles.index("Joints (°)")]
    assert min(drawn) == pytest.approx(-60.0, abs=0.5)
    speeds = kick_plots(page, "c.series.slice(2).map(s => s.label)")[
        titles.index("Joint speeds (% of the servo's no-load speed)")
    ]
    assert speeds == [*free, "no-load speed"]
