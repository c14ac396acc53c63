"""The alignment grid (issue 10): balls placed over ±5 cm and ±20° around a walk-kick's nominal
kick point, each played with ``play``'s walk-kick approach.

The nominal kick point is where the uncorrected kick from the walk's stance meets the ball
(:func:`designer.walk.align.kick_point`, kick foot at its stance pose). Each placement moves the
ball by ``(dx, dy)`` m in the stance frame and the intended kick direction by ``dth`` deg from
the kick's own (0 for a front kick; a side kick's ∓90°); ``play`` then walks from the stance,
aligns online and kicks. A placement counts as kicked when the robot does not fall, the foot
meets the ball, and the ball leaves within :data:`DIRECTION_TOLERANCE_DEG` of the intended
direction. By default 3 × 3 × 3 = 27 placements: ``dx, dy ∈ {−0.05, 0, +0.05}`` m, ``dth ∈
{−20, 0, +20}`` deg. A placement whose ball would start inside the robot standing at the stance
(a side kick's ball 5 cm toward its kick foot) is not placeable: it is reported, with the body
and the depth, and not played (:func:`designer.sim.play.start_overlap`). Run as
``python -m designer.sim.align_grid KICK.json [KICK.json ...] [--json] [--jobs J]
[--timestep S]``.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass

from ..errors import KickDesignerError, NotPlayableError
from ..kick.io import Kick, dump_kick, load_kick, parse_kick
from ..robot.platform import Robot, load_robot
from ..walk.align import kick_point
from ..walk.kick_spec import front_walk_kick
from ..walk.planner import StepPlanner
from . import pool
from .play import PlayResult, check_play_kick, play, start_overlap
from .world import Overlap, scene_for

OFFSETS_M = (-0.05, 0.0, 0.05)
"""The ball's offsets from the nominal kick point, m, in x and in y (the issue's ±5 cm)."""
TURNS_DEG = (-20.0, 0.0, 20.0)
"""The intended direction's offsets from the kick's own, deg (the issue's ±20°)."""
DIRECTION_TOLERANCE_DEG = 15.0
"""A placement is kicked "in the intended direction" within this (the issue's 15°)."""


def nominal_ball(kick: Kick, robot: Robot) -> tuple[float, float]:
    """Where the uncorrected walk-kick ``kick`` from the walk's stance meets the ball (x, y),
    m in the stance frame."""
    assert kick.walk is not None
    foot = kick.kick_foot
    left, right = StepPlanner(robot.spec.walk).stance()
    poly = robot.foot_polygon(foot)
    point = kick_point(
        left if foot == "left" else right, foot, front_walk_kick(kick.walk),
        robot.spec.walk.foot_y_m, float(poly[:, 0].max()), scene_for(robot).ball_radius,
        float(abs(poly[:, 1]).max()),
    )  # fmt: skip
    return float(point[0]), float(point[1])


@dataclass(frozen=True)
class Placement:
    """One placement: the ball ``dx``, ``dy`` m from the nominal kick point, the intended
    direction ``dth`` deg from the kick's own."""

    dx: float
    dy: float
    dth: float


def placements() -> tuple[Placement, ...]:
    """The grid's 27 placements, in (dx, dy, dth) order."""
    return tuple(Placement(x, y, a) for x in OFFSETS_M for y in OFFSETS_M for a in TURNS_DEG)


@dataclass(frozen=True)
class GridSpec:
    """What a worker needs to play one placement (picklable)."""

    kick_json: str
    robot_id: str
    robots_dir: str | None
    placement: Placement
    timestep: float | None = None


def own_direction_deg(kick: Kick) -> float:
    """The kick's own direction from the robot's heading, deg: 0 front, ∓90 side."""
    assert kick.walk is not None
    if kick.walk.kind == "front":
        return 0.0
    return 90.0 if kick.kick_foot == "left" else -90.0


def play_placement(spec: GridSpec) -> PlayResult:
    """Play one placement (in a worker)."""
    robot = load_robot(spec.robot_id, spec.robots_dir)
    kick = parse_kick(spec.kick_json)
    x, y = nominal_ball(kick, robot)
    p = spec.placement
    return play(
        kick, robot, ball_xy=(x + p.dx, y + p.dy), direction_deg=own_direction_deg(kick) + p.dth,
        timestep=spec.timestep,
    )  # fmt: skip


def kicked(r: PlayResult) -> bool:
    """No fall, the foot met the ball and it left within :data:`DIRECTION_TOLERANCE_DEG`."""
    return (
        not r.fell
        and r.kicked
        and r.direction_deg is not None
        and abs(r.direction_deg) < DIRECTION_TOLERANCE_DEG
    )


def start_overlaps(kick: Kick, robot: Robot) -> tuple[Overlap | None, ...]:
    """Per placement of :func:`placements`, where its ball would start inside ``robot`` at the
    walk's stance (None: it starts clear and is played)."""
    x, y = nominal_ball(kick, robot)
    return tuple(start_overlap(robot, (x + p.dx, y + p.dy)) for p in placements())


@dataclass(frozen=True)
class AlignGrid:
    """One kick's grid: each placement's play (None: not placeable, its ball would start
    inside the robot where ``overlaps`` says)."""

    robot: str
    kick: str
    placements: tuple[Placement, ...]
    results: tuple[PlayResult | None, ...]
    overlaps: tuple[Overlap | None, ...]

    @property
    def played(self) -> tuple[PlayResult, ...]:
        """The placeable placements' plays."""
        return tuple(r for r in self.results if r is not None)

    @property
    def kicked(self) -> int:
        return sum(kicked(r) for r in self.played)

    @property
    def falls(self) -> int:
        return sum(r.fell for r in self.played)

    def to_json(self) -> dict[str, object]:
        grid: list[dict[str, object]] = []
        for p, r, o in zip(self.placements, self.results, self.overlaps, strict=True):
            if r is None:
                assert o is not None
                overlap = {"overlap_body": o.body, "overlap_depth_m": round(o.depth_m, 6)}
                grid.append({**vars(p), "ok": False, "placeable": False, **overlap})
            else:
                grid.append({**vars(p), "ok": kicked(r), "placeable": True, **r.to_json()})
        return {
            "robot": self.robot,
            "kick": self.kick,
            "placements": len(self.results),
            "placeable": len(self.played),
            "kicked": self.kicked,
            "falls": self.falls,
            "grid": grid,
        }

    def table(self) -> str:
        """One line per placement, then the summary."""
        played = self.played
        lines = [f"{self.robot}/{self.kick}: {self.kicked} of {len(played)} placeable kicked"
                 f" within {DIRECTION_TOLERANCE_DEG:g}°, {self.falls} falls"]  # fmt: skip
        if len(played) < len(self.results):
            lines[0] += f" ({len(self.results) - len(played)} not placeable)"
        dist = [r.distance_m for r in played if kicked(r) and r.distance_m is not None]
        dirs = [abs(r.direction_deg) for r in played if kicked(r) and r.direction_deg]
        if dist:
            lines[0] += (
                f"; ball {min(dist):.2f}–{max(dist):.2f} m, within {max(dirs, default=0.0):.1f}°"
            )
        for p, r, o in zip(self.placements, self.results, self.overlaps, strict=True):
            where = f"  dx {p.dx * 100:+3.0f} cm dy {p.dy * 100:+3.0f} cm dth {p.dth:+3.0f}°:"
            if r is None:
                assert o is not None
                lines.append(f"{where} NOT PLACEABLE: the ball would start"
                             f" {o.depth_m * 1e3:.1f} mm inside {o.body}")  # fmt: skip
                continue
            d = "—" if r.distance_m is None else f"{r.distance_m:.2f} m"
            a = "—" if r.direction_deg is None else f"{r.direction_deg:+.1f}°"
            flag = "ok" if kicked(r) else ("FELL" if r.fell else "MISSED")
            lines.append(f"{where} {flag:6s} {d:>7s} {a:>7s}")
        return "\n".join(lines)


def align_grid(
    kick: Kick, robot: Robot, jobs: int | None = None, timestep: float | None = None
) -> AlignGrid:
    """Play every placeable placement of :func:`placements` for walk-kick ``kick`` on the local
    pool (:func:`start_overlaps`: the others are reported, not played)."""
    check_play_kick(kick, robot)
    if kick.walk is None:
        raise NotPlayableError(f"{kick.name}: not a walk-kick with its step sequence")
    grid = placements()
    overlaps = start_overlaps(kick, robot)
    text = dump_kick(kick)
    specs = [
        GridSpec(text, robot.id, str(robot.folder.parent), p, timestep)
        for p, o in zip(grid, overlaps, strict=True)
        if o is None
    ]
    played = iter(pool.LocalExecutor().map(play_placement, specs, jobs=jobs, what="placements"))
    results = tuple(next(played) if o is None else None for o in overlaps)
    return AlignGrid(robot.id, kick.name, grid, results, overlaps)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m designer.sim.align_grid", description=__doc__)
    ap.add_argument("kicks", metavar="KICK.json", nargs="+", help="walk-kick files")
    ap.add_argument("--jobs", type=int, default=None, help="pool workers (1: this process)")
    ap.add_argument("--timestep", type=float, default=None, help="physics step, s")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    docs = []
    for path in args.kicks:
        try:
            kick = load_kick(path)
            if not kick.is_walk_kick:
                print(f"{path}: not a walk-kick file (type {kick.type!r})", file=sys.stderr)
                return 2
            grid = align_grid(kick, load_robot(kick.robot), args.jobs, args.timestep)
        except KickDesignerError as exc:
            print(exc, file=sys.stderr)
            return 2
        if args.json:
            docs.append(grid.to_json())
        else:
            print(grid.table(), flush=True)
    if args.json:
        print(json.dumps(docs if len(docs) > 1 else docs[0], indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
