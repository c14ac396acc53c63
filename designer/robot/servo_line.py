"""Position servos without a simulator: the platform's gain, torque and speed limits per actuator
(:class:`ServoParams`), the motor line, and the speed-limited goal (:class:`ServoBank`).

Numpy only (no MuJoCo): controllers and validation read the servos' figures from here;
:func:`designer.sim.servo.apply_servo_params` writes them into a MuJoCo model.

A Dynamixel-style servo is a P controller on the joint angle whose output is the PWM duty of a
DC motor, and whose internal goal moves toward the commanded angle no faster than the servo's
moving speed (:meth:`ServoBank.ramp`). Two models (``SimOptions.servo_model``):

``"dc"`` (the default), the motor's physics: the duty ``u = clip(k·e, ±1)`` puts ``u·V`` on the
winding and the back-EMF takes ``ke·ω`` off it, so the torque at the horn is
``τ = τ_stall·u − (τ_stall/ω₀)·ω``: the MuJoCo ``position`` actuator gives
``clip(kp·e, ±τ_stall)`` and the joint's damping ``τ_stall/ω₀`` (N·m·s/rad) the back-EMF.
At full duty the torque follows the motor line ``τ ≤ τ_stall·(1 − ω/ω₀)``, zero at the no-load
speed ω₀, and every torque in ``[−τ_stall·(1 + ω/ω₀), τ_stall·(1 − ω/ω₀)]`` is reachable; a
servo holding still (ω = 0) has its full stall torque, and one that is back-driven resists with
the same slope, as a winding driven by an H-bridge does. The stall torque and no-load speed
are the motor's at the platform's supply voltage (``[servo.motor]``), the rotor's reflected
inertia is the joint's ``armature`` and the gearbox's dry friction its ``frictionloss``.

``"ideal"`` (``--ideal-servo``): the model before issue 9, full torque ``[servo]
stall_torque_nm`` at any speed and the joint damping, armature and friction of ``model.xml``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ..cache import readonly
from ..errors import OptionError
from ..frames import FloatArray
from .platform import Robot

ServoModel = Literal["dc", "ideal"]
SERVO_MODELS: tuple[ServoModel, ...] = ("dc", "ideal")


def supply_scales(robot: Robot) -> tuple[float, float]:
    """(torque, speed) factors from ``[servo]``'s figures to ``[servo.motor]``'s, the motor's
    stall torque and no-load speed at the platform's supply voltage (1, 1 without a motor):
    the one place that says what the DC servo model makes of ``[servo]``."""
    s = robot.spec.servo
    if s.motor is None:
        return 1.0, 1.0
    return (
        s.motor.stall_torque_nm / s.stall_torque_nm,
        s.motor.no_load_speed_rad_s / s.speed_limit_rad_s,
    )


def joint_speed_limits(robot: Robot, servo_model: ServoModel = "dc") -> FloatArray:
    """Each joint's no-load speed (rad/s, ``robot.joint_names`` order) under ``servo_model``:
    ``[servo] speed_limit_rad_s`` (or ``joint_speed_limits``), scaled for ``"dc"`` to the
    motor's no-load speed at the supply voltage. Validation checks kicks against the DC
    figures, the speed the simulated servo reaches at best."""
    check_servo_model(servo_model)
    scale = supply_scales(robot)[1] if servo_model == "dc" else 1.0
    return readonly(robot.speed_limits * scale)


def joint_torque_scale(servo_model: ServoModel, robot: Robot) -> float:
    """Factor from ``model.xml``'s actuator torque limits (the servos' ``[servo]`` stall
    torque) to ``servo_model``'s: the motor's stall torque at the supply voltage for ``"dc"``."""
    check_servo_model(servo_model)
    return supply_scales(robot)[0] if servo_model == "dc" else 1.0


def check_servo_model(name: str) -> ServoModel:
    """``name`` if it is a servo model, else :class:`designer.errors.OptionError`."""
    if name not in SERVO_MODELS:
        raise OptionError(
            "servo_model", f"servo_model {name!r}: must be one of {', '.join(SERVO_MODELS)}"
        )
    return name


@dataclass(frozen=True)
class ServoParams:
    """Per-actuator servo figures, in actuator order: ``kp`` (N·m/rad), ``torque_limit`` (N·m,
    the stall torque), ``speed_limit`` (rad/s, the no-load speed); for the DC model also the
    actuated joints' ``damping`` (back-EMF, N·m·s/rad), ``armature`` (kg·m²) and
    ``frictionloss`` (N·m), where None keeps the model's value. ``model`` names the servo
    model."""

    kp: FloatArray
    torque_limit: FloatArray
    speed_limit: FloatArray
    damping: FloatArray | None = None
    armature: FloatArray | None = None
    frictionloss: FloatArray | None = None
    model: ServoModel = "ideal"

    @classmethod
    def from_platform(cls, robot: Robot, nu: int, servo_model: ServoModel = "dc") -> ServoParams:
        """Gains and torque limits of ``model.xml``'s actuators (per joint, as the platform's
        author set them; the platform's ``[servo]`` figures where the model sets none), and each
        joint's speed limit (``[servo] joint_speed_limits``, else ``speed_limit_rad_s``).

        ``"dc"``: every actuator's torque limit and speed limit scaled from ``[servo]``'s to
        ``[servo.motor]``'s (the supply voltage's) stall torque and no-load speed, so a joint
        driven by several servos or through a gear keeps its multiple; damping = torque limit
        / speed limit; armature and friction of ``[servo.motor]`` times the joint's gain
        multiple (servos × gear², from ``kp``) and torque multiple (servos × gear)."""
        check_servo_model(servo_model)
        s = robot.spec.servo
        m = robot.mj_model
        kp = np.where(m.actuator_gainprm[:nu, 0] > 0, m.actuator_gainprm[:nu, 0], s.kp)
        limited = m.actuator_forcelimited[:nu].astype(bool) & (m.actuator_forcerange[:nu, 1] > 0)
        torque = np.where(limited, m.actuator_forcerange[:nu, 1], s.stall_torque_nm)
        speed = np.full(nu, s.speed_limit_rad_s)
        joint = m.actuator_trnid[:nu, 0] - 1  # hinge j of the model is robot joint j - 1
        speed[joint >= 0] = robot.speed_limits[joint[joint >= 0]]
        if servo_model == "ideal":
            return cls(kp=kp.copy(), torque_limit=torque.copy(), speed_limit=speed)
        motor = s.motor
        torque_multiple = torque / s.stall_torque_nm
        gain_multiple = kp / s.kp
        torque_scale, speed_scale = supply_scales(robot)
        torque = torque * torque_scale
        speed = speed * speed_scale
        armature = frictionloss = None
        if motor is not None and motor.armature_kgm2 is not None:
            armature = gain_multiple * motor.armature_kgm2
        if motor is not None and motor.frictionloss_nm is not None:
            frictionloss = torque_multiple * motor.frictionloss_nm
        return cls(
            kp=kp.copy(),
            torque_limit=torque.copy(),
            speed_limit=speed,
            damping=torque / speed,
            armature=armature,
            frictionloss=frictionloss,
            model="dc",
        )

    def scaled(self, kp_scale: FloatArray) -> ServoParams:
        """The same servos with each gain multiplied by ``kp_scale`` (per-trial randomisation)."""
        return replace(self, kp=self.kp * kp_scale)


def motor_line(params: ServoParams, velocity: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(least, greatest) torque (N·m) each actuator's motor can give at joint ``velocity``
    (rad/s): ``τ_stall·(∓1 − ω/ω₀)``, the duty at its limits."""
    back_emf = params.torque_limit * np.asarray(velocity) / params.speed_limit
    return -params.torque_limit - back_emf, params.torque_limit - back_emf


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

    @property
    def saturation_error(self) -> FloatArray:
        """Position error (rad) per actuator beyond which the P law asks for more than the
        stall torque: ``torque_limit / kp``."""
        return self.params.torque_limit / self.params.kp
