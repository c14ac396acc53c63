"""Retargeting a kick to another platform: scaled by leg length and stance width, then fitted
within the new robot's reach, joint limits, speeds, collisions and balance, and validated there.

**Scaling** (:func:`scale_kick`). Every pose is expressed as an offset from the source robot's
stance pose of the same body and mapped onto the destination's stance pose:

* forward (x) and vertical (z) offsets scale by ``s = L_dst / L_src`` (leg lengths, m);
* lateral (y) offsets scale by ``w = W_dst / W_src`` (stance widths: the distance between the
  stance soles, m);
* angle offsets (roll, pitch, yaw, degrees) are kept, so a torso leaning 5° further forward
  than its stance still does on the new robot.

Via poses (format 4) are mapped the same way, each by its body's stance poses; fitting (below)
changes the element's end poses and durations only, the via poses stay as scaled (their
fractions of the element kept).

A foot resting at its stance pose therefore rests at the new robot's stance pose, exactly, so
support constraints stay satisfied. Durations are kept unless ``scale_time`` is set, in which
case they scale by ``√s`` (equal Froude number: the same motion at a dynamically similar speed).

**Fitting** (:func:`fit_kick`, what :func:`retarget` runs after scaling). A scaled kick often
asks more than the new robot gives (NAO's ankles and coupled hips do not reach DARwIn-OP's
wind-up, NimbRo-OP2X's knees are slower). Each element is changed only as far as it must be:

1. *reach and joint limits*, at each element's end pose first (IK of candidate poses, one batch
   per element): the swinging foot's angle offsets, then its position offsets, are shrunk
   toward the destination's stance in quarters; the torso's rise, then its angles, its forward
   and last its sideways offset (the weight shift) in steps. The least-changed candidate that
   both legs reach within their limits (with ``JOINT_MARGIN_DEG`` to spare) is kept; an
   element whose samples between its ends still fail moves to the least-changed candidate
   beyond it for which they pass (the least-changed one reached, if none does): a support leg
   out of reach is the torso's to answer, not the swinging foot's;
2. *joint speeds* (the servo's no-load speed, as validation checks it): the element whose motion
   is too fast (for the follow-through after a swing, the swing) is lengthened by the ratio of
   the peak speed to the limit, +3 %;
3. *leg collisions*: the swinging foot is moved ``COLLISION_STEP_M`` (scaled) away from the
   other foot;
4. *COM over the support polygon* (stationary kicks): the torso is moved toward the polygon's
   centre by what the margin lacks, +2 mm (and the element before it, when the worst sample is
   in the first quarter of the element).

A kick that validates as it is is returned unchanged. A supporting foot is set where the
previous element left it (support stays satisfied).
Steps 1–4 repeat on the validation's findings, at most ``MAX_ROUNDS`` times. What is left is
returned as one problem per element, naming the rule that still fails and what was tried.
"""

from __future__ import annotations

import math
import re
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import Problem
from ..frames import BoolArray, FloatArray, IntArray, pose_to_transform
from ..kick.io import BODIES, MAX_DURATION_S, Element, Kick
from ..kick.model import Pose
from ..motion.interpolate import BRAKE_FRACTION, SWING_PROFILES, interpolate
from ..motion.trajectory import Trajectory, generate, stance_of
from ..robot.ik import AnalyticLegIK, NumericLegIK, solver_for
from ..robot.platform import Robot, RobotKey
from ..robot.servo_line import joint_speed_limits
from ..validate.report import Report, validate_kick
from ..validate.support_polygon import element_support_polygons, polygon_margin


def stance_width(robot: Robot) -> float:
    """Lateral distance between the stance soles, m."""
    return abs(robot.stance_pose("left_foot").y - robot.stance_pose("right_foot").y)


def _clamp_deg(a: float) -> float:
    return max(-180.0, min(180.0, a))


