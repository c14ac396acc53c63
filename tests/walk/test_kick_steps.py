"""The front walk-kick (paper section IV): its steps in the queue, the kick foot's swing, and
the kick in MuJoCo."""

from __future__ import annotations

import numpy as np
import pytest

from designer import load_kick, load_robot
from designer.sim.walk_run import WalkCommand, WalkOptions, simulate_walk
from designer.walk import StepPlanner, WalkController
from designer.walk.kick_spec import front_walk_kick
from designer.walk.kick_steps import (
    FrontWalkKick,
    front_kick_steps,
    side_walk_kick,
    walk_kick_steps,
)
from designer.walk.se2 import pose_relative
from designer.walk.step import Side
from designer.walk.swing import foot_poses
from designer.walk.walk_errors import WalkError

from ..conftest import KICKS


@pytest.fixture(scope="module")
def darwin():
    return load_robot("darwin_op")


def test_kick_steps_follow_the_authors_sequence(darwin):
    planner = StepPlanner(darwin.spec.walk)
    left, right = planner.stance()
    torso = planner.torso_point(left, right)
    k = FrontWalkKick()
    support, kick, after = front_kick_steps(planner, "right", left, right, torso, k)
    assert (support.support, kick.support, after.support) == ("right", "left", "right")
    assert support.period == 0.30 and kick.period == 0.40
    assert kick.via is not None and kick.kind == "kick" and support.via is None
    # offsets from the foot standing
    np.testing.assert_allclose(pose_relative(support.left_end, right)[0], k.support_ahead)
    np.testing.assert_allclose(pose_relative(kick.via, kick.left_start)[0], k.strike_ahead)
    np.testing.assert_allclose(pose_relative(kick.right_end, kick.left_start)[0], k.land_ahead)
    # the ZMP of the kick step moved forward and outward (left, for the left support foot)
    sx, sy = kick.zmp
    base = np.array(kick.left_start[:2])
    assert sx - base[0] == pytest.approx(planner.spec.support_x_m + 0.02)
    assert sy - base[1] == pytest.approx(planner.spec.support_y_m + 0.02)


def test_kick_foot_is_fastest_at_the_ball(darwin):
    planner = StepPlanner(darwin.spec.walk)
    left, right = planner.stance()
    _, kick, _ = front_kick_steps(planner, "right", left, right, planner.torso_point(left, right))
    t = np.linspace(0.0, kick.period, 4001)
    poses, vel = foot_poses(kick, "right", t)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    ph1, ph2 = kick.ph_single
    t_strike = (ph1 + kick.strike_phase * (ph2 - ph1)) * kick.period
    i = int(np.argmax(speed))
    assert t[i] == pytest.approx(t_strike, abs=2e-3)  # the speed peaks at the ball
    at = foot_poses(kick, "right", [t_strike])[0][0]
    assert kick.via is not None
    np.testing.assert_allclose(at[[0, 1]], kick.via[:2], atol=1e-12)
    # velocity is continuous (finite differences agree) and zero at lift-off and landing
    np.testing.assert_allclose(np.gradient(poses[:, 0], t), vel[:, 0], atol=0.02 * speed.max())
    assert np.allclose(vel[[0, -1]], 0.0)
    np.testing.assert_allclose(poses[-1, [0, 1, 5]], kick.right_end, atol=1e-12)


def test_the_kick_enters_the_queue_and_walking_resumes(darwin):
    walk = WalkController(darwin)
    walk.set_command(0.1, 0.0, 0.0)
    walk.start()
    for _ in range(60):
        walk.step()
    walk.kick("left")
    assert walk.kicking
    kinds = []
    for _ in range(250):
        walk.step()
        current = walk.current()
        kinds.append(current.step.kind if current else None)
    seen = [k for i, k in enumerate(kinds) if i == 0 or k != kinds[i - 1]]
    i = seen.index("kick_support")
    assert seen[i : i + 4] == ["kick_support", "kick", "kick_after", "walk"]
    assert seen.index("kick_support") <= 2  # at most one normal step first
    assert not walk.kicking and walk.active
    with pytest.raises(WalkError, match="kick foot"):
        walk.kick("middle")


def _walk_spec(path):
    kick = load_kick(path)
    assert kick.walk is not None
    return kick.walk


@pytest.mark.parametrize(
    ("robot_id", "foot"), [("darwin_op", "right"), ("darwin_op", "left"), ("op3", "right")]
)
def test_walk_kick_moves_the_ball_forward_without_falling(robot_id, foot):
    """The platform's shipped front walk-kick file's steps, triggered in a walk at 0.1 m/s."""
    robot = load_robot(robot_id)
    spec = front_walk_kick(_walk_spec(KICKS / robot_id / f"walk_front_{foot}.json"))
    options = WalkOptions(kick=(1.5, foot), walk_kick=spec, record=True)
    run = simulate_walk(robot, [WalkCommand(0.1, 0.0, 0.0, 4.0)], options)
    r = run.result
    assert not r.fell and r.stopped
    assert r.ball_contact_s is not None and 1.5 < r.ball_contact_s < 3.0
    assert r.ball_distance_m is not None and r.ball_distance_m > 0.08
    assert r.ball_direction_deg is not None and abs(r.ball_direction_deg) < 15.0
    # walking resumed after the kick: the torso moves on (0.1 m/s commanded, accelerating: 0.035-
    # 0.046 m/s over these 0.6 s, the most with the least lively ball)
    assert run.recording is not None
    t, x = run.recording.arrays["t"], run.recording.arrays["qpos"][:, 0]
    after = (t > r.ball_contact_s + 0.5) & (t < 4.0)
    assert float(np.polyfit(t[after], x[after], 1)[0]) > 0.03


