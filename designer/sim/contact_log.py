"""The robot's contacts with the ball over a run, as episodes, and the strike among them: the
episode that gave the ball the most impulse, the change of its momentum m·|Δv| from the
episode's start to its end (a brush, or a foot pressing the ball into the ground, changes it
little and does not count).

Fed by :class:`designer.sim.loop.Loop` after every physics step it watches; units: s, N·s,
m/s, rad/s, world frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from ..frames import FloatArray

CONTACT_GAP_S = 0.005
"""Touches less than this apart are one contact (a foot that pushes the ball rebounds on and
off it within the impact)."""


@dataclass
class Episode:
    """One contact: from ``start_s`` to ``end_s`` (None: still touching), the robot geom first
    touching (``geom``) and its speed then (``foot_speed_mps``), the ball's velocity as it began
    (``ball_velocity_start``), the normal impulse of the robot's contact forces
    (``normal_impulse_ns``), the ball's change of momentum (``impulse_ns``, m·|Δv|, N·s) and its
    linear and angular velocity when it ended."""

    start_s: float
    geom: int
    foot_speed_mps: float
    ball_velocity_start: FloatArray
    normal_impulse_ns: float = 0.0
    impulse_ns: float = 0.0
    end_s: float | None = None
    ball_velocity: FloatArray = field(default_factory=lambda: np.zeros(3))
    ball_spin: FloatArray = field(default_factory=lambda: np.zeros(3))


@dataclass(frozen=True)
class Strike:
    """The contact that launched the ball: its time (s from the kick command), robot geom, the
    ball's change of momentum (N·s), its ground speed and 3D speed just after (m/s), its
    launch angle up from the ground (deg), its spin (revolutions per second) and the foot's
    speed at contact (m/s)."""

    time_s: float
    geom: int
    impulse_ns: float
    ball_speed_mps: float
    launch_speed_mps: float
    launch_angle_deg: float
    spin_rps: float
    foot_speed_mps: float


class ContactLog:
    """Robot–ball contact episodes of one run: ``ball_geom`` the ball's geom, ``ball_dof`` its
    free joint's first dof."""

    def __init__(self, ball_geom: int, ball_dof: int, ball_mass_kg: float) -> None:
        self.episodes: list[Episode] = []
        self._geom, self._dof, self._mass = ball_geom, ball_dof, ball_mass_kg
        self._force = np.zeros(6)
        self._velocity = np.zeros(6)

    @property
    def touching(self) -> bool:
        """An episode is open: the next step must be judged even without contacts."""
        return bool(self.episodes) and self.episodes[-1].end_s is None

    def step(
        self, model: mujoco.MjModel, data: mujoco.MjData, t: float, dt: float, hits: np.ndarray
    ) -> None:
        """After the physics step ending at ``t`` (s) of length ``dt``: ``hits`` the indices of
        the robot–ball contacts in ``data.contact`` (empty: none)."""
        if hits.size == 0:
            if self.touching:
                self._close(data, t)
            return
        impulse = 0.0
        for i in hits.tolist():
            mujoco.mj_contactForce(model, data, i, self._force)
            impulse += float(self._force[0]) * dt
        if not self.touching:
            last = self.episodes[-1] if self.episodes else None
            if last is not None and last.end_s is not None and t - last.end_s <= CONTACT_GAP_S:
                last.end_s = None  # the same contact, touching again
            else:
                self.episodes.append(self._open(model, data, t, hits))
        self.episodes[-1].normal_impulse_ns += impulse

    def _open(
        self, model: mujoco.MjModel, data: mujoco.MjData, t: float, hits: np.ndarray
    ) -> Episode:
        """A new episode at ``t``: the robot geom of the first hit and its speed."""
        g = data.contact.geom[int(hits[0])]
        geom = int(g[0] if g[1] == self._geom else g[1])
        mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_GEOM, geom, self._velocity, 0)
        speed = float(np.linalg.norm(self._velocity[3:]))
        v0 = data.qvel[self._dof : self._dof + 3].copy()
        return Episode(start_s=t, geom=geom, foot_speed_mps=speed, ball_velocity_start=v0)

    def _close(self, data: mujoco.MjData, t: float) -> None:
        last = self.episodes[-1]
        last.end_s = t
        last.ball_velocity = data.qvel[self._dof : self._dof + 3].copy()
        last.ball_spin = data.qvel[self._dof + 3 : self._dof + 6].copy()
        last.impulse_ns = self._mass * float(
            np.linalg.norm(last.ball_velocity - last.ball_velocity_start)
        )

    def finish(self, data: mujoco.MjData, t: float) -> None:
        """Close an episode still open at the run's end ``t`` (s)."""
        if self.touching:
            self._close(data, t)

    def strike(self, offset_s: float = 0.0) -> Strike | None:
        """The episode of most impulse (None: the robot never touched the ball), its times less
        ``offset_s``."""
        closed = [e for e in self.episodes if e.end_s is not None]
        if not closed:
            return None
        e = max(closed, key=lambda x: x.impulse_ns)
        v = e.ball_velocity
        ground = math.hypot(float(v[0]), float(v[1]))
        return Strike(
            time_s=e.start_s - offset_s,
            geom=e.geom,
            impulse_ns=e.impulse_ns,
            ball_speed_mps=ground,
            launch_speed_mps=float(np.linalg.norm(v)),
            launch_angle_deg=math.degrees(math.atan2(float(v[2]), ground)),
            spin_rps=float(np.linalg.norm(e.ball_spin)) / (2 * math.pi),
            foot_speed_mps=e.foot_speed_mps,
        )
