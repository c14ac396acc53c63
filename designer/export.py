"""Headless export of a generated kick for a robot's motion player.

* ``csv``: header ``time,<joint names in model.xml order>``; seconds and radians, one row a sample.
* ``json``: ``{"format": "kick-designer.trajectory/1", "kick": ..., "robot": ..., "rate_hz": ...,
  "joint_names": [...], "time_s": [...], "q_rad": [[...]...], "com_m": [[x, y, z]...],
  "zmp_m": [[x, y]...], "element": [...]}``.
* ``npz``: arrays ``time_s``, ``q_rad``, ``com_m``, ``zmp_m``, ``element``, and ``joint_names``,
  ``meta`` (the same metadata as JSON text).
"""

from __future__ import annotations

import io
import json
from typing import Any, Literal

import numpy as np

from .errors import ExportFormatError
from .kickfile import Kick
from .playable import check_playable
from .trajectory import Trajectory

TRAJECTORY_FORMAT = "kick-designer.trajectory/1"
ExportFormat = Literal["csv", "json", "npz"]
FORMATS: tuple[ExportFormat, ...] = ("csv", "json", "npz")


def metadata(kick: Kick, traj: Trajectory) -> dict[str, Any]:
    """What the kick is, beside its samples."""
    return {
        "format": TRAJECTORY_FORMAT,
        "kick": kick.name,
        "robot": kick.robot,
        "type": kick.type,
        "kick_foot": kick.kick_foot,
        "rate_hz": traj.rate,
        "duration_s": float(traj.t[-1]),
        "samples": len(traj.t),
        "units": {"time": "s", "q": "rad", "com": "m", "zmp": "m"},
    }


def to_csv(traj: Trajectory) -> str:
    buf = io.StringIO()
    data = np.column_stack([traj.t, traj.q]) + 0.0  # no "-0" in the file
    np.savetxt(
        buf,
        data,
        delimiter=",",
        fmt="%.9g",
        header="time," + ",".join(traj.joint_names),
        comments="",
    )
    return buf.getvalue()


def to_json(kick: Kick, traj: Trajectory) -> str:
    doc = metadata(kick, traj) | {
        "joint_names": list(traj.joint_names),
        "time_s": np.round(traj.t, 9).tolist(),
        "q_rad": np.round(traj.q, 9).tolist(),
        "com_m": np.round(traj.com, 9).tolist(),
        "zmp_m": np.round(traj.zmp, 9).tolist(),
        "element": traj.element.astype(int).tolist(),
    }
    return json.dumps(doc, separators=(",", ":")) + "\n"


def to_npz(kick: Kick, traj: Trajectory) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(
        buf,
        time_s=traj.t,
        q_rad=traj.q,
        com_m=traj.com,
        zmp_m=traj.zmp,
        element=traj.element.astype(np.int32),
        joint_names=np.array(traj.joint_names),
        meta=np.array(json.dumps(metadata(kick, traj))),
    )
    return buf.getvalue()


def export_bytes(kick: Kick, traj: Trajectory, fmt: ExportFormat) -> bytes:
    """The trajectory in format ``fmt`` (see module docstring);
    :class:`designer.errors.NotPlayableError` for a type without a controller yet."""
    check_playable(kick)
    if fmt == "csv":
        return to_csv(traj).encode()
    if fmt == "json":
        return to_json(kick, traj).encode()
    if fmt == "npz":
        return to_npz(kick, traj)
    raise ExportFormatError(fmt, FORMATS)
