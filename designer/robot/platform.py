"""Robot platforms: ``robots/<id>/platform.toml`` beside the MuJoCo model ``model.xml``.

A :class:`Robot` holds what depends only on the robot (its pinocchio and MuJoCo models, leg
geometry, joint limits, stance pose) and is cached per folder, so generating a kick never reloads
it.
"""

from __future__ import annotations

import dataclasses
import itertools
import os
import re
import threading
import tomllib
from collections import OrderedDict
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath
from types import MappingProxyType
from typing import Annotated, Literal, TypeVar

import mujoco
import numpy as np
import pinocchio as pin
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from ..cache import readonly
from ..errors import FieldError, PlatformError, SpecValueError, UnknownRobotError
from ..files import FileAccessError, read_regular
from ..frames import FloatArray, IntArray
from ..kick.model import NAME_PATTERN, Pose
from ..kick.playable import WALK_FIELDS
from .joint_map import JointMap, JointMapSpec, resolve_joint_map
from .mjcf_files import check_model_files
from .playing_field import Ball, Surface, load_balls, load_surfaces, pick

REQUIRED_SITES = ("torso", "left_sole", "right_sole", "imu")
NAME_RE = re.compile(NAME_PATTERN)
DEFAULT_ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"

_SPEC = ConfigDict(extra="forbid", frozen=True)
R = TypeVar("R")
MODEL_RULE = (
    "must be a relative path to a file inside the platform folder ('model.xml', 'mjcf/robot.xml'):"
    " no absolute path, no '..', no backslash"
)


class MotorSpec(BaseModel):
    """The servo's DC motor at the platform's supply voltage (``[servo.motor]``), for the
    default servo model (:mod:`designer.robot.servo_line`): figures at the servo's horn, per servo.

    ``armature_kgm2`` the rotor's inertia reflected through the gearbox (rotor inertia x gear
    ratio²), ``frictionloss_nm`` the dry friction at the horn; either, left out, keeps the
    model's joint value. Sources in ``robots/<id>/README.md``."""

    model_config = _SPEC
    supply_v: float = Field(gt=0, description="V")
    stall_torque_nm: float = Field(gt=0, description="N·m at supply_v")
    no_load_speed_rad_s: float = Field(gt=0, description="rad/s at supply_v")
    armature_kgm2: float | None = Field(default=None, ge=0, description="kg·m²")
    frictionloss_nm: float | None = Field(default=None, ge=0, description="N·m")
    armature_range_kgm2: tuple[float, float] | None = Field(
        default=None, description="(low, high) kg·m² when armature_kgm2 is an estimate"
    )
    frictionloss_range_nm: tuple[float, float] | None = Field(
        default=None, description="(low, high) N·m when frictionloss_nm is an estimate"
    )

    @model_validator(mode="after")
    def _ranges(self) -> MotorSpec:
        for name in ("armature", "frictionloss"):
            unit = "kgm2" if name == "armature" else "nm"
            value, bounds = getattr(self, f"{name}_{unit}"), getattr(self, f"{name}_range_{unit}")
            if bounds is None:
                continue
            if value is None or not (0.0 <= bounds[0] <= value <= bounds[1]):
                raise SpecValueError(
                    f"{name}_range_{unit} {list(bounds)}: needs {name}_{unit} set and"
                    f" 0 <= low <= {name}_{unit} ({value}) <= high"
                )
        return self


class ServoSpec(BaseModel):
    model_config = _SPEC
    name: str
    stall_torque_nm: float = Field(gt=0, description="N·m")
    speed_limit_rad_s: float = Field(gt=0, description="no-load speed, rad/s")
    kp: float = Field(gt=0, description="position gain, N·m/rad")
    joint_speed_limits: dict[str, Annotated[float, Field(gt=0)]] = Field(
        default_factory=dict,
        description="rad/s at the joint, where it differs from speed_limit_rad_s (a geared or"
        " another motor)",
    )
    motor: MotorSpec | None = Field(
        default=None,
        description="the DC motor at the supply voltage; absent: stall_torque_nm and"
        " speed_limit_rad_s are taken as the motor line's ends",
    )


class LegsSpec(BaseModel):
    model_config = _SPEC
    ik: Literal["analytic", "numeric"]
    left: list[str] = Field(min_length=6, max_length=6)
    right: list[str] = Field(min_length=6, max_length=6)
    coupled: list[tuple[str, str]] = Field(default_factory=list)


