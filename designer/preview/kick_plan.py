"""The preview kick's plan (paper section V.D): a kick file's elements as one long kick step of
the ZMP preview sub-controller, between two switches with the analytic walk.

A kick file of type ``preview`` describes the feet with the stationary kick's KICK_i elements
(:mod:`designer.kick.io`), sampled by :func:`designer.motion.trajectory.generate` at the control
rate (profiles ``smooth``, ``swing``, ``joint_swing`` as for the stationary kick). Here:

- **Feet**: the file's poses are read relative to the **support foot** of the kick (the foot
  standing in its single-support elements): the kick foot's pose in the support sole's frame is
  the file's ``inv(T_support)·T_kick`` at every sample, carried into the walk's world frame by
  the support sole's pose at the handover (it does not move). Element 0 starts from the feet
  as the walk left them, not from the file's stance: the kick foot's planar offset (x, y, yaw in
  the support sole's frame) from the file's first pose is faded out over element 0 on a
  minimum-jerk curve, so the kick foot leaves the ground from where it stood. The file's last
  pose of the kick foot is where it lands; the walk resumes from there.
- **Torso**: its x, y follow the preview COM (the walk's ``foot_x`` offset ahead of it, as the
  walk places it), faded over element 0 to, and over the last element back from, the torso
  that puts the model's full-body COM over the preview COM
  (:func:`designer.walk.controller.match_com`); its height, roll, pitch and yaw are the walk's
  (``body_height_m``, 0, ``body_tilt_deg``, the handover's yaw) plus the file's change from the
  platform's stance torso (so a kick file that starts and ends at the stance torso joins the
  walk without a jump). The file's torso x, y are not used: the preview controller places the
  COM.
- **ZMP reference** (the paper: "the center of the current support polygon"): the support
  sole's centre in a ``left``/``right`` element, the midpoint of both soles in a ``double``
  one; each change of reference is a linear ramp over ``RAMP_S`` (or the element, if
  shorter), the first from the walk's ZMP at the handover.
- **COM**: equation 15 (:func:`designer.preview.boundary.solve_boundary`) from the walk's COM
  state at the handover (eq. 13), with ``copies`` reactive walk steps at the walk velocity after
  the kick in the reference, pulled at the switch back (the kick's end) to the state the walk
  expects at the start of the first of them (eq. 14), as :func:`designer.preview.handover.
  plan_preview` does for walk steps.

Positions m, angles rad, times s on the walk's clock; planar poses ``(x, y, yaw)``; 6D poses
``(x, y, z, roll, pitch, yaw)``; all in the walk's world frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

from ..cache import readonly
from ..errors import KickDesignerError
from ..frames import FloatArray, IntArray, pose_to_transform, transform_to_pose
from ..kick.io import Kick
from ..motion.trajectory import Trajectory, generate
from ..robot.platform import Robot
from ..walk.analytic_zmp import ComState
from ..walk.controller import joint_targets, match_com
from ..walk.planner import StepPlanner
from ..walk.queue import Handover
from ..walk.sample import SUPPORTS, WalkPoses
from ..walk.se2 import pose_global
from ..walk.step import Pose2, Side, Step, other
from .boundary import DEFAULT_WEIGHTS, BoundaryWeights
from .control import PreviewParams, PreviewRun
from .handover import copies_for, hand_back, reactive_steps, step_reference

BALL_AHEAD_M = 0.01
"""The kick's strike point (:func:`strike_in_support`, :meth:`PreviewKickPlan.strike_step`'s
``via``, where the simulation puts the ball 1 cm short of the toe line:
:data:`BALL_CONTACT_BEFORE_M`) lies this far ahead of the kick foot's
stance pose, so the ball touches the toe line of a kick foot at its stance, where the
stationary kick's simulation puts it; the swing, aimed past it, meets it at its peak speed.
A platform in :data:`BALL_AHEAD_BY_ROBOT` uses its own figure."""
BALL_AHEAD_BY_ROBOT: Mapping[str, float] = MappingProxyType({"darwin_op": 0.0})
""":data:`BALL_AHEAD_M` per platform, m, fitted in MuJoCo to the shipped preview kick's swing:
darwin_op's kick foot lags its joint-space targets by ~30 ms (~5 cm at 1.5 m/s, the servos at
stall torque) and peaks about 1 cm before the stance toe line, so its ball lies 1 cm inside
that line (0.0: ball 1.44 / 1.44 / 1.43 m with it 1 cm nearer / there / 1 cm farther walking
in place, 1.34 / 1.34 / 1.39 m at 0.12 m/s; at the toe line, 0.01, the play approach's 1-2 cm
short alignment put it past the peak: 1.05 m). op3's swing peaks at its toe line (0.01: 1.32 m
at 0.12 m/s, 1.15 m at 0.0)."""
BALL_CONTACT_BEFORE_M = 0.01
"""The ball is put (and aimed at) this far behind the toe line of the kick foot where it meets
the ball: its centre ``toe + radius - BALL_CONTACT_BEFORE_M`` ahead of the sole's centre, so
the foot meets it just before (:func:`ball_in_support`; the walk-kick's ball in
:func:`designer.sim.walk_run.place_kick_ball` too)."""
RAMP_S = 0.05
"""Duration (s) of the ZMP reference's ramp between two support polygons' centres."""
PREVIEW_S = 1.5
"""The authors' preview horizon (s): N = PREVIEW_S / T samples."""
SWING_PROFILES = ("swing", "joint_swing")
STRIKE_SHIFT_LIMIT_M = 0.03
"""The farthest (m, each of x and y in the support sole's frame) :func:`plan_preview_kick`'s
``strike_offset`` moves the kick foot's strike (:func:`strike_weight`): the ball as the trigger
may leave it (its 1 cm tolerance) plus a landing as far off again, with margin."""


