"""Which element of a kick is its strike: one rule for the simulator's ball placement and the
tuner's search."""

from __future__ import annotations

from .interpolate import SWING_PROFILES
from .kickfile import Kick


def first_strike(kick: Kick) -> int | None:
    """Index of the first element whose profile is a swing (any of
    :data:`designer.interpolate.SWING_PROFILES`: ``swing``, ``joint_swing``) and that has an
    element before it (the wind-up it strikes from); None when the kick has none."""
    for i, element in enumerate(kick.elements):
        if i > 0 and element.profile in SWING_PROFILES:
            return i
    return None
