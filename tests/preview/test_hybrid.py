"""The hybrid controller (paper V): walk → preview kick → walk, in the library (no MuJoCo)."""

from __future__ import annotations

import numpy as np
import pytest

from designer import load_kick, load_robot
from designer.kick.io import Kick
from designer.motion.trajectory import generate
from designer.preview.hybrid import HybridController
from designer.preview.kick_plan import (
    PreviewKickError,
    kick_support,
    plan_preview_kick,
    strike_element,
)
from designer.walk.analytic_zmp import ComState

KICK = "kicks/darwin_op/preview_front_right.json"
JUMP = (1e-3, 1e-2, 0.1)  # the bounds: m, m/s, m/s²


def _jumps(a: ComState, b: ComState) -> np.ndarray:
    return np.array(
        [
            np.abs(np.asarray(a.position) - b.position).max(),
            np.abs(np.asarray(a.velocity) - b.velocity).max(),
            np.abs(np.asarray(a.acceleration) - b.acceleration).max(),
        ]
    )


def _run(command: tuple[float, float, float], trigger_s: float = 2.0, seconds: float = 6.0):
    robot = load_robot("darwin_op")
    kick = load_kick(KICK)
    h = HybridController(robot)
    h.reset()
    h.set_command(*command)
    h.start()
    com, modes, t = [], [], []
    for i in range(round(seconds / h.dt)):
        if abs(i * h.dt - trigger_s) < 1e-9:
            h.preview_kick(kick)
        t.append(h.time)
        h.step()
        assert h.last_poses is not None
        com.append(h.last_poses.com[0].copy())
        modes.append(h.mode)
    return h, np.array(t), np.array(com), modes


@pytest.mark.parametrize("command", [(0.0, 0.0, 0.0), (0.12, 0.0, 0.0), (0.20, 0.0, 0.0)])
def test_com_is_continuous_across_both_switches_and_the_walk_resumes(command):
    h, t, com, modes = _run(command)
    plan = h.plan
    assert plan is not None and not h.kicking
    assert "preview" in modes and modes[-1] == "walk"
    played = h.walk.queue.played()
    # switch in (eq. 13): the preview starts from the walk's COM state at its last step's end
    before = next(p for p in played if abs(p.time + p.step.period - plan.start.time) < 1e-9)
    assert before.step.support == "right"  # the kick stands on the left foot
    assert np.all(_jumps(plan.state_at(0), before.segment.state(before.step.period)) < 1e-9)
    # switch back (eq. 14/15): the preview meets the walk's expected state within the bounds,
    # and the walk continues from the preview's state
    out = plan.state_at(plan.switch)
    assert np.all(_jumps(out, plan.target) < JUMP), _jumps(out, plan.target)
    after = next(p for p in played if abs(p.time - plan.end_time) < 1e-9)
    assert after.step is plan.resume_steps[0]
    assert np.all(_jumps(after.segment.state(0.0), out) < 1e-9)
    # the sampled COM has no step at either switch: no sample-to-sample move beyond 0.4 m/s
    # (the walk's own COM moves under 0.25 m/s) and no velocity jump beyond 0.03 m/s per tick
    speed = np.abs(np.diff(com, axis=0)) / h.dt
    assert speed.max() < 0.4, speed.max()
    accel = np.abs(np.diff(speed, axis=0))
    for switch in (plan.start.time, plan.end_time):
        k = int(np.argmin(np.abs(t - switch)))
        assert accel[k - 3 : k + 3].max() < 0.03, (switch, accel[k - 3 : k + 3].max())
    # the walk goes on at the commanded velocity
    np.testing.assert_allclose(h.walk.velocity, command, atol=1e-12)
    steps = [p for p in played if p.time >= plan.end_time + 1.0]
    assert len(steps) >= 4
    a, b = steps[0], steps[-1]
    mid = [0.5 * (np.array(s.step.left_start) + np.array(s.step.right_start)) for s in (a, b)]
    speed_x = (mid[1][0] - mid[0][0]) / (b.time - a.time)
    assert speed_x == pytest.approx(command[0], abs=0.02)


def test_the_kick_foot_follows_the_file_relative_to_the_support_foot():
    """At the strike the kick foot stands where the file puts it relative to the left foot."""
    h, _, _, _ = _run((0.12, 0.0, 0.0))
    plan = h.plan
    assert plan is not None
    kick = load_kick(KICK)
    e = kick.elements[strike_element(kick)]
    k = plan.samples.strike
    left, right = plan.samples.left[k], plan.samples.right[k]
    rel = right[:3] - left[:3]
    yaw = left[5]
    c, s = np.cos(yaw), np.sin(yaw)
    local = np.array([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1], rel[2]])
    np.testing.assert_allclose(
        local, [e.right_foot.x - e.left_foot.x, e.right_foot.y - e.left_foot.y, e.right_foot.z],
        atol=1e-3,
    )  # fmt: skip
    # the support foot never moves during the kick
    assert np.ptp(plan.samples.left, axis=0).max() < 1e-12
    # the ZMP reference is at the left sole outline's centre in single support (ROBOTIS' foot:
    # 9.5 mm outboard of the ankle)
    single = plan.samples.support == 1
    cx, cy = load_robot("darwin_op").foot_centre("left")
    centre = left[:2] + np.array([c * cx - s * cy, s * cx + c * cy])
    np.testing.assert_allclose(plan.samples.reference[single][5:], centre[None].repeat(
        single.sum() - 5, axis=0), atol=1e-12)  # fmt: skip


