"""The analytic ZMP and COM of one walking step (paper section V.A, equations 3–7).

Per step ``i`` of period ``T = t_STEP`` the ZMP is the trapezoid of **equation 3**, written in
time ``t = φ·T`` with ``T1 = φ1·T`` and ``T2 = φ2·T`` (single support on ``[T1, T2)``)::

    p(t) = C_i + m·t              0  ≤ t < T1     (ramp from the torso point C_i to L_i)
    p(t) = L_i                    T1 ≤ t < T2     (the support point, on the support sole)
    p(t) = L_i + n·(t − T2)       T2 ≤ t ≤ T      (ramp to the next torso point C_{i+1})

with the slopes of **equations 5 and 6** in m/s (the paper's per-phase slopes over ``T``)::

    m = (L_i − C_i) / T1                n = −(L_i − C_{i+1}) / (T − T2)

The COM with zero ZMP error is **equation 4**, with ``τ = t_ZMP = √(z/g)``::

    x(t) = p(t) + a_p·e^{t/τ} + a_n·e^{−t/τ} + r(t)
    r(t) = −m·τ·sinh((t − T1)/τ)  on the first ramp,  0 in single support,
    r(t) = −n·τ·sinh((t − T2)/τ)  on the second ramp,

(equation 4 written in time: its ``m·t_ZMP·(φ − φ1)/φ_ZMP`` is the ramp ``p(t) − L_i``). Every
piece satisfies the LIPM **equation 7**, ``ẍ = (x − p)/τ²``, and x, ẋ are continuous at T1, T2.

``a_p`` and ``a_n`` come from the step's boundary conditions. :func:`nominal_segment` uses the
paper's: ``x(0) = C_i`` and ``x(T) = C_{i+1}`` (the COM passes over the ZMP at each step
boundary). Successive nominal steps join in position but in general not in velocity (only in
steady walking, by symmetry), so :func:`continuous_segment` starts from the COM's actual
position and velocity instead (continuity) and frees the support point by ``δ`` (``L_i + δ``)
to bring the divergent component ``ξ = x + τ·ẋ`` at the step's end to a target (the next
step's nominal ``ξ(0)``, or ``C_{i+1}`` to come to rest): three linear conditions for
``a_p, a_n, δ`` per axis. For a start on the nominal solution ``δ = 0`` and it *is* the
paper's; deviations of ``x − τ·ẋ`` decay by ``e^{−T/τ}`` per step.

Everything is per horizontal axis, vectorised: points are (2,) arrays (x, y) in the walk's
world frame (the stance frame of :meth:`designer.walk.controller.WalkController.reset`), times
(n,) arrays in s from the step's start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..cache import readonly
from ..frames import FloatArray
from .walk_errors import WalkError


@dataclass(frozen=True)
class ComSegment:
    """One step's trapezoidal ZMP (eq. 3) and closed-form COM (eq. 4); arrays (2,), read-only.

    ``period`` T (s), ``tau`` t_ZMP (s), ``t1``/``t2`` the single-support bounds (s);
    ``start`` C_i, ``support`` L_i (already shifted by :attr:`shift`), ``end`` C_{i+1} (m);
    ``a_p``/``a_n`` (m); ``shift`` δ (m), zero for :func:`nominal_segment`.
    """

    period: float
    tau: float
    t1: float
    t2: float
    start: FloatArray
    support: FloatArray
    end: FloatArray
    a_p: FloatArray
    a_n: FloatArray
    shift: FloatArray

    def __post_init__(self) -> None:
        for name in ("start", "support", "end", "a_p", "a_n", "shift"):
            readonly(getattr(self, name))

    @property
    def m(self) -> FloatArray:
        """First ramp's slope (eq. 5 / T), m/s."""
        return (self.support - self.start) / self.t1

    @property
    def n(self) -> FloatArray:
        """Second ramp's slope (eq. 6 / T), m/s."""
        return (self.end - self.support) / (self.period - self.t2)

    def zmp(self, t: ArrayLike) -> FloatArray:
        """ZMP p(t) (n, 2), m, at times ``t`` (n,) s from the step's start (eq. 3)."""
        return self.evaluate(t)[0]

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """(p, x, ẋ, ẍ) at times ``t`` (n,) s: ZMP (n, 2) m, COM (n, 2) m, m/s, m/s².

        The analytic derivatives of eq. 4; times outside [0, T] extend the end pieces.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))[:, None]
        tau = self.tau
        ramp1 = t < self.t1
        ramp2 = t >= self.t2
        p = np.where(
            ramp1,
            self.start + self.m * t,
            np.where(ramp2, self.support + self.n * (t - self.t2), self.support),
        )
        dp = np.where(ramp1, self.m, np.where(ramp2, self.n, 0.0))
        ep, en = np.exp(t / tau), np.exp(-t / tau)
        s1, s2 = (t - self.t1) / tau, (t - self.t2) / tau
        r = np.where(
            ramp1, -self.m * tau * np.sinh(s1), np.where(ramp2, -self.n * tau * np.sinh(s2), 0.0)
        )
        dr = np.where(ramp1, -self.m * np.cosh(s1), np.where(ramp2, -self.n * np.cosh(s2), 0.0))
        ddr = np.where(
            ramp1, -self.m * np.sinh(s1) / tau, np.where(ramp2, -self.n * np.sinh(s2) / tau, 0.0)
        )
        x = p + self.a_p * ep + self.a_n * en + r
        v = dp + (self.a_p * ep - self.a_n * en) / tau + dr
        a = (self.a_p * ep + self.a_n * en) / tau**2 + ddr
        return p, x, v, a

    def state(self, t: float) -> ComState:
        """The COM's state at time ``t`` s from the step's start."""
        p, x, v, a = self.evaluate([t])
        return ComState(position=x[0], velocity=v[0], acceleration=a[0], zmp=p[0])


@dataclass(frozen=True)
class ComState:
    """The horizontal COM state handed between sub-controllers (eq. 13's initial value):
    ``position`` m, ``velocity`` m/s, ``acceleration`` m/s², ``zmp`` m; each (2,) x, y in the
    walk's world frame, read-only."""

    position: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    zmp: FloatArray

    def __post_init__(self) -> None:
        for name in ("position", "velocity", "acceleration", "zmp"):
            object.__setattr__(self, name, readonly(np.array(getattr(self, name), dtype=float)))

    def divergent(self, tau: float) -> FloatArray:
        """ξ = x + τ·ẋ (m), the LIPM's unstable component (the capture point)."""
        return np.asarray(self.position + tau * self.velocity)


def _vec(v: ArrayLike) -> FloatArray:
    return np.array(np.broadcast_to(np.asarray(v, dtype=float), (2,)))


def _times(period: float, tau: float, ph_single: tuple[float, float]) -> tuple[float, float]:
    ph1, ph2 = ph_single
    if not (period > 0 and tau > 0 and 0.0 < ph1 < ph2 < 1.0):
        raise WalkError(f"bad step timing: period {period}, tau {tau}, ph_single {ph_single}")
    return ph1 * period, ph2 * period


def nominal_segment(
    period: float,
    tau: float,
    ph_single: tuple[float, float],
    start: ArrayLike,
    support: ArrayLike,
    end: ArrayLike,
) -> ComSegment:
    """The paper's step: ``a_p, a_n`` from ``x(0) = C_i`` and ``x(T) = C_{i+1}``.

    With ``E = e^{T/τ}``, ``c1 = −m·τ·sinh(T1/τ)`` and ``c2 = n·τ·sinh((T − T2)/τ)`` these are
    ``a_p + a_n = c1`` and ``a_p·E + a_n/E = c2``, so ``a_p = (c2 − c1/E)/(E − 1/E)`` and
    ``a_n = (c1·E − c2)/(E − 1/E)``. ``start``, ``support``, ``end``: (2,) m.
    """
    t1, t2 = _times(period, tau, ph_single)
    c0, sp, c1 = _vec(start), _vec(support), _vec(end)
    m = (sp - c0) / t1
    n = (c1 - sp) / (period - t2)
    k1 = -m * tau * np.sinh(t1 / tau)
    k2 = n * tau * np.sinh((period - t2) / tau)
    E = np.exp(period / tau)
    a_p = (k2 - k1 / E) / (E - 1 / E)
    a_n = (k1 * E - k2) / (E - 1 / E)
    return ComSegment(period, tau, t1, t2, c0, sp, c1, a_p, a_n, np.zeros(2))


def continuous_segment(
    period: float,
    tau: float,
    ph_single: tuple[float, float],
    start: ArrayLike,
    support: ArrayLike,
    end: ArrayLike,
    position: ArrayLike,
    velocity: ArrayLike,
    divergent_end: ArrayLike,
) -> ComSegment:
    """A step that continues the COM's ``position`` (m) and ``velocity`` (m/s) at its start and
    ends with ``ξ(T) = divergent_end`` (m), by solving ``x(0)``, ``ẋ(0)``, ``ξ(T)`` for
    ``a_p``, ``a_n`` and the support point's shift ``δ`` (all linear; see the module)."""
    t1, t2 = _times(period, tau, ph_single)
    c0, sp, c1 = _vec(start), _vec(support), _vec(end)
    x0, v0, xi = _vec(position), _vec(velocity), _vec(divergent_end)
    # The conditions are affine in (a_p, a_n, δ): evaluate the basis at t = 0 and t = T.
    zero = np.zeros(2)

    def conditions(a_p: FloatArray, a_n: FloatArray, shift: FloatArray) -> FloatArray:
        seg = ComSegment(period, tau, t1, t2, c0, sp + shift, c1, a_p, a_n, shift)
        _, x, v, _ = seg.evaluate([0.0, period])
        return np.stack([x[0], v[0], x[1] + tau * v[1]])  # (3, 2)

    base = conditions(zero, zero, zero)
    ones = np.ones(2)
    cols = [
        conditions(ones, zero, zero) - base,
        conditions(zero, ones, zero) - base,
        conditions(zero, zero, ones) - base,
    ]
    target = np.stack([x0, v0, xi])
    a_p, a_n, shift = np.empty(2), np.empty(2), np.empty(2)
    for axis in range(2):
        A = np.stack([c[:, axis] for c in cols], axis=1)
        a_p[axis], a_n[axis], shift[axis] = np.linalg.solve(A, target[:, axis] - base[:, axis])
    return ComSegment(period, tau, t1, t2, c0, sp + shift, c1, a_p, a_n, shift)
