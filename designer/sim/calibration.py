"""Ball rolling-resistance calibration: how far a ball rolled on the turf goes.

The figure the scene is tuned to (designer/sim/README.md): a ball rolled at 2 m/s on artificial
turf stops after 2.5 to 4 m.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .world import BALL, field_spec

STOP_SPEED_MPS = 0.005


@dataclass(frozen=True)
class RollResult:
    """A ball rolled along +x from rest position x = 0: ``distance_m`` travelled when it
    stopped after ``time_s`` seconds (or ``time_s`` = limit if it never did)."""

    distance_m: float
    time_s: float
    stopped: bool


def roll_distance(
    speed_mps: float,
    diameter_m: float = 0.065,
    mass_kg: float = 0.055,
    rolling: bool = True,
    time_limit_s: float = 20.0,
) -> RollResult:
    """Roll a ball at ``speed_mps`` on the turf plane (spinning as it rolls without slipping
    when ``rolling``, else sliding first) and measure where it stops."""
    model = field_spec(diameter_m, mass_kg).compile()
    data = mujoco.MjData(model)
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, BALL)
    a, d = model.jnt_qposadr[joint], model.jnt_dofadr[joint]
    r = diameter_m / 2
    data.qpos[a : a + 7] = (0.0, 0.0, r, 1.0, 0.0, 0.0, 0.0)
    mujoco.mj_forward(model, data)
    for _ in range(100):  # let the contact settle
        mujoco.mj_step(model, data)
    data.qpos[a : a + 2] = 0.0
    data.qvel[d : d + 6] = 0.0
    data.qvel[d] = speed_mps
    if rolling:
        data.qvel[d + 4] = speed_mps / r  # ω_y = v / r rolls toward +x
    steps_per_check = 25
    n = int(time_limit_s / model.opt.timestep / steps_per_check)
    start = data.qpos[a : a + 2].copy()
    for _ in range(n):
        mujoco.mj_step(model, data, nstep=steps_per_check)
        if np.linalg.norm(data.qvel[d : d + 2]) < STOP_SPEED_MPS:
            dist = float(np.linalg.norm(data.qpos[a : a + 2] - start))
            return RollResult(distance_m=dist, time_s=float(data.time), stopped=True)
    dist = float(np.linalg.norm(data.qpos[a : a + 2] - start))
    return RollResult(distance_m=dist, time_s=float(data.time), stopped=False)