class PreviewKickError(KickDesignerError, ValueError):
    """A kick that the preview sub-controller cannot play (the message names the field)."""


def kick_support(kick: Kick) -> Side:
    """The standing foot of a preview kick: the support of its single-support elements (they
    must all stand on the same foot, the other one than ``kick_foot``)."""
    sides = {e.support for e in kick.elements if e.support != "double"}
    standing = other(kick.kick_foot)
    if sides != {standing}:
        raise PreviewKickError(
            f"elements[].support: a preview kick with the {kick.kick_foot} foot stands on the"
            f" {standing} foot in its single-support elements (found {sorted(sides) or 'none'})"
        )
    return standing


def strike_element(kick: Kick) -> int:
    """Index of the element at whose end the kick foot meets the ball: the last ``swing`` or
    ``joint_swing`` element (they end at the foot's peak speed), else the element where the kick
    foot is farthest ahead of the support foot."""
    swings = [i for i, e in enumerate(kick.elements) if e.profile in SWING_PROFILES]
    if swings:
        return swings[-1]
    standing = other(kick.kick_foot)
    ahead = [
        getattr(e, f"{kick.kick_foot}_foot").x - getattr(e, f"{standing}_foot").x
        for e in kick.elements
    ]
    return int(np.argmax(ahead))


def strike_in_support(kick: Kick, robot: Robot) -> Pose2:
    """Where the preview kick meets the ball, relative to its support sole (planar pose x m
    forward, y m left, yaw rad, in the support sole's frame): the kick foot's stance pose
    relative to the support foot's (the platform's stance, where the kick's elements start)
    moved :func:`ball_ahead` forward (:data:`BALL_AHEAD_M`: the ball, 1 cm short of the toe
    line there as the simulation puts it, touches the toe of the kick foot at its stance).
    This is the alignment target of a preview kick (the support foot's pose that puts the ball
    there)."""
    standing = kick_support(kick)
    sup = robot.stance_pose(f"{standing}_foot")
    kf = robot.stance_pose(f"{kick.kick_foot}_foot")
    rel = transform_to_pose(
        np.linalg.inv(_planar_transform((sup.x, sup.y, math.radians(sup.yaw))))
        @ _planar_transform((kf.x, kf.y, math.radians(kf.yaw)))
    )
    yaw = float(rel[5])
    ahead = ball_ahead(robot)
    return (
        float(rel[0]) + ahead * math.cos(yaw),
        float(rel[1]) + ahead * math.sin(yaw),
        yaw,
    )


def ball_ahead(robot: Robot) -> float:
    """How far (m) the strike point lies ahead of the kick foot's stance pose on ``robot``:
    :data:`BALL_AHEAD_BY_ROBOT`, else :data:`BALL_AHEAD_M`."""
    return BALL_AHEAD_BY_ROBOT.get(robot.id, BALL_AHEAD_M)


