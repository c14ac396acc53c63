"""Adapter between the server and the MuJoCo kick simulation in :mod:`designer.sim`.

The server never re-implements the simulation: it calls the package's public function and turns
its result into JSON figures (``distance_m``, ``start_time_s``, ``total_time_s``, ``fell``, ...)
and a playback time series (robot ``qpos`` and ball position against time).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from designer.errors import CancelledError
from designer.kickfile import Kick
from designer.limits import check_simulation
from designer.platform import Robot
from designer.sim.record import qpos_names
from designer.sim.run import SimOptions, simulate
from designer.sim.trials import run_trials, summarize

Progress = Callable[[float], None]


@dataclass
class SimOutcome:
    """One simulation (or a set of randomised trials): figures and, for trial 0, playback.

    ``t`` (n,) s; ``qpos`` (n, nq) the robot's MuJoCo qpos (free joint first); ``ball`` (n, 3)
    ball centre, m, world frame.
    """

    figures: dict[str, Any]
    kick: Kick | None = None
    trials: list[dict[str, Any]] = field(default_factory=list)
    t: np.ndarray | None = None
    qpos: np.ndarray | None = None
    ball: np.ndarray | None = None

    def summary(self) -> dict[str, Any]:
        return {"result": self.figures, "trials": self.trials}


def robot_qpos(robot: Robot, sim_qpos: np.ndarray, sim_names: list[str]) -> np.ndarray:
    """The robot's own qpos (n, nq of ``robot.mj_model``) picked from the simulation's by name."""
    index = {n: i for i, n in enumerate(sim_names)}
    mine = qpos_names(robot.mj_model)
    cols = [index[n] for n in mine]
    return sim_qpos[:, cols]


def runs_for(trials: int) -> int:
    """Simulations :func:`run` makes for ``trials``: the recorded one, plus the trials if > 1."""
    return 1 + (trials if trials > 1 else 0)


def check_work(kick: Kick, trials: int) -> None:
    """:class:`designer.errors.WorkLimitError` (field ``trials``) when :func:`run` would
    simulate more than :data:`designer.limits.MAX_SIM_SECONDS` in all."""
    check_simulation(kick.duration, runs_for(trials), field="trials")


def run(
    kick: Kick,
    robot: Robot,
    trials: int = 1,
    seed: int = 0,
    progress: Progress | None = None,
    cancel: threading.Event | None = None,
) -> SimOutcome:
    """Simulate ``kick`` on ``robot`` (recorded, for playback); with ``trials`` > 1, also run
    that many randomised trials (seeded) and report their statistics.

    ``progress(fraction)`` is called as the parts finish. Runs in the caller's thread: the
    server calls it from a worker thread so it stays responsive. Bounded by :func:`check_work`;
    once ``cancel`` is set nothing more starts (:class:`designer.errors.CancelledError`): it is
    checked before the simulation, before the trials and, by
    :func:`designer.sim.trials.run_trials`, between trials.
    """
    check_work(kick, trials)
    parts = runs_for(trials)
    done = 0

    def step(k: int = 1) -> None:
        nonlocal done
        done += k
        if progress is not None:
            progress(done / parts)

    if cancel is not None and cancel.is_set():
        raise CancelledError("cancelled before the simulation started")
    run_ = simulate(kick, robot, SimOptions(record=True))
    step()
    figures = run_.result.to_json()
    outcome = SimOutcome(figures=figures, kick=kick, trials=[])
    rec = run_.recording
    if rec is not None:
        arrays = rec.arrays
        names = [str(n) for n in arrays["qpos_names"]]
        outcome.t = np.asarray(arrays["t"], dtype=float)
        outcome.qpos = robot_qpos(robot, np.asarray(arrays["qpos"]), names)
        outcome.ball = np.asarray(arrays["ball"], dtype=float)
    if trials > 1:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"cancelled before the {trials} trials started")
        results = run_trials(
            kick,
            robot,
            trials,
            seed=seed,
            randomize=True,
            progress=lambda k: step(k),
            cancel=cancel,
        )
        stats = summarize(results)
        outcome.trials = stats.pop("runs")
        outcome.figures = figures | {"trials": stats}
    return outcome


def markdown(outcome: SimOutcome) -> str:
    """The figures as a markdown list for the Simulate panel."""
    lines = ["**Simulation result**"]
    keys = (
        "distance_m",
        "start_time_s",
        "total_time_s",
        "fell",
        "direction_deg",
        "ball_speed_mps",
        "max_torque_ratio",
        "zmp_margin_min_m",
        "contact_body",
    )
    for key in keys:
        if key in outcome.figures:
            lines.append(f"- {key}: {_fmt(outcome.figures[key])}")
    for w in outcome.figures.get("warnings") or []:
        lines.append(f"- warning: {w}")
    stats = outcome.figures.get("trials")
    if isinstance(stats, dict):
        falls = stats.get("falls")
        fell = "1 fall" if falls == 1 else f"{falls} falls"
        lines.append("")  # a paragraph of its own, not a continuation of the last bullet
        lines.append(f"**{stats.get('trials')} randomised trials**: {fell}")
        for key in ("distance_m", "start_time_s", "total_time_s", "direction_deg"):
            value = stats.get(key)
            if isinstance(value, dict):
                parts = ", ".join(f"{k} {_fmt(v)}" for k, v in value.items())
                lines.append(f"- {key}: {parts}")
    return "\n".join(lines)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3f}"
    return "n/a" if value is None else str(value)
