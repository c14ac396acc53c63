"""``kick-designer preview-gains``: print the ZMP preview controller's gains (paper eq. 12)."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING

from .common import fail

if TYPE_CHECKING:
    from ..preview.control import PreviewGains

NAME = "preview-gains"
HELP = (
    "print the ZMP preview controller's gains Gi, Gx, Gp (Kajita's preview control, the "
    "paper's eq. 12) for a control period, t_zmp and preview horizon"
)

G = 9.80665
"""Standard gravity (m/s²), for the COM height ``z_c = g·t_zmp²`` shown in the header."""

PER_LINE = 4


def add_arguments(p: argparse.ArgumentParser) -> None:
    from ..preview.control import MAX_HORIZON

    p.add_argument("--period", type=float, required=True, metavar="T", help="control period (s)")
    p.add_argument(
        "--t-zmp",
        type=float,
        required=True,
        metavar="S",
        help="t_zmp = sqrt(z_c / g) (s), z_c the COM height (the platform's [walk] t_zmp_s)",
    )
    p.add_argument(
        "--horizon",
        type=int,
        required=True,
        metavar="N",
        help=f"preview horizon (samples, 1..{MAX_HORIZON}; the paper's authors: 150 at 10 ms)",
    )
    p.add_argument("--qe", type=float, default=1.0, help="weight on the ZMP error (default 1)")
    p.add_argument("--qx", type=float, default=0.0, help="weight on each Δx term (default 0)")
    p.add_argument("--r", type=float, default=1e-6, help="weight on Δu (default 1e-6)")
    p.add_argument("--json", action="store_true", help="print JSON: Gi, Gx [3], Gp [N]")


def gains_text(gains: PreviewGains) -> str:
    """The gains in equation 12's form, every number at full (round-trip) precision."""
    p = gains.params
    lines = [
        "ZMP preview control gains (Kajita et al. 2003; the paper's eq. 12), per horizontal axis:",
        "  u(k) = -Gi * sum_{i<=k} e(i) - Gx . x(k) - sum_{j=1..N} Gp(j) * p_ref(k+j)",
        "  u: COM jerk (m/s^3); x(k) = (x m, dx/dt m/s, d2x/dt2 m/s^2); e = p - p_ref (m);",
        "  p = x - t_zmp^2 * d2x/dt2 (m); the cart-table model x(k+1) = A x(k) + B u(k) of eq. 10",
        f"period T = {p.period!r} s, t_zmp = {p.t_zmp!r} s (z_c = {G * p.t_zmp**2:.4f} m), "
        f"N = {p.horizon} ({p.horizon * p.period:g} s), Qe = {p.qe!r}, Qx = {p.qx!r}, R = {p.r!r}",
        f"Gi = {gains.Gi!r}",
        "Gx = [" + ", ".join(repr(float(v)) for v in gains.Gx) + "]",
        f"Gp(1..{p.horizon}) = [",
    ]
    gp = [repr(float(v)) for v in gains.Gp]
    for i in range(0, len(gp), PER_LINE):
        last = i + PER_LINE >= len(gp)
        lines.append("  " + ", ".join(gp[i : i + PER_LINE]) + ("" if last else ","))
    lines.append("]")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    from ..preview.control import PreviewError, preview_gains

    try:
        gains = preview_gains(
            args.period, args.t_zmp, args.horizon, qe=args.qe, qx=args.qx, r=args.r
        )
    except PreviewError as exc:
        return fail(NAME, f"--{exc.field.replace('_', '-')} {exc.value!r}: {exc.rule}")
    if args.json:
        print(json.dumps(gains.to_json(), indent=2))
    else:
        print(gains_text(gains), end="")
    return 0
