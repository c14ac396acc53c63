"""``kick-designer play``: the approach as the paper measured it, in MuJoCo.

The robot stands at the walk's stance (the scene of :func:`designer.sim.world.scene_for`, the
DC servos), the ball ``approach`` m ahead of the feet's midpoint at ``bearing`` (deg, + to the
left), to be kicked toward the robot's starting heading (world +x). After settling, the robot
walks to the ball under :class:`designer.walk.align.Aligner` (the ball's position relative to
the robot, from the simulator: perfect perception), aligns within the kick file's tolerances
and kicks inside the walk (a ``walk_kick`` file: its step sequence), then walks after the ball
at ``AFTER_SPEED`` m/s for ``AFTER_S`` s.

Figures (:class:`PlayResult`), times in s from the first command: ``align_time_s`` when the
alignment is reached (the kick is started); ``start_time_s`` alignment reached → the kick foot
meets the ball (first contact); ``total_time_s`` alignment reached → walking after the ball
again (the kick's last step, the close-up, has been played and the queue plays walking steps);
``distance_m`` the ball's travel on the ground from the trigger to the end; ``direction_deg``
its direction against the intended one (+ to the left); ``fell`` as the kick simulation
judges it (torso below ``fall_height_m`` or tilted past 45°).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from ..errors import KickDesignerError, OptionError
from ..kickfile import Kick
from ..limits import check_simulation
from ..platform import Robot
from ..walk import WalkController
from ..walk.align import Aligner, Tolerance
from ..walk.controller import joint_targets
from ..walk.se2 import pose_global, pose_relative
from ..walkkick import front_walk_kick
from .perturb import Perturbation
from .run import FALL_TILT_DEG, ImuChannel, check_timestep
from .sensors import read_sensors
from .servo import ServoBank, ServoParams, apply_servo_params
from .world import SETTLE_S, TIMESTEP_S, Scene, place_robot, scene_for

APPROACH_LIMIT_S = 10.0
"""Simulated seconds the robot has to reach the alignment before the run gives up."""
AFTER_S = 1.0
"""Walking after the ball, s, after the kick."""
AFTER_SPEED = 0.05
"""Walking after the ball, m/s forward."""
MAX_BEARING_DEG = 30.0
"""Randomised trials: the ball's bearing at the start lies within ± this."""
PLAY_SECONDS = APPROACH_LIMIT_S + AFTER_S + 2.0
"""Simulated seconds one play may take at most (approach, kick and the walk after the ball)."""


class PlayError(KickDesignerError):
    """A kick file ``play`` cannot play."""


@dataclass(frozen=True)
class PlayResult:
    """One play (see the module docstring): m, deg, s."""

    robot: str
    kick: str
    type: str
    approach_m: float
    bearing_deg: float
    distance_m: float | None
    direction_deg: float | None
    align_time_s: float | None
    start_time_s: float | None
    total_time_s: float | None
    fell: bool
    fall_time_s: float | None
    kicked: bool
    sim_time_s: float
    perturbation: dict[str, object] | None = None

    def to_json(self) -> dict[str, object]:
        def num(x: object) -> object:
            if isinstance(x, float):
                return round(x, 6) if math.isfinite(x) else None
            return x

        return {k: num(v) for k, v in asdict(self).items()}


def _yaw(xmat: np.ndarray) -> float:
    return math.atan2(float(xmat[3]), float(xmat[0]))


def _put_ball(scene: Scene, model: mujoco.MjModel, data: mujoco.MjData, xy: np.ndarray) -> None:
    a, d = scene.index.ball_qpos, scene.index.ball_dof
    data.qpos[a : a + 7] = (float(xy[0]), float(xy[1]), scene.ball_radius, 1.0, 0.0, 0.0, 0.0)
    data.qvel[d : d + 6] = 0.0
    mujoco.mj_forward(model, data)


def check_play_kick(kick: Kick, robot: Robot) -> None:
    """:class:`PlayError` unless ``kick`` is a walk-kick with its step sequence for a walking
    ``robot`` (a stationary kick file is not played inside the walk yet)."""
    if not kick.is_walk_kick:
        raise PlayError(
            f"{kick.name}: type {kick.type!r}: play runs walk-kick files (type 'walk_kick', "
            "format kick-designer.kick/2); the stationary kick after a stop is not built yet"
        )
    if robot.spec.walk.step_limit_x_m is None:
        raise PlayError(f"{robot.id} does not walk: its [walk] has no velocity limits")


