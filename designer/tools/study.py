"""Kick searches as Optuna studies that persist, resume, prune and share a storage.

A study (:func:`open_study`) keeps every candidate of one kick's search: its knob values
(Optuna's params, named by the knobs' paths), its objectives' values, its figures (the user
attribute ``result``: :func:`result_of`), whether it is valid (Optuna's constraint ``invalid``)
and its trials as steps (intermediate values, :mod:`designer.tools.candidate`). The study's own
attributes hold the kick searched, the knobs, the objectives, the trials per candidate and the
score mode; a run on an existing study must ask the same (:class:`StudySpec`). The storage is
any SQLAlchemy URL (default: a SQLite file :data:`STUDIES_FILE` beside the kick library);
workers on several machines share one study through it, each a :func:`run_study`.

:func:`run_study` asks ``batch`` candidates of the sampler at a time and runs their steps
together (step ``k`` of every candidate still running, on the executor: the local pool or
Ray), so the candidates asked, and the study, depend only on the seed and the batch, not on
where the steps run. With one objective a candidate whose intermediate score (the steps so far)
lies in the bottom quarter of the finished candidates' at the same step stops there (Optuna's
:class:`~optuna.pruners.PercentilePruner`); the steps it did not run are the simulations pruning
saved. A running candidate's heartbeat is recorded every :data:`HEARTBEAT_S` seconds; one whose
process died (``kill -9``) is failed after :data:`GRACE_S` s by the next run and asked again
(:class:`~optuna.storages.RetryFailedTrialCallback`), so a study resumes where it stopped.
"""

from __future__ import annotations

import json
import threading
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import optuna
from optuna.trial import FrozenTrial, Trial, TrialState

from ..errors import KickFileError, TuneError
from ..kick.io import Kick, dump_kick, parse_kick
from ..robot.platform import Robot
from ..sim.pool import Executor, LocalExecutor
from .candidate import CandidateStep, Score, ScoreMode, StepFigures, run_step, score_of
from .knobs import Knob, values, with_values
from .objectives import OBJECTIVES, Objective, Pick, pick_point, worst

STUDIES_FILE = ".studies.db"
"""The default storage: this SQLite file in the kick library's folder."""
HEARTBEAT_S = 2
"""How often a running candidate's heartbeat is recorded (s)."""
GRACE_S = 10
"""A candidate without a heartbeat for this long is failed and asked again (s)."""
SAMPLERS = ("tpe", "cmaes", "nsga2", "de")
PRUNE_PERCENTILE = 75.0
"""Optuna's percentile kept: a candidate in the bottom quarter at a step is pruned."""
PRUNE_STARTUP = 5
"""Finished candidates (with figures at the step) before pruning starts."""
DEFAULT_BATCH = 8


def storage_url(storage: str | None, kicks_dir: Path) -> str:
    """The SQLAlchemy URL of ``storage``: a URL as given, a path as a SQLite file, None as
    ``kicks_dir``/:data:`STUDIES_FILE`."""
    if storage and "://" in storage:
        return storage
    path = Path(storage) if storage else kicks_dir / STUDIES_FILE
    return f"sqlite:///{path.resolve()}"


