"""The numbers a kick search may change (knobs), per kick type, and how to set them.

A knob is a number of the kick file named by its path (``elements[3].right_foot.x``,
``elements[3].duration``, ``walk.kick_step.swing.height``) with the range ``[low, high]`` the
search draws it from, in the field's unit (m, deg, s; ``1`` for a phase). The default knobs:

- ``stationary`` and ``preview``: the kick foot's pose in the wind-up and the strike element
  (the first ``swing``/``joint_swing`` element and the one before it), the torso pitch of both
  (half the angle span) and the strike's duration, each ± its span around the file's value;
- ``walk_kick``: the numbers of the ``walk`` section (step periods, the support step's and
  close-up step's offsets, the kick step's ZMP shift, the swing's lift, strike and land offsets
  and strike phase), each ± its span (:data:`WALK_SPANS`), clipped to the file's rules.

``PATH=LOW:HIGH`` (:func:`parse_knob`) chooses a knob and its range by hand.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import KickFileError, TuneError
from ..frames import FloatArray
from ..kick.io import Kick, kick_from_dict
from ..kick.model import POSE_FIELDS
from ..kick.walk_spec import WalkKickSpec
from ..motion.strike import first_strike

DIGITS = {"m": 5, "deg": 3, "s": 4, "1": 4}
"""Decimals a knob's value is rounded to, by unit (10 µm, 0.001°, 0.1 ms, 1e-4)."""

WALK_SPANS: dict[str, tuple[str, float]] = {
    "walk.support_step.period": ("s", 0.05),
    "walk.support_step.ahead": ("m", 0.02),
    "walk.support_step.out": ("m", 0.01),
    "walk.kick_step.period": ("s", 0.05),
    "walk.kick_step.zmp_shift.x": ("m", 0.01),
    "walk.kick_step.zmp_shift.y": ("m", 0.01),
    "walk.kick_step.swing.height": ("m", 0.01),
    "walk.kick_step.swing.strike_ahead": ("m", 0.02),
    "walk.kick_step.swing.strike_out": ("m", 0.01),
    "walk.kick_step.swing.land_ahead": ("m", 0.02),
    "walk.kick_step.swing.land_out": ("m", 0.01),
    "walk.kick_step.swing.strike_phase": ("1", 0.1),
    "walk.close_step.ahead": ("m", 0.02),
}
"""A walk-kick's default knobs: path → (unit, ± span around the file's value)."""

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?")


@dataclass(frozen=True)
class Knob:
    """One number the search draws from ``[low, high]``: the kick file's field at ``path``, in
    ``unit`` (m, deg, s or 1)."""

    path: str
    unit: str
    low: float
    high: float

    def to_json(self) -> dict[str, Any]:
        return {"path": self.path, "unit": self.unit, "low": self.low, "high": self.high}


def _steps(path: str) -> list[str | int]:
    """``path``'s keys and indices (``elements[3].x`` → ``["elements", 3, "x"]``)."""
    out: list[str | int] = []
    for part in path.split("."):
        m = _TOKEN.fullmatch(part)
        if m is None:
            raise TuneError(f"knob {path!r}: {part!r} is not a field name or name[index]")
        out.append(m.group(1))
        if m.group(2) is not None:
            out.append(int(m.group(2)))
    return out


def _parent(doc: dict[str, Any], path: str) -> tuple[Any, str | int]:
    """The container holding ``path``'s number in the kick document ``doc`` and its key."""
    steps = _steps(path)
    node: Any = doc
    for i, step in enumerate(steps[:-1]):
        try:
            node = node[step]
        except (KeyError, IndexError, TypeError):
            shown = path if i == len(steps) - 2 else str(step)
            raise TuneError(f"knob {path!r}: the kick has no {shown!r}") from None
    return node, steps[-1]


def get_value(doc: dict[str, Any], path: str) -> float:
    """The number at ``path`` in the kick document ``doc``; :class:`TuneError` if none."""
    node, key = _parent(doc, path)
    try:
        value = node[key]
    except (KeyError, IndexError, TypeError):
        raise TuneError(f"knob {path!r}: the kick has no field {key!r} there") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TuneError(f"knob {path!r}: {value!r} is not a number")
    return float(value)


def values(kick: Kick, ks: tuple[Knob, ...]) -> FloatArray:
    """The knobs' current values in ``kick``."""
    doc = kick.model_dump()
    return np.array([get_value(doc, k.path) for k in ks])


def with_values(kick: Kick, ks: tuple[Knob, ...], x: FloatArray | list[float]) -> Kick:
    """``kick`` with the knobs set to ``x`` (rounded by :data:`DIGITS`); raises
    :class:`KickFileError` when a value breaks the kick file's rules (a duration ≤ 0)."""
    doc = kick.model_dump()
    for k, v in zip(ks, x, strict=True):
        node, key = _parent(doc, k.path)
        node[key] = round(float(v), DIGITS[k.unit])
    return kick_from_dict(doc)


