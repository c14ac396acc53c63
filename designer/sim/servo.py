"""Position servos: the platform's gain, torque limit and speed limit on MuJoCo actuators.

A Dynamixel-style servo is a P controller on the joint angle whose output saturates at the
stall torque, and whose internal goal moves toward the commanded angle no faster than the
servo's moving speed. Here the torque law and the saturation are MuJoCo ``position`` actuators
(``kp``, ``forcerange``); the speed limit is applied to the actuator targets at every physics
step (:meth:`ServoBank.ramp`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from ..frames import FloatArray
from ..platform import Robot


@dataclass(frozen=True)
class ServoParams:
    """Per-actuator servo figures, in actuator order: ``kp`` (N·m/rad), ``torque_limit`` (N·m),
    ``speed_limit`` (rad/s)."""

    kp: FloatArray
    torque_limit: FloatArray
    speed_limit: FloatArray

    @classmethod
    def from_platform(cls, robot: Robot, nu: int) -> ServoParams:
        """Gains and torque limits of ``model.xml``'s actuators (per joint, as the platform's
        author set them; the platform's ``[servo]`` figures where the model sets none), and each
        joint's speed limit (``[servo] joint_speed_limits``, else ``speed_limit_rad_s``)."""
        s = robot.spec.servo
        m = robot.mj_model
        kp = np.where(m.actuator_gainprm[:nu, 0] > 0, m.actuator_gainprm[:nu, 0], s.kp)
        limited = m.actuator_forcelimited[:nu].astype(bool) & (m.actuator_forcerange[:nu, 1] > 0)
        torque = np.where(limited, m.actuator_forcerange[:nu, 1], s.stall_torque_nm)
        speed = np.full(nu, s.speed_limit_rad_s)
        joint = m.actuator_trnid[:nu, 0] - 1  # hinge j of the model is robot joint j - 1
        speed[joint >= 0] = robot.speed_limits[joint[joint >= 0]]
        return cls(kp=kp.copy(), torque_limit=torque.copy(), speed_limit=speed)

    def scaled(self, kp_scale: FloatArray) -> ServoParams:
        """The same servos with each gain multiplied by ``kp_scale`` (per-trial randomisation)."""
        return ServoParams(self.kp * kp_scale, self.torque_limit, self.speed_limit)


def apply_servo_params(model: mujoco.MjModel, params: ServoParams) -> None:
    """Write gains and torque limits into ``model``'s position actuators (in place)."""
    model.actuator_gainprm[:, 0] = params.kp
    model.actuator_biasprm[:, 1] = -params.kp
    model.actuator_forcelimited[:] = 1
    model.actuator_forcerange[:, 0] = -params.torque_limit
    model.actuator_forcerange[:, 1] = params.torque_limit


def apply_back_emf(model: mujoco.MjModel, params: ServoParams) -> None:
    """Raise each actuated joint's damping to at least ``torque_limit / speed_limit``
    (N·m·s/rad): a DC motor's back-EMF. With the P law's torque limit τ_s this bounds the drive
    torque by the motor line τ ≤ τ_s·(1 − ω/ω₀), zero at the no-load speed ω₀ (in place)."""
    dof = model.jnt_dofadr[model.actuator_trnid[: len(params.kp), 0]]
    model.dof_damping[dof] = np.maximum(
        model.dof_damping[dof], params.torque_limit / params.speed_limit
    )


class ServoBank:
    """The speed-limited goal of every servo, in actuator order (rad).

    ``act_of_joint`` maps the controller's joint order (``robot.joint_names``) to actuators.
    """

    def __init__(self, params: ServoParams, act_of_joint: np.ndarray, dt: float) -> None:
        self.params = params
        self.act_of_joint = act_of_joint
        self.dt = dt
        self.goal = np.zeros(len(params.kp))
        self._reach: dict[tuple[int, float], FloatArray] = {}

    def reset(self, q_joint_order: FloatArray) -> None:
        """Goals at the current joint angles (``robot.joint_names`` order), so nothing moves."""
        self.goal = np.zeros(len(self.params.kp))
        self.goal[self.act_of_joint] = q_joint_order

    def ramp(
        self, target_joint_order: FloatArray, nsub: int, dt: float | None = None
    ) -> FloatArray:
        """Actuator targets (nsub, nu) for the next ``nsub`` physics steps of ``dt`` s (default:
        the bank's step): each goal moves toward ``target_joint_order`` (rad) by at most
        ``speed_limit · dt`` per step."""
        target = np.empty_like(self.goal)
        target[self.act_of_joint] = target_joint_order
        step = self.dt if dt is None else dt
        reach = self._reach.get((nsub, step))
        if reach is None:
            step_max = self.params.speed_limit * step
            reach = self._reach[(nsub, step)] = step_max * np.arange(1, nsub + 1)[:, None]
        delta = target - self.goal
        rows = self.goal + np.minimum(np.maximum(delta, -reach), reach)
        self.goal = rows[-1].copy()
        return rows

    def demand_ratio(self, ctrl: FloatArray, length: FloatArray) -> FloatArray:
        """Unsaturated P torque over the torque limit, per actuator: ``kp·|goal − q| / limit``."""
        return self.params.kp * np.abs(ctrl - length) / self.params.torque_limit
