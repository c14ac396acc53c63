"""Online alignment of a walk-kick to the ball (paper section IV).

When a kick is wanted, the support step's target is corrected from the ball's position relative
to the robot: the support step puts the standing foot where the kick foot, swinging to its
strike point (``strike_ahead`` m ahead of it, ``strike_out`` beyond the walk's separation),
meets the ball: a front kick with its toe, facing the intended kick direction; a side kick with
its outer edge, the feet at 90° to the intended direction (:func:`standing_target`). The kick
starts only when that target lies within the tolerances of where the support step would put the
foot anyway (:func:`nominal_standing`; the authors: 0.02 m in x, 0.01 m in y, 10°); otherwise
correcting steps come first: the walk is commanded toward the target
(:func:`correcting_command`) and the check repeats at each step boundary. A side kick's
correcting steps follow a route within the walk's (or the approach's) speed caps
(:func:`route_command`, toward :meth:`Aligner.side_aim`: behind the target while beside the
ball), and it starts only once the walk is slow (:data:`SIDE_TRIGGER_SPEED_MPS`). A front
kick's correcting steps walk straight at the target within the caps (:func:`capped_command`).
Either kick starts only while the walk turns slowly (:data:`TRIGGER_TURN_RAD_S`).

All poses are planar ``(x, y, yaw)`` (m, m, rad) in the walk's frame
(:mod:`designer.walk.se2`); the ball's position is given in the same frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray
from .controller import WalkController
from .kick_steps import WalkKick
from .se2 import pose_global, pose_relative
from .step import Pose2, Side, other

STRIKE_DEPTH_M = 0.05
"""The toe's planned strike point lies this far inside the ball (fitted in MuJoCo on darwin_op's
DC servos, which leave the swinging foot several cm short of its target: aimed 0.01 m in, the
foot barely reaches the ball, 0.02 m of travel; 0.03 m: 0.27 m; 0.05 m: 0.41 m)."""
SIDE_STRIKE_DEPTH_M = 0.02
"""A side kick's planned strike point lies this far inside the ball: the kick foot's outer edge
at the strike, from the ball's centre, is ``ball_radius − SIDE_STRIKE_DEPTH_M`` (fitted in
MuJoCo, designer/walk/README.md)."""
COMMAND_GAIN = 0.8
"""Correcting steps: this fraction of the error is commanded per two steps."""
SIDE_CLEAR_M = 0.03
"""A side kick's correcting steps keep the kick foot this far (m) clear of the ball: the ball lies
beside the kick foot at the kick, so walking level with it before the feet are lined up kicks
it ahead (op3 dribbled the ball 0.6 m and never aligned, approaching from 20°). Beside the
ball by more than :data:`SIDE_HOLD_Y_M`, the aim lies ``toe + ball radius + SIDE_CLEAR_M``
behind the target (:meth:`Aligner.side_aim`)."""
SIDE_HOLD_Y_M = 0.03
"""How far (m) the feet may stand toward the ball's side of the target and walk level with it:
the ball then clears the kick foot's outer edge by ``strike_out − SIDE_STRIKE_DEPTH_M −
SIDE_HOLD_Y_M`` (0.01 m). From there to twice it the hold-back grows to its full size
(a funnel: a step that crosses it does not make the aim jump)."""
SIDE_TRIGGER_SPEED_MPS = 0.05
"""A side kick starts only when the walk's planned velocity is within this (m/s, planar)."""
TRIGGER_TURN_RAD_S = 0.10
"""A walk-kick starts only when the walk's planned turn rate is within this (rad/s)."""
SIDE_NEAR_M = 0.10
"""A side kick's route (:func:`route_command`): within this distance (m) of the aim the robot
turns to the target's heading; beyond twice it, it may walk turned toward the aim."""
SIDE_TURN_MAX_RAD = 0.6
"""A side kick's route: the most (rad) it turns away from the target's heading to walk to a
far aim at its fastest."""


@dataclass(frozen=True)
class Tolerance:
    """How far (m forward, m sideways, deg) the corrected support target may lie from the
    nominal one for the kick to start (the authors' 0.02 m, 0.01 m, 10°)."""

    x_m: float = 0.02
    y_m: float = 0.01
    yaw_deg: float = 10.0

    def holds(self, error: ArrayLike) -> bool:
        e = np.asarray(error, dtype=float)
        return bool(
            abs(e[0]) <= self.x_m
            and abs(e[1]) <= self.y_m
            and abs(math.degrees(e[2])) <= self.yaw_deg
        )


def _side_sign(kick_foot: Side) -> float:
    """+1 when the kick foot stands left of the other foot."""
    return 1.0 if kick_foot == "left" else -1.0


