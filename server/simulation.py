"""Adapter between the server and the MuJoCo kick simulation in :mod:`designer.sim` (compute
only: the Simulate panel's markdown is :mod:`server.editor.sim_markdown`).

The server never re-implements the simulation: it calls the package's public functions and keeps
their typed results (:class:`SimOutcome`: :class:`designer.sim.result.SimResult` or a play's
:class:`designer.sim.play.PlayResult`, per run) and the shown run's playback time series (robot
``qpos`` and ball position against time, from its :class:`designer.sim.record.Recording`).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from designer.controllers.stationary import prepare
from designer.errors import CancelledError, OptionError
from designer.kick.io import Kick
from designer.limits import check_simulation
from designer.motion.trajectory import Trajectory
from designer.robot.platform import Robot
from designer.robot.playing_field import Ball, Surface
from designer.sim.play import (
    PlayResult,
    check_play_kick,
    play_run,
    play_seconds,
    play_trials,
    replay_play_trial,
)
from designer.sim.play import summarize as summarize_plays
from designer.sim.record import RecordedSteps, Recording, qpos_names
from designer.sim.result import SimResult
from designer.sim.run import SimOptions, simulate
from designer.sim.trials import TrialOptions, replay_trial, run_trials, summarize
from designer.sim.uncertainty import Uncertainty, play_uncertainty, uncertainty, uncertainty_runs

Progress = Callable[[float], None]


RunResult = SimResult | PlayResult
"""One run's figures: a kick simulated alone, or a walk-kick file's play."""


@dataclass
class SimOutcome:
    """One simulation (or a set of randomised trials): the typed figures and the playback of one
    run, the unperturbed one (``shown`` None) or trial ``shown`` re-simulated (:func:`replay`).

    ``result`` the unperturbed run's figures; ``trials`` each randomised trial's, ``stats``
    their statistics (:func:`designer.sim.trials.summarize`'s document without its runs; None
    without trials); ``seed`` the trials' seed; ``shown_result`` the figures of the run played
    back as it was re-simulated (the same as its row's: a trial is deterministic in its seed
    and index).

    The shown run's time series (from its ``recording``, whole, for a video): ``t`` (n,) s;
    ``qpos`` (n, nq) the robot's MuJoCo qpos (free joint first); ``ball`` (n, 3) ball centre,
    m, world frame; ``com`` (n, 3) the robot's centre of mass and ``zmp`` (n, 2) its measured
    centre of pressure (NaN while no foot touches the ground), m, world frame (the stance frame
    of the kick's start).

    A walk-kick file's plays (:func:`run_play`): ``play_approach_m`` the ball's distance at the
    start, m; ``t`` from the play's first command (the approach walk, the kick, the ball's roll:
    not the kick preview's clock, so ``com`` and ``zmp`` are None and the plots show none);
    ``steps`` the steps as the walk played them (None for a kick simulated alone).

    ``field_ball`` and ``field_surface`` the ball and surface records played on (the robot's
    own unless another was chosen: :meth:`designer.robot.platform.Robot.on_field`).
    """

    result: RunResult
    kick: Kick | None = None
    trials: tuple[RunResult, ...] = ()
    stats: dict[str, Any] | None = None
    seed: int = 0
    shown: int | None = None
    shown_result: RunResult | None = None
    recording: Recording | None = None
    t: np.ndarray | None = None
    qpos: np.ndarray | None = None
    ball: np.ndarray | None = None
    com: np.ndarray | None = None
    zmp: np.ndarray | None = None
    steps: RecordedSteps | None = None
    play_approach_m: float | None = None
    field_ball: Ball | None = None
    field_surface: Surface | None = None

    def on_field(self, robot: Robot) -> Robot:
        """``robot`` on the ball and surface this outcome was played on."""
        return robot.on_field(self.field_ball, self.field_surface)

    def summary(self) -> dict[str, Any]:
        """The figures' JSON as ``/api/simulate`` answers and the store keeps it: ``result``
        the unperturbed run's (with the trials' statistics as ``trials``), ``trials`` each
        trial's."""
        figures = self.result.to_json()
        if self.stats is not None:
            figures = figures | {"trials": self.stats}
        return {"result": figures, "trials": [r.to_json() for r in self.trials]}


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
    outcome = SimOutcome(run_.result, kick=kick, seed=seed, **_field(robot))
    _play(outcome, robot, run_.recording)
    if trials > 1:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"cancelled before the {trials} trials started")
        options = _trial_options(robot, seed)
        results = run_trials(kick, robot, trials, options, plan=plan, progress=step, cancel=cancel)
        outcome.trials = tuple(results)
        outcome.stats = _without_runs(summarize(results))
    return outcome


def _field(robot: Robot) -> dict[str, Any]:
    """The :class:`SimOutcome` fields of the ball and surface ``robot`` plays on."""
    return {"field_ball": robot.ball, "field_surface": robot.surface}


def _trial_options(robot: Robot, seed: int) -> TrialOptions:
    """The trials of ``seed`` on ``robot``'s ball and surface (the trials' workers load the
    robot by id: its ball and surface go with them)."""
    return TrialOptions(seed=seed, sim=SimOptions(ball=robot.ball, surface=robot.surface))


def _plays(kick: Kick) -> bool:
    """Whether ``kick`` is played (a walk-kick or a preview kick), not simulated standing."""
    return kick.is_walk_kick or kick.type == "preview"


