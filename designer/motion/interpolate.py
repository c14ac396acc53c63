"""Element interpolation: the kick table as smooth 6D pose trajectories.

Each element moves every body from its pose at the end of the previous element (the stance for
element 0) to the element's target with a quintic Hermite curve of zero end accelerations::

    p(τ) = h00(τ)·p0 + h01(τ)·p1 + d·(h10(τ)·v0 + h11(τ)·v1),   τ = (t − t_i) / d ∈ [0, 1]
    h00 = 1 − 10τ³ + 15τ⁴ − 6τ⁵    h01 = 10τ³ − 15τ⁴ + 6τ⁵
    h10 = τ − 6τ³ + 8τ⁴ − 3τ⁵       h11 = −4τ³ + 7τ⁴ − 3τ⁵

With v0 = v1 = 0 this is the minimum-jerk profile. A ``swing`` element ends the kick foot (and
the torso, if it moves: a lean adds to the strike) at v1 = 2·(p1 − p0)/d, the largest end
speed for which the motion stays monotonic (p = p0 + Δ·(2τ³ − τ⁴)). A ``joint_swing`` moves
the kick leg's joints on that profile instead (see :mod:`designer.motion.trajectory`).

A ``linear`` element (format 3) moves every body at constant speed, ``p = p0 + τ·(p1 − p0)``
(BasicKick's interpolation). A ``step`` element (format 3) is at its targets from its first
sample to its last: the poses jump at its start, as a keyframe engine's step target (the servos
then move as fast as they can; the authors' BasicKick kick element).

An element with via poses (format 4) moves each body that has them through them on a quintic
spline with the same end velocities and zero end accelerations (:mod:`designer.motion.via_path`).

The element after a swing starts from that velocity and brakes it within a quarter of its
duration: its velocity term becomes ``T_b·v0·h10(t/T_b)`` with T_b = d/4,
which has slope v0 at t = 0 and vanishes with its first two derivatives at T_b. Velocity and
acceleration are therefore continuous everywhere, and the foot follows through after the strike
by about 0.2·T_b·v0 (1.5 cm for DARwIn-OP's 0.6 s retract after a 0.5 m/s strike).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..frames import FloatArray, IntArray
from ..kick.io import BODIES, Kick
from ..kick.model import Pose
from .via_path import apply_vias

SWING_SPEEDUP = 2.0
BRAKE_FRACTION = 0.25


@dataclass(frozen=True)
class PoseTrajectory:
    """Sampled poses: ``t`` (n,) s; ``poses`` (n, 3, 6) for left foot, torso, right foot as
    (x, y, z, roll, pitch, yaw) in m and rad; ``element`` (n,) index of the element each sample
    belongs to; ``boundaries`` (k+1,) element start times and the end time, s."""

    t: FloatArray
    poses: FloatArray
    element: IntArray
    boundaries: FloatArray


def keyframes(kick: Kick, stance: dict[str, Pose]) -> FloatArray:
    """Poses at element boundaries, (k+1, 3, 6), m and rad; row 0 is the stance."""
    rows = [[stance[b].as_tuple() for b in BODIES]]
    rows += [[e.pose(b).as_tuple() for b in BODIES] for e in kick.elements]
    key = np.array(rows, dtype=float)
    key[..., 3:] = np.radians(key[..., 3:])
    return key


SWING_PROFILES = ("swing", "joint_swing")


def swing_shape(tau: FloatArray) -> FloatArray:
    """The swing profile from rest to peak speed: s = 2τ³ − τ⁴, s(1) = 1, s'(1) = 2, s''(1) = 0."""
    return 2 * tau**3 - tau**4


def boundary_velocities(kick: Kick, key: FloatArray) -> FloatArray:
    """Velocities at element boundaries, (k+1, 3, 6): zero except after a swing element, which
    ends the kick foot and the torso at twice their mean velocity.

    A ``joint_swing`` gets the straight-line estimate here;
    :func:`designer.motion.trajectory.generate` replaces it with the foot velocity the joints really
    have.
    """
    vel = np.zeros_like(key)
    moving = [BODIES.index(f"{kick.kick_foot}_foot"), BODIES.index("torso")]
    for i, element in enumerate(kick.elements):
        if element.profile in SWING_PROFILES:
            delta = key[i + 1, moving] - key[i, moving]
            vel[i + 1, moving] = SWING_SPEEDUP * delta / element.duration
    return vel