@contextmanager
def _quiet() -> Iterator[None]:
    """Optuna's warnings off: heartbeats, retries and constraints are "experimental", and a
    heartbeat outside ``Study.optimize`` (our ask-and-tell loop records its own) is warned of."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        warnings.filterwarnings("ignore", message="Heartbeat of storage", category=UserWarning)
        warnings.filterwarnings("ignore", message="Constraints have been set", category=UserWarning)
        yield


def open_storage(url: str) -> optuna.storages.RDBStorage:
    """The storage at ``url`` with heartbeats (:data:`HEARTBEAT_S`, :data:`GRACE_S`) and stale
    candidates asked again; :class:`TuneError` when it cannot be opened."""
    kwargs: dict[str, Any] = {}
    if url.startswith("sqlite:"):
        kwargs = {"connect_args": {"timeout": 60}}  # another process may hold the write lock
    with _quiet():
        try:
            storage = optuna.storages.RDBStorage(
                url,
                engine_kwargs=kwargs,
                heartbeat_interval=HEARTBEAT_S,
                grace_period=GRACE_S,
                heartbeat_stale_trial_callback=optuna.storages.RetryHeartbeatStaleTrialCallback(
                    max_retry=3
                ),
            )
        except Exception as exc:  # SQLAlchemy's errors: a bad URL, a missing driver, no server
            raise TuneError(f"--storage {url}: cannot open it: {exc}") from None
    if url.startswith("sqlite:"):  # write-ahead log: readers do not wait for a writer
        with storage.engine.connect() as conn:
            conn.exec_driver_sql("PRAGMA journal_mode=WAL")
    return storage


@dataclass(frozen=True)
class StudySpec:
    """What a study searches: ``kick`` over ``knobs`` for ``objectives``, each candidate with
    ``trials`` randomised trials, its score by ``score``."""

    kick: Kick
    knobs: tuple[Knob, ...]
    objectives: tuple[Objective, ...]
    trials: int
    score: ScoreMode
    trial_seed: int = 0

    def attrs(self) -> dict[str, Any]:
        """The study's user attributes that say what it searches."""
        return {
            "kick": dump_kick(self.kick),
            "knobs": [k.to_json() for k in self.knobs],
            "objectives": [o.name for o in self.objectives],
            "trials": self.trials,
            "score": self.score,
            "trial_seed": self.trial_seed,
        }


def spec_of(study: optuna.Study) -> StudySpec:
    """The :class:`StudySpec` a study was made with (its user attributes)."""
    a = study.user_attrs
    if "kick" not in a:
        raise TuneError(f"study {study.study_name!r}: not a kick-designer study (no kick)")
    return StudySpec(
        kick=parse_kick(a["kick"]),
        knobs=tuple(Knob(**k) for k in a["knobs"]),
        objectives=tuple(OBJECTIVES[n] for n in a["objectives"]),
        trials=int(a["trials"]),
        score=a["score"],
        trial_seed=int(a.get("trial_seed", 0)),
    )


def make_sampler(name: str, seed: int, spec: StudySpec, batch: int) -> optuna.samplers.BaseSampler:
    """The Optuna sampler ``name`` (:data:`SAMPLERS` less ``de``) seeded with ``seed``."""
    with _quiet():
        if name == "tpe":
            return optuna.samplers.TPESampler(seed=seed, multivariate=True)
        if name == "nsga2":
            return optuna.samplers.NSGAIISampler(seed=seed, population_size=max(4, batch))
        if name == "cmaes":
            if len(spec.objectives) > 1:
                raise TuneError("--sampler cmaes: optimises one objective (nsga2 or tpe: many)")
            return optuna.samplers.CmaEsSampler(seed=seed)  # from the ranges' centre
    raise TuneError(f"--sampler {name!r}: must be one of {', '.join(SAMPLERS)}")


def _pruner(prune: bool, spec: StudySpec) -> optuna.pruners.BasePruner:
    if not prune or len(spec.objectives) > 1:  # Optuna prunes single-objective studies only
        return optuna.pruners.NopPruner()
    return optuna.pruners.PercentilePruner(
        PRUNE_PERCENTILE, n_startup_trials=PRUNE_STARTUP, n_min_trials=PRUNE_STARTUP
    )


def sampler_seed(seed: int, held: int) -> int:
    """The sampler's seed for a run with ``--seed`` ``seed`` on a study holding ``held``
    candidates: numpy's :class:`~numpy.random.SeedSequence` of both, so two workers with other
    seeds never draw alike (``seed + held`` would: 1 + 2 = 2 + 1)."""
    return int(np.random.SeedSequence([seed, held]).generate_state(1)[0])