def retarget_pose(pose: Pose, src: Pose, dst: Pose, s: float, w: float) -> Pose:
    """Map ``pose`` (an offset from the source stance ``src``) onto the stance ``dst``."""
    return Pose(
        x=dst.x + (pose.x - src.x) * s,
        y=dst.y + (pose.y - src.y) * w,
        z=dst.z + (pose.z - src.z) * s,
        roll=_clamp_deg(dst.roll + (pose.roll - src.roll)),
        pitch=_clamp_deg(dst.pitch + (pose.pitch - src.pitch)),
        yaw=_clamp_deg(dst.yaw + (pose.yaw - src.yaw)),
    )


def scale_kick(
    kick: Kick,
    src_robot: Robot,
    dst_robot: Robot,
    *,
    name: str | None = None,
    scale_time: bool = False,
) -> Kick:
    """``kick`` (designed on ``src_robot``) scaled for ``dst_robot``, not yet fitted; see the
    module docstring."""
    s = dst_robot.leg_length / src_robot.leg_length
    w = stance_width(dst_robot) / stance_width(src_robot)
    t_scale = math.sqrt(s) if scale_time else 1.0
    elements: list[Element] = []
    for e in kick.elements:
        poses = {
            b: retarget_pose(e.pose(b), src_robot.stance_pose(b), dst_robot.stance_pose(b), s, w)
            for b in BODIES
        }
        via = [
            v.model_copy(
                update={
                    "pose": retarget_pose(
                        v.pose, src_robot.stance_pose(v.body), dst_robot.stance_pose(v.body), s, w
                    )
                }
            )
            for v in e.via
        ]
        duration = min(MAX_DURATION_S, e.duration * t_scale)
        elements.append(e.model_copy(update={"duration": duration, "via": via, **poses}))
    description = kick.description
    note = f"Retargeted from {src_robot.id} (leg x{s:.3f}, stance width x{w:.3f}" + (
        f", time x{t_scale:.3f})" if scale_time else ")"
    )
    description = f"{description}\n{note}".strip()[:4000]
    return kick.model_copy(
        update={
            "robot": dst_robot.id,
            "name": name or kick.name,
            "elements": elements,
            "description": description,
        }
    )


MAX_ROUNDS = 12
"""Validation rounds of :func:`fit_kick` at most."""
JOINT_MARGIN_DEG = 2.0
"""Room (degrees) left to every leg joint limit at a fitted element's end pose."""
COLLISION_STEP_M = 0.006
"""How far a colliding swing foot moves outward per round, m, for a 0.22 m leg (scaled)."""
SPEED_SPARE = 1.03
"""Lengthened elements get this much more than the peak/limit ratio."""
COM_SPARE_M = 0.002
"""A COM moved back over the support polygon gets this much beyond the platform's margin, m."""

# (position factor, angle factor) of the swinging foot's offsets from the stance, least change
# first
_FOOT_LEVELS = ((1, 1), (1, 0.75), (1, 0.5), (1, 0.25), (1, 0), (0.75, 0), (0.5, 0), (0.25, 0))
# factors of the torso's (rise, angles, forward, sideways) offsets from the stance, least change
# first; a crouch (a negative z offset) is kept
_TORSO_LEVELS = (
    (1, 1, 1, 1),
    (0.5, 1, 1, 1),
    (0, 1, 1, 1),
    (0, 0.5, 1, 1),
    (0, 0, 1, 1),
    (0, 0, 0.5, 1),
    (0, 0, 0, 1),
    (0, 0, 0, 0.85),
    (0, 0, 0, 0.7),
    (0, 0, 0, 0.55),
    (0, 0, 0, 0.4),
)


@dataclass(frozen=True)
class Retargeted:
    """A retargeted kick: ``kick`` (fitted), its validation ``report`` on the destination,
    ``adjustments`` (one line per changed element: what fitting changed and why) and
    ``unresolved`` (one problem per element that still fails, saying why it cannot be fitted;
    empty when ``report.ok``)."""

    kick: Kick
    report: Report
    adjustments: tuple[str, ...]
    unresolved: tuple[Problem, ...]

    @property
    def ok(self) -> bool:
        return self.report.ok


@dataclass
class _ElementFit:
    """The fitting state of one element: its source (scaled) poses and what was changed."""

    source: Element
    torso_level: int = 0
    foot_level: int = 0
    foot_shift_m: float = 0.0
    torso_shift: tuple[float, float] = (0.0, 0.0)
    duration: float = 0.0
    why: set[str] = field(default_factory=set)


