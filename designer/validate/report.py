"""Validation of a kick against its robot: reach, joint limits, support, collisions, COM, speed.

Checks run on the generated trajectory (every sample, not only element ends). Each problem names
the element's JSON path, the bad value and the rule. Warnings flag what is valid but suspicious.
The trajectory checks every kick type shares are :mod:`designer.validate.trajectory_checks`'s, the
support polygons :mod:`designer.validate.support_polygon`'s; a preview kick's own rule is
:mod:`designer.validate.preview_rules`'s, a walk-kick's :mod:`designer.walk.kick_motion`'s.
"""

from __future__ import annotations

import os
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..cache import readonly
from ..errors import KickFileError, PlatformError, Problem, UnknownRobotError
from ..frames import FloatArray, rpy_to_wxyz, wxyz_to_xyzw
from ..kick.io import BODIES, Kick, load_kick, parse_kick
from ..kick.model import POSE_FIELDS
from ..kick.playable import not_playable, walk_refusal
from ..motion.trajectory import Trajectory, generate
from ..motion.zmp import multibody_zmp
from ..robot.platform import Robot, load_robot
from ..walk.kick_motion import check_walk_kick
from .preview_rules import check_preview_balance, check_preview_motion
from .support_polygon import element_support_polygons, margins_in
from .trajectory_checks import (
    MAX_SPEED_SEARCHES,
    check_collisions,
    check_coupling,
    check_reach,
    check_speed,
    check_steps,
    element_path,
    step_jumps,
    time_of,
)
from .via_checks import check_via_reach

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
    unsearched: int = 0
    """Joint-speed errors whose least fixing duration a full validation searches and this one
    did not (``validate_kick(search=False)``): they say only to lengthen the element. 0: the
    report is complete."""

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
                            f"{element_path(i, body)}.{name}",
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
                            f"{element_path(i, body)}.{name}",
                            f"{value:g}: a supporting foot must be flat on the ground ({name} = 0)",
                            element=i,
                        )
                    )
        previous = {b: element.pose(b) for b in BODIES}
    return problems


def check_joint_offsets(kick: Kick, robot: Robot) -> list[Problem]:
    """Every joint an element's ``joint_offsets`` names is one of the robot's."""
    known = set(robot.joint_names)
    return [
        Problem(
            f"{element_path(i)}.joint_offsets.{name}",
            f"{name!r} is not a joint of {robot.id} (its joints: {', '.join(robot.joint_names)})",
            element=i,
        )
        for i, e in enumerate(kick.elements)
        for name in e.joint_offsets
        if name not in known
    ]


def check_joint_targets(kick: Kick, robot: Robot) -> list[Problem]:
    """Every joint an element's ``joint_targets`` names is one of the robot's joints the leg IK
    does not drive (arms, head)."""
    free = robot.free_joints
    problems = []
    for i, e in enumerate(kick.elements):
        for name in e.joint_targets:
            if name in free:
                continue
            if name in robot.joint_names:
                why = "a leg joint: the leg IK drives it (joint_offsets add to it)"
            else:
                why = f"not a joint of {robot.id}"
            problems.append(
                Problem(
                    f"{element_path(i)}.joint_targets.{name}",
                    f"{name!r} is {why}; targets are for {', '.join(free)}",
                    element=i,
                )
            )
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
                    element_path(i, "support"),
                    f"{e.support!r}: the robot stands on its kick foot",
                    severity="warning",
                    element=i,
                )
            )
        if kick.type == "preview" and i == len(kick.elements) - 1 and e.joint_targets:
            warnings.append(
                Problem(
                    element_path(i, "joint_targets"),
                    f"{', '.join(e.joint_targets)}: the walk resumes after a preview kick with "
                    "the arms and head at the stance: they jump back there at the switch (end "
                    "the kick at the stance: no targets in its last element)",
                    severity="warning",
                    element=i,
                )
            )
        if e.profile == "swing" and e.support == "double":
            warnings.append(
                Problem(
                    element_path(i, "profile"),
                    "'swing' in a double-support element: no foot can swing",
                    severity="warning",
                    element=i,
                )
            )
    return warnings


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
    (a warning, :func:`designer.motion.zmp.multibody_zmp`: outside, the support foot would roll over
    its edge)."""
    errors: list[Problem] = []
    warnings: list[Problem] = []
    polygons = element_support_polygons(kick, robot, traj)
    zmp = trajectory_zmp(robot, traj)
    com_margin, zmp_margin = margins_in(polygons, np.stack([traj.com[:, :2], zmp]))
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
                    element_path(i, "torso"),
                    f"centre of mass {state} the support polygon ({where}, {time_of(traj, s)}); "
                    f"{robot.id} needs it {need:.3f} m inside",
                    element=i,
                )
            )
        elif kick.type == "stationary" and m < need + COM_WARNING_MARGIN_M:
            warnings.append(
                Problem(
                    element_path(i, "torso"),
                    f"centre of mass only {m * 1000:.1f} mm inside the support polygon "
                    f"({where}, {time_of(traj, s)})",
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
    poses, the trajectory's COM): :func:`designer.motion.zmp.multibody_zmp`."""
    torso = np.asarray(traj.torso)  # the free flyer's quaternions straight from the roll-pitch-yaw
    base = np.concatenate([torso[:, :3], wxyz_to_xyzw(rpy_to_wxyz(torso[:, 3:]))], axis=1)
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
        element_path(i, "duration"),
        f"ZMP {outside * 1000:.1f} mm outside the support polygon ({element.support} support, "
        f"{time_of(traj, s)}; it is {offset * 1000:.1f} mm from the COM's ground point): the "
        f"support foot would roll over its edge. {fix}",
        severity="warning",
        element=i,
    )


