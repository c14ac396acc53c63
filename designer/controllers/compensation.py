"""Servo sag compensation: the static joint torques a pose needs, as position offsets.

A position servo only pushes when it is off target (τ = kp·(q_cmd − q)), so a leg holding the
body up sags by τ_gravity / kp: several degrees at a DARwIn-OP's support knee. For every
trajectory sample this module computes the joint torques that hold the planned pose still
against gravity, with the support foot (or both feet, sharing the load in the least-squares
sense, weighted by how near the planned centre of mass is to each) taking the ground
reaction, and the offsets ``τ / kp`` that make the servos produce them.
The paper's authors did a hand-tuned version of this (BasicKick's hip roll compensation).
Pinocchio only: it runs wherever the robot's model does.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from ..frames import FloatArray, pose_to_transform
from ..motion.trajectory import Trajectory, base_configuration
from ..robot.platform import Robot
from ..robot.servo_line import joint_torque_scale

SIDES = ("left", "right")


def load_share(traj: Trajectory) -> FloatArray:
    """Fraction (n,) of the weight on the left foot in double support: where the planned COM
    projects on the segment from the right foot to the left foot, clipped to [0, 1]."""
    left, right = traj.left_foot[:, :2], traj.right_foot[:, :2]
    axis = left - right
    along = np.einsum("ij,ij->i", traj.com[:, :2] - right, axis)
    return np.clip(along / np.maximum(np.einsum("ij,ij->i", axis, axis), 1e-12), 0.0, 1.0)


def holding_torques(robot: Robot, traj: Trajectory, supports: list[str]) -> FloatArray:
    """Joint torques (n, nj), N·m, ``robot.joint_names`` order, holding each sample static."""
    model = robot.pin_model
    data = model.createData()
    frames = {s: model.getFrameId(f"{s}_sole", pin.FrameType.OP_FRAME) for s in SIDES}
    v_index = np.array([model.joints[model.getJointId(n)].idx_v for n in robot.joint_names])
    base = base_configuration(pose_to_transform(traj.torso))
    Q = robot.pin_configuration(base, traj.q)
    share = load_share(traj)
    out = np.zeros(traj.q.shape)
    for i, (q, support) in enumerate(zip(Q, supports, strict=True)):
        g = pin.computeGeneralizedGravity(model, data, q)
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        feet = SIDES if support == "double" else (support,)
        J = np.vstack(
            [pin.getFrameJacobian(model, data, frames[s], pin.LOCAL_WORLD_ALIGNED) for s in feet]
        )
        A = J[:, :6].T  # base rows: the contact wrenches must carry the whole weight
        if support == "double":
            w = np.repeat([share[i], 1.0 - share[i]], 6) + 1e-6
            f = w * (A.T @ np.linalg.solve((A * w) @ A.T, g[:6]))
        else:
            f = np.linalg.solve(A, g[:6])
        out[i] = (g - J.T @ f)[v_index]
    return out


def joint_servo_figures(robot: Robot) -> tuple[FloatArray, FloatArray]:
    """(kp N·m/rad, torque limit N·m) per joint in ``robot.joint_names`` order: the model's
    position actuators, else the platform's ``[servo]``; the torque limit is the default (DC)
    servo model's, the motor's stall torque at the supply voltage
    (:func:`designer.robot.servo_line.joint_torque_scale`), the most a simulated servo can hold."""

    m = robot.mj_model
    s = robot.spec.servo
    kp = np.full(len(robot.joint_names), s.kp)
    limit = np.full(len(robot.joint_names), s.stall_torque_nm)
    index = {name: i for i, name in enumerate(robot.joint_names)}
    for a in range(m.nu):
        j = int(m.actuator_trnid[a, 0]) - 1  # joint 0 is the free joint
        i = index.get(robot.joint_names[j]) if 0 <= j < len(robot.joint_names) else None
        if i is None:
            continue
        if m.actuator_gainprm[a, 0] > 0:
            kp[i] = m.actuator_gainprm[a, 0]
        if m.actuator_forcelimited[a] and m.actuator_forcerange[a, 1] > 0:
            limit[i] = m.actuator_forcerange[a, 1]
    return kp, limit * joint_torque_scale("dc", robot)


def sag_offsets(robot: Robot, torques: FloatArray) -> FloatArray:
    """Position offsets (rad) that make the servos produce ``torques`` (N·m), limited to what
    each servo's torque limit allows."""
    kp, limit = joint_servo_figures(robot)
    return np.clip(torques, -limit, limit) / kp