def ball_in_support(kick: Kick, robot: Robot, ball_radius: float) -> Pose2:
    """Where the preview kick meets the ball, in its support sole's frame: the ball's centre
    (x m forward, y m left) and the kick's direction (yaw rad) at the kick foot's strike point
    (:func:`strike_in_support`), the centre :data:`BALL_CONTACT_BEFORE_M` short of touching the
    kick foot's toe line there (``ball_radius`` m). The one answer for both where ``walk
    --preview-kick`` puts the ball (:func:`designer.sim.walk_run.place_preview_ball`) and where
    ``play`` aligns the support foot to it
    (:class:`designer.controllers.approach.PreviewApproach`)."""
    x, y, yaw = strike_in_support(kick, robot)
    toe = float(robot.foot_polygon(kick.kick_foot)[:, 0].max())
    ahead = toe + ball_radius - BALL_CONTACT_BEFORE_M
    return (x + ahead * math.cos(yaw), y + ahead * math.sin(yaw), yaw)


def strike_weight(kick: Kick, trajectory: Trajectory, t: FloatArray) -> FloatArray:
    """(n,) how much of a strike offset the kick foot takes at times ``t`` (s from the kick's
    start): nothing until the element before the strike element (:func:`strike_element`; the lift
    stays where the foot leaves the ground), rising on a minimum-jerk curve over that element to
    all of it through the strike element, falling over the element after it to nothing (the foot
    lands where the file lands it)."""
    b = np.asarray(trajectory.boundaries, dtype=float)
    e = strike_element(kick)
    rise0, rise1 = b[max(e - 1, 0)], b[e]
    fall0 = b[e + 1]
    fall1 = b[min(e + 2, len(b) - 1)]
    up = _min_jerk((t - rise0) / (rise1 - rise0)) if rise1 > rise0 else (t >= rise0).astype(float)
    down = 1.0 - _min_jerk((t - fall0) / (fall1 - fall0)) if fall1 > fall0 else np.ones_like(t)
    return np.asarray(np.where(t < fall0, up, down))


def _planar_transform(p: ArrayLike) -> FloatArray:
    v = np.asarray(p, dtype=float)
    return pose_to_transform(np.array([v[0], v[1], 0.0, 0.0, 0.0, v[2]]))


def _min_jerk(s: FloatArray) -> FloatArray:
    s = np.clip(s, 0.0, 1.0)
    return np.asarray(s**3 * (10 - 15 * s + 6 * s**2))


def _centre(code: int, left: FloatArray, right: FloatArray, robot: Robot) -> FloatArray:
    """The support's centre (2,) m, walk frame: the support sole outline's centre
    (:meth:`~designer.robot.platform.Robot.foot_centre`), or the midpoint of both soles'."""
    soles = {
        side: np.asarray(pose_global((*robot.foot_centre(side), 0.0), (f[0], f[1], f[5])))[:2]
        for side, f in (("left", left), ("right", right))
    }
    if code == 1:
        return soles["left"]
    if code == 2:
        return soles["right"]
    return 0.5 * (soles["left"] + soles["right"])


@dataclass(frozen=True)
class KickSamples:
    """The kick's samples at the control period before the COM is known: ``left``, ``right``
    (n, 6) sole poses; ``torso_offset`` (n, 4) the file's torso change from the stance (z m,
    roll, pitch, yaw rad); ``support`` (n,) index into :data:`~designer.walk.sample.SUPPORTS`
    (the element's support); ``element`` (n,) element index; ``reference`` (n, 2) the ZMP
    reference; ``n`` = samples of the kick (the switch back is sample n); ``strike`` the
    sample at the end of the strike element (:func:`strike_element`); ``strike_in_support``
    where the kick meets the ball, in the support sole's frame (:func:`strike_in_support`)."""

    left: FloatArray
    right: FloatArray
    torso_offset: FloatArray
    support: IntArray
    element: IntArray
    reference: FloatArray
    strike: int
    strike_in_support: Pose2

    @property
    def n(self) -> int:
        return len(self.element)


def _torso_offset(robot: Robot, torso_file: FloatArray) -> FloatArray:
    """(n, 4) change of the file's torso poses (n, 6) from ``robot``'s stance: height (m), roll,
    pitch, yaw (rad)."""
    stance = robot.stance_pose("torso")
    return np.stack(
        [
            torso_file[:, 2] - stance.z,
            torso_file[:, 3] - math.radians(stance.roll),
            torso_file[:, 4] - math.radians(stance.pitch),
            torso_file[:, 5] - math.radians(stance.yaw),
        ],
        axis=1,
    )


