"""The legs-only pinocchio model of a robot (every other joint locked at its stance angle) and
each thread's pinocchio data: the centre of mass and the centroidal momentum of a kick or a walk,
whose other joints stand still at the stance, from 12 moving joints instead of all of them."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..cache import RobotCache, readonly, thread_scratch
from ..frames import FloatArray, IntArray
from ..robot.platform import Robot

COM_DATA_ROBOTS = 8
"""Robots whose pinocchio data (:func:`thread_data`) each thread keeps."""

IDENTITY_BASE = readonly(np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]))  # xyz, quaternion xyzw


@dataclass(frozen=True)
class LegsModel:
    """The robot with every joint but the legs' locked at its stance angle (pinocchio's
    ``buildReducedModel``): the same centre of mass for configurations whose other joints stand
    at the stance, from 12 moving joints instead of all of them. ``joints`` (12,) are the columns
    of the robot's joint vector that it takes, in its configuration order after the free flyer;
    ``others`` the columns it locks."""

    model: pin.Model
    joints: IntArray
    others: IntArray


_LEGS_MODELS: RobotCache[LegsModel] = RobotCache("legs-only pinocchio models")


def legs_model(robot: Robot) -> LegsModel:
    """``robot``'s :class:`LegsModel` (built once per robot)."""
    return _LEGS_MODELS.get(robot, lambda: _build_legs_model(robot))


def _build_legs_model(robot: Robot) -> LegsModel:
    model = pin.Model(robot.pin_model)
    # MJCF sites and bodies named like a body or a joint (``torso``) make frames of the same
    # name, which buildReducedModel cannot tell apart: in the copy, the second of a name and on
    # get their frame type as a suffix (the COM does not use frames)
    seen: set[str] = set()
    for i, frame in enumerate(model.frames):
        if frame.name in seen:
            frame.name = f"{frame.name}#{frame.type}"
            model.frames[i] = frame
        seen.add(frame.name)
    legs = set(robot.spec.legs.left) | set(robot.spec.legs.right)
    locked = [n for n in robot.joint_names if n not in legs]
    reference = robot.pin_configuration(IDENTITY_BASE[None], robot.q_stance[None])[0]
    reduced = pin.buildReducedModel(model, [model.getJointId(n) for n in locked], reference)
    column = {n: i for i, n in enumerate(robot.joint_names)}
    kept = sorted((reduced.joints[reduced.getJointId(n)].idx_q, n) for n in legs)
    return LegsModel(
        model=reduced,
        joints=readonly(np.array([column[n] for _, n in kept])),
        others=readonly(np.array([column[n] for n in locked], dtype=np.intp)),
    )


def thread_data(robot: Robot, model: pin.Model, which: str) -> pin.Data:
    """This thread's pinocchio data of ``model``, ``robot``'s model ``which`` (a new
    ``createData()`` costs ~80 µs; pinocchio data is scratch space, never shared between
    threads)."""
    return thread_scratch(
        "pinocchio data", (robot.key, which), model.createData, 2 * COM_DATA_ROBOTS
    )


def legs_configurations(robot: Robot, configurations: FloatArray) -> FloatArray | None:
    """The configurations (n, nq) of ``robot``'s pinocchio model on its :func:`legs_model`
    (free flyer, then the leg joints), or None when a joint the legs model locks is not at its
    stance angle in one of them."""
    legs = legs_model(robot)
    others = configurations[:, robot.pin_q_index[legs.others]]
    if not np.array_equal(others, np.broadcast_to(robot.q_stance[legs.others], others.shape)):
        return None
    out = np.empty((len(configurations), legs.model.nq))
    out[:, :7] = configurations[:, :7]
    out[:, 7:] = configurations[:, robot.pin_q_index[legs.joints]]
    return out