def ball_offset(
    kick: WalkKick,
    kick_foot: Side,
    foot_y: float,
    toe_m: float,
    ball_radius: float,
    half_width_m: float = 0.0,
) -> FloatArray:
    """Where the ball's centre lies (2,) m in the standing foot's frame when the kick foot
    meets it at its strike pose: front, ``toe_m + ball_radius − STRIKE_DEPTH_M`` ahead of the
    strike pose (its toe in the ball); side, ``half_width_m + ball_radius −
    SIDE_STRIKE_DEPTH_M`` beyond its outer edge (away from the standing foot)."""
    sign = _side_sign(kick_foot)
    strike = (kick.strike_ahead, sign * (2.0 * foot_y + kick.strike_out))
    if kick.kind == "side":
        reach = half_width_m + ball_radius - SIDE_STRIKE_DEPTH_M
        return np.array([strike[0], strike[1] + sign * reach])
    reach = toe_m + ball_radius - STRIKE_DEPTH_M
    return np.array([strike[0] + reach, strike[1]])


def standing_target(
    ball_xy: ArrayLike,
    direction: float,
    kick_foot: Side,
    kick: WalkKick,
    foot_y: float,
    toe_m: float,
    ball_radius: float,
    half_width_m: float = 0.0,
) -> FloatArray:
    """The standing (non-kick) foot's pose (3,) after the support step for a ball at
    ``ball_xy`` (m) kicked toward ``direction`` (rad): the kick foot's strike pose lies
    ``strike_ahead`` ahead and ``2·foot_y + strike_out`` beside it, the ball at
    :func:`ball_offset` from it; the standing foot faces ``direction`` less the kick's
    :meth:`~designer.walk.kick_steps.WalkKick.ball_angle` (a side kick: 90° to it)."""
    offset = ball_offset(kick, kick_foot, foot_y, toe_m, ball_radius, half_width_m)
    yaw = direction - kick.ball_angle(kick_foot)
    b = np.asarray(ball_xy, dtype=float)
    c, s = math.cos(yaw), math.sin(yaw)
    x = float(b[0]) - (c * offset[0] - s * offset[1])
    y = float(b[1]) - (s * offset[0] + c * offset[1])
    return np.asarray(pose_global((0.0, 0.0, 0.0), (x, y, yaw)))


def kick_point(
    kick_foot_pose: ArrayLike,
    kick_foot: Side,
    kick: WalkKick,
    foot_y: float,
    toe_m: float,
    ball_radius: float,
    half_width_m: float = 0.0,
) -> FloatArray:
    """The nominal ball position (2,) m: where the uncorrected kick from a kick foot at
    ``kick_foot_pose`` meets the ball (the inverse of :func:`standing_target`)."""
    standing = nominal_standing(kick_foot_pose, kick_foot, kick, foot_y)
    offset = ball_offset(kick, kick_foot, foot_y, toe_m, ball_radius, half_width_m)
    return pose_global((float(offset[0]), float(offset[1]), 0.0), standing)[:2]


def nominal_standing(
    kick_foot_pose: ArrayLike, kick_foot: Side, kick: WalkKick, foot_y: float
) -> FloatArray:
    """Where the uncorrected support step puts the standing foot (3,): ``support_ahead`` in
    front of the kick foot at ``kick_foot_pose``, ``2·foot_y + support_out`` beside it."""
    local = (kick.support_ahead, -_side_sign(kick_foot) * (2.0 * foot_y + kick.support_out), 0.0)
    return pose_global(local, kick_foot_pose)


def tail_feet(walk: WalkController) -> tuple[Pose2, Pose2, Side | None]:
    """The feet (left, right) after the last step queued, and that step's support foot."""
    q = walk.queue
    last = q.pending[-1] if q.pending else (q.current.step if q.current is not None else None)
    if last is None:
        return q.left, q.right, q.last_support
    return last.left_end, last.right_end, last.support


def correcting_command(error: ArrayLike, period: float, gain: float = COMMAND_GAIN) -> FloatArray:
    """The walk velocity (vx m/s, vy m/s, vyaw rad/s) that closes ``gain`` of ``error`` (the
    target seen from the nominal standing pose, m, m, rad) in two steps of ``period`` s (the
    planner clamps it to the limits)."""
    return np.asarray(error, dtype=float) * gain / (2.0 * period)