def element_shape(kick: Kick, t: FloatArray, element: IntArray, bounds: FloatArray) -> FloatArray:
    """Each sample's progress (n,) from its element's start value (0) to its end value (1):
    minimum-jerk for every profile but ``linear`` (τ) and ``step`` (1 throughout), as the joint
    offsets move."""
    durations = np.array([e.duration for e in kick.elements])
    tau = np.clip((t - bounds[element]) / durations[element], 0.0, 1.0)
    shape = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    profiles = np.array([e.profile for e in kick.elements])[element]
    return np.where(profiles == "step", 1.0, np.where(profiles == "linear", tau, shape))


def sample_times(total: float, rate: float) -> FloatArray:
    """Sample instants 0, 1/rate, ..., up to and including ``total`` (s)."""
    n = int(np.floor(total * rate + 1e-9))
    t = np.arange(n + 1) / rate
    if total - t[-1] > 1e-9:
        t = np.append(t, total)
    return t


def interpolate(
    kick: Kick, stance: dict[str, Pose], rate: float, velocities: FloatArray | None = None
) -> PoseTrajectory:
    """Sample the kick's pose trajectory at ``rate`` Hz (see module docstring).

    ``velocities`` (k+1, 3, 6) overrides :func:`boundary_velocities` (m/s, rad/s).
    """
    key = keyframes(kick, stance)
    vel = boundary_velocities(kick, key) if velocities is None else velocities
    durations = np.array([e.duration for e in kick.elements])
    bounds = np.concatenate([[0.0], np.cumsum(durations)])
    t = sample_times(float(bounds[-1]), rate)
    idx = np.clip(np.searchsorted(bounds, t, side="right") - 1, 0, len(durations) - 1)
    d = durations[idx]
    tau = np.clip((t - bounds[idx]) / d, 0.0, 1.0)
    t3, t4, t5 = tau**3, tau**4, tau**5
    h00 = 1 - 10 * t3 + 15 * t4 - 6 * t5
    h01 = 10 * t3 - 15 * t4 + 6 * t5
    h11 = -4 * t3 + 7 * t4 - 3 * t5
    brake = BRAKE_FRACTION * d
    tb = np.clip((t - bounds[idx]) / brake, 0.0, 1.0)
    h10 = tb - 6 * tb**3 + 8 * tb**4 - 3 * tb**5
    # each sample mixes two keyframes and two boundary velocities: one (n, 2k+2) weight matrix
    # against the stacked keyframes and velocities, a single matrix product
    k1 = len(key)
    weights = np.zeros((len(t), 2 * k1))
    rows = np.arange(len(t))
    weights[rows, idx] = h00
    weights[rows, idx + 1] = h01
    weights[rows, k1 + idx] = brake * h10
    weights[rows, k1 + idx + 1] = d * h11
    linear = np.array([e.profile == "linear" for e in kick.elements])[idx]
    weights[rows[linear], idx[linear]] = 1.0 - tau[linear]
    weights[rows[linear], idx[linear] + 1] = tau[linear]
    weights[rows[linear], k1 + idx[linear]] = 0.0
    weights[rows[linear], k1 + idx[linear] + 1] = 0.0
    step = np.array([e.profile == "step" for e in kick.elements])[idx]
    weights[rows[step], idx[step]] = 0.0
    weights[rows[step], idx[step] + 1] = 1.0
    weights[rows[step], k1 + idx[step]] = 0.0
    weights[rows[step], k1 + idx[step] + 1] = 0.0
    basis = np.concatenate([key.reshape(k1, -1), vel.reshape(k1, -1)])
    poses = (weights @ basis).reshape(len(t), *key.shape[1:])
    if any(e.via for e in kick.elements):  # format 4: the bodies with via poses pass them
        poses = apply_vias(kick, key, vel, t, idx, bounds, poses)
    return PoseTrajectory(t=t, poses=poses, element=idx, boundaries=bounds)