def _swing_foot(element: Element) -> str | None:
    """The foot in the air during ``element`` (single support), else None."""
    if element.support == "left":
        return "right_foot"
    if element.support == "right":
        return "left_foot"
    return None


def _shrink(pose: Pose, stance: Pose, pos: float, ang: float) -> Pose:
    """``pose`` with its offsets from ``stance`` scaled: positions by ``pos``, angles by
    ``ang``."""
    return Pose(
        x=stance.x + pos * (pose.x - stance.x),
        y=stance.y + pos * (pose.y - stance.y),
        z=stance.z + pos * (pose.z - stance.z),
        roll=stance.roll + ang * (pose.roll - stance.roll),
        pitch=stance.pitch + ang * (pose.pitch - stance.pitch),
        yaw=stance.yaw + ang * (pose.yaw - stance.yaw),
    )


def _torso_at(fit: _ElementFit, level: int, stance: Pose) -> Pose:
    rise, ang, fwd, side = _TORSO_LEVELS[level]
    p, st = fit.source.torso, stance
    dz = p.z - st.z
    return Pose(
        x=st.x + fwd * (p.x - st.x) + fit.torso_shift[0],
        y=st.y + side * (p.y - st.y) + fit.torso_shift[1],
        z=st.z + min(dz, 0.0) + rise * max(dz, 0.0),
        roll=st.roll + ang * (p.roll - st.roll),
        pitch=st.pitch + ang * (p.pitch - st.pitch),
        yaw=st.yaw + ang * (p.yaw - st.yaw),
    )


def _foot_at(fit: _ElementFit, body: str, level: int, stance: Pose, scale: float) -> Pose:
    pos, ang = _FOOT_LEVELS[level]
    p = _shrink(fit.source.pose(body), stance, pos, ang)
    outward = 1.0 if body == "left_foot" else -1.0
    return p.model_copy(update={"y": p.y + outward * fit.foot_shift_m * scale})


def _poses(
    fit: _ElementFit, robot: Robot, scale: float, torso_level: int, foot_level: int
) -> dict[str, Pose]:
    """The element's end poses at the given levels (support feet: as the source, placed by
    :func:`_chain` afterwards)."""
    swing = _swing_foot(fit.source)
    poses = {b: fit.source.pose(b) for b in BODIES}
    poses["torso"] = _torso_at(fit, torso_level, robot.stance_pose("torso"))
    if swing is not None:
        poses[swing] = _foot_at(fit, swing, foot_level, robot.stance_pose(swing), scale)
    return poses


def _supports(element: Element) -> tuple[str, ...]:
    if element.support == "double":
        return ("left_foot", "right_foot")
    return (f"{element.support}_foot",)


def _chain(kick: Kick, fits: list[_ElementFit], robot: Robot, scale: float) -> Kick:
    """The kick of the fits' current levels; each supporting foot where the previous element
    left it (the stance before element 0)."""
    previous = {b: robot.stance_pose(b) for b in BODIES}
    elements = []
    for fit in fits:
        poses = _poses(fit, robot, scale, fit.torso_level, fit.foot_level)
        for body in _supports(fit.source):
            poses[body] = previous[body]
        elements.append(fit.source.model_copy(update={"duration": fit.duration, **poses}))
        previous = poses
    return kick.model_copy(update={"elements": elements})


SCREEN_ITERATIONS = 20
"""Iterations of the numeric IK that screens candidate poses (the full solver's 80 are spent on
each unreachable candidate; a reachable one converges within a few): a candidate it misses
only costs a more-shrunk pose, validation runs the full solver."""
CANDIDATE_BATCH = 12
"""Candidate poses solved at a time, least changed first; the first batch with a reachable one
ends the search."""

_SCREENS: dict[RobotKey, AnalyticLegIK | NumericLegIK] = {}
_SCREENS_LOCK = threading.Lock()


