"""Where a kick's edges are: distance and falls over a grid of ball placements and of pushes.

Two grids, each run with the stabiliser on and off (designer/sim/README.md, "Robustness"):

- **placements**: the ball's depth (along the strike axis, from touching the kick foot's striking
  edge) × side (across it, + to the strike axis' left), default depth −1…+4 cm in 1 cm steps ×
  side −2…+2 cm (6 × 5). A negative depth would put the ball into the foot: the ball is placed
  touching it (``placed_depth_m`` says so), as a robot that walks too close nudges the ball;
- **pushes**: a sideways push on the torso of 3, 4 and 5 × the trial push
  (:func:`designer.sim.perturb.platform_push_impulse`) in ``PUSH_DURATION_S``, to the left and
  to the right, starting at 8 times spread evenly over the single-support window (the push ends
  inside it).

Every cell is one run of the nominal robot, or with ``seed`` given, of the robot of trial 0 of
that seed (its masses, friction, gains, gyro bias and noise and sensor latency) with the grid's
ball and push instead of the trial's: the same robot in every cell, deterministic for a seed.
The cells run on a :class:`designer.sim.pool.Executor` (the shared pool or Ray), bounded by
:data:`designer.limits.MAX_ROBUSTNESS_SIM_SECONDS`.
"""

from __future__ import annotations

import dataclasses
import io
import math
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..cache import readonly
from ..frames import FloatArray
from ..kick.io import Kick, dump_kick
from ..limits import MAX_ROBUSTNESS_SIM_SECONDS, check_simulation
from ..motion.strike import strike_axis
from ..robot.platform import Robot, load_robot
from . import pool
from .perturb import PUSH_DURATION_S, Push, lateral_push
from .push_grid import PUSH_SCALES, PUSH_TIMES, push_times
from .run import SimOptions, simulate
from .trials import cached_plan, trial_perturbation

DEPTHS_M = (-0.01, 0.0, 0.01, 0.02, 0.03, 0.04)
SIDES_M = (-0.02, -0.01, 0.0, 0.01, 0.02)
DIRECTIONS = (1.0, -1.0)  # push to the robot's left (+y), then to its right
STABILIZER = (True, False)


@dataclass(frozen=True)
class Grid:
    """The grid's axes: ball depths and sides (m), push scales (× the trial push) and the
    number of push times over the single-support window."""

    depths_m: tuple[float, ...] = DEPTHS_M
    sides_m: tuple[float, ...] = SIDES_M
    push_scales: tuple[float, ...] = PUSH_SCALES
    push_times: int = PUSH_TIMES

    @classmethod
    def even(cls, depths: int, sides: int, times: int) -> Grid:
        """``depths`` depths spread evenly over −1…+4 cm, ``sides`` sides over ±2 cm (one: 0),
        ``times`` push times."""

        def spread(lo: float, hi: float, n: int) -> tuple[float, ...]:
            if n == 1:
                return (0.0,)
            return tuple(round(float(v), 6) for v in np.linspace(lo, hi, n))

        return cls(spread(-0.01, 0.04, depths), spread(-0.02, 0.02, sides), PUSH_SCALES, times)

    @property
    def runs(self) -> int:
        """Simulations in the grid (both stabiliser settings)."""
        placements = len(self.depths_m) * len(self.sides_m)
        pushes = len(DIRECTIONS) * len(self.push_scales) * self.push_times
        return len(STABILIZER) * (placements + pushes)


@dataclass(frozen=True)
class Case:
    """One cell of the grid (picklable): the ball offset (dx, dy; m, world frame), a push or
    none, the stabiliser on or off, and the seed whose trial 0 gives the robot (None: nominal)."""

    kick_json: str
    robot_id: str
    robots_dir: str
    offset: tuple[float, float]
    push: Push | None
    stabilize: bool
    seed: int | None


def run_case(case: Case) -> tuple[float, bool]:
    """(distance m, fell) of one cell, in whichever process."""
    robot = load_robot(case.robot_id, case.robots_dir)
    plan = cached_plan(robot, case.kick_json)
    pert = None
    if case.seed is not None:
        drawn = trial_perturbation(robot, plan, case.seed, 0)
        pert = dataclasses.replace(drawn, ball_offset_m=(0.0, 0.0), ball_bearing_deg=0.0, push=None)
    options = SimOptions(
        ball_offset=case.offset, stabilize=case.stabilize, perturbation=pert, push=case.push
    )
    result = simulate(plan.kick, robot, options, plan=plan).result
    return result.distance_m, result.fell


