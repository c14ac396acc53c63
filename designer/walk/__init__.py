"""The analytic-ZMP walk (paper section V.A): per-step ZMP and COM (:mod:`.zmp`), steps
(:mod:`.step`), the step planner (:mod:`.planner`), the step queue with its COM handover
(:mod:`.queue`), swing feet (:mod:`.swing`), sampled poses (:mod:`.sample`) and the
controller (:mod:`.controller`); its kicks: the walk-kick step sequence (:mod:`.kick`), a
walk-kick file's sequence as that step sequence and back (:mod:`.kick_spec`), the alignment to a
ball (:mod:`.align`) and a walk-kick's motion from a standing start with its rule
(:mod:`.kick_motion`).

May import: designer's base modules (errors, cache, frames), the kick (:mod:`designer.kick`),
the robot (:mod:`designer.robot`), the motion (:mod:`designer.motion`),
the feedback (:mod:`designer.feedback`: the gyro feedback channel, the sensors it reads); not
:mod:`designer.sim` (no MuJoCo run)."""

from .analytic_zmp import ComSegment, ComState, continuous_segment, nominal_segment
from .controller import WalkController, joint_targets
from .planner import StepPlanner
from .queue import Handover, Played, StepQueue
from .step import Step
from .walk_errors import WalkCommandError, WalkError

__all__ = [
    "ComSegment",
    "ComState",
    "Handover",
    "Played",
    "Step",
    "StepPlanner",
    "StepQueue",
    "WalkCommandError",
    "WalkController",
    "WalkError",
    "continuous_segment",
    "joint_targets",
    "nominal_segment",
]
