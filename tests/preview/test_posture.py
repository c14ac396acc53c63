"""The preview kick's posture feedback (issue 22): the support leg tilts the torso toward its
planned pitch, the swing leg keeps its sole's planned orientation in the world."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import pytest

from designer import load_robot
from designer.frames import FloatArray, transform_to_pose
from designer.motion.zmp import GRAVITY
from designer.preview.posture import PostureFeedback
from designer.robot.ik import sole_in_torso
from designer.robot.platform import Robot
from designer.walk import WalkController
from designer.walk.sample import SUPPORTS


@dataclass(frozen=True)
class _Imu:
    gyro: FloatArray
    accel: FloatArray


def _at_rest(pitch: float) -> _Imu:
    """An IMU at rest pitched ``pitch`` rad forward (+g upward, ZYX)."""
    return _Imu(np.zeros(3), np.array([-GRAVITY * math.sin(pitch), 0.0, GRAVITY * math.cos(pitch)]))


def _sole_pitch(robot: Robot, side: str, q: FloatArray) -> float:
    """The ``side`` sole's pitch in the torso frame (rad) for joint targets ``q`` (nj,)."""
    sole = sole_in_torso(robot, side, q[None, robot.leg_index[side]])
    return float(transform_to_pose(sole)[0, 4])


@pytest.mark.parametrize("support", ["double", "left", "right"])
def test_the_support_leg_tilts_the_torso_forward_and_the_swing_leg_keeps_its_sole(
    support: str,
) -> None:
    robot = load_robot("darwin_op")
    walk = WalkController(robot)
    poses = walk.poses()
    poses = replace(poses, support=np.array([SUPPORTS.index(support)]))
    plan = float(poses.torso[0, 4])
    error = math.radians(8.0)  # the torso 8 deg behind its plan
    posture = PostureFeedback(robot)
    posture.observe(_at_rest(plan - error))
    q = walk.step()  # the plain targets of these poses (standing: no hip roll compensation)
    for weight in (1.0, 0.5):
        delta = posture.correction(poses, weight, compensate=False)
        assert posture.error == pytest.approx(error, abs=1e-9)
        legs = np.concatenate([robot.leg_index["left"], robot.leg_index["right"]])
        others = np.setdiff1d(np.arange(len(q)), legs)
        assert np.all(delta[others] == 0.0)
        for side in ("left", "right"):
            moved = _sole_pitch(robot, side, q + delta) - _sole_pitch(robot, side, q)
            swing = support not in ("double", side)
            # relative to the torso, a swing sole turns with the torso's real lag (+error) so
            # that it stays level in the world; a support sole turns against the planned tilt
            # of the torso (-error), which tilts the torso forward over it
            assert moved == pytest.approx(weight * error if swing else -weight * error, abs=1e-4)
    assert np.allclose(posture.correction(poses, 0.0, compensate=False), 0.0)