def play(
    kick: Kick,
    robot: Robot,
    approach: float = 0.5,
    bearing_deg: float = 0.0,
    direction_deg: float | None = None,
    ball_xy: tuple[float, float] | None = None,
    perturbation: Perturbation | None = None,
    after_s: float = AFTER_S,
    timestep: float | None = None,
) -> PlayResult:
    """Play ``kick`` (a walk-kick file) on ``robot`` from ``approach`` m before the ball at
    ``bearing_deg`` (or the ball at ``ball_xy``, m in the stance frame), to be kicked toward
    ``direction_deg`` (the stance frame's x is 0; ``None``: the kick's own direction from the
    starting heading, 0 for a front kick, ∓90° for a side kick to the right or left, so the
    alignment's target keeps the robot facing ahead). ``timestep``: the physics step, s (default
    the scene's 1 ms; :func:`designer.sim.run.check_timestep`). Never raises for what the
    physics does."""
    check_play_kick(kick, robot)
    if not (math.isfinite(approach) and 0.0 <= approach <= 3.0):
        raise OptionError("approach", f"approach {approach!r} m: must lie within [0, 3] m")
    check_simulation(PLAY_SECONDS, 1, "approach")
    assert kick.walk is not None
    spec = front_walk_kick(kick.walk)
    tol = Tolerance(kick.walk.alignment.x, kick.walk.alignment.y, kick.walk.alignment.yaw)
    scene = scene_for(robot)
    ix = scene.index
    model = scene.new_model()
    params = ServoParams.from_platform(robot, model.nu, "dc")
    bodies = np.arange(1, model.nbody)
    bodies = bodies[bodies != ix.ball_body]
    if perturbation is not None:
        perturbation.apply(model, bodies)
        params = params.scaled(perturbation.kp_scale)
    apply_servo_params(model, params)
    ctrl_dt = 1.0 / robot.control_rate
    dt = check_timestep(TIMESTEP_S if timestep is None else timestep, ctrl_dt)
    nsub = max(1, round(ctrl_dt / dt))
    model.opt.timestep = dt
    data = mujoco.MjData(model)
    servo = ServoBank(params, ix.act_of_joint, dt)

    walk = WalkController(robot)
    walk.reset()
    poses = walk.poses()
    q0 = joint_targets(robot, poses, compensate=False)[0][0]
    servo.reset(q0)
    place_robot(scene, model, data, poses.torso[0], q0)
    if ball_xy is None:
        b = math.radians(bearing_deg)
        ball = np.array([approach * math.cos(b), approach * math.sin(b)])
    else:
        ball = np.asarray(ball_xy, dtype=float)
    _put_ball(scene, model, data, ball)
    data.ctrl[:] = servo.goal
    mujoco.mj_step(model, data, nstep=max(1, round(SETTLE_S / dt)))
    if direction_deg is None:  # a side kick's target: the ball sideways, the robot facing ahead
        direction = spec.ball_angle(kick.kick_foot)
    else:
        direction = math.radians(direction_deg)

    toe = float(robot.foot_polygon(kick.kick_foot)[:, 0].max())
    aligner = Aligner(walk, kick.kick_foot, spec, toe, scene.ball_radius, tol)
    touches = np.zeros((model.ngeom, model.ngeom), dtype=bool)
    touches[ix.ball_geom, ix.robot_geoms] = touches[ix.robot_geoms, ix.ball_geom] = True
    fall_cos = math.cos(math.radians(FALL_TILT_DEG))
    fall_z = robot.spec.fall_height_m
    a = ix.ball_qpos
    imu = ImuChannel(perturbation)
    push = perturbation.push if perturbation is not None else None
    align_t = contact_t = walking_t = fell_t = None
    ball0: np.ndarray | None = None
    t = 0.0
    walk.start()
    n_ticks = math.ceil(PLAY_SECONDS / ctrl_dt)
    for tick in range(n_ticks):
        t = tick * ctrl_dt
        if walking_t is None and not aligner.triggered and t > APPROACH_LIMIT_S:
            break
        if not aligner.triggered and walk.last_poses is not None:
            # the ball relative to the robot (torso site), carried into the walk's frame
            planned = walk.last_poses.torso[0]
            actual = (*data.site_xpos[ix.torso_site, :2], _yaw(data.xmat[ix.torso_body]))
            bxy = data.qpos[a : a + 2]
            rel = pose_relative((float(bxy[0]), float(bxy[1]), direction), actual)
            seen_ball = pose_global(rel, (planned[0], planned[1], planned[5]))
            d = aligner.update(seen_ball[:2], float(seen_ball[2]))
            if d.triggered:
                align_t = t
                ball0 = data.qpos[a : a + 2].copy()
        elif walking_t is None and aligner.triggered and align_t is not None:
            if not walk.kicking and t > align_t:
                walking_t = t
                walk.set_command(AFTER_SPEED, 0.0, 0.0)
        elif walking_t is not None and t >= walking_t + after_s:
            break
        sensors = imu.read(read_sensors(ix, data, t))
        target = walk.step(sensors)
        rows = servo.ramp(target, nsub, dt)
        if push is not None:
            on = push.active(t)
            data.xfrc_applied[ix.torso_body, :3] = push.force_n if on else (0.0, 0.0, 0.0)
        for j in range(nsub):
            data.ctrl[:] = rows[j]
            mujoco.mj_step(model, data)
            if align_t is not None and contact_t is None and data.ncon:
                g = data.contact.geom[: data.ncon]
                if touches[g[:, 0], g[:, 1]].any():
                    contact_t = t + (j + 1) * dt
        torso_z = float(data.site_xpos[ix.torso_site][2])
        if torso_z < fall_z or data.xmat[ix.torso_body][8] < fall_cos:
            fell_t = t + ctrl_dt
            break
    distance = heading = None
    if ball0 is not None:
        travel = data.qpos[a : a + 2] - ball0
        distance = float(math.hypot(*travel))
        if distance > 1e-3:
            ang = math.atan2(float(travel[1]), float(travel[0])) - direction
            heading = math.degrees((ang + math.pi) % (2 * math.pi) - math.pi)
    return PlayResult(
        robot=robot.id,
        kick=kick.name,
        type=kick.type,
        approach_m=float(math.hypot(*ball)) if ball_xy is not None else approach,
        bearing_deg=math.degrees(math.atan2(ball[1], ball[0])),
        distance_m=distance,
        direction_deg=heading,
        align_time_s=align_t,
        start_time_s=None if contact_t is None or align_t is None else contact_t - align_t,
        total_time_s=None if walking_t is None or align_t is None else walking_t - align_t,
        fell=fell_t is not None,
        fall_time_s=fell_t,
        kicked=contact_t is not None,
        sim_time_s=t + ctrl_dt,
        perturbation=perturbation.to_json() if perturbation is not None else None,
    )


