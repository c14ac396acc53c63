"""The swing foot's measured landing and the swing target correction (designer/walk/landing.py),
and what it buys in MuJoCo: the walk goes where it is told (issue 22, item 3)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from designer.frames import pose_to_transform
from designer.robot.ik import solver_for
from designer.robot.platform import Robot, load_robot
from designer.sim.walk_run import WalkCommand, WalkOptions, simulate_walk
from designer.walk.controller import WalkController
from designer.walk.landing import (
    GAIN,
    LIMIT,
    LandingCorrection,
    measured_landing,
    swing_travel,
    travel_size,
    turning,
)
from designer.walk.queue import Played
from designer.walk.se2 import pose_global, pose_relative
from designer.walk.step import other


def legs_q(robot: Robot, left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Joint angles (nj,) putting the soles at planar poses ``left``, ``right`` (3,) under the
    walk's torso (its height and tilt, between the feet)."""
    w = robot.spec.walk
    mid = (left + right) / 2
    torso = np.array([[mid[0], mid[1], w.body_height_m, 0.0, np.radians(w.body_tilt_deg), 0.0]])
    feet = {}
    for side, p in (("left", left), ("right", right)):
        feet[side] = pose_to_transform(np.array([[p[0], p[1], 0.0, 0.0, 0.0, p[2]]]))
    legs = solver_for(robot).solve(pose_to_transform(torso), feet)
    q = robot.q_stance.copy()
    for side, sol in legs.items():
        q[robot.leg_index[side]] = sol.q[0]
    return q


def test_the_measured_landing_is_the_soles_relative_pose(darwin):
    """Within 1 mm and 1 mrad: the encoders' forward kinematics (pinocchio) against the poses
    the analytic IK solved for."""
    left, right = np.array([0.05, 0.04, 0.1]), np.array([-0.01, -0.035, -0.05])
    q = legs_q(darwin, left, right)
    np.testing.assert_allclose(
        measured_landing(darwin, q, "left"), pose_relative(left, right), atol=1e-3
    )
    np.testing.assert_allclose(
        measured_landing(darwin, q, "right"), pose_relative(right, left), atol=1e-3
    )


def walking_steps(
    robot: Robot, command: tuple[float, float, float] = (0.1, 0.0, 0.0)
) -> tuple[Played, Played]:
    """(previous, current): two walking steps of the controller's own plan under ``command``
    (m/s, m/s, rad/s), the current one at its start."""
    walk = WalkController(robot, feedback=False)
    walk.set_command(*command)
    walk.start()
    while True:
        walk.step()
        history = walk.queue.played()
        if len(history) > 1 and history[-1].step.kind == history[-2].step.kind == "walk":
            return history[-2], history[-1]


def test_a_short_landing_moves_the_swing_target_by_half_the_error_once_a_step(darwin):
    previous, current = walking_steps(darwin)
    landed = current.step.support
    base = np.asarray(previous.step.foot_start(other(landed)))
    planned = np.asarray(previous.step.foot_end(landed))
    travel = pose_relative(planned, base) - pose_relative(previous.step.foot_start(landed), base)
    length = float(np.hypot(travel[0], travel[1]))
    short = pose_global(pose_relative(planned, base) - [0.01, 0.0, 0.0], base)  # 1 cm short
    feet = {landed: short, other(landed): base}
    q = legs_q(darwin, feet["left"], feet["right"])
    fix = LandingCorrection(darwin)
    single = current.time + current.step.ph_single[0] * current.step.period
    fix.measure(current, previous, single - 0.01, q)  # double support: not yet
    assert not fix.offsets[landed].any()
    fix.measure(current, previous, single, q)
    np.testing.assert_allclose(fix.offsets[landed], [GAIN * 0.01, 0, 0], atol=1e-3)
    assert fix.sizes[landed][0] == pytest.approx(GAIN * length)
    fix.measure(current, previous, single + 0.05, q)  # once a step
    np.testing.assert_allclose(fix.offsets[landed], [GAIN * 0.01, 0, 0], atol=1e-3)
    for _ in range(40):  # the same error each step (the servos never follow): it integrates,
        fix._measured = None  # bounded
        fix.measure(current, previous, single, q)
    assert fix.offsets[landed][0] == pytest.approx(LIMIT[0])


