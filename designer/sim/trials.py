"""Randomised trials of one kick, spread over the shared worker pool or a Ray cluster
(:mod:`.pool`).

Trial ``i`` of seed ``s`` draws its perturbation from ``numpy.random.default_rng([s, i])``, so
the same seed gives the same numbers whatever the number of jobs, in-process or in the pool.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from tqdm import tqdm

from ..cache import RobotCache, freeze
from ..controllers.stationary import Plan, prepare
from ..errors import OptionError
from ..kick.io import Kick, dump_kick, parse_kick
from ..kick.playable import check_playable
from ..limits import check_simulation
from ..motion.strike import strike_axis
from ..motion.trajectory import Trajectory
from ..robot.platform import Robot, load_robot
from . import perturb, pool
from .result import SimResult, stats
from .run import Run, SimOptions, simulate
from .support import single_support_spans
from .world import scene_for


@dataclass(frozen=True)
class TrialOptions:
    """What a set of trials runs: trial ``i`` of ``seed`` is ``sim`` (the options every trial
    shares: ball offset, stabiliser, servo model, ...; :class:`designer.sim.run.SimOptions`)
    with, when ``randomize``, the perturbation drawn from ``numpy.random.default_rng([seed, i])``
    (:func:`trial_perturbation`); ``robots_dir`` the folder the workers load the robot from
    (default: the robot's own). Picklable."""

    seed: int = 0
    randomize: bool = True
    sim: SimOptions = field(default_factory=SimOptions)
    robots_dir: str | None = None


@dataclass(frozen=True)
class TrialSpec:
    """Everything a worker needs to run trial ``index`` (picklable): the kick's file text, its
    robot, and the kick's prepared ``plan`` (read-only), so that no worker generates the
    trajectory again (None: the worker prepares it from ``kick_json``, once per process)."""

    kick_json: str
    robot_id: str
    robots_dir: str
    index: int
    options: TrialOptions
    plan: Plan | None = field(default=None, repr=False, compare=False)


def single_support_window(kick: Kick) -> tuple[float, float]:
    """Start and end (s) of the kick's single-support part (the whole kick if none)."""
    spans = single_support_spans(kick)
    return (spans[0][0], spans[-1][1]) if spans else (0.0, kick.duration)


def trial_perturbation(robot: Robot, plan: Plan, seed: int, index: int) -> perturb.Perturbation:
    scene = scene_for(robot)
    rng = np.random.default_rng([seed, index])
    return perturb.sample(
        rng,
        robot,
        scene.model.nbody,
        scene.model.nu,
        single_support_window(plan.kick),
        float(plan.trajectory.com[0, 2]),
        strike_axis(plan.kick),
    )


MAX_TRIAL_INDEX = 10_000
"""Trials of one seed a replay may name (0 … this − 1)."""

PLANS_PER_ROBOT = 2
# Prepared plans (read-only) of the kicks a worker runs trials of, per robot and kick file text.
_PLANS: RobotCache[Plan] = RobotCache("trial plans", PLANS_PER_ROBOT, 2)


def cached_plan(robot: Robot, kick_json: str, trajectory: Trajectory | None = None) -> Plan:
    """The prepared plan (read-only) of the kick file text ``kick_json``, cached per robot;
    ``trajectory`` its generated trajectory when the caller has it (not generated again)."""
    return _PLANS.get(
        robot, lambda: freeze(prepare(robot, parse_kick(kick_json), trajectory)), kick_json
    )


def trial_run(spec: TrialSpec, record: bool = False) -> Run:
    """Run one trial (in whichever process); ``record`` keeps its time series (the same run:
    recording changes no figure)."""
    robot = load_robot(spec.robot_id, spec.robots_dir)
    plan = spec.plan if spec.plan is not None else cached_plan(robot, spec.kick_json)
    opts = spec.options
    pert = trial_perturbation(robot, plan, opts.seed, spec.index) if opts.randomize else None
    sim = replace(opts.sim, perturbation=pert, record=record)
    return simulate(plan.kick, robot, sim, plan=plan)


def run_trial(spec: TrialSpec) -> SimResult:
    """Run one trial (in whichever process): its figures."""
    return trial_run(spec).result


def trial_specs(
    kick: Kick, robot: Robot, trials: int, options: TrialOptions, plan: Plan | None = None
) -> list[TrialSpec]:
    """The specs of trials 0 … ``trials`` − 1 (what :func:`run_trials` runs), each carrying the
    kick's prepared plan: ``plan`` if the caller has one (not prepared again), else prepared
    here once (:func:`cached_plan`); the workers run it as it is."""
    kick_json = dump_kick(kick)
    if plan is not None:
        _PLANS.get(robot, lambda: freeze(plan), kick_json)
    frozen = cached_plan(robot, kick_json)
    robots_dir = options.robots_dir or str(robot.folder.parent)
    return [TrialSpec(kick_json, robot.id, robots_dir, i, options, frozen) for i in range(trials)]


def replay_trial(
    kick: Kick,
    robot: Robot,
    index: int,
    options: TrialOptions | None = None,
    plan: Plan | None = None,
) -> Run:
    """Trial ``index`` of :func:`run_trials` with the same ``options`` run again in this
    process, recorded: the same perturbation and the same figures, with its time series for
    playback or a video; ``plan`` as in :func:`trial_specs`."""
    if not 0 <= index < MAX_TRIAL_INDEX:
        raise OptionError(
            "trial", f"trial {index}: must be a number from 0 to {MAX_TRIAL_INDEX - 1}"
        )
    if plan is None:
        check_playable(kick)
    check_simulation(kick.duration, 1)
    specs = trial_specs(kick, robot, index + 1, options or TrialOptions(), plan)
    return trial_run(specs[index], record=True)


def run_trials(
    kick: Kick,
    robot: Robot,
    trials: int,
    options: TrialOptions | None = None,
    *,
    plan: Plan | None = None,
    jobs: int | None = None,
    progress: Callable[[int], Any] | None = None,
    cancel: threading.Event | None = None,
    executor: pool.Executor | None = None,
) -> list[SimResult]:
    """Run ``trials`` trials of ``options`` (default :class:`TrialOptions`), at most ``jobs`` at
    a time (default: one per worker) on ``executor`` (default: the shared worker pool,
    :mod:`designer.sim.pool`, where ``jobs=1`` runs them in this process; or a Ray cluster);
    ``plan`` as in :func:`trial_specs` (given, the caller has checked that the kick plays).
    Results in trial order, the same numbers wherever they
    run. ``progress(k)`` is called as each trial finishes. Bounded by
    :func:`designer.limits.check_simulation`. Once ``cancel`` is set no further trial starts
    (queued ones are cancelled; running ones finish, their results dropped) and
    :class:`CancelledError` is raised."""
    if plan is None:
        check_playable(kick)
    check_simulation(kick.duration, trials)
    specs = trial_specs(kick, robot, trials, options or TrialOptions(), plan)
    runner = executor or pool.LocalExecutor()
    return runner.map(run_trial, specs, jobs=jobs, progress=progress, cancel=cancel, what="trials")


def summarize(results: list[SimResult]) -> dict[str, Any]:
    """The ``--trials --json`` document of issue 3."""
    return {
        "trials": len(results),
        "falls": sum(r.fell for r in results),
        "distance_m": stats([r.distance_m for r in results]),
        "start_time_s": stats([r.start_time_s for r in results]),
        "total_time_s": stats([r.total_time_s for r in results]),
        "direction_deg": stats([r.direction_deg for r in results]),
        "ball_speed_mps": stats([r.ball_speed_mps for r in results]),
        "torque_warnings": sum(r.torque_warning for r in results),
        "runs": [r.to_json() for r in results],
    }


def progress_bar(total: int, label: str, unit: str = "trial") -> Any:
    """A tqdm bar on stderr when it is a terminal, else a silent stand-in. tqdm's monitor thread
    (it only retunes the refresh of bars that stall) stays off: with it running, the pool could
    not fork its workers from a command-line run (:func:`designer.sim.pool.start_method`)."""
    tqdm.monitor_interval = 0
    return tqdm(
        total=total, desc=label, file=sys.stderr, disable=not sys.stderr.isatty(), unit=unit
    )
