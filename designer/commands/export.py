"""``kick-designer export FILE --rate HZ --format csv|json|npz|ros2 --units model|robot -o OUT``."""

from __future__ import annotations

import argparse
import sys

from .common import OUTPUT_HELP, fail, print_problems, write_output

NAME = "export"
HELP = "export a valid kick as a joint trajectory for a robot's motion player"


def add_arguments(p: argparse.ArgumentParser) -> None:
    from ..tools.export import FORMATS, UNITS

    p.add_argument("file", metavar="FILE", help="kick file")
    p.add_argument(
        "--rate",
        type=float,
        default=None,
        help="samples per second (default: the platform's control rate)",
    )
    p.add_argument(
        "--format",
        choices=FORMATS,
        default="csv",
        help="output format (default csv; ros2: a trajectory_msgs/JointTrajectory as YAML)",
    )
    p.add_argument(
        "--units",
        choices=UNITS,
        default="model",
        help="joint names and units: the model's (rad, default) or the robot's own from its"
        " platform's [joint_map] (names, signs, zeros, servo units such as Dynamixel ticks)",
    )
    p.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="OUT",
        help=f"file to write ('-' for stdout). {OUTPUT_HELP}",
    )
    p.add_argument(
        "--force", action="store_true", help="replace a read-only OUT or an existing kick file"
    )


def run(args: argparse.Namespace) -> int:
    from ..motion.trajectory import generate
    from ..robot.joint_map import JointMapError
    from ..robot.platform import load_robot
    from ..tools.export import export_bytes
    from ..validate.report import check_file

    if args.rate is not None and not 1 <= args.rate <= 2000:
        print(
            f"kick-designer export: --rate {args.rate:g}: must be in [1, 2000] Hz", file=sys.stderr
        )
        return 2
    kick, report = check_file(args.file, args.robots)
    if kick is None or not report.ok:
        print_problems(report.errors, args.file)
        return fail(NAME, f"{args.file} is invalid: nothing exported", 1)
    robot = load_robot(kick.robot, args.robots)
    if kick.type == "preview":
        # the hybrid controller's joint targets from standing, at its control rate
        if args.rate is not None and args.rate != robot.control_rate:
            return fail(
                NAME,
                f"--rate {args.rate:g}: a preview kick is exported at the hybrid controller's"
                f" control rate, {robot.control_rate:g} Hz for {robot.id} (omit --rate)",
            )
        from ..preview.standing_motion import preview_kick_motion

        traj = preview_kick_motion(kick, robot)
    else:
        traj = generate(kick, robot, args.rate)
    try:
        played_by = "preview" if kick.type == "preview" else "stationary"
        data = export_bytes(kick, traj, args.format, args.units, robot.joint_map, played_by)
    except JointMapError as exc:
        print(f"{args.file}: {exc.field}: {exc.message}", file=sys.stderr)
        return fail(NAME, f"{args.file}: nothing exported", 1)
    if args.output == "-":
        sys.stdout.buffer.write(data)
        return 0
    return write_output(NAME, args.output, data, force=args.force, inputs=[args.file])
