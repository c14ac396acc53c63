"""One simulated kick: settle, play the kick at the control rate through the servos, watch the
ball until it stops, and measure (see :class:`designer.sim.result.SimResult`).

Time 0 is the kick command (the first controller tick after settling). Physics steps at
``TIMESTEP_S`` (``SimOptions.timestep``), ``IMPACT_SUBSTEPS`` times finer in the control periods
in which the robot could meet the ball (the impact converges: designer/sim/README.md); the
controller runs every ``1 / control_rate`` s and sees only :class:`designer.sim.sensors.Sensors`.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import partial

import mujoco
import numpy as np

from ..cache import RobotCache, readonly
from ..controllers.stationary import Plan, StationaryKickController, prepare
from ..errors import OptionError
from ..frames import FloatArray
from ..kickfile import Kick
from ..limits import check_simulation
from ..platform import Robot
from ..playable import check_playable
from ..servo_line import ServoBank, ServoModel, ServoParams, check_servo_model
from ..strike import strike_axis
from .perturb import Perturbation, Push
from .record import Recorder, Recording
from .result import SimResult
from .sensors import Sensors, read_sensors
from .servo import apply_servo_params
from .support import SupportMeter, single_support_spans
from .world import (
    SETTLE_S,
    TIMESTEP_S,
    Scene,
    SceneIndex,
    park_ball,
    place_ball,
    place_robot,
    scene_for,
)

ROLL_LIMIT_S = 15.0  # time allowed after the kick for the ball to stop
BALL_STOP_SPEED_MPS = 0.01
BALL_STOP_HOLD_S = 0.2
BALL_SPEED_WINDOW_S = 0.05
SETTLE_ANG_VEL = 0.1  # rad/s
SETTLE_LIN_VEL = 0.02  # m/s
FALL_TILT_DEG = 45.0
MIN_TRAVEL_FOR_HEADING_M = 0.01
STATE = mujoco.mjtState.mjSTATE_INTEGRATION
# Settled stance states of unperturbed runs (read-only), per robot, servo model and stance:
# re-simulating an edited kick (same stance) skips the 0.6 s settle. Perturbed trials change
# the model and always settle.
SETTLED_PER_ROBOT = 4
_SETTLED: RobotCache[FloatArray] = RobotCache("settled stances", SETTLED_PER_ROBOT, 8)
ZMP_SAMPLE_S = 0.02  # the measured ZMP margin is sampled at 50 Hz
BALL_CLEARANCE_M = 0.03  # farther than this from every robot geom, no contact starts in 10 ms
NO_ZMP = np.full(2, math.nan)
IMPACT_SUBSTEPS = 8  # physics steps per base step while the ball is within reach of the robot
MAX_IMPACT_SUBSTEPS = 64
IMPACT_REACH_M = 0.005  # margin of the finer steps' window beyond the motion of one period
MIN_TIMESTEP_S = 2e-5  # finer steps cost minutes per kick and resolve nothing more
HANDOVER_HOLD_S = 0.1  # the robot at rest this long before the ball's roll is left to the field


def check_timestep(timestep_s: float, control_period_s: float) -> float:
    """``timestep_s`` if it lies in [``MIN_TIMESTEP_S``, the control period]; else
    :class:`designer.errors.OptionError` naming ``timestep``."""
    if not (math.isfinite(timestep_s) and MIN_TIMESTEP_S <= timestep_s <= control_period_s):
        raise OptionError(
            "timestep",
            f"timestep {timestep_s:g} s: must be between {MIN_TIMESTEP_S:g} s and the control"
            f" period {control_period_s:g} s",
        )
    return float(timestep_s)


def forget_settled_stances() -> None:
    """Drop the saved settled stances: the next run of every stance settles again."""
    _SETTLED.clear()


@dataclass(frozen=True)
class SimOptions:
    """How to run one kick.

    ``ball_offset`` (dx forward, dy left; m) from where the ball touches the kick foot's edge
    facing the strike (the toe line for a front kick); ``stabilize`` the IMU
    feedback on or off; ``perturbation`` a trial's randomisation; ``push`` an extra push;
    ``time_limit_s`` (default: kick duration + ``ROLL_LIMIT_S``); ``record`` keep time series;
    ``roll_out`` finish the ball's roll in the field model alone once the robot is at rest, no
    push is to come and the ball rolls away clear of it (the same physics, several times faster
    to step); ``servo_model`` ``"dc"`` (default: the servo's DC motor at the supply voltage,
    torque falling linearly with speed to none at the no-load speed) or ``"ideal"`` (full
    torque up to the speed limit, the model before issue 9; :mod:`designer.servo_line`);
    ``timestep`` the physics step, s
    (default ``TIMESTEP_S``; from ``MIN_TIMESTEP_S`` to the control period, else
    :class:`designer.errors.OptionError`); ``impact_substeps`` physics steps per ``timestep``
    in every control period in which a robot geom could meet the ball (1: no finer steps).
    """

    ball_offset: tuple[float, float] = (0.0, 0.0)
    stabilize: bool = True
    perturbation: Perturbation | None = None
    push: Push | None = None
    time_limit_s: float | None = None
    record: bool = False
    roll_out: bool = True
    servo_model: ServoModel = "dc"
    timestep: float | None = None
    impact_substeps: int = IMPACT_SUBSTEPS


@dataclass(frozen=True)
class Run:
    result: SimResult
    recording: Recording | None = field(default=None, repr=False)


def _robot_bodies(scene: Scene) -> np.ndarray:
    bodies = np.arange(1, scene.model.nbody)
    return bodies[bodies != scene.index.ball_body]


@dataclass(frozen=True)
class ServoedModel:
    """A fresh copy of a scene's model, its servos applied: what one run steps.

    ``params`` the platform's servo parameters (scaled by the run's perturbation, if any);
    ``servo`` their bank, reset by the caller; ``dt`` the physics step (s); ``nsub`` whole
    physics steps per control period; ``weight_n`` the robot's weight (N, the ball excluded)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    params: ServoParams
    servo: ServoBank
    servo_model: ServoModel
    dt: float
    nsub: int
    weight_n: float


