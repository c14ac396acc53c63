"""Trials, robustness and tune on a local Ray instance give the pool's numbers (the cluster
extra; skipped when Ray is not installed, as in `make test`)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pytest

from designer.cli import main
from designer.kick.io import Kick
from designer.robot.platform import Robot
from designer.sim import pool
from designer.sim.robustness import Grid, robustness
from designer.sim.trials import TrialOptions, run_trials, summarize
from designer.tools.tune import tune
from tests.conftest import KICKS

ray = pytest.importorskip("ray")


@pytest.fixture(scope="module")
def cluster() -> Iterator[pool.Executor]:
    executor = pool.executor(pool.RAY_LOCAL)
    yield executor
    ray.shutdown()


def test_trials_on_ray_equal_the_pool(
    cluster: pool.Executor, darwin: Robot, front_right: Kick
) -> None:
    options = TrialOptions(seed=11)
    on_ray = summarize(run_trials(front_right, darwin, 3, options, jobs=2, executor=cluster))
    pooled = summarize(run_trials(front_right, darwin, 3, TrialOptions(seed=11), jobs=2))
    assert on_ray == pooled
    assert pooled["distance_m"]["std"] > 0


def test_robustness_on_ray_equals_the_pool(
    cluster: pool.Executor, darwin: Robot, front_right: Kick
) -> None:
    grid = Grid(depths_m=(0.02,), sides_m=(0.01,), push_scales=(4.0,), push_times=1)
    on_ray = robustness(front_right, darwin, grid, seed=3, jobs=2, executor=cluster)
    pooled = robustness(front_right, darwin, grid, seed=3, jobs=2)
    assert on_ray.to_json() == pooled.to_json()


def test_tune_on_ray_equals_the_pool(
    cluster: pool.Executor, darwin: Robot, front_right: Kick
) -> None:
    kw: dict[str, Any] = {"iterations": 1, "popsize": 1, "trials": 0, "seed": 2, "jobs": 2}
    on_ray = tune(front_right, darwin, executor=cluster, **kw)
    pooled = tune(front_right, darwin, **kw)
    assert on_ray.after == pooled.after and on_ray.kick == pooled.kick
    assert on_ray.evaluations == pooled.evaluations > 15


def test_simulate_ray_local_option(
    cluster: pool.Executor, capsys: pytest.CaptureFixture[str]
) -> None:
    kick = str(KICKS / "darwin_op" / "front_right.json")
    argv = ["simulate", kick, "--trials", "2", "--randomize", "--seed", "4", "--json"]
    assert main([*argv, "--ray", "local"]) == 0
    on_ray = json.loads(capsys.readouterr().out)
    assert main(argv) == 0
    assert json.loads(capsys.readouterr().out) == on_ray


def test_compare_on_ray_equals_the_pool(cluster: pool.Executor, darwin: Robot) -> None:
    from designer.sim.compare import compare

    on_ray = compare(darwin, trials=1, seed=5, jobs=2, executor=cluster)
    pooled = compare(darwin, trials=1, seed=5, jobs=2)
    assert on_ray.executor == "ray local" and pooled.executor == "pool"
    assert on_ray.to_json() == pooled.to_json()


def test_a_tune_study_on_ray_equals_the_pool(
    cluster: pool.Executor, darwin: Robot, front_right: Kick, tmp_path: Any
) -> None:
    from designer.tools.knobs import default_knobs
    from designer.tools.objectives import parse_objectives
    from designer.tools.study import StudySpec, open_storage, open_study, run_study, storage_url

    spec = StudySpec(
        front_right,
        default_knobs(front_right),
        parse_objectives("score", "stationary"),
        1,
        "trials",
    )
    histories = []
    for name, where in (("ray", cluster), ("pool", pool.LocalExecutor())):
        storage = open_storage(storage_url(str(tmp_path / f"{name}.db"), tmp_path))
        study = open_study(storage, "s", spec, "tpe", seed=2, batch=3)
        run_study(study, storage, darwin, 3, batch=3, executor=where, jobs=2)
        histories.append([(t.state, t.params, t.values) for t in study.get_trials()])
    assert histories[0] == histories[1] and len(histories[0]) == 3