class StanceSpec(BaseModel):
    model_config = _SPEC
    torso: Pose
    left_foot: Pose
    right_foot: Pose
    joints: dict[str, float] = Field(default_factory=dict, description="degrees")


class FootSpec(BaseModel):
    model_config = _SPEC
    polygon: list[tuple[float, float]] = Field(min_length=3, description="left sole outline, m")


class BallSpec(BaseModel):
    """``[ball]``: the platform's ball, a record of ``robots/balls.toml``
    (:mod:`designer.robot.playing_field`)."""

    model_config = _SPEC
    name: str = "spl_street_hockey"


class SurfaceSpec(BaseModel):
    """``[surface]``: the platform's playing surface, a record of ``robots/surfaces.toml``."""

    model_config = _SPEC
    name: str = "spl_turf"


Range = tuple[float, float]


class GainSpec(BaseModel):
    model_config = _SPEC
    alpha: float = Field(ge=0, le=1)
    gain: float
    deadband: float = Field(ge=0)
    max_deg: float = Field(ge=0)


class WalkImuSpec(BaseModel):
    """The walk's gyro feedback (``[walk.imu]``; the authors' ``walk.*ImuParam*``), channels as
    ``{alpha, gain, deadband, max_deg}`` with gains in rad per rad/s and the deadband in rad:
    ``ankle`` and ``knee`` turn the pitch rate, ``ankle_roll`` and ``hip_roll`` the roll rate
    (rad/s, in the support foot's yaw) into offsets of the support leg's joints (of both legs
    in double support, pitch channels only). ``gyro_factor`` records the authors' raw-unit
    conversion (designer/walk/README.md)."""

    model_config = _SPEC
    gyro_factor: float = 1.0
    ankle: GainSpec
    knee: GainSpec
    ankle_roll: GainSpec | None = None
    hip_roll: GainSpec | None = None


