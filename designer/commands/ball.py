"""``kick-designer ball [--robot ID] [--ball NAME] [--surface NAME] [--json]``: the ball's
contact model against its sources (a drop test and a roll-out test in MuJoCo, at the loop's
steps and 4x finer)."""

from __future__ import annotations

import argparse
import json

from .common import EXIT_INVALID, add_field_choice, fail, on_field_or_exit

NAME = "ball"
HELP = (
    "drop and roll the robot's ball on its surface in MuJoCo: restitution (0.5-3 m/s, on the"
    " ground and a foot) and rolling deceleration (1.5 down to 0.05 m/s) against their sources"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", default="darwin_op", help="platform (default darwin_op)")
    add_field_choice(p)
    p.add_argument("--json", action="store_true", help="print JSON")


def _lines(report: dict[str, object]) -> list[str]:
    ball, surface = report["ball"], report["surface"]
    assert isinstance(ball, dict) and isinstance(surface, dict)
    out = [f"{ball['name']} on {surface['name']}"]
    for key in ("drop", "drop_finer"):
        rows = report[key]
        assert isinstance(rows, list)
        out.append(
            f"  {key.replace('_', ' ')}: "
            + ", ".join(
                f"{r['target']} {r['impact_mps']:g} m/s {r['restitution']:.3f}"
                f" (source {r['source']:.3f})"
                for r in rows
            )
        )
    for key in ("roll", "roll_finer"):
        rows = report[key]
        assert isinstance(rows, list)
        out.append(
            f"  {key.replace('_', ' ')}: "
            + ", ".join(
                f"{r['band_mps'][0]:g}-{r['band_mps'][1]:g} m/s {r['deceleration_mps2']:.3f}"
                for r in rows
            )
            + f" m/s² (source {rows[0]['source_mps2']:g})"
        )
    out.append("  meets its sources" if report["ok"] else "  DOES NOT meet its sources")
    return out


def run(args: argparse.Namespace) -> int:
    from ..errors import KickDesignerError
    from ..robot.platform import load_robot
    from ..sim.ball_physics import ball_report

    try:
        own = load_robot(args.robot, args.robots)
    except KickDesignerError as exc:
        return fail(NAME, str(exc))
    robot = on_field_or_exit(NAME, own, args)
    if isinstance(robot, int):
        return robot
    report = ball_report(robot.ball, robot.surface)
    report = {"robot": robot.id, **report}
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        print("\n".join(_lines(report)))
    return 0 if report["ok"] else EXIT_INVALID
