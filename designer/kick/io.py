"""Kick file formats ``kick-designer.kick/1`` to ``/4``: the element table of the
paper's equation (1); version 4 is version 3 plus what its constant :data:`FORMAT_V4` says;
version 2 adds the walk-kick's step sequence (``walk``,
:mod:`designer.walk.kick_spec`); version 3 adds what a keyframe engine such as the paper's
authors' BasicKick does (:mod:`designer.tools.upenn_import`): the ``step`` profile (the targets
set at the element's start, the servos left to get there), the ``linear`` profile (constant
speed), per-element ``joint_offsets`` added
after the IK (degrees), the kick's ``beyond_reach`` rule (``straighten``: a leg asked beyond
its reach points straight at the target, a validation warning instead of an error) and its
``joint_speed`` rule (``saturate``: targets faster than the servos are a warning, the servos lag)
and a walk-kick's ``stance_limits`` rule (``warning``: its steps are not held to the walk's
stance limits, as the authors' walk does not hold its walk-kick steps).

A kick is a list of elements; each element names its support foot and duration and gives the
target poses of the left foot (site ``left_sole``), the torso (site ``torso``) and the right foot
(site ``right_sole``) at the END of the element, in the stance frame (see :mod:`designer.frames`).
Element 0 starts from the robot's stance pose.

Version 4 is version 3 plus per-element ``joint_targets`` (degrees, by joint name: the arms and
head, which the leg IK does not drive, at the element's end; :mod:`designer.motion.trajectory`)
and ``via`` poses (:mod:`designer.kick.via`); versions 1 to 3 load unchanged, and an earlier
file using them is refused by name. Version 3 is version 2 plus those of version 3; versions 1
and 2 load unchanged, and a version 1 or 2 file using them is refused by name. Version 2 is
version 1 plus the optional field ``walk`` (a :class:`~designer.kick.walk_spec.WalkKickSpec`,
only for type ``walk_kick``, whose element table may then be empty); version 1 files load
unchanged. The pose and the name rule are :mod:`designer.kick.model`'s.
"""

from __future__ import annotations

import json
import math
import os
import re
from itertools import accumulate
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..errors import KickFileError, Problem
from ..files import FileTooLargeError, atomic_write, read_regular
from .model import NAME_PATTERN, POSE_FIELDS, STRICT, Degrees, Pose
from .via import MAX_VIA, VIA_PROFILES, ViaPose, via_problems
from .walk_spec import WalkKickSpec

FORMAT = "kick-designer.kick/1"
"""The element-table format (stationary kicks and every file without ``walk``)."""
FORMAT_V2 = "kick-designer.kick/2"
"""Version 2: a ``walk_kick`` with its step sequence in ``walk``."""
FORMAT_V3 = "kick-designer.kick/3"
"""Version 3: version 2 plus the ``linear`` and ``step`` profiles, ``joint_offsets`` and the
rules ``beyond_reach``, ``joint_speed`` and ``stance_limits``."""
FORMAT_V4 = "kick-designer.kick/4"
"""Version 4: version 3 plus per-element ``joint_targets``: the angles (degrees) of the joints
the leg IK does not drive (arms, head) at the element's end."""
FORMATS = (FORMAT, FORMAT_V2, FORMAT_V3, FORMAT_V4)
V3_AND_LATER = (FORMAT_V3, FORMAT_V4)
"""The formats that hold format 3's fields."""
MAX_JOINT_OFFSETS = 32
"""Joints an element's ``joint_offsets`` may name."""
MAX_JOINT_TARGETS = 32
"""Joints an element's ``joint_targets`` may name."""
MAX_FILE_BYTES = 1024 * 1024
MAX_DURATION_S = 10.0
BODIES = ("left_foot", "torso", "right_foot")

Support = Literal["left", "right", "double"]
Profile = Literal["smooth", "swing", "joint_swing", "linear", "step"]
V3_PROFILES = ("linear", "step")
"""The profiles of format 3."""
BeyondReach = Literal["refuse", "straighten"]
JointSpeed = Literal["limit", "saturate"]
StanceLimits = Literal["error", "warning"]
JointName = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]{0,63}$")]
JointDegrees = Annotated[
    float, Field(ge=-180.0, le=180.0, description="the joint's angle, degrees, in [-180, 180]")
]