class WalkSpec(BaseModel):
    """The analytic-ZMP walk's parameters (``[walk]``; the paper's authors' ``Config_*_Walk``).

    Units in the names: m, deg, s. Step limits and deltas are per step, as the authors give
    them; :attr:`velocity_limits` and :attr:`acceleration_limits` turn them into SI rates.
    ``foot_x_m``: the torso's offset behind the COM point the LIPM moves (the authors' footX:
    the torso site sits ``-foot_x_m`` ahead of it); ``support_x_m``/``support_y_m``: the
    single-support ZMP point from the support sole centre (y toward the body's middle);
    ``stance_limit_*``: the swing foot's pose relative to the support foot (y: the feet's
    separation; yaw: how far the feet may splay, toward the inside turned negative).
    ``support_front_m`` … ``support_side_y_m``: the authors' velocity-based support point
    modulation (BasicWalk ``supportMod``, in the torso's frame, y to the left): walking forward
    faster than ``support_front_from_m`` per step the single-support ZMP point moves
    ``support_front_m`` forward, walking backward ``support_back_m``; sidestepping faster than
    ``support_side_from_m`` per step it moves (``support_side_x_m``, ±``support_side_y_m``) toward
    the side of the motion (the sidestep's modulation wins over the forward one).
    The ``step_*`` limits are optional so platforms without a tuned walk still load; the walk
    refuses them (:meth:`require_limits`).
    """

    model_config = _SPEC
    t_step_s: float = Field(gt=0, le=5, description="step period, s")
    t_zmp_s: float = Field(gt=0, le=5, description="LIPM time constant sqrt(z/g), s")
    ph_single: tuple[float, float] = Field(description="single-support phase (start, end)")
    body_height_m: float = Field(gt=0, description="torso site height while walking, m")
    body_tilt_deg: float = Field(ge=-45, le=45, description="torso pitch while walking, deg")
    foot_x_m: float = Field(default=0.0, ge=-0.5, le=0.5)
    foot_y_m: float = Field(gt=0, description="sole centre from the walk's mid line, m")
    support_x_m: float = Field(default=0.0, ge=-0.5, le=0.5)
    support_y_m: float = Field(default=0.0, ge=-0.5, le=0.5)
    step_height_m: float = Field(gt=0, le=1, description="swing foot lift at mid-swing, m")
    hip_roll_compensation_deg: float = Field(default=0.0, ge=0, le=20)
    support_front_m: float = Field(default=0.0, ge=-0.1, le=0.1, description="ZMP x, fast fwd")
    support_back_m: float = Field(default=0.0, ge=-0.1, le=0.1, description="ZMP x, backward")
    support_side_x_m: float = Field(default=0.0, ge=-0.1, le=0.1, description="ZMP x, sidestep")
    support_side_y_m: float = Field(default=0.0, ge=-0.1, le=0.1, description="ZMP y, sidestep")
    support_front_from_m: float = Field(default=0.06, ge=0, description="m per step")
    support_side_from_m: float = Field(default=0.015, ge=0, description="m per step")
    step_limit_x_m: Range | None = Field(default=None, description="m per step (back, fwd)")
    step_limit_y_m: Range | None = Field(default=None, description="m per step (right, left)")
    step_limit_yaw_deg: Range | None = Field(default=None, description="deg per step")
    step_delta_x_m: float | None = Field(default=None, gt=0, description="m per step per step")
    step_delta_y_m: float | None = Field(default=None, gt=0, description="m per step per step")
    step_delta_yaw_deg: float | None = Field(default=None, gt=0, description="deg/step/step")
    stance_limit_x_m: Range = (-0.10, 0.10)
    stance_limit_y_m: Range = (0.07, 0.20)
    stance_limit_yaw_deg: Range = (0.0, 30.0)
    imu: WalkImuSpec | None = Field(default=None, description="gyro feedback; None: open loop")

    @model_validator(mode="after")
    def _ordered(self) -> WalkSpec:
        ph1, ph2 = self.ph_single
        if not 0.0 < ph1 < ph2 < 1.0:
            raise SpecValueError(f"ph_single {list(self.ph_single)}: needs 0 < start < end < 1")
        for name in ("step_limit_x_m", "step_limit_y_m", "step_limit_yaw_deg"):
            r = getattr(self, name)
            if r is not None and not r[0] <= 0.0 <= r[1]:
                raise SpecValueError(f"{name} {list(r)}: needs low <= 0 <= high")
        for name in ("stance_limit_x_m", "stance_limit_y_m", "stance_limit_yaw_deg"):
            r = getattr(self, name)
            if not r[0] <= r[1]:
                raise SpecValueError(f"{name} {list(r)}: needs low <= high")
        return self

    def require_limits(self, where: str = "walk") -> None:
        """Raise :class:`PlatformError` naming the first missing velocity limit or delta."""
        for name in WALK_FIELDS:
            if getattr(self, name) is None:
                raise PlatformError(
                    f"{where}.{name}: not set: the walk needs the platform's velocity limits and"
                    " accelerations (per step)"
                )

    @property
    def velocity_limits(self) -> tuple[FloatArray, FloatArray]:
        """(lowest, highest) walk velocity (vx m/s, vy m/s, vyaw rad/s): step limits / t_step,
        the turn also at most half the feet's yaw splay limit a step (|vyaw| ≤
        ``stance_limit_yaw_deg[1]`` / 2 / t_step). Turning, the leading foot lands turned by
        two steps' turn against the support foot and the step planner (as the authors' walk)
        clamps that to the splay limit: a faster command turns no faster (darwin_op's velLimitA
        of 0.4 rad a step would be 1.6 rad/s, its 30° splay allows 1.05)."""
        self.require_limits()
        assert self.step_limit_x_m and self.step_limit_y_m and self.step_limit_yaw_deg
        turn = np.radians(self.stance_limit_yaw_deg[1]) / 2.0
        yaw_lo, yaw_hi = np.radians(self.step_limit_yaw_deg)
        lo = np.array([self.step_limit_x_m[0], self.step_limit_y_m[0], max(yaw_lo, -turn)])
        hi = np.array([self.step_limit_x_m[1], self.step_limit_y_m[1], min(yaw_hi, turn)])
        return lo / self.t_step_s, hi / self.t_step_s

    @property
    def acceleration_limits(self) -> FloatArray:
        """Largest change of velocity (m/s², m/s², rad/s²): step deltas / t_step²."""
        self.require_limits()
        assert self.step_delta_x_m and self.step_delta_y_m and self.step_delta_yaw_deg
        d = np.array(
            [self.step_delta_x_m, self.step_delta_y_m, np.radians(self.step_delta_yaw_deg)]
        )
        return d / self.t_step_s**2


