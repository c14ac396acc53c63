"""Adapter between the server and the MuJoCo kick simulation in :mod:`designer.sim`.

The server never re-implements the simulation: it calls the package's public function and turns
its result into JSON figures (``distance_m``, ``start_time_s``, ``total_time_s``, ``fell``, ...)
and a playback time series (robot ``qpos`` and ball position against time).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, cast

import numpy as np

from designer.controllers.stationary import prepare
from designer.errors import CancelledError, OptionError
from designer.kick.io import Kick
from designer.limits import check_simulation
from designer.motion.trajectory import Trajectory
from designer.robot.platform import Robot
from designer.sim.play import (
    check_play_kick,
    play_run,
    play_seconds,
    play_trials,
    replay_play_trial,
)
from designer.sim.play import summarize as summarize_plays
from designer.sim.record import Recording, qpos_names
from designer.sim.run import SimOptions, simulate
from designer.sim.trials import TrialOptions, replay_trial, run_trials, summarize

from .markdown import EMPTY, Markdown, md, text

Progress = Callable[[float], None]


@dataclass
class SimOutcome:
    """One simulation (or a set of randomised trials): figures and the playback of one run,
    the unperturbed one (``shown`` None) or trial ``shown`` re-simulated (:func:`replay`).

    ``t`` (n,) s; ``qpos`` (n, nq) the robot's MuJoCo qpos (free joint first); ``ball`` (n, 3)
    ball centre, m, world frame; ``com`` (n, 3) the robot's centre of mass and ``zmp`` (n, 2)
    its measured centre of pressure (NaN while no foot touches the ground), m, world frame (the
    stance frame of the kick's start); ``recording`` the shown run's whole recording (for a
    video); ``seed`` the trials' seed; ``shown_figures`` the figures of the run played back as
    it was re-simulated (the same as its row's: a trial is deterministic in its seed and index).

    A walk-kick file's plays (:func:`run_play`): ``play_approach_m`` the ball's distance at the
    start, m; ``t`` from the play's first command (the approach walk, the kick, the ball's roll:
    not the kick preview's clock, so ``com`` and ``zmp`` are None and the plots show none).
    """

    figures: dict[str, Any]
    kick: Kick | None = None
    trials: list[dict[str, Any]] = field(default_factory=list)
    t: np.ndarray | None = None
    qpos: np.ndarray | None = None
    ball: np.ndarray | None = None
    recording: Recording | None = None
    seed: int = 0
    shown: int | None = None
    shown_figures: dict[str, Any] | None = None
    com: np.ndarray | None = None
    zmp: np.ndarray | None = None
    play_approach_m: float | None = None
    step_t: np.ndarray | None = None
    """A play's steps as the walk played them (:func:`designer.sim.play.step_arrays`): the start
    of each, s on ``t``'s clock (None for a kick simulated alone)."""
    step_names: tuple[str, ...] = ()
    step_supports: tuple[str, ...] = ()

    def summary(self) -> dict[str, Any]:
        return {"result": self.figures, "trials": self.trials}


def robot_qpos(robot: Robot, sim_qpos: np.ndarray, sim_names: list[str]) -> np.ndarray:
    """The robot's own qpos (n, nq of ``robot.mj_model``) picked from the simulation's by name."""
    index = {n: i for i, n in enumerate(sim_names)}
    mine = qpos_names(robot.mj_model)
    cols = [index[n] for n in mine]
    return sim_qpos[:, cols]


class _Parts:
    """Counts the simulations of a run as they finish (``parts`` in all) and reports the
    fraction done (0 to 1) to ``progress``, if any."""

    def __init__(self, parts: int, progress: Progress | None) -> None:
        self.parts = parts
        self.progress = progress
        self.done = 0

    def step(self, k: int = 1) -> None:
        """``k`` more simulations have finished."""
        self.done += k
        if self.progress is not None:
            self.progress(self.done / self.parts)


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
    *,
    trajectory: Trajectory | None = None,
    record: bool = True,
) -> SimOutcome:
    """Simulate ``kick`` on ``robot`` (``record``: recorded, for playback); with ``trials`` > 1,
    also run that many randomised trials (seeded) and report their statistics.

    The caller has checked that the kick plays (:func:`designer.kick.playable.check_playable`) and
    bounded the work (:func:`check_work`); ``trajectory`` is the kick's generated trajectory
    when the caller has one (its validation's): every run here starts from that one plan
    (:func:`designer.controllers.stationary.prepare`), generated once.

    ``progress(fraction)`` is called as the parts finish. Runs in the caller's thread: the
    server calls it from a worker thread so it stays responsive. Once ``cancel`` is set nothing
    more starts (:class:`designer.errors.CancelledError`): it is checked before the simulation,
    before the trials and, by :func:`designer.sim.trials.run_trials`, between trials.
    """
    step = _Parts(runs_for(trials), progress).step
    if cancel is not None and cancel.is_set():
        raise CancelledError("cancelled before the simulation started")
    plan = prepare(robot, kick, trajectory)
    run_ = simulate(kick, robot, SimOptions(record=record), plan=plan)
    step()
    figures = run_.result.to_json()
    outcome = SimOutcome(figures=figures, kick=kick, trials=[])
    outcome.seed = seed
    _play(outcome, robot, run_.recording)
    if trials > 1:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"cancelled before the {trials} trials started")
        results = run_trials(
            kick, robot, trials, TrialOptions(seed=seed), plan=plan, progress=step, cancel=cancel
        )
        stats = summarize(results)
        outcome.trials = stats.pop("runs")
        outcome.figures = figures | {"trials": stats}
    return outcome


