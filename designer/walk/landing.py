"""The swing foot's landing, measured by the encoders, and the swing targets corrected by it.

A position servo lags its target (the DC servo model: the back-EMF line and the P gain), and a
swing leg's joints go out and back within the 0.2 s of single support: the hip flexes and
extends, the knee bends and straightens. Lagging, the foot lands where the joints were some
tens of ms before: darwin_op at the authors' body height lands 3 to 5 cm short of its target
(the knee target turns at 12-15 rad/s, the MX-28 gives 5.24), op3 lands 3 cm beyond it (its hip
still flexed when the knee has straightened). The walk's plan is open loop (the authors'), so
each landing error is lost stride: 0.37x and 1.6x the command (designer/walk/README.md).

:class:`LandingCorrection` measures each landing when the landed foot takes the weight (the
start of the next single support, both feet on the ground): the landed sole's planar pose in the
other sole's frame from the joint encoders (pinocchio forward kinematics, no world estimate
needed), against the plan's. ``GAIN`` of the error a step goes into a per-foot offset of that foot's
swing target (x, y, yaw in the support sole's frame), learnt on the swings' travel (a moving
average of their length and turn): a swing shorter than those takes the offset scaled down in
proportion (nothing for a step in place, a little for the short correcting steps before a
kick). A slow turn's steps move the swing foot only a few mm (4.5 mm a step for darwin_op at a
quarter of its turning limit), too little for that offset to learn from, yet their x and y
errors add up (darwin_op drifted 0.035 m/s sideways): a turning step's (:func:`turning`) go
into a second per-foot offset, the turn offset (x, y), which only turning steps take, scaled by
their turn. The offsets are faded in along the swing with its ground profile (none at
lift-off, all of it at touchdown) and kept within the stance limits; the COM plan (the ZMP on
the real feet) is not changed. Steady, the servos then put the foot where the plan wants it.

Scaled through zero, the offset under-corrects short swings: a step in place lags too (the
raw lag, plan less encoders plus the offset applied, is 1.0 cm for a step in place, 1.8-2.1 cm
for 2 cm, 2.5 cm for 4 cm and 2.4-3.5 cm for the 6 cm strides: ``play`` darwin_op
preview_front_left), so a short step lands about 1 cm short where a stride lands within 3 mm.
:meth:`LandingCorrection.expected_error` predicts it for a planned step, the raw lag taken as
linear in the travel between the step in place's (``in_place``, learnt from the landings too
short to correct, pooled over both feet, y and yaw mirrored) and the learnt travel's: the error
``(1 - s)·in_place + s·residual`` at ``s`` of the learnt travel, ``residual`` what the strides
still miss. The walk itself is left as it lands (a floor for short steps everywhere was tried:
designer/walk/README.md); a controller that needs one step's foot at a given place asks for it
(:meth:`LandingCorrection.land_at`: the preview kick's support foot,
:class:`designer.controllers.approach.PreviewApproach`), and that step's offset moves the
target there and makes up the predicted error.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray
from ..robot.ik import sole_in_torso
from ..robot.platform import Robot
from .queue import Played
from .se2 import pose_global, pose_relative, wrap
from .step import Side, Step, other
from .swing import ground_profile, single_support_phase

GAIN = 0.8
"""Fraction of a measured landing error taken into the offset each step: the offset converges
geometrically (halving the remaining error each step) without overshooting a steady error."""

LIMIT = np.array([0.05, 0.05, 0.3])
"""Largest offset (m forward, m left, rad yaw) in the support sole's frame."""

TRAVEL = np.array([0.01, 0.01, np.radians(3.0)])
"""Least planned travel (:func:`travel_size`: m, m, rad) for a landing to be measured along an
axis: below it the error is not the swing's lag."""

TURN_TRAVEL_M = 0.002
"""A turning step (planned to turn ``TRAVEL[2]`` or more, its swing foot travelling less than
``TRAVEL[0]``) has its landing's x and y measured from this much travel (m) on: into the turn
offsets, which only turning steps take."""


def turning(size: FloatArray) -> bool:
    """A swing of travel size ``size`` (:func:`travel_size`) is a turning step: it turns
    ``TRAVEL[2]`` or more while its foot travels from ``TURN_TRAVEL_M`` to under ``TRAVEL[0]``."""
    return bool(size[2] >= TRAVEL[2] and TURN_TRAVEL_M <= size[0] < TRAVEL[0])


MEASURED = ("walk",)
"""Step kinds whose landings are measured (the walking steps; a kick step's swing is its own)."""

CORRECTED = ("walk", "stop", "kick_support", "kick_after")
"""Step kinds whose swing targets take the offsets (all but the start's step in place and the
kick step: its swing is the kick's own motion, not the walking swing whose lag the offsets
were learnt on; moved by them op3's kick foot, which lands walking 3 cm beyond its target, met
the ball 3 cm short: ``play`` op3 walk_front_right from 0.5 m at +/-20 deg 0.24 / 0.19 m, not
moved 0.32 / 0.31 m)."""