def test_bad_kicks_are_refused_by_name():
    robot = load_robot("darwin_op")
    h = HybridController(robot)
    stationary = load_kick("kicks/darwin_op/front_right.json")
    with pytest.raises(PreviewKickError, match="type"):
        h.preview_kick(stationary)
    kick = load_kick(KICK)
    data = kick.model_dump()
    data["elements"][1]["support"] = "right"
    both = Kick.model_validate(data)
    with pytest.raises(PreviewKickError, match="support"):
        kick_support(both)
    h.preview_kick(kick)
    with pytest.raises(PreviewKickError, match="already"):
        h.preview_kick(kick)


def test_bench_has_its_hybrid_rows():
    """``kick-designer bench --only hybrid``: step times walking and in the kick, the trigger and
    the handover tick; the kick's ticks only index the plan (far cheaper than the walk's IK)."""
    from designer.tools.bench import bench_hybrid

    figures = bench_hybrid()
    keys = ("hybrid_walk_step_us", "hybrid_preview_step_us", "hybrid_trigger_ms")
    assert all(figures[k] > 0 for k in (*keys, "hybrid_handover_plan_ms"))
    assert figures["hybrid_preview_step_us"] < figures["hybrid_walk_step_us"]


def test_a_preview_kicks_arm_targets_are_in_its_joint_targets():
    """Format 4 joint_targets reach the hybrid controller's targets during the preview kick
    (the kick's generated arm angles, sample by sample)."""
    robot = load_robot("darwin_op")
    kick = load_kick(KICK)
    els = list(kick.elements)
    i = strike_element(kick)
    els[i] = els[i].model_copy(update={"joint_targets": {"l_sho_pitch": -40.0}})
    arms = kick.model_copy(update={"format": "kick-designer.kick/4", "elements": els})
    h = HybridController(robot)
    h.reset()
    h.start()
    for _ in range(round(2.0 / h.dt)):
        h.step()
    h.preview_kick(arms)
    for _ in range(round(3.0 / h.dt)):  # the kick starts after a step on the kick foot
        h.step()
        if h.plan is not None:
            break
    plan = h.plan
    assert plan is not None
    traj = generate(arms, robot, robot.control_rate)
    j = robot.joint_names.index("l_sho_pitch")
    k = plan.samples.strike
    assert np.degrees(plan.q[k, j]) == pytest.approx(-40.0, abs=0.5)
    np.testing.assert_allclose(plan.q[:, j], traj.q[: len(plan.q), j], atol=1e-12)


def _local_kick_foot(plan, k: int) -> np.ndarray:
    """The right (kick) sole's x, y in the left (support) sole's frame at sample ``k``."""
    left, right = plan.samples.left[k], plan.samples.right[k]
    rel = right[:2] - left[:2]
    c, s = np.cos(left[5]), np.sin(left[5])
    return np.array([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1]])


def test_the_strike_follows_a_ball_seen_beyond_the_aim():
    """aim_strike before the wind-up: the kick foot meets the ball where it was seen (the strike
    moved by the offset), leaves the ground and lands where it did, on the same COM plan."""
    robot = load_robot("darwin_op")
    kick = load_kick(KICK)
    h = HybridController(robot)
    h.reset()
    h.set_command(0.12, 0.0, 0.0)
    h.start()
    for i in range(round(4.0 / h.dt)):
        if i == round(2.0 / h.dt):
            h.preview_kick(kick)
        h.step()
        if h.mode == "handing_over":
            break
    before = h.plan
    assert before is not None and h.mode == "handing_over"
    assert h.aim_strike((0.02, 0.005))
    after = h.plan
    assert after is not before and h.plans[-1] is after
    k = after.samples.strike
    np.testing.assert_allclose(
        _local_kick_foot(after, k) - _local_kick_foot(before, k), [0.02, 0.005], atol=1e-9
    )
    np.testing.assert_allclose(
        np.array(after.strike_in_support) - before.strike_in_support, [0.02, 0.005, 0.0]
    )
    for j in (0, 5, after.samples.n - 1):  # the lift's start and the landing stay
        np.testing.assert_allclose(_local_kick_foot(after, j), _local_kick_foot(before, j))
    np.testing.assert_allclose(after.run.state, before.run.state)
    assert not np.allclose(after.q[k], before.q[k])
    # what a whole new plan with the same offset gives: the same COM plan, feet and targets
    full = plan_preview_kick(
        kick, robot, before.start, h.walk.planner, before.velocity, before.jerk,
        compensate=h.compensate, trajectory=h._trajectory, strike_offset=(0.02, 0.005),
    )  # fmt: skip
    assert full.strike_offset == after.strike_offset
    np.testing.assert_array_equal(full.samples.reference, after.samples.reference)
    np.testing.assert_array_equal(full.run.state, after.run.state)
    np.testing.assert_array_equal(full.samples.right, after.samples.right)
    np.testing.assert_allclose(full.q, after.q, atol=1e-12)
    # a far offset is held to the limit; once the foot winds up, the strike stays
    assert h.aim_strike((0.5, 0.0))
    assert h.plan is not None and h.plan.strike_offset[0] <= 0.03 + 1e-12
    h.mode, h._k = "preview", after.samples.strike
    assert not h.aim_strike((0.01, 0.0))