class Element(BaseModel):
    """One kick element KICK_i: support foot, duration, and the three target poses."""

    model_config = STRICT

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
            "a moving torso also ends at its peak speed; 'step' (format 3: every target is set "
            "at the element's start and held, the servos move there at their own speed, as a "
            "keyframe engine's step target; the authors' BasicKick kick element); 'linear' "
            "(format 3: every body at constant speed from start to end, as BasicKick's other "
            "elements)"
        ),
    )
    left_foot: Pose = Field(description="left sole pose at the end of the element")
    torso: Pose = Field(description="torso pose at the end of the element")
    right_foot: Pose = Field(description="right sole pose at the end of the element")
    joint_offsets: dict[JointName, Degrees] = Field(
        default_factory=dict,
        max_length=MAX_JOINT_OFFSETS,
        description=(
            "format 3: degrees added to these joints after the leg IK at the end of the element "
            "(interpolated with its profile from the previous element's offsets; a joint not "
            "named has 0), as the authors' hip-roll compensation"
        ),
    )
    # ---- format 4: joints the leg IK does not drive (arms, head)
    joint_targets: dict[JointName, JointDegrees] = Field(
        default_factory=dict,
        max_length=MAX_JOINT_TARGETS,
        description=(
            "format 4: the angles, degrees, of joints the leg IK does not drive (arms, head) "
            "at the end of the element, by the platform's joint name (robots/<id>/model.xml), "
            "reached with the element's profile from the previous element's (the platform's "
            "stance angles before the first); a joint not named is at its stance angle, as the "
            "authors swing the arms in their kick (qLArm, qRArm)"
        ),
    )

    # format 4, issue 23 item 1: the path between the poses
    via: list[ViaPose] = Field(
        default_factory=list,
        max_length=MAX_VIA,
        description=(
            "format 4: poses the swing foot (the foot not in support) or the torso passes "
            "through during the element, each at a fraction t of its duration (the pose: "
            "stance frame, metres and degrees, as the target poses); a body's times increase. "
            "The body moves from its start pose through them to its target on a quintic spline "
            "with the element's end velocities and zero end accelerations (velocity and "
            "acceleration continuous); profiles " + " and ".join(map(repr, VIA_PROFILES))
        ),
    )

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

    format: Literal[
        "kick-designer.kick/1",
        "kick-designer.kick/2",
        "kick-designer.kick/3",
        "kick-designer.kick/4",
    ] = Field(
        description="file format and version (2: a walk_kick with its step sequence in 'walk'; "
        "3: the 'linear' and 'step' profiles, 'joint_offsets' and the rules 'beyond_reach', "
        "'joint_speed' and 'stance_limits'; 4: per-element 'joint_targets')"
    )
    name: str = Field(pattern=NAME_PATTERN, description="kick name, also the file name")
    robot: str = Field(pattern=NAME_PATTERN, description="platform id (a folder of robots/)")
    type: Literal["stationary", "walk_kick", "preview"] = Field(
        description="the controller that plays the kick (paper sections III, IV, V)"
    )
    kick_foot: Literal["left", "right"] = Field(description="the foot that strikes the ball")
    description: str = Field(default="", max_length=4000, description="free text")
    elements: list[Element] = Field(
        max_length=200,
        description="kick elements, played in order (at least one; empty only beside 'walk')",
    )
    walk: WalkKickSpec | None = Field(
        default=None,
        description="format 2, type walk_kick: the step sequence played inside the walk "
        "(metres, seconds, degrees)",
    )
    beyond_reach: BeyondReach = Field(
        default="refuse",
        description=(
            "format 3: what a leg asked beyond its reach does: 'refuse' (a validation error) or "
            "'straighten' (it points straight at the target, as the authors' IK does; "
            "validation warns with the shortfall in metres)"
        ),
    )
    joint_speed: JointSpeed = Field(
        default="limit",
        description=(
            "format 3: joint targets faster than the servos' no-load speed are 'limit' (a "
            "validation error) or 'saturate' (a warning: the servos lag behind their targets, "
            "as under a keyframe engine such as the authors' BasicKick)"
        ),
    )
    stance_limits: StanceLimits = Field(
        default="error",
        description=(
            "format 3, walk-kicks: a step or strike point beyond the walk's stance limits is an "
            "'error' or a 'warning' (the authors' walk sets its walk-kick steps without the "
            "stance limits its other steps are clamped to)"
        ),
    )

    @property
    def is_walk_kick(self) -> bool:
        """A walk-kick with its step sequence (format 2): played by the walk controller."""
        return self.walk is not None

    @property
    def duration(self) -> float:
        """Total duration, seconds."""
        return math.fsum(e.duration for e in self.elements)


