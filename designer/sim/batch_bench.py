"""Batch figures for ``kick-designer bench --only trials``: randomised trials of one kick per
second in this process (``--jobs 1``, the baseline), on the local pool with two jobs
(``--jobs 2``) and on a local Ray instance (``--ray local``, when Ray is installed), each
over the one-job figure; the pool's and Ray's start-up (until every worker has loaded the
robot and its scene) reported apart, and the throughput with it included; and each trial's CPU
time where it ran over the in-process figure (``*_cpu_per_trial_over_jobs1``: what the pool adds
to a trial's work, which the other processes' load does not change, unlike the rates).

Units: s, trials per second.
"""

from __future__ import annotations

import importlib.util
import os
import time
from collections.abc import Callable

import numpy as np

from ..controllers.stationary import prepare
from ..kick.io import Kick, load_kick
from ..robot.platform import DEFAULT_ROBOTS_DIR, Robot, load_robot
from . import pool
from .trials import TrialOptions, TrialSpec, run_trial, trial_specs
from .world import scene_for

BENCH_TRIALS = 20
"""Trials per measurement (issue 25: 20 trials of darwin_op's front kick)."""


def ready_worker(robot_id: str, robots_dir: str) -> int:
    """In a worker: load the robot and build its scene (what every trial needs first); the
    worker's process id."""
    scene_for(load_robot(robot_id, robots_dir))
    return os.getpid()


def _start(executor: pool.Executor, robot: Robot, jobs: int) -> tuple[float, int]:
    """Wall time (s) until ``jobs`` tasks of :func:`ready_worker` have answered on
    ``executor``, and how many distinct workers answered."""
    task: Callable[[tuple[str, str]], int] = _ready
    t0 = time.perf_counter()
    pids = executor.map(task, [(robot.id, str(robot.folder.parent))] * jobs, jobs=jobs)
    return time.perf_counter() - t0, len(set(pids))


def _ready(args: tuple[str, str]) -> int:
    return ready_worker(*args)


def timed_trial(spec: TrialSpec) -> float:
    """In whichever process: run the trial ``spec`` (:func:`designer.sim.trials.run_trial`);
    the CPU time it took there (s, that thread's)."""
    t0 = time.thread_time()
    run_trial(spec)
    return time.thread_time() - t0


def _rate(kick: Kick, robot: Robot, executor: pool.Executor, jobs: int) -> tuple[float, float]:
    """Trials per second of :data:`BENCH_TRIALS` randomised trials on ``executor`` (the specs
    :func:`designer.sim.trials.run_trials` makes, mapped as it maps them), and their mean CPU
    time per trial where they ran (s: the same work wherever it runs, load or not)."""
    specs = trial_specs(kick, robot, BENCH_TRIALS, TrialOptions(), prepare(robot, kick))
    t0 = time.perf_counter()
    cpu = executor.map(timed_trial, specs, jobs=jobs, what="trials")
    return BENCH_TRIALS / (time.perf_counter() - t0), sum(cpu) / len(cpu)


def _parallel(
    name: str,
    kick: Kick,
    robot: Robot,
    executor: pool.Executor,
    jobs: int,
    base: tuple[float, float],
) -> dict[str, float]:
    """``name``'s start-up, its rate on warm workers and with the start-up included, and the
    rate and CPU time per trial over the one-job ``base`` (rate, CPU s per trial)."""
    start_s, answered = _start(executor, robot, jobs)
    rate, cpu = _rate(kick, robot, executor, jobs)
    return {
        f"{name}_start_s": start_s,
        f"{name}_workers": float(answered),
        f"{name}_trials_per_s": rate,
        f"{name}_over_jobs1": rate / base[0],
        f"{name}_trials_per_s_start_included": BENCH_TRIALS / (BENCH_TRIALS / rate + start_s),
        f"{name}_start_over_one_trial": start_s * base[0],
        f"{name}_cpu_per_trial_over_jobs1": cpu / base[1],
    }


def bench_trials(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """The figures of this module for ``robot_id``'s shipped ``front_right`` kick."""
    robot = load_robot(robot_id, robots)
    kick = load_kick(DEFAULT_ROBOTS_DIR.parent / "kicks" / robot_id / "front_right.json")
    local = pool.LocalExecutor()
    base = _rate(kick, robot, local, 1)
    out = {
        "trials": float(BENCH_TRIALS),
        "jobs1_trials_per_s": base[0],
        "jobs1_cpu_per_trial_s": base[1],
    }
    pool.shutdown()  # the pool's start-up measured from nothing
    out.update(_parallel("jobs2", kick, robot, local, 2, base))
    if importlib.util.find_spec("ray") is not None:
        out.update(_parallel("ray_local", kick, robot, pool.RayExecutor(pool.RAY_LOCAL), 2, base))
    return {k: float(np.round(v, 4)) for k, v in out.items()}
