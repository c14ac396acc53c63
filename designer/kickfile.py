"""Kick file format ``kick-designer.kick/1``: the element table of the paper's equation (1).

A kick is a list of elements; each element names its support foot and duration and gives the
target poses of the left foot (site ``left_sole``), the torso (site ``torso``) and the right foot
(site ``right_sole``) at the END of the element, in the stance frame (see :mod:`designer.frames`).
Element 0 starts from the robot's stance pose.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from .errors import KickFileError, Problem

FORMAT = "kick-designer.kick/1"
MAX_FILE_BYTES = 1024 * 1024
MAX_DURATION_S = 10.0
NAME_PATTERN = r"^[a-z0-9][a-z0-9_\-]{0,63}$"
POSE_FIELDS = ("x", "y", "z", "roll", "pitch", "yaw")
BODIES = ("left_foot", "torso", "right_foot")

Support = Literal["left", "right", "double"]
Profile = Literal["smooth", "swing", "joint_swing"]
Metres = Annotated[float, Field(ge=-5.0, le=5.0)]
Degrees = Annotated[float, Field(ge=-180.0, le=180.0)]

_STRICT = ConfigDict(extra="forbid", strict=True, allow_inf_nan=False, frozen=True)


class Pose(BaseModel):
    """A 6D pose in the stance frame: metres and degrees, R = Rz(yaw)·Ry(pitch)·Rx(roll)."""

    model_config = _STRICT

    x: Metres = Field(description="forward position, metres (stance frame)")
    y: Metres = Field(description="leftward position, metres (stance frame)")
    z: Metres = Field(description="height above the ground, metres (stance frame)")
    roll: Degrees = Field(description="rotation about x, degrees, in [-180, 180]")
    pitch: Degrees = Field(description="rotation about y, degrees, in [-180, 180]")
    yaw: Degrees = Field(description="rotation about z, degrees, in [-180, 180]")

    def as_tuple(self) -> tuple[float, float, float, float, float, float]:
        return (self.x, self.y, self.z, self.roll, self.pitch, self.yaw)

    @classmethod
    def from_tuple(cls, values: Any) -> Pose:
        return cls(**{k: float(v) for k, v in zip(POSE_FIELDS, values, strict=True)})


class Element(BaseModel):
    """One kick element KICK_i: support foot, duration, and the three target poses."""

    model_config = _STRICT

    label: str = Field(default="", max_length=200, description="what the element does")
    support: Support = Field(description="the foot (or feet) on the ground during the element")
    duration: float = Field(
        gt=0.0,
        le=MAX_DURATION_S,
        description=f"duration of the element, seconds, in (0, {MAX_DURATION_S:g}]",
    )
    profile: Profile = Field(
        default="smooth",
        description=(
            "interpolation: 'smooth' (quintic, zero velocity at both ends); 'swing' (the kick "
            "foot moves on a straight line and ends the element at its peak speed, twice its mean "
            "speed); 'joint_swing' (the kick leg's joints move from their start to their end "
            "angles, each ending at its peak speed, twice its mean: the foot follows the leg's "
            "arc, as a keyframe kick does, and is fastest for the servos' speed). In both swings "
            "a moving torso also ends at its peak speed"
        ),
    )
    left_foot: Pose = Field(description="left sole pose at the end of the element")
    torso: Pose = Field(description="torso pose at the end of the element")
    right_foot: Pose = Field(description="right sole pose at the end of the element")

    def pose(self, body: str) -> Pose:
        return getattr(self, body)


class Kick(BaseModel):
    """A whole kick file."""

    model_config = ConfigDict(
        extra="forbid",
        strict=True,
        allow_inf_nan=False,
        frozen=True,
        json_schema_extra={"$schema": "https://json-schema.org/draft/2020-12/schema"},
    )

    format: Literal["kick-designer.kick/1"] = Field(description="file format and version")
    name: str = Field(pattern=NAME_PATTERN, description="kick name, also the file name")
    robot: str = Field(pattern=NAME_PATTERN, description="platform id (a folder of robots/)")
    type: Literal["stationary", "walk_kick", "preview"] = Field(
        description="the controller that plays the kick (paper sections III, IV, V)"
    )
    kick_foot: Literal["left", "right"] = Field(description="the foot that strikes the ball")
    description: str = Field(default="", max_length=4000, description="free text")
    elements: list[Element] = Field(
        min_length=1, max_length=200, description="kick elements, played in order"
    )

    @property
    def duration(self) -> float:
        """Total duration, seconds."""
        return math.fsum(e.duration for e in self.elements)


def kick_schema() -> dict[str, Any]:
    """The JSON Schema of kick files (draft 2020-12), with units in the descriptions."""
    schema = Kick.model_json_schema()
    schema["$id"] = "https://kick-designer.dev/kick.schema.json"
    schema["title"] = "kick-designer kick file, format kick-designer.kick/1"
    return schema


# ---------------------------------------------------------------------------- reading


class _DuplicateKeys(dict[str, Any]):
    """A JSON object that remembers the keys it saw twice."""

    duplicates: list[str]


def _object_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    obj = _DuplicateKeys()
    obj.duplicates = []
    for key, value in pairs:
        if key in obj:
            obj.duplicates.append(key)
        obj[key] = value
    return obj


def _reject_constant(name: str) -> float:
    # NaN and Infinity parse to a non-finite float, which the model rejects with its path.
    return float(name.replace("Infinity", "inf"))


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else key


def _find_duplicates(value: Any, path: str = "") -> list[Problem]:
    problems: list[Problem] = []
    if isinstance(value, dict):
        for key in getattr(value, "duplicates", []):
            problems.append(
                Problem(_join(path, key), f"duplicate key {key!r}: each key may appear once")
            )
        for key, child in value.items():
            problems.extend(_find_duplicates(child, _join(path, key)))
    elif isinstance(value, list):
        for i, child in enumerate(value):
            problems.extend(_find_duplicates(child, _join(path, i)))
    return problems


def _loc_to_path(loc: tuple[int | str, ...]) -> str:
    path = ""
    for key in loc:
        path = _join(path, key)
    return path


def _element_of(path: str) -> int | None:
    if path.startswith("elements["):
        return int(path[len("elements[") : path.index("]")])
    return None


_BOUNDS = {
    "greater_than": ">",
    "greater_than_equal": "≥",
    "less_than": "<",
    "less_than_equal": "≤",
}
_UNITS = {"x": " m", "y": " m", "z": " m", "roll": "°", "pitch": "°", "yaw": "°", "duration": " s"}


def _pydantic_problems(error: ValidationError) -> list[Problem]:
    problems = []
    for item in error.errors(include_url=False):
        loc = tuple(k for k in item["loc"] if not (isinstance(k, str) and k.startswith("function")))
        path = _loc_to_path(loc)
        kind = item["type"]
        if kind == "extra_forbidden":
            message = f"unknown field {loc[-1]!r}"
        elif kind == "missing":
            message = f"missing required field {loc[-1]!r}"
        elif kind in _BOUNDS:
            unit = _UNITS.get(str(loc[-1]), "")
            limit = next(iter(item["ctx"].values()))
            message = (
                f"{item['input']!r}{unit} breaks the rule: must be {_BOUNDS[kind]} {limit}{unit}"
            )
        else:
            message = f"{item['msg'][0].lower()}{item['msg'][1:]} (got {item['input']!r})"
        problems.append(Problem(path, message, element=_element_of(path)))
    return problems


def parse_kick(data: bytes | str, source: str | None = None) -> Kick:
    """Parse kick JSON text; raise :class:`KickFileError` listing every problem found."""
    raw = data.encode() if isinstance(data, str) else data
    if len(raw) > MAX_FILE_BYTES:
        raise KickFileError(
            [Problem("", f"file is {len(raw)} bytes, the limit is {MAX_FILE_BYTES} (1 MiB)")],
            source,
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise KickFileError(
            [Problem("", f"not UTF-8 text: byte {exc.start} is invalid")], source
        ) from None
    try:
        doc = json.loads(text, object_pairs_hook=_object_pairs, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise KickFileError(
            [Problem("", f"malformed JSON at line {exc.lineno} column {exc.colno}: {exc.msg}")],
            source,
        ) from None
    return kick_from_dict(doc, source)


def kick_from_dict(doc: Any, source: str | None = None) -> Kick:
    """Build a :class:`Kick` from parsed JSON; raise :class:`KickFileError` on any problem."""
    problems = _find_duplicates(doc)
    if not isinstance(doc, dict):
        raise KickFileError([Problem("", "a kick file must hold a JSON object")], source)
    fmt = doc.get("format")
    if "format" in doc and fmt != FORMAT:
        problems.append(
            Problem("format", f"unknown format version {fmt!r}: this tool reads {FORMAT!r}")
        )
        raise KickFileError(problems, source)
    try:
        kick = Kick.model_validate(doc)
    except ValidationError as exc:
        problems.extend(_pydantic_problems(exc))
        raise KickFileError(problems, source) from None
    if problems:
        raise KickFileError(problems, source)
    return kick


def load_kick(path: str | os.PathLike[str]) -> Kick:
    """Read and check a kick file (the file itself, not yet against its robot)."""
    path = Path(path)
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise KickFileError(
            [Problem("", f"file is {size} bytes, the limit is {MAX_FILE_BYTES} (1 MiB)")],
            str(path),
        )
    return parse_kick(path.read_bytes(), str(path))


# ---------------------------------------------------------------------------- writing


def _clean(value: Any) -> Any:
    """Round floats to 1e-9 (nanometres, nanodegrees) so saved files carry no float noise."""
    if isinstance(value, float):
        r = round(value, 9)
        return 0.0 if r == 0 else r
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def dump_kick(kick: Kick) -> str:
    """Stable JSON text: fields in schema order, 2-space indent, trailing newline."""
    doc = _clean(kick.model_dump(mode="json"))
    for element in doc["elements"]:
        for body in BODIES:
            element[body] = {k: float(element[body][k]) for k in POSE_FIELDS}
        element["duration"] = float(element["duration"])
    return json.dumps(doc, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def atomic_write(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never a mix.

    A temporary file in the same folder is written, flushed and fsynced, then renamed over
    ``path``; the folder is fsynced so the rename survives a crash.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def save_kick(kick: Kick, path: str | os.PathLike[str]) -> None:
    """Save ``kick`` atomically in the stable format of :func:`dump_kick`."""
    atomic_write(path, dump_kick(kick).encode("utf-8"))
