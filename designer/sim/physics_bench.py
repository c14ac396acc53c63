"""Simulator figures for ``kick-designer bench``: the closed-loop kick's physics steps per second
beside MuJoCo's own loop stepping the same steps (their ratio, the loop's efficiency), where the
loop's time goes, the kick as a multiple of real time (at the default step and at the old 2 ms
step without finer impact steps), and the stationary controller's step time.

Every time is also given over a baseline measured in the same run (``*_over_mujoco``: the
replay of the same steps in ``mujoco.rollout``, :mod:`designer.sim.step_trace`), so that figures
from a loaded machine still compare.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np

from ..controllers.stationary import Plan, StationaryKickController, prepare
from ..frames import FloatArray
from ..kick.io import Kick, load_kick
from ..robot.platform import DEFAULT_ROBOTS_DIR, Robot, load_robot
from ..robot.servo_line import ServoBank
from . import loop as loop_module
from . import run as run_module
from .loop import IMPACT_SUBSTEPS, ImpactWindow, ImuChannel, Loop, ServoDemand
from .loop_sections import Hook, Sections
from .record import Recorder
from .run import SimOptions, forget_settled_stances, simulate
from .sensors import Sensors
from .step_trace import StepTrace, replay
from .world import TIMESTEP_S, place_robot, scene_for

OLD_TIMESTEP_S = 0.002  # the step before issue 9 (no finer steps at the impact)
SECTIONS: tuple[Hook, ...] = (
    (mujoco, "mj_step", "mujoco"),
    (StationaryKickController, "step", "controller"),
    (ServoBank, "ramp", "servo"),
    (ServoDemand, "add", "servo"),
    (ServoDemand, "_judge", "servo"),
    (loop_module, "read_sensors", "sensors"),
    (ImuChannel, "read", "sensors"),
    (ImpactWindow, "steps", "contact_detection"),
    (Loop, "_watched_steps", "contact_detection"),
    (Loop, "_steps", "per_step"),
    (run_module, "clear_of_ball", "contact_detection"),
    (Recorder, "add", "recording"),
    (run_module._KickWatch, "measure", "measure"),
    (run_module, "roll_out", "roll_out"),
    (run_module, "_kick_ticks", "loop"),
)
"""The loop's sections: ``mujoco`` every ``mj_step``; ``contact_detection`` the impact window
(its distances) and the steps watched for a ball contact (their Python: controls, servo
positions, the contact list); ``per_step`` the other per-step loops' Python; ``measure`` the
run's figures (ZMP, CoP, falls); ``roll_out`` the ball's roll on the field alone (its Python);
``loop`` the rest of the tick loop (and the timers' own cost, about 0.2 µs a timed call)."""


def _kick_path(robot_id: str) -> str:
    return str(DEFAULT_ROBOTS_DIR.parent / "kicks" / robot_id / "front_right.json")


def standing_step_s(
    robot: Robot, torso: FloatArray, q: FloatArray, repeats: int, steps: int = 5000
) -> tuple[float, float]:
    """One raw ``mj_step`` of ``robot``'s kick scene with the robot standing at ``torso`` (x, y,
    z, roll, pitch, yaw; m, rad) and ``q`` (rad), its servos holding ``q``, the ball on the
    field: s, the best of ``repeats`` runs of ``steps`` steps, each from that same state; and
    the scene's time step, s."""
    scene = scene_for(robot)
    model = scene.new_model()
    data = mujoco.MjData(model)
    place_robot(scene, model, data, torso, q)
    data.ctrl[scene.index.act_of_joint] = q
    start = mujoco.MjData(model)
    mujoco.mj_copyData(start, model, data)
    best = np.inf
    for _ in range(repeats):
        mujoco.mj_copyData(data, model, start)
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=steps)
        best = min(best, time.perf_counter() - t0)
    return float(best) / steps, float(model.opt.timestep)


def _standing_steps_per_s(robot: Robot, plan: Plan, repeats: int) -> float:
    """MuJoCo steps per second of ``robot`` standing in ``plan``'s first pose (best of
    ``repeats`` runs of 5000 steps: :func:`standing_step_s`)."""
    traj = plan.trajectory
    return (
        1.0 / standing_step_s(robot, np.asarray(traj.torso[0]), np.asarray(traj.q[0]), repeats)[0]
    )


@dataclass(frozen=True)
class LoopFigures:
    """One warm kick (the settled stance reused, as when an edited kick is re-run): its best
    wall and CPU time and its simulated time (s), its physics steps (impact substeps and the
    ball's roll on the field counted), MuJoCo's CPU time for the same steps (s) and whether
    MuJoCo's replay ended in the run's state bit for bit. CPU times are the calling thread's:
    other processes' load does not count in them."""

    wall_s: float
    cpu_s: float
    sim_s: float
    steps: int
    mujoco_s: float
    identical: bool

    @property
    def efficiency(self) -> float:
        """MuJoCo's CPU time over the loop's for the same steps (1: the loop adds nothing)."""
        return self.mujoco_s / self.cpu_s


