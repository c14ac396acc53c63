"""Planar poses ``(x, y, yaw)`` (m, m, rad) of feet and torso on the ground, vectorised.

A pose ``u`` maps its local frame to the walk's world frame (x forward, y left, z up):
``global(local, u) = u.xy + Rz(u.yaw)·local.xy`` with yaws added. Arrays are (..., 3).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray


def wrap(angle: ArrayLike) -> FloatArray:
    """Angles (rad) wrapped to [−π, π)."""
    return np.asarray((np.asarray(angle, dtype=float) + np.pi) % (2 * np.pi) - np.pi)


def pose_global(local: ArrayLike, frame: ArrayLike) -> FloatArray:
    """``local`` (..., 3) given in ``frame`` (..., 3), expressed in the world frame."""
    d, u = np.asarray(local, dtype=float), np.asarray(frame, dtype=float)
    c, s = np.cos(u[..., 2]), np.sin(u[..., 2])
    return np.stack(
        [
            u[..., 0] + c * d[..., 0] - s * d[..., 1],
            u[..., 1] + s * d[..., 0] + c * d[..., 1],
            wrap(u[..., 2] + d[..., 2]),
        ],
        axis=-1,
    )


def pose_relative(pose: ArrayLike, frame: ArrayLike) -> FloatArray:
    """World ``pose`` (..., 3) seen from ``frame`` (..., 3): the inverse of :func:`pose_global`."""
    p, u = np.asarray(pose, dtype=float), np.asarray(frame, dtype=float)
    c, s = np.cos(u[..., 2]), np.sin(u[..., 2])
    dx, dy = p[..., 0] - u[..., 0], p[..., 1] - u[..., 1]
    return np.stack([c * dx + s * dy, -s * dx + c * dy, wrap(p[..., 2] - u[..., 2])], axis=-1)


def interpolate(fraction: ArrayLike, a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Poses (n, 3) a fraction (n,) of the way from ``a`` to ``b`` (3,): position linearly,
    yaw along the shorter arc; ``fraction`` 0 gives ``a``, 1 gives ``b``."""
    f = np.atleast_1d(np.asarray(fraction, dtype=float))[:, None]
    pa, pb = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    d = pb - pa
    d[2] = wrap(d[2])
    out = pa + f * d
    out[:, 2] = wrap(out[:, 2])
    return out
