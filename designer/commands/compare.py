"""``kick-designer compare --robot ID [--kicks shipped|authors] [--upenn DIR] [--trials N]
[--seed S] [--json] [--plot OUT.png] [--ray ADDRESS]``: Table I of the paper in simulation
(:mod:`designer.sim.compare`); ``--kicks authors`` plays the paper's authors' own kick tables
(:func:`designer.tools.upenn_import.authors_kicks`)."""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
from typing import TYPE_CHECKING

from .common import (
    EXIT_INVALID,
    EXIT_USAGE,
    add_approach,
    add_field_choice,
    add_jobs,
    add_ray,
    check_approach,
    check_jobs,
    check_output,
    executor_of,
    fail,
    on_field_or_exit,
    write_output,
)

if TYPE_CHECKING:
    from ..kick.io import Kick
    from ..robot.platform import Robot
    from ..sim.compare import Comparison

NAME = "compare"
HELP = (
    "Table I in simulation: walk to a ball and kick it with each controller's shipped kick"
    " (stationary, walk-kick, preview), N randomised trials each: distance, start and total"
    " time, falls, beside the paper's"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", default="darwin_op", help="platform (default darwin_op)")
    p.add_argument(
        "--kicks",
        choices=["shipped", "authors"],
        default="shipped",
        help="shipped: the platform's kick files (default); authors: the paper's authors' "
        "stationary kick and front walk-kick imported from their UPennalizers files (--upenn), "
        "the shipped preview kick",
    )
    p.add_argument(
        "--upenn",
        metavar="DIR",
        default=None,
        help="with --kicks authors: the authors' UPennalizers checkout, or a folder holding "
        "Config_OP_Kick.lua and Config_OP_Walk.lua (default: $KICK_DESIGNER_UPENN)",
    )
    p.add_argument(
        "--trials", type=int, default=20, metavar="N", help="randomised plays per controller (20)"
    )
    p.add_argument("--seed", type=int, default=0, help="randomisation seed (default 0)")
    add_approach(p)
    add_field_choice(p)
    add_jobs(p, "plays at a time (default: one per worker; 1 runs them in this process)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        help=(
            "write the box plot of distances (paper Fig. 8) to OUT.png and the preview kick's"
            " COM and ZMP across the switches (paper Fig. 6) to OUT.figure6.png"
        ),
    )
    p.add_argument("--force", action="store_true", help="replace read-only plot files")
    add_ray(p)


def _check_options(args: argparse.Namespace) -> int:
    """The exit code of the first refused option (``--trials``, ``--jobs``, ``--approach``,
    ``--plot``), else 0."""
    from ..sim.compare import figure6_path, shipped_paths

    if args.trials < 1:
        return fail(NAME, f"--trials {args.trials}: must be at least 1", EXIT_USAGE)
    if args.kicks == "authors":
        if importlib.util.find_spec("lupa") is None:
            return fail(NAME, "--kicks authors needs the import extra: pip install -e '.[import]'")
        if not (args.upenn or os.environ.get("KICK_DESIGNER_UPENN")):
            return fail(
                NAME,
                "--kicks authors: name the authors' UPennalizers folder with --upenn DIR or "
                "$KICK_DESIGNER_UPENN",
            )
    if code := check_jobs(NAME, args.jobs):
        return code
    code = check_approach(NAME, args.approach)
    if code:
        return code
    if args.plot:
        if importlib.util.find_spec("matplotlib") is None:
            return fail(NAME, "--plot needs matplotlib: pip install -e '.[plot]'")
        inputs = [str(path) for path in shipped_paths(args.robot).values()]
        if args.kicks == "authors":  # their Lua files are inputs too
            from ..tools.upenn_import import authors_candidates

            inputs += [str(p) for p in authors_candidates(_upenn(args))]
        for path in (args.plot, str(figure6_path(args.plot))):
            code = check_output(NAME, path, force=args.force, inputs=inputs)
            if code:
                return code
    return 0


def _write_plots(args: argparse.Namespace, result: Comparison, robot: Robot, preview: Kick) -> int:
    """Write ``--plot``'s Figure 8 and, beside it, the preview kick's Figure 6; the exit code."""
    from ..sim.compare import figure6_of, figure6_path, figure8_png

    code = write_output(NAME, args.plot, figure8_png(result), force=args.force)
    if code:
        return code
    fig6 = str(figure6_path(args.plot))
    return write_output(NAME, fig6, figure6_of(robot, preview), force=args.force)


def _kicks(args: argparse.Namespace, robot: Robot) -> dict[str, Kick]:
    """The kick of each controller: the shipped files, or the authors' (``--kicks``)."""
    from ..sim.compare import shipped_kicks

    if args.kicks == "shipped":
        return shipped_kicks(robot)
    from ..tools.upenn_import import authors_kicks

    return authors_kicks(robot, _upenn(args))


def _upenn(args: argparse.Namespace) -> str:
    """The authors' folder: ``--upenn`` or ``$KICK_DESIGNER_UPENN``."""
    return str(args.upenn or os.environ["KICK_DESIGNER_UPENN"])


def run(args: argparse.Namespace) -> int:
    from ..errors import KickDesignerError
    from ..robot.platform import load_robot
    from ..sim.compare import compare, figure6_path
    from ..sim.trials import progress_bar

    code = _check_options(args)
    if code:
        return code
    try:
        own = load_robot(args.robot, args.robots)
        robot = on_field_or_exit(NAME, own, args)
        if isinstance(robot, int):
            return robot
        kicks = _kicks(args, robot)
        with progress_bar(3 * args.trials, f"compare {robot.id}", "play") as bar:
            result = compare(
                robot,
                args.trials,
                args.seed,
                kicks=kicks,
                approach=args.approach,
                executor=executor_of(args),
                jobs=args.jobs,
                progress=bar.update,
            )
    except KickDesignerError as exc:
        return fail(NAME, str(exc), EXIT_INVALID)
    if args.plot:
        code = _write_plots(args, result, robot, kicks["preview"])
        if code:
            return code
    if args.json:
        print(json.dumps(result.to_json(), indent=2))
    else:
        print(result.table())
        if args.plot:
            print(f"wrote {args.plot} (Fig. 8) and {figure6_path(args.plot)} (Fig. 6)")
    return 0
