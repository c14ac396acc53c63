"""Validation of a kick against its robot: reach, joint limits, support, collisions, COM, speed.

Checks run on the generated trajectory (every sample, not only element ends). Each problem names
the element's JSON path, the bad value and the rule. Warnings flag what is valid but suspicious.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from scipy.spatial import ConvexHull

from .cache import RobotCache, readonly
from .errors import KickFileError, PlatformError, Problem, UnknownRobotError
from .frames import BoolArray, FloatArray, IntArray, pose_to_transform
from .kickfile import BODIES, POSE_FIELDS, Kick, load_kick, parse_kick
from .platform import Robot, load_robot
from .playable import not_playable
from .preview_validate import check_preview_balance, check_preview_motion
from .trajectory import Trajectory, base_configuration, generate
from .zmp import multibody_zmp

SUPPORT_TOLERANCE_M = 1e-6
SUPPORT_TOLERANCE_DEG = 1e-4
COM_WARNING_MARGIN_M = 0.005
ZMP_TOLERANCE_M = 0.0
"""The multibody ZMP may not leave the support polygon at all (m): outside it, the centre of
pressure a flat foot needs lies beyond its edge, and the foot rolls."""
GROUND_TOLERANCE_M = 1e-4


@dataclass(frozen=True)
class Report:
    """The findings about one kick: ``errors`` fail validation, ``warnings`` do not."""

    errors: list[Problem] = field(default_factory=list)
    warnings: list[Problem] = field(default_factory=list)
    com_margin_min_m: float | None = None
    zmp_margin_min_m: float | None = None
    zmp: FloatArray | None = field(default=None, repr=False, compare=False)
    """The multibody ZMP (n, 2) the balance rule judged, m, stance frame, at the trajectory's
    samples (stationary kicks; None for the others and in JSON)."""

    @property
    def ok(self) -> bool:
        return not self.errors

    def to_json(self) -> dict[str, Any]:
        return {
            "valid": self.ok,
            "errors": [p.to_json() for p in self.errors],
            "warnings": [p.to_json() for p in self.warnings],
            "com_margin_min_m": self.com_margin_min_m,
            "zmp_margin_min_m": self.zmp_margin_min_m,
        }


def _el(i: int, body: str | None = None) -> str:
    return f"elements[{i}]" + (f".{body}" if body else "")


def _t(traj: Trajectory, sample: int) -> str:
    return f"t={traj.t[sample]:.2f} s"


def check_support(kick: Kick, robot: Robot) -> list[Problem]:
    """A supporting foot stays where it is, flat on the ground, during its element."""
    problems = []
    previous = {b: robot.stance_pose(b) for b in BODIES}
    for i, element in enumerate(kick.elements):
        feet = (
            ("left_foot", "right_foot")
            if element.support == "double"
            else (f"{element.support}_foot",)
        )
        for body in feet:
            before, after = previous[body].as_tuple(), element.pose(body).as_tuple()
            for name, a, b in zip(POSE_FIELDS, before, after, strict=True):
                tol = SUPPORT_TOLERANCE_M if name in "xyz" else SUPPORT_TOLERANCE_DEG
                if abs(a - b) > tol:
                    unit = "m" if name in "xyz" else "°"
                    problems.append(
                        Problem(
                            f"{_el(i, body)}.{name}",
                            f"{b:g} {unit}: the {body.replace('_', ' ')} supports the robot "
                            f"in this element ({element.support} support) and must stay at "
                            f"{a:g} {unit}",
                            element=i,
                        )
                    )
            pose = element.pose(body)
            for name in ("z", "roll", "pitch"):
                value = getattr(pose, name)
                if abs(value) > (GROUND_TOLERANCE_M if name == "z" else SUPPORT_TOLERANCE_DEG):
                    problems.append(
                        Problem(
                            f"{_el(i, body)}.{name}",
                            f"{value:g}: a supporting foot must be flat on the ground ({name} = 0)",
                            element=i,
                        )
                    )
        previous = {b: element.pose(b) for b in BODIES}
    return problems


def check_kick_shape(kick: Kick) -> list[Problem]:
    """Warnings about the element sequence as a whole."""
    other = "left" if kick.kick_foot == "right" else "right"
    warnings = [p for p in (not_playable(kick),) if p is not None]
    if not any(e.support == other for e in kick.elements):
        warnings.append(
            Problem(
                "kick_foot",
                f"{kick.kick_foot!r}: no element stands on the {other} foot alone, so the "
                f"{kick.kick_foot} foot never swings",
                severity="warning",
            )
        )
    for i, e in enumerate(kick.elements):
        if e.support == kick.kick_foot:
            warnings.append(
                Problem(
                    _el(i, "support"),
                    f"{e.support!r}: the robot stands on its kick foot",
                    severity="warning",
                    element=i,
                )
            )
        if e.profile == "swing" and e.support == "double":
            warnings.append(
                Problem(
                    _el(i, "profile"),
                    "'swing' in a double-support element: no foot can swing",
                    severity="warning",
                    element=i,
                )
            )
    return warnings


def _first_per_element(traj: Trajectory, mask: BoolArray) -> list[int]:
    """The first flagged sample of each element that has one."""
    samples = np.flatnonzero(mask)
    if samples.size == 0:
        return []
    _, first = np.unique(traj.element[samples], return_index=True)
    return [int(s) for s in samples[first]]


def check_reach(robot: Robot, traj: Trajectory) -> list[Problem]:
    """Every sample reachable by both legs, within joint limits (and warnings of IK residuals)."""
    problems = []
    for side in ("left", "right"):
        sol = traj.legs[side]
        body = f"{side}_foot"
        for s in _first_per_element(traj, ~sol.reachable):
            i = int(traj.element[s])
            in_element = (traj.element == i) & ~sol.reachable
            worst = float(sol.needed[in_element].max())
            if worst > sol.reach:
                rule = f"the leg would need {worst:.3f} m, its reach is {sol.reach:.3f} m"
            else:
                rule = f"no leg configuration reaches the pose ({_t(traj, s)})"
            problems.append(Problem(_el(i, body), f"unreachable for {robot.id}: {rule}", element=i))
        if sol.error_rad is not None and sol.error_m is not None:
            off = sol.reachable & ((sol.error_rad > 1e-4) | (sol.error_m > 1e-6))
            for s in _first_per_element(traj, off):
                i = int(traj.element[s])
                sel = (traj.element == i) & sol.reachable
                problems.append(
                    Problem(
                        _el(i, body),
                        f"met only within {sol.error_m[sel].max() * 1000:.2f} mm and "
                        f"{np.degrees(sol.error_rad[sel].max()):.2f}°: {robot.id}'s coupled hip "
                        f"joints cannot reach both feet exactly",
                        severity="warning",
                        element=i,
                    )
                )
    ok = traj.reachable[:, None]
    low = (traj.q < robot.lower - 1e-9) & ok
    high = (traj.q > robot.upper + 1e-9) & ok
    for j, name in enumerate(robot.joint_names):
        bad = low[:, j] | high[:, j]
        for s in _first_per_element(traj, bad):
            i = int(traj.element[s])
            in_element = traj.element == i
            values = np.degrees(traj.q[in_element, j])
            worst = values.min() if low[in_element, j].any() else values.max()
            side = "left" if j in robot.leg_index["left"] else "right"
            problems.append(
                Problem(
                    _el(i, f"{side}_foot"),
                    f"joint {name} would reach {worst:.1f}°, its limit is "
                    f"[{np.degrees(robot.lower[j]):.1f}, {np.degrees(robot.upper[j]):.1f}]°",
                    element=i,
                )
            )
    return problems


def check_coupling(robot: Robot, traj: Trajectory) -> list[Problem]:
    """Joints driven by one motor (``legs.coupled``) hold the same angle at every sample."""
    problems = []
    for a, b in robot.spec.legs.coupled:
        ia, ib = robot.joint_names.index(a), robot.joint_names.index(b)
        apart = np.abs(traj.q[:, ia] - traj.q[:, ib]) > 1e-9
        for s in _first_per_element(traj, apart):
            i = int(traj.element[s])
            problems.append(
                Problem(
                    _el(i),
                    f"joints {a} and {b} share one motor but would differ by "
                    f"{np.degrees(abs(traj.q[s, ia] - traj.q[s, ib])):.2f}° ({_t(traj, s)})",
                    element=i,
                )
            )
    return problems


def check_speed(robot: Robot, traj: Trajectory) -> list[Problem]:
    """Joint speeds within the servo's no-load speed: the DC motor's at the platform's supply
    voltage (:func:`designer.sim.servo.joint_speed_limits`, what the simulated servo reaches)."""
    from .sim.servo import joint_speed_limits

    if len(traj.t) < 2:
        return []
    speed = np.abs(np.gradient(traj.q, traj.t, axis=0))
    # unreachable samples are reported by check_reach; their stretched legs say nothing of speed
    bad = ~traj.reachable
    speed[bad | np.roll(bad, 1) | np.roll(bad, -1)] = 0.0
    limits = joint_speed_limits(robot)
    over = speed > limits
    problems = []
    for j in np.flatnonzero(over.any(axis=0)):
        name = robot.joint_names[j]
        limit = float(limits[j])
        whose = (
            f"joint's {limit:.2f} rad/s"
            if name in robot.spec.servo.joint_speed_limits
            else f"{robot.spec.servo.name}'s {limit:.2f} rad/s"
        )
        for s in _first_per_element(traj, over[:, j]):
            i = int(traj.element[s])
            peak = float(speed[traj.element == i, j].max())
            problems.append(
                Problem(
                    _el(i, "duration"),
                    f"joint {name} would turn at {peak:.2f} rad/s, over the {whose} no-load"
                    " speed: lengthen the element or shorten the motion",
                    element=i,
                )
            )
    return problems


SUPPORT_POLYGONS_PER_ROBOT = 512
"""Support polygons :func:`support_polygon` keeps per robot (by support and sole poses: an edit
that moves no foot, and every sample of a double support whose feet stand still, reuse them)."""

_SUPPORT_POLYGONS: RobotCache[FloatArray] = RobotCache(
    "support polygons", SUPPORT_POLYGONS_PER_ROBOT, 8
)


def support_polygon(robot: Robot, support: str, left: FloatArray, right: FloatArray) -> FloatArray:
    """Support polygon vertices (k, 2) in the ground plane for sole poses (6,) in m/rad
    (read-only: shared)."""
    key = (
        support,
        *np.asarray(left, dtype=float).tolist(),
        *np.asarray(right, dtype=float).tolist(),
    )
    return _SUPPORT_POLYGONS.get(robot, lambda: _support_polygon(robot, support, left, right), key)


def _support_polygon(robot: Robot, support: str, left: FloatArray, right: FloatArray) -> FloatArray:
    points = []
    for side, pose in (("left", left), ("right", right)):
        if support in (side, "double"):
            T = pose_to_transform(pose)
            poly = robot.foot_polygon(side)
            points.append(poly @ T[:2, :2].T + T[:2, 3])
    pts = np.concatenate(points)
    return readonly(pts if len(points) == 1 else convex_hull(pts))


def polygon_margin(vertices: FloatArray, points: FloatArray) -> FloatArray:
    """Signed distance (n,) of points (n, 2) inside a convex polygon whose vertices (k, 2) run
    counter-clockwise: > 0 inside (the distance to the nearest edge), m.

    With unit outward edge normals n_j, margin = −max_j n_j·(p − v_j).
    """
    edges = np.roll(vertices, -1, axis=0) - vertices
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = np.einsum("kd,kd->k", normals, vertices)
    return -(points @ normals.T - offsets).max(axis=1)


def convex_hull(points: FloatArray) -> FloatArray:
    """Vertices (k, 2) of the convex hull of ground points (n, 2), counter-clockwise (Qhull)."""
    return points[ConvexHull(points).vertices]


def element_support_polygons(
    kick: Kick, robot: Robot, traj: Trajectory
) -> list[tuple[IntArray, FloatArray]]:
    """Per element: its samples (indices) and its support polygon (k, 2), m, from the sole poses
    at the element's end (a supporting foot does not move, see :func:`check_support`)."""
    out = []
    for i, element in enumerate(kick.elements):
        sel = np.flatnonzero(traj.element == i)
        if sel.size:
            last = sel[-1]
            poly = support_polygon(
                robot, element.support, traj.left_foot[last], traj.right_foot[last]
            )
            out.append((sel, poly))
    return out


