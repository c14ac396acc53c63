"""Centroidal momentum of a sampled motion, vectorised over the samples.

For configurations q_k (free flyer, then revolute joints) sampled at t_k, each interval
[t_k, t_k+1] is taken at its midpoint: the joints at (q_k + q_k+1)/2 moving at
(q_k+1 − q_k)/Δt, the base at the midpoint of the chord of its position and of the geodesic
of its orientation, moving at the chord's velocity and the rotation vector of R_k+1·R_kᵀ over
Δt (world axes). Forward kinematics over the kinematic tree, level by level for all samples at
once, gives every body's placement (R_i, o_i), angular velocity ω_i = ω_parent + R_i·a_i·q̇_i and
origin velocity v_i = v_parent + ω_parent × (o_i − o_parent); with its mass m_i, centre of mass
c_i = o_i + R_i·l_i (velocity ċ_i = v_i + ω_i × R_i·l_i) and rotational inertia I_i about it
(pinocchio's model, body frame), the centroidal momentum about the total centre of mass c is::

    p   = Σ_i m_i ċ_i                                  (N·s)
    L_G = Σ_i [ m_i (c_i − c) × ċ_i + R_i I_i R_iᵀ ω_i ]  (N·m·s)

pinocchio's ``computeCentroidalMomentum`` at the same midpoint, one sample at a time; the two
differ only in the base's interval motion (pinocchio's ``difference`` takes the screw of
R_k, o_k → R_k+1, o_k+1), by O(Δt²).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import groupby

import numpy as np
import pinocchio as pin
from scipy.spatial.transform import Rotation

from ..cache import RobotCache, freeze
from ..errors import PlatformError
from ..frames import FloatArray, IntArray
from ..robot.platform import Robot
from .legs_model import legs_model

_AXES = {
    "JointModelRX": (1.0, 0.0, 0.0),
    "JointModelRY": (0.0, 1.0, 0.0),
    "JointModelRZ": (0.0, 0.0, 1.0),
}


@dataclass(frozen=True)
class BodyTree:
    """A pinocchio model's bodies: the free flyer's (body 0), then its revolute joints' level by
    level of the tree, in ``groups`` (``start, stop, axis``: the bodies ``start:stop`` of a
    level whose joint turns about the parent frame's axis ``axis`` (0, 1, 2: x, y, z; the joint
    placement without rotation), or ``-1``: any other placement or axis).

    Each body's ``mass`` (nb, 1) kg, centre of mass ``lever`` (3, nb, 1) m and rotational inertia
    about it ``inertia`` (3, 3, nb, 1) kg·m², in its joint's frame; for the revolute bodies 1…nb−1
    (in that order), the ``parents`` (body indices), the columns ``q`` of their angles in the
    configuration and, in the parent body's frame, the joint placement's translation ``offset``
    (3, nb − 1, 1), its rotation ``P`` and ``PK``, ``PK2`` (P·K, P·K²; K the cross-product
    matrix of the axis a: the body's rotation is P + sin q·PK + (1 − cos q)·PK2), (3, 3, nb − 1,
    1), and the axis ``axis`` (P·a, 3, nb − 1, 1). The trailing 1 is the samples' axis."""

    groups: tuple[tuple[int, int, int], ...]
    mass: FloatArray
    lever: FloatArray
    inertia: FloatArray
    parents: IntArray
    q: IntArray
    offset: FloatArray
    P: FloatArray
    PK: FloatArray
    PK2: FloatArray
    axis: FloatArray
    ancestors: FloatArray


_TREES: RobotCache[BodyTree] = RobotCache("vectorised body trees", per_robot=2)


def body_tree(robot: Robot, legs: bool) -> BodyTree:
    """The :class:`BodyTree` of ``robot``'s pinocchio model, or of its :func:`legs_model`
    (``legs``); built once per robot and model."""
    model = legs_model(robot).model if legs else robot.pin_model
    return _TREES.get(robot, lambda: build_body_tree(robot.id, model), sub=legs)


