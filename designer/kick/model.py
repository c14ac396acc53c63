"""A kick's base types: the 6D pose of a foot or the torso (:class:`Pose`, metres and degrees in
the stance frame, see :mod:`designer.frames`) and the rule for robot ids and kick names
(:data:`NAME_PATTERN`)."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

NAME_PATTERN = r"^[a-z0-9][a-z0-9_\-]{0,63}$"
"""Robot ids and kick names: lower-case ASCII letters, digits, ``_`` and ``-``, 1 to 64
characters, starting with a letter or digit."""
POSE_FIELDS = ("x", "y", "z", "roll", "pitch", "yaw")
"""The fields of a :class:`Pose`, in order (metres, then degrees)."""

Metres = Annotated[float, Field(ge=-5.0, le=5.0)]
Degrees = Annotated[float, Field(ge=-180.0, le=180.0)]

STRICT = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)
"""The configuration of every model of a kick file: unknown fields, coercion, NaN and
infinity refused; instances frozen."""


class Pose(BaseModel):
    """A 6D pose in the stance frame: metres and degrees, R = Rz(yaw)·Ry(pitch)·Rx(roll)."""

    model_config = STRICT

    x: Metres = Field(description="forward position, metres (stance frame)")
    y: Metres = Field(description="leftward position, metres (stance frame)")
    z: Metres = Field(description="height above the ground, metres (stance frame)")
    roll: Degrees = Field(description="rotation about x, degrees, in [-180, 180]")
    pitch: Degrees = Field(description="rotation about y, degrees, in [-180, 180]")
    yaw: Degrees = Field(description="rotation about z, degrees, in [-180, 180]")

    def as_tuple(self) -> tuple[float, float, float, float, float, float]:
        return (self.x, self.y, self.z, self.roll, self.pitch, self.yaw)