class StabilizerSpec(BaseModel):
    """Kick IMU feedback, channels as ``{alpha, gain, deadband, max_deg}``.

    Gyro channels (the paper's authors' BasicKick): ``ankle`` and ``knee`` turn the pitch rate,
    ``ankle_roll`` and ``hip_roll`` the roll rate (rad/s) into offsets of the support leg's
    joints (rad per rad/s). Tilt channels: ``tilt_pitch`` and ``tilt_roll`` turn the estimated
    torso tilt error (rad) into a rotation of the body about the support ankle (rad/rad), i.e.
    the torso's position and angle. ``tilt_time_constant_s`` is the tilt estimator's
    gyro/accelerometer crossover. ``gyro_factor`` records the authors' raw-unit conversion.
    """

    model_config = ConfigDict(extra="allow", frozen=True)
    gyro_factor: float = 1.0
    ankle: GainSpec
    knee: GainSpec
    ankle_roll: GainSpec | None = None
    hip_roll: GainSpec | None = None
    swing_hip_roll: GainSpec | None = None
    tilt_pitch: GainSpec | None = None
    tilt_roll: GainSpec | None = None
    tilt_time_constant_s: float = Field(default=0.5, gt=0)


class PlatformSpec(BaseModel):
    """The contents of ``platform.toml`` (units: m, deg, s, kg)."""

    model_config = _SPEC
    id: str = Field(pattern=NAME_PATTERN)
    name: str
    size_class: Literal["kid", "teen", "adult", "spl"]
    model: str = Field(
        default="model.xml",
        description="the MJCF file, a relative path inside the platform folder (no absolute"
        " path, no '..')",
    )
    control_rate_hz: float = Field(gt=0, le=2000)
    com_margin_m: float = Field(ge=0)
    fall_height_m: float = Field(gt=0)
    servo: ServoSpec
    legs: LegsSpec
    stance: StanceSpec
    foot: FootSpec
    ball: BallSpec = BallSpec()
    surface: SurfaceSpec = SurfaceSpec()
    walk: WalkSpec
    stabilizer: StabilizerSpec
    joint_map: JointMapSpec | None = Field(
        default=None,
        description="the robot's own joint names, signs, zeros and servo units"
        " (designer/robot/joint_map.py); absent: exports in model units only",
    )

    @field_validator("model")
    @classmethod
    def _inside(cls, value: str) -> str:
        parts = PurePosixPath(value).parts
        if (
            not value
            or PurePosixPath(value).is_absolute()
            or os.path.isabs(value)
            or "\\" in value
            or ".." in parts
        ):
            raise SpecValueError(MODEL_RULE)
        return value


_SERIALS = itertools.count(1)  # Robot.serial: never reused, unlike id()

FileState = tuple[int, ...]
RobotKey = tuple[str, str, FileState, int]