def kick_schema() -> dict[str, Any]:
    """The JSON Schema of kick files (draft 2020-12), with units in the descriptions."""
    schema = Kick.model_json_schema()
    schema["$id"] = "https://kick-designer.dev/kick.schema.json"
    schema["title"] = "kick-designer kick file, formats kick-designer.kick/1 to /4"
    return schema


# ---------------------------------------------------------------------------- reading

MAX_JSON_DEPTH = 32
"""Nesting levels a kick file may have (it needs 4: file, elements, element, pose)."""
MAX_NUMBER_DIGITS = 64
"""Digits a number in a kick file may have (a double needs at most 17 significant ones)."""
MAX_PROBLEMS = 50
"""Problems reported per file; beyond it one more problem says how many were left out."""
MAX_EXCERPT = 80
"""Characters of the input a problem message quotes, at most."""


def excerpt(value: Any, limit: int = MAX_EXCERPT) -> str:
    """``repr(value)`` cut to ``limit`` characters (``…`` and the full length when cut)."""
    if isinstance(value, str) and len(value) > 4 * limit:
        value = value[: 4 * limit]  # never repr a megabyte to keep 80 characters of it
        text = repr(value)
    elif isinstance(value, (dict, list)) and len(value) > limit:
        text = f"<{type(value).__name__} of {len(value)} items>"
    else:
        text = repr(value)
    return text if len(text) <= limit else f"{text[: limit - 1]}…"


def cap_problems(problems: list[Problem], limit: int = MAX_PROBLEMS) -> list[Problem]:
    """The first ``limit`` problems, and one more saying how many were left out."""
    if len(problems) <= limit:
        return problems
    return [
        *problems[:limit],
        Problem("", f"... and {len(problems) - limit} more problems (the first {limit} shown)"),
    ]


class _DuplicateKeys(dict[str, Any]):
    """A JSON object that remembers the keys it saw twice."""

    duplicates: list[str]


class _LongNumber:
    """A JSON number with more than :data:`MAX_NUMBER_DIGITS` digits, kept as its text."""

    __slots__ = ("text",)

    def __init__(self, text: str) -> None:
        self.text = text


