"""Benchmarks of the core on this machine (``kick-designer bench``); wall-clock medians."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from statistics import median

import numpy as np

from ..frames import pose_to_transform
from ..kick.io import Element, Kick, Profile, Support, load_kick
from ..kick.model import Pose
from ..motion.interpolate import interpolate
from ..motion.trajectory import generate, stance_of
from ..preview.boundary import solve_boundary
from ..preview.control import PreviewParams, _gains
from ..preview.hybrid import HybridController
from ..robot.ik import AnalyticLegIK, NumericLegIK
from ..robot.platform import Robot, list_robots, load_robot
from ..sim.compare import CONTROLLERS, compare
from ..sim.play import PlayResult, play
from ..sim.push_grid import push_grid
from ..sim.walk_run import WalkCommand, simulate_walk
from ..sim.world import SETTLE_S
from ..validate.report import trajectory_zmp, validate_kick
from ..walk import WalkController
from .retarget import retarget

_KICKS = Path(__file__).resolve().parents[2] / "kicks"
"""The shipped kick library (``kicks/ROBOT/NAME.json``)."""


@dataclass(frozen=True)
class _Imu:
    """A constant IMU reading for the controllers' step timings: rad/s and m/s², IMU frame."""

    gyro: np.ndarray
    accel: np.ndarray


def timed(fn: Callable[[], object], repeat: int) -> float:
    """Median wall time of ``fn`` over ``repeat`` calls, seconds (one warm-up call first)."""
    fn()
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return median(samples)


def four_second_kick(robot: Robot) -> Kick:
    """A 4 s stationary right kick from the robot's stance: shift, lift, kick, land, return."""
    st = stance_of(robot)
    left, torso, right = st["left_foot"], st["torso"], st["right_foot"]
    shifted = torso.model_copy(update={"y": left.y * 0.9})
    lifted = right.model_copy(update={"z": 0.1 * robot.leg_length, "x": -0.1 * robot.leg_length})
    struck = right.model_copy(update={"z": 0.1 * robot.leg_length, "x": 0.15 * robot.leg_length})

    def el(support: Support, d: float, t: Pose, r: Pose, profile: Profile = "smooth") -> Element:
        return Element(
            support=support, duration=d, profile=profile, left_foot=left, torso=t, right_foot=r
        )

    return Kick(
        format="kick-designer.kick/1",
        name="bench",
        robot=robot.id,
        type="stationary",
        kick_foot="right",
        elements=[
            el("double", 1.0, shifted, right),
            el("left", 0.6, shifted, lifted),
            el("left", 0.4, shifted, struck, "swing"),
            el("left", 0.6, shifted, lifted),
            el("left", 0.6, shifted, right),
            el("double", 0.8, torso, right),
        ],
    )


def bench_core(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """Generation and IK figures (ms, µs, ratios) for ``robot_id``."""
    robot = load_robot(robot_id, robots)
    kick = four_second_kick(robot)
    rate = 100.0
    gen_s = timed(lambda: generate(kick, robot, rate), 50)
    val_s = timed(lambda: validate_kick(kick, robot), 10)
    path = interpolate(kick, stance_of(robot), rate)
    T = pose_to_transform(path.poses)
    soles = {"left": T[:, 0], "right": T[:, 2]}
    n = len(path.t)
    out: dict[str, float] = {
        "kick_duration_s": kick.duration,
        "samples": float(n),
        "generate_ms": gen_s * 1e3,
        "generate_x_realtime": kick.duration / gen_s,
        "validate_ms": val_s * 1e3,
    }
    if robot.spec.legs.ik == "analytic":
        analytic = AnalyticLegIK(robot)
        a_s = timed(lambda: analytic.solve(T[:, 1], soles), 50)
        out["ik_analytic_us_per_sample"] = a_s / n * 1e6
    sub = slice(0, min(n, 100))
    n_sub = len(range(*sub.indices(n)))
    sub_soles = {k: v[sub] for k, v in soles.items()}
    numeric = NumericLegIK(robot)
    # a solver remembers its solutions per target: time first solves on a fresh solver each call
    # (its construction, a few pinocchio data objects, is included), then remembered ones
    first_s = timed(lambda: NumericLegIK(robot).solve(T[sub, 1], sub_soles), 3)
    out["ik_numeric_us_per_sample"] = first_s / n_sub * 1e6
    again_s = timed(lambda: numeric.solve(T[sub, 1], sub_soles), 3)
    out["ik_numeric_remembered_us_per_sample"] = again_s / n_sub * 1e6
    if "ik_analytic_us_per_sample" in out:
        out["ik_numeric_over_analytic"] = (
            out["ik_numeric_us_per_sample"] / out["ik_analytic_us_per_sample"]
        )
    out["n_joints"] = float(len(robot.joint_names))
    out.update(_bench_shipped(robot))
    out.update(bench_preview(robot))
    return {k: float(np.round(v, 4)) for k, v in out.items()}


CLI_STARTS = 5
"""Process starts :func:`bench_cli` takes the median of (after one warm-up start)."""


def cli_command() -> list[str]:
    """The argv that starts the installed ``kick-designer`` (the console script beside this
    interpreter; ``python -m designer.cli`` where there is none)."""
    script = Path(sys.executable).with_name("kick-designer")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "designer.cli"]