PLAY_APPROACH_M = 0.5
"""Where a walk-kick file's play puts the ball: this far ahead of the feet (the paper's
approach, as ``kick-designer play`` does by default)."""


def check_play_work(kick: Kick, robot: Robot, trials: int) -> None:
    """:class:`designer.sim.play.PlayError` when ``kick`` cannot be played on ``robot``;
    :class:`designer.errors.WorkLimitError` (field ``trials``) when :func:`run_play` would
    simulate more than :data:`designer.limits.MAX_SIM_SECONDS` in all."""
    check_play_kick(kick, robot)
    check_simulation(play_seconds(kick), runs_for(trials), field="trials")


def run_play(
    kick: Kick,
    robot: Robot,
    trials: int = 1,
    seed: int = 0,
    progress: Progress | None = None,
    cancel: threading.Event | None = None,
    approach: float = PLAY_APPROACH_M,
) -> SimOutcome:
    """Play the walk-kick file ``kick`` on ``robot`` as ``kick-designer play`` does
    (:func:`designer.sim.play.play_run`: ``approach`` m before the ball, walk to it, align,
    kick inside the walk), recorded for playback; with ``trials`` > 1 also that many randomised
    plays of ``seed`` (:func:`designer.sim.play.play_trials`, in this thread). ``progress`` and
    ``cancel`` as in :func:`run`; bounded by :func:`check_play_work`."""
    check_play_work(kick, robot, trials)
    step = _Parts(runs_for(trials), progress).step
    if cancel is not None and cancel.is_set():
        raise CancelledError("cancelled before the play started")
    run_ = play_run(kick, robot, approach, record=True)
    step()
    figures = run_.result.to_json()
    outcome = SimOutcome(figures=figures, kick=kick, seed=seed, play_approach_m=approach)
    _play(outcome, robot, run_.recording, plots=False)
    if trials > 1:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"cancelled before the {trials} plays started")
        results = play_trials(
            kick, robot, trials, approach, seed, jobs=1, progress=step, cancel=cancel
        )
        stats = summarize_plays(results)
        outcome.trials = cast(list[dict[str, Any]], stats.pop("runs"))
        outcome.figures = figures | {"trials": stats}
    return outcome


def _play(outcome: SimOutcome, robot: Robot, rec: Recording | None, plots: bool = True) -> None:
    """Make ``rec`` the run ``outcome`` plays back (``plots``: its COM and ZMP too)."""
    outcome.recording = rec
    if rec is None:
        outcome.t = outcome.qpos = outcome.ball = outcome.com = outcome.zmp = None
        return
    arrays = rec.arrays
    names = [str(n) for n in arrays["qpos_names"]]
    outcome.t = np.asarray(arrays["t"], dtype=float)
    outcome.qpos = robot_qpos(robot, np.asarray(arrays["qpos"]), names)
    outcome.ball = np.asarray(arrays["ball"], dtype=float)
    outcome.com = np.asarray(arrays["com"], dtype=float) if plots else None
    outcome.zmp = np.asarray(arrays["zmp"], dtype=float) if plots else None
    if "step_t" in arrays:
        outcome.step_t = np.asarray(arrays["step_t"], dtype=float)
        outcome.step_names = tuple(str(n) for n in arrays["step_name"])
        outcome.step_supports = tuple(str(n) for n in arrays["step_support"])
    else:
        outcome.step_t, outcome.step_names, outcome.step_supports = None, (), ()


