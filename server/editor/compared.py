"""A second kick shown beside the edited one (*Compare with*): which, its preview, and the two
side by side (s, m, stance frame).

The kick compared is another kick of the tab's robot in the store, or an earlier version of the
edited kick from its history; its trajectory is generated and validated once when it is picked
(within :mod:`designer.limits`, as every preview), then drawn at the timeline's time as a ghost
robot with its COM and ZMP, in the plots in a second colour, and in a table beside the edited
kick's figures (:func:`side_by_side`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from designer.frames import FloatArray
from designer.kick.io import Kick
from designer.motion.trajectory import Trajectory
from designer.validate.report import Report

from .markdown import Markdown, join, md

NONE = "nothing"
"""The *Compare with* choice that shows no second kick."""
HISTORY_PREFIX = "earlier: "
"""Starts the *Compare with* label of an earlier version of the edited kick."""


@dataclass(frozen=True)
class Compared:
    """The kick compared: its label in the picker, the kick, its preview trajectory and its
    validation."""

    label: str
    kick: Kick
    traj: Trajectory
    report: Report


def sample_at(traj: Trajectory, t: float) -> int:
    """``traj``'s sample at time ``t`` (s; its last after its end)."""
    return int(np.clip(round(t * traj.rate), 0, len(traj.t) - 1))


def held_at(traj: Trajectory, values: FloatArray, t: FloatArray) -> FloatArray:
    """``values`` (n, ...) of ``traj``'s samples at the times ``t`` (m,) s: the sample at or
    before each time, held after the end."""
    k = np.clip(np.round(np.asarray(t) * traj.rate).astype(int), 0, len(traj.t) - 1)
    return np.asarray(values[k], dtype=float)


def peak_foot_speed(kick: Kick, traj: Trajectory) -> float:
    """The kick foot's peak speed (m/s) over the kick."""
    p = traj.pose(f"{kick.kick_foot}_foot")[:, :3]
    if len(p) < 2:
        return 0.0
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).max() * traj.rate)


def _figures(kick: Kick, traj: Trajectory, report: Report | None) -> list[str]:
    mm = lambda v: "—" if v is None else f"{1000 * v:.1f}"  # noqa: E731
    state = "—"
    if report is not None:
        state = "valid" if report.ok else f"{len(report.errors)} errors"
    return [
        f"{float(traj.t[-1]):.2f}",
        str(len(kick.elements)),
        f"{peak_foot_speed(kick, traj):.2f}",
        mm(report.com_margin_min_m if report else None),
        mm(report.zmp_margin_min_m if report else None),
        state,
        str(len(report.warnings)) if report else "—",
    ]


ROWS = (
    "duration (s)",
    "elements",
    "kick foot peak speed (m/s)",
    "COM margin, least (mm)",
    "ZMP margin, least (mm)",
    "validation",
    "warnings",
)


def side_by_side(
    name: str, kick: Kick, traj: Trajectory, report: Report | None, other: Compared
) -> Markdown:
    """The edited kick (``name``) and the one compared, figure by figure, as a markdown table."""
    mine = _figures(kick, traj, report)
    theirs = _figures(other.kick, other.traj, other.report)
    lines = [md("| | {} | {} |", name, other.label), Markdown("|:--|--:|--:|")]
    lines += [md("| {} | {} | {} |", r, a, b) for r, a, b in zip(ROWS, mine, theirs, strict=True)]
    return join("\n", lines)