def capped_command(
    error: ArrayLike, period: float, speed: ArrayLike, gain: float = COMMAND_GAIN
) -> FloatArray:
    """:func:`correcting_command` within ``speed`` (the largest |vx|, |vy|, |vyaw|), its
    planar part scaled down as a whole: the feet walk straight at the target (clipping each
    axis would close the larger error first and walk level with a ball still beside the feet,
    into it)."""
    cap = np.abs(np.asarray(speed, dtype=float))
    v = correcting_command(error, period, gain)
    scale = max(1.0, *(abs(float(v[k])) / float(cap[k]) for k in (0, 1) if cap[k] > 0.0))
    vyaw = min(max(float(v[2]), -float(cap[2])), float(cap[2]))
    return np.array([float(v[0]) / scale, float(v[1]) / scale, vyaw])


def route_command(
    error: ArrayLike,
    period: float,
    speed: ArrayLike,
    gain: float = COMMAND_GAIN,
    near: float = SIDE_NEAR_M,
    turn_max: float = SIDE_TURN_MAX_RAD,
) -> FloatArray:
    """The walk velocity (vx m/s, vy m/s, vyaw rad/s) that walks straight to the aim
    ``error`` (m, m, rad, seen from the nominal standing pose) within ``speed`` (the largest
    |vx|, |vy|, |vyaw|). The planar part is :func:`correcting_command`'s, scaled down as a
    whole (its direction kept: clipping each axis would walk the diagonal, then sideways only,
    the walk's slowest). Farther than ``2·near`` the robot turns (at most ``turn_max`` off the
    aim's heading) so that the aim lies within the diagonal of ``speed`` (vx and vy both at
    their caps: the fastest the walk goes); within ``near`` it turns to the aim's heading,
    in between it blends."""
    e = np.asarray(error, dtype=float)
    cap = np.abs(np.asarray(speed, dtype=float))
    v = correcting_command(e, period, gain)
    planar = v[:2]
    scale = max(1.0, *(abs(float(planar[k])) / float(cap[k]) for k in (0, 1) if cap[k] > 0.0))
    planar = planar / scale
    distance = math.hypot(float(e[0]), float(e[1]))
    yaw = float(e[2])
    if distance > 1e-9 and e[0] > 0.0:
        bearing = math.atan2(float(e[1]), float(e[0]))
        diagonal = math.atan2(float(cap[1]), float(cap[0]))
        want = min(max(yaw, bearing - diagonal), bearing + diagonal)
        want = min(max(want, yaw - turn_max), yaw + turn_max)
        far = min(max((distance - near) / near, 0.0), 1.0)
        yaw += far * (want - yaw)
    vyaw = min(max(yaw * gain / (2.0 * period), -float(cap[2])), float(cap[2]))
    return np.array([float(planar[0]), float(planar[1]), vyaw])


@dataclass(frozen=True)
class Decision:
    """One alignment check: ``error`` (3,) target from nominal (m, m, rad), ``aligned`` within
    the tolerances, ``triggered`` the kick was started with ``target`` (3,)."""

    error: FloatArray
    aligned: bool
    triggered: bool
    target: FloatArray


