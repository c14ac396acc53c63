"""A kick's distance with its uncertainty: the kick run at the low and the high end of every
figure that carries a range instead of a measurement (``simulate --uncertainty``).

The ranged figures: the ball's restitution and contact time (``robots/balls.toml``), the
surface's rolling deceleration and sliding friction (``robots/surfaces.toml``), the servos'
armature and friction (``[servo.motor]`` ``*_range_*``), and the servo gains (±
:data:`designer.sim.perturb.GAIN_RANGE`, the unit-to-unit spread). One at a time, the rest
nominal. Units: m.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from ..controllers.stationary import Plan
from ..errors import CancelledError
from ..kick.io import Kick
from ..limits import check_simulation
from ..robot.platform import Robot
from ..robot.playing_field import Ranged
from .perturb import GAIN_RANGE, Perturbation
from .play import play, play_seconds
from .run import SimOptions, simulate
from .world import scene_for

End = Literal["low", "high"]
ENDS: tuple[End, End] = ("low", "high")
Variant = Callable[[End], tuple[Robot, Perturbation | None, float]]
"""A ranged figure at one end: the robot to run, a perturbation (None), the figure's value."""


@dataclass(frozen=True)
class Spread:
    """One ranged figure: its ``value`` at each end and the distances (m) the kick went there."""

    name: str
    low_value: float
    high_value: float
    low_m: float
    high_m: float

    @property
    def spread_m(self) -> float:
        return abs(self.high_m - self.low_m)

    def to_json(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "low": {"value": round(self.low_value, 6), "distance_m": round(self.low_m, 4)},
            "high": {"value": round(self.high_value, 6), "distance_m": round(self.high_m, 4)},
            "spread_m": round(self.spread_m, 4),
        }


@dataclass(frozen=True)
class Uncertainty:
    """The nominal distance (m), the least and greatest over every figure's ends, and each
    figure's :class:`Spread`; ``most`` the figure that moves it most; ``fixed`` the figures
    without a range on this platform (model values, unpublished)."""

    nominal_m: float
    low_m: float
    high_m: float
    spreads: tuple[Spread, ...]
    fixed: tuple[str, ...]

    @property
    def most(self) -> str:
        return max(self.spreads, key=lambda s: s.spread_m).name

    def line(self) -> str:
        """``1.65 m (1.2–2.4 m; most from rolling deceleration)``."""
        return (
            f"{self.nominal_m:.2f} m ({self.low_m:.2f}–{self.high_m:.2f} m; most from {self.most})"
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "nominal_m": round(self.nominal_m, 4),
            "low_m": round(self.low_m, 4),
            "high_m": round(self.high_m, 4),
            "most": self.most,
            "line": self.line(),
            "parameters": [s.to_json() for s in self.spreads],
            "not_ranged": list(self.fixed),
        }


def _field_variant(robot: Robot, part: Literal["ball", "surface"], name: str) -> Variant:
    """The robot on its ball or surface with the ranged field ``name`` at one end."""

    def at(end: End) -> tuple[Robot, None, float]:
        if part == "ball":
            value: Ranged = getattr(robot.ball, name).at(end)
            ball = robot.ball.model_copy(update={name: value})
            return robot.on_field(ball=ball), None, value.nominal
        value = getattr(robot.surface, name).at(end)
        surface = robot.surface.model_copy(update={name: value})
        return robot.on_field(surface=surface), None, value.nominal

    return at


def _restitution_variant(robot: Robot) -> Variant:
    """The ball's restitution (and the surface's for it, when given) at one end."""

    def at(end: End) -> tuple[Robot, None, float]:
        ball = robot.ball.model_copy(update={"restitution": robot.ball.restitution.at(end)})
        surface = robot.surface
        if surface.ball_restitution is not None:
            surface = surface.model_copy(
                update={"ball_restitution": surface.ball_restitution.at(end)}
            )
        return robot.on_field(ball, surface), None, getattr(ball.restitution, end)

    return at


def _motor_variant(robot: Robot, name: Literal["armature_kgm2", "frictionloss_nm"]) -> Variant:
    """The servos' ``[servo.motor]`` ``name`` at one end of its range."""
    motor = robot.spec.servo.motor
    assert motor is not None
    bounds = motor.armature_range_kgm2 if name == "armature_kgm2" else motor.frictionloss_range_nm
    assert bounds is not None

    def at(end: End) -> tuple[Robot, None, float]:
        value = bounds[0] if end == "low" else bounds[1]
        servo = robot.spec.servo.model_copy(
            update={"motor": motor.model_copy(update={name: value})}
        )
        spec = robot.spec.model_copy(update={"servo": servo})
        return dataclasses.replace(robot, spec=spec), None, value

    return at


