"""``kick-designer robustness FILE``: distance and falls over grids of ball placements and
pushes, with and without the stabiliser (:mod:`designer.sim.robustness`)."""

from __future__ import annotations

import argparse
import importlib.util
import json
from typing import TYPE_CHECKING

from .common import (
    OUTPUT_HELP,
    add_jobs,
    add_ray,
    check_jobs,
    check_output,
    executor_of,
    fail,
    load_checked,
    plural,
    write_output,
)
from .simulate import add_force

if TYPE_CHECKING:
    from ..sim.robustness import Grid, Robustness

NAME = "robustness"
HELP = (
    "find a stationary kick's edges: ball distance and falls over a grid of ball placements"
    " (depth -1..+4 cm x side ±2 cm) and of side pushes (3-5x the trial push, 8 times over"
    " single support, both ways), stabiliser on and off"
)
MAX_GRID = 50  # cells per axis; the work bound (designer.limits) is the real limit


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", help="kick file (.json)")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--plot",
        metavar="OUT.png",
        default=None,
        help="write heat maps of the grids as a PNG (needs the plot extra: matplotlib). "
        + OUTPUT_HELP.replace("OUT", "OUT.png"),
    )
    add_jobs(p, "runs at a time (default: all cores)")
    p.add_argument(
        "--seed",
        type=int,
        default=None,
        metavar="S",
        help=(
            "run every cell on the robot of randomised trial 0 of seed S (masses, friction,"
            " gains, gyro noise and bias, sensor latency); default: the nominal robot"
        ),
    )
    p.add_argument(
        "--grid",
        nargs=3,
        type=int,
        default=(6, 5, 8),
        metavar=("DEPTHS", "SIDES", "TIMES"),
        help=(
            "ball depths over -1..+4 cm, sides over ±2 cm (1: centred) and push times over"
            " single support (default 6 5 8)"
        ),
    )
    add_ray(p)
    add_force(p, "; also replace a read-only OUT.png")


def _check_options(args: argparse.Namespace) -> int:
    """The exit code of the first refused option (``--jobs``, ``--grid``, ``--plot``), else 0."""
    if code := check_jobs(NAME, args.jobs):
        return code
    for label, value in zip(("DEPTHS", "SIDES", "TIMES"), args.grid, strict=True):
        if not 1 <= value <= MAX_GRID:
            return fail(NAME, f"--grid {label} = {value}: must be from 1 to {MAX_GRID}")
    if args.plot:
        if importlib.util.find_spec("matplotlib") is None:
            return fail(NAME, "--plot needs matplotlib: pip install -e '.[plot]'")
        return check_output(NAME, args.plot, force=args.force, inputs=[args.file])
    return 0


def _print_grids(grid: Grid, report: Robustness) -> None:
    """The placement grid's distances (F: fell) per stabiliser setting, rows depth, columns side
    (cm)."""
    for k, label in enumerate(("on", "off")):
        print(f"  ball placement, stabiliser {label}: distance m (F: fell); rows depth cm,")
        print("    columns side cm " + " ".join(f"{v * 100:+6.0f}" for v in grid.sides_m))
        for i, depth in enumerate(grid.depths_m):
            cells = [
                "     F" if report.placement_fell[k, i, j] else f"{d:6.2f}"
                for j, d in enumerate(report.placement_distance_m[k, i])
            ]
            print(f"    {depth * 100:+4.0f}{' ' * 14}" + " ".join(cells))


def _print_pushes(grid: Grid, report: Robustness) -> None:
    """The push falls per stabiliser setting, side and push scale."""
    for k, label in enumerate(("on", "off")):
        for m, side in enumerate(("left", "right")):
            falls = [int(report.push_fell[k, m, n].sum()) for n in range(len(grid.push_scales))]
            text = ", ".join(
                f"{scale:g}x {force:.1f} N: {f}/{len(report.push_times_s)}"
                for scale, force, f in zip(
                    grid.push_scales, report.push_force_n, falls, strict=True
                )
            )
            print(f"    stabiliser {label}, push {side}: falls {text}")


def run(args: argparse.Namespace) -> int:
    from ..sim.robustness import Grid, check_grid, plot_png, robustness
    from ..sim.trials import progress_bar

    code = _check_options(args)
    if code:
        return code
    loaded = load_checked(NAME, args.file, args.robots, force=args.force)
    if isinstance(loaded, int):
        return loaded
    kick, robot = loaded
    grid = Grid.even(*args.grid)
    check_grid(kick, grid)  # WorkLimitError: exit 1 before anything runs
    runner = executor_of(args)
    with progress_bar(grid.runs, f"robustness {robot.id}/{kick.name}", "run") as bar:
        report = robustness(
            kick,
            robot,
            grid,
            seed=args.seed,
            jobs=args.jobs,
            executor=runner,
            progress=bar.update,
            robots_dir=args.robots,
        )
    if args.plot:
        code = write_output(NAME, args.plot, plot_png(report), force=args.force, inputs=[args.file])
        if code:
            return code
    doc = report.to_json()
    doc["executor"] = runner.name
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    s = doc["summary"]
    who = "nominal robot" if args.seed is None else f"robot of trial 0, seed {args.seed}"
    print(f"{robot.id}/{kick.name}: {plural(grid.runs, 'run')} ({who}, on {runner.name})")
    _print_grids(grid, report)
    print(
        f"  placement falls: {s['placement_falls']['on']}/{s['placement_cells']} stabilised,"
        f" {s['placement_falls']['off']}/{s['placement_cells']} unstabilised"
    )
    print(
        f"  push falls: {s['push_falls']['on']}/{s['push_cells']} stabilised,"
        f" {s['push_falls']['off']}/{s['push_cells']} unstabilised;"
        f" {s['push_falls_only_stabilised']} where only the stabilised robot falls"
    )
    _print_pushes(grid, report)
    if args.plot:
        print(f"  heat maps written to {args.plot}")
    return 0