def servoed_model(
    scene: Scene,
    robot: Robot,
    servo_model: str,
    perturbation: Perturbation | None,
    timestep: float | None,
) -> ServoedModel:
    """A new model of ``scene`` for ``robot``: ``perturbation`` applied to its bodies and servo
    gains, the servos of ``servo_model`` (:func:`designer.servo_line.check_servo_model`) and the
    physics step ``timestep`` (s; default ``TIMESTEP_S``, checked by :func:`check_timestep`
    against the control period ``1 / robot.control_rate``)."""
    ix = scene.index
    model = scene.new_model()
    checked = check_servo_model(servo_model)
    params = ServoParams.from_platform(robot, model.nu, checked)
    bodies = _robot_bodies(scene)
    if perturbation is not None:
        perturbation.apply(model, bodies)
        params = params.scaled(perturbation.kp_scale)
    apply_servo_params(model, params)
    ctrl_dt = 1.0 / robot.control_rate
    dt = check_timestep(timestep if timestep is not None else TIMESTEP_S, ctrl_dt)
    nsub = max(1, round(ctrl_dt / dt))
    model.opt.timestep = dt
    data = mujoco.MjData(model)
    servo = ServoBank(params, ix.act_of_joint, dt)
    weight = float(model.body_mass[bodies].sum()) * 9.81
    return ServoedModel(model, data, params, servo, checked, dt, nsub, weight)


def _clear_of_ball(
    model: mujoco.MjModel, data: mujoco.MjData, ball_geom: int, robot_geoms: np.ndarray
) -> bool:
    """True when every robot geom is over ``BALL_CLEARANCE_M`` from the ball."""
    for g in robot_geoms:
        if mujoco.mj_geomDistance(model, data, ball_geom, int(g), BALL_CLEARANCE_M, None) < (
            BALL_CLEARANCE_M
        ):
            return False
    return True