def open_study(
    storage: optuna.storages.BaseStorage,
    name: str,
    spec: StudySpec,
    sampler: str = "tpe",
    seed: int = 0,
    prune: bool = True,
    batch: int = DEFAULT_BATCH,
) -> optuna.Study:
    """The study ``name`` in ``storage``, made for ``spec`` when new (the kick's own knob values
    its first candidate), else checked to search what ``spec`` says; its sampler seeded with
    :func:`sampler_seed` of ``seed`` and the candidates it holds (a resumed study does not ask
    the same again). The randomised trials' seed is that of the run that made the study
    (``spec.trial_seed``)."""
    directions = [o.sense for o in spec.objectives]
    study = optuna.create_study(
        storage=storage, study_name=name, directions=directions, load_if_exists=True
    )
    if not study.user_attrs:
        for key, value in spec.attrs().items():
            study.set_user_attr(key, value)
        with _quiet():  # the objectives' names, as optuna-dashboard shows them
            study.set_metric_names([o.name for o in spec.objectives])
        x0 = values(spec.kick, spec.knobs)
        if all(k.low <= v <= k.high for k, v in zip(spec.knobs, x0, strict=True)):
            params = {k.path: float(v) for k, v in zip(spec.knobs, x0, strict=True)}
            study.enqueue_trial(params, skip_if_exists=True)
    _check_same(study, spec)
    study.sampler = make_sampler(sampler, sampler_seed(seed, len(study.trials)), spec, batch)
    study.pruner = _pruner(prune, spec)
    return study


def _check_same(study: optuna.Study, spec: StudySpec) -> None:
    had, asked = study.user_attrs, spec.attrs()
    for key in ("kick", "knobs", "objectives", "trials", "score"):
        if had.get(key) != asked[key]:
            shown = "the kick file" if key == "kick" else f"{key} {json.dumps(asked[key])}"
            raise TuneError(
                f"study {study.study_name!r} searches {key} {json.dumps(had.get(key))[:200]}:"
                f" this run asks {shown[:200]} (resume with the same, or name another --study)"
            )


@dataclass
class RunCounts:
    """What one :func:`run_study` did: candidates finished (``complete``, ``pruned``,
    ``invalid``), simulations run and those pruning saved."""

    complete: int = 0
    pruned: int = 0
    invalid: int = 0
    simulations: int = 0
    saved: int = 0

    def to_json(self) -> dict[str, int]:
        return {
            "complete": self.complete,
            "pruned": self.pruned,
            "invalid": self.invalid,
            "simulations": self.simulations,
            "simulations_saved": self.saved,
        }


