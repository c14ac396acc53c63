"""In Chromium: keyframe work on the element table (issue 23, item 3): copy a pose and paste it
into another element, mirror one element alone, split an element at the timeline's time."""

from __future__ import annotations

from typing import Any

import pytest

from designer.kick.io import BODIES
from designer.kick.mirror import mirror_pose

from ...conftest import wait_for
from .test_browser import browser, designer, element_row, locked, open_editor, page

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


def _keyframe(page: Any, op: str) -> None:
    page.get_by_role("button", name=op, exact=True).click()


def test_copy_paste_mirror_and_split(designer: Any, page: Any) -> None:
    tab = open_editor(designer, page)
    kick = tab.session.kick
    # copy element 3's poses (the strike), paste them into element 5
    element_row(page, 3).click()
    wait_for(lambda: tab.session.selected == 3, "element 3 selected")
    _keyframe(page, "Copy pose")
    element_row(page, 5).click()
    wait_for(lambda: tab.session.selected == 5, "element 5 selected")
    _keyframe(page, "Paste pose")
    copied = kick.elements[3].right_foot
    wait_for(lambda: tab.session.kick.elements[5].right_foot == copied, "pasted")
    pasted = tab.session.kick.elements[5]
    assert all(pasted.pose(b) == kick.elements[3].pose(b) for b in BODIES)
    assert pasted.duration == kick.elements[5].duration and pasted.label == kick.elements[5].label
    # mirror element 1 alone: its feet swap sides, reflected; its support swaps; the others stay
    element_row(page, 1).click()
    wait_for(lambda: tab.session.selected == 1, "element 1 selected")
    _keyframe(page, "Mirror element")
    wait_for(lambda: tab.session.kick.elements[1].support == "right", "element 1 mirrored")
    e = tab.session.kick.elements[1]
    assert e.left_foot == mirror_pose(kick.elements[1].right_foot)
    assert e.torso == mirror_pose(kick.elements[1].torso)
    assert tab.session.kick.elements[0] == kick.elements[0]
    page.get_by_role("button", name="Undo", exact=True).click()
    wait_for(lambda: tab.session.kick.elements[1] == kick.elements[1], "the mirror undone")
    # split element 4 (retract) at the middle of it: two elements, the same total duration,
    # the first ending where the robot was at that time
    traj = tab.session.preview(validate=False).traj
    start, end = float(traj.boundaries[4]), float(traj.boundaries[5])
    with tab.lock:
        tab.select(4)
        tab.player.t = round((start + end) / 2 * traj.rate) / traj.rate
        at = tab.player.t
    n = len(tab.session.kick.elements)
    _keyframe(page, "Split at time")
    wait_for(lambda: len(tab.session.kick.elements) == n + 1, "the element split")
    first, second = tab.session.kick.elements[4], tab.session.kick.elements[5]
    assert first.duration == pytest.approx(at - start, abs=1e-4)
    assert first.duration + second.duration == pytest.approx(kick.elements[4].duration, abs=1e-4)
    assert second.right_foot == kick.elements[4].right_foot
    k = round(at * traj.rate)
    assert first.right_foot.x == pytest.approx(traj.right_foot[k, 0], abs=1e-4)
    assert first.right_foot.z == pytest.approx(traj.right_foot[k, 2], abs=1e-4)
    assert locked(tab, lambda: tab.session.selected) == 4
    # Paste before any copy is refused with a message in a fresh tab
    other = open_editor(designer, page.context.new_page())
    with other.lock:
        other.kick_table.clipboard = None
    other_page = page.context.pages[-1]
    other_page.get_by_role("button", name="Paste pose", exact=True).click()
    other_page.get_by_text("nothing copied yet").first.wait_for(timeout=30000)