def support_margins(kick: Kick, robot: Robot, traj: Trajectory, points: FloatArray) -> FloatArray:
    """Margin (n,) of ground points inside each sample's support polygon, m."""
    margin = np.empty(len(traj.t))
    for sel, poly in element_support_polygons(kick, robot, traj):
        margin[sel] = polygon_margin(poly, points[sel])
    return margin


@dataclass(frozen=True)
class Balance:
    """What :func:`check_balance` found: its problems, the smallest COM and ZMP margins inside
    the support polygon (m, negative outside) and the multibody ZMP (n, 2) it judged, m."""

    errors: list[Problem]
    warnings: list[Problem]
    com_margin_min_m: float
    zmp_margin_min_m: float
    zmp: FloatArray


def check_balance(kick: Kick, robot: Robot, traj: Trajectory) -> Balance:
    """COM over the support polygon (stationary kicks: an error), the multibody ZMP inside it
    (a warning, :func:`designer.zmp.multibody_zmp`: outside, the support foot would roll over
    its edge)."""
    errors: list[Problem] = []
    warnings: list[Problem] = []
    com_margin = support_margins(kick, robot, traj, traj.com[:, :2])
    zmp = trajectory_zmp(robot, traj)
    zmp_margin = support_margins(kick, robot, traj, zmp)
    need = robot.spec.com_margin_m
    for i, element in enumerate(kick.elements):
        sel = np.flatnonzero(traj.element == i)
        s = int(sel[np.argmin(com_margin[sel])])
        m = float(com_margin[s])
        where = f"{element.support} support"
        if kick.type == "stationary" and m < need:
            state = f"{-m:.3f} m outside" if m < 0 else f"only {m:.3f} m inside"
            errors.append(
                Problem(
                    _el(i, "torso"),
                    f"centre of mass {state} the support polygon ({where}, {_t(traj, s)}); "
                    f"{robot.id} needs it {need:.3f} m inside",
                    element=i,
                )
            )
        elif kick.type == "stationary" and m < need + COM_WARNING_MARGIN_M:
            warnings.append(
                Problem(
                    _el(i, "torso"),
                    f"centre of mass only {m * 1000:.1f} mm inside the support polygon "
                    f"({where}, {_t(traj, s)})",
                    severity="warning",
                    element=i,
                )
            )
        z = int(sel[np.argmin(zmp_margin[sel])])
        if zmp_margin[z] < -ZMP_TOLERANCE_M:
            warnings.append(_zmp_warning(kick, traj, i, z, float(-zmp_margin[z]), zmp[z]))
    return Balance(errors, warnings, float(com_margin.min()), float(zmp_margin.min()), zmp)


