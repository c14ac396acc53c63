"""The ball's contact model against its sources: a drop test (restitution against the ground and
against the robot foot's material) and a roll-out test (the rolling deceleration in speed bands),
on the scene's own field model (:func:`designer.sim.world.field_spec`).

Both run at the step the simulation loop uses for them (the impact step
``TIMESTEP_S / IMPACT_SUBSTEPS`` for impacts, ``TIMESTEP_S`` for a roll) or a finer one. Units:
m, s, m/s, m/s².
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import mujoco
import numpy as np

from ..robot.playing_field import Ball, Ranged, Surface
from .loop import IMPACT_SUBSTEPS, RollingResistance
from .world import BALL, TIMESTEP_S, field_spec

DROP_SPEEDS_MPS = (0.5, 1.0, 1.5, 2.0, 3.0)
ROLL_BANDS_MPS = ((1.5, 1.0), (1.0, 0.6), (0.6, 0.3), (0.3, 0.15), (0.15, 0.1), (0.1, 0.05))
"""Speed bands (from, to) of the roll-out test, m/s."""
RESTITUTION_TOLERANCE = 0.05
DECELERATION_TOLERANCE = 0.10
"""Relative."""
FOOT = "foot"
STOP_SPEED_MPS = 0.005
PERIOD_S = 0.01
"""The control period the roll-out test sets the rolling resistance at (darwin_op's, nao's)."""
Target = Literal["ground", "foot"]


@dataclass(frozen=True)
class Drop:
    """One head-on impact of the ball at ``impact_mps`` on ``target``: its ``restitution``
    (speed out / speed in), against the source's ``expected``."""

    target: Target
    impact_mps: float
    restitution: float
    expected: Ranged

    @property
    def ok(self) -> bool:
        return abs(self.restitution - self.expected.nominal) <= RESTITUTION_TOLERANCE

    def to_json(self) -> dict[str, Any]:
        return {
            "target": self.target,
            "impact_mps": self.impact_mps,
            "restitution": round(self.restitution, 4),
            "source": self.expected.nominal,
            "ok": self.ok,
        }


@dataclass(frozen=True)
class RollBand:
    """The ball's mean deceleration while its speed fell from ``band[0]`` to ``band[1]``
    (``speed_mps`` their middle), against the surface's ``expected``."""

    band: tuple[float, float]
    deceleration_mps2: float
    expected: float

    @property
    def speed_mps(self) -> float:
        return (self.band[0] + self.band[1]) / 2

    @property
    def ok(self) -> bool:
        return abs(self.deceleration_mps2 / self.expected - 1.0) <= DECELERATION_TOLERANCE

    def to_json(self) -> dict[str, Any]:
        return {
            "speed_mps": self.speed_mps,
            "band_mps": list(self.band),
            "deceleration_mps2": round(self.deceleration_mps2, 4),
            "source_mps2": self.expected,
            "ok": self.ok,
        }


def _field(ball: Ball, surface: Surface, timestep: float, foot: bool = False) -> mujoco.MjModel:
    """The scene's field model at ``timestep``; with ``foot`` a fixed box of the robot's geom
    defaults (the ball's contact parameters govern, as against a robot foot) at x = 0."""
    spec = field_spec(ball, surface)
    if foot:
        box = spec.worldbody.add_geom()
        box.name = FOOT
        box.type = mujoco.mjtGeom.mjGEOM_BOX
        box.size = [0.05, 0.05, 0.01]
        box.pos = [0.0, 0.0, 0.5]
    model = spec.compile()
    model.opt.timestep = timestep
    return model


def drop_restitution(
    ball: Ball, surface: Surface, target: Target, impact_mps: float, timestep: float
) -> float:
    """The ball sent straight down at ``impact_mps`` onto ``target`` (the surface, or the top
    of a robot foot's box), gravity off so that only the contact acts: its speed after the
    contact over ``impact_mps``."""
    model = _field(ball, surface, timestep, foot=target == "foot")
    model.opt.gravity[:] = 0.0
    data = mujoco.MjData(model)
    r = ball.radius_m
    z0 = (0.5 + 0.01 if target == "foot" else 0.0) + r + 0.0005
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, BALL)
    a, d = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
    data.qpos[a : a + 7] = (0.0, 0.0, z0, 1.0, 0.0, 0.0, 0.0)
    data.qvel[d + 2] = -impact_mps
    touched = False
    for _ in range(int(0.2 / timestep)):
        mujoco.mj_step(model, data)
        if data.ncon:
            touched = True
        elif touched:
            return float(data.qvel[d + 2]) / impact_mps
    return math.nan


