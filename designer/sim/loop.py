"""The simulation loop, once: the servoed model a run steps and one control tick.

:func:`servoed_model` builds what a run steps (a copy of the scene's model, the platform's
servos written into it, a trial's perturbation applied, the physics step checked);
:func:`settle` stands the robot at a pose under its servos. :meth:`Loop.tick` is one control
period: the sensors (the IMU as a trial's perturbation makes it read, :class:`ImuChannel`),
the controller's step (:class:`designer.feedback.protocol.Controller`), the servo goals
ramped toward its targets, the pushes on the torso, and the physics steps of the period,
``IMPACT_SUBSTEPS`` times finer while a robot geom could meet the ball (:class:`ImpactWindow`),
watching for the first robot–ball contact; :meth:`Loop.fallen` is the fall test. ``simulate``,
the walk, ``play`` and the live walk are configurations of it (designer/sim/README.md). Once
nothing can touch the ball any more, :func:`roll_out` finishes its roll on the field alone.

Units: s, m, rad; world frame.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import NamedTuple

import mujoco
import numpy as np

from ..errors import OptionError
from ..feedback.protocol import Controller
from ..frames import FloatArray
from ..robot.platform import Robot
from ..robot.playing_field import Ball, Surface, rolling_torque_nm
from ..robot.servo_line import ServoBank, ServoModel, ServoParams, check_servo_model
from .contact_log import ContactLog
from .perturb import Perturbation, Push
from .sensors import Sensors, read_sensors
from .servo import apply_servo_params
from .world import SETTLE_S, TIMESTEP_S, Scene, SceneIndex, park_ball, place_robot, put_ball

IMPACT_SUBSTEPS = 16  # physics steps per base step while the ball is within reach of the robot
MAX_IMPACT_SUBSTEPS = 64
IMPACT_REACH_M = 0.005  # margin of the finer steps' window beyond the motion of one period
MIN_TIMESTEP_S = 2e-5  # finer steps cost minutes per kick and resolve nothing more
BALL_CLEARANCE_M = 0.03  # farther than this from every robot geom, no contact starts in 10 ms
BOUNCE_SPEED_MPS = 0.05
"""A ball within reach of the ground moving up or down faster than this bounces: its impact on
the ground steps finer too (a rolling ball's vertical speed is ~0)."""
FALL_TILT_DEG = 45.0
"""A robot whose torso is tilted past this from the vertical (or below ``fall_height_m``) fell."""
FALL_COS = math.cos(math.radians(FALL_TILT_DEG))
ROLL_LIMIT_S = 15.0  # time allowed after the kick for the ball to stop
BALL_STOP_SPEED_MPS = 0.01
BALL_STOP_HOLD_S = 0.2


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


@dataclass(frozen=True)
class ServoedModel:
    """A fresh copy of a scene's model, its servos applied: what one run steps.

    ``params`` the platform's servo parameters (scaled by the run's perturbation, if any);
    ``servo`` their bank, reset by :func:`settle`; ``dt`` the physics step (s); ``nsub`` whole
    physics steps per control period; ``weight_n`` the robot's weight (N, the ball excluded)."""

    scene: Scene
    model: mujoco.MjModel
    data: mujoco.MjData
    params: ServoParams
    servo: ServoBank
    servo_model: ServoModel
    dt: float
    nsub: int
    weight_n: float


def robot_bodies(scene: Scene) -> np.ndarray:
    """The scene's body ids of the robot (the world and the ball excluded)."""
    bodies = np.arange(1, scene.model.nbody)
    return bodies[bodies != scene.index.ball_body]


def servoed_model(
    scene: Scene,
    robot: Robot,
    servo_model: str = "dc",
    perturbation: Perturbation | None = None,
    timestep: float | None = None,
) -> ServoedModel:
    """A new model of ``scene`` for ``robot``: ``perturbation`` applied to its bodies and servo
    gains, the servos of ``servo_model`` (:func:`designer.robot.servo_line.check_servo_model`) and
    the physics step ``timestep`` (s; default ``TIMESTEP_S``, checked by :func:`check_timestep`
    against the control period ``1 / robot.control_rate``)."""
    model = scene.new_model()
    checked = check_servo_model(servo_model)
    params = ServoParams.from_platform(robot, model.nu, checked)
    bodies = robot_bodies(scene)
    if perturbation is not None:
        perturbation.apply(model, bodies)
        params = params.scaled(perturbation.kp_scale)
    apply_servo_params(model, params)
    ctrl_dt = 1.0 / robot.control_rate
    dt = check_timestep(timestep if timestep is not None else TIMESTEP_S, ctrl_dt)
    nsub = max(1, round(ctrl_dt / dt))
    model.opt.timestep = dt
    data = mujoco.MjData(model)
    servo = ServoBank(params, scene.index.act_of_joint, dt)
    weight = float(model.body_mass[bodies].sum()) * 9.81
    return ServoedModel(scene, model, data, params, servo, checked, dt, nsub, weight)


def settle(
    built: ServoedModel,
    torso: FloatArray,
    q: FloatArray,
    ball_xy: tuple[float, float] | FloatArray | None = None,
) -> None:
    """Stand the robot of ``built`` at ``torso`` (x, y, z, roll, pitch, yaw) and joint angles
    ``q`` (rad, ``robot.joint_names`` order), its servo goals there, the ball at rest at
    ``ball_xy`` (m; None: parked behind the robot), and step ``SETTLE_S`` s under the servos."""
    scene, model, data = built.scene, built.model, built.data
    built.servo.reset(q)
    place_robot(scene, model, data, torso, q)
    if ball_xy is None:
        park_ball(scene, data)
    else:
        put_ball(scene, model, data, ball_xy)
    data.ctrl[:] = built.servo.goal
    mujoco.mj_step(model, data, nstep=max(1, round(SETTLE_S / built.dt)))


def clear_of_ball(
    model: mujoco.MjModel, data: mujoco.MjData, ball_geom: int, robot_geoms: np.ndarray
) -> bool:
    """True when every robot geom is over ``BALL_CLEARANCE_M`` from the ball."""
    for g in robot_geoms:
        if mujoco.mj_geomDistance(model, data, ball_geom, int(g), BALL_CLEARANCE_M, None) < (
            BALL_CLEARANCE_M
        ):
            return False
    return True


def ball_distances(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    ball_geom: int,
    robot_geoms: Sequence[int],
    reach: Sequence[float],
) -> list[float]:
    """Per robot geom ``robot_geoms[i]``, its distance to the ball (m, MuJoCo's
    ``mj_geomDistance`` at the last forward pass's positions), or ``reach[i]`` when farther."""
    return [
        mujoco.mj_geomDistance(model, data, ball_geom, g, r, None)
        for g, r in zip(robot_geoms, reach, strict=True)
    ]


ROLL_CONTACT_M = 0.001
"""The ball rolls on the ground (and its rolling resistance acts) while its lowest point is this
close to it, m."""


@dataclass(frozen=True)
class RollingResistance:
    """The ball's rolling resistance as a torque (N·m, world frame) against its horizontal spin,
    set before each control period (:meth:`apply`): ``torque_nm`` =
    :func:`designer.robot.playing_field.rolling_torque_nm`, a constant deceleration whatever the
    speed (MuJoCo's rolling friction is a soft constraint that fades at low speed in the
    pyramidal cone; designer/sim/README.md). ``body``, ``qpos``, ``dof``: the ball's body and
    free joint addresses; ``contact_inertia`` m·r²·(1 + k), the ball's inertia about its contact
    point (kg·m²), which bounds the torque so that it stops the spin within a period but never
    reverses it."""

    body: int
    qpos: int
    dof: int
    radius: float
    torque_nm: float
    contact_inertia: float

    @classmethod
    def of(
        cls,
        ball: Ball,
        surface: Surface,
        addresses: tuple[int, int, int],
        perturbation: Perturbation | None = None,
    ) -> RollingResistance:
        """The resistance of ``ball`` on ``surface`` at ``addresses`` (body, qpos, dof: in a
        scene or its field model), scaled as a trial scales the contact friction (turf wear and
        humidity move both)."""
        scale = perturbation.friction_scale if perturbation is not None else 1.0
        torque = rolling_torque_nm(ball, surface) * scale
        inertia = ball.mass_kg * ball.radius_m**2 * (1.0 + ball.inertia_factor)
        return cls(*addresses, ball.radius_m, torque, inertia)

    def apply(self, data: mujoco.MjData, period_s: float) -> None:
        """Set ``data.xfrc_applied[body]``'s torque for the coming ``period_s`` (s): against the
        horizontal spin while the ball touches the ground, none in the air."""
        torque = data.xfrc_applied[self.body, 3:6]
        a = self.qpos
        if data.qpos[a + 2] - self.radius > ROLL_CONTACT_M:
            torque[:] = 0.0
            return
        rot = np.empty(9)
        mujoco.mju_quat2Mat(rot, data.qpos[a + 3 : a + 7])
        spin = rot.reshape(3, 3) @ data.qvel[self.dof + 3 : self.dof + 6]  # world frame
        rate = math.hypot(float(spin[0]), float(spin[1]))
        if rate == 0.0:
            torque[:] = 0.0
            return
        size = min(self.torque_nm, rate * self.contact_inertia / period_s)
        torque[:2] = -size * spin[:2] / rate
        torque[2] = 0.0


def bouncing(height_m: float, vz_mps: float, moved_m: float) -> bool:
    """The ball (its lowest point ``height_m`` above the ground, vertical speed ``vz_mps``,
    moved ``moved_m`` in the last period) may meet the ground in a bounce within the coming
    period."""
    return abs(vz_mps) > BOUNCE_SPEED_MPS and height_m < IMPACT_REACH_M + 2.0 * moved_m


class ImpactWindow:
    """Where the physics steps finer: a robot geom could meet the ball within the next control
    period (it is nearer than ``IMPACT_REACH_M`` plus twice what it and the ball moved in the
    last period). An impact stepped at ``TIMESTEP_S`` does not converge (the ball's speed
    changes by several per cent at half the step), at ``IMPACT_SUBSTEPS`` times finer it does
    (designer/sim/README.md). Keeps the last period's geom and ball positions (world frame, m)."""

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
        self._geom_ids: list[int] = self._geoms.tolist()
        self._ball_geom = index.ball_geom
        self._ball_q = index.ball_qpos
        self._ball_vz = index.ball_dof + 2
        self._last_geoms = data.geom_xpos[self._geoms].copy()
        self._last_ball = data.qpos[self._ball_q : self._ball_q + 3].copy()
        self.clear = True
        """Every robot geom was over ``BALL_CLEARANCE_M`` from the ball at the last
        :meth:`near` asked to judge it (True when it was not asked)."""

    def near(
        self, model: mujoco.MjModel, data: mujoco.MjData, watch: bool = True, clear: bool = False
    ) -> bool:
        """True when the coming control period should step finer; call once a period, before
        stepping it (``watch`` False: the ball is not in play, only the positions are kept).
        ``clear``: also judge whether every robot geom is over ``BALL_CLEARANCE_M`` from the
        ball (:attr:`clear`, the test of :func:`clear_of_ball`), from the same distances."""
        geoms = data.geom_xpos[self._geoms]
        ball = data.qpos[self._ball_q : self._ball_q + 3]
        # numpy.linalg.norm's own sums (the same numbers), without its per-call overhead
        d, b = geoms - self._last_geoms, ball - self._last_ball
        ball_moved = math.sqrt(b.dot(b))
        moved = np.sqrt(np.add.reduce(d * d, axis=1)) + ball_moved
        self._last_geoms, self._last_ball = geoms, ball.copy()  # geoms: a new array
        self.clear = True
        watch = watch and self.substeps > 1
        if not (watch or clear):
            return False
        radius = float(model.geom_size[self._ball_geom, 0])
        bounce = watch and bouncing(
            float(ball[2]) - radius, float(data.qvel[self._ball_vz]), ball_moved
        )
        reach = (IMPACT_REACH_M + 2.0 * moved).tolist()
        limit = [max(r, BALL_CLEARANCE_M) for r in reach] if clear else reach
        dist = ball_distances(model, data, self._ball_geom, self._geom_ids, limit)
        if clear:
            self.clear = min(dist) >= BALL_CLEARANCE_M
        return bounce or (watch and any(x < r for x, r in zip(dist, reach, strict=True)))

    def steps(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        dt: float,
        nsub: int,
        watch: bool = True,
        clear: bool = False,
    ) -> tuple[float, int, bool]:
        """The coming period's physics step (s) and number of steps, and whether it is finer;
        sets ``model.opt.timestep`` (``clear``: see :meth:`near`)."""
        near = self.near(model, data, watch, clear)
        step_dt, n = (dt / self.substeps, nsub * self.substeps) if near else (dt, nsub)
        model.opt.timestep = step_dt
        return step_dt, n, near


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


DEMAND_BUFFER_ROWS = 4096
"""Physics steps whose servo goals and positions :class:`ServoDemand` keeps before judging them
together (one numpy pass over many periods instead of one a period)."""


class ServoDemand:
    """What the servos' P law asked for over a run: per actuator the largest position error
    |goal − q| (rad), and the time (s) in which some servo was asked for more than its stall
    torque (an error beyond :attr:`designer.robot.servo_line.ServoBank.saturation_error`).

    Each period's goals and the positions after its steps are kept (:meth:`lengths`,
    :meth:`add`) and judged in batches of up to ``DEMAND_BUFFER_ROWS`` steps, the periods'
    saturated times summed in period order; :attr:`max_error`, :attr:`saturated_s` and
    :attr:`ratio` judge what is kept first (read them between periods: a period's positions
    are kept from :meth:`lengths` to :meth:`add`)."""

    def __init__(self, servo: ServoBank, rows: int) -> None:
        self.saturation_error = servo.saturation_error
        nu = len(self.saturation_error)
        capacity = max(rows, DEMAND_BUFFER_ROWS)
        self._goals = np.empty((capacity, nu))
        self._lengths = np.empty((capacity, nu))
        self._used = 0
        self._periods: list[tuple[int, float, int]] = []  # rows, step s, steps a row stands for
        self._max_error = np.zeros(nu)
        self._saturated_s = 0.0

    def lengths(self, rows: int) -> FloatArray:
        """Where the coming period writes the actuators' positions after each of its ``rows``
        physics steps (rad; a view of the kept batch, judged first if it is full)."""
        if self._used + rows > len(self._lengths):
            self._judge()
        return self._lengths[self._used : self._used + rows]

    def add(self, rows: FloatArray, step_dt: float, n_steps: int) -> None:
        """Keep the period's goals ``rows`` (one row: ``n_steps`` steps in one call, judged at
        their end), to be judged against the positions written in :meth:`lengths`."""
        n, used = len(rows), self._used
        self._goals[used : used + n] = rows
        self._periods.append((n, step_dt, n_steps if n == 1 else 1))
        self._used = used + n

    def _judge(self) -> None:
        """Judge the kept periods and empty the batch."""
        used = self._used
        if not used:
            return
        err = np.abs(self._goals[:used] - self._lengths[:used])
        np.maximum(self._max_error, err.max(axis=0), out=self._max_error)
        over = (err > self.saturation_error).any(axis=1)
        starts = np.cumsum([0] + [n for n, _, _ in self._periods[:-1]])
        counts = np.add.reduceat(over, starts, dtype=np.intp).tolist()
        total = self._saturated_s
        for count, (_, step_dt, weight) in zip(counts, self._periods, strict=True):
            total += count * step_dt * weight
        self._saturated_s = total
        self._used = 0
        self._periods.clear()

    @property
    def max_error(self) -> FloatArray:
        """Per actuator, the largest |goal − q| so far, rad."""
        self._judge()
        return self._max_error

    @property
    def saturated_s(self) -> float:
        """The time in which some servo was asked for more than its stall torque so far, s."""
        self._judge()
        return self._saturated_s

    @property
    def ratio(self) -> FloatArray:
        """Per actuator, the largest P torque asked for over the stall torque."""
        return self.max_error / self.saturation_error


def push_force(pushes: Sequence[Push], t: float) -> FloatArray:
    """The sum of the ``pushes`` active at ``t`` (3,), N, world frame."""
    force = np.zeros(3)
    for p in pushes:
        if p.active(t):
            force += p.force_n
    return force


class Period(NamedTuple):
    """One control period stepped: the ``sensors`` the controller saw and its ``target`` (rad,
    ``robot.joint_names`` order); ``near`` the physics stepped finer; ``contact_t`` the time (s)
    of the first robot–ball contact in it while watched (None: none), ``contact_geom`` its
    robot geom (-1: none)."""

    sensors: Sensors
    target: FloatArray
    near: bool
    contact_t: float | None
    contact_geom: int


class Loop:
    """One run's control ticks on ``built``: ``perturbation`` (its IMU error; its push among
    ``pushes``, the forces on the torso), ``impact_substeps`` (1: never finer), and ``bulk``
    (no ball contact can start in a period stepped at the base step with every robot geom over
    ``BALL_CLEARANCE_M`` from the ball, so its steps are not searched for one; if its goals
    also stay put, it is stepped in one MuJoCo call, and ``demand`` judges it at its end),
    ``contacts`` (every watched physics step's robot–ball contacts logged).
    Set before a tick: :attr:`fine` (the
    ball is in play: step finer near it) and :attr:`watch_contact` (look for robot–ball
    contacts). Create it once the ball is placed (the impact window starts from there)."""

    def __init__(
        self,
        built: ServoedModel,
        perturbation: Perturbation | None = None,
        pushes: Sequence[Push] = (),
        impact_substeps: int = IMPACT_SUBSTEPS,
        bulk: bool = False,
        demand: bool = False,
        contacts: ContactLog | None = None,
    ) -> None:
        self.built = built
        self.index = ix = built.scene.index
        self.model, self.data, self.servo = built.model, built.data, built.servo
        self.imu = ImuChannel(perturbation)
        self.window = ImpactWindow(built.data, ix, impact_substeps)
        self.pushes = tuple(pushes)
        self.bulk = bulk
        self.demand = (
            ServoDemand(built.servo, built.nsub * self.window.substeps) if demand else None
        )
        self.fine = True
        self.watch_contact = False
        self.contacts = contacts
        robot = built.scene.robot
        addresses = (ix.ball_body, ix.ball_qpos, ix.ball_dof)
        self.rolling = RollingResistance.of(robot.ball, robot.surface, addresses, perturbation)
        self.fall_z = built.scene.robot.spec.fall_height_m
        self._robot_geoms = np.asarray(ix.robot_geoms)
        touches = np.zeros((self.model.ngeom, self.model.ngeom), dtype=bool)  # [g1, g2]
        touches[ix.ball_geom, ix.robot_geoms] = touches[ix.robot_geoms, ix.ball_geom] = True
        self._touches: list[list[bool]] = touches.tolist()
        self._ctrl, self._length = self.data.ctrl, self.data.actuator_length

    def tick(
        self,
        controller: Controller,
        t: float,
        before_physics: Callable[[Sensors, FloatArray], None] | None = None,
    ) -> Period:
        """The control period starting at ``t`` (s): sensors, ``controller.step``, then
        ``before_physics(sensors, target)`` (a recorder, a ball placed), then the physics."""
        sensors = self.imu.read(read_sensors(self.index, self.data, t))
        target = controller.step(sensors)
        if before_physics is not None:
            before_physics(sensors, target)
        return self.physics(sensors, target, t)

    def physics(self, sensors: Sensors, target: FloatArray, t: float) -> Period:
        """Step the control period starting at ``t`` toward ``target`` (see :meth:`tick`)."""
        model, data, built, bulk = self.model, self.data, self.built, self.bulk
        watch = self.watch_contact
        step_dt, n_steps, near = self.window.steps(
            model, data, built.dt, built.nsub, self.fine, clear=watch and bulk
        )
        self.rolling.apply(data, step_dt * n_steps)
        rows = self.servo.ramp(target, n_steps, step_dt)
        if self.pushes:
            data.xfrc_applied[self.index.torso_body, :3] = push_force(self.pushes, t)
        demand = self.demand
        lengths = demand.lengths(len(rows)) if demand is not None else None
        contact_t, geom = None, -1
        if watch and not (bulk and not near and self.window.clear):
            # a ball contact can start in this period: look for it after every step
            contact_t, geom = self._watched_steps(rows, t, step_dt, lengths)
        elif bulk and not (rows[0] != rows[-1]).any():
            # goals reached and no ball contact can start within the period: one MuJoCo call
            data.ctrl[:] = rows[-1]
            mujoco.mj_step(model, data, nstep=n_steps)
            if lengths is not None:
                lengths[0] = self._length
            rows = rows[-1:]
        else:
            self._steps(rows, lengths)
        if demand is not None:
            demand.add(rows, step_dt, n_steps)
        return Period(sensors, target, near, contact_t, geom)

    def _steps(self, rows: FloatArray, lengths: FloatArray | None) -> None:
        """One physics step per row of servo goals, the actuators' positions after each written
        to ``lengths`` (the per-step loop: a force that changes every physics step belongs
        here, and in :meth:`_watched_steps`)."""
        model, data, step = self.model, self.data, mujoco.mj_step
        ctrl, length = self._ctrl, self._length  # views of data's own arrays
        if lengths is None:
            for row in rows:
                ctrl[:] = row
                step(model, data)
            return
        for j, row in enumerate(rows):
            ctrl[:] = row
            step(model, data)
            lengths[j] = length

    def _watched_steps(
        self, rows: FloatArray, t: float, step_dt: float, lengths: FloatArray | None
    ) -> tuple[float | None, int]:
        """:meth:`_steps`, watching for the first robot–ball contact after every step: its time
        (s) and robot geom (None, -1: none)."""
        model, data, step = self.model, self.data, mujoco.mj_step
        ctrl, length, touches = self._ctrl, self._length, self._touches
        contact_t, geom = None, -1
        log = self.contacts
        touching = log is not None and log.touching  # an episode open; changes in log.step only
        sensed, found = data.sensordata, self.index.ball_contact_adr
        for j, row in enumerate(rows):
            ctrl[:] = row
            step(model, data)
            if lengths is not None:
                lengths[j] = length
            if not (sensed[found] or touching):
                continue  # no robot–ball contact after this step, none open: nothing to log
            if contact_t is None or log is not None:
                # plain lists: a handful of contacts a step, where numpy's per-call cost rules
                hits = [
                    i for i, (g1, g2) in enumerate(data.contact.geom.tolist()) if touches[g1][g2]
                ]
                if hits and contact_t is None:
                    g1, g2 = data.contact.geom[hits[0]].tolist()
                    contact_t = t + (j + 1) * step_dt
                    geom = g1 + g2 - self.index.ball_geom  # the pair's robot geom
                if log is not None and (hits or touching):
                    log.step(model, data, t + (j + 1) * step_dt, step_dt, np.asarray(hits, int))
                    touching = log.touching
        return contact_t, geom

    def fallen(self) -> bool:
        """The fall test: the torso site below the platform's ``fall_height_m`` or the torso
        tilted past ``FALL_TILT_DEG``."""
        data, ix = self.data, self.index
        torso_z = float(data.site_xpos[ix.torso_site][2])
        return torso_z < self.fall_z or data.xmat[ix.torso_body][8] < FALL_COS

    def end(self) -> None:
        """After the last tick: the pushes off, the base physics step back."""
        self.data.xfrc_applied[:] = 0.0
        self.model.opt.timestep = self.built.dt


def roll_out(
    scene: Scene,
    data: mujoco.MjData,
    perturbation: Perturbation | None,
    first_tick: int,
    n_ticks: int,
    ctrl_dt: float,
    nsub: int,
    dt: float,
    record: Callable[[float], None] | None = None,
    substeps: int = IMPACT_SUBSTEPS,
) -> tuple[float, float | None]:
    """Continue the ball of the scene ``data`` alone on the scene's field (turf + ball, the
    physics step ``dt``, ``substeps`` times finer while it bounces (:func:`bouncing`), its
    rolling resistance (:class:`RollingResistance`), ``perturbation``'s friction) from control
    tick ``first_tick`` until
    it has stopped for ``BALL_STOP_HOLD_S`` or ``n_ticks``; the ball's final state is written
    back into ``data``. ``record(t)`` is called at the start of every tick, as the scene's loop
    does. Returns (start time of the last tick s, time the ball stopped s or None)."""
    field = scene.field.__copy__()
    field.opt.timestep = dt
    if perturbation is not None:
        perturbation.apply_friction(field)
    a, d = scene.index.ball_qpos, scene.index.ball_dof
    fdata = mujoco.MjData(field)
    fdata.time = data.time
    fdata.qpos[:] = data.qpos[a : a + 7]
    fdata.qvel[:] = data.qvel[d : d + 6]
    fdata.qacc_warmstart[:] = data.qacc_warmstart[d : d + 6]
    stopped_since = None
    t = (first_tick - 1) * ctrl_dt
    radius, moved = scene.ball_radius, 0.0
    body = int(field.jnt_bodyid[0])  # the field's one joint is the ball's
    robot = scene.robot
    rolling = RollingResistance.of(robot.ball, robot.surface, (body, 0, 0), perturbation)
    for tick in range(first_tick, n_ticks):
        t = tick * ctrl_dt
        data.qpos[a : a + 7] = fdata.qpos
        if record is not None:
            record(t)
        rolling.apply(fdata, ctrl_dt)
        before = fdata.qpos[:3].copy()
        fine = substeps > 1 and bouncing(float(before[2]) - radius, float(fdata.qvel[2]), moved)
        field.opt.timestep = dt / substeps if fine else dt
        mujoco.mj_step(field, fdata, nstep=nsub * substeps if fine else nsub)
        moved = float(np.linalg.norm(fdata.qpos[:3] - before))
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
