"""In Chromium: *Onion skin* (issue 23, item 4: ghost robots at the neighbouring elements' end
poses and the saved version) and *Compare with* (item 5: a second kick, or an earlier version,
as a ghost robot with its COM and ZMP, in the plots in a second colour, its figures beside the
edited kick's)."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import pytest

from server.editor.compared import HISTORY_PREFIX
from server.editor.panels.view_options import RUN_PREFIX

from ...conftest import wait_for
from .test_browser import (
    browser,
    designer,
    element_row,
    kick_plots,
    locked,
    open_editor,
    page,
    pick_option,
    plots_tab,
    set_number,
)

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _links(tab: Any, traj: Any, k: int) -> np.ndarray:
    """The robot's links (k, 2, 3) at sample ``k`` of ``traj``: what a ghost draws."""
    view = tab.view
    data = mujoco.MjData(view.model)
    data.qpos[:] = view.qpos_at(traj, k)
    mujoco.mj_kinematics(view.model, data)
    return np.asarray(data.xpos[view.links])


def _drawn(tab: Any, name: str) -> np.ndarray | None:
    g = tab.view.ghosts[name]
    return np.asarray(g.points) if g.visible else None


def test_onion_skin_neighbours_and_the_saved_version(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    onion = page.locator(
        "xpath=//label[normalize-space()='Onion skin']/following::input[@type='checkbox'][1]"
    )
    assert all(_drawn(tab, g) is None for g in ("previous", "next", "saved", "compare"))
    onion.check()
    wait_for(lambda: tab.view_options.onion, "Onion skin on")
    element_row(page, 2).click()
    wait_for(lambda: locked(tab, lambda: tab.session.selected == 2), "element 2 selected")
    traj = tab.session.preview(validate=False).traj

    def at_ends() -> bool:
        with tab.lock:
            prev, nxt = _drawn(tab, "previous"), _drawn(tab, "next")
        ends = [_links(tab, traj, round(traj.boundaries[i] * traj.rate)) for i in (2, 4)]
        return (
            prev is not None
            and nxt is not None
            and np.allclose(prev, ends[0], atol=1e-6)
            and np.allclose(nxt, ends[1], atol=1e-6)
        )

    wait_for(at_ends, "ghosts at the ends of elements 1 and 3")
    # the saved version: after an edit, the ghost stays where the saved kick is at this time
    saved = traj
    set_number(page, "Duration (s)", 0.5)  # element 2 (wind up) slower
    wait_for(lambda: tab.session.kick.elements[2].duration == 0.5, "the edit")
    with tab.lock:
        k = round(tab.player.t * saved.rate)
        ghost = _drawn(tab, "saved")
        edited = _links(tab, tab.session.preview(validate=False).traj, k)
    assert ghost is not None
    assert ghost == pytest.approx(_links(tab, saved, min(k, len(saved.t) - 1)), abs=1e-6)
    assert np.abs(ghost - edited).max() > 0.005  # beside the edited one, not on it
    onion.uncheck()
    wait_for(
        lambda: locked(tab, lambda: all(_drawn(tab, g) is None for g in ("previous", "next"))),
        "the onion skin hidden",
    )


def test_compare_with_another_kick_and_an_earlier_version(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    # Compare with: front_left, at the timeline's time, with its COM and ZMP
    pick_option(page, "Compare with", "front_left")
    wait_for(lambda: locked(tab, lambda: tab.compared is not None), "front_left compared")
    c = tab.compared
    assert c is not None and c.kick.name == "front_left"
    with tab.lock:
        k = min(round(tab.player.t * c.traj.rate), len(c.traj.t) - 1)
        ghost = _drawn(tab, "compare")
        com = np.asarray(tab.view.compare_com.position)
    assert ghost == pytest.approx(_links(tab, c.traj, k), abs=1e-6)
    assert com == pytest.approx(c.traj.com[k], abs=1e-6)
    # the plots: its COM, ZMP and joints in the second colour
    plots_tab(page)
    wait_for(
        lambda: "compared COM x" in kick_plots(page, "c.series.map(s => s.label)")[0],
        "the compared COM drawn",
    )
    labels = [s.get("label") for s in tab.plots.h.joints.series]
    assert "compared r_knee" in labels
    # the figures side by side
    table = tab.view_options.h.table.content
    assert "front\\_right" in table and "front\\_left" in table
    page.get_by_text("kick foot peak speed (m/s)").first.wait_for(timeout=30000)
    page.get_by_text("ZMP margin, least (mm)").first.wait_for(timeout=30000)
    # an earlier version of this kick: an edit saved, then compare with the one replaced
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.5)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.5, "the edit")
    page.get_by_role("button", name="Save", exact=True).first.click()
    wait_for(lambda: not tab.session.dirty, "saved")
    earlier = wait_for(  # listed once the save's callback is done (under the tab's lock)
        lambda: locked(
            tab,
            lambda: [o for o in tab.view_options.h.compare.options if o.startswith(HISTORY_PREFIX)],
        ),
        "the earlier version listed",
    )
    pick_option(page, "Compare with", earlier[0])
    wait_for(
        lambda: locked(tab, lambda: tab.compared is not None and tab.compared.label == earlier[0]),
        "the earlier version compared",
    )
    assert tab.compared is not None
    assert tab.compared.kick.elements[0].duration != 0.5  # the version before the edit
    pick_option(page, "Compare with", "nothing")
    wait_for(lambda: locked(tab, lambda: _drawn(tab, "compare") is None), "nothing compared")


