"""Joint maps: the model's joint angles in a robot's own joint names, signs, zeros and servo
units (``[joint_map]`` in ``platform.toml``; sources in ``robots/<id>/README.md``).

A model angle ``q`` (rad, in the model's conventions: zero at the straight pose, MJCF axes +x
roll, +y pitch, +z yaw) is, on the robot, the angle::

    a = sign · q + offset                                   (rad, the robot's own convention)

sent to its servo in radians (``units = "rad"``), degrees (``"deg"``) or position ticks
(``"ticks"``)::

    ticks = round(tick_centre + a · ticks_per_turn / 2π),   tick_min ≤ ticks ≤ tick_max

(DARwIn-OP's Dynamixel MX-28, protocol 1.0: 4096 ticks a turn, 0.088° each, 2048 at the
centre). :meth:`JointMap.to_model` maps robot values back: exactly for radians and degrees, to
half a tick (:attr:`JointMap.resolution_rad`) for ticks.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..cache import readonly
from ..errors import FieldError, PlatformError
from ..frames import FloatArray

ROBOT_JOINT_NAME = r"^[A-Za-z][A-Za-z0-9_]{0,63}$"
"""A robot's own joint name: a letter, then letters, digits or underscores (64 at most)."""

Units = Literal["rad", "deg", "ticks"]
UNITS: tuple[Units, ...] = ("rad", "deg", "ticks")
_TICK_FIELDS = ("ticks_per_turn", "tick_centre", "tick_min", "tick_max")
_SPEC = ConfigDict(extra="forbid", frozen=True)


class JointMapError(FieldError):
    """A trajectory that the robot's joint map cannot express (no map, or a servo value out of
    its range); ``field`` names what to change."""


class JointMapSpecError(PlatformError, ValueError):
    """A ``[joint_map]`` value against its rule (raised inside validation, which names the
    table and field)."""


class JointEntrySpec(BaseModel):
    """One model joint on the robot: ``[joint_map.joints]``, ``model_name = {name, id, sign,
    offset_deg}``."""

    model_config = _SPEC
    name: str = Field(pattern=ROBOT_JOINT_NAME, description="the robot's own joint name")
    id: int | None = Field(default=None, ge=0, le=253, description="servo bus id")
    sign: Literal[-1, 1] = Field(default=1, description="robot angle = sign·q + offset")
    offset_deg: float = Field(
        default=0.0, ge=-360.0, le=360.0, description="robot angle at the model's q = 0, deg"
    )


class JointMapSpec(BaseModel):
    """``[joint_map]``: the units the robot's servos take, and one entry per model joint."""

    model_config = _SPEC
    units: Units = Field(description="rad, deg, or ticks (servo position units)")
    servo: str = Field(default="", max_length=200, description="what the units are, in words")
    ticks_per_turn: int | None = Field(default=None, ge=2, le=1 << 24)
    tick_centre: int | None = Field(default=None, description="ticks at the robot's angle 0")
    tick_min: int | None = None
    tick_max: int | None = None
    joints: dict[str, JointEntrySpec] = Field(min_length=1)

    @model_validator(mode="after")
    def _tick_fields(self) -> JointMapSpec:
        given = [f for f in _TICK_FIELDS if getattr(self, f) is not None]
        if self.units == "ticks":
            missing = [f for f in _TICK_FIELDS if f not in given]
            if missing:
                raise JointMapSpecError(f"units 'ticks' needs {', '.join(missing)}")
            assert self.tick_min is not None and self.tick_max is not None
            if not self.tick_min <= (self.tick_centre or 0) <= self.tick_max:
                raise JointMapSpecError(
                    f"tick_centre {self.tick_centre}: must be within tick_min {self.tick_min}"
                    f" and tick_max {self.tick_max}"
                )
        elif given:
            raise JointMapSpecError(
                f"{', '.join(given)}: only for units 'ticks', not {self.units!r}"
            )
        return self


