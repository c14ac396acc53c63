"""Walking to a ball and kicking it with each of the paper's three controllers (``play``).

An approach controller has the other controllers' shape, free of any simulator: each control
tick :meth:`Approach.update` with the ball's position (m, walk frame) and the intended kick
direction (rad, walk frame), then :meth:`Approach.step` with the sensors, which returns the
joint targets (rad, ``robot.joint_names`` order). It walks toward the ball (correcting steps,
:func:`designer.walk.align.correcting_command`), starts the kick once aligned within the
tolerances (``triggered``, the paper's "alignment reached"), and reports ``walking_again`` once
the robot walks after the ball again. Three kinds:

- :class:`WalkKickApproach` (``walk_kick`` files): the front or side walk-kick inside the walk,
  aligned online by :class:`designer.walk.align.Aligner` (paper IV) on the ball's sighting
  averaged over the last gait cycle (:class:`GaitAverage`).
- :class:`StationaryApproach` (``stationary`` files), as the paper's authors' kick state
  (UPennalizers ``BasicKick.lua``: ``walk.stop()``, wait until the walk stands, play the kick
  from the walk's stance, return to the walk's stance, walk on): the walk is stopped where its
  stop puts the kick foot's striking edge :data:`STATIONARY_GAP_M` short of the ball (the stop
  is predicted exactly from the step planner, :func:`predict_stop`), the robot stands for
  :data:`SETTLE_S`, moves from the walk's stance to the kick file's stance in
  :data:`TRANSITION_S` (torso and soles interpolated in the feet's midpoint frame on a
  minimum-jerk curve, leg IK, the kick's sag compensation faded in), plays the kick with
  :class:`designer.controllers.stationary.StationaryKickController` on the plan of
  :func:`designer.controllers.stationary.prepare` (the path ``simulate`` plays), moves back to
  the walk's stance in :data:`TRANSITION_S` and starts walking. Standing, the alignment is
  checked once more, the ball seen from the kick sole: out of :data:`STANDING_GAP_M` or the
  tolerances sideways and in yaw (the stop landed off its plan, the robot slipped) it walks
  again to correct.
- :class:`PreviewApproach` (``preview`` files): the hybrid controller
  (:class:`designer.preview.hybrid.HybridController`: walk → preview kick → walk without
  stopping), triggered at a walk step on the kick foot whose landing of the other foot (the
  kick's support) lies within the tolerances of where the kick meets the ball
  (:func:`designer.preview.kick_plan.ball_in_support`); that step then lands the support foot
  there (:meth:`designer.walk.landing.LandingCorrection.land_at`: the way from its planned
  landing, and what a short step is expected to land short by). At the kick's first tick the
  ball, seen from the planted support sole, moves the strike by how far it lies beyond the aim
  (:meth:`PreviewApproach.strike_offset`, :meth:`designer.preview.hybrid.HybridController.
  aim_strike`).

Planar poses ``(x, y, yaw)`` m, m, rad in the walk's frame (:mod:`designer.walk.se2`).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike

from ..feedback.protocol import SensorSample
from ..frames import FloatArray, pose_to_transform
from ..kick.io import Kick
from ..motion.strike import strike_axis
from ..motion.trajectory import generate
from ..preview.hybrid import HybridController
from ..preview.kick_plan import ball_in_support, kick_support
from ..robot.ik import solver_for
from ..robot.platform import Robot
from ..walk import WalkController
from ..walk.align import Aligner, Tolerance, correcting_command
from ..walk.kick_spec import front_walk_kick
from ..walk.planner import StepPlanner
from ..walk.sample import WalkPoses
from ..walk.se2 import pose_global, pose_relative
from ..walk.step import Pose2, Side, other
from .stationary import Plan, StationaryKickController, prepare

STATIONARY_GAP_M = 0.005
"""The stationary kick: the walk's stop is aimed to leave the kick foot's striking edge this far
short of the ball (``simulate`` puts the ball touching it; a stop into the ball would push it).
The stop lands the kick foot 2-3 cm short of that aim (darwin_op: its closing step touches
down about 60 ms after the step ends, the knee still lagging), so the robot stands with the
ball 2.5-4 cm ahead, within :data:`STANDING_GAP_M`."""
STATIONARY_TOLERANCE = Tolerance(0.01, 0.01, 10.0)
"""The stationary kick's alignment tolerances (m forward, m sideways, deg) of the stop it aims
(the predicted stop within ±0.01 m of the gap)."""
STANDING_GAP_M = (0.0, 0.04)
"""The stationary kick, standing after the stop: the ball's gap ahead of the kick foot's
striking edge it kicks from without walking again (m; the sideways and yaw tolerances are
:data:`STATIONARY_TOLERANCE`'s): the range the shipped darwin_op front kicks hold (measured:
``simulate --ball-offset DX 0`` at DX 0 / 0.01 / 0.02 / 0.03 / 0.04 m: 3.36 / 3.10 / 3.21 / 3.11 /
3.00 m; at 0.05 m: 2.08 m). Out of it the robot walks again to correct; those short steps land
short too, and their swing met the ball."""
SETTLE_S = 0.2
"""The stationary kick: standing after the walk's stop before the move to the kick's stance, s."""
TRANSITION_S = 0.4
"""The stationary kick: the move from the walk's stance to the kick's and back, s each."""

PREVIEW_AIM_M = 0.01
"""The preview kick: the support foot is aligned to stand this much nearer than where the kick
meets the ball (the ball this far beyond it along the kick), within :data:`PREVIEW_TOLERANCE`:
the ball then lies 0-2 cm beyond that point, where the shipped darwin_op preview kicks hold it
(measured: ``walk --command 0.12 0 0 3.5 --preview-kick 1.5 FILE --ball-offset DX 0`` at DX
-0.01 / 0 / 0.01 / 0.02 / 0.03 m: 0.33 / 2.33 / 2.13 / 1.83 / 1.66 m; 1 cm nearer the lifting
kick foot meets the ball)."""
PREVIEW_TOLERANCE = Tolerance(0.01, 0.01, 10.0)
"""The preview kick's alignment tolerances (m forward, m sideways, deg) of the planned landing
of the kick's support foot; the step then lands it at the target. Tighter (0.005 m forward)
the approach walks on and its kick foot pushes the ball (measured in ``play``: darwin_op
preview_front_left never aligned, preview_front_right 0.12 m)."""

APPROACH_SPEED = (0.12, 0.05, 0.6)
"""The fastest the approach walks (vx m/s, vy m/s, vyaw rad/s, each ±; within the platform's
limits): the correcting steps toward a ball far away would otherwise walk and turn at the
walk's top speeds at once, where a randomised robot falls on the way."""


