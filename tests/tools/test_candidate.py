"""A candidate run step by step and its score (designer/tools/candidate.py): the same figures
as ``simulate --trials`` and ``play --trials``, the score's penalties."""

from __future__ import annotations

import numpy as np
import pytest

from designer.kick.io import dump_kick, load_kick
from designer.robot.platform import Robot, load_robot
from designer.sim.play import play_trials
from designer.sim.trials import TrialOptions, run_trials
from designer.tools.candidate import (
    ACROSS_WEIGHT,
    FALL_PENALTY_M,
    MIN_COP_MARGIN_M,
    ROCK_PENALTY_M,
    CandidateStep,
    Score,
    evaluate,
    run_step,
    score_of,
)

from ..conftest import KICKS

FRONT = KICKS / "darwin_op" / "front_right.json"
WALK = KICKS / "darwin_op" / "walk_front_right.json"


def test_trials_score_is_the_mean_distance_of_the_randomised_trials() -> None:
    """``score="trials"`` (the default) scores the mean over the same randomised trials that
    ``simulate --trials K --randomize --seed S`` runs (the ball's travel along the strike axis,
    forward for a front kick, less half its travel sideways), not the nominal run."""
    robot = load_robot("darwin_op")
    kick = load_kick(FRONT)
    runs = run_trials(kick, robot, 3, TrialOptions(seed=5), jobs=1)
    travel = [np.subtract(r.ball_end_m, r.ball_start_m) for r in runs]
    ahead = [
        0.0 if r.fell else t[0] - ACROSS_WEIGHT * abs(t[1])
        for r, t in zip(runs, travel, strict=True)
    ]
    mean = sum(ahead) / 3
    assert all(a <= r.distance_m + 1e-9 for a, r in zip(ahead, runs, strict=True))
    falls = sum(r.fell for r in runs)
    score = evaluate(kick, robot, trials=3, seed=5)
    assert score.mode == "trials" and score.trials == 3 and score.falls == falls
    assert score.trial_mean_m == pytest.approx(mean, abs=1e-12)
    assert score.cop_margin_m is not None and score.cop_margin_m >= MIN_COP_MARGIN_M
    assert score.value == pytest.approx(mean - FALL_PENALTY_M * (falls + score.fell))
    assert abs(score.value - score.distance_m) > 1e-6  # not the nominal run's distance
    nominal = evaluate(kick, robot, trials=3, seed=5, score="nominal")
    assert nominal.value == pytest.approx(score.distance_m - FALL_PENALTY_M * falls)
    assert score.to_json()["trial_mean_m"] == pytest.approx(mean, abs=1e-6)


def test_a_support_foot_on_its_edge_costs_score() -> None:
    flat = Score(valid=True, distance_m=2.0, trials=2, trial_mean_m=1.5, cop_margin_m=0.006)
    rocking = Score(valid=True, distance_m=2.0, trials=2, trial_mean_m=1.5, cop_margin_m=0.0)
    half = Score(valid=True, distance_m=2.0, trials=2, trial_mean_m=1.5, cop_margin_m=0.0025)
    assert flat.value == pytest.approx(1.5)
    assert rocking.value == pytest.approx(1.5 - ROCK_PENALTY_M)
    assert half.value == pytest.approx(1.5 - ROCK_PENALTY_M / 2)


def test_a_walk_kicks_steps_are_plays_from_the_walk(darwin: Robot) -> None:
    """Step 0 is the unperturbed play, step i the randomised ``play --trials --seed`` trial
    i − 1, in whichever process runs the step."""
    kick = load_kick(WALK)
    steps = [
        run_step(CandidateStep(dump_kick(kick), darwin.id, str(darwin.folder.parent), i, 4))
        for i in range(3)
    ]
    nominal = play_trials(kick, darwin, 1, seed=4, randomize=False, jobs=1)[0]
    trials = play_trials(kick, darwin, 2, seed=4, jobs=1)
    assert steps[0].valid and steps[0].distance_m == nominal.distance_m
    assert steps[0].total_time_s == nominal.total_time_s
    for step, r in zip(steps[1:], trials, strict=True):
        assert step.fell == r.fell
        assert step.distance_m == (0.0 if r.fell or r.distance_m is None else r.distance_m)
    score = score_of(steps)
    assert score.trials == 2 and score.trial_mean_m == pytest.approx(
        (steps[1].distance_m + steps[2].distance_m) / 2
    )
    assert score.cop_margin_m is None and score.peak_torque is None  # not measured by play
    assert evaluate(kick, darwin, trials=2, seed=4) == score
