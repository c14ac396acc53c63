"""The push grid (issue 9, item 3): side pushes over a kick's single support, with and without
the stabiliser.

Each push is :func:`designer.sim.perturb.lateral_push` (the randomised trials' push, sized from
the platform's mass and stance COM height) times ``scale``, to the left (+1) or the right (−1),
starting at one of ``n_times`` evenly spaced times from the start of single support to its end
less the push's 0.1 s: by default 3, 4 and 5 times the trial push × 8 times × 2 directions = 48
pushes. Run as ``python -m designer.sim.push_grid KICK.json [--timestep S] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass

import numpy as np

from ..controllers.stationary import Plan, prepare
from ..errors import KickDesignerError
from ..kick.io import Kick, load_kick
from ..robot.platform import Robot, load_robot
from ..robot.servo_line import ServoModel
from .perturb import PUSH_DURATION_S, lateral_push
from .run import SimOptions, simulate
from .support import single_support_spans
from .trials import single_support_window

PUSH_SCALES = (3.0, 4.0, 5.0)
PUSH_TIMES = 8


@dataclass(frozen=True)
class GridPush:
    """One push of the grid: ``scale`` × the trial push, at ``time_s`` after the kick command,
    toward ``sign`` · y (+1 left, −1 right)."""

    scale: float
    time_s: float
    sign: float


def grid_pushes(
    kick: Kick, scales: tuple[float, ...] = PUSH_SCALES, n_times: int = PUSH_TIMES
) -> tuple[GridPush, ...]:
    """The grid's pushes in (scale, time, direction) order; :class:`KickDesignerError` for a
    kick without single support."""
    if not single_support_spans(kick):
        raise KickDesignerError(f"kick {kick.name!r}: no single support to push in")
    return tuple(
        GridPush(float(s), t, sign)
        for s in scales
        for t in push_times(kick, n_times)
        for sign in (-1.0, 1.0)
    )


def push_times(kick: Kick, n: int) -> tuple[float, ...]:
    """``n`` push start times (s after the kick command) spread evenly over the kick's
    single-support window, each push ending inside it (one: the middle)."""
    t0, t1 = single_support_window(kick)
    t1 = max(t0, t1 - PUSH_DURATION_S)
    if n == 1:
        return (round(0.5 * (t0 + t1), 6),)
    return tuple(round(float(t), 6) for t in np.linspace(t0, t1, n))


def falls_under(
    kick: Kick,
    robot: Robot,
    pushes: tuple[GridPush, ...],
    stabilize: bool,
    plan: Plan | None = None,
    servo_model: ServoModel = "dc",
    timestep: float | None = None,
) -> tuple[bool, ...]:
    """Whether the robot falls under each push, one simulation per push (nominal otherwise;
    ``timestep`` the physics step, s, None the scene's)."""
    plan = plan or prepare(robot, kick)
    com = float(plan.trajectory.com[0, 2])
    out = []
    for p in pushes:
        push = lateral_push(robot, com, p.time_s, p.sign, p.scale)
        opts = SimOptions(
            stabilize=stabilize, push=push, servo_model=servo_model, timestep=timestep
        )
        out.append(simulate(kick, robot, opts, plan=plan).result.fell)
    return tuple(out)


@dataclass(frozen=True)
class PushGrid:
    """Falls over the grid with the stabiliser on and off, push by push."""

    pushes: tuple[GridPush, ...]
    fell_on: tuple[bool, ...]
    fell_off: tuple[bool, ...]

    @property
    def falls_on(self) -> int:
        return sum(self.fell_on)

    @property
    def falls_off(self) -> int:
        return sum(self.fell_off)

    @property
    def worse(self) -> tuple[GridPush, ...]:
        """Pushes under which the stabilised robot falls and the unstabilised one stands."""
        return tuple(
            p
            for p, on, off in zip(self.pushes, self.fell_on, self.fell_off, strict=True)
            if on and not off
        )

    def to_json(self) -> dict[str, object]:
        return {
            "pushes": len(self.pushes),
            "falls_stabilized": self.falls_on,
            "falls_unstabilized": self.falls_off,
            "falls_only_stabilized": [vars(p) for p in self.worse],
            "grid": [
                {**vars(p), "fell_stabilized": on, "fell_unstabilized": off}
                for p, on, off in zip(self.pushes, self.fell_on, self.fell_off, strict=True)
            ],
        }


def push_grid(
    kick: Kick,
    robot: Robot,
    scales: tuple[float, ...] = PUSH_SCALES,
    n_times: int = PUSH_TIMES,
    servo_model: ServoModel = "dc",
    timestep: float | None = None,
) -> PushGrid:
    """The whole grid, stabiliser on and off (2 × 48 runs by default, serially; ``timestep``
    the physics step, s, None the scene's)."""
    plan = prepare(robot, kick)
    pushes = grid_pushes(kick, scales, n_times)
    on = falls_under(kick, robot, pushes, True, plan, servo_model, timestep)
    off = falls_under(kick, robot, pushes, False, plan, servo_model, timestep)
    return PushGrid(pushes, on, off)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m designer.sim.push_grid", description=__doc__)
    ap.add_argument("kick", metavar="KICK.json")
    ap.add_argument("--ideal-servo", action="store_true", help="the ideal servo model")
    ap.add_argument("--timestep", type=float, default=None, help="physics step, s")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    kick = load_kick(args.kick)
    servo: ServoModel = "ideal" if args.ideal_servo else "dc"
    grid = push_grid(kick, load_robot(kick.robot), servo_model=servo, timestep=args.timestep)
    if args.json:
        print(json.dumps(grid.to_json(), indent=2))
        return 0
    print(
        f"{kick.robot}/{kick.name}: {len(grid.pushes)} pushes; falls with the stabiliser"
        f" {grid.falls_on}, without {grid.falls_off}; only with it: {len(grid.worse)}"
    )
    for p in grid.worse:
        print(f"  {p.scale:g}x at {p.time_s:.3f} s toward {'left' if p.sign > 0 else 'right'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
