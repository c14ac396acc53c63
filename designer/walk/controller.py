"""The walk controller (paper section V.A), free of any simulator.

:class:`WalkController` has the stationary kick controller's shape: :meth:`~WalkController.reset`
then :meth:`~WalkController.step` once every ``1 / control_rate`` seconds, which returns the
joint targets (rad, ``robot.joint_names`` order). Between them: the velocity command
(:meth:`~WalkController.set_command`, :meth:`~WalkController.start`,
:meth:`~WalkController.stop`), the :class:`~designer.walk.planner.StepPlanner` that turns it into
steps, the :class:`~designer.walk.queue.StepQueue` whose analytic COM moves the torso, the swing
feet, and the leg IK (:func:`designer.robot.ik.solver_for`). Starting makes one weight-shift step in
place; stopping closes the feet and lets the COM come to rest. The open-loop hip roll
compensation of the paper's authors' walk (``hip_roll_compensation_deg`` added to the support
hip's roll during single support, faded in and out over a tenth of it) can be switched off.
By default the torso keeps the authors' fixed ``foot_x`` offset from the analytic COM point;
with ``com_match`` it is placed so that the model's full-body COM lies over it
(:func:`match_com`), which needs more leg reach (darwin_op: every target reachable up to
0.15 m/s forward with the authors' body height). The walk's world frame is the stance frame at
:meth:`~WalkController.reset`: origin midway between the feet, x forward, y left, z up.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from numpy.typing import ArrayLike

from ..feedback.protocol import SensorSample
from ..feedback.stabilizer import Channel
from ..frames import FloatArray, pose_to_transform
from ..motion.trajectory import center_of_mass
from ..robot.ik import LegSolution, solver_for
from ..robot.platform import Robot
from .heading import HeadingHold
from .kick_steps import WalkKick, walk_kick_steps
from .landing import LandingCorrection
from .planner import StepPlanner
from .queue import Handover, Played, StepQueue
from .sample import SUPPORTS, WalkPoses, walk_poses
from .se2 import pose_relative, wrap
from .step import Pose2, Side, Step, other
from .walk_errors import WalkError

COMPENSATION_FADE = 0.1
"""Fraction of single support over which the hip roll compensation fades in and out."""


def _pose(a: ArrayLike) -> Pose2:
    v = np.asarray(a, dtype=float)
    return (float(v[0]), float(v[1]), float(v[2]))


def joint_targets(
    robot: Robot, poses: WalkPoses, compensate: bool = True
) -> tuple[FloatArray, dict[str, LegSolution]]:
    """Joint targets (n, nj) rad for sampled walk poses: leg IK of torso and soles, other joints
    at their stance angles, plus the hip roll compensation (``compensate``)."""
    left, torso, right = (pose_to_transform(p) for p in (poses.left, poses.torso, poses.right))
    legs = solver_for(robot).solve(torso, {"left": left, "right": right})
    q = np.repeat(robot.q_stance[None], len(poses.t), axis=0)
    for side, sol in legs.items():
        q[:, robot.leg_index[side]] = sol.q
    comp = np.radians(robot.spec.walk.hip_roll_compensation_deg)
    if compensate and comp:
        s = poses.single
        fade = np.clip(np.minimum(s, 1.0 - s) / COMPENSATION_FADE, 0.0, 1.0)
        for code, sign in ((1, 1.0), (2, -1.0)):
            rows = poses.support == code
            col = robot.leg_index[SUPPORTS[code]][1]
            q[rows, col] += sign * comp * fade[rows]
    return q, legs


COM_ITERATIONS = 6
"""Fixed-point iterations of :func:`match_com` (each shrinks the COM error about fivefold)."""


def match_com(robot: Robot, poses: WalkPoses, iterations: int = COM_ITERATIONS) -> WalkPoses:
    """``poses`` with the torso moved in the ground plane so that the full-body COM (pinocchio,
    legs by IK) lies over the analytic COM point: ``torso_xy += com_plan − com_xy`` repeated
    ``iterations`` times, from the ``foot_x`` offset as first guess. Torso height, angles and
    feet are kept."""
    torso = poses.torso.copy()
    for _ in range(iterations):
        trial = replace(poses, torso=torso)
        q, _ = joint_targets(robot, trial, compensate=False)
        com = center_of_mass(robot, pose_to_transform(torso), q)
        torso[:, :2] += poses.com - com[:, :2]
    return replace(poses, torso=torso)


class GyroFeedback:
    """The authors' walk gyro feedback (``[walk.imu]``, their ``motion_legs``): the IMU's roll
    and pitch rates (rad/s), turned into the support foot's yaw, each through a
    ``{alpha, gain, deadband, max}`` channel (:class:`designer.feedback.stabilizer.Channel`)
    into offsets (rad) of the support leg's hip roll, knee, ankle pitch and ankle roll; standing,
    the knee and ankle pitch offsets go to both legs. Signs as the stationary kick's: a forward
    pitch rate (ω_y > 0) adds to the ankle pitch and knee angles."""

    def __init__(self, robot: Robot) -> None:
        imu = robot.spec.walk.imu
        self.robot = robot
        self.ankle = Channel(imu.ankle) if imu is not None else None
        self.knee = Channel(imu.knee) if imu is not None else None
        self.ankle_roll = Channel(imu.ankle_roll) if imu and imu.ankle_roll else None
        self.hip_roll = Channel(imu.hip_roll) if imu and imu.hip_roll else None
        self.last = np.zeros(4)  # hip roll, knee, ankle pitch, ankle roll (rad)

    @property
    def enabled(self) -> bool:
        return self.ankle is not None

    def reset(self) -> None:
        for c in (self.ankle, self.knee, self.ankle_roll, self.hip_roll):
            if c is not None:
                c.reset()
        self.last = np.zeros(4)

    def apply(self, q: FloatArray, gyro: ArrayLike, yaw: float, support: str | None) -> None:
        """Add the feedback to joint targets ``q`` (nj,) rad in place: ``gyro`` (3,) rad/s in
        the IMU (torso) frame, ``yaw`` the support foot's yaw relative to the torso (rad),
        ``support`` the support leg (``None``: standing on both)."""
        w = np.asarray(gyro, dtype=float)
        c, s = np.cos(yaw), np.sin(yaw)
        roll = float(w[0] * c - w[1] * s)
        pitch = float(w[1] * c - w[0] * s)

        def out(ch: Channel | None, x: float) -> float:
            return ch.update(x) if ch is not None else 0.0

        shift = np.array(
            [
                out(self.hip_roll, roll),
                out(self.knee, pitch),
                out(self.ankle, pitch),
                out(self.ankle_roll, roll),
            ]
        )
        self.last = shift
        index = self.robot.leg_index
        if support is None:
            for side in ("left", "right"):
                q[index[side][3]] += shift[1]
                q[index[side][4]] += shift[2]
            return
        leg = index[support]
        q[leg[1]] += shift[0]
        q[leg[3]] += shift[1]
        q[leg[4]] += shift[2]
        q[leg[5]] += shift[3]


class WalkController:
    """Walks ``robot`` (needs ``[walk]`` with its limits) at a commanded velocity; with
    ``feedback`` (and ``[walk.imu]``) the gyro feedback of :class:`GyroFeedback` is added to
    the joint targets whenever :meth:`step` is given sensors; with ``landing`` the swing
    targets are corrected by the measured landings (:class:`~designer.walk.landing.
    LandingCorrection`, from the sensors' joint encoders); with ``heading`` the walking steps
    hold the intended heading against the robot's drift (:class:`~designer.walk.heading.
    HeadingHold`, from the gyro and the IMU's orientation)."""

    def __init__(
        self,
        robot: Robot,
        compensate: bool = True,
        com_match: bool = False,
        feedback: bool = True,
        landing: bool = True,
        heading: bool = True,
    ) -> None:
        spec = robot.spec.walk
        spec.require_limits(f"{robot.id}/platform.toml: walk")
        self.robot = robot
        self.spec = spec
        self.compensate = compensate
        self.com_match = com_match
        self.feedback = GyroFeedback(robot) if feedback else None
        self.landing = LandingCorrection(robot) if landing else None
        self.heading = HeadingHold() if heading else None
        self.dt = 1.0 / robot.control_rate
        self.planner = StepPlanner(spec, (robot.foot_polygon("left"), robot.foot_polygon("right")))
        self.queue = StepQueue(spec.t_zmp_s)
        self.last_poses: WalkPoses | None = None
        self.reset()

    def reset(self, origin: ArrayLike = (0.0, 0.0, 0.0), command: ArrayLike = (0, 0, 0)) -> None:
        """Stand still in the walk's stance about planar pose ``origin`` (m, m, rad), COM at
        rest over the torso point; ``command`` is taken when :meth:`start` is called."""
        left, right = self.planner.stance(origin)
        torso = self.planner.torso_point(left, right)
        self.queue.reset(_pose(left), _pose(right), torso[:2])
        self.command = self.planner.clamp(command)
        self.velocity = np.zeros(3)
        self.active = False
        self.stopping = False
        self._start_steps = 0
        self._kick: Side | None = None
        self._kick_spec: WalkKick | None = None
        self._kick_target: Pose2 | None = None
        self._script: deque[Step] = deque()
        self._held = False
        if self.feedback is not None:
            self.feedback.reset()
        if self.landing is not None:
            self.landing.reset()
        if self.heading is not None:
            self.heading.reset()
        self._held_turns: dict[int, tuple[Step, float]] = {}  # id: a planned step, its held turn

    def set_command(self, vx: float, vy: float, vyaw: float) -> None:
        """The walk velocity (m/s, m/s, rad/s) in the feet's midpoint frame, clamped to the
        platform's limits; reached at its acceleration limits."""
        self.command = self.planner.clamp((vx, vy, vyaw))

    def start(self) -> None:
        """Start walking (one weight-shift step in place first) at the current command."""
        if not self.active:
            self.active = True
            self._start_steps = 1
        self.stopping = False

    def stop(self) -> None:
        """Stop: slow down, close the feet, come to rest."""
        self.stopping = True

    def kick(
        self, foot: Side, kick: WalkKick | None = None, support_target: Pose2 | None = None
    ) -> None:
        """Walk-kick with ``foot`` (paper section IV; :mod:`designer.walk.kick_steps`; ``kick``:
        its steps, front or side, default the front kick's): its
        steps are queued as soon as a step on ``foot`` comes next (at most one normal step
        first), then walking resumes at the command. Starts the walk when standing.
        ``support_target`` (planar pose, walk frame): where the support step puts the other
        foot, corrected from the ball (online alignment, :mod:`designer.walk.align`)."""
        if foot not in ("left", "right"):
            raise WalkError(f"kick foot {foot!r}: must be 'left' or 'right'")
        self._kick = foot
        self._kick_spec = kick
        self._kick_target = support_target
        self.start()

    @property
    def kicking(self) -> bool:
        """True from :meth:`kick` until the kick's last step has been played."""
        current = self.queue.current
        busy = current is not None and current.step.kind.startswith("kick")
        pending = any(s.kind.startswith("kick") for s in self.queue.pending)
        return self._kick is not None or bool(self._script) or busy or pending

    @property
    def time(self) -> float:
        """Walk time, s since :meth:`reset`."""
        return self.queue.time

    def _tail(self) -> tuple[Pose2, Pose2, Pose2, Side | None]:
        q = self.queue
        last: Step | None = q.pending[-1] if q.pending else None
        if last is None and q.current is not None:
            last = q.current.step
        if last is None:
            torso = self.planner.torso_point(q.left, q.right)
            return q.left, q.right, _pose(torso), q.last_support
        return last.left_end, last.right_end, last.torso_end, last.support

    def _feet_together(self, left: Pose2, right: Pose2) -> bool:
        rel = pose_relative(left, right)
        return bool(np.allclose(rel, (0.0, 2 * self.spec.foot_y_m, 0.0), atol=1e-9))

    def _next_step(self) -> Step | None:
        """The step after the last queued one, or ``None`` (standing, or stopped)."""
        if not self.active or self._held:
            return None
        if self._script:
            return self._script.popleft()
        left, right, torso, last = self._tail()
        support: Side = "left" if last is None else other(last)
        if self._kick is not None and self._start_steps == 0 and support == self._kick:
            steps = walk_kick_steps(
                self.planner, self._kick, left, right, torso, self._kick_spec, self._kick_target
            )
            self._kick = None
            self._script.extend(steps[1:])
            return steps[0]
        if self._start_steps > 0:
            self._start_steps -= 1
            return self.planner.step(
                support, left, right, torso, np.zeros(3), step_height=0.0, kind="start"
            )
        if self.stopping:
            self.velocity = self.planner.ramp(self.velocity, np.zeros(3))
            if np.any(self.velocity) or not self._feet_together(left, right):
                return self.planner.step(
                    support, left, right, torso, self.velocity, kind="stop",
                    together=not np.any(self.velocity),
                )  # fmt: skip
            self.active = False
            self.stopping = False
            return None
        self.velocity = self.planner.ramp(self.velocity, self.command)
        velocity = self.velocity
        if self.heading is None or self.heading.rate == 0.0:
            return self.planner.step(support, left, right, torso, velocity)
        rate = self.heading.rate
        step = self.planner.step(support, left, right, torso, velocity + np.array([0, 0, rate]))
        self._held_turns[id(step)] = (step, rate * step.period)  # rad
        return step

    def _boundary(self) -> None:
        """After a tick in which a step ended: the heading's measurement at its end (the gyro's
        turn integrated to this tick, the plan's torso yaw at the step's end)."""
        q = self.queue
        if self.heading is None:
            return
        history = q.played()
        ended = history[-2] if q.current is not None and len(history) > 1 else history[-1]
        walking = ended.step.kind == "walk"
        planned = self._held_turns.pop(id(ended.step), None)
        held = planned[1] if planned is not None and planned[0] is ended.step else 0.0
        self.heading.observe(ended.step.period, float(ended.step.torso_end[2]), held, walking)

    def hand_over(self) -> Handover:
        """Hand the COM to another sub-controller (the preview kick,
        :mod:`designer.preview.hybrid`) at the end of the current step: no step is planned
        after it until :meth:`resume`. Returns the queue's :meth:`~StepQueue.hand_over`."""
        self._held = True
        self._held_turns.clear()
        if self.heading is not None:
            self.heading.forget()
        return self.queue.hand_over()

    def resume(self, handover: Handover, steps: Sequence[Step], velocity: ArrayLike) -> None:
        """Take the COM back from another sub-controller at ``handover`` (its time, feet and
        COM state) and walk on: ``steps`` first (the reactive steps it planned for), then at
        the command, ramped from ``velocity`` (3,)."""
        self.queue.resume(handover)
        self.queue.push(list(steps))
        self.velocity = np.asarray(velocity, dtype=float).copy()
        self._held = False
        self.active = True
        self.queue.advance(0.0, self._next_step)  # the first step starts now

    def current(self) -> Played | None:
        """The step being played (``None`` when standing)."""
        return self.queue.current

    def poses(self) -> WalkPoses:
        """Sole and torso poses now (one sample)."""
        q = self.queue
        if q.current is not None:
            return walk_poses(self.spec, [q.current], [q.time])
        state = q.state()
        foot = np.zeros((1, 6))
        left, right, torso = foot.copy(), foot.copy(), foot.copy()
        left[0, [0, 1, 5]] = q.left
        right[0, [0, 1, 5]] = q.right
        yaw = q.torso_yaw
        torso[0] = (
            state.position[0] - self.spec.foot_x_m * np.cos(yaw),
            state.position[1] - self.spec.foot_x_m * np.sin(yaw),
            self.spec.body_height_m,
            0.0,
            np.radians(self.spec.body_tilt_deg),
            yaw,
        )
        return WalkPoses(
            t=np.array([q.time]),
            left=left,
            torso=torso,
            right=right,
            com=state.position[None].copy(),
            com_velocity=state.velocity[None].copy(),
            zmp=state.zmp[None].copy(),
            support=np.zeros(1, dtype=int),
            single=np.zeros(1),
            support_side=np.zeros(1, dtype=int),
        )

    def step(self, sensors: SensorSample | None = None) -> FloatArray:
        """One control tick: the joint targets (nj,) rad for now, then time moves on by ``dt``.
        ``sensors`` (its ``gyro``, rad/s in the IMU frame) feed :class:`GyroFeedback`; without
        them the walk runs open loop."""
        poses = self.poses()
        if self.com_match:
            poses = match_com(self.robot, poses)
        current = self.queue.current
        if self.landing is not None and current is not None:
            encoders = getattr(sensors, "q", None)  # the simulator's sensors; not an IMU alone
            if encoders is not None:
                history = self.queue.played()
                previous = history[-2] if len(history) > 1 else None
                self.landing.measure(current, previous, self.queue.time, np.asarray(encoders))
            if poses.support[0] != 0:
                if current.step.support == "right":
                    moved = self.landing.swing_pose(current, self.queue.time, poses.left[0])
                    poses = replace(poses, left=moved[None])
                else:
                    moved = self.landing.swing_pose(current, self.queue.time, poses.right[0])
                    poses = replace(poses, right=moved[None])
        self.last_poses = poses
        q, _ = joint_targets(self.robot, poses, self.compensate)
        out = q[0]
        fb = self.feedback
        if sensors is not None and fb is not None and fb.enabled:
            current = self.queue.current
            support: Side | None = current.step.support if current is not None else None
            if support is None:
                yaw = float(wrap(0.5 * (poses.left[0, 5] + poses.right[0, 5]) - poses.torso[0, 5]))
            else:
                foot = poses.left if support == "left" else poses.right
                yaw = float(wrap(foot[0, 5] - poses.torso[0, 5]))
            fb.apply(out, sensors.gyro, yaw, support)
        quat = getattr(sensors, "quat", None)  # the IMU's orientation; not on the protocol
        sensed = False
        if sensors is not None and quat is not None and self.heading is not None:
            self.heading.integrate(sensors.gyro, quat, self.dt)
            sensed = True
        before = self.queue.current
        self.queue.advance(self.dt, self._next_step)
        if sensed and before is not None and self.queue.current is not before:
            self._boundary()
        return out
