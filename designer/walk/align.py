"""Online alignment of a walk-kick to the ball (paper section IV).

When a kick is wanted, the support step's target is corrected from the ball's position relative
to the robot: the support step puts the standing foot where the kick foot, swinging to its
strike point (``strike_ahead`` m ahead of it, ``strike_out`` beyond the walk's separation),
meets the ball: a front kick with its toe, facing the intended kick direction; a side kick with
its outer edge, the feet at 90° to the intended direction (:func:`standing_target`). The kick
starts only when that target lies within the tolerances of where the support step would put the
foot anyway (:func:`nominal_standing`; the authors: 0.02 m in x, 0.01 m in y, 10°); otherwise
correcting steps come first: the walk is commanded toward the target
(:func:`correcting_command`) and the check repeats at each step boundary.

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
from .kick import WalkKick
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
SIDE_HOLD_BACK_M = 0.20
"""A side kick's correcting steps aim this far behind the target (m, along the standing foot)
until the sideways error is within :data:`SIDE_HOLD_Y_M`: the ball lies beside the kick foot
at the kick, so walking level with it before the feet are lined up kicks it ahead (op3 dribbled
the ball 0.6 m and never aligned, approaching from 20°)."""
SIDE_HOLD_Y_M = 0.03
"""See :data:`SIDE_HOLD_BACK_M` (m)."""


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
    :meth:`~designer.walk.kick.WalkKick.ball_angle` (a side kick: 90° to it)."""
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
    ) -> None:
        self.walk = walk
        self.kick_foot: Side = kick_foot
        self.kick = kick
        self.toe_m = toe_m
        self.ball_radius = ball_radius
        self.tolerance = tolerance or Tolerance()
        poly = walk.robot.foot_polygon(kick_foot)
        self.half_width_m = float(np.abs(poly[:, 1]).max())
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

    def update(self, ball_xy: ArrayLike, direction: float) -> Decision:
        """Command the walk toward the alignment; start the kick when aligned at a step boundary
        whose next planned step is the support step on the kick foot."""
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
        if d.aligned and boundary and next_support == self.kick_foot and walk.active:
            walk.kick(
                self.kick_foot,
                self.kick,
                (float(d.target[0]), float(d.target[1]), float(d.target[2])),
            )
            self.triggered = True
            return Decision(d.error, True, True, d.target)
        error = d.error
        if self.kick.kind == "side" and abs(float(error[1])) > SIDE_HOLD_Y_M:
            error = np.array([min(float(error[0]), float(error[0]) - SIDE_HOLD_BACK_M), *error[1:]])
        walk.set_command(*correcting_command(error, walk.spec.t_step_s))
        walk.start()
        return d
