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
    ball centre, m, world frame; ``com`` (n, 3) the robot's centre of mass and ``zmp`` (n, 2)
    its measured centre of pressure (NaN while no foot touches the ground), m, world frame (the
    stance frame of the kick's start).
    """

    figures: dict[str, Any]
    kick: Kick | None = None
    trials: list[dict[str, Any]] = field(default_factory=list)
    t: np.ndarray | None = None
    qpos: np.ndarray | None = None
    ball: np.ndarray | None = None
    com: np.ndarray | None = None
    zmp: np.ndarray | None = None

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
        outcome.com = np.asarray(arrays["com"], dtype=float)
        outcome.zmp = np.asarray(arrays["zmp"], dtype=float)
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


PASS, WARN, FAIL = "🟢", "🟠", "🔴"
"""The pass/fail colours of the result table (markdown shows them as coloured discs)."""

COP_MARGIN_BAR_M = 0.005
"""A single-support centre-of-pressure margin at or above this passes (issue 9's bar)."""

TILT_BAR_DEG = 2.0
"""A support-foot tilt at or below this passes (issue 9's bar: the foot stays flat)."""

LEGEND = (
    f"{PASS} within the bar · {WARN} near it (look closer) · {FAIL} failed. Bars: no fall, "
    f"servo torque ≤ 100 % of stall, centre-of-pressure margin ≥ {COP_MARGIN_BAR_M * 1000:g} mm "
    f"and support-foot tilt ≤ {TILT_BAR_DEG:g}° through single support."
)


def _num(figures: dict[str, Any], key: str) -> float | None:
    value = figures.get(key)
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None


def _direction(deg: float | None) -> str:
    if deg is None:
        return "n/a"
    side = "left" if deg > 0.05 else ("right" if deg < -0.05 else "")
    return f"{abs(deg):.1f}° {side} of forward" if side else "straight forward (0.0°)"


def result_rows(figures: dict[str, Any]) -> list[tuple[str, str, str]]:
    """(colour or "", figure, value with its unit and meaning) rows of one run's figures."""
    rows: list[tuple[str, str, str]] = []
    fell = bool(figures.get("fell"))
    distance = _num(figures, "distance_m")
    if distance is not None:
        rows.append(
            ("" if fell else PASS, "Distance", f"**{distance:.2f} m** (ball, start to rest)")
        )
    rows.append(("", "Direction", _direction(_num(figures, "direction_deg"))))
    speed = _num(figures, "ball_speed_mps")
    if speed is not None:
        rows.append(("", "Ball speed", f"{speed:.2f} m/s (peak, just after contact)"))
    start = _num(figures, "start_time_s")
    rows.append(
        (
            "" if start is not None else FAIL,
            "Start time",
            f"{start:.2f} s (kick command → ball contact)" if start is not None else "no contact",
        )
    )
    total = _num(figures, "total_time_s")
    rows.append(
        (
            PASS if total is not None else (FAIL if fell else WARN),
            "Total time",
            f"{total:.2f} s (kick command → settled in stance)"
            if total is not None
            else "did not settle in stance",
        )
    )
    fall_t = _num(figures, "fall_time_s")
    rows.append(
        (
            FAIL if fell else PASS,
            "Fall",
            (f"**fell** at {fall_t:.2f} s" if fall_t is not None else "**fell**")
            if fell
            else "none",
        )
    )
    torque = _num(figures, "max_torque_ratio")
    if torque is not None:
        joint = figures.get("max_torque_joint")
        where = f", {joint}" if joint else ""
        rows.append(
            (
                PASS if torque <= 1.0 else WARN,
                "Peak servo torque",
                f"{torque * 100:.0f} % of stall{where}"
                + ("" if torque <= 1.0 else " (saturated: the servo could not follow)"),
            )
        )
    cop = _num(figures, "cop_margin_min_m")
    if cop is not None:
        colour = PASS if cop >= COP_MARGIN_BAR_M else (WARN if cop > 0 else FAIL)
        rows.append(
            (
                colour,
                "Balance margin",
                f"{cop * 1000:.1f} mm (centre of pressure inside the support sole's edge, "
                "single support)",
            )
        )
    tilt = _num(figures, "support_tilt_max_deg")
    if tilt is not None:
        colour = PASS if tilt <= TILT_BAR_DEG else (WARN if tilt <= 2 * TILT_BAR_DEG else FAIL)
        rows.append((colour, "Support foot tilt", f"{tilt:.1f}° max (0: flat on the ground)"))
    zmp = _num(figures, "zmp_margin_min_m")
    if zmp is not None:
        rows.append(
            ("", "ZMP margin", f"{zmp * 1000:.1f} mm (least, whole kick, both feet's polygon)")
        )
    return rows


def markdown(outcome: SimOutcome) -> str:
    """The figures as a designer reads them, for the Simulate panel: a table of figures with
    units and a pass/fail colour, the setup, warnings, and the trials' statistics."""
    f = outcome.figures
    fell = bool(f.get("fell"))
    verdict = f"{FAIL} the robot fell" if fell else f"{PASS} the robot stood"
    lines = [f"**Simulation result** · {verdict}", "", "| | figure | value |", "|---|---|---|"]
    for colour, name, value in result_rows(f):
        lines.append(f"| {colour} | {name} | {value} |")
    lines.append("")
    setup = []
    if "servo_model" in f:
        setup.append("DC-motor servos" if f["servo_model"] == "dc" else "ideal servos")
    if "stabilized" in f:
        setup.append("stabiliser on" if f["stabilized"] else "stabiliser off")
    if f.get("contact_body"):
        setup.append(f"ball struck by {f['contact_body']}")
    if setup:
        lines.append("*" + ", ".join(setup) + "* · " + LEGEND)
    for w in f.get("warnings") or []:
        lines.append(f"- warning: {w}")
    stats = f.get("trials")
    if isinstance(stats, dict):
        falls = stats.get("falls")
        fell_text = "1 fall" if falls == 1 else f"{falls} falls"
        lines.append("")  # a paragraph of its own, not a continuation of the last bullet
        lines.append(f"**{stats.get('trials')} randomised trials**: {fell_text}")
        for key, name, unit in (
            ("distance_m", "distance", "m"),
            ("start_time_s", "start time", "s"),
            ("total_time_s", "total time", "s"),
            ("direction_deg", "direction", "°"),
        ):
            stat = stats.get(key)
            if isinstance(stat, dict):
                lines.append(f"- {name}: {_stats(stat, unit)}")
    return "\n".join(lines)


def _stats(value: dict[str, Any], unit: str) -> str:
    """``2.10 ± 0.15 m (18 runs)`` from a statistic's mean, std and n."""
    mean, std, n = value.get("mean"), value.get("std"), value.get("n")
    if isinstance(mean, int | float) and isinstance(std, int | float):
        runs = f" ({n} runs)" if isinstance(n, int) else ""
        return f"{mean:.2f} ± {std:.2f} {unit}{runs}"
    return "n/a (no run measured it)"


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3f}"
    return "n/a" if value is None else str(value)
