"""The measured outcome of one simulated kick, and of a set of trials."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

# The keys ``kick-designer simulate --json`` promises, in order (issue 3).
METRIC_KEYS = (
    "distance_m",
    "direction_deg",
    "ball_speed_mps",
    "start_time_s",
    "total_time_s",
    "fell",
    "max_torque_ratio",
    "zmp_margin_min_m",
    "cop_margin_min_m",
    "support_tilt_max_deg",
    "launch_speed_mps",
    "launch_angle_deg",
    "spin_rps",
    "foot_speed_mps",
)


def _num(x: float | None) -> float | None:
    """JSON-safe number: None for missing/NaN, rounded to 1e-6 of its unit."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return None
    return round(float(x), 6)


@dataclass(frozen=True)
class SimResult:
    """One run. Distances m, times s (from the kick command), angles deg, speeds m/s.

    ``distance_m`` ball travel on the ground (start to rest); ``direction_deg`` its heading vs
    the robot's forward axis (+ to the left); ``ball_speed_mps`` the ball's ground speed just
    after the strike, the robot–ball contact that gave it the most impulse (a brush before it
    does not count; :mod:`designer.sim.contact_log`); ``start_time_s`` kick command to the
    strike;
    ``total_time_s`` kick command to the robot settled in stance (None if it fell or never
    settled); ``fell`` torso below the platform's ``fall_height_m`` or tilted past 45°;
    ``max_torque_ratio`` peak torque the servos' P law asked for over their stall torque (> 1:
    the servo saturated and could not follow); ``zmp_margin_min_m`` least distance of the
    measured centre of pressure inside the polygon of the bearing feet's outlines (as they lie,
    tilted or not) over the whole kick: never below 0, since the centre of pressure cannot
    leave the contact patch, and exactly 0 whenever a foot rocks on an edge.
    ``servo_model`` the servo model simulated (``"dc"``: the motor's torque–speed line;
    ``"ideal"``: full torque at any speed; :mod:`designer.robot.servo_line`).

    Single support (the kick's elements that stand on one foot, while the other foot bears no
    weight), judged at every control tick: ``cop_margin_min_m`` least signed distance (m, > 0
    inside) of the centre of pressure to the edge of the support foot's sole outline, in the
    sole's plane: how far the pressure could still move before the foot tips (0 while it rocks
    on an edge); ``support_tilt_max_deg`` the largest angle between the support sole's normal
    and the vertical (0: flat on the ground). None when no tick was in single support.

    The strike (None without one): ``launch_speed_mps`` the ball's 3D speed just after it,
    ``launch_angle_deg`` up from the ground, ``spin_rps`` its spin (revolutions/s),
    ``foot_speed_mps`` the striking geom's speed as it met the ball, ``strike_impulse_ns`` the
    normal impulse (N·s); ``first_touch_s`` the first robot–ball contact (s), ``touches`` the
    number of contacts; ``contact_body`` the striking body.
    """

    distance_m: float
    direction_deg: float | None
    ball_speed_mps: float
    start_time_s: float | None
    total_time_s: float | None
    fell: bool
    max_torque_ratio: float
    zmp_margin_min_m: float | None
    cop_margin_min_m: float | None = None
    support_tilt_max_deg: float | None = None
    launch_speed_mps: float | None = None
    launch_angle_deg: float | None = None
    spin_rps: float | None = None
    foot_speed_mps: float | None = None
    # more detail
    strike_impulse_ns: float | None = None
    first_touch_s: float | None = None
    touches: int = 0
    kick: str = ""
    robot: str = ""
    stabilized: bool = True
    servo_model: str = "dc"
    ball_stopped: bool = True
    contact_body: str | None = None
    max_torque_joint: str | None = None
    saturated_time_s: float = 0.0
    torque_warning: bool = False
    fall_time_s: float | None = None
    sim_time_s: float = 0.0
    ball_start_m: tuple[float, float] = (0.0, 0.0)
    ball_end_m: tuple[float, float] = (0.0, 0.0)
    warnings: tuple[str, ...] = ()
    perturbation: dict[str, Any] | None = field(default=None)

    def to_json(self) -> dict[str, Any]:
        """The issue's keys first, then the rest; numbers rounded, NaN as null."""
        raw = asdict(self)
        out: dict[str, Any] = {}
        for key in METRIC_KEYS:
            out[key] = raw.pop(key)
        out.update(raw)
        for key, value in out.items():
            if isinstance(value, float):
                out[key] = _num(value)
            elif isinstance(value, tuple):
                out[key] = [(_num(v) if isinstance(v, float) else v) for v in value]
        return out

    def summary(self) -> str:
        """A few human lines."""

        def f(x: float | None, unit: str, fmt: str = ".2f") -> str:
            return "n/a" if x is None else f"{x:{fmt}} {unit}"

        lines = [
            f"{self.robot}/{self.kick}: {'FELL' if self.fell else 'stayed up'}"
            f" (stabiliser {'on' if self.stabilized else 'off'}, {self.servo_model} servos)",
            f"  ball: {f(self.distance_m, 'm')} at {f(self.direction_deg, 'deg', '+.1f')},"
            f" {f(self.ball_speed_mps, 'm/s')} after contact"
            + ("" if self.ball_stopped else " (still rolling at the time limit)"),
            f"  start time {f(self.start_time_s, 's')}, total time {f(self.total_time_s, 's')}",
            f"  peak servo torque {self.max_torque_ratio:.2f} x stall"
            + (f" ({self.max_torque_joint})" if self.max_torque_joint else "")
            + f", saturated {self.saturated_time_s:.2f} s;"
            f" min ZMP margin {f(self.zmp_margin_min_m, 'm', '.4f')}",
            f"  single support: min CoP margin {f(self.cop_margin_min_m, 'm', '.4f')},"
            f" max sole tilt {f(self.support_tilt_max_deg, 'deg', '.1f')}",
        ]
        lines += [f"  warning: {w}" for w in self.warnings]
        return "\n".join(lines)


def stats(values: list[float | None]) -> dict[str, float | int | None]:
    """Mean, standard deviation (population) and count of the non-missing values."""
    xs = [v for v in values if v is not None and math.isfinite(v)]
    if not xs:
        return {"mean": None, "std": None, "n": 0}
    mean = math.fsum(xs) / len(xs)
    var = math.fsum((x - mean) ** 2 for x in xs) / len(xs)
    return {"mean": _num(mean), "std": _num(math.sqrt(var)), "n": len(xs)}
