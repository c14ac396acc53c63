"""designer/tools/bench_baseline.py: the bench's times over one raw MuJoCo step of the same run."""

from __future__ import annotations

import pytest

from designer.robot.platform import load_robot
from designer.tools.bench_baseline import (
    OWN_BASELINE,
    add_baselines,
    mujoco_step_s,
    unitless,
    with_baseline,
)


def test_times_are_counted_in_mujoco_steps_and_rates_over_raw_mujoco() -> None:
    figures = {
        "generate_ms": 2.0,  # 2 ms over a 10 µs step: 200 steps
        "ik_analytic_us_per_sample": 1.0,
        "compare_wall_s_trials20": 30.0,
        "play_x_realtime": 20.0,  # raw MuJoCo at 1 ms a 10 µs step: 100× real time
        "play_start_time_s": 0.8,  # simulated: an outcome, not a time of this machine
        "samples": 401.0,
    }
    out = with_baseline(figures, 10e-6, 1e-3)
    assert out["generate_in_mujoco_steps"] == pytest.approx(200.0)
    assert out["ik_analytic_per_sample_in_mujoco_steps"] == pytest.approx(0.1)
    assert out["compare_wall_trials20_in_mujoco_steps"] == pytest.approx(3e6)
    assert out["play_x_realtime_over_mujoco"] == pytest.approx(0.2)
    assert out["baseline_mujoco_step_us"] == pytest.approx(10.0)
    assert not any(k.startswith(("play_start", "samples_")) for k in set(out) - set(figures))
    assert {k: out[k] for k in figures} == figures  # the figures themselves unchanged


def test_unit_suffixes_leave_the_names() -> None:
    assert unitless("generate_ms") == "generate"
    assert unitless("walk_controller_step_us") == "walk_controller_step"
    assert unitless("preview_gains_ms_n150") == "preview_gains_n150"
    assert unitless("retarget_to_op3_max_s") == "retarget_to_op3_max"


def test_one_raw_step_of_the_kick_scene_is_measured() -> None:
    robot = load_robot("darwin_op")
    step, dt = mujoco_step_s(robot, repeats=1)
    assert dt == pytest.approx(0.001)  # the kick scene's own step
    assert 0.0 < step < 0.01


def test_sections_with_their_own_baselines_are_left_alone() -> None:
    results = {s: {"x_ms": 1.0} for s in OWN_BASELINE} | {"core": {"generate_ms": 1.0}}
    add_baselines(results, load_robot("darwin_op"))
    assert all(results[s] == {"x_ms": 1.0} for s in OWN_BASELINE)
    assert results["core"]["generate_in_mujoco_steps"] > 0