@dataclass(frozen=True)
class PlaySpec:
    """Everything a worker needs to run play trial ``index`` (picklable)."""

    kick_json: str
    robot_id: str
    robots_dir: str | None
    approach: float
    seed: int
    index: int
    randomize: bool
    timestep: float | None = None


def trial_setup(robot: Robot, seed: int, index: int) -> tuple[float, Perturbation]:
    """Trial ``index`` of ``seed``: the ball's bearing (deg, uniform within
    ±:data:`MAX_BEARING_DEG`) and the walk's perturbation
    (:func:`designer.sim.walk_run.walk_trial_perturbation`, its push within the approach)."""
    from .walk_run import walk_trial_perturbation

    rng = np.random.default_rng([seed, index, 1])
    bearing = float(rng.uniform(-MAX_BEARING_DEG, MAX_BEARING_DEG))
    return bearing, walk_trial_perturbation(robot, seed, index, 3.0)


def run_play_trial(spec: PlaySpec) -> PlayResult:
    """One play trial (in a worker): nominal, or randomised by :func:`trial_setup`."""
    from ..kickfile import parse_kick
    from ..platform import load_robot

    robot = load_robot(spec.robot_id, spec.robots_dir)
    kick = parse_kick(spec.kick_json)
    if not spec.randomize:
        return play(kick, robot, spec.approach, timestep=spec.timestep)
    bearing, pert = trial_setup(robot, spec.seed, spec.index)
    return play(kick, robot, spec.approach, bearing, perturbation=pert, timestep=spec.timestep)


def check_trials(trials: int) -> int:
    """``trials`` if a whole number from 1 up, else :class:`OptionError` naming ``trials``."""
    if not (isinstance(trials, int) and not isinstance(trials, bool) and trials >= 1):
        raise OptionError("trials", f"trials {trials!r}: must be a whole number ≥ 1")
    return trials


def play_trials(
    kick: Kick,
    robot: Robot,
    trials: int,
    approach: float = 0.5,
    seed: int = 0,
    randomize: bool = True,
    jobs: int | None = None,
    timestep: float | None = None,
) -> list[PlayResult]:
    """``trials`` plays on the local pool (:mod:`designer.sim.pool`), in trial order; bounded
    by :func:`designer.limits.check_simulation` for all of them (each :data:`PLAY_SECONDS`)."""
    from ..kickfile import dump_kick
    from . import pool

    check_play_kick(kick, robot)
    check_trials(trials)
    check_simulation(PLAY_SECONDS, trials, "trials")
    text = dump_kick(kick)
    specs = [
        PlaySpec(text, robot.id, str(robot.folder.parent), approach, seed, i, randomize, timestep)
        for i in range(trials)
    ]
    return pool.LocalExecutor().map(run_play_trial, specs, jobs=jobs, what="plays")


def summarize(results: list[PlayResult]) -> dict[str, object]:
    """The ``play --trials --json`` document, shaped like ``simulate --trials --json``."""
    from .result import stats

    return {
        "trials": len(results),
        "falls": sum(r.fell for r in results),
        "kicked": sum(r.kicked for r in results),
        "distance_m": stats([r.distance_m for r in results]),
        "direction_deg": stats([r.direction_deg for r in results]),
        "start_time_s": stats([r.start_time_s for r in results]),
        "total_time_s": stats([r.total_time_s for r in results]),
        "runs": [r.to_json() for r in results],
    }