@dataclass(frozen=True, eq=False)
class JointMap:
    """A platform's joint map resolved against its model: one column per model joint, in
    ``model.xml`` order (``model_names``). ``names`` the robot's own names, ``ids`` the servo
    ids (None where not given), ``sign`` (±1) and ``offset`` (rad) per joint; ``units`` and the
    tick figures of :class:`JointMapSpec`. Arrays are read-only."""

    model_names: tuple[str, ...]
    names: tuple[str, ...]
    ids: tuple[int | None, ...]
    sign: FloatArray
    offset: FloatArray
    units: Units
    servo: str = ""
    ticks_per_turn: int | None = None
    tick_centre: int | None = None
    tick_min: int | None = None
    tick_max: int | None = None

    def __post_init__(self) -> None:
        readonly(self.sign)
        readonly(self.offset)

    @property
    def resolution_rad(self) -> float:
        """The largest error of a round trip through the robot's units (rad): half a tick for
        ticks, 0 for radians and degrees (floating-point rounding aside)."""
        if self.units == "ticks":
            assert self.ticks_per_turn is not None
            return float(np.pi / self.ticks_per_turn)
        return 0.0

    def robot_angles(self, q: ArrayLike) -> FloatArray:
        """The robot's own joint angles (rad) of model angles ``q`` (..., joints)."""
        return np.asarray(q, dtype=float) * self.sign + self.offset

    def robot_rates(self, qd: ArrayLike) -> FloatArray:
        """The robot's joint velocities (rad/s) of model joint velocities ``qd``."""
        return np.asarray(qd, dtype=float) * self.sign

    def to_robot(self, q: ArrayLike, t: ArrayLike | None = None) -> NDArray[Any]:
        """Model angles ``q`` (n, joints), rad, in the robot's units: float radians or degrees,
        or integer ticks (int64). :class:`JointMapError` for a tick beyond
        ``[tick_min, tick_max]`` (naming the joint, the sample and its time ``t``, s)."""
        a = self.robot_angles(q)
        if self.units == "rad":
            return a
        if self.units == "deg":
            return np.degrees(a)
        assert self.ticks_per_turn is not None and self.tick_centre is not None
        assert self.tick_min is not None and self.tick_max is not None
        ticks = np.rint(self.tick_centre + a * (self.ticks_per_turn / (2 * np.pi)))
        bad = (ticks < self.tick_min) | (ticks > self.tick_max)
        if bad.any():
            row, col = (int(i) for i in np.argwhere(np.atleast_2d(bad))[0])
            value = float(np.atleast_2d(ticks)[row, col])
            when = f" (t = {float(np.asarray(t)[row]):.3f} s)" if t is not None else ""
            raise JointMapError(
                "units",
                f"{self.model_names[col]} ({self.names[col]}) at sample {row}{when} needs "
                f"{value:.0f} ticks: the servo takes {self.tick_min}..{self.tick_max}"
                " (export in model units, or change the kick)",
            )
        return ticks.astype(np.int64)

    def to_model(self, values: ArrayLike) -> FloatArray:
        """Robot values (n, joints) in :attr:`units` back to model angles, rad."""
        v = np.asarray(values, dtype=float)
        if self.units == "deg":
            v = np.radians(v)
        elif self.units == "ticks":
            assert self.ticks_per_turn is not None and self.tick_centre is not None
            v = (v - self.tick_centre) * (2 * np.pi / self.ticks_per_turn)
        return (v - self.offset) * self.sign

    def describe(self) -> dict[str, Any]:
        """The map as exports record it (JSON-ready): enough to map an export back."""
        doc: dict[str, Any] = {
            "units": self.units,
            "servo": self.servo,
            "model_joint_names": list(self.model_names),
            "sign": [int(s) for s in self.sign],
            "offset_rad": [round(float(o), 12) for o in self.offset],
            "servo_ids": list(self.ids),
        }
        if self.units == "ticks":
            doc |= {f: getattr(self, f) for f in _TICK_FIELDS}
        return doc


def resolve_joint_map(spec: JointMapSpec, joint_names: tuple[str, ...], where: str) -> JointMap:
    """``spec`` against the model's joints (``model.xml`` order): every joint mapped exactly
    once, robot names and servo ids unique; else :class:`designer.errors.PlatformError` naming
    ``where`` (the platform file), the field and the values."""
    known = set(joint_names)
    unknown = [n for n in spec.joints if n not in known]
    if unknown:
        raise PlatformError(f"{where}: joint_map.joints: no joint {unknown[0]!r} in the model")
    missing = [n for n in joint_names if n not in spec.joints]
    if missing:
        raise PlatformError(
            f"{where}: joint_map.joints: every model joint needs an entry; missing: "
            + ", ".join(missing)
        )
    entries = [spec.joints[n] for n in joint_names]
    seen: dict[str, str] = {}
    seen_ids: dict[int, str] = {}
    for model_name, e in zip(joint_names, entries, strict=True):
        if e.name in seen:
            raise PlatformError(
                f"{where}: joint_map.joints.{model_name}.name: {e.name!r} is also"
                f" {seen[e.name]}'s: each robot joint name once"
            )
        seen[e.name] = model_name
        if e.id is not None:
            if e.id in seen_ids:
                raise PlatformError(
                    f"{where}: joint_map.joints.{model_name}.id: {e.id} is also"
                    f" {seen_ids[e.id]}'s: each servo id once"
                )
            seen_ids[e.id] = model_name
    return JointMap(
        model_names=tuple(joint_names),
        names=tuple(e.name for e in entries),
        ids=tuple(e.id for e in entries),
        sign=np.array([float(e.sign) for e in entries]),
        offset=np.radians([e.offset_deg for e in entries]),
        units=spec.units,
        servo=spec.servo,
        ticks_per_turn=spec.ticks_per_turn,
        tick_centre=spec.tick_centre,
        tick_min=spec.tick_min,
        tick_max=spec.tick_max,
    )
