"""The stationary kick controller (paper section III), free of any simulator.

It plays a kick's trajectory (torso and feet poses through the leg IK, sampled at the platform's
control rate by :func:`designer.motion.trajectory.generate`) one tick at a time, and stabilises it
from the IMU: gyro feedback on the support leg's ankle, knee and hip joints (the paper's authors'
BasicKick), and tilt feedback that rotates the body about the support foot, i.e. modulates the
torso's position and angle, applied through the IK's sensitivity
(:mod:`designer.controllers.sensitivity`). On a robot, feed :meth:`StationaryKickController.step`
the encoders and IMU every ``1 / rate`` seconds and send what it returns to the servos.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ControllerStateError
from ..feedback.protocol import SensorSample
from ..feedback.stabilizer import Correction, Stabilizer
from ..feedback.tilt import TiltEstimator
from ..frames import FloatArray
from ..kick.io import Kick
from ..motion.trajectory import Trajectory, generate
from ..motion.zmp import GRAVITY
from ..robot.platform import Robot
from .compensation import holding_torques, sag_offsets
from .sensitivity import body_rotation_jacobian, support_labels

LEG_SLOTS = {"hip_roll": 1, "knee": 3, "ankle_pitch": 4, "ankle_roll": 5}
"""The stabiliser's joint slots: their index in a leg's six joints (the platform's order)."""
_MODES = ("double", "left", "right")  # support modes, Plan.mode's values index this
# per support mode, the sign of the swing leg's hip roll that abducts it (joint axes +x: the
# right leg swings out at a negative angle, the left at a positive one)
_SWING_OUTWARD = (0.0, -1.0, 1.0)


@dataclass(frozen=True)
class Plan:
    """A kick prepared for playing: the trajectory plus what the feedback needs per sample."""

    kick: Kick
    trajectory: Trajectory
    targets: FloatArray  # (n, nj) joint targets: trajectory plus sag compensation, rad
    jacobian: FloatArray  # (n, nj, 2) d q / d (body roll, body pitch)
    support_rows: tuple[dict[str, np.ndarray], ...]  # per support mode: joint columns per slot
    mode: np.ndarray  # (n,) index into support_rows
    plan_roll: FloatArray  # (n,) planned torso roll, rad
    plan_pitch: FloatArray  # (n,) planned torso pitch, rad


def _support_rows(robot: Robot, legs: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Joint columns per slot of the support leg(s), and ``swing_hip_roll``: the hip roll of
    the other leg in single support (none in double support)."""
    rows = {
        slot: np.array([robot.leg_index[side][k] for side in legs], dtype=int)
        for slot, k in LEG_SLOTS.items()
    }
    swing = [side for side in ("left", "right") if side not in legs]
    rows["swing_hip_roll"] = np.array(
        [robot.leg_index[side][LEG_SLOTS["hip_roll"]] for side in swing], dtype=int
    )
    return rows


def prepare(
    robot: Robot, kick: Kick, trajectory: Trajectory | None = None, compensate: bool = True
) -> Plan:
    """Generate (unless given) and analyse ``kick`` for :class:`StationaryKickController`;
    ``compensate`` adds the servo sag compensation (:mod:`.compensation`) to the targets."""
    traj = trajectory if trajectory is not None else generate(kick, robot)
    supports = support_labels(kick, traj)
    targets = traj.q.copy()
    if compensate:
        targets += sag_offsets(robot, holding_torques(robot, traj, supports))
    modes = _MODES
    rows = tuple(_support_rows(robot, ("left", "right") if m == "double" else (m,)) for m in modes)
    return Plan(
        kick=kick,
        trajectory=traj,
        targets=targets,
        jacobian=body_rotation_jacobian(robot, traj, supports),
        support_rows=rows,
        mode=np.array([modes.index(s) for s in supports]),
        plan_roll=traj.torso[:, 3].copy(),
        plan_pitch=traj.torso[:, 4].copy(),
    )


def pendulum_rate(plan: Plan) -> float:
    """ω = √(g / z) of the linear inverted pendulum at the plan's first COM height z (1/s):
    the capture point of a body tilted θ and rolling at θ̇ is θ + θ̇/ω ahead of it."""
    return math.sqrt(GRAVITY / max(float(plan.trajectory.com[0, 2]), 1e-3))


class StationaryKickController:
    """Plays a :class:`Plan` at the platform's control rate; ``stabilize=False`` plays it open
    loop. Joint targets are in ``robot.joint_names`` order, rad."""

    def __init__(self, robot: Robot, stabilize: bool = True) -> None:
        self.robot = robot
        self.stabilize = stabilize
        self.dt = 1.0 / robot.control_rate
        spec = robot.spec.stabilizer
        self.stabilizer = Stabilizer(spec)
        self.tilt = TiltEstimator(self.dt, spec.tilt_time_constant_s)
        self.plan: Plan | None = None
        self.omega = 0.0
        self.tick = 0
        self.last = Correction()

    def reset(self, plan: Plan, stabilize: bool | None = None) -> None:
        """Start ``plan`` from its first sample at the next :meth:`step`."""
        if stabilize is not None:
            self.stabilize = stabilize
        self.plan = plan
        self.omega = pendulum_rate(plan)
        self.tick = 0
        self.stabilizer.reset()
        self.tilt.reset()
        self.last = Correction()

    @property
    def duration(self) -> float:
        """Length of the kick, s."""
        return float(self.plan.trajectory.t[-1]) if self.plan is not None else 0.0

    @property
    def done(self) -> bool:
        """True once the last sample (the stance) has been sent."""
        return self.plan is not None and self.tick >= len(self.plan.trajectory.t)

    def step(self, sensors: SensorSample) -> FloatArray:
        """One control tick: joint targets (nj,), rad; after the end, the final pose."""
        plan = self.plan
        if plan is None:
            raise ControllerStateError("reset() the controller with a plan first")
        k = min(self.tick, len(plan.trajectory.t) - 1)
        self.tick += 1
        q = plan.targets[k].copy()
        roll, pitch = self.tilt.update(sensors.gyro, sensors.accel)
        if not self.stabilize:
            return q
        c = self.stabilizer.update(
            float(sensors.gyro[0]),
            float(sensors.gyro[1]),
            roll - plan.plan_roll[k],
            pitch - plan.plan_pitch[k],
            _SWING_OUTWARD[int(plan.mode[k])],
            self.omega,
        )
        self.last = c
        if c.body_roll or c.body_pitch:
            q += plan.jacobian[k] @ np.array((c.body_roll, c.body_pitch))
        rows = plan.support_rows[plan.mode[k]]
        q[rows["ankle_pitch"]] += c.ankle_pitch
        q[rows["knee"]] += c.knee
        q[rows["ankle_roll"]] += c.ankle_roll
        q[rows["hip_roll"]] += c.hip_roll
        q[rows["swing_hip_roll"]] += c.swing_hip_roll
        return q
