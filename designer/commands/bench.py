"""``kick-designer bench [--json]``: measure the core, the simulator and the web editor."""

from __future__ import annotations

import argparse
import importlib
import json

from ..bench import bench_core

NAME = "bench"
HELP = "measure generation, IK, simulation and editor speed on this machine"

# (section, module, function): optional benchmarks of later layers
OPTIONAL = (
    ("simulation", "designer.sim.bench", "bench_sim"),
    ("web", "server.bench", "bench_web"),
    ("walk", "designer.bench", "bench_walk"),
    ("hybrid", "designer.bench", "bench_hybrid"),
    ("play", "designer.bench", "bench_play"),
    ("compare", "designer.bench", "bench_compare"),
    ("push_grid", "designer.bench", "bench_push_grid"),
    ("retarget", "designer.bench", "bench_retarget"),
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--robot", default="darwin_op", help="platform to measure (default darwin_op)")
    p.add_argument(
        "--only",
        choices=[
            "core",
            "simulation",
            "web",
            "walk",
            "hybrid",
            "play",
            "compare",
            "push_grid",
            "retarget",
        ],
        help="run one section",
    )


def run(args: argparse.Namespace) -> int:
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
        results[section] = fn()
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        for section, figures in results.items():
            print(f"[{section}]")
            for key, value in figures.items():
                print(f"  {key:<32}{value:>14.4g}")
    return 0
