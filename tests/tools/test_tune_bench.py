"""``bench --only tune`` (designer/tools/tune_bench.py): every sampler on the same budget."""

from __future__ import annotations

import json

import pytest

from designer.cli import main
from designer.kick.io import load_kick
from designer.robot.platform import Robot
from designer.tools.candidate import evaluate
from designer.tools.tune_bench import KICK


@pytest.mark.slow
def test_bench_tune_scores_every_sampler_on_the_same_budget(
    darwin: Robot, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["bench", "--only", "tune", "--trials", "1", "--candidates", "15", "--json"]
    assert main(argv) == 0
    figures = json.loads(capsys.readouterr().out)["tune"]
    assert figures["tune_candidates"] == 30 and figures["tune_trials"] == 1
    own = evaluate(load_kick(KICK), darwin, trials=1).value
    for sampler in ("de", "tpe", "cmaes", "nsga2"):  # each had the shipped kick as a candidate
        assert figures[f"tune_{sampler}_best_score_m"] >= round(own, 4) - 1e-4
    assert main(["bench", "--only", "tune", "--candidates", "0"]) == 2
    assert "--candidates 0: must lie within [1, 10000]" in capsys.readouterr().err
