"""``kick-designer simulate FILE``: kick a ball in MuJoCo and measure the kick."""

from __future__ import annotations

import argparse
import json
import sys

from ..errors import KickDesignerError, KickFileError
from ..kickfile import Kick, load_kick
from ..platform import Robot, load_robot

NAME = "simulate"
HELP = "simulate a stationary kick with a ball in MuJoCo: distance, direction, times, falls"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", metavar="FILE", help="kick file (.json)")
    p.add_argument(
        "--ball-offset",
        nargs=2,
        type=float,
        metavar=("DX", "DY"),
        default=(0.0, 0.0),
        help=(
            "ball placement, m (forward, left), from touching the kick foot's striking edge"
            " (the toe line for front kicks); default 0 0"
        ),
    )
    p.add_argument("--no-stabilizer", action="store_true", help="switch the IMU feedback off")
    p.add_argument(
        "--ideal-servo",
        action="store_true",
        help=(
            "servos with their full stall torque at any speed (the model before issue 9; the"
            " default is the DC motor's torque-speed line at the supply voltage; single runs"
            " only)"
        ),
    )
    p.add_argument("--dc-motor", action="store_true", help=argparse.SUPPRESS)  # the default now
    p.add_argument(
        "--timestep",
        type=float,
        default=None,
        metavar="S",
        help=(
            "physics step, s (default 0.001); steps are 8x finer while the ball is within reach"
            " of the robot (single runs only)"
        ),
    )
    p.add_argument(
        "--push",
        nargs=3,
        type=float,
        metavar=("T", "FX", "FY"),
        default=None,
        help=(
            "push the torso at T s after the kick command with the force FX FY, N (world frame:"
            " x forward, y left) for 0.1 s (single runs only)"
        ),
    )
    p.add_argument("--trials", type=int, default=1, metavar="N", help="number of runs")
    p.add_argument(
        "--randomize",
        action="store_true",
        help="perturb each trial: masses ±10%%, friction ±30%%, ball ±1 cm, gains ±10%%, a push",
    )
    p.add_argument("--seed", type=int, default=0, help="randomisation seed (default 0)")
    p.add_argument(
        "--jobs", type=int, default=None, metavar="J", help="processes (default: all cores)"
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument(
        "--record",
        metavar="OUT.npz",
        help="save the time series (of the first trial) for playback and plots",
    )


def load_for_sim(path: str, robots: str | None) -> tuple[Kick, Robot]:
    """The kick and its robot; :class:`KickFileError` or a clear :class:`KickDesignerError`."""
    kick = load_kick(path)
    if kick.type != "stationary":
        raise KickDesignerError(
            f"{path}: a {kick.type!r} kick: the simulator plays stationary kicks only"
        )
    return kick, load_robot(kick.robot, robots)


def load_or_report(command: str, path: str, robots: str | None) -> tuple[Kick, Robot] | None:
    """:func:`load_for_sim`, or None after printing why (the file's problems, a missing file)
    on stderr; the command then exits 1."""
    try:
        return load_for_sim(path, robots)
    except KickFileError as exc:
        for p in exc.problems:
            print(p.format(exc.source), file=sys.stderr)
    except FileNotFoundError:
        print(f"kick-designer {command}: {path}: no such file", file=sys.stderr)
    return None


def run(args: argparse.Namespace) -> int:
    from ..sim.perturb import single_push
    from ..sim.run import SimOptions, simulate
    from ..sim.trials import progress_bar, run_trials, summarize

    if args.trials < 1:
        print("kick-designer simulate: --trials must be at least 1", file=sys.stderr)
        return 2
    if args.jobs is not None and args.jobs < 1:
        print("kick-designer simulate: --jobs must be at least 1", file=sys.stderr)
        return 2
    loaded = load_or_report(NAME, args.file, args.robots)
    if loaded is None:
        return 1
    kick, robot = loaded
    offset = (float(args.ball_offset[0]), float(args.ball_offset[1]))
    stabilize = not args.no_stabilizer
    single = args.trials == 1 and not args.randomize
    ideal = args.ideal_servo or None
    for given, option in (
        (args.timestep, "--timestep"),
        (args.push, "--push"),
        (ideal, "--ideal-servo"),
    ):
        if given is not None and not single:
            print(
                f"kick-designer simulate: {option} applies to single runs only"
                " (not with --trials or --randomize)",
                file=sys.stderr,
            )
            return 2
    if single:
        push = single_push(*args.push) if args.push is not None else None
        run_ = simulate(
            kick,
            robot,
            SimOptions(
                ball_offset=offset,
                stabilize=stabilize,
                record=bool(args.record),
                servo_model="ideal" if args.ideal_servo else "dc",
                timestep=args.timestep,
                push=push,
            ),
        )
        if args.record and run_.recording is not None:
            run_.recording.save(args.record)
        if args.json:
            print(json.dumps(run_.result.to_json(), indent=2))
        else:
            print(run_.result.summary())
        return 0
    with progress_bar(args.trials, f"{robot.id}/{kick.name}") as bar:
        results = run_trials(
            kick,
            robot,
            args.trials,
            seed=args.seed,
            randomize=args.randomize,
            stabilize=stabilize,
            ball_offset=offset,
            jobs=args.jobs,
            robots_dir=args.robots,
            progress=bar.update,
            dc_motor=args.dc_motor,
        )
    if args.record:
        from ..controllers.stationary import prepare
        from ..sim.trials import trial_perturbation

        plan = prepare(robot, kick)
        pert = trial_perturbation(robot, plan, args.seed, 0) if args.randomize else None
        rec = simulate(
            kick,
            robot,
            SimOptions(
                ball_offset=offset,
                stabilize=stabilize,
                perturbation=pert,
                record=True,
                dc_motor=args.dc_motor,
            ),
            plan=plan,
        )
        if rec.recording is not None:
            rec.recording.save(args.record)
    doc = summarize(results)
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    d, s, tt = doc["distance_m"], doc["start_time_s"], doc["total_time_s"]

    def ms(x: dict) -> str:
        return "n/a" if x["mean"] is None else f"{x['mean']:.2f} ± {x['std']:.2f}"

    print(
        f"{robot.id}/{kick.name}: {doc['trials']} trials"
        f"{' (randomised, seed ' + str(args.seed) + ')' if args.randomize else ''},"
        f" {doc['falls']} falls, stabiliser {'on' if stabilize else 'off'}"
    )
    print(f"  distance {ms(d)} m, start time {ms(s)} s, total time {ms(tt)} s")
    print(
        f"  direction {ms(doc['direction_deg'])} deg, ball speed {ms(doc['ball_speed_mps'])} m/s,"
        f" torque warnings in {doc['torque_warnings']} trials"
    )
    return 0
