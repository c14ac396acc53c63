"""Seeded per-trial perturbations: what differs between two real robots, fields and kicks.

Every randomised trial draws (designer/sim/README.md, "Randomised trials", gives the sources):
link masses ±10 %, friction ±30 %, servo gains ±10 %; the ball ±2 cm in depth (along the strike
axis) and in side (across it) and ±10° of bearing (the ball turned about the torso: the
robot's heading error), the authors' alignment tolerance; a lateral push sized from the
capture-point limit (:func:`platform_push_impulse`); gyro white noise and a constant bias per
axis (MEMS gyro datasheet figures); and one control period of sensor latency.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import OptionError
from ..frames import FloatArray
from ..robot.platform import Robot

MASS_RANGE = 0.10
FRICTION_RANGE = 0.30
GAIN_RANGE = 0.10
BALL_DEPTH_RANGE_M = 0.02  # along the strike axis; a ball pushed into the foot ends touching it
BALL_SIDE_RANGE_M = 0.02  # across the strike axis
BALL_BEARING_RANGE_DEG = 10.0  # the ball turned about the torso's vertical axis
PUSH_DURATION_S = 0.1
PUSH_CAPTURE_FRACTION = 0.25
"""The trial push's Δv as a fraction of the capture-point limit ω·w/2 (see
:func:`capture_limit_mps`)."""
GYRO_NOISE_RPS = math.radians(0.05)
"""Gyro white noise, rad/s rms per sample and axis: InvenSense MPU-6050 datasheet, total RMS
noise 0.05 °/s (100 Hz bandwidth)."""
GYRO_BIAS_RANGE_RPS = math.radians(1.0)
"""Residual gyro bias, rad/s per axis (uniform ±): the MPU-6050's zero-rate output drifts
±20 °/s over −40…85 °C (0.16 °/s per °C); ±1 °/s is the drift of ~6 °C of warm-up after the
robot's standstill calibration."""
SENSOR_DELAY_TICKS = 1
"""Control periods by which a trial's controller sees its sensors late."""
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
    body masses/inertias and servo gains; ``friction_scale`` all contact friction and the
    ball's rolling resistance (``loop.RollingResistance``);
    ``ball_offset_m`` adds to the caller's ball offset (dx forward, dy left; world frame, m);
    ``ball_bearing_deg`` then turns the ball about the torso's vertical axis (counter-clockwise
    seen from above); ``gyro_bias_rps`` (3,) and Gaussian noise of ``gyro_noise_rps`` rms (from
    ``numpy.random.default_rng(noise_seed)``) add to every gyro reading (rad/s, IMU frame);
    the controller sees the sensors of ``sensor_delay_ticks`` control periods before."""

    mass_scale: FloatArray
    friction_scale: float
    kp_scale: FloatArray
    ball_offset_m: tuple[float, float]
    push: Push | None
    ball_bearing_deg: float = 0.0
    gyro_bias_rps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gyro_noise_rps: float = 0.0
    noise_seed: int = 0
    sensor_delay_ticks: int = 0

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
            "ball_bearing_deg": self.ball_bearing_deg,
            "gyro_bias_rps": list(self.gyro_bias_rps),
            "gyro_noise_rps": self.gyro_noise_rps,
            "sensor_delay_ticks": self.sensor_delay_ticks,
            "push": self.push.to_json() if self.push else None,
        }

    def gyro_noise(self) -> np.random.Generator:
        """The generator of this trial's gyro noise (a new one per run: the same sequence)."""
        return np.random.default_rng(self.noise_seed)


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


def capture_limit_mps(robot: Robot, com_height_m: float) -> float:
    """The largest sideways COM velocity the robot can take on one foot without stepping,
    m/s: the linear inverted pendulum's capture point ξ = x + v/ω (ω = √(g/h), h the COM
    height) must stay on the sole, so from the COM over the sole's centre v ≤ ω·w/2 with w the
    sole's width (its outline's extent across the foot)."""
    poly = robot.foot_polygon("left")
    half_width = 0.5 * float(poly[:, 1].max() - poly[:, 1].min())
    return half_width * math.sqrt(GRAVITY / com_height_m)


def platform_push_impulse(robot: Robot, com_height_m: float) -> float:
    """Lateral push impulse of the platform's size, N·s: mass × Δv with
    Δv = PUSH_CAPTURE_FRACTION · :func:`capture_limit_mps` (a quarter of what the robot could
    take on one foot without stepping; the robustness grid's 3–5× straddles that limit)."""
    return robot.mass * PUSH_CAPTURE_FRACTION * capture_limit_mps(robot, com_height_m)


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
    strike_axis: tuple[float, float] = (1.0, 0.0),
) -> Perturbation:
    """Draw one trial's perturbation; the push starts uniformly within ``push_window_s``; the
    ball's depth and side are along and across ``strike_axis`` (unit x, y)."""
    mass = rng.uniform(1 - MASS_RANGE, 1 + MASS_RANGE, nbody)
    friction = float(rng.uniform(1 - FRICTION_RANGE, 1 + FRICTION_RANGE))
    kp = rng.uniform(1 - GAIN_RANGE, 1 + GAIN_RANGE, nu)
    depth = float(rng.uniform(-BALL_DEPTH_RANGE_M, BALL_DEPTH_RANGE_M))
    side = float(rng.uniform(-BALL_SIDE_RANGE_M, BALL_SIDE_RANGE_M))
    bearing = float(rng.uniform(-BALL_BEARING_RANGE_DEG, BALL_BEARING_RANGE_DEG))
    t0, t1 = push_window_s
    t = float(rng.uniform(t0, max(t0, t1 - PUSH_DURATION_S)))
    sign = float(rng.choice((-1.0, 1.0)))
    bias = rng.uniform(-GYRO_BIAS_RANGE_RPS, GYRO_BIAS_RANGE_RPS, 3)
    noise_seed = int(rng.integers(2**63))
    ux, uy = strike_axis
    return Perturbation(
        mass_scale=mass,
        friction_scale=friction,
        kp_scale=kp,
        ball_offset_m=(depth * ux - side * uy, depth * uy + side * ux),
        push=lateral_push(robot, com_height_m, t, sign),
        ball_bearing_deg=bearing,
        gyro_bias_rps=(float(bias[0]), float(bias[1]), float(bias[2])),
        gyro_noise_rps=GYRO_NOISE_RPS,
        noise_seed=noise_seed,
        sensor_delay_ticks=SENSOR_DELAY_TICKS,
    )
