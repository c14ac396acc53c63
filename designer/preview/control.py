"""Kajita's ZMP preview controller (paper section V.B, equations 7–12), per horizontal axis.

The cart-table (LIPM) model of **equation 7**, ``ẍ = (x − p)/t_ZMP²`` with ``t_ZMP = √(z_c/g)``
(s; ``z_c`` the COM height), is made strictly proper by taking the COM's jerk as the input
(**equations 8–9**): state ``x = (x, ẋ, ẍ)`` (m, m/s, m/s²), input ``u = d³x/dt³`` (m/s³), output
the ZMP ``p = C·x`` (m). Held constant over each control period ``T`` (s) the jerk gives the
exact discrete model of **equation 10**::

    x(k+1) = A·x(k) + B·u(k),   p(k) = C·x(k)
    A = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],   B = (T³/6, T²/2, T),   C = (1, 0, −t_ZMP²)

The controller minimises **equation 11**, ``J = Σ Qe·e(i)² + Δx(i)ᵀ·Qx·Δx(i) + R·Δu(i)²`` with
the ZMP error ``e = p − p_ref`` (m), increments ``Δx(i) = x(i) − x(i−1)``, ``Δu(i) = u(i) −
u(i−1)`` and the reference previewed ``N`` periods ahead. Following Katayama et al. (1985) and
Kajita et al. (2003) this is an LQ problem on the augmented state ``X = (e, Δx)`` (4,)::

    X(k+1) = Ã·X(k) + B̃·Δu(k) − Ĩ·Δp_ref(k+1)
    Ã = [[1, C·A], [0, A]],   B̃ = (C·B, B),   Ĩ = (1, 0, 0, 0),   Q̃ = diag(Qe, Qx)

with ``P`` the stabilising solution of its discrete algebraic Riccati equation (scipy's
``solve_discrete_are``) and ``S = R + B̃ᵀ·P·B̃``, the gains of **equation 12**,
``u(k) = −Gi·Σ_{i≤k} e(i) − Gx·x(k) − Σ_{j=1..N} Gp(j)·p_ref(k+j)``, are::

    [Gi, Gx] = S⁻¹·B̃ᵀ·P·Ã                       (Gi: 1/s³,  Gx: 1/s³, 1/s², 1/s)
    Gp(1) = −Gi,   Gp(j) = S⁻¹·B̃ᵀ·X(j−1),   X(1) = −Ãcᵀ·P·Ĩ,   X(j) = Ãcᵀ·X(j−1)
    Ãc = Ã − B̃·S⁻¹·B̃ᵀ·P·Ã                        (Gp: 1/s³ per m of reference)

The gains depend on ``(T, t_ZMP, N, Qe, Qx, R)`` only: :func:`preview_gains` computes them once
per key and caches them (read-only arrays). :func:`track` runs the controller over a sampled
reference, in the incremental form of equation 12 so that it may start from any COM state (the
analytic walk's, equation 13).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike

from ..cache import readonly
from ..errors import OptionError
from ..frames import FloatArray

MAX_HORIZON = 5000
"""Largest preview horizon N (samples) :func:`preview_gains` computes (50 s at 10 ms)."""

PERIOD_RANGE_S = (1e-4, 0.1)
"""Control periods T (s) accepted: 0.1 ms to 100 ms."""

T_ZMP_RANGE_S = (0.01, 1.0)
"""t_ZMP = √(z_c/g) (s) accepted: COM heights of 1 mm to 9.8 m."""

MAX_REFERENCE_SAMPLES = 100_000
"""Reference samples :func:`track` follows in one call (1,000 s at 10 ms)."""


class PreviewError(OptionError, ValueError):
    """A preview-control parameter outside its rule; ``field`` names it (``period``, ``t_zmp``,
    ``horizon``, ``qe``, ``qx``, ``r``, ``reference``, ...), the message gives value and rule."""

    def __init__(self, field: str, value: object, rule: str) -> None:
        self.value = value
        self.rule = rule
        super().__init__(field, f"{field} {value!r}: {rule}")


def _finite(field: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise PreviewError(field, value, "must be a number") from None
    if not math.isfinite(v):
        raise PreviewError(field, value, "must be finite")
    return v


@dataclass(frozen=True)
class PreviewParams:
    """The key of a gain set: control ``period`` T (s), ``t_zmp`` = √(z_c/g) (s), ``horizon`` N
    (samples previewed), weights ``qe`` (on the ZMP error, 1/m²), ``qx`` (on each component of
    Δx, the same for all three) and ``r`` (on Δu). Checked on construction."""

    period: float
    t_zmp: float
    horizon: int
    qe: float = 1.0
    qx: float = 0.0
    r: float = 1e-6

    def __post_init__(self) -> None:
        period = _finite("period", self.period)
        lo, hi = PERIOD_RANGE_S
        if not lo <= period <= hi:
            raise PreviewError("period", self.period, f"must be in [{lo:g}, {hi:g}] s")
        t_zmp = _finite("t_zmp", self.t_zmp)
        lo, hi = T_ZMP_RANGE_S
        if not lo <= t_zmp <= hi:
            raise PreviewError("t_zmp", self.t_zmp, f"must be in [{lo:g}, {hi:g}] s")
        if isinstance(self.horizon, bool) or not isinstance(self.horizon, int | np.integer):
            raise PreviewError("horizon", self.horizon, "must be a whole number of samples")
        if not 1 <= self.horizon <= MAX_HORIZON:
            raise PreviewError("horizon", self.horizon, f"must be in [1, {MAX_HORIZON}] samples")
        if not _finite("qe", self.qe) > 0:
            raise PreviewError("qe", self.qe, "must be > 0")
        if not _finite("qx", self.qx) >= 0:
            raise PreviewError("qx", self.qx, "must be ≥ 0")
        if not _finite("r", self.r) > 0:
            raise PreviewError("r", self.r, "must be > 0")
        for name in ("period", "t_zmp", "qe", "qx", "r"):
            object.__setattr__(self, name, float(getattr(self, name)))
        object.__setattr__(self, "horizon", int(self.horizon))


@dataclass(frozen=True)
class CartTable:
    """The discrete cart-table model of equation 10 at period ``period`` (s): ``A`` (3, 3),
    ``B`` (3,), ``C`` (3,), read-only; state (m, m/s, m/s²), input jerk (m/s³), output ZMP (m)."""

    period: float
    t_zmp: float
    A: FloatArray
    B: FloatArray
    C: FloatArray

    def step(self, x: FloatArray, u: ArrayLike) -> FloatArray:
        """``A·x + B·u`` for states ``x`` (3,) or (3, m) and jerks ``u`` (scalar or (m,))."""
        return np.asarray(self.A @ x + np.multiply.outer(self.B, u))


def cart_table(period: float, t_zmp: float) -> CartTable:
    """Equation 10's A, B, C for control period ``period`` (s) and ``t_zmp`` (s)."""
    T = float(period)
    A = np.array([[1.0, T, T * T / 2], [0.0, 1.0, T], [0.0, 0.0, 1.0]])
    B = np.array([T**3 / 6, T * T / 2, T])
    C = np.array([1.0, 0.0, -(float(t_zmp) ** 2)])
    return CartTable(T, float(t_zmp), readonly(A), readonly(B), readonly(C))