def play_readout(outcome: SimOutcome, t: float) -> Markdown | None:
    """What a recorded play is doing at ``t`` (s, the play's clock), from its own recorded
    steps and times (not the preview's clock): ``walking to the ball`` before the alignment,
    ``kicking`` until it walks on, then ``walking on``, and after the play's end ``the ball
    rolls on``; with the walk's step then, numbered from the play's first. None for an
    outcome without recorded steps."""
    if outcome.step_t is None or len(outcome.step_t) == 0:
        return None
    figures = outcome.shown_figures or outcome.figures
    align = figures.get("align_time_s")
    total = figures.get("total_time_s")
    end = figures.get("sim_time_s")
    i = max(int(np.searchsorted(outcome.step_t, t, side="right")) - 1, 0)
    name, support = outcome.step_names[i], outcome.step_supports[i]
    foot = EMPTY if support == "double" else md(" ({} support)", support)
    step = md("step **{}** {}{}", i, name, foot)
    if isinstance(end, int | float) and t > end + 1e-9:
        return md("after the play: the ball rolls on (last: {})", step)
    if not isinstance(align, int | float) or t < align:
        phase = "walking to the ball"
    elif not isinstance(total, int | float) or t < align + total:
        phase = "kicking"
    else:
        phase = "walking on"
    return md("{} · {}", phase, step)


def replay(outcome: SimOutcome, robot: Robot, index: int | None) -> SimOutcome:
    """``outcome`` playing back trial ``index`` (re-simulated, recorded, by
    :func:`designer.sim.trials.replay_trial`: the trial's seed and index give the same
    perturbation, so the same run), or the unperturbed run (``index`` None: simulated again,
    recorded); a walk-kick file's play trial by :func:`designer.sim.play.replay_play_trial`.
    Figures and trials are ``outcome``'s; :class:`designer.errors.OptionError` for a trial it
    does not have."""
    kick = outcome.kick
    if kick is None:
        raise OptionError("trial", "nothing was simulated: Simulate first")
    if index is not None and not 0 <= index < len(outcome.trials):
        raise OptionError(
            "trial", f"trial {index + 1}: this simulation has {len(outcome.trials)} trial(s)"
        )
    approach = outcome.play_approach_m
    if approach is not None:  # a walk-kick file's play
        if index is None:
            played = play_run(kick, robot, approach, record=True)
        else:
            played = replay_play_trial(kick, robot, outcome.seed, index, approach)
        again = replace(outcome, shown=index, shown_figures=played.result.to_json())
        _play(again, robot, played.recording, plots=False)
        return again
    if index is None:
        run_ = simulate(kick, robot, SimOptions(record=True))
    else:
        run_ = replay_trial(kick, robot, index, TrialOptions(seed=outcome.seed))
    again = replace(outcome, shown=index, shown_figures=run_.result.to_json())
    _play(again, robot, run_.recording)
    return again


def perturbation_summary(p: dict[str, Any] | None) -> str:
    """One trial's perturbation (:meth:`designer.sim.perturb.Perturbation.to_json`) in a few
    words: the push, the ball's offset and bearing, friction and mass scale."""
    if not p:
        return "none"
    parts = []
    push = p.get("push")
    if isinstance(push, dict):
        fx, fy = (push.get("force_n") or [0.0, 0.0])[:2]
        parts.append(f"push {math.hypot(fx, fy):.1f} N at {push.get('time_s', 0.0):.2f} s")
    off = p.get("ball_offset_m") or [0.0, 0.0]
    parts.append(f"ball {off[0] * 100:+.1f}/{off[1] * 100:+.1f} cm")
    bearing = p.get("ball_bearing_deg")
    if isinstance(bearing, int | float):
        parts.append(f"{bearing:+.1f}°")
    friction = p.get("friction_scale")
    if isinstance(friction, int | float):
        parts.append(f"friction ×{friction:.2f}")
    mass = p.get("mass_scale_range")
    if isinstance(mass, list) and len(mass) == 2:
        parts.append(f"mass ×{mass[0]:.2f}–{mass[1]:.2f}")
    return ", ".join(parts)


