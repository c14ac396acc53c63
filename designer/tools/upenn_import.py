"""The paper's authors' kick tables (UPennalizers: ``Config_OP_Kick.lua`` ``kick.def``,
``Config_OP_Walk.lua`` ``walk.walkKickDef``) as kick files (``kick-designer import upenn``).

A ``kick.def`` entry becomes a stationary kick (format 3) element by element as the authors'
``Player/Motion/BasicKick.lua`` plays it; a ``walk.walkKickDef`` entry of a support, a kick and a
close-up step becomes a walk-kick file (format 3: its ``walk``, the ``straighten`` rule, and
stance limits as warnings: the authors' walk, NaoV4Walk.lua ``check_walkkick``, sets its
walk-kick steps without the clamp of ``step_left_destination``). The mapping (README
"Importing the authors' kicks"): the kick's frame is the stance frame (feet where the
platform's ``[stance]`` puts them, ``uBody`` starting at their midpoint); BasicKick's state
(``uBody``, ``zBody``, ``bodyRoll``; per foot ``u``, ``z`` and pitch ``a``) is carried over the
elements:

- type 1 (COM slide): ``uBody`` to the element's ``[x, y, a]``, the body height and roll to
  its 4th and 5th entries when given; type 6 (stabilise): ``uBody`` likewise, height back to
  ``walk.bodyHeight``, roll to 0; both ``linear`` (BasicKick's linear ``ph``).
- types 2 and 3 (left or right foot lifts or lands): the foot to its offset ``[x, y, a]`` taken
  in its own previous pose (``util.pose_global``), its height and pitch to the 5th and 6th
  entries, ``linear``.
- types 4 and 5 (kick): the same targets set at once (``step``: BasicKick does not interpolate
  them, the servos get there as fast as they can).
- frames: torso at ``uBody`` (``supportX`` ahead of the feet' start) moved ``−footX`` along
  its heading, height ``zBody``, roll
  ``bodyRoll``, pitch ``walk.bodyTilt``, yaw ``uBody.a``; each sole at its ``u`` moved by
  ``walk.supportCompL/R``, height ``z``, pitch ``a``; the hip-roll compensation
  (``kick.hipRollCompensation``) as ``joint_offsets`` on the support leg's hip roll: ramped in
  over the third element when a foot moves in it (−comp on the right hip when the left foot
  moves, +comp on the left), out over the last, as BasicKick's ``kickState`` tests do.
- the kick's ``beyond_reach`` is ``straighten``: the authors' IK straightens a leg asked beyond
  its length (their kick targets lie beyond it by design); its ``joint_speed`` is ``saturate``:
  BasicKick sends its targets whatever the servos can follow.

With ``arms`` (``--arms``), darwin_op's arms as BasicKick's ``motion_arms`` moves them
(:func:`arm_targets`, format 4 ``joint_targets``). Not mapped (each a line of the kick's
description when it applies): the arm poses and swing without ``arms`` (``kick.qLArm``,
``armGain``), the arms' gyro feedback, the gyro feedback (the platform's ``[stabilizer]`` is
used), the per-robot calibration (``kickXComp``). Angles in the Lua files are radians, in kick files
degrees; lengths metres; durations seconds.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import ValidationError

from ..errors import KickDesignerError
from ..frames import rpy_to_matrix
from ..kick.io import Element, Kick, Support, excerpt, pydantic_problems
from ..kick.model import Pose
from ..kick.walk_spec import (
    Alignment,
    CloseStep,
    KickStep,
    SupportStep,
    Swing,
    WalkKickSpec,
    ZmpShift,
)
from ..robot.ik import AnalyticLegIK, solver_for
from ..robot.platform import Robot
from ..sim.compare import shipped_kicks
from ..walk.se2 import pose_global
from ..walk.step import Side
from .upenn_lua import read_lua

SOURCE = "UPennalizers (UPenn-RoboCup/UPennalizers)"
"""Where the tables come from (their release 2012, commit a90b332)."""
ELEMENT_TYPES = {
    1: "COM slide",
    2: "left foot",
    3: "right foot",
    4: "kick",
    5: "kick",
    6: "stabilise",
}
"""BasicKick's element types (the first entry of a ``kick.def`` row)."""


