"""The path through an element's via poses (format 4, :mod:`designer.kick.via`).

A body with via poses in element i moves from its pose at the element's start through each via
pose, at its time t_j·d, to its target, on the quintic interpolating spline (scipy's
``make_interp_spline``, k = 5) whose end conditions are those the element's profile has: the
boundary velocities of :func:`designer.motion.interpolate.boundary_velocities` (zero, or a
swing's end speed, or the speed the previous swing left) and zero accelerations. Velocity and
acceleration are therefore continuous at the element's ends, as for every profile, and the
spline is C⁴ at the via poses. Without via poses that spline is the element's quintic Hermite
curve itself (the ``smooth`` profile). Positions in m, angles in rad, per coordinate (as the
other profiles interpolate them).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline

from ..frames import FloatArray, IntArray
from ..kick.io import BODIES, Kick

VIA_DEGREE = 5


def via_spline(times: FloatArray, poses: FloatArray, v0: FloatArray, v1: FloatArray) -> BSpline:
    """The quintic spline through ``poses`` (m, 6: m and rad) at ``times`` (m,) s, with first
    derivatives ``v0`` and ``v1`` (6,) and zero second derivatives at the first and last time."""
    zero = np.zeros(poses.shape[1])
    # (derivative order, value) pairs at each end: scipy takes them, scipy-stubs types only
    # the named conditions
    ends: Any = ([(1, v0), (2, zero)], [(1, v1), (2, zero)])
    return make_interp_spline(times, poses, k=VIA_DEGREE, bc_type=ends, axis=0)


def via_knots(kick: Kick, i: int, body: str, key: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Element ``i``'s knots for ``body``: times from the element's start (s) and poses (m, rad):
    its start pose, its via poses in time order, its target (``key`` the boundary poses of
    :func:`designer.motion.interpolate.keyframes`)."""
    e = kick.elements[i]
    b = BODIES.index(body)
    vias = sorted((v for v in e.via if v.body == body), key=lambda v: v.t)
    mid = np.array([v.pose.as_tuple() for v in vias], dtype=float).reshape(-1, 6)
    mid[:, 3:] = np.radians(mid[:, 3:])
    times = np.array([0.0, *(v.t * e.duration for v in vias), e.duration])
    return times, np.concatenate([key[i : i + 1, b], mid, key[i + 1 : i + 2, b]])


def apply_vias(
    kick: Kick,
    key: FloatArray,
    vel: FloatArray,
    t: FloatArray,
    element: IntArray,
    bounds: FloatArray,
    poses: FloatArray,
) -> FloatArray:
    """``poses`` (n, 3, 6) with each body that has via poses moved through them in its element
    (a new array; ``key``, ``vel`` (k+1, 3, 6) the boundary poses and velocities, ``t`` (n,) the
    sample times, ``element`` (n,) their elements, ``bounds`` the element start times)."""
    out = poses.copy()
    for i, e in enumerate(kick.elements):
        sel = np.flatnonzero(element == i)
        for body in sorted({v.body for v in e.via}):
            b = BODIES.index(body)
            times, knots = via_knots(kick, i, body, key)
            spline = via_spline(times, knots, vel[i, b], vel[i + 1, b])
            out[sel, b] = spline(np.clip(t[sel] - bounds[i], 0.0, e.duration))
    return out