def test_the_offset_fades_in_along_the_swing_within_the_stance_limits(darwin):
    _, current = walking_steps(darwin)
    step = current.step
    swing = other(step.support)
    base = np.asarray(step.foot_start(step.support))
    start, end = np.zeros(6), np.zeros(6)
    start[[0, 1, 5]] = step.foot_start(swing)
    end[[0, 1, 5]] = step.foot_end(swing)
    rel_start, rel_end = pose_relative(start[[0, 1, 5]], base), pose_relative(end[[0, 1, 5]], base)
    length = float(np.hypot(*(rel_end - rel_start)[:2]))
    fix = LandingCorrection(darwin)
    fix.offsets[swing] = np.array([0.01, 0.0, 0.0])
    fix.sizes[swing] = np.array([2 * length, 2 * length, 0.0])  # learnt on strides twice as long
    lift_off = current.time + step.ph_single[0] * step.period
    touchdown = current.time + step.ph_single[1] * step.period
    np.testing.assert_allclose(fix.swing_pose(current, lift_off, start), start, atol=1e-12)
    moved = pose_relative(fix.swing_pose(current, touchdown, end)[[0, 1, 5]], base)
    np.testing.assert_allclose(moved - rel_end, [0.005, 0, 0], atol=1e-9)  # half of it
    fix.sizes[swing] = np.array([length, length, 0.0])
    far = end.copy()
    far[0] += 0.2  # beyond the stance limit: clamped to it
    moved = pose_relative(fix.swing_pose(current, touchdown, far)[[0, 1, 5]], base)
    assert moved[0] == pytest.approx(darwin.spec.walk.stance_limit_x_m[1])


def test_a_slow_turns_landing_is_measured_in_x_and_y_for_turning_steps_only(darwin):
    """A slow turn's steps move the swing foot a few mm (under the 1 cm from which a stride's
    landing is measured): their x and y errors go into the turn offsets, which only turning
    steps take; a stride's offset is left as it was."""
    turn = 0.25 * float(darwin.spec.walk.velocity_limits[1][2])
    previous, current = walking_steps(darwin, (0.0, 0.0, turn))
    assert turning(travel_size(swing_travel(previous.step)))
    landed = current.step.support
    base = np.asarray(previous.step.foot_start(other(landed)))
    planned = pose_relative(np.asarray(previous.step.foot_end(landed)), base)
    off = pose_global(planned - [0.0, 0.004, 0.0], base)  # landed 4 mm to the right
    feet = {landed: off, other(landed): base}
    fix = LandingCorrection(darwin)
    single = current.time + current.step.ph_single[0] * current.step.period
    fix.measure(current, previous, single, legs_q(darwin, feet["left"], feet["right"]))
    np.testing.assert_allclose(fix.turn_offsets[landed], [0.0, GAIN * 0.004], atol=5e-4)
    assert not fix.offsets[landed][:2].any()  # a stride's offset: untouched
    assert fix.turn_sizes[landed] > 0.0
    np.testing.assert_allclose(fix.offset(previous.step)[:2], fix.turn_offsets[landed], atol=1e-12)
    _, stride = walking_steps(darwin)
    assert not turning(travel_size(swing_travel(stride.step)))
    swing = other(stride.step.support)
    fix.turn_offsets[swing][:] = [0.01, 0.01]
    fix.turn_sizes[swing] = 0.1  # learnt: a turning step would take it
    assert not fix.offset(stride.step)[:2].any()


@pytest.mark.slow
@pytest.mark.parametrize("robot_id", ["darwin_op", "op3"])
def test_turning_slowly_the_walk_stays_on_the_spot(robot_id):
    """A quarter of the turning limit for 10 s, either way: within 0.01 m/s of standing still
    forward and sideways, and 15 % of the turn rate (issue 22 item 3; before the turn offsets
    darwin_op drifted 0.035 m/s sideways, op3 0.019)."""
    robot = load_robot(robot_id)
    turn = 0.25 * float(robot.spec.walk.velocity_limits[1][2])
    for w in (turn, -turn):
        r = simulate_walk(robot, [WalkCommand(0.0, 0.0, w, 10.0)]).result
        assert not r.fell
        drift = np.abs(r.displacement_m[:2]) / r.commanded_s  # forward, left
        assert (drift < 0.01).all(), (robot_id, w, r.displacement_m)
        assert abs(r.mean_yaw_rate_radps - w) < 0.15 * abs(w), (robot_id, w)


SPEEDS = {
    "darwin_op": [(0.16, 0.0), (0.0, 0.06)],
    "op3": [(0.12, 0.0), (0.0, 0.05)],
}
"""Commands (vx, vy m/s) walked 10 s: half the platform's forward and sideways limits."""


@pytest.mark.slow
@pytest.mark.parametrize("robot_id", list(SPEEDS))
def test_the_walk_goes_where_it_is_told_forward_and_sideways(robot_id):
    """Within 15 % of the command (issue 22 item 3; before the landing correction darwin_op
    made 0.37x at the authors' walk, op3 1.6x forward)."""
    robot = load_robot(robot_id)
    for vx, vy in SPEEDS[robot_id]:
        r = simulate_walk(robot, [WalkCommand(vx, vy, 0.0, 10.0)]).result
        assert not r.fell
        got = r.displacement_m[0] / r.commanded_s if vx else r.mean_lateral_mps
        want = vx or vy
        assert abs(got - want) < 0.15 * want, (robot_id, vx, vy, got)