class GaitAverage:
    """The ball's place and the kick direction as seen over the last gait cycles (two steps of
    ``period`` s at ``dt`` s a tick each), walk frame (m, m; the direction rad). The walk frame
    is fixed to the ground, so a ball at rest is seen in one place but for the torso's sway
    against its plan (perfect perception through the torso site) and the walk's slow drift from
    its plan (steps longer or shorter than planned). On op3 the torso sways ±1.2 cm sideways
    beyond the plan, so the sighting alternates by 2.5 cm with the steps' parity, more than the
    1 cm tolerance, and the kick step, always judged at one parity, never aligned. A cycle's mean
    cancels the sway but lags the drift by half a cycle; the estimate is the last cycle's mean
    carried on by half the change from the cycle before (no lag for a steady drift)."""

    def __init__(self, period: float, dt: float) -> None:
        self.n = max(1, round(2.0 * period / dt))
        self._xy: list[FloatArray] = []
        self._dir: list[float] = []

    @staticmethod
    def _mean(xy: list[FloatArray], angles: list[float]) -> tuple[FloatArray, float]:
        a = math.atan2(sum(math.sin(x) for x in angles), sum(math.cos(x) for x in angles))
        return np.mean(xy, axis=0), a

    @property
    def complete(self) -> bool:
        """Whether two whole gait cycles have been seen (the estimate carries the last cycle's
        mean on by the change from the cycle before; with less it is one cycle's mean, or less,
        lagging the walk's drift)."""
        return len(self._xy) >= 2 * self.n

    def add(self, ball_xy: ArrayLike, direction: float) -> tuple[FloatArray, float]:
        """Record one sighting; the estimate (ball (2,), direction) from the cycles seen."""
        self._xy.append(np.asarray(ball_xy, dtype=float)[:2].copy())
        self._dir.append(float(direction))
        n = self.n
        del self._xy[: -2 * n], self._dir[: -2 * n]
        if len(self._xy) < 2 * n:
            return self._mean(self._xy[-n:], self._dir[-n:])
        xy1, a1 = self._mean(self._xy[n:], self._dir[n:])
        xy0, a0 = self._mean(self._xy[:n], self._dir[:n])
        turn = (a1 - a0 + math.pi) % (2.0 * math.pi) - math.pi
        return xy1 + 0.5 * (xy1 - xy0), a1 + 0.5 * turn


