"""Which element of a kick is its strike: one rule for the simulator's ball placement and the
tuner's search."""

from __future__ import annotations

from ..kick.io import Kick
from .interpolate import SWING_PROFILES


def first_strike(kick: Kick) -> int | None:
    """Index of the first element whose profile is a swing (any of
    :data:`designer.motion.interpolate.SWING_PROFILES`: ``swing``, ``joint_swing``) and that has an
    element before it (the wind-up it strikes from); None when the kick has none."""
    for i, element in enumerate(kick.elements):
        if i > 0 and element.profile in SWING_PROFILES:
            return i
    return None


def strike_axis(kick: Kick) -> tuple[float, float]:
    """Unit (x, y) along which the kick foot strikes: its travel during the strike element
    (:func:`first_strike`: the first ``swing`` or ``joint_swing`` after another
    element), snapped to forward or sideways (forward when the kick has no strike element)."""
    index = first_strike(kick)
    if index is None:
        return (1.0, 0.0)
    body = f"{kick.kick_foot}_foot"
    p0, p1 = kick.elements[index - 1].pose(body), kick.elements[index].pose(body)
    dx, dy = p1.x - p0.x, p1.y - p0.y
    if abs(dy) > abs(dx):
        return (0.0, 1.0 if dy > 0 else -1.0)
    return (1.0 if dx >= 0 else -1.0, 0.0)
