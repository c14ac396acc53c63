"""Frames, angles and quaternion conventions, written down once.

Stance frame: origin on the ground midway between the feet at the start of a kick, x forward,
y left, z up. A 6D pose is ``(x, y, z, roll, pitch, yaw)``: metres, and angles applied as
``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``. Kick files store angles in degrees; arrays inside the
library hold radians.

Quaternions: MuJoCo and viser use ``(w, x, y, z)``; pinocchio and scipy use ``(x, y, z, w)``.
Convert only with :func:`wxyz_to_xyzw` and :func:`xyzw_to_wxyz`; :func:`rpy_to_wxyz` and
:func:`matrix_to_wxyz` give MuJoCo/viser order directly, :func:`matrix_to_xyzw` pinocchio's.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.spatial.transform import Rotation

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]


def _rotation_rows(rpy: FloatArray) -> FloatArray:
    """The nine entries of ``Rz(yaw) Ry(pitch) Rx(roll)``, row-major, as (9, m) for angles
    (m, 3), rad."""
    c, s = np.cos(rpy.T), np.sin(rpy.T)  # (3, m): rows contiguous for the products below
    cr, cp, cy = c
    sr, sp, sy = s
    cysp, sysp = cy * sp, sy * sp
    out = np.empty((9, rpy.shape[0]))
    out[0] = cy * cp
    out[1] = cysp * sr - sy * cr
    out[2] = cysp * cr + sy * sr
    out[3] = sy * cp
    out[4] = sysp * sr + cy * cr
    out[5] = sysp * cr - cy * sr
    np.negative(sp, out=out[6])
    out[7] = cp * sr
    out[8] = cp * cr
    return out


def rpy_to_matrix(rpy: ArrayLike) -> FloatArray:
    """Rotations ``Rz(yaw) Ry(pitch) Rx(roll)`` ``[..., 3, 3]`` from ``[..., (roll, pitch, yaw)]``,
    rad.

    The closed-form product of the three elementary rotations, vectorised over the leading axes
    (scipy's ``Rotation.from_euler("ZYX", ...)`` gives the same matrices to 1e-15, through
    quaternions, at 20 times the cost: ``tests/test_frames.py`` compares them)."""
    rpy = np.asarray(rpy, dtype=float)
    rows = _rotation_rows(rpy.reshape(-1, 3))
    return np.ascontiguousarray(rows.T).reshape(*rpy.shape[:-1], 3, 3)


def matrix_to_rpy(R: ArrayLike) -> FloatArray:
    """Inverse of :func:`rpy_to_matrix`: ``[..., (roll, pitch, yaw)]`` in rad, pitch within
    [-pi/2, pi/2], for rotation matrices ``[..., 3, 3]``.

    With ``R = Rz(yaw) Ry(pitch) Rx(roll)``: ``yaw = atan2(R10, R00)``, ``pitch = atan2(-R20,
    hypot(R21, R22))``, ``roll = atan2(R21, R22)``; at gimbal lock (``|cos pitch| < 1e-9``) roll
    is 0 and ``yaw = atan2(-R01, R11)``, scipy's convention there. Closed form, vectorised: the
    same angles as scipy's ``Rotation.from_matrix(R).as_euler("ZYX")`` (to 1e-12,
    ``tests/test_frames.py``) without its per-call cost (~0.15 ms)."""
    R = np.asarray(R, dtype=float)
    r00, r01, r10, r11 = R[..., 0, 0], R[..., 0, 1], R[..., 1, 0], R[..., 1, 1]
    r20, r21, r22 = R[..., 2, 0], R[..., 2, 1], R[..., 2, 2]
    cos_pitch = np.hypot(r21, r22)
    locked = cos_pitch < 1e-9
    out = np.empty(R.shape[:-1])
    out[..., 0] = np.where(locked, 0.0, np.arctan2(r21, r22))
    out[..., 1] = np.arctan2(-r20, cos_pitch)
    out[..., 2] = np.where(locked, np.arctan2(-r01, r11), np.arctan2(r10, r00))
    return out


def rpy_to_wxyz(rpy: ArrayLike) -> FloatArray:
    """Quaternions ``[..., (w, x, y, z)]`` (MuJoCo/viser order) of ``Rz(yaw) Ry(pitch) Rx(roll)``
    for ``[..., (roll, pitch, yaw)]``, rad: the product ``q_z(yaw) q_y(pitch) q_x(roll)`` of the
    half-angle quaternions, closed form (scipy's ``from_euler("ZYX", ...).as_quat()`` up to
    sign, ``tests/test_frames.py``)."""
    half = 0.5 * np.asarray(rpy, dtype=float)
    c, s = np.cos(half), np.sin(half)
    cr, cp, cy = c[..., 0], c[..., 1], c[..., 2]
    sr, sp, sy = s[..., 0], s[..., 1], s[..., 2]
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


def matrix_to_wxyz(R: ArrayLike) -> FloatArray:
    """The quaternion ``(w, x, y, z)`` (MuJoCo/viser order) of one rotation matrix (3, 3), by
    MuJoCo's ``mju_mat2Quat`` (a batch: :func:`matrix_to_xyzw`)."""
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, np.ascontiguousarray(R, dtype=float).reshape(9))
    return quat