AUTHORS_HIP_X_M = 0.0
"""Where the authors' leg IK puts the hips ahead of the torso origin, m: 0
(Lib/Platform/OP/Kinematics/OPKinematics.cpp ``inverse_leg``: ``xHipOffset[0] = 0``, though
OPKinematics.h defines ``hipOffsetX = .008``)."""


ARM_JOINTS = {
    "left": ("l_sho_pitch", "l_sho_roll", "l_el"),
    "right": ("r_sho_pitch", "r_sho_roll", "r_el"),
}
"""darwin_op's arm joints in the order of the authors' ``qLArm`` / ``qRArm`` (shoulder pitch,
shoulder roll, elbow)."""
AUTHORS_ARM_ZERO_DEG = (90.0, 0.0, 0.0)
"""darwin_op's model angle = the authors' less this, degrees: their shoulder pitch is 0 with the
arm forward (NAO's convention), the model's with it down; roll and elbow share their zero
(robots/darwin_op/README.md, "Joint map": the servos' ``posZero`` and ``dirReverse`` against
the model's map)."""
ARM_SWING_MAX_DEG = 50.0
"""BasicKick's arm swing: the shoulder pitches move by ``footRel / armGain`` times this, at most
this either way (``footRel`` the left foot's x less the right foot's in the body frame, m)."""


@dataclass(frozen=True)
class Arms:
    """What BasicKick reads of ``kick`` for the arms: ``left``/``right`` the ``qLArm`` /
    ``qRArm`` pose (rad, the authors' convention), ``gain`` ``armGain`` (m)."""

    left: tuple[float, ...]
    right: tuple[float, ...]
    gain: float


def arms_of(kick_table: dict[str, Any]) -> Arms:
    """The kick table's arm figures (``kick.qLArm``, ``qRArm``, ``armGain``)."""
    gain = _number(kick_table.get("armGain"), "kick.armGain")
    if gain <= 0.0:
        raise UpennImportError(f"kick.armGain: {gain:g}: must be > 0 (metres of foot travel)")
    return Arms(
        left=_vector(kick_table.get("qLArm"), "kick.qLArm", 3),
        right=_vector(kick_table.get("qRArm"), "kick.qRArm", 3),
        gain=gain,
    )


def arm_targets(st: _State, arms: Arms) -> dict[str, float]:
    """darwin_op's arm joint targets, degrees, at BasicKick's state ``st``: the kick's arm pose
    with the shoulder pitches swung against the feet (``motion_arms``: the left arm forward as
    the right foot goes ahead, the right one back); the gyro's arm feedback is not mapped."""
    a = float(st.body[2])
    apart = st.feet["left"][:2] - st.feet["right"][:2]
    foot_rel = math.cos(a) * apart[0] + math.sin(a) * apart[1]  # along the body's heading
    swing = math.radians(ARM_SWING_MAX_DEG)
    angle = min(swing, max(-swing, foot_rel / arms.gain * swing))
    out = {}
    for side, pose, sign in (("left", arms.left, 1.0), ("right", arms.right, -1.0)):
        q = (pose[0] + sign * angle, pose[1], pose[2])
        for name, value, zero in zip(ARM_JOINTS[side], q, AUTHORS_ARM_ZERO_DEG, strict=True):
            out[name] = math.degrees(value) - zero
    return out


class UpennImportError(KickDesignerError):
    """A configuration whose tables do not have BasicKick's or the walk-kick's structure: the
    message names the table entry, the value and the rule."""


