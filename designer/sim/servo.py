"""Position servos on MuJoCo actuators: :func:`apply_servo_params` writes the servo figures of
:mod:`designer.robot.servo_line` (the two servo models, ``"dc"`` and ``"ideal"``, are described
there) into a model's position actuators and their joints."""

from __future__ import annotations

import mujoco

from ..robot.servo_line import ServoParams


def apply_servo_params(model: mujoco.MjModel, params: ServoParams) -> None:
    """Write gains and torque limits into ``model``'s position actuators, and for the DC model
    the back-EMF damping, armature and friction of their joints (in place)."""
    nu = len(params.kp)
    model.actuator_gainprm[:nu, 0] = params.kp
    model.actuator_biasprm[:nu, 1] = -params.kp
    model.actuator_forcelimited[:nu] = 1
    model.actuator_forcerange[:nu, 0] = -params.torque_limit
    model.actuator_forcerange[:nu, 1] = params.torque_limit
    dof = model.jnt_dofadr[model.actuator_trnid[:nu, 0]]
    if params.damping is not None:
        model.dof_damping[dof] = params.damping
    if params.armature is not None:
        model.dof_armature[dof] = params.armature
    if params.frictionloss is not None:
        model.dof_frictionloss[dof] = params.frictionloss