def approach_command(error: ArrayLike, period: float) -> FloatArray:
    """The correcting walk velocity (:func:`designer.walk.align.correcting_command`) within
    :data:`APPROACH_SPEED`."""
    cap = np.asarray(APPROACH_SPEED, dtype=float)
    return np.asarray(np.clip(correcting_command(error, period), -cap, cap))


Phase = Literal["approach", "stopping", "settle", "to_kick", "kick", "to_walk", "walking"]
Sighted = Literal["torso", "left", "right"]
"""What the approach sights the ball from: the torso site, or a sole site."""


class Approach(Protocol):
    """What ``play`` drives (see the module)."""

    @property
    def triggered(self) -> bool:
        """The alignment has been reached and the kick started."""
        ...

    @property
    def kick_begun(self) -> bool:
        """The kick's own motion has begun: a walk-kick's first step (its support step), the
        preview controller's kick, a stationary kick file's first element (after the walk's
        stop, the stand and the move to the kick's stance)."""
        ...

    @property
    def walking_again(self) -> bool:
        """After the kick, the robot walks (after the ball) again."""
        ...

    @property
    def default_direction(self) -> float:
        """The kick's own direction (rad) from the robot's heading, to kick toward when ``play``
        is given none (0 for a front kick; a side kick's sideways, so the robot faces ahead)."""
        ...

    @property
    def attempts(self) -> int:
        """How often the alignment has been reached (a stationary kick re-aligns when it stands
        out of the tolerances): the last one started the kick."""
        ...

    @property
    def sighted_from(self) -> tuple[Sighted, FloatArray] | None:
        """What the ball is sighted from now (the torso, or a sole) and its planned pose (6,;
        walk frame), ``None`` before the first step."""
        ...

    @property
    def align_error(self) -> FloatArray | None:
        """The latest alignment error (3,): the target seen from where the walk would put the
        foot anyway (m, m, rad; ``None`` before the first :meth:`update`)."""
        ...

    @property
    def hybrid(self) -> HybridController:
        """The walk controller it drives (the hybrid controller: the walk, and the preview
        kick's sub-controller); a caller that walks on after :attr:`walking_again` steps it."""
        ...

    def start(self) -> None: ...

    def set_command(self, vx: float, vy: float, vyaw: float) -> None: ...

    def update(self, ball_xy: ArrayLike, direction: float) -> None: ...

    def step(self, sensors: SensorSample) -> FloatArray: ...


def _pose(a: ArrayLike) -> Pose2:
    v = np.asarray(a, dtype=float)
    return (float(v[0]), float(v[1]), float(v[2]))


def _min_jerk(s: float) -> float:
    s = min(max(s, 0.0), 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s * s)


def _tail(walk: WalkController) -> tuple[Pose2, Pose2, Pose2, Side | None]:
    """Feet (left, right), torso point and support after the last queued step."""
    q = walk.queue
    last = q.pending[-1] if q.pending else (q.current.step if q.current is not None else None)
    if last is None:
        torso = walk.planner.torso_point(q.left, q.right)
        return q.left, q.right, _pose(torso), q.last_support
    return last.left_end, last.right_end, last.torso_end, last.support


def predict_stop(walk: WalkController) -> tuple[Pose2, Pose2]:
    """Where the feet (left, right) stand once the walk, stopped now, has come to rest: the
    steps the walk's stop plans after those already queued (velocity ramped down at the
    acceleration limits, then the feet closed), played on the planner alone."""
    planner: StepPlanner = walk.planner
    left, right, torso, last = _tail(walk)
    if not walk.active:
        return left, right
    v = np.asarray(walk.velocity, dtype=float)
    for _ in range(64):
        support: Side = "left" if last is None else other(last)
        v = planner.ramp(v, np.zeros(3))
        together = bool(np.allclose(pose_relative(left, right), (0, 2 * walk.spec.foot_y_m, 0)))
        if not np.any(v) and together:
            break
        s = planner.step(support, left, right, torso, v, kind="stop", together=not np.any(v))
        left, right, torso, last = s.left_end, s.right_end, s.torso_end, s.support
    return left, right


