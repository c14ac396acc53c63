"""Poses of a played walk, vectorised over sample times.

From played steps (:class:`~designer.walk.queue.Played`) and the platform's ``[walk]``: both
soles (:mod:`designer.walk.swing`), the COM and ZMP (:mod:`designer.walk.analytic_zmp`) and the
torso. The torso site follows the analytic COM point: position ``x_COM + Rz(yaw)·(−foot_x, 0)`` at
height ``body_height``, pitch ``body_tilt``, roll 0, yaw turning linearly over each step from
its ``torso_start`` to its ``torso_end`` yaw. Poses (n, 6) ``(x, y, z, roll, pitch, yaw)`` in m
and rad, in the walk's world frame; COM and ZMP (n, 2) m.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike

from ..frames import FloatArray, IntArray
from ..robot.platform import WalkSpec
from .queue import Played
from .se2 import wrap
from .swing import foot_poses, single_support_phase
from .walk_errors import WalkError

SUPPORTS = ("double", "left", "right")


@dataclass(frozen=True)
class WalkPoses:
    """Samples of a walk: ``t`` (n,) s; ``left``, ``torso``, ``right`` (n, 6); ``com``,
    ``com_velocity``, ``zmp`` (n, 2); ``support`` (n,) index into :data:`SUPPORTS` (the support
    foot in single support, else double); ``single`` (n,) single-support phase in [0, 1]."""

    t: FloatArray
    left: FloatArray
    torso: FloatArray
    right: FloatArray
    com: FloatArray
    com_velocity: FloatArray
    zmp: FloatArray
    support: IntArray
    single: FloatArray
    support_side: IntArray  # (n,) 1 left, 2 right: the step's support foot (0 never)


def concat_poses(samples: Sequence[WalkPoses]) -> WalkPoses:
    """The samples of ``samples`` one after the other (each field concatenated along n)."""
    return WalkPoses(
        **{f.name: np.concatenate([getattr(s, f.name) for s in samples]) for f in fields(WalkPoses)}
    )


def walk_poses(spec: WalkSpec, played: Sequence[Played], t: ArrayLike) -> WalkPoses:
    """Sample ``played`` steps at times ``t`` (n,) s; each time must fall in one of them
    (``[time, time + period]``; the last step's end included)."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    n = len(t)
    left, right, torso = np.zeros((n, 6)), np.zeros((n, 6)), np.zeros((n, 6))
    com, vel, zmp = np.zeros((n, 2)), np.zeros((n, 2)), np.zeros((n, 2))
    support = np.zeros(n, dtype=int)
    side = np.zeros(n, dtype=int)
    single = np.zeros(n)
    done = np.zeros(n, dtype=bool)
    for k, entry in enumerate(played):
        step = entry.step
        local = t - entry.time
        last = k == len(played) - 1
        mask = (
            ~done
            & (local >= -1e-12)
            & ((local < step.period) | (last & (local <= step.period + 1e-9)))
        )
        if not mask.any():
            continue
        done |= mask
        tl = np.clip(local[mask], 0.0, step.period)
        left[mask] = foot_poses(step, "left", tl)[0]
        right[mask] = foot_poses(step, "right", tl)[0]
        p, x, v, _ = entry.segment.evaluate(tl)
        com[mask], vel[mask], zmp[mask] = x, v, p
        phase = tl / step.period
        yaw0 = step.torso_start[2]
        yaw = wrap(yaw0 + phase * wrap(step.torso_end[2] - yaw0))
        s, _ = single_support_phase(step, tl)
        single[mask] = s
        in_single = (s > 0.0) & (s < 1.0) & (step.step_height > 0)
        code = SUPPORTS.index(step.support)
        support[mask] = np.where(in_single, code, 0)
        side[mask] = code
        torso[mask, 0] = x[:, 0] - spec.foot_x_m * np.cos(yaw)
        torso[mask, 1] = x[:, 1] - spec.foot_x_m * np.sin(yaw)
        torso[mask, 5] = yaw
    if not done.all():
        raise WalkError(f"times outside the played steps: {t[~done][:3].tolist()} s")
    torso[:, 2] = spec.body_height_m
    torso[:, 4] = np.radians(spec.body_tilt_deg)
    return WalkPoses(t, left, torso, right, com, vel, zmp, support, single, side)
