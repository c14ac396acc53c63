"""The Live tab's sliders (server/editor/live.py)."""

from __future__ import annotations

import numpy as np

from designer.robot.platform import load_robot
from server.editor.live import SLIDER_STEPS, slider_range


def test_the_sliders_end_on_their_steps_within_the_walk_limits() -> None:
    """darwin_op's turning limit, half its 30° feet splay a 0.25 s step, is 1.047198 rad/s:
    the slider ends on its step below it (before, at velLimitA's 1.599999 rad/s, it showed
    -1.599999 … 1.599999)."""
    for robot_id in ("darwin_op", "op3"):
        lo, hi = load_robot(robot_id).spec.walk.velocity_limits
        low, high = slider_range(lo, hi)
        assert np.all(low >= lo - 1e-12) and np.all(high <= hi + 1e-12)
        assert np.all(hi - high < np.asarray(SLIDER_STEPS))
        assert np.all(low - lo < np.asarray(SLIDER_STEPS))
        for v, step in zip([*low, *high], [*SLIDER_STEPS, *SLIDER_STEPS], strict=True):
            assert abs(v / step - round(v / step)) < 1e-9
            assert v == round(v, 6)
    low, high = slider_range(*load_robot("darwin_op").spec.walk.velocity_limits)
    assert high[2] == 1.04 and low[2] == -1.04
    assert high[0] == 0.24  # a limit on the grid stays