def _object_pairs(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    obj = _DuplicateKeys()
    obj.duplicates = []
    for key, value in pairs:
        if key in obj:
            obj.duplicates.append(key)
        obj[key] = value
    return obj


def _digits(text: str) -> int:
    return sum(c.isdigit() for c in text)


def _parse_int(text: str) -> int | _LongNumber:
    if len(text) <= MAX_NUMBER_DIGITS or _digits(text) <= MAX_NUMBER_DIGITS:
        return int(text)
    return _LongNumber(text)


def _parse_float(text: str) -> float | _LongNumber:
    if len(text) <= MAX_NUMBER_DIGITS or _digits(text) <= MAX_NUMBER_DIGITS:
        return float(text)
    return _LongNumber(text)


def _reject_constant(name: str) -> float:
    # NaN and Infinity parse to a non-finite float, which the model rejects with its path.
    return float(name.replace("Infinity", "inf"))


def _join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    key = key if len(key) <= MAX_EXCERPT else f"{key[: MAX_EXCERPT - 1]}…"
    return f"{path}.{key}" if path else key


_STRINGS = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"?', re.DOTALL)
_TOKENS = re.compile(r'\s*(?:("(?:[^"\\]|\\.)*"?)|([{}\[\],:])|([^\s{}\[\],:"]+))', re.DOTALL)
_NOT_BRACKETS = re.compile(r"[^\[\]{}]+")
_LONG_RUN = re.compile(rf"[0-9.eE+\-]{{{MAX_NUMBER_DIGITS + 1},}}")
_BRACKET_DELTA = {"[": 1, "{": 1, "]": -1, "}": -1}


def _too_deep(outside_strings: str) -> bool:
    """Whether brackets nest deeper than :data:`MAX_JSON_DEPTH` in ``outside_strings`` (JSON
    text with its strings removed): one scan, no recursion."""
    brackets = _NOT_BRACKETS.sub("", outside_strings)
    return max(accumulate(map(_BRACKET_DELTA.__getitem__, brackets)), default=0) > MAX_JSON_DEPTH


def _follow_token(stack: list[list[Any]], string: str | None, punct: str | None) -> None:
    """Carry :func:`_depth_problem`'s open containers (non-empty ``stack``) past one token
    other than an opening bracket: a closing bracket, a comma (next key or index), a colon, or
    a string (an object's key where one is expected)."""
    top = stack[-1]
    if punct in ("}", "]"):
        stack.pop()
    elif punct == ",":
        if top[0]:
            top[2] = True
        else:
            top[1] += 1
    elif punct == ":":
        if top[0]:
            top[2] = False
    elif string is not None and top[0] and top[2]:
        try:
            top[1] = json.loads(string)
        except ValueError:
            top[1] = string.strip('"')


def _depth_problem(text: str) -> Problem:
    """The path of the first container nested deeper than :data:`MAX_JSON_DEPTH`, found by an
    iterative token scan (keys and indices as far as the text is well-formed)."""
    stack: list[list[Any]] = []  # [is_object, key or index, expecting a key]
    for m in _TOKENS.finditer(text):
        string, punct = m.group(1), m.group(2)
        if punct in ("{", "["):
            if len(stack) >= MAX_JSON_DEPTH:
                break
            stack.append([punct == "{", None if punct == "{" else 0, punct == "{"])
        elif stack:
            _follow_token(stack, string, punct)
    path = ""
    for _, key, _ in stack:
        if key is None:
            break
        path = _join(path, key)
    return Problem(
        path,
        f"nesting deeper than {MAX_JSON_DEPTH} levels (a kick file needs 4): refused before "
        "parsing",
    )


def _walk(doc: Any) -> tuple[list[Problem], list[Problem]]:
    """(duplicate-key problems, number and nesting problems) of a parsed document, found
    iteratively with their JSON paths (plain numbers and strings are skipped, not visited)."""
    duplicates: list[Problem] = []
    fatal: list[Problem] = []
    todo: list[tuple[Any, str, int]] = [(doc, "", 1)]
    nested = (dict, list, _LongNumber)
    while todo:
        value, path, depth = todo.pop()
        if isinstance(value, _LongNumber):
            fatal.append(
                Problem(
                    path,
                    f"a number of {_digits(value.text)} digits ({excerpt(value.text, 24)}): "
                    f"numbers may have at most {MAX_NUMBER_DIGITS} digits",
                    element=_element_of(path),
                )
            )
            continue
        if depth > MAX_JSON_DEPTH:
            fatal.append(Problem(path, f"nesting deeper than {MAX_JSON_DEPTH} levels"))
            continue
        if isinstance(value, dict):
            for key in getattr(value, "duplicates", ()):
                duplicates.append(
                    Problem(
                        _join(path, key), f"duplicate key {excerpt(key)}: each key may appear once"
                    )
                )
            children = [(_join(path, str(k)), v) for k, v in value.items() if isinstance(v, nested)]
        elif isinstance(value, list):
            children = [(_join(path, i), v) for i, v in enumerate(value) if isinstance(v, nested)]
        else:
            continue
        todo.extend((v, p, depth + 1) for p, v in reversed(children))
    return duplicates, fatal


def _loc_to_path(loc: tuple[int | str, ...]) -> str:
    path = ""
    for key in loc:
        path = _join(path, key)
    return path


def _element_of(path: str) -> int | None:
    if path.startswith("elements["):
        try:
            return int(path[len("elements[") : path.index("]")])
        except ValueError:
            return None
    return None


_BOUNDS = {
    "greater_than": ">",
    "greater_than_equal": "≥",
    "less_than": "<",
    "less_than_equal": "≤",
}
_UNITS = {
    "x": " m",
    "y": " m",
    "z": " m",
    "roll": "°",
    "pitch": "°",
    "yaw": "°",
    "duration": " s",
    "period": " s",
    "ahead": " m",
    "height": " m",
    "strike_ahead": " m",
    "land_ahead": " m",
}


def pydantic_problems(error: ValidationError) -> list[Problem]:
    """A model's validation error as problems with JSON paths, the value and the rule."""
    problems = []
    for item in error.errors(include_url=False):
        loc = tuple(k for k in item["loc"] if not (isinstance(k, str) and k.startswith("function")))
        path = _loc_to_path(loc)
        kind = item["type"]
        if kind == "extra_forbidden":
            message = f"unknown field {excerpt(str(loc[-1]))}"
        elif kind == "missing":
            message = f"missing required field {loc[-1]!r}"
        elif kind in _BOUNDS:
            joints = "joint_offsets" in loc or "joint_targets" in loc
            unit = "°" if joints else _UNITS.get(str(loc[-1]), "")
            limit = next(iter(item["ctx"].values()))
            message = (
                f"{excerpt(item['input'])}{unit} breaks the rule: must be {_BOUNDS[kind]} "
                f"{limit}{unit}"
            )
        else:
            msg = item["msg"][:200]
            message = f"{msg[0].lower()}{msg[1:]} (got {excerpt(item['input'])})"
        problems.append(Problem(path, message, element=_element_of(path)))
    return problems


def _refuse(problems: list[Problem], source: str | None) -> KickFileError:
    return KickFileError(cap_problems(problems), source)


def too_large(size: int) -> Problem:
    """The problem of a file of ``size`` bytes over :data:`MAX_FILE_BYTES`."""
    return Problem("", f"file is {size} bytes, the limit is {MAX_FILE_BYTES} (1 MiB)")


def parse_json(data: bytes | str, source: str | None = None) -> Any:
    """Parse JSON text within this module's bounds: UTF-8, at most :data:`MAX_FILE_BYTES`,
    :data:`MAX_JSON_DEPTH` levels and :data:`MAX_NUMBER_DIGITS` digits a number (a longer one
    is kept as a marker that :func:`kick_from_dict` reports with its path). Raise
    :class:`KickFileError` otherwise; never ``RecursionError`` or ``ValueError``."""
    raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data
    if len(raw) > MAX_FILE_BYTES:
        raise _refuse([too_large(len(raw))], source)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise _refuse(
            [Problem("", f"not UTF-8 text: byte {exc.start} is invalid")], source
        ) from None
    # JSON text outside its strings (without backslashes, the pieces between quotes alternate)
    outside_strings = "".join(text.split('"')[::2]) if "\\" not in text else _STRINGS.sub("", text)
    if _too_deep(outside_strings):
        raise _refuse([_depth_problem(text)], source)
    # Number hooks only when a long run of number characters exists outside strings.
    hooks: dict[str, Any] = {}
    if _LONG_RUN.search(outside_strings):
        hooks = {"parse_int": _parse_int, "parse_float": _parse_float}
    try:
        return json.loads(
            text, object_pairs_hook=_object_pairs, parse_constant=_reject_constant, **hooks
        )
    except json.JSONDecodeError as exc:
        raise _refuse(
            [Problem("", f"malformed JSON at line {exc.lineno} column {exc.colno}: {exc.msg}")],
            source,
        ) from None
    except (ValueError, RecursionError) as exc:  # pragma: no cover - the checks above prevent it
        raise _refuse([Problem("", f"unreadable JSON: {excerpt(str(exc))}")], source) from None


def parse_kick(data: bytes | str, source: str | None = None) -> Kick:
    """Parse kick JSON text; raise :class:`KickFileError` listing every problem found (at most
    :data:`MAX_PROBLEMS`, each quoting at most :data:`MAX_EXCERPT` characters of the input)."""
    return kick_from_dict(parse_json(data, source), source)


def _version_problems(doc: dict[str, Any]) -> list[Problem]:
    """What format 2's rules refuse, with paths: ``walk`` only in format 2 and type walk_kick,
    an empty element table only beside ``walk``."""
    problems = _v3_problems(doc) + _v4_problems(doc)
    walk = doc.get("walk")
    if walk is not None:
        if doc.get("format") not in (FORMAT_V2, *V3_AND_LATER):
            problems.append(
                Problem(
                    "walk",
                    f"a walk-kick step sequence needs format {FORMAT_V2!r} (the file says "
                    f"{excerpt(doc.get('format'))})",
                )
            )
        if doc.get("type") != "walk_kick":
            problems.append(
                Problem(
                    "walk",
                    f"a step sequence is for type 'walk_kick' (the file says "
                    f"{excerpt(doc.get('type'))})",
                )
            )
    elif isinstance(doc.get("elements"), list) and not doc["elements"]:
        problems.append(
            Problem(
                "elements",
                "[]: should have at least 1 item (an element), unless the file is a walk-kick "
                "with its step sequence ('walk', format 2)",
            )
        )
    return problems


V3_DEFAULTS = {"beyond_reach": "refuse", "joint_speed": "limit", "stance_limits": "error"}
"""Format 3's rules and their defaults, which an earlier version may hold (as
``Kick.model_dump`` writes them) but not change."""


def _v3_problems(doc: dict[str, Any]) -> list[Problem]:
    """Format 3's fields set to other than their defaults (the rules, ``joint_offsets``, the
    ``linear`` and ``step`` profiles) in a file of an earlier version, with their paths."""
    if doc.get("format") in V3_AND_LATER:
        return []
    found = []
    why = f"needs format {FORMAT_V3!r} (the file says {excerpt(doc.get('format'))})"
    for key, default in V3_DEFAULTS.items():
        if key in doc and doc[key] != default:
            found.append(
                Problem(key, f"the {key.replace('_', ' ')} rule {excerpt(doc[key])} {why}")
            )
    elements = doc.get("elements")
    for i, e in enumerate(elements if isinstance(elements, list) else []):
        if not isinstance(e, dict):
            continue
        if e.get("joint_offsets"):
            found.append(Problem(f"elements[{i}].joint_offsets", f"joint offsets {why}", element=i))
        if e.get("profile") in V3_PROFILES:
            found.append(
                Problem(f"elements[{i}].profile", f"profile {e['profile']!r} {why}", element=i)
            )
    return found


V4_ELEMENT_FIELDS = {"joint_targets": "joint targets", "via": "via poses"}
"""Format 4's element fields, and what a refusal calls them."""


def _v4_problems(doc: dict[str, Any]) -> list[Problem]:
    """Format 4's element fields (``joint_targets``, ``via``) in a file of an earlier version,
    with their paths."""
    if doc.get("format") == FORMAT_V4:
        return []
    why = f"need format {FORMAT_V4!r} (the file says {excerpt(doc.get('format'))})"
    elements = doc.get("elements")
    return [
        Problem(f"elements[{i}].{key}", f"{what} {why}", element=i)
        for i, e in enumerate(elements if isinstance(elements, list) else [])
        if isinstance(e, dict)
        for key, what in V4_ELEMENT_FIELDS.items()
        if e.get(key)
    ]


def kick_from_dict(doc: Any, source: str | None = None) -> Kick:
    """Build a :class:`Kick` from parsed JSON; raise :class:`KickFileError` on any problem."""
    problems, fatal = _walk(doc)
    if fatal:
        raise _refuse(fatal + problems, source)
    if not isinstance(doc, dict):
        raise _refuse([Problem("", "a kick file must hold a JSON object")], source)
    fmt = doc.get("format")
    if "format" in doc and fmt not in FORMATS:
        problems.append(
            Problem(
                "format",
                f"unknown format version {excerpt(fmt)}: this tool reads "
                f"{', '.join(map(repr, FORMATS[:-1]))} and {FORMATS[-1]!r}",
            )
        )
        raise _refuse(problems, source)
    problems.extend(_version_problems(doc))
    if problems:
        raise _refuse(problems, source)
    try:
        kick = Kick.model_validate(doc)
    except ValidationError as exc:
        problems.extend(pydantic_problems(exc))
        raise _refuse(problems, source) from None
    problems.extend(via_problems(kick))
    if problems:
        raise _refuse(problems, source)
    return kick


def read_kick_bytes(path: str | os.PathLike[str], display: str | None = None) -> bytes:
    """The bytes of a kick file, read safely (:func:`designer.files.read_regular`): a file over
    :data:`MAX_FILE_BYTES` is :class:`KickFileError` (not read); a missing file, a folder, a
    FIFO or a link loop is :class:`~designer.files.FileAccessError`."""
    shown = display if display is not None else os.fspath(path)
    try:
        return read_regular(path, limit=MAX_FILE_BYTES, display=shown).data
    except FileTooLargeError as exc:
        raise KickFileError([too_large(exc.size)], shown) from None


def load_kick(path: str | os.PathLike[str]) -> Kick:
    """Read and check a kick file (the file itself, not yet against its robot).

    :class:`KickFileError` for a bad kick file (too large included);
    :class:`~designer.files.FileAccessError` when it cannot be read as a file.
    """
    return parse_kick(read_kick_bytes(path), os.fspath(path))


# ---------------------------------------------------------------------------- writing


SAVED_DIGITS = 9
"""Decimals a saved kick file keeps of every float (1e-9: nanometres, nanodegrees)."""


def _clean(value: Any) -> Any:
    """Round floats to :data:`SAVED_DIGITS` decimals so saved files carry no float noise."""
    if isinstance(value, float):
        r = round(value, SAVED_DIGITS)
        return 0.0 if r == 0 else r
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_clean(v) for v in value]
    return value


