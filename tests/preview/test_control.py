"""Kajita's ZMP preview controller (paper eqs. 7–12): gains, tracking, the preview-gains CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from designer.cli import main
from designer.errors import KickDesignerError
from designer.preview.control import (
    MAX_HORIZON,
    PreviewError,
    augmented_system,
    cart_table,
    preview_gains,
    track,
)

# the paper's authors: 10 ms period, 1.5 s preview, R = 1e-6; darwin_op's t_zmp
T, TZMP, N = 0.01, 0.165, 150


def _riccati_iteration(T: float, tz: float, qe: float, qx: float, r: float) -> np.ndarray:
    """P of the augmented system by iterating the Riccati difference equation from 0 (plain
    numpy, its own matrices), until it stops changing."""
    A = np.array([[1, T, T * T / 2], [0, 1, T], [0, 0, 1]])
    B = np.array([[T**3 / 6], [T * T / 2], [T]])
    C = np.array([[1.0, 0.0, -tz * tz]])
    At = np.zeros((4, 4))
    At[0, 0] = 1.0
    At[0, 1:] = (C @ A)[0]
    At[1:, 1:] = A
    Bt = np.vstack([C @ B, B])
    Q = np.diag([qe, qx, qx, qx])
    P = np.zeros((4, 4))
    for _ in range(200_000):
        S = r + (Bt.T @ P @ Bt)[0, 0]
        Pn = Q + At.T @ P @ At - (At.T @ P @ Bt) @ (Bt.T @ P @ At) / S
        if np.max(np.abs(Pn - P)) <= 1e-14 * np.max(np.abs(Pn)):
            return Pn
        P = Pn
    raise AssertionError("Riccati iteration did not converge")


def _independent_gains(
    T: float, tz: float, n: int, qe: float = 1.0, qx: float = 0.0, r: float = 1e-6
) -> tuple[float, np.ndarray, np.ndarray]:
    """Gi, Gx, Gp from the iterated P and Katayama's closed form for the preview gains."""
    P = _riccati_iteration(T, tz, qe, qx, r)
    A = np.array([[1, T, T * T / 2], [0, 1, T], [0, 0, 1]])
    B = np.array([[T**3 / 6], [T * T / 2], [T]])
    C = np.array([[1.0, 0.0, -tz * tz]])
    At = np.block([[np.ones((1, 1)), C @ A], [np.zeros((3, 1)), A]])
    Bt = np.vstack([C @ B, B])
    It = np.array([[1.0], [0], [0], [0]])
    S = r + (Bt.T @ P @ Bt)[0, 0]
    Gi = (Bt.T @ P @ It)[0, 0] / S
    Gx = (Bt.T @ P @ At[:, 1:])[0] / S
    Ac = At - Bt @ (Bt.T @ P @ At) / S
    Gp = np.empty(n)
    Gp[0] = -Gi
    for j in range(2, n + 1):
        # Gp(j) = −S⁻¹·B̃ᵀ·(Ãcᵀ)^{j−1}·P·Ĩ
        Gp[j - 1] = -(Bt.T @ np.linalg.matrix_power(Ac.T, j - 1) @ P @ It)[0, 0] / S
    return Gi, Gx, Gp


@pytest.mark.parametrize(
    ("T", "tz", "n", "qe", "qx", "r"),
    [
        (0.01, 0.165, 150, 1.0, 0.0, 1e-6),  # the authors, darwin_op
        (0.005, 0.288, 320, 1.0, 0.0, 1e-6),  # Kajita's 5 ms, 1.6 s (z_c 0.814 m)
        (0.01, 0.2, 100, 1.0, 1e-3, 1e-5),  # a weight on Δx
    ],
)
def test_gains_match_an_independent_computation(T, tz, n, qe, qx, r):
    gains = preview_gains(T, tz, n, qe=qe, qx=qx, r=r)
    Gi, Gx, Gp = _independent_gains(T, tz, n, qe, qx, r)
    assert gains.Gi == pytest.approx(Gi, rel=1e-6)
    np.testing.assert_allclose(gains.Gx, Gx, rtol=1e-6)
    assert gains.Gp.shape == (n,)
    np.testing.assert_allclose(gains.Gp, Gp, rtol=1e-6, atol=1e-6 * np.max(np.abs(Gp)))
    # standing still at a ZMP needs no jerk: Gx[0] + ΣGp → 0 as N grows (here within 1 %)
    assert abs(gains.Gx[0] + gains.Gp.sum()) < 1e-2 * gains.Gx[0]


