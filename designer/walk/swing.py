"""Swing-foot trajectories: the moving foot of a :class:`~designer.walk.step.Step`.

The foot moves only in single support, ``s = clip((φ − φ1)/(φ2 − φ1), 0, 1)`` with step phase
``φ = t/T``. Along the ground it follows the minimum-jerk curve ``h(s) = 10s³ − 15s⁴ + 6s⁵``
from its start to its end pose (x, y, and yaw along the shorter arc); it lifts by
``step_height·v(s)`` with ``v(s) = 64·s³(1 − s)³``, which peaks at 1 at mid-swing (s = ½). Both
have zero velocity and acceleration at lift-off and touchdown, so the foot lands softly.
Poses are (n, 6) ``(x, y, z, roll, pitch, yaw)`` of the sole centre in the walk's world frame
(m, rad), velocities (n, 6) in m/s and rad/s.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray
from .se2 import interpolate, wrap
from .step import Side, Step


def single_support_phase(step: Step, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(s, ds/dt): the single-support phase (n,) in [0, 1] at times ``t`` (n,) s from the
    step's start, and its rate (1/s; 0 outside single support)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    ph1, ph2 = step.ph_single
    span = (ph2 - ph1) * step.period
    raw = (t - ph1 * step.period) / span
    s = np.clip(raw, 0.0, 1.0)
    rate = np.where((raw > 0.0) & (raw < 1.0), 1.0 / span, 0.0)
    return s, rate


def ground_profile(s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """h(s) and dh/ds: the fraction of the way along the ground."""
    return s**3 * (10 - 15 * s + 6 * s**2), 30 * s**2 * (1 - s) ** 2


def lift_profile(s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """v(s) and dv/ds: the lift as a fraction of the step height."""
    return 64 * s**3 * (1 - s) ** 3, 192 * s**2 * (1 - s) ** 2 * (1 - 2 * s)


def foot_poses(step: Step, side: Side, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(poses, velocities) (n, 6) of foot ``side`` during ``step`` at times ``t`` (n,) s: the
    support foot stays at its start pose; the swing foot follows the curves above."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    start, end = np.asarray(step.foot_start(side)), np.asarray(step.foot_end(side))
    poses = np.zeros((len(t), 6))
    vel = np.zeros((len(t), 6))
    if side == step.support:
        poses[:, [0, 1, 5]] = start
        return poses, vel
    s, rate = single_support_phase(step, t)
    h, dh = ground_profile(s)
    v, dv = lift_profile(s)
    planar = interpolate(h, start, end)
    delta = end - start
    delta[2] = wrap(delta[2])
    poses[:, [0, 1, 5]] = planar
    poses[:, 2] = step.step_height * v
    vel[:, [0, 1, 5]] = (dh * rate)[:, None] * delta
    vel[:, 2] = step.step_height * dv * rate
    return poses, vel
