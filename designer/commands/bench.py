"""``kick-designer bench [--json]``: measure the core, the simulator and the web editor."""

from __future__ import annotations

import argparse
import contextlib
import importlib
import inspect
import json
import sys
from typing import Any

from .common import fail

NAME = "bench"
HELP = "measure generation, IK, simulation and editor speed on this machine"

# (section, module, function): optional benchmarks of later layers; each is called with the
# keyword arguments of ROBOT_ARGS that it names (bench_web measures the server's default kicks)
OPTIONAL = (
    ("cli", "designer.tools.bench", "bench_cli"),
    ("simulation", "designer.sim.physics_bench", "bench_sim"),
    ("trials", "designer.sim.batch_bench", "bench_trials"),
    ("web", "server.web_bench", "bench_web"),
    ("walk", "designer.tools.bench", "bench_walk"),
    ("hybrid", "designer.tools.bench", "bench_hybrid"),
    ("play", "designer.tools.bench", "bench_play"),
    ("play_side", "designer.tools.bench", "bench_play_side"),
    ("compare", "designer.tools.bench", "bench_compare"),
    ("push_grid", "designer.tools.bench", "bench_push_grid"),
    ("retarget", "designer.tools.bench", "bench_retarget"),
    ("tune", "designer.tools.tune_bench", "bench_tune"),
)
ROBOT_ARGS = ("robot_id", "robots", "trials", "candidates")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--robot", default="darwin_op", help="platform to measure (default darwin_op)")
    p.add_argument(
        "--only",
        choices=[
            "core",
            "cli",
            "simulation",
            "trials",
            "web",
            "walk",
            "hybrid",
            "play",
            "play_side",
            "compare",
            "push_grid",
            "retarget",
            "tune",
        ],
        help="run one section",
    )
    p.add_argument(
        "--trials",
        type=int,
        default=2,
        metavar="N",
        help=(
            "randomised trials per controller of the compare section (default 2; 20 gives the"
            " issue's Table I figures, about 4 min on one core); also the tune section's"
            " trials per candidate"
        ),
    )
    p.add_argument(
        "--candidates",
        type=int,
        default=30,
        metavar="N",
        help=(
            "the tune section's budget: about N candidates per sampler (default 30; the issue's"
            " figure: --candidates 200 --trials 8)"
        ),
    )


def run(args: argparse.Namespace) -> int:
    if not 1 <= args.trials <= 100:
        return fail(NAME, f"--trials {args.trials}: must lie within [1, 100]")
    if not 1 <= args.candidates <= 10_000:
        return fail(NAME, f"--candidates {args.candidates}: must lie within [1, 10000]")
    given = {
        "robot_id": args.robot,
        "robots": args.robots,
        "trials": args.trials,
        "candidates": args.candidates,
    }
    # what the measured code prints (viser's banner, say) goes to stderr: stdout is the figures
    with contextlib.redirect_stdout(sys.stderr):
        results = _measure(args, given)
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        for section, figures in results.items():
            print(f"[{section}]")
            for key, value in figures.items():
                print(f"  {key:<32}{value:>14.4g}")
    return 0


def _measure(args: argparse.Namespace, given: dict[str, Any]) -> dict[str, dict[str, float]]:
    """The figures of every section ``args.only`` asks for (all by default), by section."""
    from ..tools.bench import bench_core

    results: dict[str, dict[str, float]] = {}
    if args.only in (None, "core"):
        results["core"] = bench_core(args.robot, args.robots)
    for section, module, func in OPTIONAL:
        if args.only not in (None, section):
            continue
        try:
            fn = getattr(importlib.import_module(module), func)
        except (ModuleNotFoundError, AttributeError):
            continue
        takes = inspect.signature(fn).parameters
        results[section] = fn(**{k: given[k] for k in ROBOT_ARGS if k in takes})
    from ..robot.platform import load_robot
    from ..tools.bench_baseline import add_baselines

    add_baselines(results, load_robot(args.robot, args.robots))
    return results