def trajectory_zmp(robot: Robot, traj: Trajectory) -> FloatArray:
    """The multibody ZMP (n, 2), m, stance frame, of a generated kick (free flyer at the torso
    poses, the trajectory's COM): :func:`designer.zmp.multibody_zmp`."""
    base = base_configuration(pose_to_transform(np.asarray(traj.torso)))
    Q = robot.pin_configuration(base, np.asarray(traj.q))
    return multibody_zmp(robot, traj.t, Q, np.asarray(traj.com))


def _zmp_warning(
    kick: Kick, traj: Trajectory, i: int, s: int, outside: float, zmp: FloatArray
) -> Problem:
    """The ZMP warning for element ``i`` at its worst sample ``s`` (``outside`` m beyond the
    polygon): where, how far, what moves it, and the duration that would bring it back in.

    The ZMP's offset from the COM's ground projection, ``|p − c|``, grows with the horizontal
    accelerations, which scale as 1/duration² for the same path: a duration ×√(|p − c| /
    (|p − c| − outside)) brings it inside (a lower bound when the offset is not all the
    element's own motion)."""
    element = kick.elements[i]
    offset = float(np.linalg.norm(zmp - traj.com[s, :2]))
    sel = traj.element == i
    acc = np.gradient(np.gradient(traj.com[:, :2], traj.t, axis=0), traj.t, axis=0)
    peak_acc = float(np.linalg.norm(acc[sel], axis=1).max())
    if offset > outside:
        longer = element.duration * float(np.sqrt(offset / (offset - outside)))
        fix = (
            f"lengthen elements[{i}] from {element.duration:.3f} s to at least {longer:.3f} s, "
            f"or move its bodies less (its COM accelerates at up to {peak_acc:.2f} m/s²)"
        )
    else:  # the COM itself is outside: no speed brings the ZMP in
        fix = f"move the torso over the {element.support} support (the COM is outside too)"
    return Problem(
        _el(i, "duration"),
        f"ZMP {outside * 1000:.1f} mm outside the support polygon ({element.support} support, "
        f"{_t(traj, s)}; it is {offset * 1000:.1f} mm from the COM's ground point): the support "
        f"foot would roll over its edge. {fix}",
        severity="warning",
        element=i,
    )