def _screen(robot: Robot) -> AnalyticLegIK | NumericLegIK:
    """``robot``'s candidate-screening IK: the platform's solver, a numeric one with
    ``SCREEN_ITERATIONS``."""
    if robot.spec.legs.ik == "analytic":
        return solver_for(robot)
    with _SCREENS_LOCK:
        solver = _SCREENS.get(robot.key)
        if solver is None:
            solver = _SCREENS[robot.key] = NumericLegIK(robot, max_iter=SCREEN_ITERATIONS)
            while len(_SCREENS) > 8:
                _SCREENS.pop(next(iter(_SCREENS)))
        return solver


def _reachable(robot: Robot, torso: FloatArray, soles: dict[str, FloatArray]) -> BoolArray:
    """(n,) whether both legs reach the poses (transforms (n, 4, 4)) within their joint limits
    less ``JOINT_MARGIN_DEG``."""
    legs = _screen(robot).solve(torso, soles)
    margin = np.radians(JOINT_MARGIN_DEG)
    ok = np.ones(torso.shape[0], dtype=bool)
    for side, sol in legs.items():
        idx = robot.leg_index[side]
        lo = np.minimum(robot.lower[idx] + margin, robot.q_stance[idx])
        hi = np.maximum(robot.upper[idx] - margin, robot.q_stance[idx])
        ok &= sol.reachable & (sol.q >= lo).all(axis=1) & (sol.q <= hi).all(axis=1)
    return ok


def _reachable_levels(
    fit: _ElementFit, previous: dict[str, Pose], robot: Robot, scale: float, min_cost: int
) -> Iterator[tuple[int, int]]:
    """The (torso, foot) levels whose end pose both legs reach, least changed first (cost =
    torso level + foot level ≥ ``min_cost``, no lower than the levels ``fit`` has)."""
    swing = _swing_foot(fit.source)
    feet = range(len(_FOOT_LEVELS)) if swing is not None else range(1)
    candidates = sorted(
        (tl + fl, tl, fl)
        for tl in range(fit.torso_level, len(_TORSO_LEVELS))
        for fl in feet
        if fl >= fit.foot_level and tl + fl >= min_cost
    )
    for start in range(0, len(candidates), CANDIDATE_BATCH):
        batch = candidates[start : start + CANDIDATE_BATCH]
        rows = []
        for _, tl, fl in batch:
            poses = _poses(fit, robot, scale, tl, fl)
            for body in _supports(fit.source):
                poses[body] = previous[body]
            rows.append([poses[b].as_tuple() for b in BODIES])
        key = np.array(rows, dtype=float)
        key[..., 3:] = np.radians(key[..., 3:])
        T = pose_to_transform(key)
        ok = _reachable(robot, T[:, 1], {"left": T[:, 0], "right": T[:, 2]})
        yield from ((tl, fl) for (_, tl, fl), reached in zip(batch, ok, strict=True) if reached)


def _fit_key(
    fit: _ElementFit,
    previous: dict[str, Pose],
    robot: Robot,
    scale: float,
    min_cost: int,
    clears: Callable[[], bool] | None = None,
) -> bool:
    """Move ``fit`` to the least-changed levels (:func:`_reachable_levels`) whose end pose both
    legs reach and, given ``clears`` (called with ``fit`` at the candidate's levels), that it
    accepts; to the least-changed reachable one if it accepts none. False if none reaches."""
    chosen = None
    held = fit.torso_level, fit.foot_level
    for levels in _reachable_levels(fit, previous, robot, scale, min_cost):
        chosen = chosen or levels
        if clears is None:
            break
        fit.torso_level, fit.foot_level = levels
        accepted = clears()
        fit.torso_level, fit.foot_level = held
        if accepted:
            chosen = levels
            break
    if chosen is None:
        return False
    if chosen != held:
        fit.why.add("reach")
    fit.torso_level, fit.foot_level = chosen
    return True


SCREEN_RATE_HZ = 40.0
"""Rate (Hz) at which the samples between fitted end poses are screened before validation."""


def _owner(kick: Kick, element: IntArray, t: FloatArray, boundaries: FloatArray) -> IntArray:
    """The element answerable for each sample: its own, except in the follow-through after a
    swing (the first ``BRAKE_FRACTION`` of the next element), which is the swing's."""
    owner = np.asarray(element).copy()
    for i in range(1, len(kick.elements)):
        if kick.elements[i - 1].profile in SWING_PROFILES:
            brake = boundaries[i] + BRAKE_FRACTION * kick.elements[i].duration
            owner[(owner == i) & (t <= brake)] = i - 1
    return owner


