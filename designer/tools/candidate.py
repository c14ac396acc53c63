"""One candidate kick of a search, run step by step, and its score.

A candidate's steps: step 0 validates it (:func:`designer.validate.report.validate_kick`: reach,
joint limits and speeds, balance) and runs it unperturbed; step ``i ≥ 1`` runs randomised trial
``i − 1``. A stationary kick is simulated on its own (:func:`designer.sim.run.simulate`, trial
``i`` perturbed as ``kick-designer simulate --randomize --seed`` does); a walk-kick or a preview
kick is played from the walk (:func:`designer.sim.play.play`, trial ``i`` as ``kick-designer play
--randomize --seed``). Each step is a pure function of its :class:`CandidateStep`, so it runs in
any process (the pool, Ray) with the same figures. Its score, in metres, is one of (``score``):

    "nominal":  score = d₀ − FALL_PENALTY_M · falls − rock
    "trials":   score = mean(aᵢ) − FALL_PENALTY_M · falls − rock

where d₀ is the ball's distance in the unperturbed run, aᵢ the ball's travel in trial i (a
stationary kick: along its strike axis, :func:`designer.motion.strike.strike_axis`, forward for
a front kick, less ``ACROSS_WEIGHT`` times its travel across it, so a ball rolling 2 m at 12° off
counts 1.96 − 0.5 · 0.42 = 1.75 m; a played kick: its distance), a run that falls counting 0 m,
``falls`` the falls of all those runs, and ``rock = ROCK_PENALTY_M · max(0, 1 − m /
MIN_COP_MARGIN_M)`` with m the unperturbed run's least centre-of-pressure margin in single
support (``cop_margin_min_m``, stationary kicks): a kick that rocks its support foot onto an
edge (m = 0) costs 0.5 m, one that keeps 5 mm nothing. Without trials both modes are the
nominal score; an invalid kick scores ``INVALID_SCORE``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..controllers.stationary import Plan, prepare
from ..errors import TuneError
from ..kick.io import Kick, dump_kick, parse_kick
from ..motion.strike import strike_axis
from ..robot.platform import Robot, load_robot
from ..sim.play import PlaySpec, check_play_kick, run_play_trial
from ..sim.run import SimOptions, simulate
from ..sim.trials import cached_plan, trial_perturbation
from ..validate.report import validate_kick

FALL_PENALTY_M = 0.5
ROCK_PENALTY_M = 0.5
ACROSS_WEIGHT = 0.5
MIN_COP_MARGIN_M = 0.005
INVALID_SCORE = -10.0
PLAY_APPROACH_M = 0.5
"""The walk's start distance to the ball when a played kick is judged (m, ``play``'s default)."""
ScoreMode = Literal["nominal", "trials"]
SCORE_MODES: tuple[ScoreMode, ...] = ("nominal", "trials")


def check_score_mode(mode: str) -> ScoreMode:
    """``mode`` if it is a score mode, else :class:`TuneError`."""
    if mode not in SCORE_MODES:
        raise TuneError(f"score {mode!r}: must be one of {', '.join(SCORE_MODES)}")
    return mode


@dataclass(frozen=True)
class StepFigures:
    """What one step measured: ``valid`` (step 0: validation passed; ``problem`` the first
    error), ``distance_m`` (step 0: the ball's distance; a trial: its travel as scored, module
    docstring), ``fell``; and for step 0 ``direction_deg``, ``cop_margin_m`` (m, stationary),
    ``total_time_s`` (s, the ball's stop after the first command), ``peak_torque`` (peak servo
    torque over stall, stationary)."""

    valid: bool
    distance_m: float = 0.0
    fell: bool = False
    direction_deg: float | None = None
    cop_margin_m: float | None = None
    total_time_s: float | None = None
    peak_torque: float | None = None
    problem: str | None = None


@dataclass(frozen=True)
class Score:
    """How a candidate did: ``valid`` (validation passed), ``distance_m`` and ``fell`` of the
    unperturbed run, ``falls`` in ``trials`` randomised trials and ``trial_mean_m`` the mean of
    their travel (m, a fallen trial counting 0; None without trials); ``cop_margin_m`` the
    unperturbed run's least centre-of-pressure margin in single support (m; None: never on one
    foot, or a played kick); ``total_time_s`` (s) and ``peak_torque`` (× stall) of the
    unperturbed run; ``value`` the score (m) by ``mode`` (module docstring)."""

    valid: bool
    distance_m: float = 0.0
    direction_deg: float | None = None
    fell: bool = False
    falls: int = 0
    trials: int = 0
    trial_mean_m: float | None = None
    mode: ScoreMode = "trials"
    cop_margin_m: float | None = None
    total_time_s: float | None = None
    peak_torque: float | None = None

    @property
    def value(self) -> float:
        if not self.valid:
            return INVALID_SCORE
        penalty = FALL_PENALTY_M * (self.falls + int(self.fell))
        if self.cop_margin_m is not None:
            penalty += ROCK_PENALTY_M * max(0.0, 1.0 - self.cop_margin_m / MIN_COP_MARGIN_M)
        if self.mode == "trials" and self.trial_mean_m is not None:
            return self.trial_mean_m - penalty
        return (0.0 if self.fell else self.distance_m) - penalty

    def to_json(self) -> dict[str, Any]:
        def num(x: float | None) -> float | None:
            return None if x is None else round(x, 6)

        return {
            "valid": self.valid,
            "score_m": round(self.value, 6),
            "distance_m": round(self.distance_m, 6),
            "direction_deg": num(self.direction_deg),
            "fell": self.fell,
            "falls": self.falls,
            "trials": self.trials,
            "trial_mean_m": num(self.trial_mean_m),
            "score": self.mode,
            "cop_margin_m": num(self.cop_margin_m),
            "total_time_s": num(self.total_time_s),
            "peak_torque": num(self.peak_torque),
        }


def score_of(steps: list[StepFigures], mode: ScoreMode = "trials") -> Score:
    """The score of a candidate's first ``len(steps)`` steps (step 0 first): the trials so far."""
    nominal, trials = steps[0], steps[1:]
    if not nominal.valid:
        return Score(valid=False, mode=mode)
    return Score(
        valid=True,
        distance_m=nominal.distance_m,
        direction_deg=nominal.direction_deg,
        fell=nominal.fell,
        falls=sum(s.fell for s in trials),
        trials=len(trials),
        trial_mean_m=sum(s.distance_m for s in trials) / len(trials) if trials else None,
        mode=mode,
        cop_margin_m=None if nominal.fell else nominal.cop_margin_m,
        total_time_s=nominal.total_time_s,
        peak_torque=nominal.peak_torque,
    )