@dataclass(frozen=True)
class PreviewGains:
    """Equation 12's gains: ``Gi`` (1/s³) on the summed ZMP error (m), ``Gx`` (3,) (1/s³, 1/s²,
    1/s) on the state (m, m/s, m/s²), ``Gp`` (N,) (1/s³) on the references ``p_ref(k+1..k+N)``
    (m); ``u = −Gi·Σe − Gx·x − Σ Gp(j)·p_ref(k+j)`` is the jerk (m/s³). Arrays read-only;
    ``params`` the key they were computed for."""

    Gi: float
    Gx: FloatArray
    Gp: FloatArray
    params: PreviewParams

    @property
    def model(self) -> CartTable:
        """The cart-table model the gains are for."""
        return cart_table(self.params.period, self.params.t_zmp)

    def to_json(self) -> dict[str, object]:
        """``Gi``, ``Gx`` [3], ``Gp`` [N] and the parameters, as plain numbers."""
        p = self.params
        return {
            "period_s": p.period,
            "t_zmp_s": p.t_zmp,
            "horizon": p.horizon,
            "qe": p.qe,
            "qx": p.qx,
            "r": p.r,
            "Gi": self.Gi,
            "Gx": self.Gx.tolist(),
            "Gp": self.Gp.tolist(),
        }