def _warm(kick: Kick, robot: Robot, plan: Plan, options: SimOptions, repeats: int) -> LoopFigures:
    """:class:`LoopFigures` of ``kick`` under ``options``: best of ``repeats`` runs of the
    loop and of the replay, taken in turn so that both meet the same load."""
    simulate(kick, robot, options, plan=plan)  # settles this step's stance once
    with StepTrace() as trace:
        simulate(kick, robot, options, plan=plan)
    wall, cpu, sim_t, mujoco_s, identical = np.inf, np.inf, 0.0, np.inf, True
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.thread_time()
        result = simulate(kick, robot, options, plan=plan).result
        cpu = min(cpu, time.thread_time() - c0)
        w = time.perf_counter() - t0
        if w < wall:
            wall, sim_t = w, result.sim_time_s
        again = replay(trace, 1)
        mujoco_s, identical = min(mujoco_s, again.cpu_s), identical and again.identical
    return LoopFigures(wall, cpu, sim_t, trace.steps, mujoco_s, identical)


def loop_breakdown(kick: Kick, robot: Robot, plan: Plan, repeats: int) -> dict[str, float]:
    """Share of the tick loop's time (recording on) per section of :data:`SECTIONS`: each
    section's least wall time over ``repeats`` runs (the run least disturbed by other
    processes, per section), over their sum; and that sum (s)."""
    options = SimOptions(record=True)
    simulate(kick, robot, options, plan=plan)
    least: dict[str, float] = {}
    for _ in range(repeats):
        with Sections(SECTIONS) as sections:
            simulate(kick, robot, options, plan=plan)
        for name, spent in sections.seconds.items():
            least[name] = min(least.get(name, np.inf), spent)
    total = sum(least.values())
    out = {f"loop_share_{name}": s / total for name, s in sorted(least.items())}
    out["loop_breakdown_s"] = total
    return out


def _controller_step_us(robot: Robot, plan: Plan, repeats: int) -> float:
    """The stationary controller's mean step CPU time (µs) over ``plan``'s ticks, fixed sensors
    (best of ``repeats`` passes)."""
    controller = StationaryKickController(robot)
    nj = len(robot.joint_names)
    s = Sensors(
        0.0,
        np.zeros(nj),
        np.array([0.01, -0.02, 0.0]),
        np.array([0.0, 0.0, 9.81]),
        np.array([1.0, 0.0, 0.0, 0.0]),
    )
    ticks = len(plan.trajectory.t)
    best = np.inf
    for _ in range(repeats):
        controller.reset(plan)
        t0 = time.thread_time()
        for _ in range(ticks):
            controller.step(s)
        best = min(best, time.thread_time() - t0)
    return float(best) / ticks * 1e6


def _cold(kick: Kick, robot: Robot, plan: Plan, repeats: int) -> tuple[float, float]:
    """Best wall and CPU time (s) of a stance's first run (its 0.6 s settle included)."""
    wall = cpu = np.inf
    for _ in range(repeats):
        forget_settled_stances()
        t0, c0 = time.perf_counter(), time.thread_time()
        simulate(kick, robot, SimOptions(), plan=plan)
        cpu = min(cpu, time.thread_time() - c0)
        wall = min(wall, time.perf_counter() - t0)
    return float(wall), float(cpu)


def bench_sim(robot_id: str = "darwin_op", repeats: int = 7) -> dict[str, float]:
    """Measure on one core; best of ``repeats`` where it matters."""
    robot = load_robot(robot_id)
    kick = load_kick(_kick_path(robot_id))
    plan = prepare(robot, kick)
    standing = _standing_steps_per_s(robot, plan, repeats)
    cold, cold_cpu = _cold(kick, robot, plan, repeats)
    run = _warm(kick, robot, plan, SimOptions(), repeats)
    old = _warm(kick, robot, plan, SimOptions(timestep=OLD_TIMESTEP_S, impact_substeps=1), repeats)
    step_us = _controller_step_us(robot, plan, repeats)
    mujoco_step_us = run.mujoco_s / run.steps * 1e6
    out = {
        "kick_steps_per_s": run.steps / run.cpu_s,
        "mujoco_steps_per_s": run.steps / run.mujoco_s,
        "loop_efficiency": run.efficiency,
        "kick_steps_per_wall_s": run.steps / run.wall_s,
        "kick_physics_steps": float(run.steps),
        "mujoco_replay_identical": float(run.identical),
        "kick_wall_time_s": run.wall_s,
        "kick_cpu_time_s": run.cpu_s,
        "kick_cpu_over_mujoco": run.cpu_s / run.mujoco_s,
        "kick_sim_time_s": run.sim_s,
        "kick_x_real_time": run.sim_s / run.wall_s,
        "timestep_ms": TIMESTEP_S * 1e3,
        "impact_timestep_ms": TIMESTEP_S / IMPACT_SUBSTEPS * 1e3,
        "kick_x_real_time_old_2ms_step": old.sim_s / old.wall_s,
        "kick_wall_time_s_old_2ms_step": old.wall_s,
        "loop_efficiency_old_2ms_step": old.efficiency,
        "kick_first_run_wall_time_s": cold,
        "kick_first_run_cpu_over_mujoco": cold_cpu / run.mujoco_s,
        "mujoco_standing_steps_per_s": standing,
        "controller_step_us": step_us,
        "controller_step_over_mujoco_step": step_us / mujoco_step_us,
    }
    out.update(loop_breakdown(kick, robot, plan, repeats))
    out["loop_breakdown_over_mujoco"] = out["loop_breakdown_s"] / run.mujoco_s
    return {k: float(np.round(v, 4)) for k, v in out.items()}