def stationary_step(kick: Kick, robot: Robot, plan: Plan, step: int, seed: int) -> StepFigures:
    """Step ``step`` of the stationary ``kick`` with its prepared ``plan`` (module docstring)."""
    if step == 0:
        report = validate_kick(kick, robot, plan.trajectory)
        if not report.ok:
            return StepFigures(valid=False, problem=report.errors[0].message)
        r = simulate(kick, robot, plan=plan).result
        return StepFigures(
            valid=True,
            distance_m=r.distance_m,
            fell=r.fell,
            direction_deg=r.direction_deg,
            cop_margin_m=r.cop_margin_min_m,
            total_time_s=r.total_time_s,
            peak_torque=r.max_torque_ratio,
        )
    axis = np.asarray(strike_axis(kick))
    options = SimOptions(perturbation=trial_perturbation(robot, plan, seed, step - 1))
    run = simulate(kick, robot, options, plan=plan).result
    travel = np.subtract(run.ball_end_m, run.ball_start_m)
    along, across = travel @ axis, abs(travel @ (-axis[1], axis[0]))
    return StepFigures(
        valid=True,
        distance_m=0.0 if run.fell else float(along - ACROSS_WEIGHT * across),
        fell=run.fell,
    )


def played_step(kick: Kick, robot: Robot, step: int, seed: int) -> StepFigures:
    """Step ``step`` of the walk-kick or preview ``kick``, played from the walk (module
    docstring)."""
    kick_json = dump_kick(kick)
    if step == 0:
        check_play_kick(kick, robot)
        report = validate_kick(kick, robot)
        if not report.ok:
            return StepFigures(valid=False, problem=report.errors[0].message)
    spec = PlaySpec(
        kick_json,
        robot.id,
        str(robot.folder.parent),
        PLAY_APPROACH_M,
        seed,
        max(0, step - 1),
        randomize=step > 0,
    )
    r = run_play_trial(spec)
    distance = 0.0 if r.fell or r.distance_m is None else r.distance_m
    return StepFigures(
        valid=True,
        distance_m=distance,
        fell=r.fell,
        direction_deg=r.direction_deg,
        total_time_s=r.total_time_s,
    )


@dataclass(frozen=True)
class CandidateStep:
    """Everything a worker needs to run step ``step`` of a candidate (picklable)."""

    kick_json: str
    robot_id: str
    robots_dir: str
    step: int
    seed: int


def run_step(spec: CandidateStep) -> StepFigures:
    """One step of a candidate (in whichever process); the stationary kick's prepared plan is
    cached per worker (:func:`designer.sim.trials.cached_plan`)."""
    robot = load_robot(spec.robot_id, spec.robots_dir)
    kick = parse_kick(spec.kick_json)
    if kick.type == "stationary":
        plan = cached_plan(robot, spec.kick_json)
        return stationary_step(kick, robot, plan, spec.step, spec.seed)
    return played_step(kick, robot, spec.step, spec.seed)


def evaluate(
    kick: Kick,
    robot: Robot,
    trials: int = 4,
    seed: int = 0,
    score: ScoreMode = "trials",
    plan: Plan | None = None,
) -> Score:
    """All ``trials + 1`` steps of ``kick`` in this process, scored by ``score`` (module
    docstring); ``plan`` reuses a stationary kick's prepared plan (its trajectory generated
    once). An invalid kick stops after step 0."""
    score = check_score_mode(score)
    if kick.type == "stationary":
        plan = plan or prepare(robot, kick)
        first = stationary_step(kick, robot, plan, 0, seed)
        rest = range(1, trials + 1) if first.valid else range(0)
        steps = [first, *(stationary_step(kick, robot, plan, i, seed) for i in rest)]
    else:
        first = played_step(kick, robot, 0, seed)
        rest = range(1, trials + 1) if first.valid else range(0)
        steps = [first, *(played_step(kick, robot, i, seed) for i in rest)]
    return score_of(steps, score)