def test_gains_are_cached_and_read_only():
    a = preview_gains(T, TZMP, N)
    assert preview_gains(T, TZMP, N) is a
    assert preview_gains(T, TZMP, N, r=1e-5) is not a
    for arr in (a.Gx, a.Gp, a.model.A, a.model.B, a.model.C):
        with pytest.raises(ValueError):
            arr[0] = 1.0
    with pytest.raises(AttributeError):
        a.Gi = 0.0  # type: ignore[misc]


def test_cart_table_is_the_exact_discretisation():
    """Constant jerk over a period: x(T) from the Taylor series is exact (eq. 10)."""
    model = cart_table(T, TZMP)
    x0, u = np.array([0.01, 0.2, -0.5]), 3.0
    x1 = model.step(x0, u)
    exact = [
        x0[0] + x0[1] * T + x0[2] * T**2 / 2 + u * T**3 / 6,
        x0[1] + x0[2] * T + u * T**2 / 2,
        x0[2] + u * T,
    ]
    np.testing.assert_allclose(x1, exact, rtol=1e-14)
    assert model.C @ x0 == pytest.approx(x0[0] - TZMP**2 * x0[2])
    At, Bt, It = augmented_system(model)
    assert At.shape == (4, 4) and Bt.shape == (4, 1) and It[0, 0] == 1.0


def _step_reference(duration: float = 8.0) -> tuple[np.ndarray, np.ndarray]:
    """0 for 1 s, then ±5 cm, each held 1 s."""
    t = np.arange(round(duration / T)) * T
    ref = np.where((np.floor(t + 1e-9) % 2) == 0, 0.05, -0.05)
    ref[t < 1.0 - 1e-9] = 0.0
    return t, ref


def test_tracks_a_step_reference_within_a_tenth_of_a_millimetre():
    """Once settled (0.2 s after each jump, up to 0.2 s before the next) the ZMP follows a
    ±5 cm square reference to 0.1 mm (it reaches 0.034 mm; an independent implementation
    reaches 0.03 mm)."""
    t, ref = _step_reference()
    run = track(preview_gains(T, TZMP, N), ref)
    phase = np.round(t % 1.0, 6)
    settled = (t >= 1.0) & (phase >= 0.2) & (phase <= 0.8)
    err = np.abs(run.error[settled, 0])
    assert err.max() < 1e-4
    # the controller works: right after each jump the error is still large, and without the
    # preview (N = 1) it never settles this well
    assert np.abs(run.error[t >= 1.0, 0]).max() > 0.01
    short = track(preview_gains(T, TZMP, 1), ref)
    assert np.abs(short.error[settled, 0]).max() > 1e-3
    # equation 12 verbatim (position form, Σe from zero) gives the same run once the two
    # start-ups (Σe from zero here, jerk continuity in track) have died out
    g = preview_gains(T, TZMP, N)
    model = g.model
    x, s = np.zeros(3), 0.0
    padded = np.concatenate([ref, np.full(N, ref[-1])])
    zmp = []
    for k in range(len(ref)):
        p = model.C @ x
        s += p - ref[k]
        u = -g.Gi * s - g.Gx @ x - g.Gp @ padded[k + 1 : k + 1 + N]
        zmp.append(p)
        x = model.step(x, u)
    np.testing.assert_allclose(run.zmp[t >= 2.0, 0], np.array(zmp)[t >= 2.0], atol=1e-8)
    assert np.abs(run.zmp[:, 0] - zmp).max() > 1e-5  # (they do start differently)


def test_track_starts_from_a_moving_state_and_keeps_it():
    """From any state (the analytic walk's, eq. 13) the first tick is that state, and two axes
    run independently."""
    _, ref = _step_reference(3.0)
    g = preview_gains(T, TZMP, N)
    state = np.array([[0.0, 0.01], [0.2, -0.1], [0.0, 0.3]])
    both = track(g, np.stack([ref, -ref], axis=1), state, jerk=[0.0, 1.0])
    np.testing.assert_allclose(both.state[0], state)
    y = track(g, -ref, state[:, 1], jerk=1.0)
    np.testing.assert_allclose(both.state[:, :, 1], y.state[:, :, 0], atol=1e-12)
    assert np.abs(both.error[-50:]).max() < 1e-4


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"period": 0.0}, "period"),
        ({"period": float("nan")}, "period"),
        ({"t_zmp": -0.1}, "t_zmp"),
        ({"horizon": 0}, "horizon"),
        ({"horizon": MAX_HORIZON + 1}, "horizon"),
        ({"horizon": 1.5}, "horizon"),
        ({"qe": 0.0}, "qe"),
        ({"qx": -1.0}, "qx"),
        ({"r": 0.0}, "r"),
        ({"r": float("inf")}, "r"),
    ],
)
def test_bad_parameters_name_field_value_and_rule(kwargs, field):
    args = {"period": T, "t_zmp": TZMP, "horizon": N, **kwargs}
    with pytest.raises(PreviewError) as info:
        preview_gains(args.pop("period"), args.pop("t_zmp"), args.pop("horizon"), **args)
    err = info.value
    assert isinstance(err, KickDesignerError)
    assert err.field == field
    assert err.message.startswith(f"{field} ")
    assert "must" in err.message