def _leg_geoms(model: mujoco.MjModel, first_joint: str) -> set[int]:
    root = model.jnt_bodyid[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, first_joint)]
    bodies = {root}
    for b in range(model.nbody):
        parent = b
        while parent > 0:
            if parent == root:
                bodies.add(b)
                break
            parent = model.body_parentid[parent]
    return {
        g for g in range(model.ngeom) if model.geom_bodyid[g] in bodies and model.geom_contype[g]
    }


def check_collisions(robot: Robot, traj: Trajectory) -> list[Problem]:
    """The legs (feet included) do not touch each other at any sample (MuJoCo collision)."""
    model = robot.mj_model
    data = mujoco.MjData(model)
    left = list(_leg_geoms(model, robot.spec.legs.left[0]))
    right = list(_leg_geoms(model, robot.spec.legs.right[0]))
    across = np.zeros((model.ngeom, model.ngeom), dtype=bool)
    across[np.ix_(left, right)] = True
    across |= across.T
    n = len(traj.t)
    hits = np.zeros(n, dtype=bool)
    depth = np.zeros(n)
    data.qpos[:7] = (0, 0, 0, 1, 0, 0, 0)  # self-collision does not depend on the base pose
    for s in range(n):
        data.qpos[7:] = traj.q[s]
        mujoco.mj_kinematics(model, data)
        mujoco.mj_collision(model, data)
        if data.ncon:
            pairs = data.contact.geom[: data.ncon]
            mask = across[pairs[:, 0], pairs[:, 1]]
            if mask.any():
                hits[s] = True
                depth[s] = float(-data.contact.dist[: data.ncon][mask].min())
    problems = []
    for s in _first_per_element(traj, hits):
        i = int(traj.element[s])
        problems.append(
            Problem(
                _el(i),
                f"the legs collide ({_t(traj, s)}, {depth[traj.element == i].max() * 1000:.1f} mm "
                f"deep): move the feet apart",
                element=i,
            )
        )
    return problems