def check_uncertainty_work(kick: Kick, robot: Robot) -> None:
    """:class:`designer.sim.play.PlayError` when a walk-kick or preview ``kick`` cannot be
    played on ``robot``; :class:`designer.errors.WorkLimitError` (field ``uncertainty``) when
    :func:`run_uncertainty` would simulate more than :data:`designer.limits.MAX_SIM_SECONDS`."""
    runs = uncertainty_runs(robot)
    if _plays(kick):
        check_play_kick(kick, robot)
        check_simulation(play_seconds(kick), runs, field="uncertainty")
    else:
        check_simulation(kick.duration, runs, field="uncertainty")


def run_uncertainty(
    kick: Kick,
    robot: Robot,
    progress: Callable[[int], object] | None = None,
    cancel: threading.Event | None = None,
    *,
    trajectory: Trajectory | None = None,
) -> Uncertainty:
    """``kick``'s distance with its uncertainty on ``robot`` (its ball and surface), nominal
    and at both ends of every ranged figure: a stationary kick as ``simulate --uncertainty``
    gives it (:func:`designer.sim.uncertainty.uncertainty`), a walk-kick or preview kick as
    ``play --uncertainty`` does (:func:`designer.sim.uncertainty.play_uncertainty`, from
    :data:`PLAY_APPROACH_M`); ``progress(1)`` after each run, nothing more starts once
    ``cancel`` is set; ``trajectory`` as in :func:`run`."""
    check_uncertainty_work(kick, robot)
    if _plays(kick):
        return play_uncertainty(kick, robot, PLAY_APPROACH_M, progress=progress, cancel=cancel)
    plan = prepare(robot, kick, trajectory)
    return uncertainty(kick, robot, plan=plan, progress=progress, cancel=cancel)


def _without_runs(doc: dict[str, Any]) -> dict[str, Any]:
    """A trials document (:func:`designer.sim.trials.summarize`) without its ``runs``."""
    return {k: v for k, v in doc.items() if k != "runs"}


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
    """Play ``kick`` (a walk-kick file or a preview kick) on ``robot`` as ``kick-designer play``
    does (:func:`designer.sim.play.play_run`: ``approach`` m before the ball, walk to it, align,
    kick inside the walk or with the hybrid controller), recorded for playback; with ``trials``
    > 1 also that many randomised plays of ``seed`` (:func:`designer.sim.play.play_trials`, in
    this thread). ``progress`` and ``cancel`` as in :func:`run`; bounded by
    :func:`check_play_work`."""
    check_play_work(kick, robot, trials)
    step = _Parts(runs_for(trials), progress).step
    if cancel is not None and cancel.is_set():
        raise CancelledError("cancelled before the play started")
    run_ = play_run(kick, robot, approach, record=True)
    step()
    outcome = SimOutcome(
        run_.result, kick=kick, seed=seed, play_approach_m=approach, **_field(robot)
    )
    _play(outcome, robot, run_.recording, plots=False)
    if trials > 1:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"cancelled before the {trials} plays started")
        results = play_trials(
            kick, robot, trials, approach, seed, jobs=1, progress=step, cancel=cancel
        )
        outcome.trials = tuple(results)
        outcome.stats = _without_runs(summarize_plays(results))
    return outcome


def _play(outcome: SimOutcome, robot: Robot, rec: Recording | None, plots: bool = True) -> None:
    """Make ``rec`` the run ``outcome`` plays back (``plots``: its COM and ZMP too)."""
    outcome.recording = rec
    if rec is None:
        outcome.t = outcome.qpos = outcome.ball = outcome.com = outcome.zmp = None
        outcome.steps = None
        return
    outcome.t = rec.t
    outcome.qpos = robot_qpos(robot, rec.qpos, rec.qpos_names)
    outcome.ball = rec.ball
    outcome.com = rec.com if plots else None
    outcome.zmp = rec.zmp if plots else None
    outcome.steps = rec.steps


def replay(outcome: SimOutcome, robot: Robot, index: int | None) -> SimOutcome:
    """``outcome`` playing back trial ``index`` (re-simulated, recorded, by
    :func:`designer.sim.trials.replay_trial`: the trial's seed and index give the same
    perturbation, so the same run), or the unperturbed run (``index`` None: simulated again,
    recorded); a walk-kick file's play trial by :func:`designer.sim.play.replay_play_trial`.
    Figures and trials are ``outcome``'s, and so are the ball and surface (``robot`` is put on
    them); :class:`designer.errors.OptionError` for a trial it does not have."""
    kick = outcome.kick
    if kick is None:
        raise OptionError("trial", "nothing was simulated: Simulate first")
    if index is not None and not 0 <= index < len(outcome.trials):
        raise OptionError(
            "trial", f"trial {index + 1}: this simulation has {len(outcome.trials)} trial(s)"
        )
    robot = outcome.on_field(robot)
    approach = outcome.play_approach_m
    if approach is not None:  # a walk-kick file's play
        if index is None:
            played = play_run(kick, robot, approach, record=True)
        else:
            played = replay_play_trial(kick, robot, outcome.seed, index, approach)
        again = replace(outcome, shown=index, shown_result=played.result)
        _play(again, robot, played.recording, plots=False)
        return again
    if index is None:
        run_ = simulate(kick, robot, SimOptions(record=True))
    else:
        run_ = replay_trial(kick, robot, index, _trial_options(robot, outcome.seed))
    again = replace(outcome, shown=index, shown_result=run_.result)
    _play(again, robot, run_.recording)
    return again
