"""The torso's posture feedback of the preview kick, carried into the walk (issue 22).

After a strong strike the real torso falls behind the kick's planned pitch (the support leg's
servos sag under the follow-through) and the kick foot, commanded in the torso's frame, lands
toe up; the walk then resumes on that foot (designer/walk/README.md, "Why preview_front_left
falls"). :class:`PostureFeedback` measures the torso's pitch error (planned less estimated by
:class:`~designer.feedback.tilt.TiltEstimator`, rad) and re-solves the leg IK of the planned
poses so that the **support** leg tilts the torso toward its plan (torso pitch ``+ error``,
soles kept) and the **swing** leg keeps its sole's planned orientation in the world (torso pitch
``- error``, the torso where it really is). It is applied through the whole kick and faded
out linearly over the walk's first resumed steps, so that no correction ends at the switch.
"""

from __future__ import annotations

import numpy as np

from ..feedback.protocol import SensorSample
from ..feedback.tilt import TiltEstimator
from ..frames import FloatArray
from ..robot.platform import Robot
from ..walk.controller import joint_targets
from ..walk.sample import SUPPORTS, WalkPoses


class PostureFeedback:
    """The posture feedback of one robot: :meth:`observe` every control tick (its tilt
    estimate), :meth:`correction` where it is applied with a weight in [0, 1]."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        dt = 1.0 / robot.control_rate
        self.tilt = TiltEstimator(dt, robot.spec.stabilizer.tilt_time_constant_s)
        self.pitch = 0.0  # estimated torso (IMU) pitch, rad
        self.error = 0.0  # last planned less estimated pitch, rad

    def reset(self) -> None:
        self.tilt.reset()
        self.pitch = 0.0
        self.error = 0.0

    def observe(self, sensors: SensorSample) -> None:
        """Fold in one tick's gyro (rad/s) and accelerometer (m/s²), IMU frame."""
        _, self.pitch = self.tilt.update(sensors.gyro, sensors.accel)

    def correction(self, poses: WalkPoses, weight: float, compensate: bool) -> FloatArray:
        """Joint offsets (nj,) rad to add to the targets of one-sample ``poses``: the legs
        re-solved with the torso pitched by ``weight`` × the pitch error (forward for the
        support leg, or both legs in double support; backward for the swing leg), less the
        plain solution."""
        self.error = float(poses.torso[0, 4]) - self.pitch
        delta = weight * self.error
        torso = np.repeat(poses.torso[:1], 3, axis=0)
        torso[1, 4] += delta
        torso[2, 4] -= delta
        trial = WalkPoses(
            t=np.repeat(poses.t[:1], 3),
            left=np.repeat(poses.left[:1], 3, axis=0),
            torso=torso,
            right=np.repeat(poses.right[:1], 3, axis=0),
            com=np.repeat(poses.com[:1], 3, axis=0),
            com_velocity=np.repeat(poses.com_velocity[:1], 3, axis=0),
            zmp=np.repeat(poses.zmp[:1], 3, axis=0),
            support=np.repeat(poses.support[:1], 3),
            single=np.repeat(poses.single[:1], 3),
            support_side=np.repeat(poses.support_side[:1], 3),
        )
        q, _ = joint_targets(self.robot, trial, compensate)
        out = np.zeros(q.shape[1])
        code = int(poses.support[0])
        index = self.robot.leg_index
        for side in ("left", "right"):
            swing = code != 0 and SUPPORTS[code] != side
            rows = index[side]
            out[rows] = q[2 if swing else 1, rows] - q[0, rows]
        return out