@dataclass(frozen=True)
class WalkFigures:
    """What BasicKick and the walk-kick read of ``walk`` (Config_OP_Walk.lua): m, rad, s."""

    body_height: float
    body_tilt: float
    foot_x: float
    support_x: float
    t_step: float
    step_height: float
    walk_kick_ph: float
    support_comp: dict[str, tuple[float, float, float]]


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UpennImportError(f"{where}: {value!r} is not a finite number")
    return float(value)


def _vector(value: Any, where: str, n: int) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) < n:
        raise UpennImportError(f"{where}: {excerpt(value)} is not a table of {n} numbers")
    return tuple(_number(v, f"{where}[{k + 1}]") for k, v in enumerate(value[:n]))


def walk_figures(config: dict[str, Any], where: str = "walk") -> WalkFigures:
    """The walk figures BasicKick and the walk-kick read, from an evaluated walk configuration
    (its ``walk`` table); :class:`UpennImportError` naming a missing or bad one."""
    walk = config.get("walk")
    if not isinstance(walk, dict):
        raise UpennImportError(
            f"{where}: no table 'walk': BasicKick reads walk.bodyHeight, bodyTilt and footX "
            "(pass --walk Config_OP_Walk.lua)"
        )

    def get(key: str, default: float | None = None) -> float:
        if key not in walk:
            if default is None:
                raise UpennImportError(f"{where}.{key}: missing (BasicKick reads it)")
            return default
        return _number(walk[key], f"{where}.{key}")

    comp = {
        side: _vector(walk.get(key, [0, 0, 0]), f"{where}.{key}", 3)
        for side, key in (("left", "supportCompL"), ("right", "supportCompR"))
    }
    return WalkFigures(
        body_height=get("bodyHeight"),
        body_tilt=get("bodyTilt"),
        foot_x=get("footX"),
        support_x=get("supportX", 0.0),
        t_step=get("tStep"),
        step_height=get("stepHeight"),
        walk_kick_ph=get("walkKickPh", 0.5),
        support_comp={s: (v[0], v[1], v[2]) for s, v in comp.items()},
    )


def kick_name(table_key: str, prefix: str) -> str:
    """A kick file name for a table key: ``kickForwardRight`` → ``upenn_kick_forward_right``."""
    snake = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", table_key).lower()
    snake = re.sub(r"[^a-z0-9_\-]+", "_", snake).strip("_")
    return f"{prefix}{snake}"[:64]


# ------------------------------------------------------------------ stationary (kick.def)


@dataclass
class _State:
    """BasicKick's state between elements (m, rad): planar poses ``[x, y, a]``."""

    feet: dict[str, np.ndarray]
    z: dict[str, float]
    pitch: dict[str, float]
    body: np.ndarray
    z_body: float
    roll: float
    hip_roll: dict[str, float]


def _pose(x: float, y: float, z: float, roll: float, pitch: float, yaw: float) -> Pose:
    return Pose(
        x=float(x),
        y=float(y),
        z=float(z),
        roll=math.degrees(roll),
        pitch=math.degrees(pitch),
        yaw=math.degrees(math.remainder(yaw, 2 * math.pi)),
    )


def _apply_row(st: _State, row: list[Any], where: str, walk: WalkFigures) -> tuple[int, float]:
    """Move ``st`` to the end of BasicKick element ``row``; its (type, duration)."""
    raw = _number(row[0] if row else None, f"{where}[1]")
    if raw not in ELEMENT_TYPES:
        raise UpennImportError(f"{where}[1]: element type {raw:g}: BasicKick knows 1 to 6")
    kind = int(raw)
    duration = _number(row[1] if len(row) > 1 else None, f"{where}[2]")
    st.body = np.array(_vector(row[2] if len(row) > 2 else None, f"{where}[3]", 3))
    if kind == 1:
        if len(row) >= 4:
            st.z_body = _number(row[3], f"{where}[4]")
        if len(row) >= 5:
            st.roll = _number(row[4], f"{where}[5]")
    elif kind == 6:
        st.z_body, st.roll = walk.body_height, 0.0
    else:
        side = "left" if kind in (2, 4) else "right"
        if len(row) < 6:
            raise UpennImportError(
                f"{where}: type {kind} needs 6 entries (type, duration, torso, foot offset, "
                f"height, pitch), got {len(row)}"
            )
        offset = _vector(row[3], f"{where}[4]", 3)
        st.feet[side] = pose_global(offset, st.feet[side])
        st.z[side] = _number(row[4], f"{where}[5]")
        st.pitch[side] = _number(row[5], f"{where}[6]")
    return kind, duration