@dataclass(frozen=True, eq=False)
class Robot:
    """A loaded platform: spec, models and everything derived from them.

    ``joint_names`` lists the actuated joints in ``model.xml`` order; ``q_stance`` holds their
    stance angles (rad), ``lower``/``upper`` their limits (rad), ``speed_limits`` their servos'
    no-load speeds at the joint (rad/s). ``leg_index[side]`` gives the
    columns of a leg's six joints (hip yaw, roll, pitch, knee, ankle pitch, roll order as listed
    in the platform) in that joint order. ``files_state`` is the state of ``platform.toml`` and
    the model file it was read from (:func:`file_state`). ``joint_map`` maps the joints to the
    robot's own names and servo units (:mod:`designer.robot.joint_map`), None without
    ``[joint_map]``.

    A robot is shared between threads: its arrays are read-only and ``leg_index`` is a read-only
    mapping; ``mj_model`` and ``pin_model`` cannot be frozen, so never change them (copy the
    MuJoCo model, give pinocchio its own ``createData()``). Robots compare (and hash) by
    identity; :attr:`key` identifies one in caches.
    """

    spec: PlatformSpec
    folder: Path
    mj_model: mujoco.MjModel = field(repr=False)
    pin_model: pin.Model = field(repr=False)
    joint_names: tuple[str, ...]
    lower: FloatArray = field(repr=False)
    upper: FloatArray = field(repr=False)
    speed_limits: FloatArray = field(repr=False)
    q_stance: FloatArray = field(repr=False)
    leg_index: Mapping[str, IntArray] = field(repr=False)
    pin_q_index: IntArray = field(repr=False)
    mass: float
    leg_length: float
    ball: Ball
    surface: Surface
    files_state: FileState = ()
    joint_map: JointMap | None = field(default=None, repr=False)
    serial: int = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("lower", "upper", "speed_limits", "q_stance", "pin_q_index"):
            readonly(getattr(self, name))
        for index in self.leg_index.values():
            readonly(index)
        object.__setattr__(self, "leg_index", MappingProxyType(dict(self.leg_index)))
        object.__setattr__(self, "serial", next(_SERIALS))

    @property
    def key(self) -> RobotKey:
        """The robot's identity for caches of what is derived from it: platform id, folder,
        files' state and :attr:`serial` (unique to this object, so a copy made with
        :func:`dataclasses.replace` is another robot)."""
        return (self.spec.id, str(self.folder), self.files_state, self.serial)

    @property
    def id(self) -> str:
        return self.spec.id

    def on_field(self, ball: Ball | None = None, surface: Surface | None = None) -> Robot:
        """This robot with another ball or surface (None: its own): the same robot otherwise,
        one object per (robot, ball, surface), so caches keyed by :attr:`key` keep it."""
        ball, surface = ball or self.ball, surface or self.surface
        if ball == self.ball and surface == self.surface:
            return self
        key = (self.key, ball, surface)
        with _CACHE_LOCK:
            found = _ON_FIELD.get(key)
            if found is None:
                found = dataclasses.replace(self, ball=ball, surface=surface)
                _ON_FIELD[key] = found
                while len(_ON_FIELD) > ON_FIELD_CACHE_SIZE:
                    _ON_FIELD.popitem(last=False)
            return found

    def field_named(self, ball: str | None = None, surface: str | None = None) -> Robot:
        """:meth:`on_field` by record names (``robots/balls.toml``, ``robots/surfaces.toml`` of
        the robot's platforms folder); :class:`designer.errors.FieldError` naming ``ball`` or
        ``surface`` for an unknown name."""
        root = self.folder.parent
        b = pick(load_balls(root), ball, "ball") if ball is not None else None
        s = pick(load_surfaces(root), surface, "surface") if surface is not None else None
        return self.on_field(b, s)

    @property
    def model_path(self) -> Path:
        return self.folder / self.spec.model

    def model_spec(self) -> mujoco.MjSpec:
        """A fresh :class:`mujoco.MjSpec` of the platform's model, its files checked first
        (:func:`designer.robot.mjcf_files.check_model_files`: a file swapped for a FIFO or a link
        out of the folder since the robot was loaded is refused, :class:`PlatformError`)."""
        check_model_files(self.folder, self.spec.model, self.folder.name)
        return mujoco.MjSpec.from_file(str(self.model_path))

    @property
    def free_joints(self) -> tuple[str, ...]:
        """The joints the leg IK does not drive (arms, head), in ``model.xml`` order: those a
        kick's ``joint_targets`` set (format 4)."""
        legs = set(self.spec.legs.left) | set(self.spec.legs.right)
        return tuple(n for n in self.joint_names if n not in legs)

    @property
    def control_rate(self) -> float:
        return self.spec.control_rate_hz

    def stance_pose(self, body: str) -> Pose:
        return getattr(self.spec.stance, body)

    def foot_polygon(self, side: str) -> FloatArray:
        """Sole outline (k, 2) in the ``side`` sole frame, metres."""
        poly = np.asarray(self.spec.foot.polygon, dtype=float)
        if side == "right":
            poly = poly[::-1] * np.array([1.0, -1.0])
        return poly

    def foot_centre(self, side: str) -> FloatArray:
        """The centre (area centroid, (2,) m) of the ``side`` sole outline in its sole frame:
        where a support point on the sole lies farthest from every edge of a box-like foot
        (darwin_op's: 9.5 mm outboard of the ankle, ROBOTIS' foot)."""
        p = self.foot_polygon(side)
        x, y = p[:, 0], p[:, 1]
        cross = x * np.roll(y, -1) - np.roll(x, -1) * y
        area = 0.5 * float(cross.sum())
        cx = float(((x + np.roll(x, -1)) * cross).sum()) / (6.0 * area)
        cy = float(((y + np.roll(y, -1)) * cross).sum()) / (6.0 * area)
        return np.array([cx, cy])

    def pin_configuration(self, base: FloatArray, q: FloatArray) -> FloatArray:
        """Pinocchio configurations (n, nq) from base poses (n, 7: xyz, xyzw) and joints (n, nj)."""
        n = q.shape[0]
        out = np.zeros((n, self.pin_model.nq))
        out[:, :7] = base
        out[:, self.pin_q_index] = q
        return out