def build_body_tree(robot_id: str, model: pin.Model) -> BodyTree:
    """The :class:`BodyTree` of a pinocchio ``model`` (a free flyer, then revolute joints) of
    the robot ``robot_id``; :class:`designer.errors.PlatformError` for another model."""
    kinds = [model.joints[j].shortname() for j in range(model.njoints)]
    if model.njoints < 2 or kinds[1] != "JointModelFreeFlyer" or model.parents[1] != 0:
        raise PlatformError(f"{robot_id}: the pinocchio model's first joint is not a free flyer")
    if model.inertias[0].mass != 0.0:
        raise PlatformError(f"{robot_id}: a body is fixed to the world ({model.names[0]})")
    depth = {1: 0}
    for j in range(2, model.njoints):
        if kinds[j] not in _AXES and kinds[j] != "JointModelRevoluteUnaligned":
            raise PlatformError(
                f"{robot_id}: joint {model.names[j]} is a {kinds[j]}; the centroidal momentum "
                "takes revolute joints after the free flyer only"
            )
        depth[j] = depth[model.parents[j]] + 1
    axes = {
        j: np.array(_AXES[kinds[j]] if kinds[j] in _AXES else model.joints[j].extract().axis)
        for j in depth
        if j > 1
    }
    aligned = {
        j: int(np.flatnonzero(a)[0])
        if kinds[j] in _AXES and np.array_equal(model.jointPlacements[j].rotation, np.eye(3))
        else -1
        for j, a in axes.items()
    }
    order = sorted(depth, key=lambda j: (depth[j], aligned.get(j, -2), j))
    index = {j: b for b, j in enumerate(order)}
    groups, start = [], 1
    for (_, axis), run in groupby(order[1:], key=lambda j: (depth[j], aligned[j])):
        stop = start + len(list(run))
        groups.append((start, stop, axis))
        start = stop
    joints = order[1:]
    unit_axes = np.array([axes[j] for j in joints])
    K = np.cross(unit_axes[:, None, :], -np.eye(3)[None])  # K·x = a × x
    P = np.array([model.jointPlacements[j].rotation for j in joints])
    inertias = [model.inertias[j] for j in order]
    return freeze(
        BodyTree(
            groups=tuple(groups),
            mass=np.array([i.mass for i in inertias])[:, None],
            lever=_per_body(np.array([i.lever for i in inertias])),
            inertia=_per_body(np.array([i.inertia for i in inertias])),
            parents=np.array([index[model.parents[j]] for j in joints]),
            q=np.array([model.joints[j].idx_q for j in joints]),
            offset=_per_body(np.array([model.jointPlacements[j].translation for j in joints])),
            P=_per_body(P),
            PK=_per_body(P @ K),
            PK2=_per_body(P @ K @ K),
            axis=_per_body(np.einsum("kij,kj->ki", P, unit_axes)),
            ancestors=_ancestors([index[model.parents[j]] for j in joints]),
        )
    )


def _ancestors(parents: list[int]) -> FloatArray:
    """(nb − 1, nb − 1): 1 where the column's revolute body is the row's or one of its
    ancestors (bodies 1…nb−1; ``parents`` of each, 0 the free flyer)."""
    out = np.zeros((len(parents), len(parents)))
    for b, parent in enumerate(parents):
        out[b, b] = 1.0
        if parent > 0:
            out[b] += out[parent - 1]
    return out


def _per_body(a: FloatArray) -> FloatArray:
    """(bodies, …) → (…, bodies, 1): the layout of :func:`interval_momentum`'s arrays."""
    return np.moveaxis(a, 0, -1)[..., None]