def _reach(robot: Robot, side: Side, axis: ArrayLike) -> float:
    """How far the ``side`` sole's edge facing ``axis`` (unit, sole frame) lies from its centre."""
    u = np.asarray(axis, dtype=float)
    return float((robot.foot_polygon(side)[:, :2] @ u).max())


class _ApproachBase(ABC):
    """What the three approach controllers share: the hybrid controller they drive (``hybrid``,
    its walk ``walk``), the thin delegations to it (:meth:`start`, :meth:`set_command`,
    :meth:`step`) and the state :class:`Approach` reports (``walking_again``, ``align_error``,
    ``sighted_from``, ``attempts``). ``hybrid``: the walk to drive from where it is now;
    default a new one for ``robot``, standing at the walk's stance."""

    def __init__(self, robot: Robot, hybrid: HybridController | None) -> None:
        self.hybrid = hybrid if hybrid is not None else HybridController(robot)
        self.walk: WalkController = self.hybrid.walk
        self._after = False
        self._error: FloatArray | None = None

    @property
    @abstractmethod
    def triggered(self) -> bool:
        """The alignment has been reached and the kick started."""

    @property
    @abstractmethod
    def kick_begun(self) -> bool:
        """The kick's own motion has begun (:attr:`Approach.kick_begun`)."""

    @property
    def walking_again(self) -> bool:
        """After the kick, the robot walks (after the ball) again."""
        return self._after

    @property
    def attempts(self) -> int:
        """How often the alignment has been reached: once the kick started (1), else 0."""
        return int(self.triggered)

    @property
    def align_error(self) -> FloatArray | None:
        """The latest alignment error (3,; m, m, rad), ``None`` before the first update."""
        return self._error

    def _last_poses(self) -> WalkPoses | None:
        """The poses (one sample, walk frame) the last :meth:`step` played: the walk's."""
        return self.walk.last_poses

    @property
    def sighted_from(self) -> tuple[Sighted, FloatArray] | None:
        """The torso and its planned pose (6,; m, rad; walk frame) the last :meth:`step` played:
        the walk-kick approach sights the ball from the torso (its alignment, paper IV, was
        measured and tuned so, :class:`GaitAverage`)."""
        p = self._last_poses()
        return None if p is None else ("torso", p.torso[0])

    def start(self) -> None:
        """Start the walk (it stands until then)."""
        self.walk.start()

    def set_command(self, vx: float, vy: float, vyaw: float) -> None:
        """The walk's velocity command (m/s, m/s, rad/s)."""
        self.walk.set_command(vx, vy, vyaw)

    def step(self, sensors: SensorSample) -> FloatArray:
        """One control tick of the hybrid controller: the joint targets (nj,) rad."""
        return self.hybrid.step(sensors)


class WalkKickApproach(_ApproachBase):
    """A ``walk_kick`` file: the walk with the online-aligned front or side walk-kick (paper IV)."""

    def __init__(
        self, robot: Robot, kick: Kick, ball_radius: float, hybrid: HybridController | None = None
    ) -> None:
        assert kick.walk is not None
        super().__init__(robot, hybrid)
        spec = front_walk_kick(kick.walk)
        a = kick.walk.alignment
        toe = float(robot.foot_polygon(kick.kick_foot)[:, 0].max())
        self.aligner = Aligner(
            self.walk, kick.kick_foot, spec, toe, ball_radius, Tolerance(a.x, a.y, a.yaw),
            speed=APPROACH_SPEED,
        )  # fmt: skip
        self._direction = spec.ball_angle(kick.kick_foot)
        self.sighting = GaitAverage(self.walk.spec.t_step_s, self.walk.dt)

    @property
    def triggered(self) -> bool:
        return self.aligner.triggered

    @property
    def kick_begun(self) -> bool:
        current = self.walk.queue.current
        return self._after or (current is not None and current.step.kind.startswith("kick"))

    @property
    def default_direction(self) -> float:
        return self._direction  # 0 for a front walk-kick, sideways for a side walk-kick

    def update(self, ball_xy: ArrayLike, direction: float) -> None:
        if not self.aligner.triggered:
            ball, toward = self.sighting.add(ball_xy, direction)
            # the kick waits for two whole gait cycles of sighting: started within the walk's
            # first cycles (from standing) darwin_op's left kick fell (module docstring)
            start = self.sighting.complete
            self._error = self.aligner.update(ball, toward, start).error
            if not self.aligner.triggered:
                cap = np.asarray(APPROACH_SPEED, dtype=float)
                self.walk.set_command(*np.clip(self.walk.command, -cap, cap))
        elif not self._after and not self.walk.kicking:
            self._after = True


