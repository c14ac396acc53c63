"""How the leg joints change when the body is rotated about the support foot.

For every trajectory sample, the joint angles' derivative (rad/rad) with respect to a rotation of
the torso pose about world x and world y through the support point (the support sole, or the
midpoint of both soles in double support), the feet held where the trajectory puts them. The
stationary controller uses it to apply its tilt feedback through the leg IK in one
matrix-vector product per tick. Central differences of the platform's IK, step ``EPS`` rad.
"""

from __future__ import annotations

import numpy as np

from ..frames import FloatArray, pose_to_transform
from ..kick.io import Kick
from ..motion.trajectory import Trajectory
from ..robot.ik import solver_for
from ..robot.platform import Robot

EPS = 1e-3


def support_labels(kick: Kick, traj: Trajectory) -> list[str]:
    """The support ("left", "right", "double") of every sample."""
    return [kick.elements[int(i)].support for i in traj.element]


def pivots(traj: Trajectory, supports: list[str]) -> FloatArray:
    """Support points (n, 3) in the stance frame, m."""
    left, right = traj.left_foot[:, :3], traj.right_foot[:, :3]
    mode = np.array(supports)
    out = 0.5 * (left + right)
    out[mode == "left"] = left[mode == "left"]
    out[mode == "right"] = right[mode == "right"]
    return out


def _rotation(axis: int, angle: float) -> FloatArray:
    c, s = np.cos(angle), np.sin(angle)
    R = np.eye(3)
    i, j = [(1, 2), (0, 2)][axis]
    sign = 1.0 if axis == 0 else -1.0
    R[i, i], R[j, j] = c, c
    R[i, j], R[j, i] = -sign * s, sign * s
    return R


def _about(pivot: FloatArray, R: FloatArray) -> FloatArray:
    """Rigid transforms (n, 4, 4) rotating by ``R`` about the points ``pivot`` (n, 3)."""
    G = np.tile(np.eye(4), (len(pivot), 1, 1))
    G[:, :3, :3] = R
    G[:, :3, 3] = pivot - pivot @ R.T
    return G


def body_rotation_jacobian(robot: Robot, traj: Trajectory, supports: list[str]) -> FloatArray:
    """d q / d (roll, pitch) of the body about the support point: (n, nj, 2), rad/rad."""
    solver = solver_for(robot)
    torso = pose_to_transform(traj.torso)
    soles = {"left": pose_to_transform(traj.left_foot), "right": pose_to_transform(traj.right_foot)}
    piv = pivots(traj, supports)
    n, nj = traj.q.shape
    J = np.zeros((n, nj, 2))
    for axis in (0, 1):
        qs = []
        for sign in (1.0, -1.0):
            T = _about(piv, _rotation(axis, sign * EPS)) @ torso
            legs = solver.solve(T, soles)
            q = traj.q.copy()
            for side, sol in legs.items():
                q[:, robot.leg_index[side]] = sol.q
            qs.append(q)
        J[:, :, axis] = (qs[0] - qs[1]) / (2 * EPS)
    return J