def drop_test(
    ball: Ball,
    surface: Surface,
    timestep: float = TIMESTEP_S / IMPACT_SUBSTEPS,
    speeds: tuple[float, ...] = DROP_SPEEDS_MPS,
) -> list[Drop]:
    """The restitution of ``ball`` on ``surface`` and on a robot foot at each impact speed."""
    ground = surface.ball_restitution or ball.restitution
    targets: tuple[tuple[Target, Ranged], ...] = (("ground", ground), ("foot", ball.restitution))
    return [
        Drop(target, v, drop_restitution(ball, surface, target, v, timestep), expected)
        for target, expected in targets
        for v in speeds
    ]


def roll_speeds(
    ball: Ball,
    surface: Surface,
    speed_mps: float,
    timestep: float,
    rolling: bool = True,
    period_s: float = PERIOD_S,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The ball set going along +x at ``speed_mps`` on the surface (spinning as it rolls when
    ``rolling``, else sliding), its rolling resistance set every ``period_s`` as the loop sets
    it (:class:`designer.sim.loop.RollingResistance`), until it stops: times (s), ground speeds
    (m/s) and distances from the start (m), every period."""
    model = _field(ball, surface, timestep)
    data = mujoco.MjData(model)
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, BALL)
    a, d = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
    r = ball.radius_m
    data.qpos[a : a + 7] = (0.0, 0.0, r, 1.0, 0.0, 0.0, 0.0)
    mujoco.mj_step(model, data, nstep=max(1, round(0.1 / timestep)))  # the contact settles
    data.qpos[a : a + 2] = 0.0
    data.qvel[d : d + 6] = 0.0
    data.qvel[d] = speed_mps
    if rolling:
        data.qvel[d + 4] = speed_mps / r  # ω_y = v / r rolls toward +x
    every = max(1, round(period_s / timestep))
    resistance = RollingResistance.of(ball, surface, (int(model.jnt_bodyid[joint]), a, d))
    n = int(30.0 / period_s)
    t, v, x = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        resistance.apply(data, every * timestep)
        mujoco.mj_step(model, data, nstep=every)
        t[i], v[i] = data.time, math.hypot(*data.qvel[d : d + 2])
        x[i] = math.hypot(*data.qpos[a : a + 2])
        if v[i] < STOP_SPEED_MPS:
            return t[: i + 1], v[: i + 1], x[: i + 1]
    return t, v, x


def roll_test(
    ball: Ball,
    surface: Surface,
    timestep: float = TIMESTEP_S,
    bands: tuple[tuple[float, float], ...] = ROLL_BANDS_MPS,
) -> list[RollBand]:
    """The ball rolled from just above the first band's top speed: its mean deceleration in
    each band (the speed drop over the time it took)."""
    t, v, _ = roll_speeds(ball, surface, bands[0][0] * 1.05, timestep)
    expected = surface.rolling_deceleration_mps2.nominal
    out = []
    for hi, lo in bands:
        i, j = int(np.argmax(v <= hi)), int(np.argmax(v <= lo))
        decel = (v[i] - v[j]) / (t[j] - t[i]) if v[j] <= lo and j > i else math.nan
        out.append(RollBand((hi, lo), float(decel), expected))
    return out


def ball_report(ball: Ball, surface: Surface, finer: int = 4) -> dict[str, Any]:
    """``kick-designer ball --json``: the records and both tests at the loop's steps and
    ``finer`` times finer (``drop``/``roll`` at the default steps, ``*_finer`` at the finer)."""
    impact = TIMESTEP_S / IMPACT_SUBSTEPS
    drop, drop_fine = drop_test(ball, surface, impact), drop_test(ball, surface, impact / finer)
    roll, roll_fine = roll_test(ball, surface), roll_test(ball, surface, TIMESTEP_S / finer)
    ok = all(x.ok for x in [*drop, *drop_fine]) and all(x.ok for x in [*roll, *roll_fine])
    return {
        "ball": ball.model_dump(),
        "surface": surface.model_dump(),
        "drop": [x.to_json() for x in drop],
        "roll": [x.to_json() for x in roll],
        "drop_finer": [x.to_json() for x in drop_fine],
        "roll_finer": [x.to_json() for x in roll_fine],
        "timestep_s": {"drop": impact, "roll": TIMESTEP_S, "finer": finer},
        "ok": ok,
    }