def _interior_failures(kick: Kick, robot: Robot) -> set[int]:
    """Elements answerable (:func:`_owner`) for poses between the ends, sampled at
    ``SCREEN_RATE_HZ``, that the legs do not all reach (joint swings are left out: they move
    between their reachable ends in joint space)."""
    path = interpolate(kick, stance_of(robot), SCREEN_RATE_HZ)
    T = pose_to_transform(path.poses)
    ok = _reachable(robot, T[:, 1], {"left": T[:, 0], "right": T[:, 2]})
    swings = np.array([e.profile == "joint_swing" for e in kick.elements])
    ok |= swings[path.element]
    owner = _owner(kick, path.element, path.t, path.boundaries)
    return {int(i) for i in np.unique(owner[~ok])}


def _speed_factors(kick: Kick, robot: Robot, traj: Trajectory) -> dict[int, float]:
    """Per element whose joints are too fast: the factor to lengthen it by (the follow-through
    after a swing counts against the swing)."""
    if len(traj.t) < 2:
        return {}
    speed = np.abs(np.gradient(traj.q, traj.t, axis=0))
    bad = ~traj.reachable
    speed[bad | np.roll(bad, 1) | np.roll(bad, -1)] = 0.0
    ratio = (speed / joint_speed_limits(robot)).max(axis=1)
    owner = _owner(kick, traj.element, traj.t, traj.boundaries)
    factors: dict[int, float] = {}
    for s in np.flatnonzero(ratio > 1.0):
        i = int(owner[s])
        factors[i] = max(factors.get(i, 1.0), float(ratio[s]) * SPEED_SPARE)
    return factors


def _com_shift(
    kick: Kick, robot: Robot, traj: Trajectory, i: int
) -> tuple[tuple[float, float], bool]:
    """Where element ``i``'s torso should move (dx, dy, m) to bring its COM back over the support
    polygon, and whether the worst sample is in the element's first quarter."""
    polys = element_support_polygons(kick, robot, traj)
    sel, poly = next((sel, poly) for sel, poly in polys if traj.element[sel[0]] == i)
    margin = polygon_margin(poly, traj.com[sel, :2])
    s = int(np.argmin(margin))
    lack = robot.spec.com_margin_m + COM_SPARE_M - float(margin[s])
    toward = poly.mean(axis=0) - traj.com[sel[s], :2]
    toward /= max(float(np.linalg.norm(toward)), 1e-9)
    early = traj.t[sel[s]] < traj.boundaries[i] + BRAKE_FRACTION * kick.elements[i].duration
    return (float(toward[0] * lack), float(toward[1] * lack)), bool(early)


def _describe(i: int, fit: _ElementFit, original: float) -> str | None:
    parts = []
    if fit.foot_level:
        pos, ang = _FOOT_LEVELS[fit.foot_level]
        foot = (_swing_foot(fit.source) or "foot").replace("_", " ")
        parts.append(f"{foot}'s offsets from the stance ×{pos:g} (position), ×{ang:g} (angles)")
    if fit.torso_level:
        rise, ang, fwd, side = _TORSO_LEVELS[fit.torso_level]
        parts.append(
            f"torso's offsets ×{rise:g} (rise), ×{ang:g} (angles), ×{fwd:g} (forward), "
            f"×{side:g} (sideways)"
        )
    if fit.foot_shift_m:
        parts.append("swing foot moved outward (the legs collided)")
    if fit.torso_shift != (0.0, 0.0):
        dx, dy = fit.torso_shift
        parts.append(f"torso moved ({dx * 1000:+.1f}, {dy * 1000:+.1f}) mm (COM over the support)")
    if abs(fit.duration - original) > 1e-12:
        parts.append(f"duration {original:.3f} → {fit.duration:.3f} s (joint speeds)")
    if not parts:
        return None
    why = f" [{', '.join(sorted(fit.why))}]" if fit.why else ""
    return f"elements[{i}]: " + "; ".join(parts) + why


