import numpy as np
import pytest

from designer.kick.io import BODIES
from designer.motion.interpolate import SWING_SPEEDUP, interpolate, keyframes, sample_times
from designer.motion.trajectory import stance_of


def test_sample_times_cover_the_kick():
    t = sample_times(3.05, 100)
    assert t[0] == 0 and t[-1] == pytest.approx(3.05) and len(t) == 306
    assert sample_times(0.055, 100)[-1] == pytest.approx(0.055)


def on_grid(kick, step=0.01):
    """The kick with durations rounded to ``step`` s, so element ends fall on samples."""
    elements = [
        e.model_copy(update={"duration": round(e.duration / step) * step}) for e in kick.elements
    ]
    return kick.model_copy(update={"elements": elements})


def test_poses_hit_every_element_target(darwin, front_right):
    front_right = on_grid(front_right)
    path = interpolate(front_right, stance_of(darwin), 1000)
    key = keyframes(front_right, stance_of(darwin))
    for i, t_end in enumerate(path.boundaries):
        s = int(np.argmin(np.abs(path.t - t_end)))
        np.testing.assert_allclose(path.poses[s], key[i], atol=1e-9)


def swing_variant(kick):
    """The kick with its joint-space swing made a Cartesian one."""
    elements = [
        e.model_copy(update={"profile": "swing"}) if e.profile == "joint_swing" else e
        for e in kick.elements
    ]
    return kick.model_copy(update={"elements": elements})


def test_velocity_and_acceleration_are_continuous_at_boundaries(darwin, front_right):
    rate = 2000
    kick = swing_variant(front_right)
    path = interpolate(kick, stance_of(darwin), rate)
    v = np.diff(path.poses, axis=0) * rate
    dv = np.abs(np.diff(v, axis=0))  # per-sample velocity change, ~ acceleration / rate
    for t_b in path.boundaries[1:-1]:
        s = round(float(t_b) * rate) - 1  # the velocity change across the boundary
        neighbours = np.concatenate([dv[s - 4 : s - 1], dv[s + 2 : s + 5]]).max(axis=0)
        assert (dv[s] <= 1.5 * neighbours + 1e-6).all(), t_b


def test_swing_element_ends_at_peak_speed(darwin, front_right):
    front_right = swing_variant(front_right)
    i = next(k for k, e in enumerate(front_right.elements) if e.profile == "swing")
    element = front_right.elements[i]
    rate = 1000
    path = interpolate(front_right, stance_of(darwin), rate)
    foot = BODIES.index("right_foot")
    sel = path.element == i
    speed = np.linalg.norm(np.gradient(path.poses[:, foot, :3], 1 / rate, axis=0), axis=1)
    in_swing = speed[sel]
    assert np.argmax(in_swing) >= len(in_swing) - 2  # fastest at the end of the element
    key = keyframes(front_right, stance_of(darwin))
    mean = np.linalg.norm(key[i + 1, foot, :3] - key[i, foot, :3]) / element.duration
    assert in_swing.max() == pytest.approx(SWING_SPEEDUP * mean, rel=0.02)
    # a smooth element starts and ends at rest
    assert speed[path.element == 0][0] < 1e-6
