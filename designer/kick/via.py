"""Via poses (format 4): poses an element's swing foot or torso passes through between the
element's start and end, at a fraction of its duration (:class:`ViaPose`), and the rules they
follow beyond their own fields (:func:`via_problems`).

A via pose is a :class:`~designer.kick.model.Pose` like an element's target poses: the pose of
the sole centre (site ``left_sole`` / ``right_sole``) or of site ``torso`` in the stance frame,
metres and degrees. :mod:`designer.motion.via_path` draws the body's path through them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from pydantic import BaseModel, Field

from ..errors import Problem
from .model import STRICT, Pose

if TYPE_CHECKING:
    from .io import Element, Kick

MAX_VIA = 16
"""Via poses an element may carry (all bodies together)."""
MIN_VIA_GAP = 0.01
"""The least gap between two via times of one body, and from a via time to the element's
start (0) or end (1): a fraction of the element's duration."""
VIA_PROFILES = ("smooth", "swing")
"""The profiles an element with via poses may have (the others move a body on a fixed shape:
``linear`` at constant speed, ``step`` by a jump, ``joint_swing`` in joint space)."""
ViaBody = Literal["left_foot", "torso", "right_foot"]


class ViaPose(BaseModel):
    """A pose one body passes through at ``t`` (a fraction of the element's duration)."""

    model_config = STRICT

    t: float = Field(
        ge=MIN_VIA_GAP,
        le=1.0 - MIN_VIA_GAP,
        description=(
            "when the body passes the pose: a fraction of the element's duration, in "
            f"[{MIN_VIA_GAP:g}, {1 - MIN_VIA_GAP:g}] (0 its start, 1 its end)"
        ),
    )
    body: ViaBody = Field(
        description=(
            "the body: the element's swing foot ('left_foot' or 'right_foot', the one not in "
            "support; none in double support) or the 'torso'"
        )
    )
    pose: Pose = Field(
        description=(
            "the body's pose at t (sole centre or site torso), stance frame, metres and degrees"
        )
    )


def swing_foot(support: str) -> str | None:
    """The foot off the ground in an element of ``support`` (None in double support)."""
    return {"left": "right_foot", "right": "left_foot"}.get(support)


def via_bodies(support: str) -> tuple[str, ...]:
    """The bodies an element of ``support`` may give via poses: its swing foot and the torso."""
    foot = swing_foot(support)
    return ("torso",) if foot is None else (foot, "torso")


def _element_via_problems(i: int, e: Element) -> list[Problem]:
    """The via rules element ``i`` breaks: its profile, each via's body, each body's times in
    increasing order at least :data:`MIN_VIA_GAP` apart."""
    found: list[Problem] = []
    where = f"elements[{i}]"
    if e.profile not in VIA_PROFILES:
        found.append(
            Problem(
                f"{where}.profile",
                f"{e.profile!r} with via poses: an element with via poses has profile "
                + " or ".join(repr(p) for p in VIA_PROFILES),
                element=i,
            )
        )
    last: dict[str, float] = {}
    allowed = via_bodies(e.support)
    for j, via in enumerate(e.via):
        path = f"{where}.via[{j}]"
        if via.body not in allowed:
            found.append(
                Problem(
                    f"{path}.body",
                    f"{via.body!r} stands on the ground in this element (support "
                    f"{e.support!r}): via poses are for {' and '.join(map(repr, allowed))}",
                    element=i,
                )
            )
        before = last.get(via.body)
        if before is not None and via.t < before + MIN_VIA_GAP - 1e-12:
            found.append(
                Problem(
                    f"{path}.t",
                    f"{via.t:g} breaks the rule: a body's via times increase, each at least "
                    f"{MIN_VIA_GAP:g} after the one before ({before:g})",
                    element=i,
                )
            )
        last[via.body] = max(via.t, before if before is not None else via.t)
    return found


def via_problems(kick: Kick) -> list[Problem]:
    """The via rules the kick's elements break, with paths (``elements[2].via[1].t``): those of
    each element, and via poses only in a ``stationary`` kick (the controller that plays the
    element table as :mod:`designer.motion.trajectory` samples it)."""
    found = [p for i, e in enumerate(kick.elements) if e.via for p in _element_via_problems(i, e)]
    if kick.type != "stationary":
        found += [
            Problem(
                f"elements[{i}].via",
                f"via poses in a {kick.type!r} kick: only the stationary kick controller plays "
                "them (the walk plays its own swing)",
                element=i,
            )
            for i, e in enumerate(kick.elements)
            if e.via
        ]
    return found