def run_label(outcome: SimOutcome, index: int | None) -> str:
    """``nominal (unperturbed)`` or ``trial 3 (fell)``: a run as the panel's picker names it."""
    if index is None:
        fell = bool(outcome.figures.get("fell"))
        return "nominal (unperturbed)" + (" (fell)" if fell else "")
    run = outcome.trials[index]
    return f"trial {index + 1}" + (" (fell)" if run.get("fell") else "")


def trials_markdown(outcome: SimOutcome) -> Markdown:
    """The table of runs: the unperturbed one, then each randomised trial (distance, direction,
    fell, start and total time), the one played back marked ▶; then each trial's perturbation."""
    if not outcome.trials:
        return EMPTY
    lines = [
        f"**Runs** (trials of seed {outcome.seed}; ▶ the one played back; pick one below to "
        "play it back)",
        "",
        "| | run | distance m | direction ° | fell | start s | total s |",
        "|---|---|---|---|---|---|---|",
    ]
    runs: list[tuple[int | None, dict[str, Any]]] = [(None, outcome.figures)]
    runs += list(enumerate(outcome.trials))
    for index, f in runs:
        mark = "▶" if index == outcome.shown else ""
        name = "nominal" if index is None else f"trial {index + 1}"
        fell = f"{FAIL} fell" if f.get("fell") else "no"
        lines.append(
            f"| {mark} | {name} | {_unit(f, 'distance_m')} | {_unit(f, 'direction_deg', 1)} | "
            f"{fell} | {_unit(f, 'start_time_s')} | {_unit(f, 'total_time_s')} |"
        )
    lines += ["", "Perturbations (the nominal run has none):"]
    for i, f in enumerate(outcome.trials):
        bearing = _num(f, "bearing_deg") if outcome.play_approach_m is not None else None
        ball = "" if bearing is None else f"ball at {bearing:+.1f}°; "
        lines.append(f"- trial {i + 1}: {ball}{perturbation_summary(f.get('perturbation'))}")
    return Markdown("\n".join(lines))  # numbers and the designer's words only


def _unit(figures: dict[str, Any], key: str, digits: int = 2) -> str:
    value = _num(figures, key)
    return "—" if value is None else f"{value:.{digits}f}"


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
    start_colour = "" if start is not None else FAIL
    rows.append(
        _seconds_row(start_colour, "Start time", start, "kick command → ball contact", "no contact")
    )
    rows.append(
        _total_time_row(figures, "kick command → settled in stance", "did not settle in stance")
    )
    rows.append(_fall_row(figures))
    torque = _num(figures, "max_torque_ratio")
    if torque is not None:
        joint = figures.get("max_torque_joint")
        where = f", {text(joint)}" if joint else ""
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


def markdown(outcome: SimOutcome) -> Markdown:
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
        setup.append(f"ball struck by {text(f['contact_body'])}")
    if setup:
        lines.append("*" + ", ".join(setup) + "* · " + LEGEND)
    for w in f.get("warnings") or []:
        lines.append(f"- warning: {text(w)}")
    lines += _trials_lines(f.get("trials"))
    return Markdown("\n".join(lines))  # the model's names and the warnings escaped


def _seconds_row(
    colour: str, name: str, seconds: float | None, meaning: str, missing: str
) -> tuple[str, str, str]:
    """A (colour, figure, value) row of a time: ``seconds`` (s, two decimals) with its
    ``meaning`` in brackets, or the text ``missing`` when there is none."""
    return colour, name, f"{seconds:.2f} s ({meaning})" if seconds is not None else missing


def _total_time_row(figures: dict[str, Any], meaning: str, missing: str) -> tuple[str, str, str]:
    """The "Total time" row of a simulation's or a play's figures (``total_time_s``, s): passed
    when there is one, else failed if the robot fell, near the bar if it stood; ``meaning`` and
    ``missing`` as :func:`_seconds_row`."""
    total = _num(figures, "total_time_s")
    colour = PASS if total is not None else (FAIL if figures.get("fell") else WARN)
    return _seconds_row(colour, "Total time", total, meaning, missing)


