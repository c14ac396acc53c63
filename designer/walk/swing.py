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


def strike_profile(u: FloatArray) -> tuple[FloatArray, FloatArray]:
    """g(u) = 2u³ − u⁴ and dg/du on [0, 1]: from rest (zero velocity and acceleration) to the
    end at its peak rate 2 (twice the mean) with zero acceleration: a foot that meets the ball
    at its fastest."""
    return 2 * u**3 - u**4, 6 * u**2 - 4 * u**3


def brake_profile(w: FloatArray, v0: float) -> tuple[FloatArray, FloatArray]:
    """The quintic b(w) on [0, 1] with b(0) = 0, b'(0) = ``v0``, b''(0) = 0 and b(1) = 1,
    b'(1) = b''(1) = 0 (w and b in units of the span, v0 in span per unit w), and db/dw: the
    follow-through after the strike, braking to rest at the landing pose."""
    # b = v0·w + c3·w³ + c4·w⁴ + c5·w⁵ with the three end conditions
    A = np.array([[1.0, 1.0, 1.0], [3.0, 4.0, 5.0], [6.0, 12.0, 20.0]])
    c3, c4, c5 = np.linalg.solve(A, np.array([1.0 - v0, -v0, 0.0]))
    b = v0 * w + c3 * w**3 + c4 * w**4 + c5 * w**5
    db = v0 + 3 * c3 * w**2 + 4 * c4 * w**3 + 5 * c5 * w**4
    return b, db


def return_profile(w: FloatArray) -> tuple[FloatArray, FloatArray]:
    """r(w) = w·(1 − w)⁴ and dr/dw on [0, 1]: the follow-through of an axis on which the kick
    foot lands where it struck, in units of its strike velocity (r'(0) = 1, r(0) = r(1) = 0,
    r'(1) = 0): it turns back at w = 1/5, (1/5)(4/5)⁴ = 0.082 of the strike velocity beyond
    the strike (w·(1 − w)³: 0.105, at 1/4), so the target pulls back less far through the
    ball (designer/walk/README.md)."""
    return w * (1 - w) ** 4, (1 - w) ** 3 * (1 - 5 * w)


def kick_poses(step: Step, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(poses, velocities) (n, 6) of a kick step's swing foot: in single support it goes from
    its start pose to ``step.via`` by :func:`strike_profile` (at its peak speed when it gets
    there, at phase ``strike_phase``), then on by :func:`brake_profile` (its velocity carried
    on, braked to rest) to its end pose, or by :func:`return_profile` back to the strike pose
    on an axis where it lands where it struck; it lifts as a walking step does."""
    assert step.via is not None
    t = np.atleast_1d(np.asarray(t, dtype=float))
    start = np.asarray(step.foot_start(step.swing), dtype=float)
    via = np.asarray(step.via, dtype=float)
    end = np.asarray(step.foot_end(step.swing), dtype=float)
    s, rate = single_support_phase(step, t)
    sk = step.strike_phase
    first = s < sk
    u = np.clip(s / sk, 0.0, 1.0)
    w = np.clip((s - sk) / (1.0 - sk), 0.0, 1.0)
    d1 = via - start
    d1[2] = wrap(d1[2])
    d2 = end - via
    d2[2] = wrap(d2[2])
    g, dg = strike_profile(u)
    # the strike's velocity at the ball (per unit s), as a multiple of the brake span (per unit w)
    v_strike = 2.0 * d1 / sk * (1.0 - sk)
    poses = np.zeros((len(t), 6))
    vel = np.zeros((len(t), 6))
    out = np.zeros((len(t), 3))
    dout = np.zeros((len(t), 3))
    out[first] = start + g[first, None] * d1
    dout[first] = (dg[first, None] / sk) * d1
    later = ~first
    for k in range(3):
        span = d2[k]
        if abs(span) > 1e-12:
            b, db = brake_profile(w[later], float(v_strike[k] / span))
            out[later, k] = via[k] + b * span
            dout[later, k] = db * span / (1.0 - sk)
        else:  # no net motion on this axis: the strike velocity braked to rest and back
            v = float(v_strike[k])
            r, dr = return_profile(w[later])
            out[later, k] = via[k] + v * r
            dout[later, k] = v * dr / (1.0 - sk)
    out[:, 2] = wrap(out[:, 2])
    v_lift, dv = lift_profile(s)
    poses[:, [0, 1, 5]] = out
    poses[:, 2] = step.step_height * v_lift
    vel[:, [0, 1, 5]] = dout * rate[:, None]
    vel[:, 2] = step.step_height * dv * rate
    return poses, vel


def foot_poses(step: Step, side: Side, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(poses, velocities) (n, 6) of foot ``side`` during ``step`` at times ``t`` (n,) s: the
    support foot stays at its start pose; the swing foot follows the curves above (a kick
    step's, :func:`kick_poses`)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    start, end = np.asarray(step.foot_start(side)), np.asarray(step.foot_end(side))
    poses = np.zeros((len(t), 6))
    vel = np.zeros((len(t), 6))
    if side == step.support:
        poses[:, [0, 1, 5]] = start
        return poses, vel
    if step.via is not None:
        return kick_poses(step, t)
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