class Aligner:
    """Aligns a walk-kick with ``kick_foot`` (steps ``kick``, front or side) to a ball: call
    :meth:`update` every control tick before :meth:`WalkController.step`; it commands the walk
    toward the alignment and starts the kick (once) at a step boundary where the next step is
    the support step and the target lies within ``tolerance``."""

    def __init__(
        self,
        walk: WalkController,
        kick_foot: Side,
        kick: WalkKick,
        toe_m: float,
        ball_radius: float,
        tolerance: Tolerance | None = None,
        speed: ArrayLike | None = None,
    ) -> None:
        self.walk = walk
        self.kick_foot: Side = kick_foot
        self.kick = kick
        self.toe_m = toe_m
        self.ball_radius = ball_radius
        self.tolerance = tolerance or Tolerance()
        poly = walk.robot.foot_polygon(kick_foot)
        self.half_width_m = float(np.abs(poly[:, 1]).max())
        lo, hi = walk.spec.velocity_limits
        self.speed = np.asarray(
            np.minimum(np.abs(lo), np.abs(hi)) if speed is None else np.abs(np.asarray(speed)),
            dtype=float,
        )
        self.speed.flags.writeable = False
        self.triggered = False

    def check(self, ball_xy: ArrayLike, direction: float) -> Decision:
        """Where the support step must put the standing foot for the ball at ``ball_xy`` (walk
        frame, m) kicked toward ``direction`` (rad), and how far that is from nominal."""
        spec = self.walk.spec
        left, right, _ = tail_feet(self.walk)
        foot = left if self.kick_foot == "left" else right
        target = standing_target(
            ball_xy, direction, self.kick_foot, self.kick, spec.foot_y_m, self.toe_m,
            self.ball_radius, self.half_width_m,
        )  # fmt: skip
        nominal = nominal_standing(foot, self.kick_foot, self.kick, spec.foot_y_m)
        error = pose_relative(target, nominal)
        return Decision(error, self.tolerance.holds(error), False, target)

    def update(self, ball_xy: ArrayLike, direction: float, may_start: bool = True) -> Decision:
        """Command the walk toward the alignment; start the kick when aligned at a step boundary
        whose next planned step is the support step on the kick foot, if ``may_start`` (the
        caller's own gate: ``play``'s approach waits for a complete sighting)."""
        d = self.check(ball_xy, direction)
        if self.triggered:
            return d
        walk = self.walk
        _, _, support = tail_feet(walk)
        current = walk.queue.current
        boundary = current is None or (
            walk.queue.time + walk.dt >= current.time + current.step.period - 1e-9
        )
        next_support = "left" if support is None else other(support)
        if (
            may_start
            and d.aligned
            and boundary
            and next_support == self.kick_foot
            and walk.active
            and (self.kick.kind != "side" or self.slow_enough())
            and self.turning_slowly()
        ):
            walk.kick(
                self.kick_foot,
                self.kick,
                (float(d.target[0]), float(d.target[1]), float(d.target[2])),
            )
            self.triggered = True
            return Decision(d.error, True, True, d.target)
        if self.kick.kind == "side":
            aim = self.side_aim(self.route_error(d.target))
            walk.set_command(*route_command(aim, walk.spec.t_step_s, self.speed))
        else:
            walk.set_command(*capped_command(d.error, walk.spec.t_step_s, self.speed))
        walk.start()
        return d

    def turning_slowly(self) -> bool:
        """Whether the walk's planned turn rate (the last step's) lies within
        :data:`TRIGGER_TURN_RAD_S`: a walk-kick started while still turning fast falls (darwin_op
        from a ball 0.3 m to its right, turning at 0.23 rad/s)."""
        return abs(float(self.walk.velocity[2])) <= TRIGGER_TURN_RAD_S + 1e-9

    def slow_enough(self) -> bool:
        """Whether the walk's planned velocity (the last step's) lies within
        :data:`SIDE_TRIGGER_SPEED_MPS`: a side kick started walking faster strikes the ball
        with the foot's heel half (op3 overshoots its planned steps forward)."""
        v = self.walk.velocity
        return math.hypot(float(v[0]), float(v[1])) <= SIDE_TRIGGER_SPEED_MPS + 1e-9

    def route_error(self, target: ArrayLike) -> FloatArray:
        """The standing ``target`` (3,) seen as the feet's midpoint (3,): where the feet's
        midpoint must stand at the support step, from the midpoint of the feet after the last
        step queued (m, m, rad). Unlike :meth:`check`'s error, seen from the kick foot, it does
        not jump with the steps' parity (walking sideways or turning, only the leading foot
        moves ahead)."""
        left, right, _ = tail_feet(self.walk)
        k = self.kick
        sign = _side_sign(self.kick_foot)
        mid_target = pose_global(
            (-0.5 * k.support_ahead, sign * (self.walk.spec.foot_y_m + 0.5 * k.support_out), 0.0),
            target,
        )
        yaw = math.atan2(
            math.sin(left[2]) + math.sin(right[2]), math.cos(left[2]) + math.cos(right[2])
        )
        mid = (0.5 * (left[0] + right[0]), 0.5 * (left[1] + right[1]), yaw)
        return np.asarray(pose_relative(mid_target, mid))

    def side_aim(self, error: ArrayLike) -> FloatArray:
        """Where a side kick's correcting steps aim (3,), seen from the robot (``error``: the
        target seen from it, :meth:`route_error`): the target, or up to ``toe + ball radius +``
        :data:`SIDE_CLEAR_M` behind it (along the target's heading) while the robot stands
        more than :data:`SIDE_HOLD_Y_M` beside it on the ball's side (the kick foot would walk
        into the ball): approaching from there, the feet line up with the ball behind it."""
        e = np.asarray(error, dtype=float)
        robot = pose_relative((0.0, 0.0, 0.0), e)  # the robot in the target's frame
        # the ball lies on the kick foot's side of the target
        beside = _side_sign(self.kick_foot) * float(robot[1])
        funnel = min(max((beside - SIDE_HOLD_Y_M) / SIDE_HOLD_Y_M, 0.0), 1.0)
        hold = funnel * (self.toe_m + self.ball_radius + SIDE_CLEAR_M)
        return np.asarray(pose_global((-hold, 0.0, 0.0), e))