@contextmanager
def _heartbeats(storage: optuna.storages.RDBStorage, ids: set[int]) -> Iterator[None]:
    """Record the heartbeat of the candidates ``ids`` (a live set) every :data:`HEARTBEAT_S` s."""
    stop = threading.Event()

    def beat() -> None:
        while not stop.wait(HEARTBEAT_S):
            for trial_id in list(ids):
                storage.record_heartbeat(trial_id)

    thread = threading.Thread(target=beat, name="study heartbeat", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


@dataclass
class _Candidate:
    trial: Trial
    kick_json: str
    steps: list[StepFigures]


def _ask(
    study: optuna.Study,
    storage: optuna.storages.RDBStorage,
    spec: StudySpec,
    counts: RunCounts,
) -> _Candidate | None:
    """One candidate of the sampler, its first heartbeat recorded at once (a trial that never
    had one is never found stale); None (told invalid) when its kick breaks the file's rules."""
    with _quiet():
        trial = study.ask()
    storage.record_heartbeat(trial._trial_id)
    x = [trial.suggest_float(k.path, k.low, k.high) for k in spec.knobs]
    try:
        kick = with_values(spec.kick, spec.knobs, x)
    except KickFileError as exc:
        _tell_invalid(study, trial, spec, str(exc), counts)
        return None
    return _Candidate(trial, dump_kick(kick), [])


def _tell_invalid(
    study: optuna.Study, trial: Trial, spec: StudySpec, problem: str, counts: RunCounts
) -> None:
    """Tell ``trial`` complete but invalid: infeasible (Optuna's constraint ``invalid`` > 0),
    every objective at its :func:`~designer.tools.objectives.worst`, its first ``problem``
    kept."""
    figures = {n: worst(n, spec.trials) for n, o in OBJECTIVES.items() if spec.kick.type in o.types}
    score = Score(valid=False, mode=spec.score)
    _set_result(trial, score, figures, 0, problem[:500])
    with _quiet():
        study.tell(trial, [figures[o.name] for o in spec.objectives])
    counts.invalid += 1


def _step_done(study: optuna.Study, spec: StudySpec, c: _Candidate, counts: RunCounts) -> bool:
    """Take ``c``'s latest step: True while it goes on; an invalid one is told so
    (:func:`_tell_invalid`), one the pruner stops is told pruned."""
    last, step = c.steps[-1], len(c.steps) - 1
    if not last.valid:
        _tell_invalid(study, c.trial, spec, last.problem or "invalid", counts)
        return False
    counts.simulations += 1
    if len(spec.objectives) == 1 and not isinstance(study.pruner, optuna.pruners.NopPruner):
        c.trial.report(spec.objectives[0].figure(score_of(c.steps, spec.score)), step)
        if step < spec.trials and c.trial.should_prune():
            _record(c, spec)
            with _quiet():
                study.tell(c.trial, state=TrialState.PRUNED)
            counts.pruned += 1
            counts.saved += spec.trials - step
            return False
    return True


def _record(c: _Candidate, spec: StudySpec) -> list[float]:
    """Set ``c``'s figures as user attributes; its objectives' values."""
    score = score_of(c.steps, spec.score)
    figures = {n: o.figure(score) for n, o in OBJECTIVES.items() if spec.kick.type in o.types}
    _set_result(c.trial, score, figures, len(c.steps))
    return [o.figure(score) for o in spec.objectives]


def _set_result(
    trial: Trial,
    score: Score,
    figures: dict[str, float],
    simulations: int,
    problem: str | None = None,
) -> None:
    """``trial``'s user attribute ``result`` (one write): ``valid``, ``problem``, ``figures``
    (:meth:`Score.to_json`), ``objectives`` (every objective's value), ``simulations`` run; and
    its constraint ``invalid`` (≤ 0: valid)."""
    trial.set_user_attr(
        "result",
        {
            "valid": score.valid,
            "problem": problem,
            "figures": score.to_json(),
            "objectives": figures,
            "simulations": simulations,
        },
    )
    with _quiet():
        trial.set_constraint("invalid", -1.0 if score.valid else 1.0)


def result_of(trial: FrozenTrial) -> dict[str, Any]:
    """A finished candidate's ``result`` (:func:`_set_result`); empty for one never finished."""
    return dict(trial.user_attrs.get("result") or {})


def _run_batch(
    study: optuna.Study,
    storage: optuna.storages.RDBStorage,
    spec: StudySpec,
    robot: Robot,
    n: int,
    run: Callable[[list[CandidateStep]], list[StepFigures]],
    ids: set[int],
    counts: RunCounts,
) -> None:
    """Ask ``n`` candidates and run them step by step to the end or their pruning."""
    seed = spec.trial_seed
    asked = [_ask(study, storage, spec, counts) for _ in range(n)]
    alive = [c for c in asked if c is not None]
    ids.update(c.trial._trial_id for c in alive)
    try:
        for step in range(spec.trials + 1):
            if not alive:
                break
            specs = [
                CandidateStep(c.kick_json, robot.id, str(robot.folder.parent), step, seed)
                for c in alive
            ]
            for c, fig in zip(alive, run(specs), strict=True):
                c.steps.append(fig)
            alive = [c for c in alive if _step_done(study, spec, c, counts)]
        for c in alive:
            values = _record(c, spec)
            with _quiet():
                study.tell(c.trial, values)
            counts.complete += 1
        alive = []
    finally:
        for c in alive:  # interrupted: no candidate is left running
            study.tell(c.trial, state=TrialState.FAIL, skip_if_finished=True)
        ids.clear()


def run_study(
    study: optuna.Study,
    storage: optuna.storages.RDBStorage,
    robot: Robot,
    candidates: int,
    batch: int = DEFAULT_BATCH,
    executor: Executor | None = None,
    jobs: int | None = 1,
    progress: Callable[[int], Any] | None = None,
    cancel: threading.Event | None = None,
) -> RunCounts:
    """Evaluate ``candidates`` more candidates of ``study`` (module docstring), ``batch`` at a
    time, their steps on ``executor`` (default the local pool; ``jobs`` at a time, 1: in this
    process); ``progress(k)`` as ``k`` candidates finish. Every trial of every candidate uses
    the study's trial seed (the same trials for all: their scores differ only by the kick)."""
    spec = spec_of(study)
    with _quiet():
        optuna.storages.fail_stale_trials(study)
    where = executor or LocalExecutor()
    counts = RunCounts()
    ids: set[int] = set()

    def run(specs: list[CandidateStep]) -> list[StepFigures]:
        return where.map(run_step, specs, jobs=jobs, cancel=cancel, what="candidate runs")

    with _heartbeats(storage, ids):
        done = 0
        while done < candidates:
            n = min(batch, candidates - done)
            before = counts.complete + counts.pruned + counts.invalid
            _run_batch(study, storage, spec, robot, n, run, ids, counts)
            done += n
            if progress is not None:
                progress(counts.complete + counts.pruned + counts.invalid - before)
    return counts


def finished(study: optuna.Study) -> list[FrozenTrial]:
    """The study's finished candidates: complete or pruned."""
    return study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED))