def _format_validation(error: ValidationError, where: str) -> str:
    lines = []
    for item in error.errors(include_url=False):
        loc = ".".join(str(k) for k in item["loc"])
        got = item.get("input")
        if loc == "model" and isinstance(got, str):
            lines.append(f"{where}: model: {got[:200]!r} breaks the rule: {MODEL_RULE}")
            continue
        if loc.startswith("joint_map.") and isinstance(got, str | int | float | bool):
            # the joint map's rules name the value that broke them
            lines.append(f"{where}: {loc}: {str(got)[:80]!r} breaks the rule: {item['msg']}")
            continue
        lines.append(f"{where}: {loc}: {item['msg']}")
    return "\n".join(lines)


MAX_PLATFORM_BYTES = 1024 * 1024
"""Size limit of ``platform.toml`` (bytes)."""


def _shown(folder: Path, name: str = "") -> str:
    """A platform file as messages name it: relative to the platforms folder (``op3/model.xml``),
    never the absolute path."""
    return f"{folder.name}/{name}" if name else folder.name


def _read_spec(folder: Path) -> PlatformSpec:
    path = folder / "platform.toml"
    where = _shown(folder, "platform.toml")
    try:
        raw = read_regular(path, limit=MAX_PLATFORM_BYTES, display=where).data
    except FileAccessError as exc:
        if exc.missing:
            raise PlatformError(f"{_shown(folder)}: no platform.toml") from None
        raise PlatformError(str(exc)) from None
    try:
        data = tomllib.loads(raw.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise PlatformError(f"{where}: not UTF-8 text: byte {exc.start} is invalid") from None
    except tomllib.TOMLDecodeError as exc:
        raise PlatformError(f"{where}: {exc}") from None
    except RecursionError:
        raise PlatformError(f"{where}: nested too deeply") from None
    try:
        spec = PlatformSpec.model_validate(data)
    except ValidationError as exc:
        raise PlatformError(_format_validation(exc, where)) from None
    if spec.id != folder.name:
        raise PlatformError(f"{where}: id {spec.id!r} differs from its folder name {folder.name!r}")
    return spec


def _load_models(folder: Path, spec: PlatformSpec) -> tuple[mujoco.MjModel, pin.Model]:
    """The platform's MJCF model as MuJoCo and pinocchio load it; a :class:`PlatformError`
    naming the file (relative to the platforms folder) when either refuses it."""
    model_path = folder / spec.model
    check_model_files(folder, spec.model, folder.name)  # a FIFO would block the loaders
    try:
        mj_model = mujoco.MjModel.from_xml_path(str(model_path))
        pin_model = pin.buildModelFromMJCF(str(model_path))
    except (ValueError, RuntimeError, OSError) as exc:
        text = str(exc).replace(str(folder.parent) + os.sep, "")
        raise PlatformError(f"{_shown(folder, spec.model)}: {text}") from None
    return mj_model, pin_model


def _model_joints(mj_model: mujoco.MjModel, shown_model: str) -> tuple[str, ...]:
    """The model's hinge joints after the root's free joint, in model order, once the model
    keeps the rules (a free ``torso`` root, the required sites, hinges only, one position
    actuator per joint named after it); else a :class:`PlatformError` naming the rule."""
    if mj_model.njnt < 1 or mj_model.jnt_type[0] != mujoco.mjtJoint.mjJNT_FREE:
        raise PlatformError(f"{shown_model}: the root body must carry a free joint")
    if mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_BODY, mj_model.jnt_bodyid[0]) != "torso":
        raise PlatformError(f"{shown_model}: the free joint's body must be named 'torso'")
    for site in REQUIRED_SITES:
        if mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_SITE, site) < 0:
            raise PlatformError(f"{shown_model}: missing site {site!r}")
    joint_names = tuple(
        mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(1, mj_model.njnt)
    )
    for j in range(1, mj_model.njnt):
        if mj_model.jnt_type[j] != mujoco.mjtJoint.mjJNT_HINGE:
            raise PlatformError(f"{shown_model}: joint {joint_names[j - 1]!r} is not a hinge")
    actuated = {
        mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.actuator_trnid[a, 0])
        for a in range(mj_model.nu)
    }
    for a in range(mj_model.nu):
        name = mujoco.mj_id2name(mj_model, mujoco.mjtObj.mjOBJ_ACTUATOR, a)
        target = mujoco.mj_id2name(
            mj_model, mujoco.mjtObj.mjOBJ_JOINT, mj_model.actuator_trnid[a, 0]
        )
        if name != target:
            raise PlatformError(f"{shown_model}: actuator {name!r} must be named after its joint")
    missing = [j for j in joint_names if j not in actuated]
    if missing:
        raise PlatformError(f"{shown_model}: joints without a position actuator: {missing}")
    return joint_names