def _zmp_reference(
    codes: IntArray,
    element: IntArray,
    feet: Mapping[Side, FloatArray],
    start_zmp: ArrayLike,
    dt: float,
    robot: Robot,
) -> FloatArray:
    """The ZMP reference (n, 2) in the walk's world frame (m): each element's support centre
    (``codes``, indices of :data:`SUPPORTS`, with the feet where the element starts; the centre
    of ``robot``'s sole outline, :func:`_centre`), reached
    by a ramp of ``RAMP_S`` from the previous one (from ``start_zmp`` before the first);
    ``element`` (n,) is each sample's element and ``dt`` the period (s)."""
    reference = np.zeros((len(element), 2))
    previous = np.asarray(start_zmp, dtype=float)
    ramp = max(1, round(RAMP_S / dt))
    for e in range(len(codes)):
        rows = np.flatnonzero(element == e)
        if not len(rows):
            continue
        a = rows[0]
        centre = _centre(codes[e], feet["left"][a], feet["right"][a], robot)
        m = min(ramp, len(rows))
        w = np.minimum((np.arange(len(rows)) + 1) / m, 1.0)
        reference[rows] = previous + w[:, None] * (centre - previous)
        previous = centre
    return reference


def _strike_shift(strike_offset: ArrayLike) -> FloatArray:
    """``strike_offset`` as (2,) m, or :class:`PreviewKickError` beyond the limit."""
    shift = np.asarray(strike_offset, dtype=float)
    if shift.shape != (2,) or not np.all(np.abs(shift) <= STRIKE_SHIFT_LIMIT_M + 1e-12):
        raise PreviewKickError(
            f"strike_offset: {shift.tolist()} m: must be (x, y), each within"
            f" ±{STRIKE_SHIFT_LIMIT_M} m"
        )
    return shift


def kick_samples(
    kick: Kick,
    robot: Robot,
    start: Handover,
    trajectory: Trajectory | None = None,
    strike_offset: ArrayLike = (0.0, 0.0),
) -> KickSamples:
    """Sample ``kick`` (type ``preview``) at ``robot``'s control period from the walk's
    ``start`` handover (feet, ZMP): feet relative to the support foot, torso offsets and ZMP
    reference as the module describes. ``trajectory``: the kick's generated trajectory at the
    control rate (default: generated here). ``strike_offset`` (2,; m forward, m left in the
    support sole's frame): the kick foot's strike moved by it (:func:`strike_weight`; the ball
    seen there, not where the plan expected it), within :data:`STRIKE_SHIFT_LIMIT_M`."""
    shift = _strike_shift(strike_offset)
    standing = kick_support(kick)
    dt = 1.0 / robot.control_rate
    n = round(kick.duration / dt)
    if n < 2:
        raise PreviewKickError(f"duration: {kick.duration:g} s is shorter than two control periods")
    traj = trajectory if trajectory is not None else generate(kick, robot, robot.control_rate)
    idx = np.minimum(np.arange(n), len(traj.t) - 1)
    file_feet = {"left": traj.left_foot[idx], "right": traj.right_foot[idx]}
    T_sup_file = pose_to_transform(file_feet[standing])
    T_kick_file = pose_to_transform(file_feet[kick.kick_foot])
    rel = transform_to_pose(np.linalg.inv(T_sup_file) @ T_kick_file)  # (n, 6) in support sole
    # fade the walk's planar offset of the kick foot out over element 0
    sup_w = start.left if standing == "left" else start.right
    kick_w = start.left if kick.kick_foot == "left" else start.right
    walk_rel = transform_to_pose(
        np.linalg.inv(_planar_transform(sup_w)) @ _planar_transform(kick_w)
    )
    delta = walk_rel[[0, 1, 5]] - rel[0, [0, 1, 5]]
    delta[2] = math.remainder(float(delta[2]), 2 * math.pi)
    t = idx * dt
    first = float(traj.boundaries[1])
    fade = 1.0 - _min_jerk(t / first)
    rel[:, [0, 1, 5]] += fade[:, None] * delta
    rel[:, :2] += strike_weight(kick, traj, t)[:, None] * shift
    T_sup_w = _planar_transform(sup_w)
    kick_world = transform_to_pose(T_sup_w[None] @ pose_to_transform(rel))
    sup_world = np.repeat(transform_to_pose(T_sup_w)[None], n, axis=0)
    feet = {standing: sup_world, kick.kick_foot: kick_world}
    offset = _torso_offset(robot, traj.torso[idx])
    element = np.asarray(traj.element[idx], dtype=int)
    codes = np.array([SUPPORTS.index(e.support) for e in kick.elements], dtype=int)
    support = codes[element]
    reference = _zmp_reference(codes, element, feet, start.state.zmp, dt, robot)
    strike_e = strike_element(kick)
    strike = min(n - 1, round(float(traj.boundaries[strike_e + 1]) / dt))
    sx, sy, syaw = strike_in_support(kick, robot)
    return KickSamples(
        left=readonly(feet["left"]),
        right=readonly(feet["right"]),
        torso_offset=readonly(offset),
        support=readonly(support),
        element=readonly(element),
        reference=readonly(reference),
        strike=strike,
        strike_in_support=(sx + float(shift[0]), sy + float(shift[1]), syaw),
    )