class PreviewApproach(_ApproachBase):
    """A ``preview`` file: the hybrid controller, its preview kick triggered on alignment."""

    def __init__(
        self,
        robot: Robot,
        kick: Kick,
        ball_radius: float,
        tolerance: Tolerance | None = None,
        hybrid: HybridController | None = None,
    ) -> None:
        super().__init__(robot, hybrid)
        self.robot = robot
        self.kick = kick
        self.tolerance = tolerance or PREVIEW_TOLERANCE
        self.trajectory = generate(kick, robot, robot.control_rate)
        self.support: Side = kick_support(kick)
        x, y, yaw = ball_in_support(kick, robot, ball_radius)
        self.ball_from_support: Pose2 = (
            x + PREVIEW_AIM_M * math.cos(yaw),
            y + PREVIEW_AIM_M * math.sin(yaw),
            yaw,
        )
        """The ball (x, y) and kick direction (yaw) in the support sole's frame the approach
        aligns to: :data:`PREVIEW_AIM_M` beyond where the kick meets it
        (:func:`designer.preview.kick_plan.ball_in_support`, where ``walk --preview-kick`` puts
        the ball)."""
        self._triggered = False
        self._aimed = False

    @property
    def triggered(self) -> bool:
        return self._triggered

    @property
    def kick_begun(self) -> bool:
        return self._after or self.hybrid.mode == "preview"

    @property
    def default_direction(self) -> float:
        return float(self.ball_from_support[2])

    def _last_poses(self) -> WalkPoses | None:
        """The poses the last :meth:`step` played: the hybrid controller's (the preview kick's
        samples while it plays, else the walk's)."""
        return self.hybrid.last_poses

    @property
    def sighted_from(self) -> tuple[Sighted, FloatArray] | None:
        """The step's support sole (:func:`sighting_sole`): the kick is aligned by where the
        support foot lands against the ball (measured, ``play`` from 0.5 m, before the support
        foot landed at the target: preview_front_right 1.76 m, preview_front_left 0.37 m, no
        fall; sighted from the torso 0.08 m and a fall, 2.25 m)."""
        p = self._last_poses()
        return None if p is None else sighting_sole(p)

    def support_target(self, ball_xy: ArrayLike, direction: float) -> FloatArray:
        """Where the kick's support sole must stand (3,) for the ball at ``ball_xy`` kicked
        toward ``direction``."""
        b = np.asarray(ball_xy, dtype=float)
        inverse = pose_relative((0.0, 0.0, 0.0), self.ball_from_support)
        return pose_global(inverse, (float(b[0]), float(b[1]), direction))

    def strike_offset(self, ball_xy: ArrayLike, direction: float) -> FloatArray | None:
        """Once the kick plays (its support sole planted, the ball sighted from it): how far
        (2,; m forward, m left in the support sole's frame) the ball at ``ball_xy`` lies beyond
        where the aim wanted it (:attr:`ball_from_support`), forward only (a ball nearer than the
        aim still lies on the swing, aimed past it: :data:`PREVIEW_AIM_M`'s figures; pulled back
        to it, op3's preview kicks lost 8-10 %); ``None`` before."""
        h = self.hybrid
        if h.mode != "preview" or h.plan is None:
            return None
        s = h.plan.samples
        sole = (s.left if self.support == "left" else s.right)[0]
        b = np.asarray(ball_xy, dtype=float)
        seen = pose_relative((float(b[0]), float(b[1]), direction), _pose(sole[[0, 1, 5]]))
        off = np.asarray(seen[:2]) - np.asarray(self.ball_from_support[:2])
        off[0] = max(float(off[0]), 0.0)
        return off

    def update(self, ball_xy: ArrayLike, direction: float) -> None:
        if self._triggered:
            offset = None if self._aimed else self.strike_offset(ball_xy, direction)
            if offset is not None:  # the strike aimed at the ball seen from the planted sole
                self._aimed = True
                self.hybrid.aim_strike(offset)
            if not self._after and not self.hybrid.kicking:
                self._after = True
            return
        walk = self.walk
        target = self.support_target(ball_xy, direction)
        current = walk.queue.current
        foot_y = walk.spec.foot_y_m
        kick_foot = self.kick.kick_foot
        sign = 1.0 if self.support == "left" else -1.0
        if (
            current is not None
            and current.step.kind == "walk"
            and current.step.support == kick_foot
            and current.time + current.step.period - walk.time >= 2 * walk.dt - 1e-9
        ):
            # this step lands the kick's support foot: the kick follows it, if aligned there
            landing = current.step.foot_end(self.support)
            self._error = np.asarray(pose_relative(target, landing))
            if self.tolerance.holds(self._error):
                if walk.landing is not None:  # the step lands the support foot at the target
                    walk.landing.land_at(current.step, target)
                self.hybrid.preview_kick(self.kick, self.trajectory)
                self._triggered = True
                return
        left, right, _, _ = _tail(walk)
        base = left if kick_foot == "left" else right
        nominal = pose_global((0.0, sign * 2.0 * foot_y, 0.0), base)
        error = pose_relative(target, nominal)
        self._error = np.asarray(error)
        walk.set_command(*approach_command(error, walk.spec.t_step_s))
        walk.start()


