"""Which kick types this version can play: the controllers that exist.

The format names the paper's three controllers (``stationary``, ``walk_kick``, ``preview``); only
the stationary kick controller exists so far (the walk-kick and the preview kick are issues 10 and
11). A kick of another type is still a valid element table, but nothing may play, simulate or
export it under its label as if it were stationary.
"""

from __future__ import annotations

from .errors import NotPlayableError, Problem
from .kickfile import Kick

PLAYABLE_TYPES: frozenset[str] = frozenset({"stationary"})
"""Kick types with a controller in this version."""


def not_playable(kick: Kick) -> Problem | None:
    """A warning for a kick whose type has no controller yet (path ``type``), else None."""
    if kick.type in PLAYABLE_TYPES:
        return None
    return Problem(
        "type",
        f"type {kick.type!r} is not yet playable: this version has only the stationary kick "
        f"controller, so the kick is checked as an element table (without the stationary COM "
        f"rule) and cannot be simulated or exported",
        severity="warning",
    )


def check_playable(kick: Kick) -> None:
    """:class:`designer.errors.NotPlayableError` for a kick whose type has no controller yet."""
    problem = not_playable(kick)
    if problem is not None:
        raise NotPlayableError(problem.message)