def _ball_within_reach(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ball_geom: int,
    robot_geoms: np.ndarray,
    reach: FloatArray,
) -> bool:
    """True when some robot geom ``robot_geoms[i]`` is nearer the ball than ``reach[i]`` (m)."""
    for g, r in zip(robot_geoms.tolist(), reach.tolist(), strict=True):
        if mujoco.mj_geomDistance(model, data, ball_geom, g, r, None) < r:
            return True
    return False


class ImpactWindow:
    """Where the physics steps finer: a robot geom could meet the ball within the next control
    period (it is nearer than ``IMPACT_REACH_M`` plus twice what it and the ball moved in the
    last period). The one rule of ``simulate``, ``walk --preview-kick`` and ``play``: an impact
    stepped at ``TIMESTEP_S`` does not converge (the ball's speed changes by several per cent
    at half the step), at ``IMPACT_SUBSTEPS`` times finer it does (designer/sim/README.md).
    Keeps the last period's geom and ball positions (world frame, m)."""

    def __init__(
        self, data: mujoco.MjData, index: SceneIndex, substeps: int = IMPACT_SUBSTEPS
    ) -> None:
        if not (isinstance(substeps, int) and 1 <= substeps <= MAX_IMPACT_SUBSTEPS):
            raise OptionError(
                "impact_substeps",
                f"impact_substeps {substeps!r}: must be a whole number from 1 to"
                f" {MAX_IMPACT_SUBSTEPS}",
            )
        self.substeps = substeps
        self._geoms = np.asarray(index.robot_geoms)
        self._ball_geom = index.ball_geom
        self._ball_q = index.ball_qpos
        self._last_geoms = data.geom_xpos[self._geoms].copy()
        self._last_ball = data.qpos[self._ball_q : self._ball_q + 3].copy()

    def near(self, model: mujoco.MjModel, data: mujoco.MjData, watch: bool = True) -> bool:
        """True when the coming control period should step finer; call once a period, before
        stepping it (``watch`` False: the ball is not in play, only the positions are kept)."""
        geoms = data.geom_xpos[self._geoms]
        ball = data.qpos[self._ball_q : self._ball_q + 3]
        moved = np.linalg.norm(geoms - self._last_geoms, axis=1) + np.linalg.norm(
            ball - self._last_ball
        )
        self._last_geoms, self._last_ball = geoms.copy(), ball.copy()
        if not watch or self.substeps == 1:
            return False
        return _ball_within_reach(
            model, data, self._ball_geom, self._geoms, IMPACT_REACH_M + 2.0 * moved
        )

    def steps(
        self, model: mujoco.MjModel, data: mujoco.MjData, dt: float, nsub: int, watch: bool = True
    ) -> tuple[float, int, bool]:
        """The coming period's physics step (s) and number of steps, and whether it is finer;
        sets ``model.opt.timestep``."""
        near = self.near(model, data, watch)
        step_dt, n = (dt / self.substeps, nsub * self.substeps) if near else (dt, nsub)
        model.opt.timestep = step_dt
        return step_dt, n, near


def _at_rest(qvel: FloatArray) -> bool:
    """The robot's floating base moves slower than the settle thresholds."""
    v, w = qvel[0:3], qvel[3:6]
    return math.sqrt(float(w @ w)) < SETTLE_ANG_VEL and math.sqrt(float(v @ v)) < SETTLE_LIN_VEL


def _rolling_away(data: mujoco.MjData, ix: SceneIndex) -> bool:
    """The ball moves away from the torso, in the ground plane."""
    a, d = ix.ball_qpos, ix.ball_dof
    away = data.qpos[a : a + 2] - data.xpos[ix.torso_body, :2]
    return float(away @ data.qvel[d : d + 2]) > 0.0


