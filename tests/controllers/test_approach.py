"""The approach controllers' sighting: the ball seen from the planted sole, not the torso."""

from __future__ import annotations

import math

import numpy as np

from designer.controllers.approach import (
    PreviewApproach,
    StationaryApproach,
    WalkKickApproach,
    seen_ball,
    sighting_sole,
)
from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.walk.sample import SUPPORTS

from ..conftest import KICKS


def test_the_ball_is_seen_from_the_planned_sole_where_it_lies_from_the_real_one() -> None:
    """A ball 0.12 m ahead and 0.02 m left of the real sole (turned 30 deg, 0.3 m off in the
    world) is seen 0.12 / 0.02 m from the planned sole (turned 10 deg) in the walk frame, the
    kick direction turned by the same 20 deg."""
    actual = (0.3, -0.1, math.radians(30.0))
    c, s = math.cos(actual[2]), math.sin(actual[2])
    ball = (actual[0] + 0.12 * c - 0.02 * s, actual[1] + 0.12 * s + 0.02 * c)
    planned = np.array([0.05, 0.04, 0.0, 0.0, 0.0, math.radians(10.0)])
    seen = seen_ball(ball, math.radians(35.0), actual, planned)
    c, s = math.cos(planned[5]), math.sin(planned[5])
    np.testing.assert_allclose(seen[:2], [0.05 + 0.12 * c - 0.02 * s, 0.04 + 0.12 * s + 0.02 * c])
    assert math.isclose(seen[2], math.radians(15.0), abs_tol=1e-12)


def test_the_sighting_sole_is_the_step_support_then_the_kick_support() -> None:
    """Walking, the sole sighted from is the step's support foot (the walk's poses); standing
    for the stationary kick, the kick's support sole."""
    robot = load_robot("darwin_op")
    kick = load_kick(KICKS / "darwin_op" / "front_right.json")
    approach = StationaryApproach(robot, kick, 0.0325)
    assert approach.sighted_from is None  # before the first step
    approach.set_command(0.1, 0.0, 0.0)
    approach.start()
    seen: set[str] = set()
    for _ in range(60):
        approach.step(None)  # type: ignore[arg-type]
        poses = approach.walk.last_poses
        assert poses is not None
        side, pose = sighting_sole(poses)
        if int(poses.support_side[0]):
            assert side == SUPPORTS[int(poses.support_side[0])]
        np.testing.assert_array_equal(pose, (poses.left if side == "left" else poses.right)[0])
        got = approach.sighted_from
        assert got is not None and got[0] == side
        seen.add(side)
    assert seen == {"left", "right"}
    approach.walk.stop()
    while approach.walk.active or approach.walk.current() is not None:
        approach.step(None)  # type: ignore[arg-type]
    approach.phase = "settle"
    approach._enter("settle")
    approach._settle_step(None, 1.0)  # type: ignore[arg-type]
    assert approach.phase == "to_kick"
    got = approach.sighted_from
    assert got is not None and got[0] == "left"  # front_right: the left sole supports
    np.testing.assert_array_equal(got[1], approach.walk.poses().left[0])


def test_the_walk_kick_sights_from_the_torso_the_preview_kick_from_the_support_sole() -> None:
    """The walk-kick approach keeps the torso its alignment was tuned on; the preview approach
    sights from the step's support sole, as the stationary one walking."""
    robot = load_robot("darwin_op")
    for cls, name, expect in (
        (WalkKickApproach, "walk_front_right", "torso"),
        (PreviewApproach, "preview_front_right", "support"),
    ):
        approach = cls(robot, load_kick(KICKS / "darwin_op" / f"{name}.json"), 0.0325)
        approach.set_command(0.1, 0.0, 0.0)
        approach.start()
        for _ in range(30):
            approach.step(None)  # type: ignore[arg-type]
        got = approach.sighted_from
        poses = approach.walk.last_poses
        assert got is not None and poses is not None
        if expect == "torso":
            assert got[0] == "torso"
            np.testing.assert_array_equal(got[1], poses.torso[0])
        else:
            assert got[0] == sighting_sole(poses)[0]
