"""What a kick study optimises: objectives read off a candidate's :class:`Score`, and the rule
that picks one point of a Pareto front.

Each objective is maximised or minimised as it should be:

==============  ========  ================================================================
name            sense     figure
==============  ========  ================================================================
score           maximise  the candidate's score (m, :mod:`designer.tools.candidate`)
distance        maximise  the unperturbed run's ball distance (m; 0 when it falls)
trial_distance  maximise  the mean travel over the randomised trials (m; the nominal without)
falls           minimise  falls of the unperturbed run and the trials
cop_margin      maximise  the least centre-of-pressure margin in single support (m; stationary)
total_time      minimise  the ball's stop after the first command (s; a ball that never moves
                          or a fall counts :data:`NO_TIME_S`)
peak_torque     minimise  the peak servo torque over stall (stationary)
==============  ========  ================================================================

A pick (:func:`parse_pick`) is a comma-separated list of bounds ``NAME>=X``, ``NAME<=X``
(``>``, ``<``), which a point must meet, and orders ``min:NAME`` / ``max:NAME``, which sort the
points left (the first order first); ``distance>=1.5,min:falls`` is the point of least falls
among those reaching 1.5 m.
"""

from __future__ import annotations

import operator
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from ..errors import TuneError
from .candidate import INVALID_SCORE, Score

NO_TIME_S = 60.0
"""``total_time`` of a run whose ball never stopped or that fell (s): longer than any run."""
INVALID_PEAK_TORQUE = 10.0
"""``peak_torque`` of an invalid candidate: ten times stall, beyond any servo's."""

Sense = Literal["maximize", "minimize"]


@dataclass(frozen=True)
class Objective:
    """One objective: its ``name``, ``sense``, the kick types that measure it and its figure."""

    name: str
    sense: Sense
    types: tuple[str, ...]
    figure: Callable[[Score], float]


def _time(s: Score) -> float:
    return NO_TIME_S if s.fell or s.total_time_s is None else s.total_time_s


ALL_TYPES = ("stationary", "walk_kick", "preview")
OBJECTIVES: dict[str, Objective] = {
    o.name: o
    for o in (
        Objective("score", "maximize", ALL_TYPES, lambda s: s.value),
        Objective("distance", "maximize", ALL_TYPES, lambda s: 0.0 if s.fell else s.distance_m),
        Objective(
            "trial_distance",
            "maximize",
            ALL_TYPES,
            lambda s: s.distance_m if s.trial_mean_m is None else s.trial_mean_m,
        ),
        Objective("falls", "minimize", ALL_TYPES, lambda s: float(s.falls + s.fell)),
        Objective("cop_margin", "maximize", ("stationary",), lambda s: s.cop_margin_m or 0.0),
        Objective("total_time", "minimize", ALL_TYPES, _time),
        Objective("peak_torque", "minimize", ("stationary",), lambda s: s.peak_torque or 0.0),
    )
}


def worst(name: str, trials: int) -> float:
    """The value of objective ``name`` for an invalid candidate (one that fails validation or
    the kick file's rules) with ``trials`` trials: no candidate that runs does worse."""
    return {
        "score": INVALID_SCORE,
        "falls": float(trials + 1),
        "total_time": NO_TIME_S,
        "peak_torque": INVALID_PEAK_TORQUE,
    }.get(name, 0.0)


def parse_objectives(text: str, kick_type: str) -> tuple[Objective, ...]:
    """The objectives named in ``text`` (comma-separated) that a ``kick_type`` kick measures;
    :class:`TuneError` naming an unknown, repeated or unmeasured one."""
    names = [n.strip() for n in text.split(",") if n.strip()]
    if not names:
        raise TuneError(f"--objectives {text!r}: name at least one of {', '.join(OBJECTIVES)}")
    out = []
    for n in names:
        if n not in OBJECTIVES:
            raise TuneError(f"--objectives: {n!r} is not one of {', '.join(OBJECTIVES)}")
        if names.count(n) > 1:
            raise TuneError(f"--objectives: {n!r} given twice")
        o = OBJECTIVES[n]
        if kick_type not in o.types:
            raise TuneError(
                f"--objectives: {n!r} is not measured for {kick_type} kicks (only"
                f" {', '.join(o.types)})"
            )
        out.append(o)
    return tuple(out)


_BOUND = re.compile(r"([a-z_]+)\s*(>=|<=|>|<)\s*([-+0-9.eE]+)")
_ORDER = re.compile(r"(min|max):([a-z_]+)")
_OPS: dict[str, Callable[[float, float], bool]] = {
    ">=": operator.ge,
    "<=": operator.le,
    ">": operator.gt,
    "<": operator.lt,
}


@dataclass(frozen=True)
class Pick:
    """Bounds (name, operator, value) a point must meet and orders (name, ``min``/``max``)."""

    bounds: tuple[tuple[str, str, float], ...]
    orders: tuple[tuple[str, str], ...]


def parse_pick(text: str, names: Sequence[str]) -> Pick:
    """The pick ``text`` (module docstring) over the figures ``names``; :class:`TuneError`
    naming the term that is not one."""
    bounds, orders = [], []
    for term in (t.strip() for t in text.split(",") if t.strip()):
        bound, order = _BOUND.fullmatch(term), _ORDER.fullmatch(term)
        name = bound.group(1) if bound else order.group(2) if order else None
        if name is None:
            raise TuneError(
                f"--pick {term!r}: must be NAME>=X, NAME<=X, NAME>X, NAME<X, min:NAME or max:NAME"
            )
        if name not in names:
            raise TuneError(f"--pick {term!r}: {name!r} is not one of {', '.join(names)}")
        if bound:
            try:
                bounds.append((name, bound.group(2), float(bound.group(3))))
            except ValueError:
                raise TuneError(f"--pick {term!r}: {bound.group(3)!r} is not a number") from None
        elif order:
            orders.append((name, order.group(1)))
    return Pick(tuple(bounds), tuple(orders))


def pick_point(points: Sequence[Mapping[str, float]], pick: Pick) -> int | None:
    """Index of the point ``pick`` chooses among ``points`` (figures by name), or None when no
    point meets its bounds; without orders the first point that meets them."""
    ok = [
        i
        for i, p in enumerate(points)
        if all(_OPS[op](p[name], value) for name, op, value in pick.bounds)
    ]
    if not ok:
        return None

    def key(i: int) -> tuple[float, ...]:
        return tuple(points[i][n] if o == "min" else -points[i][n] for n, o in pick.orders)

    return min(ok, key=key)