def _previous(kick: Kick, robot: Robot, i: int) -> dict[str, Pose]:
    """The poses element ``i`` starts from (the stance before element 0)."""
    if i == 0:
        return {b: robot.stance_pose(b) for b in BODIES}
    return {b: kick.elements[i - 1].pose(b) for b in BODIES}


def _settle(kick: Kick, fits: list[_ElementFit], robot: Robot, scale: float) -> Kick:
    """The kick of ``fits`` with every element's end pose reachable (in order, each escalated
    from its current levels as far as it must) and then the screened poses between them."""
    for i, fit in enumerate(fits):
        chained = _chain(kick, fits[: i + 1], robot, scale)
        _fit_key(fit, _previous(chained, robot, i), robot, scale, 0)
    current = _chain(kick, fits, robot, scale)
    for _ in range(len(_TORSO_LEVELS) + len(_FOOT_LEVELS)):
        moved = False
        for i in sorted(_interior_failures(current, robot)):
            cost = fits[i].torso_level + fits[i].foot_level + 1

            def clears(i: int = i) -> bool:
                return i not in _interior_failures(_chain(kick, fits, robot, scale), robot)

            previous = _previous(current, robot, i)
            moved |= _fit_key(fits[i], previous, robot, scale, cost, clears)
        if not moved:
            break
        current = _chain(kick, fits, robot, scale)
    return current


_DEPTH = re.compile(r"([0-9.]+) mm deep")
_TIME = re.compile(r"t=([0-9.]+) s")


def _answerable(problem: Problem, traj: Trajectory, owner: IntArray, element: int) -> int:
    """The element answerable (:func:`_owner`) for the time a problem names (``t=… s``): in the
    follow-through after a swing, the swing; ``element`` when it names none."""
    at = _TIME.search(problem.message)
    if at is None:
        return element
    s = int(np.searchsorted(traj.t, float(at.group(1)) - 1e-9))
    return int(owner[min(s, len(owner) - 1)])


def _fit_round(
    current: Kick,
    robot: Robot,
    traj: Trajectory,
    report: Report,
    fits: list[_ElementFit],
    scale: float,
) -> bool:
    """One round of fitting: change ``fits`` against ``report``'s errors on ``current`` (its
    trajectory ``traj``); whether anything changed."""
    changed = False
    reach: set[int] = set()
    owner = _owner(current, traj.element, traj.t, traj.boundaries)
    for p in report.errors:
        if p.element is not None and ("unreachable" in p.message or "its limit" in p.message):
            reach.add(_answerable(p, traj, owner, p.element))
    for i in sorted(reach):  # samples the screen passed, the full solver not: a step further
        cost = fits[i].torso_level + fits[i].foot_level + 1
        changed |= _fit_key(fits[i], _previous(current, robot, i), robot, scale, cost)
    changed |= _lengthen_for_speed(current, robot, traj, fits)  # 2. joint speeds
    for p in report.errors:
        if p.element is None or p.element in reach:
            continue
        changed |= _fit_problem(p, current, robot, traj, owner, fits, scale)
    return changed


def _lengthen_for_speed(
    current: Kick, robot: Robot, traj: Trajectory, fits: list[_ElementFit]
) -> bool:
    """Lengthen the elements whose joints outrun the servos (at most ``MAX_DURATION_S``);
    whether any changed."""
    changed = False
    for i, factor in _speed_factors(current, robot, traj).items():
        fit = fits[i]
        longer = min(MAX_DURATION_S, fit.duration * factor)
        if longer > fit.duration + 1e-9:
            fit.duration = longer
            fit.why.add("speed")
            changed = True
    return changed