def bench_cli() -> dict[str, float]:
    """``cli_startup_s``: the wall time of ``kick-designer --help`` started as a new process
    (the interpreter, the imports of the command line and its parser), s, the median of
    :data:`CLI_STARTS` starts."""
    argv = [*cli_command(), "--help"]

    def start() -> None:
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    return {"cli_startup_s": float(np.round(timed(start, CLI_STARTS), 4))}


SHIPPED_KICK = "front_right.json"
"""The shipped kick whose generation ``bench core`` also times (the editor's first kick, with
a joint-space swing)."""


SPEED_ERROR_DURATION_S = 0.1
"""The shipped kick's first element squeezed to this (s) for the validation of a kick with
joint-speed errors."""


def _bench_shipped(robot: Robot) -> dict[str, float]:
    """Generation (ms) of the robot's shipped :data:`SHIPPED_KICK` at its control rate, its
    samples, and the multibody ZMP of the generated kick that validation judges (ms,
    :func:`designer.validate.report.trajectory_zmp`), when the kick library has one; the same
    kick with its first element at :data:`SPEED_ERROR_DURATION_S` validated without and with
    the search of its speed errors' least durations (ms; the searches)."""
    path = _KICKS / robot.id / SHIPPED_KICK
    if not path.is_file():
        return {}
    kick = load_kick(path)
    gen_s = timed(lambda: generate(kick, robot), 50)
    traj = generate(kick, robot)
    zmp_s = timed(lambda: trajectory_zmp(robot, traj), 50)
    # the first element squeezed to SPEED_ERROR_DURATION_S: joints too fast, their fixing
    # durations searched (validate, the API) or left to the editor's background search
    elements = list(kick.elements)
    elements[0] = elements[0].model_copy(update={"duration": SPEED_ERROR_DURATION_S})
    fast = kick.model_copy(update={"elements": elements})
    fast_traj = generate(fast, robot)
    searches = validate_kick(fast, robot, fast_traj, search=False).unsearched
    first_s = timed(lambda: validate_kick(fast, robot, fast_traj, search=False), 10)
    t0 = time.perf_counter()  # once, no warm-up: a numeric IK would remember the candidates
    validate_kick(fast, robot, fast_traj)
    searched_s = time.perf_counter() - t0
    return {
        "generate_front_right_ms": gen_s * 1e3,
        "front_right_samples": float(len(traj.t)),
        "multibody_zmp_front_right_ms": zmp_s * 1e3,
        "validate_speed_errors_unsearched_ms": first_s * 1e3,
        "validate_speed_errors_searched_ms": searched_s * 1e3,
        "speed_error_searches": float(searches),
    }


