"""Each joint's mirror image in the robot's sagittal (x-z) plane: the other side's joint and the
sign its angle takes, from the model's joint axes (pinocchio), as :func:`designer.kick.mirror.
mirror_kick` needs them for the joints a kick names (``joint_targets``, ``joint_offsets``)."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
import pinocchio as pin

from ..cache import RobotCache
from ..kick.mirror import JointMirror, mirror_joint_name
from .platform import Robot

_MIRRORS: RobotCache[JointMirror] = RobotCache("joint mirror images")
IDENTITY_BASE = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])


def joint_axes(robot: Robot) -> dict[str, np.ndarray]:
    """Each actuated joint's rotation axis (3,), unit, in the base frame with every joint at 0."""
    model = robot.pin_model
    data = model.createData()
    q = robot.pin_configuration(IDENTITY_BASE[None], np.zeros((1, len(robot.joint_names))))[0]
    J = pin.computeJointJacobians(model, data, q)
    axes = {}
    for name in robot.joint_names:
        v = model.joints[model.getJointId(name)].idx_v
        axis = np.asarray(J[3:, v], dtype=float)
        axes[name] = axis / np.linalg.norm(axis)
    return axes


def mirror_joints(robot: Robot) -> JointMirror:
    """Joint name → (its mirror image's joint, +1 or −1): a rotation θ of a joint about axis a,
    reflected in the x-z plane, is a rotation θ about (−a_x, a_y, −a_z); the sign is that axis's
    against the partner's (named by :func:`designer.kick.mirror.mirror_joint_name`: ``l_``/``r_``,
    ``L``/``R``, left/right). A joint without a partner on the robot (the head's) is its own."""
    return _MIRRORS.get(robot, lambda: _build(robot))


def _build(robot: Robot) -> Mapping[str, tuple[str, float]]:
    axes = joint_axes(robot)
    out = {}
    for name, a in axes.items():
        other = mirror_joint_name(name)
        if other not in axes:
            other = name
        reflected = np.array([-a[0], a[1], -a[2]])
        out[name] = (other, 1.0 if float(reflected @ axes[other]) > 0.0 else -1.0)
    return MappingProxyType(out)
