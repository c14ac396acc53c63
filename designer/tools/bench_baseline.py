"""The baseline ``bench`` measures its other sections' times against: one raw MuJoCo step.

The ``simulation``, ``trials`` and ``web`` sections carry baselines of their own (MuJoCo's loop
stepping the same steps, one job, the edits without validation). For the other sections every
measured time T (:data:`TIMES`, s per unit of the figure) is also given as
``<key>_in_mujoco_steps`` = T / t_step (the key without its unit: ``generate_ms`` →
``generate_in_mujoco_steps``), and every simulated-over-wall rate x (:data:`RATES`, a
multiple of real time) as ``<key>_over_mujoco`` = x / x_mujoco, x_mujoco = Δt / t_step the
real-time multiple of raw ``mj_step`` at the scene's own step Δt: t_step is one ``mj_step`` of
the robot's kick scene standing at the platform's stance, measured in the same run
(:func:`mujoco_step_s`), so that figures from a loaded machine still compare. Simulated
durations (a play's start and total time, a walk's distance) are outcomes, not times of this
machine, and get none.
"""

from __future__ import annotations

import re
from fnmatch import fnmatch

import numpy as np

from ..robot.platform import Robot
from ..sim.physics_bench import standing_step_s

TIMES: dict[str, float] = {
    "generate_ms": 1e-3,
    "validate_ms": 1e-3,
    "ik_analytic_us_per_sample": 1e-6,
    "ik_numeric_us_per_sample": 1e-6,
    "ik_numeric_remembered_us_per_sample": 1e-6,
    "generate_front_right_ms": 1e-3,
    "multibody_zmp_front_right_ms": 1e-3,
    "validate_speed_errors_unsearched_ms": 1e-3,
    "validate_speed_errors_searched_ms": 1e-3,
    "preview_gains_ms_n*": 1e-3,
    "preview_boundary_solve_ms": 1e-3,
    "cli_startup_s": 1.0,
    "walk_controller_step_us": 1e-6,
    "hybrid_walk_step_us": 1e-6,
    "hybrid_preview_step_us": 1e-6,
    "hybrid_trigger_ms": 1e-3,
    "hybrid_handover_plan_ms": 1e-3,
    "compare_wall_s_trials*": 1.0,
    "push_grid_wall_time_s": 1.0,
    "retarget_to_*_max_s": 1.0,
    "retarget_matrix_total_s": 1.0,
    "tune_de_s": 1.0,
    "tune_tpe_s": 1.0,
    "tune_cmaes_s": 1.0,
    "tune_nsga2_s": 1.0,
}
"""Measured times (wall clock) of the sections without a baseline of their own, by key
(``fnmatch`` patterns), with the seconds one unit of the figure is."""

RATES = ("walk_sim_x_realtime", "play_x_realtime", "play_side_x_realtime", "compare_sim_x_wall")
"""Simulated seconds per wall second of the sections without a baseline of their own."""

OWN_BASELINE = ("simulation", "trials", "web")
"""The sections whose times carry baselines of their own."""

STEPS = 2000
"""Raw ``mj_step`` calls a measurement of :func:`mujoco_step_s` times (best of its repeats)."""


def mujoco_step_s(robot: Robot, repeats: int = 5) -> tuple[float, float]:
    """One raw ``mj_step`` of ``robot``'s kick scene with the robot standing at the platform's
    ``[stance]``, its servos holding it (:func:`designer.sim.physics_bench.standing_step_s`,
    :data:`STEPS` steps a run), s, and the scene's time step, s."""
    torso = np.array(robot.stance_pose("torso").as_tuple(), dtype=float)
    torso[3:] = np.radians(torso[3:])
    return standing_step_s(robot, torso, np.asarray(robot.q_stance), repeats, STEPS)


def unitless(key: str) -> str:
    """``key`` without its unit (``generate_ms`` → ``generate``, ``ik_analytic_us_per_sample``
    → ``ik_analytic_per_sample``, ``compare_wall_s_trials2`` → ``compare_wall_trials2``)."""
    return re.sub(r"_(ms|us|s)(?=_|$)", "", key, count=1)


def with_baseline(figures: dict[str, float], step_s: float, dt: float) -> dict[str, float]:
    """``figures`` (one section's) with each :data:`TIMES` figure also in raw MuJoCo steps and
    each :data:`RATES` figure over raw MuJoCo's real-time multiple (see the module), and the
    baseline itself (``baseline_mujoco_step_us``); a new dict."""
    out = dict(figures)
    for key, value in figures.items():
        unit = next((u for pattern, u in TIMES.items() if fnmatch(key, pattern)), None)
        if unit is not None:
            out[f"{unitless(key)}_in_mujoco_steps"] = round(value * unit / step_s, 4)
        elif key in RATES:
            out[f"{key}_over_mujoco"] = round(value * step_s / dt, 6)
    out["baseline_mujoco_step_us"] = round(step_s * 1e6, 4)
    return out


def add_baselines(results: dict[str, dict[str, float]], robot: Robot) -> None:
    """Give every section of ``results`` but :data:`OWN_BASELINE` its figures over one raw
    MuJoCo step of ``robot``'s scene, measured once now (:func:`with_baseline`), in place."""
    sections = [s for s in results if s not in OWN_BASELINE]
    if not sections:
        return
    step_s, dt = mujoco_step_s(robot)
    for section in sections:
        results[section] = with_baseline(results[section], step_s, dt)


__all__ = [
    "OWN_BASELINE",
    "RATES",
    "TIMES",
    "add_baselines",
    "mujoco_step_s",
    "unitless",
    "with_baseline",
]
