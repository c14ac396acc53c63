"""``kick-designer robots``: list the platforms with their key figures."""

from __future__ import annotations

import argparse
import json
import sys

from ..errors import PlatformError

NAME = "robots"
HELP = "list the robot platforms (mass, leg length, DOF, control rate)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print JSON")


def summary(robot_id: str, robots: str | None) -> dict[str, object]:
    from ..robot.platform import load_robot

    robot = load_robot(robot_id, robots)
    return {
        "id": robot.id,
        "name": robot.spec.name,
        "size_class": robot.spec.size_class,
        "mass_kg": round(robot.mass, 3),
        "leg_length_m": round(robot.leg_length, 4),
        "dof": len(robot.joint_names),
        "control_rate_hz": robot.control_rate,
        "ik": robot.spec.legs.ik,
        "servo": robot.spec.servo.name,
    }


def run(args: argparse.Namespace) -> int:
    from ..robot.platform import list_robots, robots_dir

    root = robots_dir(args.robots)
    if not root.is_dir():
        print(f"kick-designer robots: --robots {root}: no such folder", file=sys.stderr)
        return 2
    rows, broken = [], []
    for rid in list_robots(args.robots):
        try:
            rows.append(summary(rid, args.robots))
        except PlatformError as exc:
            broken.append(f"{rid}: {exc}")
    if args.json:
        print(json.dumps({"robots": rows, "broken": broken}, indent=2))
    else:
        print(f"platforms in {robots_dir(args.robots)}")
        print(f"{'id':<14}{'mass kg':>9}{'leg m':>8}{'DOF':>5}{'rate Hz':>9}  {'IK':<9}name")
        for r in rows:
            print(
                f"{r['id']:<14}{r['mass_kg']:>9.2f}{r['leg_length_m']:>8.3f}{r['dof']:>5}"
                f"{r['control_rate_hz']:>9.1f}  {r['ik']:<9}{r['name']}"
            )
        for line in broken:
            print(f"broken: {line}")
    return 1 if broken else 0
