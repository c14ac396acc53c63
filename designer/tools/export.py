"""Headless export of a generated kick for a robot's motion player.

Joint values come in one of two unit systems (``units``):

* ``model`` (default): the model's joint names (``model.xml`` order) and angles in radians, zero
  at the straight pose, MJCF axes;
* ``robot``: the robot's own joint names, signs, zeros and servo units from the platform's
  ``[joint_map]`` (:mod:`designer.robot.joint_map`): DARwIn-OP and OP3 in Dynamixel position ticks,
  NAO and NimbRo-OP2X in radians of their own conventions.

Formats:

* ``csv``: header ``time,<joint names>``; seconds, then one column a joint (radians, or integer
  ticks), one row a sample.
* ``json``: ``{"format": "kick-designer.trajectory/1", "kick": ..., "robot": ..., "rate_hz": ...,
  "units": {...}, "joint_units": "model"|"robot", "joint_names": [...], "time_s": [...],
  "q_rad": [[...]...] (model units) or "q_robot": [[...]...] and "joint_map": {...} (robot
  units), "com_m": [[x, y, z]...], "zmp_m": [[x, y]...], "element": [...]}``.
* ``npz``: arrays ``time_s``, ``q_rad`` or ``q_robot``, ``com_m``, ``zmp_m``, ``element``,
  ``joint_names`` (and ``model_joint_names`` in robot units), ``meta`` (the JSON metadata).
* ``ros2``: a ROS 2 ``trajectory_msgs/msg/JointTrajectory`` as YAML (``header``,
  ``joint_names``, ``points`` with ``positions`` in rad, ``velocities`` in rad/s and
  ``time_from_start`` ``{sec, nanosec}``), what ``ros2 topic pub`` and a
  ``joint_trajectory_controller`` take. ROS joints are in radians (REP 103) whatever the
  servos take: in robot units the robot's names, signs and zeros apply, never ticks.
"""

from __future__ import annotations

import io
import json
from typing import Any, Literal

import numpy as np
import yaml

from ..errors import ExportFormatError, OptionError
from ..frames import FloatArray
from ..kick.io import Kick
from ..kick.playable import check_playable
from ..motion.trajectory import Trajectory
from ..robot.joint_map import JointMap, JointMapError

TRAJECTORY_FORMAT = "kick-designer.trajectory/1"
ExportFormat = Literal["csv", "json", "npz", "ros2"]
FORMATS: tuple[ExportFormat, ...] = ("csv", "json", "npz", "ros2")
MEDIA_TYPES: dict[str, str] = {
    "csv": "text/csv",
    "json": "application/json",
    "npz": "application/zip",
    "ros2": "application/yaml",
}
"""The HTTP media type of each format."""
EXTENSIONS: dict[str, str] = {"csv": "csv", "json": "json", "npz": "npz", "ros2": "yaml"}
"""The file name extension of each format."""
ExportUnits = Literal["model", "robot"]
UNITS: tuple[ExportUnits, ...] = ("model", "robot")
ROS_MESSAGE = "trajectory_msgs/msg/JointTrajectory"


def metadata(kick: Kick, traj: Trajectory, joint_map: JointMap | None = None) -> dict[str, Any]:
    """What the kick is, beside its samples; ``joint_map`` given: the export is in robot
    units."""
    q_unit = "rad" if joint_map is None else joint_map.units
    return {
        "format": TRAJECTORY_FORMAT,
        "kick": kick.name,
        "robot": kick.robot,
        "type": kick.type,
        "kick_foot": kick.kick_foot,
        "rate_hz": traj.rate,
        "duration_s": float(traj.t[-1]),
        "samples": len(traj.t),
        "units": {"time": "s", "q": q_unit, "com": "m", "zmp": "m"},
        "joint_units": "model" if joint_map is None else "robot",
    }


def _values(traj: Trajectory, joint_map: JointMap | None) -> np.ndarray:
    """Joint values (n, joints): model radians, or the robot's units."""
    if joint_map is None:
        return np.asarray(traj.q)
    return joint_map.to_robot(traj.q, traj.t)


def _names(traj: Trajectory, joint_map: JointMap | None) -> tuple[str, ...]:
    return traj.joint_names if joint_map is None else joint_map.names


def to_csv(traj: Trajectory, joint_map: JointMap | None = None) -> str:
    """``time,<joint names>`` then one row a sample (s; rad, or the robot's units)."""
    buf = io.StringIO()
    values = _values(traj, joint_map)
    data = np.column_stack([traj.t, values]) + 0.0  # no "-0" in the file
    joint_fmt = "%d" if values.dtype.kind == "i" else "%.9g"
    np.savetxt(
        buf,
        data,
        delimiter=",",
        fmt=["%.9g"] + [joint_fmt] * values.shape[1],
        header="time," + ",".join(_names(traj, joint_map)),
        comments="",
    )
    return buf.getvalue()


def to_json(kick: Kick, traj: Trajectory, joint_map: JointMap | None = None) -> str:
    doc = metadata(kick, traj, joint_map) | {"joint_names": list(_names(traj, joint_map))}
    doc["time_s"] = np.round(traj.t, 9).tolist()
    values = _values(traj, joint_map)
    if joint_map is None:
        doc["q_rad"] = np.round(values, 9).tolist()
    else:
        doc["joint_map"] = joint_map.describe()
        doc["q_robot"] = values.tolist() if values.dtype.kind == "i" else _rounded(values)
    doc |= {
        "com_m": np.round(traj.com, 9).tolist(),
        "zmp_m": np.round(traj.zmp, 9).tolist(),
        "element": traj.element.astype(int).tolist(),
    }
    return json.dumps(doc, separators=(",", ":")) + "\n"


