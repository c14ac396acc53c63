"""Search a stationary kick's strike for distance by differential evolution (``--sampler de``).

:func:`scipy.optimize.differential_evolution` over the default knobs of the kick
(:func:`designer.tools.knobs.element_knobs`: the kick foot's wind-up and strike poses, the
strike's duration and the torso pitch of both). Each candidate kick is validated and simulated
and scored as :mod:`designer.tools.candidate` says (``"trials"``, the default, rewards a kick
that goes far wherever the ball lies within the randomisation's ±2 cm and ±10°, not one tuned
onto the nominal placement). Every candidate sees the same trials (same seed), so their scores
differ only by the kick. The file's own kick is part of the first population and is returned
unchanged when nothing scores higher. The Optuna samplers (persistent studies, many objectives,
every kick type) are in :mod:`designer.tools.study`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import Bounds, differential_evolution

from ..controllers.stationary import Plan
from ..errors import KickFileError, TuneError
from ..frames import FloatArray
from ..kick.io import Kick
from ..robot.platform import Robot, load_robot
from ..sim.pool import Executor, ExecutorMap, LocalExecutor
from .candidate import (
    INVALID_SCORE,
    Score,
    ScoreMode,
    check_score_mode,
    evaluate,
)
from .knobs import Knob, element_knobs, values, with_values


@dataclass(frozen=True)
class TuneResult:
    """The best kick found (the original when nothing beat it), its score and the original's."""

    kick: Kick
    before: Score
    after: Score
    knobs: tuple[Knob, ...]
    evaluations: int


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
    plan: Plan | None = None,
) -> TuneResult:
    """Search ``kick`` for distance (see the module docstring). ``iterations`` generations of
    ``popsize`` × 15 candidates; ``spans`` (m, deg, s) bound each knob around its value in
    ``kick``; ``jobs`` candidates at a time on ``executor`` (default: the shared worker pool,
    :mod:`designer.sim.pool`; there ``jobs=1`` evaluates them in this process; None: one per
    worker); ``progress()`` is called after each generation; ``score`` what is maximised;
    ``plan`` the kick's prepared plan when the caller has one (its trajectory is not generated
    again). On any executor with more than one job at a time the population is updated once per
    generation (scipy's ``deferred``), so the pool and Ray find the same kick for the same
    seed."""
    if kick.type != "stationary":
        raise TuneError(
            f"{kick.robot}/{kick.name}: --sampler de tunes stationary kicks only (the Optuna"
            " samplers tune every type)"
        )
    score = check_score_mode(score)
    ks = element_knobs(kick, *spans)
    x0 = values(kick, ks)
    objective = _Objective(kick, ks, robot.id, str(robot.folder.parent), trials, seed, score)
    before = evaluate(kick, robot, trials, seed, score, plan=plan)

    def generation(*_: Any) -> None:  # returns nothing: never stops early
        if progress is not None:
            progress()

    parallel = executor is not None or jobs is None or jobs > 1
    res = differential_evolution(
        objective,
        Bounds(np.array([k.low for k in ks]), np.array([k.high for k in ks])),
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
