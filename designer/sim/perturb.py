"""Seeded per-trial perturbations: what differs between two real robots, fields and kicks.

Link masses ±10 %, friction ±30 %, ball placement ±1 cm, servo gains ±10 %, and a lateral push
whose size scales with the platform (see :func:`platform_push`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import OptionError
from ..frames import FloatArray
from ..platform import Robot

MASS_RANGE = 0.10
FRICTION_RANGE = 0.30
BALL_OFFSET_RANGE_M = 0.01
GAIN_RANGE = 0.10
PUSH_DURATION_S = 0.1
PUSH_DV_FRACTION = 0.04  # push Δv as a fraction of sqrt(g · stance COM height)
GRAVITY = 9.81


@dataclass(frozen=True)
class Push:
    """A force ``force_n`` (3,) N in the world frame on the torso body during
    [``time_s``, ``time_s`` + ``duration_s``) after the kick command."""

    time_s: float
    force_n: tuple[float, float, float]
    duration_s: float = PUSH_DURATION_S

    def active(self, t: float) -> bool:
        return self.time_s <= t < self.time_s + self.duration_s

    def to_json(self) -> dict[str, object]:
        return {"time_s": self.time_s, "force_n": list(self.force_n), "duration_s": self.duration_s}


@dataclass(frozen=True)
class Perturbation:
    """One trial's changes. ``mass_scale`` (nbody,) and ``kp_scale`` (nu,) multiply the model's
    body masses/inertias and servo gains; ``friction_scale`` all contact friction;
    ``ball_offset_m`` adds to the caller's ball offset (dx, dy)."""

    mass_scale: FloatArray
    friction_scale: float
    kp_scale: FloatArray
    ball_offset_m: tuple[float, float]
    push: Push | None

    def apply(self, model: mujoco.MjModel, robot_bodies: np.ndarray) -> None:
        """Scale masses and friction of ``model`` in place (gains go through ServoParams)."""
        s = self.mass_scale[robot_bodies]
        model.body_mass[robot_bodies] *= s
        model.body_inertia[robot_bodies] *= s[:, None]
        self.apply_friction(model)

    def apply_friction(self, model: mujoco.MjModel) -> None:
        """Scale all contact friction of ``model`` (a scene or its field) in place."""
        model.geom_friction[:] *= self.friction_scale
        model.pair_friction[:] *= self.friction_scale

    def to_json(self) -> dict[str, object]:
        return {
            "friction_scale": self.friction_scale,
            "mass_scale_range": [float(self.mass_scale.min()), float(self.mass_scale.max())],
            "kp_scale_range": [float(self.kp_scale.min()), float(self.kp_scale.max())],
            "ball_offset_m": list(self.ball_offset_m),
            "push": self.push.to_json() if self.push else None,
        }


MAX_PUSH_FORCE_N = 10_000.0  # beyond any push a kick is judged under


def single_push(time_s: float, fx_n: float, fy_n: float) -> Push:
    """One push of (``fx_n``, ``fy_n``, 0) N in the world frame on the torso from ``time_s`` s
    after the kick command, for ``PUSH_DURATION_S``; :class:`designer.errors.OptionError`
    naming ``push`` for a time before the kick command or a force that is not a finite number
    up to ``MAX_PUSH_FORCE_N`` in size."""
    if not (math.isfinite(time_s) and time_s >= 0.0):
        raise OptionError("push", f"push time {time_s:g} s: must be a number ≥ 0")
    for name, value in (("FX", fx_n), ("FY", fy_n)):
        if not (math.isfinite(value) and abs(value) <= MAX_PUSH_FORCE_N):
            raise OptionError(
                "push",
                f"push force {name} {value:g} N: must be a number within ±{MAX_PUSH_FORCE_N:g} N",
            )
    return Push(time_s=float(time_s), force_n=(float(fx_n), float(fy_n), 0.0))


def platform_push_impulse(robot: Robot, com_height_m: float) -> float:
    """Lateral push impulse of the platform's size, N·s: mass × Δv with
    Δv = PUSH_DV_FRACTION · sqrt(g · COM height), the velocity scale of the inverted pendulum."""
    return robot.mass * PUSH_DV_FRACTION * math.sqrt(GRAVITY * com_height_m)


def lateral_push(
    robot: Robot, com_height_m: float, time_s: float, sign: float, scale: float = 1.0
) -> Push:
    """A push of ``scale`` × the platform impulse along ``sign`` · y (left for +1)."""
    force = scale * platform_push_impulse(robot, com_height_m) / PUSH_DURATION_S
    return Push(time_s=time_s, force_n=(0.0, float(sign * force), 0.0))


def sample(
    rng: np.random.Generator,
    robot: Robot,
    nbody: int,
    nu: int,
    push_window_s: tuple[float, float],
    com_height_m: float,
) -> Perturbation:
    """Draw one trial's perturbation; the push starts uniformly within ``push_window_s``."""
    mass = rng.uniform(1 - MASS_RANGE, 1 + MASS_RANGE, nbody)
    friction = float(rng.uniform(1 - FRICTION_RANGE, 1 + FRICTION_RANGE))
    kp = rng.uniform(1 - GAIN_RANGE, 1 + GAIN_RANGE, nu)
    dx, dy = (float(v) for v in rng.uniform(-BALL_OFFSET_RANGE_M, BALL_OFFSET_RANGE_M, 2))
    t0, t1 = push_window_s
    t = float(rng.uniform(t0, max(t0, t1 - PUSH_DURATION_S)))
    sign = float(rng.choice((-1.0, 1.0)))
    return Perturbation(
        mass_scale=mass,
        friction_scale=friction,
        kp_scale=kp,
        ball_offset_m=(dx, dy),
        push=lateral_push(robot, com_height_m, t, sign),
    )