def strike_element(kick: Kick) -> int:
    """Index of the first ``swing`` or ``joint_swing`` element that has an element before it."""
    index = first_strike(kick)
    if index is not None:
        return index
    raise TuneError(
        f"{kick.robot}/{kick.name}: no element with profile 'swing' or 'joint_swing' after the"
        " first: nothing to tune (the search changes the strike element and the one before it)"
    )


def _around(doc: dict[str, Any], path: str, unit: str, span: float) -> Knob:
    v = get_value(doc, path)
    return Knob(path, unit, v - span, v + span)


def element_knobs(
    kick: Kick, span_m: float = 0.01, span_deg: float = 8.0, span_s: float = 0.02
) -> tuple[Knob, ...]:
    """A stationary or preview kick's default knobs (module docstring), ± the spans (m, deg, s)."""
    strike = strike_element(kick)
    doc = kick.model_dump()
    foot = f"{kick.kick_foot}_foot"
    out: list[Knob] = []
    for i in (strike - 1, strike):
        for f in POSE_FIELDS:
            unit, span = ("m", span_m) if f in ("x", "y", "z") else ("deg", span_deg)
            out.append(_around(doc, f"elements[{i}].{foot}.{f}", unit, span))
        out.append(_around(doc, f"elements[{i}].torso.pitch", "deg", span_deg / 2))
    out.append(_around(doc, f"elements[{strike}].duration", "s", span_s))
    return tuple(out)


def walk_rule(path: str) -> tuple[float, float]:
    """The range the walk section's rules (:class:`~designer.kick.walk_spec.WalkKickSpec`'s
    field constraints) allow the number at ``walk.<...>`` ``path``; an exclusive bound moved in
    by the unit's rounding step."""
    model: Any = WalkKickSpec
    *parents, leaf = path.split(".")[1:]
    for name in parents:
        model = model.model_fields[name].annotation
    lo, hi, step = -math.inf, math.inf, 10.0 ** -DIGITS[WALK_SPANS[path][0]]
    for rule in model.model_fields[leaf].metadata:  # annotated_types' Ge, Gt, Le, Lt
        ge, gt, le, lt = (getattr(rule, n, None) for n in ("ge", "gt", "le", "lt"))
        lo = float(ge) if ge is not None else float(gt) + step if gt is not None else lo
        hi = float(le) if le is not None else float(lt) - step if lt is not None else hi
    return lo, hi


def walk_knobs(kick: Kick, scale: float = 1.0) -> tuple[Knob, ...]:
    """A walk-kick's default knobs (:data:`WALK_SPANS` × ``scale``, clipped to the walk
    section's rules, :func:`walk_rule`)."""
    doc = kick.model_dump()
    out = []
    for path, (unit, span) in WALK_SPANS.items():
        k = _around(doc, path, unit, span * scale)
        lo, hi = walk_rule(path)
        out.append(Knob(k.path, unit, max(k.low, lo), min(k.high, hi)))
    return tuple(out)


def default_knobs(
    kick: Kick, spans: tuple[float, float, float] = (0.01, 8.0, 0.02)
) -> tuple[Knob, ...]:
    """The knobs searched unless chosen (module docstring); ``spans`` (m, deg, s) for the element
    kicks, a walk-kick's :data:`WALK_SPANS` scaled by ``spans[0] / 0.01``."""
    if kick.is_walk_kick:
        return walk_knobs(kick, spans[0] / 0.01)
    if kick.type in ("stationary", "preview"):
        return element_knobs(kick, *spans)
    raise TuneError(f"{kick.robot}/{kick.name}: type {kick.type!r} has no knobs to tune")


def _unit(path: str) -> str:
    leaf = path.rsplit(".", 1)[-1]
    if path in WALK_SPANS:
        return WALK_SPANS[path][0]
    if leaf in ("duration", "period"):
        return "s"
    return "deg" if leaf in ("roll", "pitch", "yaw") else "m"


def parse_knob(kick: Kick, text: str) -> Knob:
    """The knob ``PATH=LOW:HIGH`` (LOW < HIGH, in the field's unit) of ``kick``; a
    :class:`TuneError` naming what is wrong."""
    path, eq, rng = text.partition("=")
    lo_text, colon, hi_text = rng.partition(":")
    if not eq or not colon:
        raise TuneError(f"--knob {text!r}: must be PATH=LOW:HIGH (elements[3].right_foot.x=0:0.02)")
    try:
        low, high = float(lo_text), float(hi_text)
    except ValueError:
        raise TuneError(f"--knob {text!r}: LOW and HIGH must be numbers") from None
    if not low < high:
        raise TuneError(f"--knob {text!r}: LOW {low} must be below HIGH {high}")
    get_value(kick.model_dump(), path)
    return Knob(path, _unit(path), low, high)


def check_knobs(kick: Kick, ks: tuple[Knob, ...]) -> None:
    """:class:`TuneError` unless every knob names a number of ``kick`` once and ``kick`` itself
    loads with its values (a sanity check of :func:`with_values`)."""
    paths = [k.path for k in ks]
    for p in paths:
        if paths.count(p) > 1:
            raise TuneError(f"knob {p!r}: given twice")
    try:
        with_values(kick, ks, values(kick, ks))
    except KickFileError as exc:
        raise TuneError(f"the kick with its own knob values does not load: {exc}") from None