def augmented_system(
    model: CartTable,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Katayama's augmented system on ``(e, Δx)``: ``Ã`` (4, 4), ``B̃`` (4, 1), ``Ĩ`` (4, 1)."""
    A, B, C = model.A, model.B[:, None], model.C[None, :]
    At = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
    Bt = np.vstack([C @ B, B])
    It = np.array([[1.0], [0.0], [0.0], [0.0]])
    return At, Bt, It


@lru_cache(maxsize=64)
def _gains(params: PreviewParams) -> PreviewGains:
    model = cart_table(params.period, params.t_zmp)
    At, Bt, It = augmented_system(model)
    Q = np.diag([params.qe, params.qx, params.qx, params.qx])
    R = np.array([[params.r]])
    try:
        P = scipy.linalg.solve_discrete_are(At, Bt, Q, R)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise PreviewError(
            "r", params.r, f"the Riccati equation has no stabilising solution here ({exc})"
        ) from None
    S = R + Bt.T @ P @ Bt
    K = np.linalg.solve(S, Bt.T @ P @ At)  # (1, 4): [Gi, Gx]
    Ac = At - Bt @ K
    Gp = np.empty(params.horizon)
    Gp[0] = -K[0, 0]
    X = -Ac.T @ P @ It
    row = np.linalg.solve(S, Bt.T)  # (1, 4)
    for j in range(1, params.horizon):
        Gp[j] = (row @ X)[0, 0]
        X = Ac.T @ X
    if not (np.all(np.isfinite(K)) and np.all(np.isfinite(Gp))):
        raise PreviewError("r", params.r, "the gains are not finite for these parameters")
    return PreviewGains(float(K[0, 0]), readonly(K[0, 1:].copy()), readonly(Gp), params)


def preview_gains(
    period: float,
    t_zmp: float,
    horizon: int,
    *,
    qe: float = 1.0,
    qx: float = 0.0,
    r: float = 1e-6,
) -> PreviewGains:
    """Equation 12's gains for control ``period`` T (s), ``t_zmp`` (s), preview ``horizon`` N
    (samples) and the weights of equation 11; cached per parameter set. Raises
    :class:`PreviewError` naming the parameter out of its rule."""
    return _gains(PreviewParams(period, t_zmp, horizon, qe, qx, r))


@dataclass(frozen=True)
class PreviewRun:
    """The controller's run over ``n`` samples of a reference: ``state`` (n, 3, m) the COM
    (m, m/s, m/s²) at each tick, ``zmp`` (n, m) its ZMP ``C·x`` (m), ``reference`` (n, m) (m),
    ``jerk`` (n, m) the input applied over each period (m/s³); ``m`` axes. Read-only."""

    state: FloatArray
    zmp: FloatArray
    reference: FloatArray
    jerk: FloatArray

    @property
    def error(self) -> FloatArray:
        """ZMP error ``p − p_ref`` (n, m), m."""
        return np.asarray(self.zmp - self.reference)


def as_axes(value: ArrayLike, shape: tuple[int, ...], field: str) -> FloatArray:
    """``value`` as a finite float array of ``shape`` (its last axis the axes); one value per
    row (``value.ndim == len(shape) − 1``) serves every axis. :class:`PreviewError` if not."""
    a = np.asarray(value, dtype=float)
    if a.ndim == len(shape) - 1:
        a = a[..., None]
    try:
        out = np.array(np.broadcast_to(a, shape))
    except ValueError:
        raise PreviewError(field, f"shape {a.shape}", f"must broadcast to {shape}") from None
    if not np.all(np.isfinite(out)):
        raise PreviewError(field, "non-finite values", "must be finite")
    return out


def _reference(reference: ArrayLike) -> FloatArray:
    ref = np.asarray(reference, dtype=float)
    if ref.ndim == 1:
        ref = ref[:, None]
    if ref.ndim != 2 or len(ref) == 0:
        raise PreviewError(
            "reference", f"shape {ref.shape}", "must be (n,) or (n, axes) with n ≥ 1"
        )
    if len(ref) > MAX_REFERENCE_SAMPLES:
        raise PreviewError(
            "reference", f"{len(ref)} samples", f"must be at most {MAX_REFERENCE_SAMPLES}"
        )
    if not np.all(np.isfinite(ref)):
        raise PreviewError("reference", "non-finite values", "must be finite (m)")
    return ref


def track(
    gains: PreviewGains,
    reference: ArrayLike,
    state: ArrayLike | None = None,
    jerk: ArrayLike | None = None,
) -> PreviewRun:
    """Run equation 12 over ``reference`` (n,) or (n, axes) ZMP samples (m) at the gains'
    period, from COM ``state`` (3,) or (3, axes) (default: at rest over ``reference[0]``) and
    the jerk ``jerk`` (axes,) m/s³ applied just before (default 0). The reference beyond its
    end is held at its last value (as hrpsys-base pads it).

    Incremental form: ``Δu(k) = −Gi·e(k) − Gx·Δx(k) − Σ Gp(j)·Δp_ref(k+j)``, accumulated from
    the given state as if the robot had held its jerk for the period before, with the
    previewed window one period before the start ``reference[0..N−1]``: equation 12 with its
    ``Σe`` started where the jerk is continuous (``u(−1) = jerk``), not from zero. The two
    start-ups differ for about a second (a few t_ZMP), then the runs agree (to 1e-8 m).
    """
    ref = _reference(reference)
    n, m = ref.shape
    model = gains.model
    N = gains.params.horizon
    if state is None:
        x = np.zeros((3, m))
        x[0] = ref[0]
    else:
        x = as_axes(state, (3, m), "state")
    u = np.zeros(m) if jerk is None else as_axes(jerk, (m,), "jerk")
    x_prev = np.linalg.solve(model.A, x - np.multiply.outer(model.B, u))
    padded = np.concatenate([ref[:1], ref, np.repeat(ref[-1:], N, axis=0)])  # index k+1 = ref k
    window = np.lib.stride_tricks.sliding_window_view(padded, N, axis=0)  # (len, m, N)
    states = np.empty((n, 3, m))
    jerks = np.empty((n, m))
    for k in range(n):
        e = model.C @ x - ref[k]
        dref = window[k + 2] - window[k + 1]  # p_ref(k+j) − p_ref(k−1+j), j = 1..N
        u = u - gains.Gi * e - gains.Gx @ (x - x_prev) - dref @ gains.Gp
        states[k], jerks[k] = x, u
        x_prev, x = x, model.step(x, u)
    zmp = np.einsum("i,kim->km", model.C, states)
    return PreviewRun(readonly(states), readonly(zmp), readonly(ref.copy()), readonly(jerks))
