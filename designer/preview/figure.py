"""Figure 6 of the paper: the COM and ZMP across the switches walk → preview kick → walk.

:func:`hybrid_trace` runs the :class:`~designer.preview.hybrid.HybridController` (the
library alone: the planned COM is the controllers' own, as in the paper's figure) through walk
commands with a preview kick triggered at a time, and keeps, every control tick, the COM and ZMP
the active sub-controller plans and which one it is; :func:`figure6_png` draws x and y over
time with the switches marked. Times s from the first command, positions m in the walk's world
frame (the stance frame at the start).
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..cache import readonly
from ..frames import FloatArray, IntArray
from ..kick.io import Kick
from ..robot.platform import Robot
from .hybrid import HybridController

PLOT_DPI = 100
MODES = ("walk", "handing_over", "preview")


@dataclass(frozen=True)
class HybridTrace:
    """Per control tick: ``t`` (n,) s, ``com`` (n, 2) and ``zmp`` (n, 2) m (the active
    sub-controller's), ``mode`` (n,) index into :data:`MODES`; the kick's ``trigger_s``,
    ``switch_in_s`` (the walk hands over), ``strike_s`` (the kick foot at the ball, planned),
    ``switch_out_s`` (the walk takes over again); ``None`` when no kick was played."""

    t: FloatArray
    com: FloatArray
    zmp: FloatArray
    mode: IntArray
    trigger_s: float | None
    switch_in_s: float | None
    strike_s: float | None
    switch_out_s: float | None


def hybrid_trace(
    robot: Robot,
    commands: Sequence[tuple[float, float, float, float]],
    kick: Kick,
    trigger_s: float,
    settle_s: float = 1.0,
) -> HybridTrace:
    """Run the hybrid controller through ``commands`` ((vx m/s, vy m/s, vyaw rad/s, seconds),
    in order, as :func:`designer.sim.walk_run.simulate_walk` plays them), the preview ``kick``
    triggered at ``trigger_s``, and ``settle_s`` more after the last command (walking on)."""
    h = HybridController(robot)
    h.reset()
    ends = np.cumsum([c[3] for c in commands])
    n = math.ceil((float(ends[-1]) + settle_s) / h.dt - 1e-9)
    t, com, zmp, mode = np.zeros(n), np.zeros((n, 2)), np.zeros((n, 2)), np.zeros(n, dtype=int)
    current = -1
    pending = True
    for i in range(n):
        now = i * h.dt
        k = int(np.searchsorted(ends, now + 1e-9, side="right"))
        if k != current and k < len(commands):
            current = k
            c = commands[k]
            h.set_command(c[0], c[1], c[2])
            h.start()
        if pending and now >= trigger_s - 1e-9:
            h.preview_kick(kick)
            pending = False
        m = h.mode
        h.step()
        poses = h.last_poses
        assert poses is not None
        t[i], com[i], zmp[i], mode[i] = now, poses.com[0], poses.zmp[0], MODES.index(m)
    plan = h.plan
    offset = 0.0  # controller time = command time (both start at reset)
    return HybridTrace(
        t=readonly(t),
        com=readonly(com),
        zmp=readonly(zmp),
        mode=readonly(mode),
        trigger_s=None if plan is None else trigger_s,
        switch_in_s=None if plan is None else plan.start.time - offset,
        strike_s=None if plan is None else plan.strike_time - offset,
        switch_out_s=None if plan is None else plan.end_time - offset,
    )


def figure6_png(trace: HybridTrace, title: str = "") -> bytes:
    """Figure 6 as PNG bytes: COM (black line) and ZMP (red dashed) x and y over time, the
    preview sub-controller's span shaded, the trigger and the strike marked. Needs matplotlib
    (the ``plot`` extra); draws with the Agg canvas, never a window or pyplot's state."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(10, 6), dpi=PLOT_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 1, sharex=True)
    for ax, k, name in ((axes[0], 0, "x (forward)"), (axes[1], 1, "y (left)")):
        ax.plot(trace.t, trace.com[:, k], color="black", label="COM")
        ax.plot(trace.t, trace.zmp[:, k], color="red", linestyle="--", label="ZMP")
        if trace.switch_in_s is not None and trace.switch_out_s is not None:
            ax.axvspan(
                trace.switch_in_s, trace.switch_out_s, color="0.85", label="preview sub-controller"
            )
        if trace.trigger_s is not None:
            ax.axvline(trace.trigger_s, color="tab:blue", linewidth=0.8, label="kick trigger")
        if trace.strike_s is not None:
            ax.axvline(trace.strike_s, color="tab:green", linewidth=0.8, label="strike")
        ax.set_ylabel(f"{name}, m")
        ax.grid(alpha=0.3)
    axes[0].legend(loc="upper left", fontsize="small")
    axes[1].set_xlabel("time, s")
    axes[0].set_title(title or "COM and ZMP: walk → ZMP preview kick → walk (paper Fig. 6)")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