def _hip_roll(st: _State, state: int, count: int, kind: int, comp: float) -> None:
    """BasicKick's hip-roll compensation at the end of element ``state`` (1-based) of
    ``count``: in over the third element if a foot moves in it, out over the last."""
    if state == 3:
        if kind == 2:
            st.hip_roll["right"] = -comp
        elif kind == 3:
            st.hip_roll["left"] = comp
    elif state == count:
        if st.hip_roll["right"] < 0:
            st.hip_roll["right"] = 0.0
        elif st.hip_roll["left"] > 0:
            st.hip_roll["left"] = 0.0


def hip_shift(robot: Robot) -> float:
    """How far (m, along the torso's x axis) the model's torso site must lie ahead of the
    authors' torso for its hips to be where the authors' IK puts them
    (:data:`AUTHORS_HIP_X_M` less the model's hip x in the torso frame; darwin_op: 0.008 m);
    0 for a robot without the standard leg."""
    solver = solver_for(robot)
    if not isinstance(solver, AnalyticLegIK):
        return 0.0
    return AUTHORS_HIP_X_M - float(solver.geometry["left"].hip[0])


def _element(
    st: _State,
    kind: int,
    duration: float,
    support_leg: Side,
    walk: WalkFigures,
    robot: Robot,
    arms: Arms | None = None,
) -> Element:
    # BasicKick starts the feet at x = -supportX from uBody's origin; here they start at the
    # platform's stance, so uBody's origin lies supportX ahead of them
    body = st.body + np.array([walk.support_x, 0.0, 0.0])
    torso = pose_global((-walk.foot_x, 0.0, 0.0), body)
    rpy = (st.roll, walk.body_tilt, float(torso[2]))
    # the torso site where the authors' IK's hips are the model's: their joint angles
    centre = np.array([torso[0], torso[1], st.z_body]) + rpy_to_matrix(rpy) @ np.array(
        [hip_shift(robot), 0.0, 0.0]
    )
    feet = {}
    for side in ("left", "right"):
        u = pose_global(walk.support_comp[side], st.feet[side])
        feet[side] = _pose(u[0], u[1], st.z[side], 0.0, st.pitch[side], u[2])
    grounded = all(st.z[s] == 0.0 and st.pitch[s] == 0.0 for s in ("left", "right"))
    support: Support = "double" if kind in (1, 6) and grounded else support_leg
    hips = {getattr(robot.spec.legs, s)[1]: st.hip_roll[s] for s in ("left", "right")}
    label = ELEMENT_TYPES[kind] + (
        f" (type {kind}: moves, lands or lifts)" if kind in (2, 3) else f" (type {kind})"
    )
    return Element(
        label=label,
        support=support,
        duration=duration,
        profile="step" if kind in (4, 5) else "linear",
        left_foot=feet["left"],
        torso=_pose(centre[0], centre[1], centre[2], st.roll, walk.body_tilt, torso[2]),
        right_foot=feet["right"],
        joint_offsets={k: math.degrees(v) for k, v in hips.items() if v != 0.0},
        joint_targets={} if arms is None else arm_targets(st, arms),
    )


