"""``kick-designer render FILE -o OUT.mp4|.gif``: a video of the simulated kick, off-screen."""

from __future__ import annotations

import argparse
import sys

from .common import OUTPUT_HELP, check_output, fail
from .simulate import add_force, load_placed

NAME = "render"
HELP = "render the simulated kick off-screen to an .mp4 or .gif (OSMesa or EGL)"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", help="kick file (.json)")
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help=f"output .mp4 or .gif. {OUTPUT_HELP}",
    )
    p.add_argument("--size", nargs=2, type=int, default=(640, 480), metavar=("W", "H"))
    p.add_argument("--fps", type=float, default=30.0)
    p.add_argument(
        "--ball-offset",
        nargs=2,
        type=float,
        default=(0.0, 0.0),
        metavar=("DX", "DY"),
        help="ball placement, m (forward, left), from touching the kick foot's striking edge",
    )
    p.add_argument("--no-stabilizer", action="store_true", help="switch the IMU feedback off")
    add_force(p, "; also replace a read-only OUT")


def run(args: argparse.Namespace) -> int:
    from ..sim.render import RenderError, write_video
    from ..sim.run import SimOptions, simulate
    from ..sim.world import scene_for

    if not str(args.output).lower().endswith((".mp4", ".gif")):
        print(
            f"kick-designer render: {args.output}: the output must end in .mp4 or .gif",
            file=sys.stderr,
        )
        return 2
    code = check_output(NAME, args.output, force=args.force, inputs=[args.file])
    if code:
        return code
    placed = load_placed(NAME, args)
    if isinstance(placed, int):
        return placed
    kick, robot, offset, plan = placed
    options = SimOptions(ball_offset=offset, stabilize=not args.no_stabilizer, record=True)
    run_ = simulate(kick, robot, options, plan=plan)
    if run_.recording is None:  # pragma: no cover - record=True always records
        return fail(NAME, "the simulation recorded nothing")
    try:
        n = write_video(
            args.output,
            scene_for(robot),
            run_.recording,
            size=(args.size[0], args.size[1]),
            fps=args.fps,
        )
    except RenderError as exc:
        print(f"kick-designer render: {exc}", file=sys.stderr)
        return 2
    print(f"{args.output}: {n} frames; {run_.result.summary()}")
    return 0