def roll_out(
    field: mujoco.MjModel,
    data: mujoco.MjData,
    ix: SceneIndex,
    first_tick: int,
    n_ticks: int,
    ctrl_dt: float,
    nsub: int,
    record: Callable[[float], None] | None = None,
) -> tuple[float, float | None]:
    """Continue the ball of the scene ``data`` alone on ``field`` (turf + ball) from control
    tick ``first_tick`` until it has stopped for ``BALL_STOP_HOLD_S`` or ``n_ticks``; the
    ball's final state is written back into ``data``. ``record(t)`` is called at the start of
    every tick, as the scene's loop does. Returns (start time of the last tick s, time the
    ball stopped s or None)."""
    a, d = ix.ball_qpos, ix.ball_dof
    fdata = mujoco.MjData(field)
    fdata.time = data.time
    fdata.qpos[:] = data.qpos[a : a + 7]
    fdata.qvel[:] = data.qvel[d : d + 6]
    fdata.qacc_warmstart[:] = data.qacc_warmstart[d : d + 6]
    stopped_since = None
    t = (first_tick - 1) * ctrl_dt
    for tick in range(first_tick, n_ticks):
        t = tick * ctrl_dt
        data.qpos[a : a + 7] = fdata.qpos
        if record is not None:
            record(t)
        mujoco.mj_step(field, fdata, nstep=nsub)
        now = t + ctrl_dt
        if math.hypot(float(fdata.qvel[0]), float(fdata.qvel[1])) < BALL_STOP_SPEED_MPS:
            stopped_since = now if stopped_since is None else stopped_since
            if now - stopped_since >= BALL_STOP_HOLD_S:
                break
        else:
            stopped_since = None
    data.qpos[a : a + 7] = fdata.qpos
    data.qvel[d : d + 6] = fdata.qvel
    return t, stopped_since


def imu_error(sensors: Sensors, pert: Perturbation, noise: np.random.Generator | None) -> Sensors:
    """``sensors`` with the trial's gyro bias and (when ``noise`` is given) white noise of
    ``pert.gyro_noise_rps`` rms added to the gyro (rad/s, IMU frame)."""
    gyro = sensors.gyro + np.asarray(pert.gyro_bias_rps)
    if noise is not None:
        gyro = gyro + noise.normal(0.0, pert.gyro_noise_rps, 3)
    return replace(sensors, gyro=gyro)


class ImuChannel:
    """What a controller reads of the IMU in a run: without a perturbation the reading itself;
    with one, the reading with the trial's gyro bias and noise (:func:`imu_error`), seen
    ``pert.sensor_delay_ticks`` control periods late. One per run (the noise restarts with it)."""

    def __init__(self, pert: Perturbation | None) -> None:
        self._pert = pert
        self._noise = pert.gyro_noise() if pert is not None and pert.gyro_noise_rps > 0 else None
        delay = pert.sensor_delay_ticks if pert is not None else 0
        self._seen: deque[Sensors] = deque(maxlen=delay + 1)  # oldest first

    def read(self, sensors: Sensors) -> Sensors:
        """The reading the controller sees this period, given the true one."""
        if self._pert is None:
            return sensors
        self._seen.append(imu_error(sensors, self._pert, self._noise))
        return self._seen[0]


def ball_offset_turned(
    scene: Scene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    side: str,
    axis: tuple[float, float],
    offset: FloatArray,
    pert: Perturbation,
) -> FloatArray:
    """The ball offset (dx, dy; m) that puts the ball at ``offset`` from touching the ``side``
    foot's striking edge, turned by ``pert.ball_bearing_deg`` about the torso's vertical axis,
    and then moved out along ``axis`` until it no longer lies inside the foot (a robot that
    walks too close nudges the ball ahead of its toe)."""
    c0 = place_ball(scene, model, data, side, (0.0, 0.0), axis)[:2]
    pivot = data.xpos[scene.index.torso_body, :2]
    a = math.radians(pert.ball_bearing_deg)
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    turned = pivot + R @ (c0 + offset - pivot) - c0
    u = np.asarray(axis, dtype=float)
    return turned - min(float(turned @ u), 0.0) * u


