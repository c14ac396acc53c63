"""Randomised trials on the shared worker pool (designer.sim.trials, designer.sim.pool)."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import threading
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from designer.errors import CancelledError, KickDesignerError, OptionError, TrialWorkerError
from designer.kick.io import Kick
from designer.robot import platform
from designer.robot.platform import Robot
from designer.sim import pool
from designer.sim.trials import (
    TrialOptions,
    replay_trial,
    run_trial,
    run_trials,
    summarize,
    trial_specs,
)

from ..conftest import ROOT

HANG_GUARD_S = 300.0  # not a timing: a deadlocked worker never finishes


def test_pool_results_equal_in_process_results_for_a_seed(darwin: Robot, front_right: Kick) -> None:
    here = summarize(run_trials(front_right, darwin, 3, TrialOptions(seed=11), jobs=1))
    pooled = summarize(run_trials(front_right, darwin, 3, TrialOptions(seed=11), jobs=2))
    assert pooled == here
    assert pooled["distance_m"]["std"] > 0  # the trials really were perturbed


def test_workers_never_fork_a_multi_threaded_parent() -> None:
    stop = threading.Event()
    other = threading.Thread(target=stop.wait, daemon=True)  # as a server's threads
    other.start()
    try:
        assert pool.start_method() in ("forkserver", "spawn")
        assert pool.context().get_start_method() != "fork"
    finally:
        stop.set()
        other.join()


def test_a_single_threaded_command_line_run_forks_its_workers() -> None:
    """A process with only its main thread (a command-line run, its progress bar created) forks:
    its workers start with what it has loaded instead of importing it all again."""
    code = (
        "from designer.sim import pool, trials\n"
        "with trials.progress_bar(2, 'x'):\n"
        "    print(pool.start_method(), pool.context().get_start_method())\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.split() == ["fork", "fork"]


def test_trials_start_while_another_thread_holds_a_lock(darwin: Robot, front_right: Kick) -> None:
    """A forked worker inherits every lock in the state the parent's other threads hold it: a
    worker forked while a request thread is inside load_robot waits for that lock forever."""
    done = threading.Event()
    out: list[Any] = []

    def trials() -> None:
        try:
            out.append(run_trials(front_right, darwin, 2, TrialOptions(seed=1), jobs=2))
        except BaseException as exc:  # reported below
            out.append(exc)
        finally:
            done.set()

    with platform._CACHE_LOCK:  # as a request thread loading a robot would
        worker = threading.Thread(target=trials, daemon=True)
        worker.start()
        finished = done.wait(HANG_GUARD_S)
    if not finished:  # free the test run: kill the deadlocked workers
        for child in multiprocessing.active_children():
            os.kill(child.pid or 0, signal.SIGKILL)
        worker.join(60)
    assert finished, "the trial workers deadlocked on a lock inherited through fork"
    assert isinstance(out[0], list) and len(out[0]) == 2


def test_a_cancel_set_before_the_call_starts_no_trial(darwin: Robot, front_right: Kick) -> None:
    cancel = threading.Event()
    cancel.set()
    started: list[int] = []
    with pytest.raises(CancelledError, match="cancelled after 0 of 4 trials"):
        run_trials(front_right, darwin, 4, jobs=2, cancel=cancel, progress=started.append)
    assert started == []


def test_cancelling_stops_queued_trials_and_the_pool_stays_usable(
    darwin: Robot, front_right: Kick
) -> None:
    cancel = threading.Event()
    finished: list[int] = []

    def progress(k: int) -> None:
        finished.append(k)
        cancel.set()  # the client went away after the first result

    with pytest.raises(CancelledError) as info:
        run_trials(front_right, darwin, 12, jobs=2, cancel=cancel, progress=progress)
    assert isinstance(info.value, KickDesignerError)
    assert len(finished) < 12
    assert len(run_trials(front_right, darwin, 2, jobs=2)) == 2


def test_a_killed_worker_is_a_clear_error_and_the_next_call_gets_a_new_pool(
    darwin: Robot, front_right: Kick
) -> None:
    def kill_workers(_: int) -> None:
        for child in multiprocessing.active_children():
            os.kill(child.pid or 0, signal.SIGKILL)

    with pytest.raises(TrialWorkerError, match="a trial worker died"):
        run_trials(front_right, darwin, 6, jobs=2, progress=kill_workers)
    assert len(run_trials(front_right, darwin, 2, jobs=2)) == 2


def test_the_pool_is_shared_between_calls(darwin: Robot, front_right: Kick) -> None:
    run_trials(front_right, darwin, 2, jobs=2)
    first = pool.shared_pool()
    run_trials(front_right, darwin, 2, jobs=2)
    assert pool.shared_pool() is first


def test_tune_maps_candidates_over_the_shared_pool_in_order() -> None:
    """tune --jobs hands scipy's differential evolution an ExecutorMap on the local pool (the
    same pool as trials)."""
    from scipy.optimize import Bounds, differential_evolution, rosen

    assert pool.ExecutorMap(pool.LocalExecutor(), 2)(abs, [-3, 1, -2, 5]) == [3, 1, 2, 5]
    bounds = Bounds([-2.0, -2.0], [2.0, 2.0])
    kw: dict[str, Any] = {"maxiter": 3, "popsize": 4, "seed": 1, "polish": False}
    pooled = differential_evolution(
        rosen, bounds, workers=pool.ExecutorMap(pool.LocalExecutor(), 2), **kw
    )
    here = differential_evolution(rosen, bounds, workers=map, **kw)
    assert np.array_equal(pooled.x, here.x)


def test_a_replayed_trial_is_the_same_run_recorded(darwin: Robot, front_right: Kick) -> None:
    ran = run_trials(front_right, darwin, 2, TrialOptions(seed=5), jobs=1)
    again = replay_trial(front_right, darwin, 1, TrialOptions(seed=5))
    assert again.result == ran[1]  # the same perturbation, the same figures
    assert again.result.perturbation is not None
    assert again.recording is not None
    t = again.recording.arrays["t"]
    assert t[-1] == pytest.approx(again.result.sim_time_s, abs=0.05)
    with pytest.raises(KickDesignerError, match="trial -1"):
        replay_trial(front_right, darwin, -1, TrialOptions(seed=5))


def test_workers_run_the_plan_the_spec_carries_without_preparing_it(
    darwin: Robot, front_right: Kick
) -> None:
    """Each spec carries the kick's prepared plan: a worker given a spec whose kick text it
    could not parse still runs the trial, with the figures of the in-process run."""
    specs = trial_specs(front_right, darwin, 2, TrialOptions(seed=3))
    assert all(s.plan is specs[0].plan is not None for s in specs)
    unparsable = [replace(s, kick_json="not a kick") for s in specs]
    pooled = pool.LocalExecutor().map(run_trial, unparsable, jobs=2)
    assert pooled == [run_trial(s) for s in specs]


def _refuse(value: float) -> float:
    """A pool item that raises one of the project's errors (in the worker)."""
    raise OptionError("timestep", f"timestep {value:g} s: must be between 2e-05 s and 0.01 s")


def test_an_error_raised_in_a_worker_reaches_the_caller_as_itself() -> None:
    """A worker's OptionError comes back with its class, field and message (it once failed to
    unpickle, broke the pool and read "a trial worker died"), and the pool stays usable."""
    with pytest.raises(OptionError, match=r"^timestep [56] s: must be between") as err:
        pool.LocalExecutor().map(_refuse, [5.0, 6.0], jobs=2)
    assert err.value.field == "timestep"
    assert pool.LocalExecutor().map(abs, [-3, 2], jobs=2) == [3, 2]


@pytest.mark.parametrize("jobs", [0, -1, 1.5, True])
def test_jobs_below_one_are_refused_by_name(jobs: Any) -> None:
    with pytest.raises(OptionError, match=rf"^jobs {jobs!r}: must be a whole number of at least 1"):
        pool.LocalExecutor().map(abs, [-1, 2], jobs=jobs)
