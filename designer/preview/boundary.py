"""Equation 15: the preview controller's finite-horizon problem with boundary terms.

Handing the COM back to the analytic walk at the discrete time ``T_r`` needs the preview COM
to arrive there in the state the walk expects (equation 14). The paper adds boundary terms to
equation 11's performance index::

    J = Σ_{k=0}^{n−1} [Qe·e(k)² + Δx(k)ᵀ·Qx·Δx(k) + R·Δu(k)²]
        + Qt0·(x(T_r) − x_i(0))² + Qt1·(ẋ(T_r) − ẋ_i(0))² + Qt2·(ẍ(T_r) − ẍ_i(0))²

This is a finite-horizon LQ problem, solved here exactly by a backward Riccati recursion on the
state ``s(k) = (x(k), x(k−1), u(k−1))`` (7,) with the input ``Δu(k)``: the terms at ``T_r``
enter the recursion as an extra state weight at that stage (they need not be the last stage:
the reference goes on past ``T_r``, over the steps the walk will play, so that the COM near
the switch already follows the walk's ZMP, as the paper puts N copies of reactive steps into
its ZMP queue). With all ``Qt`` zero and a long horizon the solution is the preview
controller's (:func:`designer.preview.control.track`, to the truncation of its preview at N).

Units: the cart-table model of :mod:`designer.preview.control` (state m, m/s, m/s²; jerk m/s³; ZMP
m); weights ``Qt0`` 1/m², ``Qt1`` s²/m², ``Qt2`` s⁴/m², on the same scale as ``Qe`` (1/m²).
Arrays are per axis: (n, axes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..cache import readonly
from ..frames import FloatArray
from .control import (
    MAX_REFERENCE_SAMPLES,
    PreviewError,
    PreviewParams,
    PreviewRun,
    as_axes,
    cart_table,
)


@dataclass(frozen=True)
class BoundaryWeights:
    """Equation 15's weights on the COM's position (``q0``, 1/m²), velocity (``q1``, s²/m²)
    and acceleration (``q2``, s⁴/m²) error at the switch back to the analytic walk. The defaults
    meet the walk's state to well under 1 mm, 1 cm/s and 0.1 m/s² on darwin_op (tests)."""

    q0: float = 1e4
    q1: float = 1e2
    q2: float = 1.0

    def __post_init__(self) -> None:
        for name in ("q0", "q1", "q2"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and np.isfinite(v) and v >= 0):
                raise PreviewError(f"weights.{name}", v, "must be a finite number ≥ 0")


DEFAULT_WEIGHTS = BoundaryWeights()
"""The default boundary weights (q0 1e4, q1 1e2, q2 1)."""

NO_BOUNDARY = BoundaryWeights(0.0, 0.0, 0.0)
"""No boundary terms: equation 11 alone, over the finite horizon."""


def _checked_reference(reference: ArrayLike, switch: int) -> FloatArray:
    """``reference`` as (n, axes) ZMP samples (m), once it is finite with 2 ≤ n ≤
    ``MAX_REFERENCE_SAMPLES`` and ``switch`` a sample index in [1, n − 1]; else a
    :class:`PreviewError` naming the field."""
    ref = np.asarray(reference, dtype=float)
    if ref.ndim == 1:
        ref = ref[:, None]
    if ref.ndim != 2 or not 2 <= len(ref) <= MAX_REFERENCE_SAMPLES:
        raise PreviewError(
            "reference",
            f"shape {ref.shape}",
            f"must be (n,) or (n, axes) with 2 ≤ n ≤ {MAX_REFERENCE_SAMPLES}",
        )
    if not np.all(np.isfinite(ref)):
        raise PreviewError("reference", "non-finite values", "must be finite (m)")
    n = len(ref)
    if isinstance(switch, bool) or not isinstance(switch, int | np.integer):
        raise PreviewError("switch", switch, "must be a sample index")
    if not 0 < switch < n:
        raise PreviewError("switch", switch, f"must be in [1, {n - 1}] (the reference's samples)")
    return ref