@dataclass(frozen=True)
class Robustness:
    """The grids' figures (read-only arrays). Index 0 of the first axis: stabiliser on, 1: off.

    ``placement_distance_m``/``placement_fell`` (2, depths, sides); ``push_distance_m``/
    ``push_fell`` (2, directions (left, right), scales, times); ``placed_depth_m`` the depth
    each row's ball really had (negative depths placed touching the foot); ``push_times_s``
    the push start times (s after the kick command) and ``push_force_n`` the force of each
    scale (N, for ``PUSH_DURATION_S``)."""

    kick: str
    robot: str
    seed: int | None
    grid: Grid
    placed_depth_m: tuple[float, ...]
    push_times_s: tuple[float, ...]
    push_force_n: tuple[float, ...]
    placement_distance_m: FloatArray
    placement_fell: np.ndarray
    push_distance_m: FloatArray
    push_fell: np.ndarray

    def summary(self) -> dict[str, Any]:
        """Counts: falls per grid and stabiliser setting, and the push cells where the
        stabilised robot falls but the unstabilised one stands."""
        on, off = 0, 1
        pf = self.push_fell
        return {
            "placement_falls": {
                "on": int(self.placement_fell[on].sum()),
                "off": int(self.placement_fell[off].sum()),
            },
            "placement_cells": int(self.placement_fell[on].size),
            "push_falls": {"on": int(pf[on].sum()), "off": int(pf[off].sum())},
            "push_cells": int(pf[on].size),
            "push_falls_only_stabilised": int((pf[on] & ~pf[off]).sum()),
            "nominal_distance_m": self._nominal(),
        }

    def _nominal(self) -> dict[str, float] | None:
        g = self.grid
        if 0.0 not in g.depths_m or 0.0 not in g.sides_m:
            return None
        i, j = g.depths_m.index(0.0), g.sides_m.index(0.0)
        d = self.placement_distance_m
        return {"on": round(float(d[0, i, j]), 4), "off": round(float(d[1, i, j]), 4)}

    def to_json(self) -> dict[str, Any]:
        def r(a: FloatArray) -> Any:
            return np.round(a, 4).tolist()

        return {
            "kick": self.kick,
            "robot": self.robot,
            "seed": self.seed,
            "stabilizer": ["on", "off"],
            "placements": {
                "depth_m": list(self.grid.depths_m),
                "placed_depth_m": list(self.placed_depth_m),
                "side_m": list(self.grid.sides_m),
                "distance_m": r(self.placement_distance_m),
                "fell": self.placement_fell.tolist(),
            },
            "pushes": {
                "directions": ["left", "right"],
                "scale": list(self.grid.push_scales),
                "force_n": [round(f, 4) for f in self.push_force_n],
                "duration_s": PUSH_DURATION_S,
                "time_s": list(self.push_times_s),
                "distance_m": r(self.push_distance_m),
                "fell": self.push_fell.tolist(),
            },
            "summary": self.summary(),
        }


def placement_offset(kick: Kick, depth_m: float, side_m: float) -> tuple[float, float]:
    """The ball offset (dx, dy; m, world frame) for ``depth_m`` along the strike axis (negative
    depths clamped to 0: touching) and ``side_m`` across it (+ to its left)."""
    ux, uy = strike_axis(kick)
    depth = max(depth_m, 0.0)
    return (depth * ux - side_m * uy, depth * uy + side_m * ux)


def check_grid(kick: Kick, grid: Grid) -> float:
    """Simulated seconds of the grid, or :class:`designer.errors.WorkLimitError` beyond
    :data:`designer.limits.MAX_ROBUSTNESS_SIM_SECONDS`."""
    return check_simulation(kick.duration, grid.runs, "grid", MAX_ROBUSTNESS_SIM_SECONDS)