def _check_spec_joints(spec: PlatformSpec, index: dict[str, int], where: str) -> None:
    """A :class:`PlatformError` for a joint that ``platform.toml`` names (legs, servo speed
    limits, coupled pairs, stance) and the model lacks, or a stance joint that is a leg's."""
    for side in ("left", "right"):
        for name in getattr(spec.legs, side):
            if name not in index:
                raise PlatformError(f"{where}: legs.{side}: no joint {name!r} in {spec.model}")
    for name in spec.servo.joint_speed_limits:
        if name not in index:
            raise PlatformError(
                f"{where}: servo.joint_speed_limits: no joint {name!r} in {spec.model}"
            )
    for pair in spec.legs.coupled:
        for name in pair:
            if name not in index:
                raise PlatformError(f"{where}: legs.coupled: no joint {name!r} in {spec.model}")
    leg_joints = set(spec.legs.left) | set(spec.legs.right)
    for name in spec.stance.joints:
        if name not in index:
            raise PlatformError(f"{where}: stance.joints: no joint {name!r} in {spec.model}")
        if name in leg_joints:
            raise PlatformError(f"{where}: stance.joints: {name!r} is a leg joint (set by IK)")


def _check_foot_polygon(spec: PlatformSpec, where: str) -> None:
    """A :class:`PlatformError` unless the foot polygon (sole frame, m) runs counter-clockwise
    (a positive shoelace area)."""
    poly = np.asarray(spec.foot.polygon, dtype=float)
    area = 0.5 * float(
        np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    )
    if area <= 0:
        raise PlatformError(f"{where}: foot.polygon must run counter-clockwise (x forward, y left)")


def _joint_limits(mj_model: mujoco.MjModel) -> tuple[FloatArray, FloatArray]:
    """(lower, upper) of the hinge joints (rad), ±π for an unlimited joint."""
    lower = mj_model.jnt_range[1:, 0].copy()
    upper = mj_model.jnt_range[1:, 1].copy()
    limited = mj_model.jnt_limited[1:].astype(bool)
    lower[~limited] = -np.pi
    upper[~limited] = np.pi
    return lower, upper


def _pin_index(pin_model: pin.Model, joint_names: tuple[str, ...], shown_model: str) -> list[int]:
    """Each joint's index in pinocchio's configuration vector, in ``joint_names``' order."""
    pin_index = []
    for name in joint_names:
        if not pin_model.existJointName(name):
            raise PlatformError(f"{shown_model}: pinocchio does not see joint {name!r}")
        pin_index.append(pin_model.joints[pin_model.getJointId(name)].idx_q)
    return pin_index


def _build(folder: Path, files_state: FileState = ()) -> Robot:
    spec = _read_spec(folder)
    shown_model = _shown(folder, spec.model)
    mj_model, pin_model = _load_models(folder, spec)
    where = _shown(folder, "platform.toml")
    joint_names = _model_joints(mj_model, shown_model)
    index = {name: i for i, name in enumerate(joint_names)}
    _check_spec_joints(spec, index, where)
    _check_foot_polygon(spec, where)

    lower, upper = _joint_limits(mj_model)
    speed_limits = np.full(len(joint_names), spec.servo.speed_limit_rad_s)
    for name, limit in spec.servo.joint_speed_limits.items():
        speed_limits[index[name]] = limit
    q_stance = np.zeros(len(joint_names))
    for name, deg in spec.stance.joints.items():
        q_stance[index[name]] = np.radians(deg)
    pin_index = _pin_index(pin_model, joint_names, shown_model)

    leg_length = _leg_length(mj_model, spec)
    joint_map = (
        None if spec.joint_map is None else resolve_joint_map(spec.joint_map, joint_names, where)
    )
    ball = _record(load_balls, folder, spec.ball.name, "ball")
    surface = _record(load_surfaces, folder, spec.surface.name, "surface")
    return Robot(
        spec=spec,
        folder=folder,
        mj_model=mj_model,
        pin_model=pin_model,
        joint_names=joint_names,
        lower=lower,
        upper=upper,
        speed_limits=speed_limits,
        q_stance=q_stance,
        leg_index={
            side: np.array([index[n] for n in getattr(spec.legs, side)])
            for side in ("left", "right")
        },
        pin_q_index=np.array(pin_index),
        mass=float(sum(pin_model.inertias[i].mass for i in range(pin_model.njoints))),
        leg_length=leg_length,
        ball=ball,
        surface=surface,
        files_state=files_state,
        joint_map=joint_map,
    )


