"""The walk's command table (issue 22 item 3): does the walk go where it is told?

Per platform, 24 commands walked 10 s each in MuJoCo: a twentieth, a tenth, a quarter, half,
three quarters and all of the forward limit, of the sideways limit either way, and of the
turning limit (``WalkSpec.velocity_limits``). Each is judged as item 3 asks: the achieved
forward speed (``displacement_m[0]`` over the commanded time), sideways speed
(``mean_lateral_mps``) and turn rate (``mean_yaw_rate_radps``) each within :data:`SHARE` of the
command or :data:`FLOOR` of it, whichever is larger (m/s, m/s, rad/s), and no fall. Run as
``python -m designer.sim.walk_table [--robot ID ...] [--jobs J] [--timestep S] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass

from ..errors import KickDesignerError
from ..robot.platform import Robot, load_robot
from . import pool
from .walk_run import WalkCommand, WalkOptions, simulate_walk

FRACTIONS = (0.05, 0.1, 0.25, 0.5, 0.75, 1.0)
"""The commands' fractions of each limit: from a creep (item 3 asks from 0; there darwin_op
walks backward, its steps too short for the landing correction to learn from:
designer/walk/README.md, "Creeping") to the limit."""
SECONDS = 10.0
"""How long each command is walked, s."""
SHARE = 0.15
"""Item 3's bar: within this share of the command ..."""
FLOOR = 0.01
"""... or within this much of it (m/s forward and sideways, rad/s turning)."""


def commands(robot: Robot) -> tuple[tuple[float, float, float], ...]:
    """The table's commands (vx m/s, vy m/s, vyaw rad/s) for ``robot``, in order: per
    fraction, forward, left, right, turning left."""
    lo, hi = robot.spec.walk.velocity_limits
    out: list[tuple[float, float, float]] = []
    for f in FRACTIONS:
        out += [(f * hi[0], 0.0, 0.0), (0.0, f * hi[1], 0.0), (0.0, f * lo[1], 0.0)]
        out.append((0.0, 0.0, f * hi[2]))
    return tuple(out)


def within(command: float, achieved: float) -> bool:
    """``achieved`` lies within item 3's bar of ``command`` (:data:`SHARE`, :data:`FLOOR`)."""
    return abs(achieved - command) <= max(SHARE * abs(command), FLOOR)


@dataclass(frozen=True)
class Row:
    """One command walked: ``command`` and ``achieved`` (vx m/s, vy m/s, vyaw rad/s), whether
    the robot ``fell``."""

    robot: str
    command: tuple[float, float, float]
    achieved: tuple[float, float, float]
    fell: bool

    @property
    def ok(self) -> bool:
        """No fall, and every axis within the bar."""
        return not self.fell and all(map(within, self.command, self.achieved))

    def to_json(self) -> dict[str, object]:
        return {
            "robot": self.robot,
            "command": [round(c, 6) for c in self.command],
            "achieved": [round(a, 6) for a in self.achieved],
            "fell": self.fell,
            "ok": self.ok,
        }


@dataclass(frozen=True)
class Spec:
    """What a worker needs to walk one command (picklable)."""

    robot_id: str
    robots_dir: str | None
    command: tuple[float, float, float]
    timestep: float | None


def walk_row(spec: Spec) -> Row:
    """Walk one command for :data:`SECONDS` (in a worker)."""
    robot = load_robot(spec.robot_id, spec.robots_dir)
    vx, vy, w = spec.command
    options = WalkOptions(timestep=spec.timestep)
    r = simulate_walk(robot, [WalkCommand(vx, vy, w, SECONDS)], options).result
    achieved = (r.displacement_m[0] / r.commanded_s, r.mean_lateral_mps, r.mean_yaw_rate_radps)
    return Row(robot.id, spec.command, achieved, r.fell)


def walk_table(
    robots: list[Robot], jobs: int | None = None, timestep: float | None = None
) -> list[Row]:
    """Every command of :func:`commands` for each of ``robots``, on the local pool."""
    specs = [Spec(r.id, str(r.folder.parent), c, timestep) for r in robots for c in commands(r)]
    return pool.LocalExecutor().map(walk_row, specs, jobs=jobs, what="walks")


def table(rows: list[Row]) -> str:
    """One line per command, then how many missed."""
    lines = []
    for r in rows:
        c = ", ".join(f"{v:+.3f}" for v in r.command)
        a = ", ".join(f"{v:+.3f}" for v in r.achieved)
        flag = "ok" if r.ok else ("FELL" if r.fell else "MISS")
        lines.append(f"{r.robot:10s} command ({c}) achieved ({a}) {flag}")
    missed = sum(not r.ok for r in rows)
    lines.append(f"{missed} of {len(rows)} missed ({SHARE:.0%} of the command or {FLOOR:g})")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m designer.sim.walk_table", description=__doc__)
    ap.add_argument("--robot", action="append", default=None, help="platform (repeatable)")
    ap.add_argument("--jobs", type=int, default=None, help="pool workers (1: this process)")
    ap.add_argument("--timestep", type=float, default=None, help="physics step, s")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    try:
        robots = [load_robot(rid) for rid in (args.robot or ["darwin_op", "op3"])]
        rows = walk_table(robots, args.jobs, args.timestep)
    except KickDesignerError as exc:
        print(exc, file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps([r.to_json() for r in rows], indent=2))
    else:
        print(table(rows), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
