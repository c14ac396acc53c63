"""Sole clearance: how far a swing foot must move sideways so its sole keeps clear of the other.

Turning, the leading foot lands yawed by up to the stance limit (30°) beside the other, and its
heel swings inward: op3's 127 × 78 mm soles, planned at the stance limits alone, overlapped by
up to 13 mm at 1 rad/s, so in MuJoCo the leading foot landed on the other one and, when that
lifted, slid off it turning back (designer/walk/README.md, "Turning"). Outlines are convex
polygons (k, 2) in their sole frames (m); a sole pose is planar ``(x, y, yaw)`` (m, rad).
The separation of two convex outlines is measured along their edge normals (the separating
axis test): at most their distance, so a clearance it grants is never less than asked.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray

TOLERANCE_M = 1e-9
"""Rounding allowance (m) of a clearance already met."""


def placed(outline: ArrayLike, pose: ArrayLike) -> FloatArray:
    """The corners (k, 2) m of ``outline`` (k, 2) at planar pose ``pose`` (3,)."""
    p = np.asarray(pose, dtype=float)
    c, s = np.cos(p[2]), np.sin(p[2])
    return np.asarray(np.asarray(outline, dtype=float) @ np.array([[c, s], [-s, c]]) + p[:2])


def _normals(poly: FloatArray) -> FloatArray:
    """Unit edge normals (k, 2) of polygon ``poly`` (k, 2), either orientation."""
    e = np.roll(poly, -1, axis=0) - poly
    n = np.stack([e[:, 1], -e[:, 0]], axis=1)
    return np.asarray(n / np.linalg.norm(n, axis=1, keepdims=True))


def separations(fixed: FloatArray, moving: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(gaps, axes): for every edge normal of both polygons in both orientations (m, 2) the gap
    (m,) m between ``fixed`` and ``moving`` (k, 2) along it (negative: overlapping along it);
    the polygons are apart by at least the largest gap."""
    n = np.concatenate([_normals(fixed), _normals(moving)])
    n = np.concatenate([n, -n])
    gaps = (moving @ n.T).min(axis=0) - (fixed @ n.T).max(axis=0)
    return gaps, n


def clearing_shift(
    fixed: FloatArray, moving: FloatArray, direction: ArrayLike, clearance: float = 0.0
) -> float:
    """The least distance t ≥ 0 (m) to move polygon ``moving`` along unit ``direction`` (2,)
    so that it is at least ``clearance`` (m) apart from ``fixed`` (both (k, 2), one frame); 0
    within :data:`TOLERANCE_M` of it (feet side by side at the least separation stay put)."""
    gaps, n = separations(fixed, moving)
    if float(gaps.max()) >= clearance - TOLERANCE_M:
        return 0.0
    rate = n @ np.asarray(direction, dtype=float)
    ok = rate > 1e-9
    return float(((clearance - gaps[ok]) / rate[ok]).min())