def _record(load: Callable[[Path], dict[str, R]], folder: Path, name: str, table: str) -> R:
    """The record ``name`` of ``[table] name`` in ``folder``'s platform.toml;
    :class:`PlatformError` naming the file and field when there is none."""
    try:
        return pick(load(folder.parent), name, table)
    except FieldError as exc:
        raise PlatformError(f"{_shown(folder, 'platform.toml')}: {table}.name: {exc}") from None


def _leg_length(mj_model: mujoco.MjModel, spec: PlatformSpec) -> float:
    """Hip-pitch-to-sole distance of the straight left leg (m), from the model at q = 0."""
    data = mujoco.MjData(mj_model)
    mujoco.mj_kinematics(mj_model, data)
    hip = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_JOINT, spec.legs.left[2])
    sole = mujoco.mj_name2id(mj_model, mujoco.mjtObj.mjOBJ_SITE, "left_sole")
    return float(np.linalg.norm(data.site_xpos[sole] - data.xanchor[hip]))


def robots_dir(path: str | os.PathLike[str] | None = None) -> Path:
    """The platforms folder: ``path``, else ``$KICK_DESIGNER_ROBOTS``, else the shipped one."""
    if path is not None:
        return Path(path)
    env = os.environ.get("KICK_DESIGNER_ROBOTS")
    return Path(env) if env else DEFAULT_ROBOTS_DIR


def list_robots(path: str | os.PathLike[str] | None = None) -> list[str]:
    """Ids of the platform folders (those holding a ``platform.toml``), sorted."""
    root = robots_dir(path)
    if not root.is_dir():
        return []
    try:
        entries = list(root.iterdir())
    except OSError:
        return []
    return sorted(
        p.name for p in entries if NAME_RE.match(p.name) and (p / "platform.toml").is_file()
    )


ROBOT_CACHE_SIZE = 16
"""Platform folders whose loaded robot is kept (least recently used first out)."""

_CACHE: OrderedDict[Path, Robot] = OrderedDict()
_CACHE_LOCK = threading.Lock()
ON_FIELD_CACHE_SIZE = 32
"""Robots on another ball or surface (:meth:`Robot.on_field`) that are kept."""
_ON_FIELD: OrderedDict[tuple[object, ...], Robot] = OrderedDict()


def file_state(folder: Path, model: str) -> FileState:
    """(modification time ns, size, inode) of ``platform.toml`` and ``model`` in ``folder``:
    changes whenever either file is edited or replaced; ``()`` when one cannot be read."""
    try:
        out: list[int] = []
        for name in ("platform.toml", model):
            st = (folder / name).stat()
            out += [st.st_mtime_ns, st.st_size, st.st_ino]
        return tuple(out)
    except OSError:
        return ()


def _model_name(folder: Path) -> str:
    try:
        return _read_spec(folder).model
    except PlatformError:
        return "model.xml"


def load_robot(robot_id: str, robots: str | os.PathLike[str] | None = None) -> Robot:
    """Load platform ``robot_id`` from ``robots`` (:func:`robots_dir`), cached per file state.

    A cached platform is reused while its ``platform.toml`` and model file are unchanged
    (:func:`file_state`); the last ``ROBOT_CACHE_SIZE`` folders are kept.
    """
    root = robots_dir(robots)
    folder = (root / robot_id).resolve()
    if not NAME_RE.match(robot_id) or not (folder / "platform.toml").is_file():
        raise UnknownRobotError(robot_id, list_robots(root))
    with _CACHE_LOCK:
        cached = _CACHE.get(folder)
        if cached is not None and cached.files_state == file_state(folder, cached.spec.model):
            _CACHE.move_to_end(folder)
            return cached
        # the state is read before the files: an edit during the build is seen next time
        robot = _build(folder, file_state(folder, _model_name(folder)))
        _CACHE[folder] = robot
        _CACHE.move_to_end(folder)
        while len(_CACHE) > ROBOT_CACHE_SIZE:
            _CACHE.popitem(last=False)
        return robot
