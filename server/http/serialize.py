"""JSON forms of the core's objects, as the API sends them (units in every name or key)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from designer.kick.io import Kick
from designer.motion.trajectory import Trajectory
from designer.robot.platform import Robot

from ..store import StoredKick


def _floats(a: np.ndarray, digits: int = 6) -> list[Any]:
    rounded: list[Any] = np.round(np.asarray(a, dtype=float), digits).tolist()
    return rounded


def trajectory_json(kick: Kick, traj: Trajectory) -> dict[str, Any]:
    """A trajectory as JSON: s, rad, m; poses are (x, y, z, roll, pitch, yaw) in m and rad, in
    the stance frame."""
    return {
        "kick": kick.name,
        "robot": kick.robot,
        "rate_hz": traj.rate,
        "duration_s": float(traj.t[-1]),
        "joint_names": list(traj.joint_names),
        "units": {"t": "s", "q": "rad", "com": "m", "zmp": "m", "poses": "m, rad"},
        "t": _floats(traj.t),
        "q": _floats(traj.q),
        "com": _floats(traj.com),
        "zmp": _floats(traj.zmp),
        "left_foot": _floats(traj.left_foot),
        "torso": _floats(traj.torso),
        "right_foot": _floats(traj.right_foot),
        "element": traj.element.astype(int).tolist(),
        "boundaries": _floats(traj.boundaries),
        "reachable": traj.reachable.astype(bool).tolist(),
    }


def robot_summary(robot: Robot) -> dict[str, Any]:
    """A platform in one line: id, name, size class, mass (kg), leg length (m), rate (Hz)."""
    spec = robot.spec
    return {
        "id": robot.id,
        "name": spec.name,
        "size_class": spec.size_class,
        "mass_kg": round(robot.mass, 4),
        "leg_length_m": round(robot.leg_length, 4),
        "control_rate_hz": spec.control_rate_hz,
    }


def robot_detail(robot: Robot) -> dict[str, Any]:
    """A platform in full: servo, margins (m), joints with limits and stance (deg), legs, stance
    poses (stance frame, m and deg), foot polygon (m) and ball."""
    spec = robot.spec
    return robot_summary(robot) | {
        "servo": spec.servo.model_dump(),
        "com_margin_m": spec.com_margin_m,
        "fall_height_m": spec.fall_height_m,
        "joints": [
            {
                "name": n,
                "lower_deg": round(math.degrees(lo), 4),
                "upper_deg": round(math.degrees(hi), 4),
                "stance_deg": round(math.degrees(q), 4),
            }
            for n, lo, hi, q in zip(
                robot.joint_names, robot.lower, robot.upper, robot.q_stance, strict=True
            )
        ],
        "legs": {"left": spec.legs.left, "right": spec.legs.right, "ik": spec.legs.ik},
        "stance": {
            b: robot.stance_pose(b).model_dump() for b in ("left_foot", "torso", "right_foot")
        },
        "foot_polygon_m": [list(p) for p in spec.foot.polygon],
        "ball": robot.ball.model_dump(),
        "surface": robot.surface.model_dump(),
    }


WALK_KICK_STEPS = 3
"""A walk-kick file's steps: support, kick and close-up
(``designer.kick.walk_spec.WalkKickSpec``)."""


def kick_entry(
    stored: StoredKick, last: dict[str, Any] | None, robot: Robot | None = None
) -> dict[str, Any]:
    """A stored kick as the listing shows it; ``last`` is its last simulation, if any.

    ``elements`` counts the element table, ``steps`` a walk-kick's step sequence (None for
    the others); ``duration_s`` is the element table's, or a walk-kick's sequence at
    ``robot``'s walk period (:meth:`designer.kick.walk_spec.WalkKickSpec.duration`; None without
    the robot)."""
    k = stored.kick
    if last is not None:
        last = last | {"current": last.get("revision") == stored.revision}
    duration: float | None = round(k.duration, 6)
    steps = None
    if k.walk is not None:
        steps = WALK_KICK_STEPS
        period = robot.spec.walk.t_step_s if robot is not None else None
        duration = round(k.walk.duration(period), 6) if period is not None else None
    return {
        "robot": stored.robot,
        "name": stored.name,
        "revision": stored.revision,
        "type": k.type,
        "kick_foot": k.kick_foot,
        "description": k.description,
        "elements": len(k.elements),
        "steps": steps,
        "duration_s": duration,
        "modified": stored.modified,
        "last_simulation": last,
        "editor": f"/open/{stored.robot}/{stored.name}",
    }