def _gain_variant(robot: Robot) -> Variant:
    """Every servo gain × (1 ∓ ``GAIN_RANGE``), nothing else perturbed."""
    model = scene_for(robot).model

    def at(end: End) -> tuple[Robot, Perturbation, float]:
        scale = 1.0 - GAIN_RANGE if end == "low" else 1.0 + GAIN_RANGE
        pert = Perturbation(
            mass_scale=np.ones(model.nbody),
            friction_scale=1.0,
            kp_scale=np.full(model.nu, scale),
            ball_offset_m=(0.0, 0.0),
            push=None,
        )
        return robot, pert, scale

    return at


def ranged_figures(robot: Robot) -> tuple[dict[str, Variant], tuple[str, ...]]:
    """Every ranged figure of ``robot`` by name, and the names of those it has no range for."""
    out: dict[str, Variant] = {
        "ball restitution": _restitution_variant(robot),
        "ball contact time": _field_variant(robot, "ball", "contact_time_s"),
        "rolling deceleration": _field_variant(robot, "surface", "rolling_deceleration_mps2"),
        "friction": _field_variant(robot, "surface", "sliding_friction"),
    }
    fixed = []
    motor = robot.spec.servo.motor
    if motor is not None and motor.armature_range_kgm2 is not None:
        out["armature"] = _motor_variant(robot, "armature_kgm2")
    else:
        fixed.append("armature")
    if motor is not None and motor.frictionloss_range_nm is not None:
        out["servo friction"] = _motor_variant(robot, "frictionloss_nm")
    else:
        fixed.append("servo friction")
    out["gain"] = _gain_variant(robot)
    return out, tuple(fixed)


def uncertainty_runs(robot: Robot) -> int:
    """The simulations :func:`uncertainty` makes on ``robot``: the nominal one and both ends of
    each ranged figure."""
    return 1 + 2 * len(ranged_figures(robot)[0])


Distance = Callable[[Robot, Perturbation | None], float]
"""One run of the kick on a robot (a ranged figure at one end) with a perturbation: metres."""


def spread(
    distance: Distance,
    robot: Robot,
    progress: Callable[[int], object] | None = None,
    cancel: threading.Event | None = None,
) -> Uncertainty:
    """``distance`` on ``robot`` nominal and at both ends of each of :func:`ranged_figures`,
    one at a time (the caller has bounded the work). ``progress(1)`` after each run; once
    ``cancel`` is set no further run starts (:class:`designer.errors.CancelledError`)."""
    figures, fixed = ranged_figures(robot)
    runs = uncertainty_runs(robot)

    def go(runner: Robot, pert: Perturbation | None) -> float:
        if cancel is not None and cancel.is_set():
            raise CancelledError(f"cancelled: the uncertainty's {runs} runs stopped early")
        out = distance(runner, pert)
        if progress is not None:
            progress(1)
        return out

    nominal = go(robot, None)
    spreads = []
    for name, variant in figures.items():
        ends: dict[End, tuple[float, float]] = {}
        for end in ENDS:
            runner, pert, value = variant(end)
            ends[end] = (value, go(runner, pert))
        (lo_v, lo_m), (hi_v, hi_m) = ends["low"], ends["high"]
        spreads.append(Spread(name, lo_v, hi_v, lo_m, hi_m))
    every = [nominal, *(d for s in spreads for d in (s.low_m, s.high_m))]
    return Uncertainty(nominal, min(every), max(every), tuple(spreads), fixed)


def uncertainty(
    kick: Kick,
    robot: Robot,
    options: SimOptions | None = None,
    plan: Plan | None = None,
    progress: Callable[[int], object] | None = None,
    cancel: threading.Event | None = None,
) -> Uncertainty:
    """The stationary ``kick`` simulated on ``robot`` (``options``: its ball offset,
    stabiliser, servo model, ball and surface) as :func:`spread` runs it; bounded by
    :func:`designer.limits.check_simulation` for all the runs."""
    base = options or SimOptions()
    robot = robot.on_field(base.ball, base.surface)
    check_simulation(kick.duration, uncertainty_runs(robot), field="uncertainty")
    opts = dataclasses.replace(base, ball=None, surface=None, record=False, perturbation=None)

    def distance(runner: Robot, pert: Perturbation | None) -> float:
        options = dataclasses.replace(opts, perturbation=pert)
        return simulate(kick, runner, options, plan=plan).result.distance_m

    return spread(distance, robot, progress, cancel)


def play_uncertainty(
    kick: Kick,
    robot: Robot,
    approach: float,
    timestep: float | None = None,
    progress: Callable[[int], object] | None = None,
    cancel: threading.Event | None = None,
) -> Uncertainty:
    """``kick`` (any type) played on ``robot`` on its ball and surface from ``approach`` m
    (:func:`designer.sim.play.play`) as :func:`spread` runs it; a play that never reaches the
    ball counts 0 m. Bounded by :func:`designer.limits.check_simulation` for all the plays."""
    check_simulation(play_seconds(kick), uncertainty_runs(robot), field="uncertainty")

    def distance(runner: Robot, pert: Perturbation | None) -> float:
        result = play(kick, runner, approach, perturbation=pert, timestep=timestep)
        return result.distance_m or 0.0

    return spread(distance, robot, progress, cancel)