def validate_kick(kick: Kick, robot: Robot, traj: Trajectory | None = None) -> Report:
    """Check ``kick`` against ``robot`` (see module docstring); ``traj`` reuses a generation."""
    errors: list[Problem] = []
    if kick.robot != robot.id:
        errors.append(Problem("robot", f"{kick.robot!r} is not the robot {robot.id!r} checked"))
    if kick.is_walk_kick:
        walk_errors, walk_warnings = _walk_kick_problems(kick, robot)
        return Report(errors + walk_errors, walk_warnings)
    warnings: list[Problem] = check_kick_shape(kick)
    errors += check_support(kick, robot)
    traj = traj if traj is not None else generate(kick, robot)
    if kick.type == "preview":  # checked along the hybrid controller's motion, its own COM rule
        motion_errors, motion_warnings = check_preview_motion(kick, robot)
        balance = check_preview_balance(kick, robot, traj)
        return Report(
            errors + motion_errors + balance[0],
            warnings + motion_warnings,
            com_margin_min_m=balance[1],
            zmp_margin_min_m=balance[2],
        )
    reach = check_reach(robot, traj)
    errors += [p for p in reach if p.severity == "error"]
    warnings += [p for p in reach if p.severity == "warning"]
    errors += check_coupling(robot, traj)
    errors += check_speed(robot, traj)
    errors += check_collisions(robot, traj)
    found = check_balance(kick, robot, traj)
    return Report(
        errors + found.errors,
        warnings + found.warnings,
        com_margin_min_m=found.com_margin_min_m,
        zmp_margin_min_m=found.zmp_margin_min_m,
        zmp=readonly(found.zmp),
    )