def _fall_row(figures: dict[str, Any]) -> tuple[str, str, str]:
    """The "Fall" row of a simulation's or a play's figures: none, or when it fell (s)."""
    fall_t = _num(figures, "fall_time_s")
    if not figures.get("fell"):
        return PASS, "Fall", "none"
    return FAIL, "Fall", f"**fell** at {fall_t:.2f} s" if fall_t is not None else "**fell**"


def play_rows(figures: dict[str, Any]) -> list[tuple[str, str, str]]:
    """(colour or "", figure, value with its unit and meaning) rows of one play's figures
    (:class:`designer.sim.play.PlayResult`'s JSON)."""
    fell = bool(figures.get("fell"))
    kicked = bool(figures.get("kicked"))
    rows: list[tuple[str, str, str]] = []
    distance = _num(figures, "distance_m")
    rows.append(
        (
            "" if fell or distance is None else PASS,
            "Distance",
            f"**{distance:.2f} m** (ball, alignment to rest)" if distance is not None else "n/a",
        )
    )
    rows.append(("", "Direction", _direction(_num(figures, "direction_deg"))))
    align = _num(figures, "align_time_s")
    rows.append(
        (
            "" if align is not None else FAIL,
            "Aligned after",
            f"{align:.2f} s of walking to the ball" if align is not None else "never aligned",
        )
    )
    start = _num(figures, "start_time_s")
    start_colour = "" if kicked else FAIL
    rows.append(
        _seconds_row(start_colour, "Start time", start, "aligned → foot meets ball", "no contact")
    )
    rows.append(_total_time_row(figures, "aligned → walking after the ball", "did not walk on"))
    rows.append(_fall_row(figures))
    return rows


def play_markdown(outcome: SimOutcome) -> Markdown:
    """A walk-kick file's play as a designer reads it: the setup, a table of figures with
    units and a pass/fail colour, and the randomised plays' statistics."""
    f = outcome.figures
    fell, kicked = bool(f.get("fell")), bool(f.get("kicked"))
    verdict = (
        f"{FAIL} the robot fell"
        if fell
        else (f"{PASS} kicked" if kicked else f"{FAIL} never met the ball")
    )
    approach = _num(f, "approach_m")
    bearing = _num(f, "bearing_deg") or 0.0
    where = f" ({approach:.2f} m approach at {bearing:+.0f}°)" if approach is not None else ""
    lines = [
        f"**Play**{where}: walk to the ball, align, kick inside the walk · {verdict}",
        "",
        "| | figure | value |",
        "|---|---|---|",
    ]
    lines += [f"| {c} | {name} | {value} |" for c, name, value in play_rows(f)]
    lines += _trials_lines(f.get("trials"), "plays")
    return Markdown("\n".join(lines))  # numbers and the designer's words only


def outcome_markdown(outcome: SimOutcome) -> Markdown:
    """:func:`play_markdown` for a walk-kick file's play, else :func:`markdown`."""
    return play_markdown(outcome) if outcome.play_approach_m is not None else markdown(outcome)


def _trials_lines(stats: Any, what: str = "trials") -> list[str]:
    """The randomised trials' (or plays') statistics: falls, then mean ± std of each figure."""
    lines: list[str] = []
    if isinstance(stats, dict):
        falls = stats.get("falls")
        fell_text = "1 fall" if falls == 1 else f"{falls} falls"
        kicked = stats.get("kicked")
        if isinstance(kicked, int):
            fell_text = f"{kicked} kicked, {fell_text}"
        lines.append("")  # a paragraph of its own, not a continuation of the last bullet
        lines.append(f"**{stats.get('trials')} randomised {what}**: {fell_text}")
        for key, name, unit in (
            ("distance_m", "distance", "m"),
            ("start_time_s", "start time", "s"),
            ("total_time_s", "total time", "s"),
            ("direction_deg", "direction", "°"),
        ):
            stat = stats.get(key)
            if isinstance(stat, dict):
                lines.append(f"- {name}: {_stats(stat, unit)}")
    return lines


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