def robustness(
    kick: Kick,
    robot: Robot,
    grid: Grid | None = None,
    seed: int | None = None,
    jobs: int | None = None,
    executor: pool.Executor | None = None,
    progress: Callable[[int], Any] | None = None,
    cancel: threading.Event | None = None,
    robots_dir: str | None = None,
) -> Robustness:
    """Run the grids (see the module docstring) on ``executor`` (default: the shared pool),
    at most ``jobs`` cells at a time; ``progress(1)`` as each cell finishes."""
    g = grid or Grid()
    check_grid(kick, g)
    kick_json = dump_kick(kick)
    folder = robots_dir or str(robot.folder.parent)
    com_z = float(cached_plan(robot, kick_json).trajectory.com[0, 2])
    times = push_times(kick, g.push_times)
    cases: list[Case] = []
    for stab in STABILIZER:
        for depth in g.depths_m:
            for side in g.sides_m:
                offset = placement_offset(kick, depth, side)
                cases.append(Case(kick_json, robot.id, folder, offset, None, stab, seed))
    for stab in STABILIZER:
        for sign in DIRECTIONS:
            for scale in g.push_scales:
                for t in times:
                    push = lateral_push(robot, com_z, t, sign, scale)
                    cases.append(Case(kick_json, robot.id, folder, (0.0, 0.0), push, stab, seed))
    runner = executor or pool.LocalExecutor()
    out = runner.map(run_case, cases, jobs=jobs, progress=progress, cancel=cancel, what="runs")
    dist = np.array([d for d, _ in out])
    fell = np.array([f for _, f in out], dtype=bool)
    n_place = len(STABILIZER) * len(g.depths_m) * len(g.sides_m)
    place_shape = (len(STABILIZER), len(g.depths_m), len(g.sides_m))
    push_shape = (len(STABILIZER), len(DIRECTIONS), len(g.push_scales), len(times))
    forces = tuple(abs(lateral_push(robot, com_z, 0.0, 1.0, s).force_n[1]) for s in g.push_scales)
    return Robustness(
        kick=kick.name,
        robot=robot.id,
        seed=seed,
        grid=g,
        placed_depth_m=tuple(max(d, 0.0) for d in g.depths_m),
        push_times_s=times,
        push_force_n=forces,
        placement_distance_m=readonly(dist[:n_place].reshape(place_shape)),
        placement_fell=readonly(fell[:n_place].reshape(place_shape)),
        push_distance_m=readonly(dist[n_place:].reshape(push_shape)),
        push_fell=readonly(fell[n_place:].reshape(push_shape)),
    )


PLOT_DPI = 100


def plot_png(report: Robustness) -> bytes:
    """Heat maps of ``report`` as PNG bytes: ball distance (m) over the placement grid and over
    the push grid, stabiliser on and off; a fallen cell is marked ×. Needs matplotlib (the
    ``plot`` extra); draws with the Agg canvas, never a window or pyplot's global state."""
    from matplotlib import colormaps
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    cmap = colormaps["viridis"].with_extremes(bad="0.75")  # fallen cells: grey

    fig = Figure(figsize=(12, 8), dpi=PLOT_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2)
    vmax = max(
        1e-3,
        float(np.nanmax(report.placement_distance_m)),
        float(np.nanmax(report.push_distance_m)),
    )
    g = report.grid
    image = None
    for k, label in enumerate(("on", "off")):
        ax = axes[0, k]
        d = report.placement_distance_m[k]
        f = report.placement_fell[k]
        image = ax.imshow(
            np.ma.masked_array(d, f), origin="lower", cmap=cmap, vmin=0, vmax=vmax, aspect="auto"
        )
        _mark(ax, d, f)
        ax.set_xticks(range(len(g.sides_m)), [f"{s * 100:+.0f}" for s in g.sides_m])
        ax.set_yticks(range(len(g.depths_m)), [f"{s * 100:+.0f}" for s in g.depths_m])
        ax.set_xlabel("ball side, cm (+ left of the strike axis)")
        ax.set_ylabel("ball depth, cm (from touching the foot)")
        ax.set_title(f"ball placement, stabiliser {label}")
        ax = axes[1, k]
        d = report.push_distance_m[k].reshape(-1, len(report.push_times_s))
        f = report.push_fell[k].reshape(d.shape)
        ax.imshow(
            np.ma.masked_array(d, f), origin="lower", cmap=cmap, vmin=0, vmax=vmax, aspect="auto"
        )
        _mark(ax, d, f)
        rows = [
            f"{'L' if sign > 0 else 'R'} {s:g}× ({force:.1f} N)"
            for sign in DIRECTIONS
            for s, force in zip(g.push_scales, report.push_force_n, strict=True)
        ]
        ax.set_yticks(range(len(rows)), rows)
        ax.set_xticks(range(len(report.push_times_s)), [f"{t:.2f}" for t in report.push_times_s])
        ax.set_xlabel(f"push start, s after the kick command ({PUSH_DURATION_S:g} s long)")
        ax.set_title(f"side push, stabiliser {label}")
    if image is not None:
        fig.colorbar(image, ax=axes, label="ball distance, m (grey ×: fell)", shrink=0.8)
    seed = "nominal robot" if report.seed is None else f"robot of trial 0, seed {report.seed}"
    fig.suptitle(f"{report.robot}/{report.kick}: robustness ({seed})")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


def _mark(ax: Any, distance: FloatArray, fell: np.ndarray) -> None:
    for (i, j), value in np.ndenumerate(distance):
        text = "×" if fell[i, j] else ("" if math.isnan(value) else f"{value:.2f}")
        colour = "black" if fell[i, j] else "white"
        ax.text(j, i, text, ha="center", va="center", color=colour, fontsize=8)
