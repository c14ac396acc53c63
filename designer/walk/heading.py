"""The walk's heading held against its drift: the yaw the robot turns beyond its plan, measured
by the IMU's gyro over each gait cycle, planned away in the next walking steps.

The plan's steps are open loop. Its landings are corrected in the support sole's frame
(:mod:`designer.walk.landing`), but the feet also turn together while both stand (a sole on one
corner pivots about it) and give in their servos under the weight: the torso then turns beyond
the plan, and a walk commanded sideways curves (designer/walk/README.md, "The heading hold").

:class:`HeadingHold` integrates the gyro's rate about the world's vertical into a yaw ``a``
(:func:`vertical_rate`; the gyro the controller is given, with its bias and noise). At each
step boundary ``k`` (time ``t_k``) it is given the plan's torso yaw ``p_k`` and the turn ``h_k``
the held rate added to the step that ended there. The heading's error is the IMU's turn beyond
the intended plan (the plan without the held turns) since the hold began,

    E_k = (a_k − a_0) − Σ_{j=1..k} (wrap(p_j − p_{j−1}) − h_j)    (rad),

averaged over the last gait cycle (``Ē_k = (E_k + E_{k−1}) / 2``: the torso's sway within a
cycle cancels), and when both steps were ordinary walking steps the held rate is a PI law on it,

    r = clip(−KP·Ē_k − KI·Σ Ē·Δt, ±LIMIT_RAD_S)    (rad/s),

the sum over those cycles' boundaries (``Δt`` the step's period; kept within what the limit
needs). Steady, the walk turns back to its intended heading. The error is taken against the
intended plan, not the plan with its held turns: the robot makes only part of a planned turn
(0.86 of it at a quarter of darwin_op's limit), so measured against its own corrections a hold
runs away (tried: darwin_op walking straight then turned 0.10 rad/s).

Units: rad, s, rad/s; yaw about the world's vertical (+ counter-clockwise, seen from above).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..frames import wxyz_vertical
from .se2 import wrap

KP = 0.8
"""The PI law's proportional gain on the heading's error, 1/s: a fifth of the error a 0.25 s
step, which the plan takes two steps later. Chosen from the walks in MuJoCo, not from a kick's
figure (designer/walk/README.md, "The heading hold": ``KP`` 1.2 with ``KI`` 0.3 made op3's
forward walk weave ±0.1 rad)."""
KI = 0.1
"""The PI law's integral gain, 1/s²: against a steady drift of 0.07 rad/s the heading's error
halves about every 5 s after its peak, under 0.1° after 30 s (``tests/walk/test_heading.py``'s
model of a robot making 0.86 of its planned turns)."""
LIMIT_RAD_S = 0.2
"""Largest held rate, rad/s (a fifth of darwin_op's turning limit; the largest drift measured,
op3 sidestepping, was 0.14 rad/s)."""


def vertical_rate(gyro: ArrayLike, quat: ArrayLike) -> float:
    """The turn rate about the world's vertical (rad/s) of an IMU reading angular velocity
    ``gyro`` (rad/s, IMU frame) at orientation ``quat`` (w, x, y, z; IMU to world)."""
    return float(np.dot(wxyz_vertical(quat), np.asarray(gyro, dtype=float)))


class HeadingHold:
    """The held yaw rate (:attr:`rate`, rad/s): the gyro integrated each tick
    (:meth:`integrate`), the heading's error judged at the step boundaries (:meth:`observe`)."""

    def __init__(self) -> None:
        self.rate = 0.0
        self.yaw = 0.0
        """The gyro's integrated turn about the vertical since :meth:`reset`, rad."""
        self.error = 0.0
        """The heading's error ``E_k`` at the last boundary (rad, + turned left of the plan)."""
        self._base: tuple[float, float] | None = None  # (a, p) where E was last measured
        self._sum = 0.0  # Σ Ē·Δt, rad·s
        self._last: tuple[float, bool] | None = None  # the last boundary's E and walking

    def reset(self) -> None:
        """No rate held, no turn integrated, no boundary seen."""
        self.rate = self.yaw = self.error = self._sum = 0.0
        self._base = self._last = None

    def forget(self) -> None:
        """The walk hands its steps to another controller, which turns the robot unseen: the
        next boundary starts the error's measurement again from the error reached (the rate
        and the integral kept)."""
        self._base = self._last = None

    def integrate(self, gyro: ArrayLike, quat: ArrayLike, dt: float) -> None:
        """One control tick of ``dt`` s at the IMU's reading (:func:`vertical_rate`)."""
        self.yaw += dt * vertical_rate(gyro, quat)

    def observe(self, period: float, yaw_plan: float, held: float, walking: bool) -> None:
        """A step boundary: the step that ended took ``period`` s, the plan's torso yaw at its
        end is ``yaw_plan`` (rad), the held rate added ``held`` (rad) to it, and ``walking``
        says whether it was an ordinary walking step; then the PI law (module docstring)."""
        if self._base is None:
            self._base = (self.yaw, yaw_plan)
            return
        a0, p0 = self._base
        self.error += (self.yaw - a0) - (float(wrap(yaw_plan - p0)) - held)
        self._base = (self.yaw, yaw_plan)
        last, self._last = self._last, (self.error, walking)
        if last is None or not (walking and last[1]):
            return
        mean = 0.5 * (self.error + last[0])
        bound = LIMIT_RAD_S / KI
        self._sum = min(max(self._sum + mean * period, -bound), bound)
        rate = -KP * mean - KI * self._sum
        self.rate = min(max(rate, -LIMIT_RAD_S), LIMIT_RAD_S)