@pytest.mark.slow
@pytest.mark.parametrize("timestep", [0.001, 0.00025])
def test_the_authors_walk_at_top_speed_sideways_and_starting_and_stopping(darwin, timestep):
    """darwin_op at the authors' [walk] (body height 0.295, tilt 20 deg, tZmp 0.165, step height
    0.035): 20 s at the top forward speed, a sidestep, stops and starts, no fall, at the default
    physics step and a 4x finer one (issue 22 item 2)."""
    opts = WalkOptions(timestep=timestep)
    top = float(darwin.spec.walk.velocity_limits[1][0])
    forward = simulate_walk(darwin, [WalkCommand(top, 0.0, 0.0, 20.0)], opts).result
    assert not forward.fell and forward.stopped
    assert forward.displacement_m[0] / forward.commanded_s > 0.85 * top
    side = simulate_walk(darwin, [WalkCommand(0.0, 0.1, 0.0, 4.0)], opts).result
    assert not side.fell and side.displacement_m[1] > 0.3
    go, stand = WalkCommand(0.15, 0.0, 0.0, 2.0), WalkCommand(0.0, 0.0, 0.0, 1.0)
    again = simulate_walk(darwin, [go, stand, go, stand, go], opts).result
    assert not again.fell and again.stopped and again.displacement_m[0] > 0.6


def test_a_step_in_place_teaches_its_lag_and_land_at_makes_it_up(darwin):
    """The raw lag of a landing too short to correct (here 1 cm) is what a step in place of
    either foot is expected to land short by (mirrored); :meth:`land_at` moves that step's
    swing target at touchdown by the way to the pose asked for and by the error predicted."""
    previous, current = walking_steps(darwin)
    landed = current.step.support
    base = np.asarray(previous.step.foot_start(other(landed)))
    planned = np.asarray(previous.step.foot_end(landed))
    # the same landing as a step in place: the foot planned to end where it started
    pose = (float(planned[0]), float(planned[1]), float(planned[2]))
    if landed == "left":
        in_place = replace(previous.step, left_start=pose)
    else:
        in_place = replace(previous.step, right_start=pose)
    short = pose_global(pose_relative(planned, base) - [0.01, 0.0, 0.0], base)
    feet = {landed: short, other(landed): base}
    fix = LandingCorrection(darwin)
    single = current.time + current.step.ph_single[0] * current.step.period
    played = Played(previous.time, in_place, previous.segment)
    fix.measure(current, played, single, legs_q(darwin, feet["left"], feet["right"]))
    assert not fix.offsets[landed].any()  # too short to correct
    np.testing.assert_allclose(fix.in_place, [0.01, 0, 0], atol=1e-3)
    for side in ("left", "right"):  # the servos' lag, either foot
        np.testing.assert_allclose(fix.expected_error(side, np.zeros(3)), [0.01, 0, 0], atol=1e-3)
    step = current.step
    swing = other(step.support)
    support = np.asarray(step.foot_start(step.support))
    end = np.zeros(6)
    end[[0, 1, 5]] = step.foot_end(swing)
    rel_end = pose_relative(end[[0, 1, 5]], support)
    travel = rel_end - pose_relative(step.foot_start(swing), support)
    expected = fix.expected_error(swing, travel)
    assert expected[0] > 0.0  # nothing learnt for this foot's strides: the lag in place
    fix.land_at(step, pose_global(rel_end + np.array([0.004, 0.0, 0.0]), support))
    touchdown = current.time + step.ph_single[1] * step.period
    moved = pose_relative(fix.swing_pose(current, touchdown, end)[[0, 1, 5]], support)
    np.testing.assert_allclose(moved - rel_end, expected + np.array([0.004, 0.0, 0.0]), atol=1e-9)
    other_step = replace(step)  # any other step: no such offset
    assert not fix.offset(other_step).any()


def test_no_landing_is_measured_across_a_gap_in_the_walk(darwin):
    """A step resumed after another controller played (a preview kick) is not measured against
    the step played before it: that one swung the other foot, a second or more before."""
    previous, current = walking_steps(darwin)
    landed = current.step.support
    base = np.asarray(previous.step.foot_start(other(landed)))
    planned = np.asarray(previous.step.foot_end(landed))
    short = pose_global(pose_relative(planned, base) - [0.01, 0.0, 0.0], base)
    feet = {landed: short, other(landed): base}
    q = legs_q(darwin, feet["left"], feet["right"])
    before = replace(previous, time=previous.time - 1.0)  # a kick of 1 s between them
    fix = LandingCorrection(darwin)
    single = current.time + current.step.ph_single[0] * current.step.period
    fix.measure(current, before, single, q)
    assert not fix.offsets[landed].any() and not fix.in_place.any()
    fix._measured = None
    fix.measure(current, previous, single, q)  # played one after the other: measured
    assert fix.offsets[landed][0] > 0.0
