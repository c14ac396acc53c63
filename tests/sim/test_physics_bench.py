"""The simulator's benchmark figures (designer.sim.physics_bench): the keys issue 25 asks for."""

from __future__ import annotations

import pytest

from designer.sim.physics_bench import SECTIONS, bench_sim


def test_the_loop_is_measured_beside_mujoco_stepping_the_same_steps() -> None:
    out = bench_sim("darwin_op", repeats=1)
    assert out["mujoco_replay_identical"] == 1.0  # the replay did the run's own MuJoCo work
    assert out["kick_physics_steps"] > 4000  # impact substeps and the ball's roll counted
    assert 0 < out["loop_efficiency"] <= 1.0
    ratio = out["kick_steps_per_s"] / out["mujoco_steps_per_s"]
    assert abs(out["loop_efficiency"] - ratio) < 2e-4
    shares = {k for k in out if k.startswith("loop_share_")}
    assert shares == {f"loop_share_{name}" for _, _, name in SECTIONS}
    assert abs(sum(out[k] for k in shares) - 1.0) < 1e-3
    mujoco_s = out["kick_physics_steps"] / out["mujoco_steps_per_s"]
    assert out["kick_cpu_over_mujoco"] == pytest.approx(out["kick_cpu_time_s"] / mujoco_s, 2e-3)
    assert out["kick_cpu_over_mujoco"] >= 1.0  # the loop does MuJoCo's work and more
    assert out["loop_breakdown_over_mujoco"] >= 1.0
    # a stance's first run also settles it, but one cold run against the warm run's replay
    # swings by a third under another process's load: only its being a ratio is checked
    assert 0.0 < out["kick_first_run_cpu_over_mujoco"] < 10.0