@dataclass(frozen=True)
class PreviewKickPlan:
    """The preview kick from the switch in to the switch back and on past it.

    ``start`` the walk's handover (eq. 13's state at ``start.time``); ``samples`` the kick's
    feet and reference; ``resume_steps`` the reactive walk steps after it; ``run`` the COM over
    the kick and those steps (``run.state[k]`` at ``start.time + k·dt``); ``switch`` the
    sample of the switch back (= ``samples.n``); ``target`` the walk's expected state there
    (eq. 14); ``finish`` what the walk resumes from (the preview's COM state at the switch and
    the feet the kick leaves); ``poses`` the kick's sole, torso, COM and ZMP samples (n);
    ``q`` (n, nj) the joint targets (rad) before feedback; ``velocity`` the walk velocity
    (m/s, m/s, rad/s) of the reactive steps; ``reachable`` whether the leg IK reaches every
    sample's soles; ``strike_offset`` (x, y m in the support sole's frame) how far the strike
    was moved (:func:`kick_samples`); ``jerk`` the walk's COM jerk (2,) m/s³ at the handover."""

    kick: Kick
    start: Handover
    samples: KickSamples
    resume_steps: tuple[Step, ...]
    dt: float
    run: PreviewRun
    switch: int
    target: ComState
    finish: Handover
    poses: WalkPoses
    q: FloatArray
    velocity: tuple[float, float, float]
    reachable: bool = True
    strike_offset: tuple[float, float] = (0.0, 0.0)
    jerk: tuple[float, float] = (0.0, 0.0)

    def state_at(self, k: int) -> ComState:
        """The preview COM at sample ``k`` (x, y per field)."""
        x = self.run.state[k]
        return ComState(position=x[0], velocity=x[1], acceleration=x[2], zmp=self.run.zmp[k])

    @property
    def strike_time(self) -> float:
        """When the kick foot meets the ball (its peak speed), s on the walk's clock."""
        return self.start.time + self.samples.strike * self.dt

    @property
    def end_time(self) -> float:
        """The switch back to the walk, s on the walk's clock."""
        return self.finish.time

    @property
    def strike_in_support(self) -> Pose2:
        """:func:`strike_in_support` of the kick (the ball's point in the support sole's
        frame)."""
        return self.samples.strike_in_support

    def strike_step(self) -> Step:
        """A :class:`~designer.walk.step.Step` whose ``via`` is the kick foot's planar pose
        where it meets the ball (for :func:`designer.sim.walk_run.place_kick_ball`): its pose at
        the file's stance relative to the support foot moved :func:`ball_ahead` forward
        (:func:`strike_in_support`) (the swing aims past it, as the stationary kick's does, so
        that the lagging servos bring the foot through the ball at its peak speed); its
        ``support`` the standing foot."""
        sup = self.samples.left if self.kick.kick_foot == "right" else self.samples.right
        world = _planar_transform(sup[0, [0, 1, 5]]) @ _planar_transform(self.strike_in_support)
        b = transform_to_pose(world)
        via = (float(b[0]), float(b[1]), float(b[5]))
        last = self.resume_steps[0]
        return replace(last, support=other(self.kick.kick_foot), via=via, kind="preview_kick")


