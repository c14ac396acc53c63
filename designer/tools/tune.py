"""Search a stationary kick's strike for distance.

Differential evolution (:func:`scipy.optimize.differential_evolution`) over the kick foot's
wind-up and strike poses (the element before the first ``swing``/``joint_swing`` element, and
that element), the strike's duration and the torso pitch of both. Each candidate kick is
validated (:func:`designer.validate.report.validate_kick`: reach, joint limits and speeds, balance)
and simulated (:func:`designer.sim.run.simulate`): the unperturbed run and ``trials`` seeded
randomised trials (trial ``i`` perturbed as ``kick-designer simulate --randomize --seed`` does).
Its score, in metres, is one of (``score``):

    "nominal":  score = d₀ − FALL_PENALTY_M · falls − rock
    "trials":   score = mean(aᵢ) − FALL_PENALTY_M · falls − rock

where d₀ is the ball's distance in the unperturbed run, aᵢ the ball's travel along the kick's
strike axis in trial i (:func:`designer.motion.strike.strike_axis`: forward for a front kick) less
``ACROSS_WEIGHT`` times its travel across it, so a ball rolling 2 m at 12° off counts
1.96 − 0.5 · 0.42 = 1.75 m (a run that falls counts 0 m), ``falls`` counts the
falls of all those runs, and ``rock = ROCK_PENALTY_M · max(0, 1 − m / MIN_COP_MARGIN_M)`` with
m the unperturbed run's least centre-of-pressure margin in single support
(``cop_margin_min_m``): a kick that rocks its support foot onto an edge (m = 0) costs 0.5 m, one
that keeps 5 mm nothing. Without trials both modes are the nominal score; an invalid kick
scores ``INVALID_SCORE``. ``"trials"`` (the default) rewards a kick that goes far wherever the
ball lies within the randomisation's ±2 cm and ±10°, not one tuned onto the nominal placement.
Every candidate sees the same trials (same seed), so their scores differ only by the kick. The
file's own kick is part of the first population and is returned unchanged when nothing scores
higher.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from scipy.optimize import Bounds, differential_evolution

from ..controllers.stationary import prepare
from ..errors import KickFileError, TuneError
from ..frames import FloatArray
from ..kick.io import Kick, kick_from_dict
from ..kick.model import POSE_FIELDS
from ..motion.strike import first_strike, strike_axis
from ..robot.platform import Robot, load_robot
from ..sim.pool import Executor, ExecutorMap, LocalExecutor
from ..sim.run import SimOptions, simulate
from ..sim.trials import trial_perturbation
from ..validate.report import validate_kick

FALL_PENALTY_M = 0.5
ROCK_PENALTY_M = 0.5
ACROSS_WEIGHT = 0.5
MIN_COP_MARGIN_M = 0.005
INVALID_SCORE = -10.0
_DIGITS = {"m": 5, "deg": 3, "s": 4}
ScoreMode = Literal["nominal", "trials"]
SCORE_MODES: tuple[ScoreMode, ...] = ("nominal", "trials")


@dataclass(frozen=True)
class Knob:
    """One number the search may change: ``elements[element].<body>.<field>``, or the element's
    ``duration`` when ``body`` is None, within ± ``span`` (in the field's ``unit``)."""

    element: int
    body: str | None
    field: str
    unit: str
    span: float

    @property
    def path(self) -> str:
        inner = f"{self.body}.{self.field}" if self.body else self.field
        return f"elements[{self.element}].{inner}"


@dataclass(frozen=True)
class Score:
    """How a candidate did: ``valid`` (validation passed), ``distance_m`` and ``fell`` of the
    unperturbed run, ``falls`` in ``trials`` randomised trials and ``trial_mean_m`` the mean of
    their ball travel along the strike axis less ``ACROSS_WEIGHT`` × the travel across it (m, a
    fallen trial counting 0; None without trials); ``cop_margin_m`` the unperturbed run's least
    centre-of-pressure margin in single support (m; None: never on one foot); ``value`` the
    score (m) by ``mode`` (module docstring)."""

    valid: bool
    distance_m: float = 0.0
    direction_deg: float | None = None
    fell: bool = False
    falls: int = 0
    trials: int = 0
    trial_mean_m: float | None = None
    mode: ScoreMode = "trials"
    cop_margin_m: float | None = None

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
        return {
            "valid": self.valid,
            "score_m": round(self.value, 6),
            "distance_m": round(self.distance_m, 6),
            "direction_deg": None if self.direction_deg is None else round(self.direction_deg, 6),
            "fell": self.fell,
            "falls": self.falls,
            "trials": self.trials,
            "trial_mean_m": None if self.trial_mean_m is None else round(self.trial_mean_m, 6),
            "score": self.mode,
            "cop_margin_m": None if self.cop_margin_m is None else round(self.cop_margin_m, 6),
        }


@dataclass(frozen=True)
class TuneResult:
    """The best kick found (the original when nothing beat it), its score and the original's."""

    kick: Kick
    before: Score
    after: Score
    knobs: tuple[Knob, ...]
    evaluations: int


def strike_element(kick: Kick) -> int:
    """Index of the first ``swing`` or ``joint_swing`` element that has an element before it."""
    index = first_strike(kick)
    if index is not None:
        return index
    raise TuneError(
        f"{kick.robot}/{kick.name}: no element with profile 'swing' or 'joint_swing' after the"
        " first: nothing to tune (the search changes the strike element and the one before it)"
    )


def knobs(
    kick: Kick, span_m: float = 0.01, span_deg: float = 8.0, span_s: float = 0.02
) -> tuple[Knob, ...]:
    """What :func:`tune` changes: the kick foot's pose in the wind-up and the strike element, the
    strike's duration, the torso pitch of both (half the angle span)."""
    strike = strike_element(kick)
    foot = f"{kick.kick_foot}_foot"
    out: list[Knob] = []
    for i in (strike - 1, strike):
        for f in POSE_FIELDS:
            unit, span = ("m", span_m) if f in ("x", "y", "z") else ("deg", span_deg)
            out.append(Knob(i, foot, f, unit, span))
        out.append(Knob(i, "torso", "pitch", "deg", span_deg / 2))
    out.append(Knob(strike, None, "duration", "s", span_s))
    return tuple(out)


def values(kick: Kick, ks: tuple[Knob, ...]) -> FloatArray:
    """The knobs' current values in ``kick``."""
    doc = kick.model_dump()
    return np.array([_get(doc, k) for k in ks])


def with_values(kick: Kick, ks: tuple[Knob, ...], x: FloatArray) -> Kick:
    """``kick`` with the knobs set to ``x`` (rounded to 10 µm, 0.001° and 0.1 ms); raises
    :class:`KickFileError` when a value breaks the kick file's rules (a duration ≤ 0)."""
    doc = kick.model_dump()
    for k, v in zip(ks, x, strict=True):
        element = doc["elements"][k.element]
        target = element[k.body] if k.body else element
        target[k.field] = round(float(v), _DIGITS[k.unit])
    return kick_from_dict(doc)


def _get(doc: dict[str, Any], k: Knob) -> float:
    element = doc["elements"][k.element]
    return float((element[k.body] if k.body else element)[k.field])


def check_score_mode(mode: str) -> ScoreMode:
    """``mode`` if it is a score mode, else :class:`TuneError`."""
    if mode not in SCORE_MODES:
        raise TuneError(f"score {mode!r}: must be one of {', '.join(SCORE_MODES)}")
    return mode


def evaluate(
    kick: Kick, robot: Robot, trials: int = 4, seed: int = 0, score: ScoreMode = "trials"
) -> Score:
    """Validate and simulate ``kick``: the unperturbed run and ``trials`` randomised trials
    (trial ``i`` perturbed as ``kick-designer simulate --randomize --seed`` does), scored by
    ``score`` (module docstring)."""
    axis = np.asarray(strike_axis(kick))
    plan = prepare(robot, kick)
    if not validate_kick(kick, robot, plan.trajectory).ok:
        return Score(valid=False)
    nominal = simulate(kick, robot, plan=plan).result
    falls = 0
    distances: list[float] = []
    for i in range(trials):
        options = SimOptions(perturbation=trial_perturbation(robot, plan, seed, i))
        run = simulate(kick, robot, options, plan=plan).result
        falls += run.fell
        travel = np.subtract(run.ball_end_m, run.ball_start_m)
        along, across = travel @ axis, abs(travel @ (-axis[1], axis[0]))
        distances.append(0.0 if run.fell else float(along - ACROSS_WEIGHT * across))
    return Score(
        valid=True,
        distance_m=nominal.distance_m,
        direction_deg=nominal.direction_deg,
        fell=nominal.fell,
        falls=falls,
        trials=trials,
        trial_mean_m=sum(distances) / trials if trials else None,
        mode=score,
        cop_margin_m=None if nominal.fell else nominal.cop_margin_min_m,
    )


@dataclass(frozen=True)
class _Objective:
    """−score of the kick with the knobs at ``x``; picklable, so scipy can spread it over
    processes (each loads the robot once, by id)."""

    kick: Kick
    knobs: tuple[Knob, ...]
    robot_id: str
    robots_dir: str
    trials: int
    seed: int
    score: ScoreMode = "trials"

    def __call__(self, x: FloatArray) -> float:
        try:
            candidate = with_values(self.kick, self.knobs, x)
        except KickFileError:
            return -INVALID_SCORE
        robot = load_robot(self.robot_id, self.robots_dir)
        return -evaluate(candidate, robot, self.trials, self.seed, self.score).value


def tune(
    kick: Kick,
    robot: Robot,
    iterations: int = 10,
    popsize: int = 5,
    trials: int = 8,
    seed: int = 0,
    spans: tuple[float, float, float] = (0.01, 8.0, 0.02),
    jobs: int | None = 1,
    progress: Callable[[], Any] | None = None,
    executor: Executor | None = None,
    score: ScoreMode = "trials",
) -> TuneResult:
    """Search ``kick`` for distance (see the module docstring). ``iterations`` generations of
    ``popsize`` × 15 candidates; ``spans`` (m, deg, s) bound each knob around its value in
    ``kick``; ``jobs`` candidates at a time on ``executor`` (default: the shared worker pool,
    :mod:`designer.sim.pool`; there ``jobs=1`` evaluates them in this process; None: one per
    worker); ``progress()`` is called after each generation; ``score`` what is maximised
    (``"trials"``: the mean travel over the trials; module docstring). On any executor with
    more than one job at a time the population is updated once per generation (scipy's
    ``deferred``), so the pool and Ray find the same kick for the same seed."""
    if kick.type != "stationary":
        raise TuneError(f"{kick.robot}/{kick.name}: only stationary kicks can be tuned")
    score = check_score_mode(score)
    ks = knobs(kick, *spans)
    x0 = values(kick, ks)
    objective = _Objective(kick, ks, robot.id, str(robot.folder.parent), trials, seed, score)
    before = evaluate(kick, robot, trials, seed, score)

    def generation(*_: Any) -> None:  # returns nothing: never stops early
        if progress is not None:
            progress()

    span = np.array([k.span for k in ks])
    parallel = executor is not None or jobs is None or jobs > 1
    res = differential_evolution(
        objective,
        Bounds(x0 - span, x0 + span),
        x0=x0,
        popsize=popsize,
        maxiter=iterations,
        tol=0.0,
        mutation=(0.4, 0.9),
        recombination=0.7,
        seed=seed,
        polish=False,
        init="latinhypercube",
        workers=ExecutorMap(executor or LocalExecutor(), jobs) if parallel else 1,
        updating="deferred" if parallel else "immediate",
        callback=generation,
    )
    best = with_values(kick, ks, res.x)
    after = evaluate(best, robot, trials, seed, score)
    if after.value <= before.value:
        best, after = kick, before
    return TuneResult(kick=best, before=before, after=after, knobs=ks, evaluations=int(res.nfev))
