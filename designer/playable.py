"""Which kick types this version can play: the controllers that exist.

The format names the paper's three controllers (``stationary``, ``walk_kick``, ``preview``). The
stationary kick plays its element table; a ``walk_kick`` with its step sequence (format 2,
``walk``) plays inside the walk (``kick-designer play``; ``export`` writes its joint targets from
a standing start). A ``walk_kick`` that is only an element table, and a ``preview`` kick (issue
11), are still valid element tables, but nothing may play, simulate or export them as if they
were stationary.
"""

from __future__ import annotations

from .errors import NotPlayableError, Problem
from .kickfile import Kick

PLAYABLE_TYPES: frozenset[str] = frozenset({"stationary", "walk_kick"})
"""Kick types with a controller in this version (``walk_kick``: with its ``walk`` sequence)."""


def not_playable(kick: Kick) -> Problem | None:
    """A warning for a kick whose type has no controller yet (path ``type``), else None."""
    if kick.type == "stationary" or kick.is_walk_kick:
        return None
    if kick.type == "walk_kick":
        return Problem(
            "type",
            "type 'walk_kick' is not yet playable as an element table: the walk-kick controller "
            "plays the step sequence of format kick-designer.kick/2 (field 'walk'), which this "
            "file lacks, so it is checked as an element table and cannot be simulated or exported",
            severity="warning",
        )
    return Problem(
        "type",
        f"type {kick.type!r} is not yet playable: this version has only the stationary kick "
        f"controller, so the kick is checked as an element table (without the stationary COM "
        f"rule) and cannot be simulated or exported",
        severity="warning",
    )


def walk_kick_elsewhere(kick: Kick) -> str | None:
    """Why a walk-kick (format 2) cannot be simulated or exported as an element table, or None."""
    if not kick.is_walk_kick:
        return None
    return (
        f"{kick.name} is a walk-kick (type 'walk_kick'): it plays inside the walk, not as an "
        "element table: use `kick-designer play FILE` (its joint targets from a standing start: "
        "designer.walkkick_motion.walk_kick_motion)"
    )


def check_playable(kick: Kick) -> None:
    """:class:`designer.errors.NotPlayableError` for a kick the stationary controller cannot
    play: a type without a controller yet, or a walk-kick (it plays inside the walk)."""
    problem = not_playable(kick)
    if problem is not None:
        raise NotPlayableError(problem.message)
    elsewhere = walk_kick_elsewhere(kick)
    if elsewhere is not None:
        raise NotPlayableError(elsewhere)