def _description(
    key: str, walk: WalkFigures, robot: Robot, hip_roll_comp: float, arms: bool
) -> str:
    """A stationary import's description: its source, the figures it read, what is not mapped."""
    arm_note = (
        "the arm pose and swing (qLArm, qRArm, armGain) as joint_targets, the arms' gyro "
        "feedback not; "
        if arms
        else "the arm pose and swing (qLArm, armGain), "
    )
    return (
        f"Imported from {SOURCE} Config_OP_Kick.lua kick.def[{key!r}] as BasicKick.lua plays "
        f"it (kick-designer import upenn): walk.bodyHeight {walk.body_height:g} m, bodyTilt "
        f"{math.degrees(walk.body_tilt):g}°, footX {walk.foot_x:g} m, hipRollCompensation "
        f"{math.degrees(hip_roll_comp):g}°; feet from {robot.id}'s stance. Not mapped: "
        f"{arm_note}the kick's gyro feedback (the platform's [stabilizer] plays), kickXComp "
        "calibration."
    )


def stationary_kick(
    key: str,
    entry: Any,
    walk: WalkFigures,
    robot: Robot,
    hip_roll_comp: float,
    arms: Arms | None = None,
) -> Kick:
    """The kick file of ``kick.def[key]`` (``entry``: its ``supportLeg`` and ``def``) on
    ``robot``, played as BasicKick plays it (module docstring); ``hip_roll_comp`` rad; with
    ``arms`` the arms as BasicKick moves them (format 4 ``joint_targets``, darwin_op's joints:
    :func:`arm_targets`)."""
    where = f"kick.def[{key!r}]"
    if not isinstance(entry, dict) or not isinstance(entry.get("def"), list) or not entry["def"]:
        raise UpennImportError(f"{where}: needs 'supportLeg' and a non-empty 'def' table")
    leg = _number(entry.get("supportLeg"), f"{where}.supportLeg")
    if leg not in (0.0, 1.0):
        raise UpennImportError(f"{where}.supportLeg: {leg:g}: 0 (left) or 1 (right)")
    support_leg: Side = "left" if leg == 0.0 else "right"
    stance = {s: robot.stance_pose(f"{s}_foot") for s in ("left", "right")}
    st = _State(
        feet={s: np.array([p.x, p.y, math.radians(p.yaw)]) for s, p in stance.items()},
        z={"left": 0.0, "right": 0.0},
        pitch={"left": 0.0, "right": 0.0},
        body=np.zeros(3),
        z_body=walk.body_height,
        roll=0.0,
        hip_roll={"left": 0.0, "right": 0.0},
    )
    rows: list[Any] = entry["def"]
    elements = []
    for i, row in enumerate(rows):
        here = f"{where}.def[{i + 1}]"
        if not isinstance(row, list):
            raise UpennImportError(f"{here}: {excerpt(row)} is not an element row")
        kind, duration = _apply_row(st, row, here, walk)
        _hip_roll(st, i + 1, len(rows), kind, hip_roll_comp)
        try:
            elements.append(_element(st, kind, duration, support_leg, walk, robot, arms))
        except ValidationError as exc:
            raise _refused(here, exc) from None
    kick_foot: Side = "right" if support_leg == "left" else "left"
    return Kick(
        format="kick-designer.kick/3" if arms is None else "kick-designer.kick/4",
        name=kick_name(key, "upenn_"),
        robot=robot.id,
        type="stationary",
        kick_foot=kick_foot,
        description=_description(key, walk, robot, hip_roll_comp, arms is not None),
        elements=elements,
        beyond_reach="straighten",
        joint_speed="saturate",
    )


# ------------------------------------------------------------- walk-kicks (walk.walkKickDef)


def _outward(side: str, y: float) -> float:
    """A lateral offset (m, +y left) as outward from the body on ``side``."""
    return y if side == "left" else -y