def _fit_problem(
    p: Problem,
    current: Kick,
    robot: Robot,
    traj: Trajectory,
    owner: IntArray,
    fits: list[_ElementFit],
    scale: float,
) -> bool:
    """Answer one error of element ``p.element``: legs that collide move the swing foot away,
    a centre of mass outside the support polygon shifts the torso; whether a fit changed."""
    assert p.element is not None
    i = p.element
    fit = fits[i]
    if "the legs collide" in p.message:  # 3. move the swing foot away
        j = _answerable(p, traj, owner, i)
        target = fits[j] if _swing_foot(fits[j].source) else (fits[j - 1] if j else None)
        if target is None or not _swing_foot(target.source):
            return False
        depth = _DEPTH.search(p.message)
        step = float(depth.group(1)) / 1000 + 0.003 if depth else COLLISION_STEP_M
        target.foot_shift_m += max(step, COLLISION_STEP_M / 2) / scale
        target.why.add("collision")
        return True
    if "centre of mass" in p.message:  # 4. the torso over the support polygon
        (dx, dy), early = _com_shift(current, robot, traj, i)
        for f in (fit, fits[i - 1]) if early and i else (fit,):
            f.torso_shift = (f.torso_shift[0] + dx, f.torso_shift[1] + dy)
            f.why.add("balance")
        return True
    return False


def fit_kick(kick: Kick, robot: Robot, *, max_rounds: int = MAX_ROUNDS) -> Retargeted:
    """Fit a (scaled) stationary ``kick`` within ``robot``'s limits; see the module docstring.

    Other kick types are validated as they are (their motion is not the element table's)."""
    if kick.type != "stationary" or not kick.elements:
        report = validate_kick(kick, robot)
        return Retargeted(kick, report, (), tuple(_explain(report, robot)))
    report = validate_kick(kick, robot)
    if report.ok:  # nothing to fit
        return Retargeted(kick, report, (), ())
    scale = robot.leg_length / 0.2195  # COLLISION_STEP_M is for a 0.22 m leg
    fits = [_ElementFit(source=e, duration=e.duration) for e in kick.elements]
    current = _settle(kick, fits, robot, scale)  # 1. reach and joint limits
    traj = generate(current, robot)
    report = validate_kick(current, robot, traj)
    for _ in range(max_rounds):
        if report.ok or not _fit_round(current, robot, traj, report, fits, scale):
            break
        current = _settle(kick, fits, robot, scale)
        traj = generate(current, robot)
        report = validate_kick(current, robot, traj)
    adjustments = tuple(
        line
        for i, fit in enumerate(fits)
        if (line := _describe(i, fit, kick.elements[i].duration)) is not None
    )
    return Retargeted(current, report, adjustments, tuple(_explain(report, robot, fits)))


def _explain(report: Report, robot: Robot, fits: list[_ElementFit] | None = None) -> list[Problem]:
    """One problem per element still failing: the rules it breaks and what fitting tried."""
    by_element: dict[int | None, list[Problem]] = {}
    for p in report.errors:
        by_element.setdefault(p.element, []).append(p)
    out = []
    for i, problems in by_element.items():
        rules = "; ".join(dict.fromkeys(f"{p.path}: {p.message}" for p in problems))
        tried = ""
        if fits is not None and i is not None:
            fit = fits[i]
            tried = (
                f" (tried: torso step {fit.torso_level}/{len(_TORSO_LEVELS) - 1}, swing foot "
                f"step {fit.foot_level}/{len(_FOOT_LEVELS) - 1}, duration {fit.duration:.3f} s)"
            )
        out.append(
            Problem(
                f"elements[{i}]" if i is not None else "",
                f"cannot be fitted to {robot.id}: {rules}{tried}"[:2000],
                element=i,
            )
        )
    return out


def retarget(
    kick: Kick,
    src_robot: Robot,
    dst_robot: Robot,
    *,
    name: str | None = None,
    scale_time: bool = False,
    max_rounds: int = MAX_ROUNDS,
) -> Retargeted:
    """``kick`` (designed on ``src_robot``) for ``dst_robot``: scaled (:func:`scale_kick`), then
    fitted within its limits and validated there (:func:`fit_kick`)."""
    scaled = scale_kick(kick, src_robot, dst_robot, name=name, scale_time=scale_time)
    fitted = fit_kick(scaled, dst_robot, max_rounds=max_rounds)
    if fitted.adjustments:
        note = f"Fitted to {dst_robot.id}: " + " | ".join(fitted.adjustments)
        description = f"{fitted.kick.description}\n{note}".strip()[:4000]
        fitted = replace(fitted, kick=fitted.kick.model_copy(update={"description": description}))
    return fitted
