"""Simulator figures for ``kick-designer bench``: physics steps per second, closed-loop speed as
a multiple of real time (at the default step and at the old 2 ms step without finer impact
steps, for comparison), and the stationary controller's step time."""

from __future__ import annotations

import time

import mujoco
import numpy as np

from ..controllers.stationary import Plan, StationaryKickController, prepare
from ..kick.io import Kick, load_kick
from ..robot.platform import DEFAULT_ROBOTS_DIR, Robot, load_robot
from .loop import IMPACT_SUBSTEPS
from .run import SimOptions, forget_settled_stances, simulate
from .sensors import Sensors
from .world import TIMESTEP_S, place_robot, scene_for

OLD_TIMESTEP_S = 0.002  # the step before issue 9 (no finer steps at the impact)


def _kick_path(robot_id: str) -> str:
    return str(DEFAULT_ROBOTS_DIR.parent / "kicks" / robot_id / "front_right.json")


def _steps_per_s(robot: Robot, plan: Plan, repeats: int) -> float:
    """MuJoCo steps per second of ``robot`` standing in ``plan``'s first pose (best of
    ``repeats`` runs of 5000 steps)."""
    scene = scene_for(robot)
    model = scene.new_model()
    data = mujoco.MjData(model)
    place_robot(scene, model, data, plan.trajectory.torso[0], plan.trajectory.q[0])
    data.ctrl[scene.index.act_of_joint] = plan.trajectory.q[0]
    n = 5000
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=n)
        best = min(best, time.perf_counter() - t0)
    return n / best


def _warm(
    kick: Kick, robot: Robot, plan: Plan, options: SimOptions, repeats: int
) -> tuple[float, float]:
    """Best wall time (s) and its simulated time (s), the settled stance reused (as when an
    edited kick is re-run)."""
    simulate(kick, robot, options, plan=plan)  # settles this step's stance once
    wall, sim_t = np.inf, 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        result = simulate(kick, robot, options, plan=plan).result
        w = time.perf_counter() - t0
        if w < wall:
            wall, sim_t = w, result.sim_time_s
    return wall, sim_t


def _controller_step_us(robot: Robot, plan: Plan) -> float:
    """The stationary controller's mean step time (µs) over ``plan``'s ticks, fixed sensors."""
    controller = StationaryKickController(robot)
    controller.reset(plan)
    nj = len(robot.joint_names)
    s = Sensors(
        0.0,
        np.zeros(nj),
        np.array([0.01, -0.02, 0.0]),
        np.array([0.0, 0.0, 9.81]),
        np.array([1.0, 0.0, 0.0, 0.0]),
    )
    ticks = len(plan.trajectory.t)
    t0 = time.perf_counter()
    for _ in range(ticks):
        controller.step(s)
    return (time.perf_counter() - t0) / ticks * 1e6


def bench_sim(robot_id: str = "darwin_op", repeats: int = 3) -> dict[str, float]:
    """Measure on one core; best of ``repeats`` where it matters."""
    robot = load_robot(robot_id)
    kick = load_kick(_kick_path(robot_id))
    plan = prepare(robot, kick)
    steps_per_s = _steps_per_s(robot, plan, repeats)
    cold = np.inf
    for _ in range(repeats):  # with the 0.6 s settle of the stance (first run of a stance)
        forget_settled_stances()
        t0 = time.perf_counter()
        simulate(kick, robot, SimOptions(), plan=plan)
        cold = min(cold, time.perf_counter() - t0)
    wall, sim_t = _warm(kick, robot, plan, SimOptions(), repeats)
    old = SimOptions(timestep=OLD_TIMESTEP_S, impact_substeps=1)
    old_wall, old_sim_t = _warm(kick, robot, plan, old, repeats)
    step_us = _controller_step_us(robot, plan)
    return {
        "mujoco_steps_per_s": round(steps_per_s, 1),
        "kick_sim_time_s": round(sim_t, 3),
        "kick_wall_time_s": round(wall, 4),
        "kick_x_real_time": round(sim_t / wall, 1),
        "timestep_ms": TIMESTEP_S * 1e3,
        "impact_timestep_ms": TIMESTEP_S / IMPACT_SUBSTEPS * 1e3,
        "kick_x_real_time_old_2ms_step": round(old_sim_t / old_wall, 1),
        "kick_wall_time_s_old_2ms_step": round(old_wall, 4),
        "kick_first_run_wall_time_s": round(cold, 4),
        "controller_step_us": round(step_us, 2),
    }