def dump_kick(kick: Kick) -> str:
    """Stable JSON text: fields in schema order, 2-space indent, trailing newline."""
    doc = _clean(kick.model_dump(mode="json"))
    if doc.get("walk") is None:
        doc.pop("walk", None)
    if kick.format not in V3_AND_LATER:  # earlier versions are written as they always were
        doc.pop("beyond_reach", None)
        doc.pop("joint_speed", None)
        doc.pop("stance_limits", None)
    for element in doc["elements"]:
        if not element.get("joint_offsets"):
            element.pop("joint_offsets", None)
        else:
            element["joint_offsets"] = {k: float(v) for k, v in element["joint_offsets"].items()}
        if not element.get("joint_targets"):
            element.pop("joint_targets", None)
        else:
            element["joint_targets"] = {k: float(v) for k, v in element["joint_targets"].items()}
        if not element.get("via"):
            element.pop("via", None)
        for via in element.get("via", []):
            via["t"] = float(via["t"])
            via["pose"] = {k: float(via["pose"][k]) for k in POSE_FIELDS}
        for body in BODIES:
            element[body] = {k: float(element[body][k]) for k in POSE_FIELDS}
        element["duration"] = float(element["duration"])
    return json.dumps(doc, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def save_kick(kick: Kick, path: str | os.PathLike[str]) -> None:
    """Save ``kick`` atomically in the stable format of :func:`dump_kick`
    (:func:`designer.files.atomic_write`: the folder must exist, a link is not written
    through, a replaced file keeps its mode)."""
    atomic_write(path, dump_kick(kick).encode("utf-8"))
