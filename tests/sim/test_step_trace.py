"""A run's recorded MuJoCo steps and their replay in mujoco.rollout (designer.sim.step_trace)."""

from __future__ import annotations

import mujoco
import numpy as np

from designer.controllers.stationary import prepare
from designer.kick.io import Kick
from designer.robot.platform import Robot
from designer.sim.loop import IMPACT_SUBSTEPS
from designer.sim.run import SimOptions, simulate
from designer.sim.step_trace import StepTrace, replay, segments
from designer.sim.world import TIMESTEP_S


def test_the_replay_steps_the_kick_again_to_the_same_state_bit_for_bit(
    darwin: Robot, front_right: Kick
) -> None:
    plan = prepare(darwin, front_right)
    simulate(front_right, darwin, SimOptions(), plan=plan)  # the stance settled: a warm run
    step = mujoco.mj_step
    with StepTrace() as trace:
        result = simulate(front_right, darwin, SimOptions(), plan=plan).result
    assert mujoco.mj_step is step  # restored
    robot_chain, field_chain = trace.chains.values()  # the scene, then the ball's roll alone
    steps = {dt: 0 for dt in (TIMESTEP_S, TIMESTEP_S / IMPACT_SUBSTEPS)}
    for dt, n in zip(robot_chain.timesteps, robot_chain.counts, strict=True):
        steps[dt] += n
    assert steps[TIMESTEP_S / IMPACT_SUBSTEPS] > 0  # the impact's finer steps are counted
    ticks = round(result.sim_time_s / (1.0 / darwin.control_rate))
    assert trace.steps == robot_chain.steps + field_chain.steps > ticks * 10
    assert sum(len(s.inputs) for s in segments(robot_chain)) == robot_chain.steps
    again = replay(trace, 1)
    assert again.identical and again.steps == trace.steps and again.cpu_s > 0


def test_a_replay_with_other_controls_is_not_identical(darwin: Robot, front_right: Kick) -> None:
    plan = prepare(darwin, front_right)
    with StepTrace() as trace:
        simulate(front_right, darwin, SimOptions(time_limit_s=0.3), plan=plan)
    chain = next(iter(trace.chains.values()))
    chain.inputs[len(chain.inputs) // 2] = (
        chain.inputs[0] + np.r_[0.05, np.zeros(len(chain.inputs[0]) - 1)]
    )
    assert not replay(trace, 1).identical
