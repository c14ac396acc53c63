"""Swing-foot trajectories: step height at mid-swing, soft lift-off and landing."""

from __future__ import annotations

import numpy as np
import pytest

from designer import load_robot
from designer.walk import StepPlanner
from designer.walk.swing import foot_poses, return_profile


@pytest.fixture(scope="module")
def step():
    spec = load_robot("darwin_op").spec.walk
    planner = StepPlanner(spec)
    left, right = planner.stance()
    torso = planner.torso_point(left, right)
    return planner.step("left", left, right, torso, (0.3, 0.05, 0.6))


def test_swing_foot_reaches_the_step_height_at_mid_swing(step):
    ph1, ph2 = step.ph_single
    t = np.linspace(0, step.period, 2001)
    poses, _ = foot_poses(step, "right", t)
    mid = (ph1 + ph2) / 2 * step.period
    at_mid, _ = foot_poses(step, "right", [mid])
    assert step.step_height == load_robot("darwin_op").spec.walk.step_height_m > 0
    assert at_mid[0, 2] == pytest.approx(step.step_height, abs=1e-15)
    assert poses[:, 2].max() == pytest.approx(step.step_height, abs=1e-12)
    assert poses[:, 2].min() == 0.0
    # on the ground in double support, at the start and end poses
    ds = (t <= ph1 * step.period) | (t >= ph2 * step.period)
    assert np.all(poses[ds, 2] == 0.0)
    np.testing.assert_allclose(poses[0, [0, 1, 5]], step.right_start, atol=1e-15)
    np.testing.assert_allclose(poses[-1, [0, 1, 5]], step.right_end, atol=1e-15)


def test_swing_foot_lifts_off_and_lands_with_zero_velocity(step):
    ph1, ph2 = step.ph_single
    for t_contact in (ph1 * step.period, ph2 * step.period):
        _, vel = foot_poses(step, "right", [t_contact - 1e-9, t_contact, t_contact + 1e-9])
        np.testing.assert_allclose(vel, 0.0, atol=1e-12)
        # finite differences of the poses agree: the foot does not hit the ground moving
        h = 1e-6
        p, _ = foot_poses(step, "right", [t_contact - h, t_contact + h])
        assert np.max(np.abs(p[1] - p[0]) / (2 * h)) < 1e-6
    # the analytic velocity is the derivative of the poses everywhere
    t = np.linspace(0.03, 0.22, 97)
    h = 1e-6
    p0, _ = foot_poses(step, "right", t - h)
    p1, _ = foot_poses(step, "right", t + h)
    _, v = foot_poses(step, "right", t)
    np.testing.assert_allclose((p1 - p0) / (2 * h), v, atol=1e-6)


def test_support_foot_stays(step):
    t = np.linspace(0, step.period, 51)
    poses, vel = foot_poses(step, "left", t)
    np.testing.assert_array_equal(poses[:, [0, 1, 5]], np.tile(step.left_start, (51, 1)))
    assert np.all(poses[:, 2] == 0) and np.all(vel == 0)


def test_the_return_profile_leaves_at_the_strike_velocity_and_comes_back_to_rest():
    """The follow-through of an axis landing where it struck: r(0) = r(1) = 0, r'(0) = 1,
    r'(1) = 0, its turn-back 0.082 of the strike velocity at w = 1/5 (w(1-w)^3: 0.105)."""
    w = np.linspace(0.0, 1.0, 100001)
    r, dr = return_profile(w)
    assert r[0] == r[-1] == 0.0 and dr[0] == 1.0 and dr[-1] == 0.0
    np.testing.assert_allclose(np.gradient(r, w), dr, atol=1e-4)
    assert w[np.argmax(r)] == pytest.approx(0.2, abs=1e-4)
    assert r.max() == pytest.approx(0.2 * 0.8**4) and r.max() < 0.083