def interval_momentum(tree: BodyTree, t: FloatArray, configurations: FloatArray) -> FloatArray:
    """Centroidal momentum (n − 1, 6: p N·s, then L_G N·m·s, world axes) at the midpoint of each
    interval of configurations (n, nq: free flyer xyz, quaternion xyzw, then the joints) of the
    model of ``tree`` sampled at ``t`` (n,) s; see the module docstring."""
    dt = np.diff(t)
    # coordinates first: every array below is (components…, body, interval)
    Q = np.ascontiguousarray(configurations.T)
    turn, middle = base_turn(Q[3:7, :-1], Q[3:7, 1:])
    R = _rotations(tree, middle, 0.5 * (Q[tree.q, 1:] + Q[tree.q, :-1]))
    # each joint's offset from its parent's origin and its angular velocity, in the world
    # (3, nb − 1, m), summed from the free flyer down (the ancestors matrix)
    Rp = R[:, :, tree.parents]
    step = (Rp * tree.offset[None]).sum(axis=1)
    turning = (Rp * tree.axis[None]).sum(axis=1) * (np.diff(Q[tree.q], axis=1) / dt)
    nb, m = len(tree.mass), len(dt)
    o, w, v = np.empty((3, 3, nb, m))  # origins, angular velocities, origins' velocities
    o[:, 0] = 0.5 * (Q[:3, 1:] + Q[:3, :-1])
    w[:, 0] = turn / dt
    v[:, 0] = np.diff(Q[:3], axis=1) / dt
    o[:, 1:] = o[:, :1] + tree.ancestors @ step
    w[:, 1:] = w[:, :1] + tree.ancestors @ turning
    v[:, 1:] = v[:, :1] + tree.ancestors @ _cross(w[:, tree.parents], step)
    lever = (R * tree.lever[None]).sum(axis=1)
    c = o + lever
    mc_dot = tree.mass * (v + _cross(w, lever))
    com = (tree.mass * c).sum(axis=1) / tree.mass.sum()
    body_w = (R * w[:, None]).sum(axis=0)  # R_iᵀ ω_i
    spin = (R * (tree.inertia * body_w[None]).sum(axis=1)[None]).sum(axis=1)
    out = np.empty((6, m))
    out[:3] = mc_dot.sum(axis=1)
    out[3:] = _cross(c - com[:, None], mc_dot).sum(axis=1) + spin.sum(axis=1)
    return out.T


def _rotations(tree: BodyTree, base: FloatArray, q: FloatArray) -> FloatArray:
    """Every body's rotation in the world (3, 3, nb, m) for the free flyer's quaternions ``base``
    (4, m: x y z w) and the revolute joints' angles ``q`` (nb − 1, m), rad: level by level."""
    sin, cos = np.sin(q), np.cos(q)
    R = np.empty((3, 3, len(tree.mass), q.shape[1]))
    R[:, :, 0] = Rotation.from_quat(base.T).as_matrix().transpose(1, 2, 0)
    for start, stop, axis in tree.groups:
        body, joint = slice(start, stop), slice(start - 1, stop - 1)
        Rp = R[:, :, tree.parents[joint]]
        if axis < 0:  # R_p·P·(I + sin q·K + (1 − cos q)·K²)
            turned = tree.P[:, :, joint] + sin[joint] * tree.PK[:, :, joint]
            turned += (1.0 - cos[joint]) * tree.PK2[:, :, joint]
            R[:, :, body] = (Rp[:, :, None] * turned[None]).sum(axis=1)
        else:  # R_p·rot(e_axis, q): two columns turn in their plane
            i, j, k = axis, (axis + 1) % 3, (axis + 2) % 3
            c, s = cos[joint], sin[joint]
            R[:, i, body] = Rp[:, i]
            np.multiply(c, Rp[:, j], out=R[:, j, body])
            R[:, j, body] += s * Rp[:, k]
            np.multiply(c, Rp[:, k], out=R[:, k, body])
            R[:, k, body] -= s * Rp[:, j]
    return R


def base_turn(before: FloatArray, after: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The rotation vector (3, m), rad, world axes, of each turn from the unit quaternions
    ``before`` to ``after`` (4, m: x y z w), and the quaternion (4, m) half-way along it."""
    v0, w0, v1, w1 = before[:3], before[3], after[:3], after[3]
    rel = np.empty_like(before)  # after ⊗ before⁻¹
    rel[:3] = w0 * v1 - w1 * v0 - _cross(v1, v0)
    rel[3] = w1 * w0 + (v1 * v0).sum(axis=0)
    sign = np.where(rel[3] < 0.0, -1.0, 1.0)  # the short way round
    sin_half = np.linalg.norm(rel[:3], axis=0)
    angle = 2.0 * np.arctan2(sin_half, sign * rel[3])
    scale = np.divide(sign * angle, sin_half, out=2.0 / rel[3], where=sin_half > 1e-12)
    middle = before + sign * after
    return rel[:3] * scale, middle / np.linalg.norm(middle, axis=0)


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """a × b over the first axis (3, …)."""
    return a[[1, 2, 0]] * b[[2, 0, 1]] - a[[2, 0, 1]] * b[[1, 2, 0]]