def bench_preview(robot: Robot, horizon: int = 150) -> dict[str, float]:
    """ZMP preview control (ms): computing the gains of eq. 12 for ``horizon`` samples at the
    robot's control period and walk t_zmp (the DARE and the preview gains, bypassing the
    cache), and solving eq. 15's finite-horizon problem over a 0.85 s kick plus the horizon."""
    period = 1.0 / robot.control_rate
    params = PreviewParams(period, robot.spec.walk.t_zmp_s, horizon)
    gains_s = timed(lambda: _gains.__wrapped__(params), 10)
    n = round(0.85 / period) + horizon
    ref = np.zeros((n, 2))
    ref[: n // 3, 1] = 0.04
    switch = round(0.85 / period)
    solve_s = timed(lambda: solve_boundary(params, ref, np.zeros((3, 2)), switch, np.zeros(3)), 10)
    return {
        f"preview_gains_ms_n{horizon}": gains_s * 1e3,
        "preview_boundary_solve_ms": solve_s * 1e3,
        "preview_boundary_samples": float(n),
    }


def bench_walk(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """Walk figures for ``robot_id``: the walk controller's time per control step (µs, with its
    gyro feedback, walking at 0.15 m/s), and a walk in MuJoCo (3 s of commands at 0.15 m/s, the
    settle and the stop included) as a multiple of real time."""

    robot = load_robot(robot_id, robots)
    walk = WalkController(robot)
    walk.set_command(0.15, 0.0, 0.0)
    walk.start()
    sensors = _Imu(np.array([0.05, -0.05, 0.0]), np.array([0.0, 0.0, 9.81]))
    for _ in range(50):  # past the start step
        walk.step(sensors)
    n = 500
    step_s = timed(lambda: [walk.step(sensors) for _ in range(n)], 3) / n
    commands = [WalkCommand(0.15, 0.0, 0.0, 3.0)]
    wall = np.inf
    sim_s = 0.0
    for _ in range(2):
        t0 = time.perf_counter()
        result = simulate_walk(robot, commands).result
        wall = min(wall, time.perf_counter() - t0)
        sim_s = result.sim_time_s + SETTLE_S
    out = {
        "walk_controller_step_us": step_s * 1e6,
        "walk_sim_x_realtime": sim_s / wall,
        "walk_sim_distance_m": result.distance_m,
    }
    return {k: float(np.round(v, 4)) for k, v in out.items()}


def bench_hybrid(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """The hybrid controller (paper V) on ``robot_id``'s shipped ``preview_front_right`` kick,
    walking at 0.12 m/s with gyro feedback: its time per control step (µs) while walking and
    while the preview sub-controller plays the kick, the trigger (the kick generated at the
    control rate, ms) and the tick that hands over (the preview plan: eq. 15, COM matching and
    the kick's IK, ms)."""

    robot = load_robot(robot_id, robots)
    kick = load_kick(_KICKS / robot.id / "preview_front_right.json")
    sensors = _Imu(np.array([0.05, -0.05, 0.0]), np.array([0.0, 0.0, 9.81]))
    walk_s: list[float] = []
    preview_s: list[float] = []
    trigger_s = plan_s = 0.0
    for _ in range(2):
        h = HybridController(robot)
        h.set_command(0.12, 0.0, 0.0)
        h.start()
        for i in range(400):
            if i == 100:
                t0 = time.perf_counter()
                h.preview_kick(kick)
                trigger_s = time.perf_counter() - t0
            before = h.mode
            t0 = time.perf_counter()
            h.step(sensors)
            dt = time.perf_counter() - t0
            if before == "walk" and h.mode == "handing_over":
                plan_s = dt
            elif h.mode == "preview" and before == "preview":
                preview_s.append(dt)
            elif h.mode == "walk" and i > 50:
                walk_s.append(dt)
    out = {
        "hybrid_walk_step_us": float(np.median(walk_s)) * 1e6,
        "hybrid_preview_step_us": float(np.median(preview_s)) * 1e6,
        "hybrid_trigger_ms": trigger_s * 1e3,
        "hybrid_handover_plan_ms": plan_s * 1e3,
    }
    return {k: float(np.round(v, 4)) for k, v in out.items()}


def _timed_play(robot_id: str, robots: str | None, file: str) -> tuple[PlayResult, float]:
    """One nominal play of ``robot_id``'s shipped kick ``file`` (``kicks/ROBOT/FILE``) from
    0.5 m at a 20° bearing: its result and the simulated time (s, settle included) over the
    wall time (s) it took."""
    robot = load_robot(robot_id, robots)
    kick = load_kick(_KICKS / robot_id / file)
    t0 = time.perf_counter()
    result = play(kick, robot, 0.5, 20.0)
    wall = time.perf_counter() - t0
    return result, (result.sim_time_s + SETTLE_S) / wall


def bench_play(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """``play`` figures for ``robot_id``'s shipped front walk-kick (right foot): one nominal play
    from 0.5 m at a 20° bearing as a multiple of real time (settle included), and its ball
    distance (m), start and total time (s)."""
    result, realtime = _timed_play(robot_id, robots, "walk_front_right.json")
    out = {
        "play_x_realtime": realtime,
        "play_distance_m": result.distance_m if result.distance_m is not None else np.nan,
        "play_start_time_s": result.start_time_s if result.start_time_s is not None else np.nan,
        "play_total_time_s": result.total_time_s if result.total_time_s is not None else np.nan,
    }
    return {k: float(np.round(v, 4)) for k, v in out.items()}


def bench_play_side(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """``play`` figures for ``robot_id``'s shipped side walk-kick (right foot, the ball kicked
    to the robot's right), beside :func:`bench_play`'s front kick: one nominal play from 0.5 m
    at a 20° bearing as a multiple of real time (settle included), its ball distance (m),
    direction against sideways (deg), start and total time (s)."""
    result, realtime = _timed_play(robot_id, robots, "walk_side_right.json")

    def num(x: float | None) -> float:
        return x if x is not None else np.nan

    out = {
        "play_side_x_realtime": realtime,
        "play_side_distance_m": num(result.distance_m),
        "play_side_direction_deg": num(result.direction_deg),
        "play_side_start_time_s": num(result.start_time_s),
        "play_side_total_time_s": num(result.total_time_s),
    }
    return {k: float(np.round(v, 4)) for k, v in out.items()}


def bench_compare(
    robot_id: str = "darwin_op", robots: str | None = None, trials: int = 2
) -> dict[str, float]:
    """``compare`` on ``robot_id`` with ``trials`` randomised trials per controller (its shipped
    stationary, walk-kick and preview kicks) on the local pool: the wall time (s), the
    simulated time played (s, settles included) as a multiple of the wall time, the mean
    distance (m), start and total time (s) of each controller, and the preview kick's mean
    distance over the stationary kick's (issue 11's bar: ≥ 0.7 over 20 trials)."""
    robot = load_robot(robot_id, robots)
    t0 = time.perf_counter()
    result = compare(robot, trials, seed=0)
    wall = time.perf_counter() - t0
    simulated = sum(r.sim_time_s + SETTLE_S for runs in result.results.values() for r in runs)
    out = {
        f"compare_wall_s_trials{trials}": wall,
        "compare_sim_x_wall": simulated / wall,
    }
    for c in CONTROLLERS:
        s = result.summary(c)
        for key, name in (
            ("distance_m", "distance_m"),
            ("start_time_s", "start_s"),
            ("total_time_s", "total_s"),
        ):
            figure = s[key]
            mean = figure.get("mean") if isinstance(figure, dict) else None
            out[f"compare_{c}_{name}"] = float(mean) if isinstance(mean, (int, float)) else np.nan
    stationary = out["compare_stationary_distance_m"]
    out["compare_preview_over_stationary"] = (
        out["compare_preview_distance_m"] / stationary if stationary > 0 else np.nan
    )
    return {k: float(np.round(v, 4)) for k, v in out.items()}


def bench_push_grid(robot_id: str = "darwin_op", robots: str | None = None) -> dict[str, float]:
    """The push grid (issue 9, :mod:`designer.sim.push_grid`) on ``robot_id``'s shipped front
    kick (right foot), serially on one core: falls with and without the stabiliser, falls only
    with it, and the grid's wall time (s) and runs per second."""
    robot = load_robot(robot_id, robots)
    kick = load_kick(_KICKS / robot_id / "front_right.json")
    t0 = time.perf_counter()
    grid = push_grid(kick, robot)
    wall = time.perf_counter() - t0
    out = {
        "push_grid_pushes": float(len(grid.pushes)),
        "push_grid_falls_stabilized": float(grid.falls_on),
        "push_grid_falls_unstabilized": float(grid.falls_off),
        "push_grid_falls_only_stabilized": float(len(grid.worse)),
        "push_grid_wall_time_s": wall,
        "push_grid_runs_per_s": 2 * len(grid.pushes) / wall,
    }
    return {k: float(np.round(v, 4)) for k, v in out.items()}


def bench_retarget(robots: str | None = None) -> dict[str, float]:
    """Retarget (scale, fit, validate: :func:`designer.tools.retarget.retarget`) every shipped
    stationary kick to every other platform, once each (the first of a pair solves its IK
    afresh): per destination the wall time of its slowest pair (s), the total (s), and how
    many pairs validate there."""
    kicks = [
        load_kick(p)
        for p in sorted(_KICKS.glob("*/*.json"))
        if json.loads(p.read_text()).get("type") == "stationary"
    ]
    out: dict[str, float] = {}
    pairs = valid = 0
    total = 0.0
    for dst_id in list_robots(robots):
        dst = load_robot(dst_id, robots)
        worst = 0.0
        for kick in kicks:
            if kick.robot == dst_id:
                continue
            src = load_robot(kick.robot, robots)
            t0 = time.perf_counter()
            result = retarget(kick, src, dst)
            wall = time.perf_counter() - t0
            worst, total = max(worst, wall), total + wall
            pairs, valid = pairs + 1, valid + int(result.ok)
        out[f"retarget_to_{dst_id}_max_s"] = worst
    out["retarget_matrix_total_s"] = total
    out["retarget_matrix_pairs"] = float(pairs)
    out["retarget_matrix_valid"] = float(valid)
    return {k: float(np.round(v, 4)) for k, v in out.items()}