def planar(T: FloatArray) -> FloatArray:
    """(x, y, yaw) (3,) of a transform (4, 4): its translation's x, y and its yaw."""
    return np.array([T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])])


def travel_size(travel: FloatArray) -> FloatArray:
    """(d, d, |yaw|) (3,): a swing's planned planar travel ``travel`` (3,) (m, m, rad) as the
    size the errors scale with: its length for x and y (a sidestep's lag also leaves the foot
    behind or ahead), its turn for yaw."""
    d = float(np.hypot(travel[0], travel[1]))
    return np.array([d, d, abs(float(travel[2]))])


def mirrored(v: FloatArray, side: Side) -> FloatArray:
    """A planar offset (3,) (x, y, yaw) of the ``side`` foot as the left foot's, or back: y
    and yaw negated for the right foot."""
    return np.asarray(v if side == "left" else v * np.array([1.0, -1.0, -1.0]))


def swing_travel(step: Step) -> FloatArray:
    """``step``'s swing foot's planned planar travel (3,; m, m, rad) in its support sole's
    frame."""
    swing = other(step.support)
    base = step.foot_start(step.support)
    travel = pose_relative(step.foot_end(swing), base) - pose_relative(step.foot_start(swing), base)
    travel[2] = float(wrap(travel[2]))
    return np.asarray(travel)


def measured_landing(robot: Robot, q: FloatArray, landed: Side) -> FloatArray:
    """The ``landed`` sole's planar pose (3,) (m, m, rad) in the other sole's frame, from joint
    angles ``q`` (nj,) rad (``robot.joint_names`` order), both soles taken as flat on the ground."""
    soles = {
        side: sole_in_torso(robot, side, q[robot.leg_index[side]][None])[0]
        for side in (landed, other(landed))
    }
    rel = np.linalg.solve(soles[other(landed)], soles[landed])
    return planar(rel)


