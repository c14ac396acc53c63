"""kick-designer core library: kick files, platforms, kinematics, ZMP, controllers, simulation.

Public API::

    from designer import load_kick, load_robot, generate
    kick = load_kick("kicks/darwin_op/front_right.json")
    robot = load_robot(kick.robot)
    traj = generate(kick, robot, rate=100)

The names below load on first use (a module ``__getattr__``), so that importing a part of the
library (``designer.errors``, the command line's ``--help``) loads only what that part needs.

Holds the core library; its modules and packages import ``designer`` itself, the standard
library and the numeric and robotics libraries (numpy, scipy, pydantic, PyYAML, MuJoCo,
pinocchio; matplotlib, imageio, tqdm and ray inside the functions that need them), never
``server`` (the command line's ``serve`` and ``meshes`` load it inside their ``run``).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .errors import KickDesignerError, KickFileError, PlatformError, Problem, UnknownRobotError
    from .kick.io import Element, Kick, dump_kick, load_kick, parse_kick, save_kick
    from .kick.mirror import mirror_kick
    from .kick.model import Pose
    from .motion.trajectory import Trajectory, generate
    from .robot.platform import Robot, list_robots, load_robot
    from .validate.report import Report, check_file, validate_kick

_MODULE_OF = {
    "Element": "kick.io",
    "Kick": "kick.io",
    "KickDesignerError": "errors",
    "KickFileError": "errors",
    "PlatformError": "errors",
    "Pose": "kick.model",
    "Problem": "errors",
    "Report": "validate.report",
    "Robot": "robot.platform",
    "Trajectory": "motion.trajectory",
    "UnknownRobotError": "errors",
    "check_file": "validate.report",
    "dump_kick": "kick.io",
    "generate": "motion.trajectory",
    "list_robots": "robot.platform",
    "load_kick": "kick.io",
    "load_robot": "robot.platform",
    "mirror_kick": "kick.mirror",
    "parse_kick": "kick.io",
    "save_kick": "kick.io",
    "validate_kick": "validate.report",
}
"""Each public name and the module of ``designer`` that defines it."""

__all__ = [
    "Element",
    "Kick",
    "KickDesignerError",
    "KickFileError",
    "PlatformError",
    "Pose",
    "Problem",
    "Report",
    "Robot",
    "Trajectory",
    "UnknownRobotError",
    "check_file",
    "dump_kick",
    "generate",
    "list_robots",
    "load_kick",
    "load_robot",
    "mirror_kick",
    "parse_kick",
    "save_kick",
    "validate_kick",
]
"""The public API: the names of :data:`_MODULE_OF`."""


def __getattr__(name: str) -> Any:
    """The public ``name``, imported from its module on first use (then kept here)."""
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
