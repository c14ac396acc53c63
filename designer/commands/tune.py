"""``kick-designer tune FILE -o OUT``: search a stationary kick's strike for distance."""

from __future__ import annotations

import argparse
import json
import sys

from ..kick.io import dump_kick
from .common import OUTPUT_HELP, add_ray, check_output, executor_of, load_checked, write_output
from .simulate import add_force

NAME = "tune"
HELP = (
    "search a stationary kick's wind-up and strike for ball distance in simulation"
    " (differential evolution; by default the mean over randomised trials, falls penalised)"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", help="kick file (.json)")
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help=f"tuned kick file to write. {OUTPUT_HELP}",
    )
    p.add_argument("--iterations", type=int, default=10, metavar="N", help="generations (10)")
    p.add_argument(
        "--popsize", type=int, default=5, metavar="P", help="candidates per knob per generation (5)"
    )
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
            "what the search maximises: 'trials' the mean distance over the K trials (the"
            " default; with --trials 0 the nominal), 'nominal' the unperturbed run's distance;"
            " falls cost 0.5 m either way"
        ),
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the search and the trials (0)")
    p.add_argument(
        "--span",
        nargs=3,
        type=float,
        default=(0.01, 8.0, 0.02),
        metavar=("M", "DEG", "S"),
        help="search range around each value: metres, degrees, seconds (0.01 8 0.02)",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="J",
        help="candidates at a time (default: 1 locally, every CPU of the cluster with --ray)",
    )
    add_ray(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    add_force(p, "; also replace a read-only OUT")


def _check_options(args: argparse.Namespace) -> int:
    """2 after printing the first refused count (``--iterations``, ``--popsize``, ``--jobs``,
    ``--trials``) or ``--span``, else 0."""
    for name in ("iterations", "popsize", "jobs"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            print(f"kick-designer tune: --{name} must be at least 1", file=sys.stderr)
            return 2
    if args.trials < 0:
        print(f"kick-designer tune: --trials {args.trials}: must be 0 or more", file=sys.stderr)
        return 2
    for unit, value in zip(("M", "DEG", "S"), args.span, strict=True):
        if value <= 0:
            print(f"kick-designer tune: --span {unit} = {value}: must be > 0", file=sys.stderr)
            return 2
    return 0


def run(args: argparse.Namespace) -> int:
    from ..sim.trials import progress_bar
    from ..tools.tune import tune

    code = _check_options(args) or check_output(
        NAME, args.output, force=args.force, inputs=[args.file]
    )
    if code:
        return code
    loaded = load_checked(NAME, args.file, args.robots, force=args.force)
    if isinstance(loaded, int):
        return loaded
    kick, robot = loaded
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
    b, a = result.before, result.after
    print(f"{robot.id}/{kick.name}: {result.evaluations} candidates simulated")
    for label, s in (("before:", b), ("after: ", a)):
        mean = "" if s.trial_mean_m is None else f", trial mean {s.trial_mean_m:.2f} m"
        print(
            f"  {label} {s.distance_m:.2f} m nominal{mean}, {s.falls}/{s.trials} falls,"
            f" score {s.value:.2f} m ({s.mode})"
        )
    unchanged = "" if doc["improved"] else " (unchanged: nothing beat it)"
    print(f"  written to {args.output}{unchanged}")
    return 0