@pytest.mark.parametrize("foot", ["right", "left"])
def test_side_kick_steps_swing_the_kick_foot_straight_outward(darwin, foot):
    """The side walk-kick (paper section IV, "two normal steps and one special step"): the
    support step puts the standing foot beside the kick foot, the kick step swings the kick foot
    outward, fastest at the ball and moving away from the standing foot there, and the close-up
    step brings the standing foot back beside it."""
    planner = StepPlanner(darwin.spec.walk)
    left, right = planner.stance()
    k = side_walk_kick()
    assert k.kind == "side" and k.strike_out > 0
    support, kick, after = walk_kick_steps(
        planner, foot, left, right, planner.torso_point(left, right), k
    )
    standing: Side = "left" if foot == "right" else "right"
    out = -1.0 if foot == "right" else 1.0  # the kick foot's outward direction (y)
    assert (support.support, kick.support, after.support) == (foot, standing, foot)
    assert (support.kind, kick.kind, after.kind) == ("kick_support", "kick", "kick_after")
    sep = 2 * planner.spec.foot_y_m
    stand = kick.foot_start(standing)
    np.testing.assert_allclose(
        pose_relative(stand, support.foot_start(foot)), (0.0, -out * sep, 0.0), atol=1e-12
    )
    assert kick.via is not None
    via = pose_relative(kick.via, stand)
    np.testing.assert_allclose(via, (k.strike_ahead, out * (sep + k.strike_out), 0.0), atol=1e-12)
    land = pose_relative(kick.foot_end(foot), stand)
    np.testing.assert_allclose(land, (k.land_ahead, out * (sep + k.land_out), 0.0), atol=1e-12)
    t = np.linspace(0.0, kick.period, 4001)
    _, vel = foot_poses(kick, foot, t)
    ph1, ph2 = kick.ph_single
    t_strike = (ph1 + kick.strike_phase * (ph2 - ph1)) * kick.period
    i = int(np.argmin(np.abs(t - t_strike)))
    vx, vy = vel[i, 0], vel[i, 1]
    assert out * vy > 0.1 and abs(vx) < 1e-9  # straight outward, at speed
    assert np.hypot(vel[:, 0], vel[:, 1]).argmax() == pytest.approx(i, abs=10)
    np.testing.assert_allclose(
        pose_relative(after.foot_end(standing), after.foot_end(foot)),
        (0.0, -out * sep, 0.0),
        atol=1e-12,
    )
    assert k.ball_angle(foot) == pytest.approx(out * np.pi / 2)
    assert FrontWalkKick().ball_angle(foot) == 0.0


def test_the_walk_plays_a_side_kick_and_walks_on(darwin):
    walk = WalkController(darwin)
    walk.set_command(0.1, 0.0, 0.0)
    walk.start()
    for _ in range(60):
        walk.step()
    walk.kick("right", side_walk_kick())
    kicks = []
    for _ in range(250):
        walk.step()
        current = walk.current()
        if current is not None and current.step.kind == "kick":
            kicks.append(current.step)
    assert kicks and kicks[0].via is not None
    # the strike point lies outward of the kick foot's start, level with it
    rel = pose_relative(kicks[0].via, kicks[0].foot_start("right"))
    assert rel[1] < -0.03 and abs(rel[0]) < 1e-9
    assert not walk.kicking and walk.active


@pytest.mark.parametrize("foot", ["right", "left"])
def test_darwins_follow_through_does_not_pull_the_foot_back_through_the_ball(darwin, foot):
    """The shipped darwin_op front walk-kicks land where they strike: after the strike point
    the kick foot's planned path turns back by under 2 cm (1.8 cm from the stance, strike at
    half the single support, return ``w(1-w)^4``; ``w(1-w)^3``: 2.3 cm, so the strike at 0.55:
    1.9 cm). Landing 2 cm behind the strike, it turned back
    4.8 cm (5.3 cm in play) and the lagging foot was braked on the ball; landing 0.5-2 cm
    beyond it, 4.0-2.8 cm (designer/walk/README.md)."""
    kick = load_kick(KICKS / "darwin_op" / f"walk_front_{foot}.json")
    assert kick.walk is not None
    planner = StepPlanner(darwin.spec.walk)
    left, right = planner.stance()
    spec = front_walk_kick(kick.walk)
    _, step, _ = front_kick_steps(
        planner, foot, left, right, planner.torso_point(left, right), spec
    )
    t = np.linspace(0.0, step.period, 4001)
    poses, _ = foot_poses(step, foot, t)
    standing = step.foot_start(step.support)
    ahead = np.array([pose_relative((p[0], p[1], p[5]), standing)[0] for p in poses])
    assert ahead.max() - ahead[-1] < 0.02
    assert ahead[-1] == pytest.approx(spec.strike_ahead)