def _step(row: Any, where: str, t_step: float) -> dict[str, Any]:
    if not isinstance(row, list) or len(row) < 7:
        raise UpennImportError(
            f"{where}: {excerpt(row)}: a step row is {{tStep, stepType, supportLeg, stepHeight, "
            "supportMod, shiftFactor, footPos1[, footPos2]}"
        )
    leg = _number(row[2], f"{where}[3]")
    if leg not in (0.0, 1.0):
        raise UpennImportError(f"{where}[3]: supportLeg {leg:g}: 0 (left) or 1 (right)")
    step = {
        "period": _number(row[0], f"{where}[1]"),
        "type": _number(row[1], f"{where}[2]"),
        "support": "left" if leg == 0.0 else "right",
        "height": _number(row[3], f"{where}[4]"),
        "mod": _vector(row[4], f"{where}[5]", 2),
        "shift": _number(row[5], f"{where}[6]"),
        "pos1": _vector(row[6], f"{where}[7]", 3),
    }
    if step["type"] in (2, 3):
        step["pos2"] = _vector(row[7] if len(row) > 7 else None, f"{where}[8]", 3)
    return step


def _walk_notes(steps: list[dict[str, Any]], walk: WalkFigures) -> list[str]:
    """What the walk-kick format cannot hold of the authors' steps, one phrase each."""
    notes = []
    for n, s in enumerate(steps, 1):
        moved = [s["pos1"], *([s["pos2"]] if "pos2" in s else [])]
        if any(abs(p[2]) > 1e-12 for p in moved):
            yaw = ", ".join(f"{math.degrees(p[2]):g}°" for p in moved)
            notes.append(f"step {n}'s foot yaw {yaw}")
        if s["type"] == 1 and abs(s["height"] - walk.step_height) > 1e-12:
            notes.append(f"step {n}'s height {s['height']:g} m")
        if abs(s["shift"] - 0.5) > 1e-12:
            notes.append(f"step {n}'s shiftFactor {s['shift']:g}")
        if s["type"] == 1 and any(abs(v) > 1e-12 for v in s["mod"]):
            notes.append(f"step {n}'s supportMod {list(s['mod'])}")
    if abs(steps[2]["period"] - walk.t_step) > 1e-12:
        notes.append(f"the close-up step's {steps[2]['period']:g} s (the walk's is used)")
    if any(abs(v) > 1e-12 for v in steps[2]["pos1"][1:2]):
        notes.append(f"the close-up step's lateral {steps[2]['pos1'][1]:g} m")
    return notes


def _walk_spec(steps: list[dict[str, Any]], kick_foot: Side, walk: WalkFigures) -> WalkKickSpec:
    """The walk-kick format's sequence of the authors' three steps (support, kick, close-up);
    lateral offsets as outward from the foot they move or shift."""
    support, kick, close = steps
    standing: Side = "left" if kick_foot == "right" else "right"
    return WalkKickSpec(
        kind="front" if kick["type"] == 2 else "side",
        support_step=SupportStep(
            period=support["period"],
            ahead=support["pos1"][0],
            out=_outward(standing, support["pos1"][1]),
        ),
        kick_step=KickStep(
            period=kick["period"],
            zmp_shift=ZmpShift(x=kick["mod"][0], y=_outward(standing, kick["mod"][1])),
            swing=Swing(
                height=kick["height"],
                strike_ahead=kick["pos1"][0],
                strike_out=_outward(kick_foot, kick["pos1"][1]),
                land_ahead=kick["pos2"][0],
                land_out=_outward(kick_foot, kick["pos2"][1]),
                strike_phase=walk.walk_kick_ph,
            ),
        ),
        close_step=CloseStep(ahead=close["pos1"][0]),
        alignment=Alignment(),
    )