def validate_kick(
    kick: Kick,
    robot: Robot,
    traj: Trajectory | None = None,
    *,
    search: bool = True,
    cancel: threading.Event | None = None,
) -> Report:
    """Check ``kick`` against ``robot`` (see module docstring); ``traj`` reuses a generation.

    ``search`` False leaves out the one costly part, the search of each joint-speed error's
    least fixing duration (:func:`designer.validate.trajectory_checks.least_duration`, a few
    generations each): every verdict is the same, :attr:`Report.unsearched` counts the errors
    left unsearched. ``cancel``: set, the search stops with
    :class:`designer.errors.CancelledError`."""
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
    straighten = kick.beyond_reach == "straighten"
    reach = check_reach(robot, traj, straighten) + check_via_reach(kick, robot, traj, straighten)
    errors += [p for p in reach if p.severity == "error"]
    warnings += [p for p in reach if p.severity == "warning"]
    errors += check_coupling(robot, traj)
    errors += check_joint_offsets(kick, robot)
    errors += check_joint_targets(kick, robot)
    steps = [i for i, e in enumerate(kick.elements) if e.profile == "step"]
    warnings += check_steps(robot, traj, steps, [kick.elements[i].duration for i in steps])
    speed_errors, speed_warnings, unsearched = _speed_problems(
        kick, robot, traj, steps, search, cancel
    )
    errors += speed_errors + check_collisions(robot, traj)
    found = check_balance(kick, robot, traj)
    return Report(
        errors + found.errors,
        warnings + speed_warnings + found.warnings,
        com_margin_min_m=found.com_margin_min_m,
        zmp_margin_min_m=found.zmp_margin_min_m,
        zmp=readonly(found.zmp),
        unsearched=unsearched,
    )


def _speed_problems(
    kick: Kick,
    robot: Robot,
    traj: Trajectory,
    steps: list[int],
    search: bool,
    cancel: threading.Event | None,
) -> tuple[list[Problem], list[Problem], int]:
    """A stationary kick's joint speeds judged (errors, warnings; ``steps`` its ``step``
    elements) and the errors whose least fixing duration was left unsearched (``search``
    False)."""
    speed = check_speed(
        robot,
        traj,
        kick.beyond_reach == "straighten",
        step_jumps(traj, steps),
        kick.joint_speed == "saturate",
        kick=kick if search else None,
        cancel=cancel,
    )
    errors = [p for p in speed if p.severity == "error"]
    unsearched = 0 if search else min(len(errors), MAX_SPEED_SEARCHES)
    return errors, [p for p in speed if p.severity == "warning"], unsearched


def _walk_kick_problems(kick: Kick, robot: Robot) -> tuple[list[Problem], list[Problem]]:
    """A walk-kick's step sequence checked along its motion (:mod:`designer.walk.kick_motion`):
    (errors, warnings)."""
    refusal = walk_refusal(robot)
    if refusal is not None:
        return [Problem("robot", refusal)], []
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
