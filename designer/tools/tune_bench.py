"""``kick-designer bench --only tune``: the samplers of ``tune`` on the same budget.

Differential evolution (``--sampler de``, one candidate per knob per generation) sets the budget:
its candidate count for ``candidates`` (rounded to whole generations); TPE, CMA-ES and NSGA-II
(Optuna studies in a temporary SQLite storage, pruning on, batches of
:data:`designer.tools.study.DEFAULT_BATCH`) then evaluate as many candidates of the same knobs
with the same trials. Each sampler's figure is its best candidate's score (m), with the wall
time and, for the studies, the simulations pruning saved. Serial, in this process.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import optuna

from ..kick.io import load_kick
from ..robot.platform import load_robot
from .knobs import element_knobs
from .objectives import parse_objectives
from .study import DEFAULT_BATCH, StudySpec, open_storage, open_study, run_study, storage_url
from .tune import tune

KICK = Path(__file__).resolve().parents[2] / "kicks" / "darwin_op" / "front_right.json"
KNOBS_PER_GENERATION = 15
"""Candidates of one differential-evolution generation at ``popsize`` 1 (one per knob)."""


def bench_tune(
    robots: str | None = None, trials: int = 2, candidates: int = 30, seed: int = 0
) -> dict[str, float]:
    """Best score (m) and wall time (s) of each sampler on the shipped darwin_op front_right
    with ``trials`` randomised trials per candidate and about ``candidates`` candidates."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    robot = load_robot("darwin_op", robots)
    kick = load_kick(KICK)
    iterations = max(1, round(candidates / KNOBS_PER_GENERATION) - 1)
    t0 = time.perf_counter()
    de = tune(kick, robot, iterations=iterations, popsize=1, trials=trials, seed=seed)
    out = {
        "tune_candidates": float(de.evaluations),
        "tune_trials": float(trials),
        "tune_de_best_score_m": de.after.value,
        "tune_de_s": time.perf_counter() - t0,
    }
    spec = StudySpec(
        kick, element_knobs(kick), parse_objectives("score", kick.type), trials, "trials", seed
    )
    with tempfile.TemporaryDirectory() as tmp:
        storage = open_storage(storage_url(str(Path(tmp) / "bench.db"), Path(tmp)))
        for sampler in ("tpe", "cmaes", "nsga2"):
            t0 = time.perf_counter()
            study = open_study(storage, sampler, spec, sampler, seed, batch=DEFAULT_BATCH)
            counts = run_study(study, storage, robot, de.evaluations, batch=DEFAULT_BATCH)
            out[f"tune_{sampler}_best_score_m"] = study.best_value
            out[f"tune_{sampler}_s"] = time.perf_counter() - t0
            out[f"tune_{sampler}_pruned"] = float(counts.pruned)
            out[f"tune_{sampler}_simulations_saved"] = float(counts.saved)
    return {k: round(v, 4) for k, v in out.items()}