def _tilted(xmat: FloatArray, limit_cos: float) -> bool:
    return xmat[8] < limit_cos  # torso z axis against world z


def simulate(
    kick: Kick, robot: Robot, options: SimOptions | None = None, plan: Plan | None = None
) -> Run:
    """Simulate ``kick`` on ``robot``; never raises for what the physics does (falls, misses).

    Raises :class:`designer.errors.WorkLimitError` beyond :data:`designer.limits.MAX_SIM_SECONDS`
    and :class:`designer.errors.NotPlayableError` for a kick type without a controller yet.
    """
    check_playable(kick)
    check_simulation(kick.duration, 1, field="duration")
    opts = options or SimOptions()
    scene = scene_for(robot)
    ix = scene.index
    plan = plan or prepare(robot, kick)
    traj = plan.trajectory
    pert = opts.perturbation

    built = servoed_model(scene, robot, opts.servo_model, pert, opts.timestep)
    model, data, params, servo = built.model, built.data, built.params, built.servo
    servo_model, dt, nsub, weight = built.servo_model, built.dt, built.nsub, built.weight_n
    ctrl_dt = nsub * dt  # a whole number of physics steps per control period

    # settle at the stance, then put the ball in front of the kick foot
    servo.reset(traj.q[0])

    def settle() -> FloatArray:
        place_robot(scene, model, data, traj.torso[0], traj.q[0])
        park_ball(scene, data)
        data.ctrl[:] = servo.goal
        mujoco.mj_step(model, data, nstep=max(1, round(SETTLE_S / dt)))
        state = np.empty(mujoco.mj_stateSize(model, STATE))
        mujoco.mj_getState(model, data, state, STATE)
        return readonly(state)

    if pert is not None:
        settled = settle()
    else:
        stance = (servo_model, dt, traj.q[0].tobytes(), traj.torso[0].tobytes())
        settled = _SETTLED.get(robot, settle, stance)
    # every run starts from the saved state, settled just now or earlier: identical numbers
    mujoco.mj_resetData(model, data)
    mujoco.mj_setState(model, data, settled, STATE)
    mujoco.mj_forward(model, data)
    offset = np.asarray(opts.ball_offset, dtype=float)
    axis = strike_axis(kick)
    if pert is not None:
        offset = ball_offset_turned(
            scene, model, data, kick.kick_foot, axis, offset + pert.ball_offset_m, pert
        )
    ball0 = place_ball(
        scene, model, data, kick.kick_foot, (float(offset[0]), float(offset[1])), axis
    )

    controller = StationaryKickController(robot, stabilize=opts.stabilize)
    controller.reset(plan)
    pushes = [p for p in (opts.push, pert.push if pert else None) if p is not None]
    duration = float(traj.t[-1])
    limit = opts.time_limit_s if opts.time_limit_s is not None else duration + ROLL_LIMIT_S
    n_ticks = math.ceil(limit / ctrl_dt)
    recorder = Recorder(model, robot, n_ticks + 1) if opts.record else None
    meter = SupportMeter(scene, weight)

    touches_ball = np.zeros((model.ngeom, model.ngeom), dtype=bool)  # [g1, g2]: robot-ball
    touches_ball[ix.ball_geom, ix.robot_geoms] = touches_ball[ix.robot_geoms, ix.ball_geom] = True
    # the P law saturates once the position error exceeds limit / kp
    sat_err = servo.saturation_error
    max_err = np.zeros(model.nu)
    window = ImpactWindow(data, ix, opts.impact_substeps)
    substeps = window.substeps
    lengths = np.zeros((nsub * substeps, model.nu))
    robot_geoms = np.asarray(ix.robot_geoms)
    saturated_s = 0.0
    ball_geom, ball_q, ball_v = ix.ball_geom, ix.ball_qpos, ix.ball_dof
    fall_cos = math.cos(math.radians(FALL_TILT_DEG))
    fall_z = robot.spec.fall_height_m

    contact_t: float | None = None
    contact_body: str | None = None
    ball_speed = 0.0
    fell_t: float | None = None
    settled_t: float | None = None
    stopped_since: float | None = None
    zmp_min = math.inf
    spans = list(single_support_spans(kick))  # still to come, judged at each tick's end
    cop_min, tilt_max = math.inf, -math.inf
    zmp_every = max(1, round(ZMP_SAMPLE_S / ctrl_dt))
    t = 0.0
    tick = 0
    imu = ImuChannel(pert)
    for tick in range(n_ticks):
        t = tick * ctrl_dt
        sensors = imu.read(read_sensors(ix, data, t))
        target = controller.step(sensors)
        step_dt, n_steps, near = window.steps(model, data, dt, nsub)
        rows = servo.ramp(target, n_steps, step_dt)
        if pushes:
            force = np.zeros(3)
            for p in pushes:
                if p.active(t):
                    force += p.force_n
            data.xfrc_applied[ix.torso_body, :3] = force
        if recorder is not None:
            cop = meter.measure(model, data)[0] if t <= duration else np.full(2, math.nan)
            recorder.add(t, data, sensors, target, cop)
        constant = np.array_equal(rows[0], rows[-1])
        if constant and (
            contact_t is not None
            or (not near and _clear_of_ball(model, data, ball_geom, robot_geoms))
        ):
            # goals reached and no ball contact can start within the period: one MuJoCo call
            data.ctrl[:] = rows[-1]
            mujoco.mj_step(model, data, nstep=n_steps)
            lengths[:] = data.actuator_length
            rows = rows[-1:]
        else:
            for j in range(len(rows)):
                data.ctrl[:] = rows[j]
                mujoco.mj_step(model, data)
                lengths[j] = data.actuator_length
                if contact_t is None and data.ncon:
                    g = data.contact.geom
                    hit = touches_ball[g[:, 0], g[:, 1]].nonzero()[0]
                    if hit.size:
                        contact_t = t + (j + 1) * step_dt
                        mine = int(g[hit[0]].sum()) - ball_geom  # the robot geom of the pair
                        body = model.geom_bodyid[mine]
                        contact_body = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body)
        # servo demand of the period, all steps at once (a bulk step is judged at its end)
        err = np.abs(rows - lengths[: len(rows)])
        np.maximum(max_err, err.max(axis=0), out=max_err)
        over = (err > sat_err).any(axis=1)
        saturated_s += int(over.sum()) * step_dt * (n_steps if len(rows) == 1 else 1)
        now = t + ctrl_dt
        ball_vel = data.qvel[ball_v : ball_v + 2]
        speed = math.hypot(float(ball_vel[0]), float(ball_vel[1]))
        if contact_t is not None and now <= contact_t + BALL_SPEED_WINDOW_S + 1e-9:
            ball_speed = max(ball_speed, speed)
        if fell_t is None:
            torso_z = float(data.site_xpos[ix.torso_site][2])
            if torso_z < fall_z or _tilted(data.xmat[ix.torso_body], fall_cos):
                fell_t = now
        if fell_t is None and spans:
            while spans and now > spans[0][1] + 1e-9:
                spans.pop(0)
            if spans and now >= spans[0][0] - 1e-9:
                margin, tilt = meter.single_support(model, data, spans[0][2])
                if not math.isnan(margin):
                    cop_min, tilt_max = min(cop_min, margin), max(tilt_max, tilt)
        if fell_t is None and now <= duration and tick % zmp_every == 0:
            margin = meter.measure(model, data)[1]
            if not math.isnan(margin):
                zmp_min = min(zmp_min, margin)
        at_rest = controller.done and fell_t is None and _at_rest(data.qvel)
        if at_rest and settled_t is None:
            settled_t = now
        if speed < BALL_STOP_SPEED_MPS:
            stopped_since = now if stopped_since is None else stopped_since
        else:
            stopped_since = None
        ball_stopped = stopped_since is not None and now - stopped_since >= BALL_STOP_HOLD_S
        if controller.done and ball_stopped and (settled_t is not None or fell_t is not None):
            break
        if (
            opts.roll_out
            and at_rest
            and settled_t is not None
            and now - settled_t >= HANDOVER_HOLD_S
            and all(p.time_s + p.duration_s <= now for p in pushes)
            and _rolling_away(data, ix)
            and _clear_of_ball(model, data, ball_geom, robot_geoms)
        ):
            # The robot stands still and the ball rolls away from it: nothing can touch the
            # ball any more, so the rest of its roll runs in the field model alone (the same
            # contact parameters; the two motions no longer interact), the robot held still.
            field = scene.field.__copy__()
            field.opt.timestep = dt
            if pert is not None:
                pert.apply_friction(field)
            record = (
                partial(recorder.add, data=data, sensors=sensors, ctrl=target, zmp=NO_ZMP)
                if recorder is not None
                else None
            )
            t, stopped_since = roll_out(field, data, ix, tick + 1, n_ticks, ctrl_dt, nsub, record)
            break
    end_t = t + ctrl_dt
    data.xfrc_applied[:] = 0.0
    model.opt.timestep = dt

    ball1 = data.qpos[ball_q : ball_q + 3].copy()
    travel = ball1[:2] - ball0[:2]
    distance = float(np.hypot(*travel))
    heading = (
        math.degrees(math.atan2(travel[1], travel[0]))
        if distance >= MIN_TRAVEL_FOR_HEADING_M
        else None
    )
    max_ratio = max_err / sat_err
    worst = int(np.argmax(max_ratio))
    worst_joint = mujoco.mj_id2name(
        model, mujoco.mjtObj.mjOBJ_JOINT, int(model.actuator_trnid[worst, 0])
    )
    warnings = []
    if not bool(np.all(traj.reachable)):
        bad = int(np.count_nonzero(~traj.reachable))
        warnings.append(f"{bad} trajectory samples are out of the legs' reach")
    torque_warning = bool(max_ratio[worst] > 1.0)
    if torque_warning:
        warnings.append(
            f"servo {worst_joint} was asked for {max_ratio[worst]:.2f} x its stall torque"
            f" ({robot.spec.servo.name}, {params.torque_limit[worst]:.3g} N·m at the joint):"
            f" it saturated for {saturated_s:.2f} s in all"
        )
    if contact_t is None:
        warnings.append("the robot never touched the ball")
    result = SimResult(
        distance_m=distance,
        direction_deg=heading,
        ball_speed_mps=ball_speed,
        start_time_s=contact_t,
        total_time_s=settled_t if fell_t is None else None,
        fell=fell_t is not None,
        max_torque_ratio=float(max_ratio[worst]),
        zmp_margin_min_m=zmp_min if math.isfinite(zmp_min) else None,
        cop_margin_min_m=cop_min if math.isfinite(cop_min) else None,
        support_tilt_max_deg=tilt_max if math.isfinite(tilt_max) else None,
        kick=kick.name,
        robot=robot.id,
        stabilized=opts.stabilize,
        servo_model=servo_model,
        ball_stopped=stopped_since is not None,
        contact_body=contact_body,
        max_torque_joint=worst_joint,
        saturated_time_s=saturated_s,
        torque_warning=torque_warning,
        fall_time_s=fell_t,
        sim_time_s=end_t,
        ball_start_m=(float(ball0[0]), float(ball0[1])),
        ball_end_m=(float(ball1[0]), float(ball1[1])),
        warnings=tuple(warnings),
        perturbation=pert.to_json() if pert is not None else None,
    )
    recording = recorder.finish(result, kick) if recorder is not None else None
    return Run(result=result, recording=recording)