def _with_free_joints(
    kick: Kick, robot: Robot, q: FloatArray, trajectory: Trajectory | None
) -> FloatArray:
    """``q`` (n, nj; the kick's samples at the control period) with the joints the leg IK does
    not drive (arms, head) at the kick's generated angles (its ``joint_targets``), sample by
    sample as :func:`kick_samples` takes the feet; ``q`` itself when it names none."""
    if not any(e.joint_targets for e in kick.elements):
        return q
    traj = trajectory if trajectory is not None else generate(kick, robot, robot.control_rate)
    idx = np.minimum(np.arange(len(q)), len(traj.t) - 1)
    cols = np.array([robot.joint_names.index(n) for n in robot.free_joints], dtype=np.intp)
    out = q.copy()
    out[:, cols] = traj.q[np.ix_(idx, cols)]
    return out


def _kick_targets(
    kick: Kick, robot: Robot, poses: WalkPoses, compensate: bool, trajectory: Trajectory | None
) -> tuple[FloatArray, bool]:
    """The kick's joint targets (n, nj) rad for its ``poses`` (:func:`_with_free_joints`), and
    whether the leg IK reaches every sample's soles."""
    q_legs, legs = joint_targets(robot, poses, compensate)
    reachable = all(bool(np.all(sol.reachable)) for sol in legs.values())
    return _with_free_joints(kick, robot, q_legs, trajectory), reachable


def _pose2(a: ArrayLike) -> Pose2:
    v = np.asarray(a, dtype=float)
    return (float(v[0]), float(v[1]), float(v[2]))


def plan_preview_kick(
    kick: Kick,
    robot: Robot,
    start: Handover,
    planner: StepPlanner,
    velocity: Sequence[float],
    jerk: ArrayLike = (0.0, 0.0),
    *,
    weights: BoundaryWeights = DEFAULT_WEIGHTS,
    copies: int | None = None,
    compensate: bool = True,
    trajectory: Trajectory | None = None,
    strike_offset: ArrayLike = (0.0, 0.0),
) -> PreviewKickPlan:
    """Plan ``kick`` (type ``preview``) taken over from the walk at ``start`` (its
    :meth:`~designer.walk.queue.StepQueue.hand_over`, with the walk's ``jerk`` (2,) m/s³ there),
    handing back to ``planner``'s walk at ``velocity`` (3,) (m/s, m/s, rad/s) after it, with
    ``copies`` reactive steps in the ZMP queue (default: the preview horizon's, plus one) and
    equation 15's ``weights``. ``compensate``: the walk's hip roll compensation in the targets.
    ``strike_offset``: the kick foot's strike moved (:func:`kick_samples`). The handover's last
    support must be the kick foot (the kick stands on the other)."""
    if kick.type != "preview":
        raise PreviewKickError(f"type: {kick.type!r}: the preview sub-controller plays 'preview'")
    standing = kick_support(kick)
    if start.last_support != kick.kick_foot:
        raise PreviewKickError(
            f"handover: the walk's last step stood on {start.last_support!r}; a {standing}-foot"
            f" preview kick takes over after a step on the {kick.kick_foot} foot"
        )
    spec = robot.spec.walk
    dt = 1.0 / robot.control_rate
    tau = spec.t_zmp_s
    params = PreviewParams(dt, tau, max(1, round(PREVIEW_S / dt)))
    samples = kick_samples(kick, robot, start, trajectory, strike_offset)
    n = samples.n
    left_end = _pose2(samples.left[-1, [0, 1, 5]])
    right_end = _pose2(samples.right[-1, [0, 1, 5]])
    # the kick foot lands at the file's last pose: the walk's first step stands on it
    torso_end = (*samples.reference[-1], start.torso_yaw)
    n_copies = copies_for(params, planner.period) if copies is None else copies
    resume = reactive_steps(
        planner, left_end, right_end, _pose2(torso_end), standing, velocity, n_copies
    )
    reference = np.concatenate(
        [samples.reference, step_reference(resume, tau, dt, whole_periods=False)]
    )
    run, target, reached = hand_back(params, reference, start, n, resume[0], weights, jerk)
    finish = Handover(
        time=start.time + n * dt, state=reached, left=left_end, right=right_end,
        torso_yaw=start.torso_yaw, last_support=standing,
    )  # fmt: skip
    poses = _kick_poses(robot, start, samples, run, dt)
    q, reachable = _kick_targets(kick, robot, poses, compensate, trajectory)
    shift, j = _strike_shift(strike_offset), np.asarray(jerk, dtype=float)
    return PreviewKickPlan(
        kick, start, samples, tuple(resume), dt, run, n, target, finish, poses, readonly(q),
        _pose2(velocity), reachable, (float(shift[0]), float(shift[1])),
        (float(j[0]), float(j[1])),
    )  # fmt: skip