def _rounded(values: FloatArray) -> list[Any]:
    return list((np.round(values, 9) + 0.0).tolist())


def to_npz(kick: Kick, traj: Trajectory, joint_map: JointMap | None = None) -> bytes:
    buf = io.BytesIO()
    meta = metadata(kick, traj, joint_map)
    arrays: dict[str, Any] = {"time_s": traj.t}
    if joint_map is None:
        arrays["q_rad"] = traj.q
    else:
        meta["joint_map"] = joint_map.describe()
        arrays["q_robot"] = _values(traj, joint_map)
        arrays["model_joint_names"] = np.array(traj.joint_names)
    arrays |= {
        "com_m": traj.com,
        "zmp_m": traj.zmp,
        "element": traj.element.astype(np.int32),
        "joint_names": np.array(_names(traj, joint_map)),
        "meta": np.array(json.dumps(meta)),
    }
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def joint_velocities(traj: Trajectory) -> FloatArray:
    """Model joint velocities (n, joints), rad/s: second-order finite differences of ``q``
    over ``t`` (zeros for fewer than three samples)."""
    if len(traj.t) < 3:
        return np.zeros_like(traj.q)
    return np.gradient(traj.q, traj.t, axis=0, edge_order=2)


def ros2_message(kick: Kick, traj: Trajectory, joint_map: JointMap | None = None) -> dict[str, Any]:
    """The trajectory as a ``trajectory_msgs/msg/JointTrajectory`` (a dict of its fields):
    positions rad, velocities rad/s (the robot's names, signs and zeros with ``joint_map``),
    ``time_from_start`` from the kick's start. ``header.stamp`` 0 means "start on receipt"."""
    q, qd = np.asarray(traj.q), joint_velocities(traj)
    if joint_map is not None:
        q, qd = joint_map.robot_angles(q), joint_map.robot_rates(qd)
    ns = np.rint(np.asarray(traj.t) * 1e9).astype(np.int64)
    positions, velocities = _rounded(q), _rounded(qd)
    points = [
        {
            "positions": positions[i],
            "velocities": velocities[i],
            "accelerations": [],
            "effort": [],
            "time_from_start": {"sec": int(n // 1_000_000_000), "nanosec": int(n % 1_000_000_000)},
        }
        for i, n in enumerate(ns)
    ]
    return {
        "header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
        "joint_names": list(_names(traj, joint_map)),
        "points": points,
    }


def to_ros2_yaml(kick: Kick, traj: Trajectory, joint_map: JointMap | None = None) -> str:
    """:func:`ros2_message` as YAML, with a comment saying what it is and how to send it."""
    units = "model" if joint_map is None else "robot"
    head = (
        f"# {ROS_MESSAGE}: kick {kick.name!r} on {kick.robot} ({units} joint names), "
        f"{len(traj.t)} points at {traj.rate:g} Hz; positions rad, velocities rad/s\n"
        f"# e.g. ros2 topic pub --once <controller>/joint_trajectory {ROS_MESSAGE} "
        '"$(cat this.yaml)"\n'
    )
    body = yaml.safe_dump(
        ros2_message(kick, traj, joint_map), default_flow_style=None, sort_keys=False, width=100
    )
    return head + body


def export_bytes(
    kick: Kick,
    traj: Trajectory,
    fmt: ExportFormat,
    units: ExportUnits = "model",
    joint_map: JointMap | None = None,
    played_by: str = "stationary",
) -> bytes:
    """The trajectory in format ``fmt`` and ``units`` (see module docstring); ``joint_map``
    (the robot's, :attr:`designer.robot.platform.Robot.joint_map`) is needed for ``units="robot"``.
    ``played_by``: the controller whose trajectory ``traj`` is (a key of
    :data:`designer.kick.playable.PLAYED_BY`: ``"preview"`` for a preview kick's hybrid motion,
    :func:`designer.preview.standing_motion.preview_kick_motion`); a kick it does not play is
    refused.

    Raises :class:`designer.errors.NotPlayableError` for a type without a controller yet,
    :class:`designer.errors.ExportFormatError` / :class:`designer.errors.OptionError` for an
    unknown format or units, :class:`designer.robot.joint_map.JointMapError` for robot units without
    a joint map or with a servo value out of range."""
    check_playable(kick, played_by)
    if fmt not in FORMATS:
        raise ExportFormatError(fmt, FORMATS)
    if units not in UNITS:
        raise OptionError("units", f"units {units!r}: choose one of {', '.join(UNITS)}")
    mapping = None
    if units == "robot":
        if joint_map is None:
            raise JointMapError(
                "units",
                f"robot {kick.robot} has no [joint_map] in its platform.toml: export it in"
                " model units",
            )
        mapping = joint_map
    if fmt == "csv":
        return to_csv(traj, mapping).encode()
    if fmt == "json":
        return to_json(kick, traj, mapping).encode()
    if fmt == "npz":
        return to_npz(kick, traj, mapping)
    return to_ros2_yaml(kick, traj, mapping).encode()


def download_name(robot: str, kick: str, fmt: ExportFormat, units: ExportUnits = "model") -> str:
    """The file name an export is offered under: ``<robot>_<kick>[_robot].<extension>``
    (robot ids and kick names are ``[a-z0-9_-]``, safe in a header)."""
    suffix = "_robot" if units == "robot" else ""
    return f"{robot}_{kick}{suffix}.{EXTENSIONS[fmt]}"
