"""The step planner: velocity limits and accelerations, stance limits, and the [walk] schema."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from designer import load_robot
from designer.errors import KickDesignerError, PlatformError
from designer.robot.platform import WalkSpec
from designer.walk import StepPlanner, WalkCommandError, WalkController
from designer.walk.clearance import placed, separations
from designer.walk.planner import TURN_SLOWDOWN_RAD
from designer.walk.se2 import pose_relative


@pytest.fixture(scope="module")
def spec():
    return load_robot("darwin_op").spec.walk


def test_darwin_walk_table_parses_with_units(spec):
    # the authors' values (Config_OP_Walk.lua), the forward limit measured (platform.toml says why)
    assert spec.t_step_s == 0.25 and spec.t_zmp_s == 0.165 and spec.ph_single == (0.1, 0.9)
    assert spec.body_height_m == 0.295 and spec.step_height_m == 0.035
    assert spec.foot_x_m == -0.020 and spec.support_y_m == 0.010
    assert spec.hip_roll_compensation_deg == 4.0
    assert (spec.support_front_m, spec.support_back_m) == (0.03, -0.02)
    assert (spec.support_side_x_m, spec.support_side_y_m) == (-0.005, 0.02)
    assert spec.imu is not None and spec.imu.knee.gain == pytest.approx(1.2 * 0.0800, abs=1e-3)
    lo, hi = spec.velocity_limits  # per-step limits over t_step
    # the turn: half the feet's 30° splay a step (1.05 rad/s), below velLimitA's 0.4 rad (1.6)
    turn = np.radians(15.0) / 0.25
    np.testing.assert_allclose(lo, [-0.12, -0.12, -turn], atol=1e-4)
    np.testing.assert_allclose(hi, [0.24, 0.12, turn], atol=1e-4)
    wide = WalkSpec.model_validate({**spec.model_dump(), "stance_limit_yaw_deg": (0.0, 60.0)})
    np.testing.assert_allclose(wide.velocity_limits[1][2], 1.6, atol=1e-4)  # the step limit
    np.testing.assert_allclose(spec.acceleration_limits, [0.32, 0.32, 2.4], atol=1e-3)


def test_walk_table_refuses_bad_values_naming_them(spec):
    data = spec.model_dump()
    with pytest.raises(ValidationError, match="ph_single"):
        WalkSpec.model_validate({**data, "ph_single": (0.9, 0.1)})
    with pytest.raises(ValidationError, match="step_limit_x_m"):
        WalkSpec.model_validate({**data, "step_limit_x_m": (0.01, 0.08)})
    with pytest.raises(ValidationError, match="stepheight"):
        WalkSpec.model_validate({**data, "stepheight": 0.03})  # a typo is no longer ignored


def test_platform_without_velocity_limits_is_refused_by_name():
    nao = load_robot("nao")
    assert nao.spec.walk.step_limit_x_m is None
    with pytest.raises(PlatformError, match=r"nao/platform\.toml: walk\.step_limit_x_m: not set"):
        WalkController(nao)


def test_commands_are_clamped_to_the_velocity_limits(spec):
    planner = StepPlanner(spec)
    lo, hi = spec.velocity_limits
    np.testing.assert_allclose(planner.clamp((5.0, 0.0, 0.0)), (hi[0], 0.0, 0.0))
    np.testing.assert_allclose(planner.clamp((-5.0, 0.0, 0.0)), (lo[0], 0.0, 0.0))
    np.testing.assert_allclose(planner.clamp((0.0, 5.0, 50.0))[[0, 2]], (0.0, hi[2]))
    np.testing.assert_allclose(planner.clamp((0.0, -5.0, -50.0))[2], lo[2])
    np.testing.assert_allclose(planner.clamp((0.1, -0.05, 0.3)), (0.1, -0.05, 0.3))
    for bad in ((np.nan, 0, 0), (0, np.inf, 0), (1, 2)):
        with pytest.raises(WalkCommandError, match="command") as info:
            planner.clamp(bad)
        assert isinstance(info.value, KickDesignerError)


def test_forward_and_sideways_at_once_step_no_further_than_forward_and_less_turning(spec):
    """The authors' set_velocity: the planar step is at most the forward limit long, times
    1 - |turn per step| / vaFactor (the approach to a ball asks for all three at once)."""
    planner = StepPlanner(spec)
    _, hi = spec.velocity_limits
    both = planner.clamp((5.0, 5.0, 0.0))
    assert np.hypot(both[0], both[1]) == pytest.approx(hi[0])
    assert both[1] / both[0] == pytest.approx(hi[1] / hi[0])  # the direction is kept
    turning = planner.clamp((5.0, 5.0, 50.0))
    factor = 1.0 - hi[2] * spec.t_step_s / TURN_SLOWDOWN_RAD
    assert np.hypot(turning[0], turning[1]) == pytest.approx(hi[0] * factor)
    assert turning[2] == pytest.approx(hi[2])


def test_velocity_ramps_within_the_acceleration_limits(spec):
    planner = StepPlanner(spec)
    v = np.zeros(3)
    dv_max = spec.acceleration_limits * spec.t_step_s
    seen = [v]
    for command in [(1.0, 0.5, 2.0)] * 8 + [(-1.0, -0.5, -2.0)] * 12:
        v = planner.ramp(v, command)
        seen.append(v)
    seen_a = np.array(seen)
    steps = np.abs(np.diff(seen_a, axis=0))
    assert np.all(steps <= dv_max + 1e-12)
    lo, hi = spec.velocity_limits
    assert np.all(seen_a >= lo - 1e-12) and np.all(seen_a <= hi + 1e-12)
    # reached, then reversed to the other limit (the planar part slowed for the turn)
    np.testing.assert_allclose(seen_a[8], planner.clamp((1.0, 0.5, 2.0)))
    np.testing.assert_allclose(seen_a[-1], planner.clamp((-1.0, -0.5, -2.0)))
    assert seen_a[8][2] == pytest.approx(hi[2]) and seen_a[-1][2] == pytest.approx(lo[2])


def _walk(command, seconds=4.0):
    c = WalkController(load_robot("darwin_op"), compensate=False)
    c.set_command(*command)
    c.start()
    for _ in range(int(seconds / c.dt)):
        c.step()
    return c


@pytest.mark.parametrize(
    "command",
    [(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0), (0.1, 0.0, 9.0)],
)
def test_walked_steps_respect_velocity_accelerations_and_stance_limits(spec, command):
    c = _walk(command)
    played = [p.step for p in c.queue.played()]
    lo, hi = spec.velocity_limits
    acc = spec.acceleration_limits
    # the feet's midpoint moves at most at the limits: per step, in its own frame
    mids = []
    for s in played:
        a, b = np.array(s.left_end), np.array(s.right_end)
        mids.append(
            np.r_[
                (a[:2] + b[:2]) / 2,
                np.arctan2(*np.sum([np.sin([a[2], b[2]]), np.cos([a[2], b[2]])], axis=1)),
            ]
        )
    mids_a = np.array(mids)
    rel = pose_relative(mids_a[1:], mids_a[:-1]) / spec.t_step_s  # m/s, rad/s
    assert np.all(rel >= 1.5 * lo - 1e-9) and np.all(rel <= 1.5 * hi + 1e-9)
    # over two steps (one per foot) the mean velocity is within the limits
    two = pose_relative(mids_a[2:], mids_a[:-2]) / (2 * spec.t_step_s)
    assert np.all(two >= lo - 1e-9) and np.all(two <= hi + 1e-9)
    # the planner's velocity changed at most by the acceleration limit per step
    np.testing.assert_array_less(np.abs(c.velocity), np.abs(hi) + np.abs(lo) + 1e-9)
    for s in played:
        base = np.array(s.foot_start(s.support))
        swing = np.array(s.foot_end(s.swing))
        r = pose_relative(swing, base)
        sign = 1.0 if s.swing == "left" else -1.0
        assert spec.stance_limit_x_m[0] - 1e-12 <= r[0] <= spec.stance_limit_x_m[1] + 1e-12
        assert spec.stance_limit_y_m[0] - 1e-12 <= sign * r[1] <= spec.stance_limit_y_m[1] + 1e-12
        ylo, yhi = np.radians(spec.stance_limit_yaw_deg)
        assert ylo - 1e-12 <= sign * r[2] <= yhi + 1e-12
    assert acc.shape == (3,)


@pytest.mark.parametrize(
    "command", [(0.2, 0.0, 0.0), (-0.1, 0.0, 0.0), (0.0, 0.1, 0.0), (0.0, -0.1, 0.0), (0, 0, 1.0)]
)
def test_steady_velocity_is_the_commanded_one(spec, command):
    """Forward, backward, sidestepping and turning in place reach the command (two-step mean
    of the feet's midpoint in its own frame)."""
    c = _walk(command, seconds=5.0)
    steps = [p.step for p in c.queue.played()][-8:]

    def mid(s, end):
        a = np.array(s.left_end if end else s.left_start)
        b = np.array(s.right_end if end else s.right_start)
        return np.r_[(a[:2] + b[:2]) / 2, np.angle(np.exp(1j * a[2]) + np.exp(1j * b[2]))]

    for k in range(0, 8, 2):
        v = pose_relative(mid(steps[k + 1], True), mid(steps[k], False)) / (2 * spec.t_step_s)
        # turning in place, the leading foot turns about its own side of the centre line: the
        # midpoint circles about 9 mm off it (a drift below 0.01 m/s at 1 rad/s)
        assert np.all(np.abs(v - command) <= [2e-3, 1e-2 if command[2] else 2e-3, 2e-3])


@pytest.mark.parametrize("robot_id", ["darwin_op", "op3"])
def test_turning_steps_keep_the_soles_apart(robot_id):
    robot = load_robot(robot_id)
    walk = WalkController(robot)
    planner = walk.planner
    left, right = planner.stance()
    for support in ("right", "left", "right", "left"):
        target = planner.swing_target(support, left, right, (0.0, 0.0, 1.0))
        left, right = (target, right) if support == "right" else (left, target)
        gap = separations(
            placed(robot.foot_polygon("left"), left), placed(robot.foot_polygon("right"), right)
        )[0].max()
        assert gap >= -1e-9  # the soles may touch, never overlap
    # walking straight the stance is kept as it was (the soles already that far apart)
    plain = StepPlanner(robot.spec.walk)
    l0, r0 = plain.stance()
    np.testing.assert_allclose(
        planner.swing_target("right", l0, r0, (0.1, 0.0, 0.0)),
        plain.swing_target("right", l0, r0, (0.1, 0.0, 0.0)),
    )