def _walk_kick_problems(kick: Kick, robot: Robot) -> tuple[list[Problem], list[Problem]]:
    """A walk-kick's step sequence checked along its motion (:mod:`designer.walkkick_motion`):
    (errors, warnings)."""
    from .walkkick_motion import check_walk_kick

    if robot.spec.walk.step_limit_x_m is None:
        problem = Problem("robot", f"{robot.id} does not walk: its [walk] has no velocity limits")
        return [problem], []
    errors, warnings, _ = check_walk_kick(kick, robot)
    return errors, warnings


def _robot_or_problem(
    kick: Kick, robots: str | os.PathLike[str] | None
) -> tuple[Robot | None, list[Problem]]:
    try:
        return load_robot(kick.robot, robots), []
    except UnknownRobotError as exc:
        return None, [Problem("robot", str(exc))]
    except PlatformError as exc:
        return None, [Problem("robot", f"platform {kick.robot!r} is broken: {exc}")]


def check_kick(kick: Kick, robots: str | os.PathLike[str] | None = None) -> Report:
    """Validate a parsed kick against the robot it names."""
    robot, problems = _robot_or_problem(kick, robots)
    if robot is None:
        return Report(errors=problems)
    return validate_kick(kick, robot)


def check_bytes(
    data: bytes | str, robots: str | os.PathLike[str] | None = None
) -> tuple[Kick | None, Report]:
    """Both validation levels on kick JSON text: the file itself, then against its robot."""
    try:
        kick = parse_kick(data)
    except KickFileError as exc:
        return None, Report(errors=exc.problems)
    return kick, check_kick(kick, robots)


def check_file(
    path: str | os.PathLike[str], robots: str | os.PathLike[str] | None = None
) -> tuple[Kick | None, Report]:
    """Both validation levels on a kick file (I/O errors propagate as ``OSError``)."""
    try:
        kick = load_kick(Path(path))
    except KickFileError as exc:
        return None, Report(errors=exc.problems)
    return kick, check_kick(kick, robots)
