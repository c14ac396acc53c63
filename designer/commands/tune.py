"""``kick-designer tune FILE [--study NAME] [-o OUT]``: search a kick for distance (and more) in
simulation as an Optuna study that persists; ``tune --list``, ``--show NAME``, ``--best NAME -o
OUT`` read studies back, ``tune --knobs FILE`` lists what a search may change."""

from __future__ import annotations

import argparse
import json
from typing import Any

from ..kick.io import dump_kick
from .common import (
    OUTPUT_HELP,
    add_ray,
    check_output,
    executor_of,
    fail,
    load_validated,
    write_output,
)
from .simulate import add_force

NAME = "tune"
HELP = (
    "search a kick's knobs (a stationary or preview kick's wind-up and strike, a walk-kick's"
    " steps) for ball distance or several objectives in simulation, as an Optuna study that"
    " persists and resumes (TPE, CMA-ES, NSGA-II; 'de': scipy's differential evolution)"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", nargs="?", help="kick file (.json)")
    p.add_argument("-o", "--output", metavar="OUT", help=f"the best kick to write. {OUTPUT_HELP}")
    _add_study(p)
    _add_search(p)
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="J",
        help="simulations at a time (default: 1 locally, every CPU of the cluster with --ray)",
    )
    add_ray(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    add_force(p, "; also replace a read-only OUT")


def _add_study(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--study",
        metavar="NAME",
        help="the study to record candidates in and resume (default ROBOT/KICK)",
    )
    p.add_argument(
        "--storage",
        metavar="URL",
        help=(
            "where studies live: any SQLAlchemy URL (postgresql://... for a team) or a SQLite"
            " file path (default kicks/.studies.db beside the kick library)"
        ),
    )
    what = p.add_mutually_exclusive_group()
    what.add_argument("--list", action="store_true", help="list the storage's studies")
    what.add_argument("--show", metavar="NAME", help="a study's candidates and Pareto front")
    what.add_argument("--best", metavar="NAME", help="write a study's best candidate to OUT")
    what.add_argument("--knobs", action="store_true", help="list FILE's knobs and ranges")
    p.add_argument(
        "--pick",
        metavar="RULE",
        help=(
            "with --best: which Pareto point, e.g. 'distance>=1.5,min:falls' (bounds NAME>=X,"
            " NAME<=X; orders min:NAME, max:NAME; default the best of the first objective)"
        ),
    )


def _add_search(p: argparse.ArgumentParser) -> None:
    from ..tools.objectives import OBJECTIVES
    from ..tools.study import DEFAULT_BATCH, SAMPLERS

    p.add_argument("--sampler", choices=SAMPLERS, default="tpe", help="the search (tpe)")
    p.add_argument(
        "--candidates", type=int, default=40, metavar="N", help="candidates this run adds (40)"
    )
    p.add_argument(
        "--batch",
        type=int,
        default=DEFAULT_BATCH,
        metavar="B",
        help=f"candidates asked and run together ({DEFAULT_BATCH}); the study depends on it",
    )
    p.add_argument(
        "--objectives",
        default="score",
        metavar="LIST",
        help=f"what to optimise, comma-separated, of {', '.join(OBJECTIVES)} (score)",
    )
    p.add_argument(
        "--knob",
        action="append",
        default=[],
        metavar="PATH=LOW:HIGH",
        help="search this number within [LOW, HIGH] (repeatable; replaces the default knobs)",
    )
    p.add_argument("--no-prune", action="store_true", help="run every candidate's trials")
    p.add_argument("--iterations", type=int, default=10, metavar="N", help="de: generations (10)")
    p.add_argument(
        "--popsize", type=int, default=5, metavar="P", help="de: candidates per knob (5)"
    )
    _add_trials(p)


def _add_trials(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--trials",
        type=int,
        default=8,
        metavar="K",
        help="randomised trials per candidate; each fall costs 0.5 m of score (8)",
    )
    p.add_argument(
        "--score",
        choices=("trials", "nominal"),
        default="trials",
        help=(
            "the score objective: 'trials' the mean distance over the K trials (the default;"
            " with --trials 0 the nominal), 'nominal' the unperturbed run's; falls cost 0.5 m"
        ),
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the search and the trials (0)")
    p.add_argument(
        "--span",
        nargs=3,
        type=float,
        default=(0.01, 8.0, 0.02),
        metavar=("M", "DEG", "S"),
        help=(
            "default knobs' range around each value: metres, degrees, seconds (0.01 8 0.02;"
            " a walk-kick's spans scale with M / 0.01)"
        ),
    )


def _check_options(args: argparse.Namespace) -> int:
    """2 after printing the first refused count or ``--span``, else 0."""
    for name in ("iterations", "popsize", "jobs", "candidates", "batch"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            return fail(NAME, f"--{name} must be at least 1")
    if args.trials < 0:
        return fail(NAME, f"--trials {args.trials}: must be 0 or more")
    for unit, value in zip(("M", "DEG", "S"), args.span, strict=True):
        if value <= 0:
            return fail(NAME, f"--span {unit} = {value}: must be > 0")
    if args.pick and not args.best:
        return fail(NAME, "--pick chooses the point of --best NAME")
    needs_file = not (args.list or args.show or args.best)
    if needs_file and not args.file:
        return fail(NAME, "FILE is required (or --list, --show NAME, --best NAME)")
    if args.best and not args.output:
        return fail(NAME, "--best NAME writes the kick to -o OUT: give it")
    if args.sampler == "de" and needs_file and not args.knobs and not args.output:
        return fail(NAME, "--sampler de keeps no study: give -o OUT")
    return 0


def run(args: argparse.Namespace) -> int:
    code = _check_options(args)
    if code:
        return code
    if args.list or args.show or args.best:
        return _read_back(args)
    loaded = load_validated(NAME, args.file, args.robots, force=args.force)
    if isinstance(loaded, int):
        return loaded
    if args.knobs:
        return _print_knobs(args, loaded.kick)
    if args.output:
        code = check_output(NAME, args.output, force=args.force, inputs=[args.file])
        if code:
            return code
    if args.sampler == "de":
        return _run_de(args, loaded)
    return _run_study(args, loaded)


def _storage(args: argparse.Namespace) -> Any:
    from ..sim.compare import DEFAULT_KICKS_DIR
    from ..tools.study import open_storage, storage_url

    return open_storage(storage_url(args.storage, DEFAULT_KICKS_DIR))


def _knobs(args: argparse.Namespace, kick: Any) -> Any:
    from ..tools.knobs import check_knobs, default_knobs, parse_knob

    ks = tuple(parse_knob(kick, t) for t in args.knob) or default_knobs(kick, tuple(args.span))
    check_knobs(kick, ks)
    return ks


def _print_knobs(args: argparse.Namespace, kick: Any) -> int:
    from ..tools.knobs import values

    ks = _knobs(args, kick)
    now = values(kick, ks)
    if args.json:
        rows = [{**k.to_json(), "value": float(v)} for k, v in zip(ks, now, strict=True)]
        print(json.dumps({"kick": f"{kick.robot}/{kick.name}", "knobs": rows}, indent=2))
        return 0
    print(f"{kick.robot}/{kick.name} ({kick.type}): {len(ks)} knobs (--knob PATH=LOW:HIGH)")
    for k, v in zip(ks, now, strict=True):
        print(f"  {k.path}={k.low:.6g}:{k.high:.6g}  ({k.unit}, now {v:.6g})")
    return 0


def _run_study(args: argparse.Namespace, loaded: Any) -> int:
    import optuna

    from ..sim.trials import cached_plan, progress_bar
    from ..tools.objectives import parse_objectives
    from ..tools.study import StudySpec, open_study, pick_trial, run_study, summary, trial_kick

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    kick, robot = loaded.kick, loaded.robot
    spec = StudySpec(
        kick=kick,
        knobs=_knobs(args, kick),
        objectives=parse_objectives(args.objectives, kick.type),
        trials=args.trials,
        score=args.score,
        trial_seed=args.seed,
    )
    if loaded.trajectory is not None and kick.type == "stationary":  # candidate 0, run here
        cached_plan(robot, dump_kick(kick), loaded.trajectory)  # by its validated trajectory
    storage = _storage(args)
    name = args.study or f"{robot.id}/{kick.name}"
    study = open_study(storage, name, spec, args.sampler, args.seed, not args.no_prune, args.batch)
    with progress_bar(args.candidates, f"tune {name}") as bar:
        counts = run_study(
            study,
            storage,
            robot,
            args.candidates,
            batch=args.batch,
            executor=executor_of(args) if args.ray else None,
            jobs=args.jobs if args.jobs is not None or args.ray else 1,
            progress=bar.update,
        )
    doc = {**summary(study), "run": counts.to_json()}
    if args.output and doc["pareto"]:
        best = trial_kick(study, pick_trial(study))
        data = dump_kick(best).encode("utf-8")
        code = write_output(NAME, args.output, data, force=args.force, inputs=[args.file])
        if code:
            return code
        doc["output"] = args.output
    return _print_summary(args, doc)


def _print_summary(args: argparse.Namespace, doc: dict[str, Any]) -> int:
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    run = doc.get("run")
    if run:
        print(
            f"{doc['study']}: {run['complete']} complete, {run['pruned']} pruned,"
            f" {run['invalid']} invalid this run; {run['simulations']} simulations, pruning"
            f" saved {run['simulations_saved']}"
        )
    names = [o["name"] for o in doc["objectives"]]
    senses = ", ".join(f"{o['name']} ({o['sense'][:3]})" for o in doc["objectives"])
    print(
        f"study {doc['study']} ({doc['kick']}, {doc['type']}): {doc['candidates']} candidates"
        f" ({doc['pruned']} pruned, {doc['invalid']} invalid), objectives"
        f" {senses};"
        f" simulations {doc['simulations']}, saved by pruning {doc['simulations_saved']}"
    )
    print(f"  Pareto front ({len(doc['pareto'])}):")
    for p in doc["pareto"]:
        values = ", ".join(f"{n} {p['values'][n]:.4g}" for n in names)
        print(f"    candidate {p['candidate']}: {values}")
    if doc.get("output"):
        print(f"  best written to {doc['output']}")
    return 0


def _read_back(args: argparse.Namespace) -> int:
    import optuna

    from ..tools.objectives import OBJECTIVES, parse_pick
    from ..tools.study import list_studies, pick_trial, result_of, summary, trial_kick

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = _storage(args)
    if args.list:
        rows = list_studies(storage)
        if args.json:
            print(json.dumps(rows, indent=2))
        for r in [] if args.json else rows:
            print(f"{r['study']}: {r['kick']}, {r['candidates']} candidates, {r['objectives']}")
        if not rows and not args.json:
            print(f"no studies in {storage.url}")
        return 0
    name = args.show or args.best
    try:
        study = optuna.load_study(study_name=name, storage=storage)
    except KeyError:
        return fail(NAME, f"no study {name!r} in {storage.url} (tune --list names them)")
    if args.show:
        return _print_summary(args, summary(study))
    pick = parse_pick(args.pick, list(OBJECTIVES)) if args.pick else None
    trial = pick_trial(study, pick)
    data = dump_kick(trial_kick(study, trial)).encode("utf-8")
    code = write_output(NAME, args.output, data, force=args.force)
    if code:
        return code
    doc = {
        "study": name,
        "candidate": trial.number,
        "values": trial.values,
        "figures": result_of(trial).get("figures"),
        "output": args.output,
    }
    print(
        json.dumps(doc, indent=2)
        if args.json
        else f"{name}: candidate {trial.number} ({doc['figures']}) written to {args.output}"
    )
    return 0


def _run_de(args: argparse.Namespace, loaded: Any) -> int:
    from ..controllers.stationary import prepare
    from ..sim.trials import progress_bar
    from ..tools.tune import tune

    kick, robot = loaded.kick, loaded.robot
    plan = prepare(robot, kick, loaded.trajectory) if loaded.trajectory is not None else None
    with progress_bar(args.iterations, f"tune {robot.id}/{kick.name}") as bar:
        result = tune(
            kick,
            robot,
            iterations=args.iterations,
            popsize=args.popsize,
            trials=args.trials,
            seed=args.seed,
            spans=tuple(args.span),
            jobs=args.jobs if args.jobs is not None or args.ray else 1,
            progress=bar.update,
            executor=executor_of(args) if args.ray else None,
            score=args.score,
            plan=plan,
        )
    data = dump_kick(result.kick).encode("utf-8")
    code = write_output(NAME, args.output, data, force=args.force, inputs=[args.file])
    if code:
        return code
    doc = {
        "before": result.before.to_json(),
        "after": result.after.to_json(),
        "improved": result.kick is not kick,
        "evaluations": result.evaluations,
        "knobs": [k.path for k in result.knobs],
        "output": args.output,
    }
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    print(f"{robot.id}/{kick.name}: {result.evaluations} candidates simulated")
    for label, s in (("before:", result.before), ("after: ", result.after)):
        mean = "" if s.trial_mean_m is None else f", trial mean {s.trial_mean_m:.2f} m"
        print(
            f"  {label} {s.distance_m:.2f} m nominal{mean}, {s.falls}/{s.trials} falls,"
            f" score {s.value:.2f} m ({s.mode})"
        )
    unchanged = "" if doc["improved"] else " (unchanged: nothing beat it)"
    print(f"  written to {args.output}{unchanged}")
    return 0
