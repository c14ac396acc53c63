"""The trials' throughput benchmark's pieces (designer.sim.batch_bench)."""

from __future__ import annotations

import os

from designer.kick.io import Kick
from designer.robot.platform import Robot
from designer.sim import batch_bench, pool
from designer.sim.trials import TrialOptions, trial_specs


def test_workers_answer_the_start_up_task_from_their_own_processes(darwin: Robot) -> None:
    start_s, answered = batch_bench._start(pool.LocalExecutor(), darwin, 2)
    assert start_s > 0 and 1 <= answered <= 2
    pids = pool.LocalExecutor().map(
        batch_bench._ready, [(darwin.id, str(darwin.folder.parent))] * 2
    )
    assert os.getpid() not in pids


def test_a_timed_trial_runs_the_trial_where_it_is_sent(darwin: Robot, front_right: Kick) -> None:
    specs = trial_specs(front_right, darwin, 2, TrialOptions(seed=2))
    cpu = pool.LocalExecutor().map(batch_bench.timed_trial, specs, jobs=2)
    assert len(cpu) == 2 and all(c > 0 for c in cpu)  # a worker's own CPU time, not the parent's