def test_bad_reference_is_refused():
    g = preview_gains(T, TZMP, N)
    for bad in ([], [[[0.0]]], [0.0, float("nan")]):
        with pytest.raises(PreviewError, match="reference"):
            track(g, bad)


def test_cli_prints_the_gains_in_equation_12s_form(capsys):
    assert main(["preview-gains", "--period", "0.01", "--t-zmp", "0.165", "--horizon", "150"]) == 0
    out = capsys.readouterr().out
    g = preview_gains(T, TZMP, N)
    assert "u(k) = -Gi * sum_{i<=k} e(i) - Gx . x(k) - sum_{j=1..N} Gp(j) * p_ref(k+j)" in out
    assert f"Gi = {g.Gi!r}" in out
    assert "Gx = [" + ", ".join(repr(float(v)) for v in g.Gx) + "]" in out
    body = out.split("Gp(1..150) = [", 1)[1].rsplit("]", 1)[0]
    printed = [float(v) for v in body.replace("\n", " ").split(",")]
    np.testing.assert_array_equal(printed, g.Gp)  # round-trip precision


def test_cli_json(capsys):
    argv = ["preview-gains", "--period", "0.005", "--t-zmp", "0.2", "--horizon", "320"]
    assert main([*argv, "--qe", "2", "--qx", "0.001", "--r", "1e-5", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    g = preview_gains(0.005, 0.2, 320, qe=2.0, qx=1e-3, r=1e-5)
    assert doc["Gi"] == g.Gi
    assert doc["Gx"] == g.Gx.tolist() and len(doc["Gx"]) == 3
    assert doc["Gp"] == g.Gp.tolist() and len(doc["Gp"]) == 320
    assert (doc["period_s"], doc["t_zmp_s"], doc["horizon"]) == (0.005, 0.2, 320)
    assert (doc["qe"], doc["qx"], doc["r"]) == (2.0, 1e-3, 1e-5)


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--horizon", "0"], "--horizon 0: must be in [1, 5000] samples"),
        (["--horizon", "100000"], "--horizon 100000: must be in [1, 5000] samples"),
        (["--horizon", "150", "--r", "-1"], "--r -1.0: must be > 0"),
        (["--horizon", "150", "--qe", "nan"], "--qe nan: must be finite"),
        (["--horizon", "150", "--t-zmp", "0"], "--t-zmp 0.0: must be in [0.01, 1] s"),
        (["--horizon", "1.5"], "argument --horizon: invalid int value: '1.5'"),
        (["--horizon", "150", "--horizn", "3"], "did you mean --horizon?"),
    ],
)
def test_cli_bad_option_exits_2_with_a_message(capsys, extra, message):
    argv = ["preview-gains", "--period", "0.01", "--t-zmp", "0.165", *extra]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = int(exc.code or 0)
    assert code == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


def test_bench_has_its_preview_rows():
    """``kick-designer bench`` reports the gain computation for N = 150 and the eq. 15 solve
    (figures only: no timing is asserted)."""
    from designer.robot.platform import load_robot
    from designer.tools.bench import bench_preview

    figures = bench_preview(load_robot("darwin_op"))
    assert set(figures) == {
        "preview_gains_ms_n150",
        "preview_boundary_solve_ms",
        "preview_boundary_samples",
    }
    assert figures["preview_boundary_samples"] == 235.0
    assert all(v > 0 for v in figures.values())


def test_track_takes_one_state_for_both_axes_and_refuses_a_bad_one():
    g = preview_gains(T, TZMP, N)
    ref = np.zeros((20, 2))
    run = track(g, ref, [0.01, 0.0, 0.0])
    np.testing.assert_allclose(run.state[0], np.array([[0.01, 0.01], [0.0, 0.0], [0.0, 0.0]]))
    with pytest.raises(PreviewError, match="state"):
        track(g, ref, [0.0, 1.0])
    with pytest.raises(PreviewError, match="jerk"):
        track(g, ref, jerk=[np.nan, 0.0])