class StationaryApproach(_ApproachBase):
    """A ``stationary`` file: walk to the ball, stop, the stationary kick, walk on (see the
    module). ``phase`` says where it is."""

    def __init__(
        self,
        robot: Robot,
        kick: Kick,
        ball_radius: float,
        plan: Plan | None = None,
        tolerance: Tolerance = STATIONARY_TOLERANCE,
        gap: float = STATIONARY_GAP_M,
        hybrid: HybridController | None = None,
    ) -> None:
        super().__init__(robot, hybrid)
        self.robot = robot
        self.kick = kick
        self.plan = plan if plan is not None else prepare(robot, kick)
        self.kicker = StationaryKickController(robot)
        self.tolerance = tolerance
        self.gap = gap
        self.dt = 1.0 / robot.control_rate
        axis = np.asarray(strike_axis(kick), dtype=float)
        reach = _reach(robot, kick.kick_foot, axis) + ball_radius + gap
        # the ball (x, y) and its direction (yaw) in the kick sole's frame
        self.ball_from_foot = (
            float(reach * axis[0]),
            float(reach * axis[1]),
            math.atan2(float(axis[1]), float(axis[0])),
        )
        self.phase: Phase = "approach"
        self._phase_t = 0.0
        self._t = 0.0
        self._from: tuple[FloatArray, FloatArray, FloatArray] | None = None
        self._planned: tuple[Sighted, FloatArray] | None = None
        """Standing and kicking: the kick's support sole, sighted from (planted throughout)."""
        self._ball: tuple[FloatArray, float] | None = None
        self.stops = 0

    @property
    def triggered(self) -> bool:
        return self.phase != "approach"

    @property
    def kick_begun(self) -> bool:
        return self.phase in ("kick", "to_walk", "walking")

    @property
    def attempts(self) -> int:
        return self.stops

    @property
    def default_direction(self) -> float:
        return self.ball_from_foot[2]

    @property
    def sighted_from(self) -> tuple[Sighted, FloatArray] | None:
        """A planted sole, not the torso (:func:`sighting_sole`): walking, the step's support
        sole; standing on both feet before the kick, the kick sole (the ball's gap is the kick
        sole's: the stop's last landing is off its plan by 2-3 cm, which the other sole does not
        see); during the kick, its support sole."""
        if self._planned is not None:
            return self._planned
        p = self._last_poses()
        if p is None:
            return None
        if self.phase == "settle" and int(p.support_side[0]) == 0:
            foot = self.kick.kick_foot
            return foot, (p.left if foot == "left" else p.right)[0]
        return sighting_sole(p)

    def foot_target(self, ball_xy: ArrayLike, direction: float) -> FloatArray:
        """Where the kick sole must stand (3,) for the ball at ``ball_xy`` kicked toward
        ``direction``."""
        b = np.asarray(ball_xy, dtype=float)
        inverse = pose_relative((0.0, 0.0, 0.0), self.ball_from_foot)
        return pose_global(inverse, (float(b[0]), float(b[1]), direction))

    def _kick_foot(self, left: Pose2, right: Pose2) -> Pose2:
        return left if self.kick.kick_foot == "left" else right

    def update(self, ball_xy: ArrayLike, direction: float) -> None:
        self._ball = (np.asarray(ball_xy, dtype=float).copy(), direction)
        if self.phase != "approach":
            return
        walk = self.walk
        target = self.foot_target(ball_xy, direction)
        left, right = predict_stop(walk)
        error = pose_relative(target, self._kick_foot(left, right))
        self._error = np.asarray(error)
        if walk.active and self.tolerance.holds(error):
            walk.stop()
            self.stops += 1
            self._enter("stopping")
            return
        walk.set_command(*approach_command(error, walk.spec.t_step_s))
        walk.start()

    def _enter(self, phase: Phase) -> None:
        self.phase = phase
        self._phase_t = self._t

    def _stance_poses(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The walk's standing torso and soles (6,) each, in the feet's midpoint frame."""
        p = self.walk.poses()
        mid = _midpoint(p)
        return tuple(_in_frame(x[0], mid) for x in (p.torso, p.left, p.right))  # type: ignore[return-value]

    def _kick_pose(self, k: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The kick's torso and soles (6,) at sample ``k``, in its feet's midpoint frame."""
        tr = self.plan.trajectory
        left, right = tr.left_foot[k], tr.right_foot[k]
        mid = _pose(0.5 * (left[[0, 1, 5]] + right[[0, 1, 5]]))
        return tuple(_in_frame(x, mid) for x in (tr.torso[k], left, right))  # type: ignore[return-value]

    def _transition(
        self, a: tuple[FloatArray, ...], b: tuple[FloatArray, ...], s: float
    ) -> FloatArray:
        """Joint targets (nj,) a fraction ``s`` (min-jerk) of the way from stance ``a`` to ``b``
        (torso, left, right in the midpoint frame), by leg IK."""
        w = _min_jerk(s)
        torso, left, right = ((1.0 - w) * x + w * y for x, y in zip(a, b, strict=True))
        legs = solver_for(self.robot).solve(
            pose_to_transform(torso[None]),
            {"left": pose_to_transform(left[None]), "right": pose_to_transform(right[None])},
        )
        q = self.robot.q_stance.copy()
        for side, sol in legs.items():
            q[self.robot.leg_index[side]] = sol.q[0]
        return q

    def _walk_step(self, sensors: SensorSample) -> FloatArray:
        return self.hybrid.step(sensors)

    def step(self, sensors: SensorSample) -> FloatArray:
        t = self._t
        self._t += self.dt
        elapsed = t - self._phase_t
        if self.phase in ("approach", "walking"):
            return self._walk_step(sensors)
        if self.phase == "stopping":
            if self.walk.active or self.walk.current() is not None:
                return self._walk_step(sensors)
            self._enter("settle")
            elapsed = 0.0
        if self.phase == "settle":
            q = self._settle_step(sensors, elapsed)
            if q is not None:
                return q
            elapsed = 0.0
        return self._kick_step(sensors, t, elapsed)

    def _settle_step(self, sensors: SensorSample, elapsed: float) -> FloatArray | None:
        """The ``settle`` phase ``elapsed`` s in: the walk's targets while the robot settles
        (or steps again to correct its alignment), ``None`` once it enters ``to_kick``."""
        if elapsed < SETTLE_S:
            return self._walk_step(sensors)
        if not self._aligned_standing():
            self._enter("approach")  # slipped out of the tolerances: correcting steps
            self.walk.start()
            return self._walk_step(sensors)
        support = other(self.kick.kick_foot)
        p = self.walk.poses()
        self._planned = (support, (p.left if support == "left" else p.right)[0].copy())
        self._from = self._stance_poses()
        self._enter("to_kick")
        return None

    def _kick_step(self, sensors: SensorSample, t: float, elapsed: float) -> FloatArray:
        """The targets of the phases from standing to the walk again (``to_kick``, ``kick``,
        ``to_walk``), ``elapsed`` s into the current one at time ``t`` (s)."""
        plan = self.plan
        sag0 = plan.targets[0] - plan.trajectory.q[0]
        sag1 = plan.targets[-1] - plan.trajectory.q[-1]
        assert self._from is not None
        if self.phase == "to_kick":
            s = (elapsed + self.dt) / TRANSITION_S
            if s <= 1.0 + 1e-9:
                q = self._transition(self._from, self._kick_pose(0), s)
                return q + _min_jerk(s) * sag0
            self.kicker.reset(plan)
            self._enter("kick")
        if self.phase == "kick":
            if not self.kicker.done:
                return self.kicker.step(sensors)
            self._enter("to_walk")
            elapsed = 0.0
        if self.phase == "to_walk":
            s = (elapsed + self.dt) / TRANSITION_S
            last = len(plan.trajectory.t) - 1
            q = self._transition(self._kick_pose(last), self._from, s)
            if s < 1.0 - 1e-9:
                return q + (1.0 - _min_jerk(s)) * sag1
            self._planned = None
            self._enter("walking")
            self._after = True
            self.walk.start()
            return q
        return self._walk_step(sensors)

    def _aligned_standing(self) -> bool:
        """Standing: the ball (seen) lies :data:`STANDING_GAP_M` ahead of the kick sole's
        striking edge (planned), within the tolerances sideways and in yaw."""
        if self._ball is None:
            return True
        q = self.walk.queue
        target = self.foot_target(*self._ball)
        error = np.asarray(pose_relative(target, self._kick_foot(q.left, q.right)))
        u = np.asarray(self.ball_from_foot[:2]) / math.hypot(*self.ball_from_foot[:2])
        gap = self.gap + float(error[:2] @ u)  # the ball's gap ahead of the striking edge
        across = float(error[0] * -u[1] + error[1] * u[0])
        lo, hi = STANDING_GAP_M
        tol = self.tolerance
        return lo <= gap <= hi and tol.holds((0.0, across, error[2]))


def _midpoint(p: WalkPoses) -> Pose2:
    left, right = p.left[0], p.right[0]
    yaw = math.atan2(math.sin(left[5]) + math.sin(right[5]), math.cos(left[5]) + math.cos(right[5]))
    return (float(0.5 * (left[0] + right[0])), float(0.5 * (left[1] + right[1])), yaw)


def _in_frame(pose: ArrayLike, frame: Pose2) -> FloatArray:
    """A 6D pose (x, y, z, roll, pitch, yaw) seen from the planar ``frame``."""
    p = np.asarray(pose, dtype=float).copy()
    rel = pose_relative((p[0], p[1], p[5]), frame)
    p[0], p[1], p[5] = rel
    return p


def approach_for(
    robot: Robot, kick: Kick, ball_radius: float, hybrid: HybridController | None = None
) -> Approach:
    """The approach controller of ``kick``'s type (``walk_kick`` with its step sequence,
    ``stationary`` or ``preview``): the one construction ``play`` and the live walk share.
    ``hybrid``: the walk to drive from where it is now (the live walk's); default a new one,
    standing at the walk's stance (``play``)."""
    if kick.type == "stationary":
        return StationaryApproach(robot, kick, ball_radius, hybrid=hybrid)
    if kick.type == "preview":
        return PreviewApproach(robot, kick, ball_radius, hybrid=hybrid)
    return WalkKickApproach(robot, kick, ball_radius, hybrid=hybrid)


def sighting_sole(poses: WalkPoses) -> tuple[Side, FloatArray]:
    """The sole the ball is sighted from at the first sample of ``poses`` and its planned pose
    (6,; m, rad; walk frame): the step's support foot (standing, when both are planted, the
    left). A planted sole stands where the walk planned it unless it slipped, so the ball seen
    from it is where the kick needs it; the torso sags behind its plan under the servos' load
    (darwin_op standing after the walk's stop: 0.7-1.4 cm back, 3 deg less tilted), and the
    ball seen from the torso led the stop that much too far, into the ball."""
    side: Side = "right" if int(poses.support_side[0]) == 2 else "left"
    return side, (poses.left if side == "left" else poses.right)[0]


def seen_ball(
    ball_xy: ArrayLike, direction: float, actual_sole: ArrayLike, planned_sole: ArrayLike
) -> FloatArray:
    """The ball (x, y) and the kick direction (3,) as the controller sees them (walk frame,
    m, m, rad): the ball at ``ball_xy`` (world, m) to be kicked toward ``direction`` (world,
    rad), relative to the sighted body's actual planar pose ``actual_sole`` (x, y, yaw;
    world), carried onto its planned pose ``planned_sole`` (6,: x, y, z, roll, pitch, yaw;
    walk frame; :attr:`Approach.sighted_from`: the torso or a sole). Perfect perception and
    proprioception, as ``play`` and the live walk feed :meth:`Approach.update`."""
    b = np.asarray(ball_xy, dtype=float)
    p = np.asarray(planned_sole, dtype=float)
    rel = pose_relative((float(b[0]), float(b[1]), direction), _pose(actual_sole))
    return np.asarray(pose_global(rel, (float(p[0]), float(p[1]), float(p[5]))))
