"""Which kick types this version can play, and by which controller.

The format names the paper's three controllers (``stationary``, ``walk_kick``, ``preview``), and
each has one now:

- ``stationary``: the stationary kick controller (:mod:`designer.controllers.stationary`:
  ``simulate``, ``export``, the API and the editor) plays its element table; ``kick-designer
  play FILE`` walks to the ball, stops the walk and plays it with the same controller
  (:class:`designer.controllers.approach.StationaryApproach`);
- ``walk_kick``: with its step sequence (format 2, field ``walk``) it plays inside the walk
  (``kick-designer play FILE``; its joint targets from a standing start:
  :func:`designer.walk.kick_motion.walk_kick_motion`); a ``walk_kick`` that is only an element
  table is not playable;
- ``preview``: the hybrid controller (:mod:`designer.preview.hybrid`: the analytic walk with
  the ZMP preview sub-controller, ``kick-designer walk --preview-kick TIME FILE``, and
  ``kick-designer play FILE`` aligned to the ball) plays it from the walk.

A kick is refused by a consumer whose controller does not play it, with the reason and where it
is played.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import NotPlayableError, Problem
from .io import Kick

if TYPE_CHECKING:  # an annotation only: the kick stays below the robot model
    from ..robot.platform import Robot

PLAYABLE_TYPES: frozenset[str] = frozenset({"stationary", "walk_kick", "preview"})
"""Kick types some controller of this version plays (``walk_kick``: with its ``walk`` sequence)."""

PLAYED_BY: dict[str, str] = {
    "stationary": (
        "the stationary kick controller (kick-designer simulate, export, the editor; from the"
        " walk after a stop: kick-designer play FILE)"
    ),
    "walk_kick": (
        "the walk (kick-designer play FILE; its joint targets from a standing start: the"
        " editor's timeline)"
    ),
    "preview": (
        "the hybrid walk controller (kick-designer play FILE, kick-designer walk"
        " --preview-kick TIME FILE)"
    ),
}
"""Where each playable type is played."""


def not_playable(kick: Kick) -> Problem | None:
    """A warning for a kick that no controller plays (path ``type``), else None."""
    if kick.type == "walk_kick" and not kick.is_walk_kick:
        return Problem(
            "type",
            "type 'walk_kick' is not yet playable as an element table: the walk-kick controller "
            "plays the step sequence of format kick-designer.kick/2 (field 'walk'), which this "
            "file lacks, so it is checked as an element table and cannot be simulated or exported",
            severity="warning",
        )
    if kick.type in PLAYABLE_TYPES:
        return None
    return Problem(
        "type",
        f"type {kick.type!r} is not yet playable: no controller of this version plays it, so the"
        f" kick is checked as an element table (without a COM rule) and cannot be simulated or"
        f" exported",
        severity="warning",
    )


def walk_kick_elsewhere(kick: Kick) -> str | None:
    """Why a walk-kick (format 2) cannot be simulated or exported as an element table, or None."""
    if not kick.is_walk_kick:
        return None
    return (
        f"{kick.name} is a walk-kick (type 'walk_kick'): it plays inside the walk, not as an "
        "element table: use `kick-designer play FILE` (its joint targets from a standing start: "
        "the editor's timeline)"
    )


def check_playable(kick: Kick, controller: str = "stationary") -> None:
    """:class:`designer.errors.NotPlayableError` unless ``controller`` (a key of
    :data:`PLAYED_BY`; default the stationary one, which ``simulate``, ``export``, the API and
    the editor use) plays ``kick``."""
    problem = not_playable(kick)
    if problem is not None:
        raise NotPlayableError(problem.message)
    if kick.type == controller:
        return
    elsewhere = walk_kick_elsewhere(kick)
    if elsewhere is not None:
        raise NotPlayableError(elsewhere)
    raise NotPlayableError(
        f"type {kick.type!r} is played by {PLAYED_BY[kick.type]}, not by"
        f" {PLAYED_BY.get(controller, controller)}"
    )


WALK_FIELDS = (
    "step_limit_x_m",
    "step_limit_y_m",
    "step_limit_yaw_deg",
    "step_delta_x_m",
    "step_delta_y_m",
    "step_delta_yaw_deg",
)
"""The ``[walk]`` figures the walk needs (its velocity limits and accelerations, per step)."""


def walk_refusal(robot: Robot) -> str | None:
    """Why ``robot`` cannot walk (its ``[walk]`` lacks a velocity limit or delta), or None when
    it can: the one message of ``play``, the live walk and validation."""
    if all(getattr(robot.spec.walk, name) is not None for name in WALK_FIELDS):
        return None
    return f"{robot.id} does not walk: its [walk] has no velocity limits"