def walk_kick(key: str, rows: Any, walk: WalkFigures, robot: Robot) -> Kick:
    """The walk-kick file of ``walk.walkKickDef[key]``: a support step (the kick foot standing),
    a kick step (stepType 2 front, 3 side) and a close-up step. :class:`UpennImportError` when
    the entry has another structure (the close-range entries step back first)."""
    where = f"walk.walkKickDef[{key!r}]"
    if not isinstance(rows, list) or len(rows) != 3:
        count = len(rows) if isinstance(rows, list) else 0
        raise UpennImportError(
            f"{where}: {count} steps: the walk-kick format holds a support step, a kick step "
            "and a close-up step (3)"
        )
    steps = [_step(r, f"{where}[{i + 1}]", walk.t_step) for i, r in enumerate(rows)]
    support, kick, close = steps
    if support["type"] != 1 or kick["type"] not in (2, 3) or close["type"] != 1:
        types = ", ".join(f"{s['type']:g}" for s in steps)
        raise UpennImportError(
            f"{where}: step types [{types}]: the format holds [1, 2 or 3, 1] (normal, kick, normal)"
        )
    kick_foot: Side = "right" if kick["support"] == "left" else "left"
    if support["support"] != kick_foot or close["support"] != kick_foot:
        raise UpennImportError(
            f"{where}: the first and last steps must stand on the kick foot ({kick_foot})"
        )
    try:
        spec = _walk_spec(steps, kick_foot, walk)
    except ValidationError as exc:
        raise _refused(where, exc) from None
    notes = _walk_notes(steps, walk)
    return Kick(
        format="kick-designer.kick/3",
        name=kick_name(key, "upenn_walk_"),
        robot=robot.id,
        type="walk_kick",
        kick_foot=kick_foot,
        description=(
            f"Imported from {SOURCE} Config_OP_Walk.lua walk.walkKickDef[{key!r}] (kick-designer "
            f"import upenn): periods, heights, supportMod and foot positions as written, the "
            f"strike at walkKickPh {walk.walk_kick_ph:g}."
            + (f" Not held by the format: {'; '.join(notes)}." if notes else "")
        ),
        elements=[],
        walk=spec,
        beyond_reach="straighten",
        stance_limits="warning",
    )


# ----------------------------------------------------------------------------- the import