def _simulate(page: Any, tab: Any, runs: int) -> Any:
    """Simulate from the Simulate tab; the outcome once the tab has ``runs`` simulations."""
    page.get_by_role("tab", name="Simulate").click()
    page.get_by_role("button", name="Simulate", exact=True).click()
    wait_for(
        lambda: locked(tab, lambda: len(tab.view_options.runs) == runs),
        f"simulation {runs}",
        timeout=300,
    )
    return tab.simulate.outcome


@pytest.mark.slow
def test_compare_with_an_earlier_simulation_side_by_side(designer: Any, page: Any) -> None:
    """Item 5: a second simulation run compared: its results beside the latest one's, the kick
    it simulated drawn as a ghost."""
    tab = open_editor(designer, page)
    first = _simulate(page, tab, 1)
    simulated = tab.session.kick
    assert not [o for o in tab.view_options.h.compare.options if o.startswith(RUN_PREFIX)]
    page.get_by_role("tab", name="Edit").click()
    set_number(page, "Duration (s)", 0.5)
    wait_for(lambda: tab.session.kick.elements[0].duration == 0.5, "the edit")
    second = _simulate(page, tab, 2)
    assert second.result is not first.result
    runs = [o for o in tab.view_options.h.compare.options if o.startswith(RUN_PREFIX)]
    assert runs == [
        f"{RUN_PREFIX}1: front_right, {first.result.distance_m:.2f} m"
    ]  # not the latest
    pick_option(page, "Compare with", runs[0])
    wait_for(lambda: locked(tab, lambda: tab.view_options.run is not None), "run 1 compared")
    c = tab.compared
    assert c is not None and c.kick == simulated  # the kick run 1 simulated, as a ghost
    assert _drawn(tab, "compare") is not None
    # the results side by side: run 2's (the latest) and run 1's, in the page
    page.get_by_text("peak servo torque (% of stall)").first.wait_for(timeout=30000)
    row = page.locator("tr", has_text="distance (m)").first
    cells = row.locator("td").all_inner_texts()
    assert cells[1:] == [f"{second.result.distance_m:.2f}", f"{first.result.distance_m:.2f}"]
    header = row.locator("xpath=ancestor::table[1]//th").all_inner_texts()
    assert header[1:] == [f"{RUN_PREFIX}2: front_right, {second.result.distance_m:.2f} m", runs[0]]
    pick_option(page, "Compare with", "nothing")
    wait_for(lambda: locked(tab, lambda: tab.view_options.run is None), "nothing compared")
    assert _drawn(tab, "compare") is None