def _kick_poses(
    robot: Robot, start: Handover, samples: KickSamples, run: PreviewRun, dt: float
) -> WalkPoses:
    """The kick's sole and torso poses (n samples): the torso over the preview COM as the
    module describes (faded to and from the COM-matched torso)."""
    spec = robot.spec.walk
    n = samples.n
    com = np.asarray(run.state[:n, 0])
    vel = np.asarray(run.state[:n, 1])
    off = samples.torso_offset
    yaw = start.torso_yaw + off[:, 3]
    torso = np.zeros((n, 6))
    torso[:, 0] = com[:, 0] - spec.foot_x_m * np.cos(yaw)
    torso[:, 1] = com[:, 1] - spec.foot_x_m * np.sin(yaw)
    torso[:, 2] = spec.body_height_m + off[:, 0]
    torso[:, 3] = off[:, 1]
    torso[:, 4] = math.radians(spec.body_tilt_deg) + off[:, 2]
    torso[:, 5] = yaw
    single_rows = np.flatnonzero(samples.support != 0)
    single = np.zeros(n)
    if len(single_rows):
        a, b = single_rows[0], single_rows[-1] + 1
        single[a:b] = (np.arange(b - a) + 0.5) / (b - a)
    code = SUPPORTS.index(other(start.last_support or "left"))
    t = np.asarray(start.time + np.arange(n) * dt, dtype=float)
    poses = WalkPoses(
        t=t,
        left=np.asarray(samples.left).copy(),
        torso=torso,
        right=np.asarray(samples.right).copy(),
        com=com.copy(),
        com_velocity=vel.copy(),
        zmp=np.asarray(run.zmp[:n]).copy(),
        support=np.asarray(samples.support).copy(),
        single=single,
        support_side=np.full(n, code, dtype=int),
    )
    matched = match_com(robot, poses)
    # fade in over element 0, out over the last element
    el = samples.element
    first_end = int(np.flatnonzero(el == el[0])[-1]) + 1
    last_start = int(np.flatnonzero(el == el[-1])[0])
    k = np.arange(n)
    w_in = _min_jerk((k + 1) / max(first_end, 1))
    w_out = 1.0 - _min_jerk((k - last_start + 1) / max(n - last_start, 1))
    w = np.minimum(w_in, np.where(k >= last_start, w_out, 1.0))
    torso[:, :2] += w[:, None] * (matched.torso[:, :2] - torso[:, :2])
    return replace(poses, torso=torso)


AIM_HALVINGS = 3
""":func:`aim_strike`: how often an offset the legs cannot reach is halved before the strike is
left where it was planned."""


def aim_strike(
    plan: PreviewKickPlan,
    robot: Robot,
    offset: ArrayLike,
    *,
    compensate: bool = True,
    trajectory: Trajectory | None = None,
) -> PreviewKickPlan:
    """``plan`` with the kick foot's strike moved by ``offset`` (2,; m forward, m left in the
    support sole's frame: where the ball was seen against where the plan expected it), clipped
    to :data:`STRIKE_SHIFT_LIMIT_M` and halved (up to :data:`AIM_HALVINGS` times) while the leg
    IK cannot reach it; ``plan`` itself if no offset is reachable. The COM plan (``run``, the
    reactive steps, the switch back) is ``plan``'s: the offset moves the kick foot in single
    support only, where the ZMP reference stands on the other foot, so only the feet, the
    COM-matched torso and the joint targets are made again (what :func:`plan_preview_kick`
    would give for the same ``strike_offset``)."""
    shift = np.clip(np.asarray(offset, dtype=float), -STRIKE_SHIFT_LIMIT_M, STRIKE_SHIFT_LIMIT_M)
    for _ in range(AIM_HALVINGS + 1):
        samples = kick_samples(plan.kick, robot, plan.start, trajectory, shift)
        poses = _kick_poses(robot, plan.start, samples, plan.run, plan.dt)
        q, reachable = _kick_targets(plan.kick, robot, poses, compensate, trajectory)
        if reachable:
            moved = _strike_shift(shift)
            return replace(
                plan, samples=samples, poses=poses, q=readonly(q), reachable=True,
                strike_offset=(float(moved[0]), float(moved[1])),
            )  # fmt: skip
        shift = 0.5 * shift
    return plan