def _roll_out(
    F: FloatArray, G: FloatArray, gains: FloatArray, feed: FloatArray, s: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """(states (n, 3, axes), jerks (n, axes)) of the augmented system ``s' = F s + G Δu`` from
    ``s`` (7, axes) under ``Δu = −gains[k]·s − feed[k]``."""
    n, m = feed.shape
    states = np.empty((n, 3, m))
    jerks = np.empty((n, m))
    for k in range(n):
        du = -(gains[k] @ s) - feed[k]
        states[k] = s[:3]
        jerks[k] = s[6] + du
        s = F @ s + np.outer(G, du)
    return states, jerks


def _augmented(
    A: FloatArray, B: FloatArray, C: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(F (7, 7), G (7,), c (7,)) of the cart-table model ``A, B, C`` augmented with the
    previous state and jerk, ``s = (x, x_prev, u_prev)``: ``s' = F s + G Δu``, ZMP ``c·s``."""
    F = np.zeros((7, 7))
    F[:3, :3] = A
    F[:3, 6] = B
    F[3:6, :3] = np.eye(3)
    F[6, 6] = 1.0
    G = np.concatenate([B, np.zeros(3), [1.0]])
    c = np.concatenate([C, np.zeros(4)])
    return F, G, c


def solve_boundary(
    params: PreviewParams,
    reference: ArrayLike,
    state: ArrayLike,
    switch: int,
    target: ArrayLike,
    weights: BoundaryWeights = DEFAULT_WEIGHTS,
    jerk: ArrayLike = 0.0,
) -> PreviewRun:
    """The COM minimising equation 15 over ``reference`` (n,) or (n, axes) ZMP samples (m) at
    ``params.period``, from ``state`` (3,) or (3, axes) (m, m/s, m/s²; the analytic walk's at
    the switch in, eq. 13) with ``jerk`` (m/s³) applied the period before, and the boundary
    terms pulling the state at sample ``switch`` (0 < switch < n) toward ``target`` (3,) or
    (3, axes) (eq. 14). ``params.horizon`` is not used (the whole reference is known); its
    weights ``qe``, ``qx``, ``r`` are. Returns the run over all n samples."""
    ref = _checked_reference(reference, switch)
    n, m = ref.shape
    x0 = as_axes(state, (3, m), "state")
    goal = as_axes(target, (3, m), "target")
    u0 = as_axes(jerk, (m,), "jerk")

    model = cart_table(params.period, params.t_zmp)
    A, B, C = model.A, model.B, model.C
    F, G, c = _augmented(A, B, C)
    D = np.hstack([np.eye(3), -np.eye(3), np.zeros((3, 1))])
    Q_error = params.qe * np.outer(c, c)
    Q_moves = params.qx * D.T @ D
    E = np.hstack([np.eye(3), np.zeros((3, 4))])
    W = np.diag([weights.q0, weights.q1, weights.q2])
    Q_switch = E.T @ W @ E
    l_switch = -E.T @ W @ goal  # (7, m)

    gains = np.empty((n, 7))
    feed = np.empty((n, m))
    P = np.zeros((7, 7))
    q = np.zeros((7, m))
    for k in range(n - 1, -1, -1):
        Q = Q_error + Q_moves
        lin = -params.qe * np.outer(c, ref[k])
        if k == switch:
            Q, lin = Q + Q_switch, lin + l_switch
        PG = P @ G
        H = params.r + G @ PG
        K = (PG @ F) / H  # (7,): Δu = −K·s − kff
        kff = (G @ q) / H  # (m,)
        gains[k], feed[k] = K, kff
        P = Q + F.T @ P @ F - np.outer(F.T @ PG, K)
        P = 0.5 * (P + P.T)
        q = lin + (F - np.outer(G, K)).T @ q

    s = np.zeros((7, m))
    s[:3] = x0
    s[3:6] = np.linalg.solve(A, x0 - np.outer(B, u0))
    s[6] = u0
    states, jerks = _roll_out(F, G, gains, feed, s)
    if not np.all(np.isfinite(states)):
        raise PreviewError("weights", weights, "the boundary problem is ill-conditioned")
    zmp = np.einsum("i,kim->km", C, states)
    return PreviewRun(readonly(states), readonly(zmp), readonly(ref.copy()), readonly(jerks))