def pareto(study: optuna.Study) -> list[FrozenTrial]:
    """The non-dominated valid candidates (one objective: the best), by number."""
    if not study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)):
        return []
    with _quiet():
        front = study.best_trials
    return sorted((t for t in front if result_of(t).get("valid")), key=lambda t: t.number)


def summary(study: optuna.Study) -> dict[str, Any]:
    """``tune --show``'s document: ``study``, ``candidates`` (finished), ``objectives``,
    ``pareto`` (each point's candidate number, objective values, figures and knob values) and
    the counts of complete, pruned and invalid candidates and of simulations run and saved."""
    spec = spec_of(study)
    trials = study.get_trials(deepcopy=False)
    by = {s: sum(t.state == s for t in trials) for s in TrialState}
    invalid = sum(result_of(t).get("valid") is False for t in trials)
    done = finished(study)
    sims = sum(int(result_of(t).get("simulations", 0)) for t in done)
    saved = sum(
        spec.trials + 1 - int(result_of(t).get("simulations", 0))
        for t in done
        if t.state == TrialState.PRUNED
    )
    names = [o.name for o in spec.objectives]
    return {
        "study": study.study_name,
        "kick": f"{spec.kick.robot}/{spec.kick.name}",
        "type": spec.kick.type,
        "candidates": len(done),
        "complete": by[TrialState.COMPLETE] - invalid,
        "pruned": by[TrialState.PRUNED],
        "invalid": invalid,
        "failed": by[TrialState.FAIL],
        "running": by[TrialState.RUNNING] + by[TrialState.WAITING],
        "objectives": [{"name": o.name, "sense": o.sense} for o in spec.objectives],
        "trials": spec.trials,
        "simulations": sims,
        "simulations_saved": saved,
        "pareto": [
            {
                "candidate": t.number,
                "values": dict(zip(names, t.values, strict=True)),
                "figures": result_of(t).get("figures"),
                "knobs": t.params,
            }
            for t in pareto(study)
        ],
    }


def pick_trial(study: optuna.Study, pick: Pick | None = None) -> FrozenTrial:
    """The Pareto point ``pick`` chooses (default: the best of the first objective);
    :class:`TuneError` when the study has none or none meets the pick's bounds."""
    spec = spec_of(study)
    front = pareto(study)
    if not front:
        raise TuneError(f"study {study.study_name!r}: no complete candidate yet")
    first = spec.objectives[0]
    pick = pick or Pick((), ((first.name, "max" if first.sense == "maximize" else "min"),))
    points = [result_of(t)["objectives"] for t in front]
    index = pick_point(points, pick)
    if index is None:
        raise TuneError(
            f"study {study.study_name!r}: no point of its Pareto front ({len(front)}) meets"
            f" {', '.join(f'{n}{op}{v:g}' for n, op, v in pick.bounds)}"
        )
    return front[index]


def trial_kick(study: optuna.Study, trial: FrozenTrial) -> Kick:
    """The kick of candidate ``trial`` of ``study``."""
    spec = spec_of(study)
    return with_values(spec.kick, spec.knobs, [trial.params[k.path] for k in spec.knobs])


def list_studies(storage: optuna.storages.BaseStorage) -> list[dict[str, Any]]:
    """Every study of ``storage``: its name, kick, objectives and finished candidates."""
    out = []
    for s in optuna.get_all_study_summaries(storage, include_best_trial=False):
        study = optuna.load_study(study_name=s.study_name, storage=storage)
        a = study.user_attrs
        kick = parse_kick(a["kick"]) if "kick" in a else None
        out.append(
            {
                "study": s.study_name,
                "kick": f"{kick.robot}/{kick.name}" if kick else None,
                "objectives": a.get("objectives", []),
                "candidates": len(finished(study)),
            }
        )
    return out