def wxyz_vertical(q: ArrayLike) -> tuple[float, float, float]:
    """The world's vertical (its unit z axis) in the frame of one MuJoCo/viser quaternion
    ``(w, x, y, z)``: the third row of its rotation matrix ``R`` (body to world)."""
    w, x, y, z = (float(v) for v in np.asarray(q, dtype=float).reshape(4))
    return 2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)


def pose_to_transform(pose: ArrayLike) -> FloatArray:
    """Homogeneous transforms ``[..., 4, 4]`` from poses ``[..., (x, y, z, roll, pitch, yaw)]``."""
    pose = np.asarray(pose, dtype=float)
    flat = pose.reshape(-1, 6)
    R = _rotation_rows(flat[:, 3:])
    T = np.empty((16, flat.shape[0]))
    T[[0, 1, 2, 4, 5, 6, 8, 9, 10]] = R
    T[[3, 7, 11]] = flat[:, :3].T
    T[12:15] = 0.0
    T[15] = 1.0
    return np.ascontiguousarray(T.T).reshape(*pose.shape[:-1], 4, 4)


def transform_to_pose(T: ArrayLike) -> FloatArray:
    """Poses ``[..., (x, y, z, roll, pitch, yaw)]`` (m, rad) from transforms ``[..., 4, 4]``."""
    T = np.asarray(T, dtype=float)
    return np.concatenate([T[..., :3, 3], matrix_to_rpy(T[..., :3, :3])], axis=-1)


def matrix_to_xyzw(R: ArrayLike) -> FloatArray:
    """Quaternions ``[..., (x, y, z, w)]`` (pinocchio order) from rotation matrices."""
    R = np.asarray(R, dtype=float)
    return Rotation.from_matrix(R.reshape(-1, 3, 3)).as_quat().reshape(*R.shape[:-2], 4)


def wxyz_to_matrix(q: ArrayLike) -> FloatArray:
    """Rotation matrices ``[..., 3, 3]`` from MuJoCo/viser quaternions ``[..., (w, x, y, z)]``."""
    xyzw = wxyz_to_xyzw(q)
    return Rotation.from_quat(xyzw.reshape(-1, 4)).as_matrix().reshape(*xyzw.shape[:-1], 3, 3)


def wxyz_to_xyzw(q: ArrayLike) -> FloatArray:
    """MuJoCo/viser quaternion order to pinocchio/scipy order."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def xyzw_to_wxyz(q: ArrayLike) -> FloatArray:
    """Pinocchio/scipy quaternion order to MuJoCo/viser order."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([q[..., 3:], q[..., :3]], axis=-1)
