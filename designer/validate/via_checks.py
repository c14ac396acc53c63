"""The check of a kick's via poses (format 4, :mod:`designer.kick.via`) on its trajectory: each
via pose within the legs' reach where the trajectory passes it, named by its JSON path
(``elements[4].via[0]``) beside the element's own reach problem, so that the editor marks the
via pose to move."""

from __future__ import annotations

import numpy as np

from ..errors import Problem
from ..kick.io import Kick
from ..motion.trajectory import Trajectory
from ..robot.platform import Robot

SIDES = {"left_foot": ("left",), "right_foot": ("right",), "torso": ("left", "right")}
"""The legs a via pose of each body moves."""


def check_via_reach(
    kick: Kick, robot: Robot, traj: Trajectory, straighten: bool = False
) -> list[Problem]:
    """One problem per via pose a leg does not reach at the sample nearest its time (an error;
    with ``straighten``, a leg only beyond its length is a warning: it points at the pose)."""
    problems = []
    for i, e in enumerate(kick.elements):
        for j, via in enumerate(e.via):
            t = float(traj.boundaries[i]) + via.t * e.duration
            s = int(np.clip(round(t * traj.rate), 0, len(traj.t) - 1))
            for side in SIDES[via.body]:
                sol = traj.legs[side]
                if sol.reachable[s]:
                    continue
                needed = float(sol.needed[s])
                beyond = needed > sol.reach
                rule = (
                    f"the {side} leg would need {needed:.3f} m, its reach is {sol.reach:.3f} m"
                    if beyond
                    else f"no configuration of the {side} leg reaches it"
                )
                problems.append(
                    Problem(
                        f"elements[{i}].via[{j}]",
                        f"the {via.body.replace('_', ' ')} via pose at t={t:.2f} s is "
                        f"unreachable for {robot.id}: {rule}",
                        severity="warning" if beyond and straighten else "error",
                        element=i,
                    )
                )
    return problems
