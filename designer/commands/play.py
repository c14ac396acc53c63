"""``kick-designer play FILE [--approach 0.5] [--trials N --randomize] [--seed S] [--jobs J]
[--json]``:
walk to the ball, align and kick with the file's controller, walk after the ball."""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING

from .common import (
    EXIT_INVALID,
    add_approach,
    add_field_choice,
    add_jobs,
    add_trials,
    check_approach,
    check_jobs,
    check_trials,
    fail,
    load_checked,
    on_field_or_exit,
    plural,
)

if TYPE_CHECKING:
    from ..kick.io import Kick
    from ..robot.platform import Robot
    from ..sim.uncertainty import Uncertainty

NAME = "play"
HELP = (
    "walk to a ball, align and kick with the file's controller (stationary: stop and kick;"
    " walk_kick and preview: inside the walk), walk after the ball (MuJoCo): distance,"
    " direction, start and total time, falls"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "file",
        metavar="FILE",
        help="a stationary, walk_kick (format kick-designer.kick/2) or preview kick file",
    )
    add_approach(p)
    add_field_choice(p)
    add_trials(
        p,
        "the ball's bearing uniform within ±30 deg, and the walk's perturbation (masses,"
        " friction, gains, a side push, gyro noise and bias, latency)",
    )
    add_jobs(p, "processes for --trials (default: all cores)")
    p.add_argument(
        "--timestep",
        type=float,
        default=None,
        metavar="S",
        help="physics step, s (default the scene's 0.001; at most the control period)",
    )
    p.add_argument(
        "--uncertainty",
        action="store_true",
        help=(
            "also play the kick at the low and high end of every ranged figure (as simulate"
            " --uncertainty) and report the distance as nominal and range (single plays only)"
        ),
    )
    p.add_argument("--force", action="store_true", help="play a kick that fails validation")
    p.add_argument("--json", action="store_true", help="print JSON")


def _fmt(x: float | None, spec: str, unit: str) -> str:
    return "n/a" if x is None else f"{x:{spec}} {unit}"


def _uncertainty(kick: Kick, robot: Robot, args: argparse.Namespace) -> Uncertainty:
    """``--uncertainty``: the play at both ends of every ranged figure, with a progress bar."""
    from ..sim.trials import progress_bar
    from ..sim.uncertainty import play_uncertainty, uncertainty_runs

    runs = uncertainty_runs(robot)
    with progress_bar(runs, f"{robot.id}/{kick.name} uncertainty", "play") as bar:
        return play_uncertainty(kick, robot, args.approach, args.timestep, bar.update)


def _play_once(kick: Kick, robot: Robot, args: argparse.Namespace) -> None:
    """One play (and ``--uncertainty``'s), printed as text or JSON."""
    from ..sim.play import play

    result = play(kick, robot, args.approach, timestep=args.timestep)
    doc, line = result.to_json(), None
    if args.uncertainty:
        spread = _uncertainty(kick, robot, args)
        doc["uncertainty"], line = spread.to_json(), spread.line()
    if args.json:
        print(json.dumps(doc, indent=2))
        return
    fell = f"FELL at {result.fall_time_s:.2f} s" if result.fell else "no fall"
    print(
        f"{kick.name} on {robot.id}: ball {_fmt(result.distance_m, '.3f', 'm')} at"
        f" {_fmt(result.direction_deg, '+.1f', 'deg')}, start"
        f" {_fmt(result.start_time_s, '.2f', 's')}, total"
        f" {_fmt(result.total_time_s, '.2f', 's')}, aligned at"
        f" {_fmt(result.align_time_s, '.2f', 's')}, {fell}"
    )
    if line is not None:
        print(f"  distance with its uncertainty: {line}")


def run(args: argparse.Namespace) -> int:
    from ..errors import KickDesignerError
    from ..sim.play import play_trials, summarize

    code = check_trials(NAME, args, "plays")
    if code:
        return code
    if code := check_jobs(NAME, args.jobs):
        return code
    if args.uncertainty and (args.trials > 1 or args.randomize):
        return fail(
            NAME, "--uncertainty applies to single plays only (not with --trials or --randomize)"
        )
    code = check_approach(NAME, args.approach)
    if code:
        return code
    loaded = load_checked(NAME, args.file, args.robots, force=args.force)
    if isinstance(loaded, int):
        return loaded
    kick, own = loaded
    robot = on_field_or_exit(NAME, own, args)
    if isinstance(robot, int):
        return robot
    try:
        if args.trials == 1 and not args.randomize:
            _play_once(kick, robot, args)
            return 0
        results = play_trials(
            kick, robot, args.trials, args.approach, args.seed, args.randomize,
            jobs=args.jobs, timestep=args.timestep,
        )  # fmt: skip
    except KickDesignerError as exc:
        return fail(NAME, str(exc), EXIT_INVALID)
    doc = summarize(results)
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    d, s, t = doc["distance_m"], doc["start_time_s"], doc["total_time_s"]
    assert isinstance(d, dict) and isinstance(s, dict) and isinstance(t, dict)

    def ms(x: dict[str, object], unit: str) -> str:
        if x["mean"] is None:
            return "n/a"
        return f"{x['mean']:.3f} ± {x['std']:.3f} {unit}"

    print(
        f"{kick.name} on {robot.id}: {plural(len(results), 'trial')}"
        f"{' (randomised, seed ' + str(args.seed) + ')' if args.randomize else ''},"
        f" {plural(int(str(doc['falls'])), 'fall')}, {doc['kicked']} kicked; distance {ms(d, 'm')},"
        f" start {ms(s, 's')}, total {ms(t, 's')}"
    )
    return 0
