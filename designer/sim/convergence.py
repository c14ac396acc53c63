"""Does a kick's simulated distance hold when the physics step is made finer?

The check of issue 9: the distance at the default step against the distance at a step
``refine`` times finer (base step and impact step alike), for a few forward ball offsets. Used
by the tests and by hand (``python -m designer.sim.convergence KICK.json ...``).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

from ..controllers.stationary import prepare
from ..kick.io import Kick, load_kick
from ..robot.platform import Robot, load_robot
from .loop import IMPACT_SUBSTEPS
from .run import SimOptions, simulate
from .world import TIMESTEP_S

OFFSETS_M = (0.0, 0.003, 0.006, 0.010)  # forward ball offsets of the check
REFINE = 4
TOLERANCE = 0.03  # relative


@dataclass(frozen=True)
class Convergence:
    """Distances (m) at ``timestep_s`` and at ``timestep_s / refine`` for each forward ball
    offset (m); ``errors`` the relative differences (coarse − fine) / fine."""

    offsets_m: tuple[float, ...]
    timestep_s: float
    refine: int
    coarse_m: tuple[float, ...]
    fine_m: tuple[float, ...]

    @property
    def errors(self) -> tuple[float, ...]:
        pairs = zip(self.coarse_m, self.fine_m, strict=True)
        return tuple((c - f) / f if f else float("inf") for c, f in pairs)

    def within(self, tolerance: float = TOLERANCE) -> bool:
        return all(abs(e) <= tolerance for e in self.errors)


def convergence(
    kick: Kick,
    robot: Robot,
    offsets_m: tuple[float, ...] = OFFSETS_M,
    timestep_s: float = TIMESTEP_S,
    refine: int = REFINE,
    impact_substeps: int = IMPACT_SUBSTEPS,
) -> Convergence:
    """Simulate ``kick`` (nominal, stabiliser on) at each forward ball offset at ``timestep_s``
    and at ``timestep_s / refine`` (the same impact substeps at both)."""
    plan = prepare(robot, kick)

    def distances(dt: float) -> tuple[float, ...]:
        return tuple(
            simulate(
                kick,
                robot,
                SimOptions(ball_offset=(dx, 0.0), timestep=dt, impact_substeps=impact_substeps),
                plan=plan,
            ).result.distance_m
            for dx in offsets_m
        )

    return Convergence(
        offsets_m=tuple(offsets_m),
        timestep_s=timestep_s,
        refine=refine,
        coarse_m=distances(timestep_s),
        fine_m=distances(timestep_s / refine),
    )


def main(argv: list[str] | None = None) -> int:
    """Print the check for each kick file given; exit 1 if any is outside the tolerance."""
    p = argparse.ArgumentParser(prog="python -m designer.sim.convergence")
    p.add_argument("files", nargs="+", metavar="KICK.json")
    p.add_argument("--timestep", type=float, default=TIMESTEP_S, help="base step, s")
    p.add_argument("--substeps", type=int, default=IMPACT_SUBSTEPS, help="impact substeps")
    args = p.parse_args(argv)
    ok = True
    for path in args.files:
        kick = load_kick(path)
        c = convergence(
            kick, load_robot(kick.robot), timestep_s=args.timestep, impact_substeps=args.substeps
        )
        ok &= c.within()
        cells = " | ".join(
            f"{a:.3f} / {b:.3f} ({e:+.1%})"
            for a, b, e in zip(c.coarse_m, c.fine_m, c.errors, strict=True)
        )
        print(f"| {kick.robot}/{kick.name} | {cells} | {'ok' if c.within() else 'NO'} |")
        sys.stdout.flush()
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