def table_entries(config: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(``kick.def``, ``walk.walkKickDef``) of an evaluated configuration, each ``{}`` when the
    file has none."""

    def table(owner: str, key: str) -> dict[str, Any]:
        top = config.get(owner)
        found = top.get(key) if isinstance(top, dict) else None
        if found is None or found == []:
            return {}
        if not isinstance(found, dict):
            raise UpennImportError(f"{owner}.{key}: {excerpt(found)} is not a table by name")
        return found

    return table("kick", "def"), table("walk", "walkKickDef")


def import_tables(
    config: dict[str, Any],
    walk_config: dict[str, Any] | None,
    robot: Robot,
    only: Sequence[str] = (),
    arms: bool = False,
) -> tuple[list[Kick], list[str]]:
    """The kick files of an evaluated configuration (:func:`designer.tools.upenn_lua.read_lua`):
    one stationary kick per ``kick.def`` entry, one walk-kick per ``walk.walkKickDef`` entry of
    the three-step structure, by table key (Lua keeps no order), and why each other walk-kick
    entry was left out (named in ``only``, it is refused instead). ``walk_config`` gives the walk
    figures (default: the file's own ``walk`` table); ``only``: the table keys to import (all
    when empty); ``arms``: the stationary kicks move the arms as BasicKick does (format 4,
    darwin_op only: :data:`AUTHORS_ARM_ZERO_DEG`)."""
    defs, walk_defs = table_entries(config)
    if not defs and not walk_defs:
        raise UpennImportError("neither kick.def nor walk.walkKickDef: nothing to import")
    unknown = [k for k in only if k not in defs and k not in walk_defs]
    if unknown:
        known = ", ".join([*defs, *walk_defs])
        raise UpennImportError(f"--kick {unknown[0]!r}: not in the file (it has {known})")
    source = walk_config if walk_config is not None else config
    walk = walk_figures(source, "walk" if walk_config is None else "--walk's walk")
    kick_table = config.get("kick")
    comp = (kick_table if isinstance(kick_table, dict) else {}).get(
        "hipRollCompensation",
        math.radians(5.0),  # BasicKick's default
    )
    comp = _number(comp, "kick.hipRollCompensation")
    arm_figures = None
    if arms and defs:
        if robot.id != "darwin_op":
            raise UpennImportError(
                f"--arms: the authors' arm angles are mapped to darwin_op's model only (not "
                f"{robot.id}: robots/darwin_op/README.md, Joint map)"
            )
        arm_figures = arms_of(kick_table if isinstance(kick_table, dict) else {})
    kicks = [
        stationary_kick(key, entry, walk, robot, comp, arm_figures)
        for key, entry in sorted(defs.items())
        if not only or key in only
    ]
    skipped = []
    for key, rows in sorted(walk_defs.items()):
        if only and key not in only:
            continue
        try:
            kicks.append(walk_kick(key, rows, walk, robot))
        except UpennImportError as exc:
            if only:
                raise
            skipped.append(exc.message)
    return kicks, skipped


def _refused(where: str, exc: ValidationError) -> UpennImportError:
    """A value the kick format refuses (a duration over 10 s, an angle beyond 180°) as the
    error naming the table entry and the kick file's field."""
    first = pydantic_problems(exc)[0]
    return UpennImportError(f"{where}: in a kick file, {first.path or 'the kick'}: {first.message}")


# ---------------------------------------------------------------- Table I, the authors' way

AUTHORS_KICKS = {"stationary": "kickForwardRight", "walk_kick": "FrontRight"}
"""The authors' table entries Table I plays (the right foot, as the shipped kicks; the preview
kick has no table of theirs: the shipped one plays)."""
KICK_FILE = "Config_OP_Kick.lua"
WALK_FILE = "Config_OP_Walk.lua"


def authors_candidates(folder: str | os.PathLike[str]) -> list[Path]:
    """Where the authors' kick and walk configuration may lie in ``folder``, in pairs: a folder
    holding both files, or their checkout (``Player/Config/Kick/``, ``Player/Config/Walk/``)."""
    base = Path(folder)
    return [
        base / KICK_FILE,
        base / WALK_FILE,
        base / "Player/Config/Kick" / KICK_FILE,
        base / "Player/Config/Walk" / WALK_FILE,
    ]


def authors_files(folder: str | os.PathLike[str]) -> tuple[Path, Path]:
    """(kick, walk) configuration files in ``folder`` (:func:`authors_candidates`, the first
    pair that exists)."""
    base = Path(folder)
    paths = authors_candidates(folder)
    for kick, walk in zip(paths[::2], paths[1::2], strict=True):
        if kick.is_file() and walk.is_file():
            return kick, walk
    raise UpennImportError(
        f"{base}: neither {KICK_FILE} and {WALK_FILE} nor Player/Config/Kick/{KICK_FILE} and "
        f"Player/Config/Walk/{WALK_FILE} (the authors' UPennalizers checkout)"
    )


def authors_kicks(robot: Robot, folder: str | os.PathLike[str]) -> dict[str, Kick]:
    """Table I's kicks the authors' way: their stationary kick and front walk-kick imported
    from ``folder`` (:func:`authors_files`), the shipped preview kick
    (:func:`designer.sim.compare.shipped_kicks`)."""
    kick_file, walk_file = authors_files(folder)
    walk = read_lua(walk_file)
    stationary, _ = import_tables(read_lua(kick_file), walk, robot, [AUTHORS_KICKS["stationary"]])
    walking, _ = import_tables(walk, None, robot, [AUTHORS_KICKS["walk_kick"]])
    return {
        "stationary": stationary[0],
        "walk_kick": walking[0],
        "preview": shipped_kicks(robot)["preview"],
    }