class LandingCorrection:
    """Per-foot swing target offsets (x, y, yaw in the support sole's frame) learnt from the
    measured landings (module docstring)."""

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.reset()

    def reset(self) -> None:
        self.offsets: dict[str, FloatArray] = {"left": np.zeros(3), "right": np.zeros(3)}
        self.sizes: dict[str, FloatArray] = {"left": np.zeros(3), "right": np.zeros(3)}
        self.errors: dict[str, FloatArray] = {"left": np.zeros(3), "right": np.zeros(3)}
        self.turn_offsets: dict[str, FloatArray] = {"left": np.zeros(2), "right": np.zeros(2)}
        """Per foot, the x and y offset (2,) learnt on turning steps (:func:`turning`), at the
        turn ``turn_sizes`` (rad, moving average)."""
        self.turn_sizes: dict[str, float] = {"left": 0.0, "right": 0.0}
        self.residuals: dict[str, FloatArray] = {"left": np.zeros(3), "right": np.zeros(3)}
        """Per foot, the landing error (3,) left along the axes corrected (moving average)."""
        self.in_place = np.zeros(3)
        """The raw lag (3,) of a step in place (plan less landing plus the offset applied, m,
        m, rad; the left foot's: a right foot's y and yaw mirrored), from the landings too
        short to correct along an axis (moving average; the walk's start steps in place)."""
        self._in_place_seen = np.zeros(3, dtype=bool)
        self._exact: tuple[Step, FloatArray] | None = None
        self._measured: Played | None = None

    def measure(self, current: Played, previous: Played | None, time: float, q: FloatArray) -> None:
        """Once a step (``current``, being played at walk time ``time`` s), when single support
        starts: the landing of its support foot, which ``previous`` swung, against the plan;
        ``q`` the joint encoders (nj,) rad."""
        step = current.step
        if current is self._measured or previous is None or previous.step.kind not in MEASURED:
            return
        if time - current.time < step.ph_single[0] * step.period:
            return
        self._measured = current
        if abs(previous.time + previous.step.period - current.time) > 1e-6:
            return  # another controller played between them (a preview kick): not a landing
        landed = step.support
        base = previous.step.foot_start(other(landed))
        plan = pose_relative(previous.step.foot_end(landed), base)
        size = travel_size(plan - pose_relative(previous.step.foot_start(landed), base))
        err = np.asarray(plan) - measured_landing(self.robot, q, landed)
        err[2] = float(wrap(err[2]))
        self.errors[landed] = err
        along = size >= TRAVEL
        applied = self.offset(previous.step) if previous.step.kind in CORRECTED else np.zeros(3)
        raw = mirrored(err + applied, landed)
        learnt = self.in_place + GAIN * (raw - self.in_place)
        known = np.where(self._in_place_seen, learnt, raw)
        self.in_place = np.where(along, self.in_place, known)
        self._in_place_seen |= ~along
        residual = self.residuals[landed]
        self.residuals[landed] = np.where(along, residual + GAIN * (err - residual), residual)
        # the offset at full size, and the travel it was learnt at (both moving averages)
        offset = self.offsets[landed] + GAIN * err
        self.offsets[landed] = np.where(along, np.clip(offset, -LIMIT, LIMIT), self.offsets[landed])
        self.sizes[landed] = np.where(
            along, self.sizes[landed] + GAIN * (size - self.sizes[landed]), self.sizes[landed]
        )
        if turning(size):
            turn = self.turn_offsets[landed] + GAIN * err[:2]
            self.turn_offsets[landed] = np.clip(turn, -LIMIT[:2], LIMIT[:2])
            self.turn_sizes[landed] += GAIN * (float(size[2]) - self.turn_sizes[landed])

    def _scale(self, swing: Side, travel: FloatArray) -> FloatArray:
        """(3,) a ``swing`` foot's planned travel (3,; m, m, rad in the support sole's frame) as
        a fraction (0-1) of the travel its offset was learnt on (0 before any was)."""
        learnt = self.sizes[swing]
        scale = np.clip(travel_size(travel) / np.where(learnt > 0, learnt, 1.0), 0.0, 1.0)
        return np.asarray(np.where(learnt > 0, scale, 0.0))

    def offset(self, step: Step) -> FloatArray:
        """The swing target's offset (3,) (m, m, rad in the support sole's frame) for ``step``:
        the swing foot's learnt offset, scaled down for a swing shorter than those it was learnt
        on; for the step of :meth:`land_at`, moved there."""
        swing = other(step.support)
        travel = swing_travel(step)
        offset = self.offsets[swing] * self._scale(swing, travel)
        size = travel_size(travel)
        if turning(size) and self.turn_sizes[swing] > 0.0:
            scale = min(float(size[2]) / self.turn_sizes[swing], 1.0)
            offset[:2] += self.turn_offsets[swing] * scale
        if self._exact is not None and step is self._exact[0]:
            offset = offset + self._exact[1] + self.expected_error(swing, travel)
        return np.asarray(offset)

    def land_at(self, step: Step, pose: ArrayLike) -> None:
        """Land ``step``'s swing foot at planar pose ``pose`` (walk frame; near its planned
        landing): its offset moves the target there and makes up the error
        :meth:`expected_error` predicts (a controller's, for the one step whose landing it
        needs, such as the preview kick's support foot)."""
        base = step.foot_start(step.support)
        rel = pose_relative(pose, base) - pose_relative(step.foot_end(other(step.support)), base)
        rel[2] = float(wrap(rel[2]))
        self._exact = (step, rel)

    def expected_error(self, swing: Side, travel: FloatArray) -> FloatArray:
        """Where the ``swing`` foot, planned to travel ``travel`` (3,; m, m, rad in the support
        sole's frame) in a walking step, is expected to land short of its plan (3,): plan less
        landing in the support sole's frame, with the offset :meth:`swing_pose` gives it
        (module docstring)."""
        s = self._scale(swing, travel)
        return np.asarray((1.0 - s) * mirrored(self.in_place, swing) + s * self.residuals[swing])

    def _within_stance(self, rel: FloatArray, swing: Side) -> FloatArray:
        """``rel`` (swing sole in the support sole's frame) clamped to the stance limits, as the
        planner clamps its targets (:meth:`designer.walk.planner.StepPlanner.swing_target`)."""
        sp = self.robot.spec.walk
        sign = 1.0 if swing == "left" else -1.0
        out = np.array(rel, dtype=float)
        out[0] = np.clip(out[0], *sp.stance_limit_x_m)
        out[1] = sign * np.clip(sign * out[1], *sp.stance_limit_y_m)
        out[2] = sign * np.clip(sign * out[2], *np.radians(sp.stance_limit_yaw_deg))
        return out

    def swing_pose(self, current: Played, time: float, planned: FloatArray) -> FloatArray:
        """The swing foot's target pose (6,) for planned pose ``planned`` (6,) (walk frame) at
        walk time ``time`` s of step ``current``: moved by the foot's offset in the support
        sole's frame, scaled by the swing's ground profile."""
        step = current.step
        out = np.array(planned, dtype=float)
        if step.kind not in CORRECTED:
            return out
        swing = other(step.support)
        s, _ = single_support_phase(step, [time - current.time])
        h, _ = ground_profile(s)
        base = np.asarray(step.foot_start(step.support), dtype=float)
        rel = pose_relative(out[[0, 1, 5]], base) + h[0] * self.offset(step)
        out[[0, 1, 5]] = pose_global(self._within_stance(rel, swing), base)
        return out
