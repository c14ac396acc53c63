"""One walking step (the paper's equation 2), as the planner makes it and the queue plays it.

``STEP_i = {SF_i, L_i, R_i, L_{i+1}, R_{i+1}, t_STEP^i}`` plus what the analytic COM of
:mod:`designer.walk.analytic_zmp` needs: the torso points ``C_i`` (start) and ``C_{i+1}``
(end), where the ZMP ramps start and end, and the support point (ZMP in single support). All
poses are planar ``(x, y, yaw)`` in m, m, rad in the walk's world frame
(:mod:`designer.walk.se2`); feet are sole centres.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Side = Literal["left", "right"]
Pose2 = tuple[float, float, float]


def other(side: Side) -> Side:
    """The other foot."""
    return "right" if side == "left" else "left"


STEP_NAMES = {
    "start": "start (weight shift)",
    "walk": "walk step",
    "kick_support": "support step",
    "kick": "kick step",
    "kick_after": "close-up step",
    "stop": "stop step",
}
"""How messages and the editor's step table name each ``Step.kind``."""


@dataclass(frozen=True)
class Step:
    """A step: ``support`` foot stays, the other swings from its start to its end pose.

    ``period`` t_STEP (s); ``left_start``/``right_start`` and ``left_end``/``right_end`` the
    feet (L_i, R_i, L_{i+1}, R_{i+1}); ``torso_start``/``torso_end`` C_i and C_{i+1} (x, y of
    the COM point, yaw of the torso); ``zmp`` the support point (x, y), m; ``step_height`` the
    swing foot's lift at mid-swing (m; 0 for a weight shift in place); ``ph_single`` the
    single-support phase (φ1, φ2); ``kind`` a label (``walk``, ``start``, ``stop``,
    ``kick``, ...). A kick step (the walk-kick, paper section IV) also has ``via``: the swing
    foot's planar pose where it meets the ball, reached at single-support phase
    ``strike_phase`` at its peak speed (:func:`designer.walk.swing.foot_poses`).
    """

    support: Side
    period: float
    left_start: Pose2
    right_start: Pose2
    left_end: Pose2
    right_end: Pose2
    torso_start: Pose2
    torso_end: Pose2
    zmp: tuple[float, float]
    step_height: float
    ph_single: tuple[float, float]
    kind: str = "walk"
    via: Pose2 | None = None
    strike_phase: float = 0.6

    @property
    def swing(self) -> Side:
        """The foot that moves."""
        return other(self.support)

    @property
    def name(self) -> str:
        """The step's name (:data:`STEP_NAMES`; its ``kind`` if unnamed)."""
        return STEP_NAMES.get(self.kind, self.kind)

    def foot_start(self, side: Side) -> Pose2:
        return self.left_start if side == "left" else self.right_start

    def foot_end(self, side: Side) -> Pose2:
        return self.left_end if side == "left" else self.right_end
