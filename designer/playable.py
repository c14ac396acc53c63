"""Which kick types this version can play, and by which controller.

The format names the paper's three controllers (``stationary``, ``walk_kick``, ``preview``).
Two play kick files: the stationary kick controller (:mod:`designer.controllers.stationary`:
``simulate``, ``export``, the API and the editor) plays ``stationary`` kicks, and the hybrid
controller (:mod:`designer.controllers.hybrid`: the analytic walk with the ZMP preview
sub-controller, ``kick-designer walk --preview-kick TIME FILE``) plays ``preview`` kicks from the
walk. The walk-kick (paper IV) is built into the walk (``walk --kick TIME FOOT``) and plays no
kick file, so a ``walk_kick`` file is still only an element table. A kick is refused by a
consumer whose controller does not play its type, with the reason and where it is played.
"""

from __future__ import annotations

from .errors import NotPlayableError, Problem
from .kickfile import Kick

PLAYABLE_TYPES: frozenset[str] = frozenset({"stationary", "preview"})
"""Kick types some controller of this version plays."""

PLAYED_BY: dict[str, str] = {
    "stationary": "the stationary kick controller (kick-designer simulate, export, the editor)",
    "preview": "the hybrid walk controller (kick-designer walk --preview-kick TIME FILE)",
}
"""Where each playable type is played."""


def not_playable(kick: Kick) -> Problem | None:
    """A warning for a kick whose type no controller plays (path ``type``), else None."""
    if kick.type in PLAYABLE_TYPES:
        return None
    return Problem(
        "type",
        f"type {kick.type!r} is not yet playable: this version plays 'stationary' kicks with the"
        f" stationary kick controller and 'preview' kicks from the walk, so the kick is checked"
        f" as an element table (without a COM rule) and cannot be simulated or exported",
        severity="warning",
    )


def check_playable(kick: Kick, controller: str = "stationary") -> None:
    """:class:`designer.errors.NotPlayableError` unless ``controller`` (a key of
    :data:`PLAYED_BY`; default the stationary one, which ``simulate``, ``export``, the API and
    the editor use) plays ``kick``'s type."""
    problem = not_playable(kick)
    if problem is not None:
        raise NotPlayableError(problem.message)
    if kick.type != controller:
        raise NotPlayableError(
            f"type {kick.type!r} is played by {PLAYED_BY[kick.type]}, not by"
            f" {PLAYED_BY.get(controller, controller)}"
        )
