"""A recorded play (``designer.sim.play.play_run``) and the replay of one play trial."""

from __future__ import annotations

import numpy as np
import pytest

from designer.errors import OptionError
from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.sim.play import RECORD_RATE_HZ, play, play_run, play_trials, replay_play_trial
from designer.sim.record import qpos_names
from designer.sim.world import scene_for

from ..conftest import KICKS

WALK_RIGHT = KICKS / "darwin_op" / "walk_front_right.json"


def test_a_recorded_play_has_the_same_figures_and_its_time_series() -> None:
    robot = load_robot("darwin_op")
    kick = load_kick(WALK_RIGHT)
    plain = play(kick, robot, 0.5)
    run = play_run(kick, robot, 0.5, record=True)
    assert run.result == plain  # recording only reads the state
    assert plain.kicked and run.recording is not None
    a = run.recording.arrays
    t = a["t"]
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    # the display rate, not every control period; the approach, kick and the ball's roll
    assert np.median(np.diff(t)) == pytest.approx(1.0 / RECORD_RATE_HZ, rel=0.3)
    assert plain.align_time_s is not None and t[-1] >= plain.sim_time_s
    scene = scene_for(robot)
    assert a["qpos"].shape == (len(t), scene.model.nq)
    assert [str(n) for n in a["qpos_names"]] == qpos_names(scene.model)
    # the ball starts 0.5 m ahead and ends where the figures say it stopped
    assert a["ball"][0, :2] == pytest.approx([0.5, 0.0], abs=1e-3)
    travel = float(np.hypot(*(a["ball"][-1, :2] - a["ball"][0, :2])))
    assert plain.distance_m is not None and travel == pytest.approx(plain.distance_m, abs=0.01)
    # the robot walked to the ball: its root moved forward before the kick
    k = int(np.searchsorted(t, plain.align_time_s))
    assert a["qpos"][k, 0] - a["qpos"][0, 0] > 0.1


def test_a_recorded_play_keeps_the_steps_its_walk_played() -> None:
    robot = load_robot("darwin_op")
    kick = load_kick(WALK_RIGHT)
    run = play_run(kick, robot, 0.5, record=True)
    r = run.result
    assert run.recording is not None and r.align_time_s is not None
    assert r.start_time_s is not None and r.total_time_s is not None
    a = run.recording.arrays
    starts, names = a["step_t"], [str(n) for n in a["step_name"]]
    assert starts[0] == 0.0 and np.all(np.diff(starts) > 0)
    assert len(names) == len(starts) == len(a["step_support"])

    def at(t: float) -> str:
        return names[int(np.searchsorted(starts, t, side="right")) - 1]

    # walking to the ball until the alignment; the ball met in the kick step; walking on after
    assert {at(t) for t in np.arange(0.3, r.align_time_s, 0.1)} == {"walk step"}
    assert at(r.align_time_s + r.start_time_s) == "kick step"
    assert "close-up step" in names and at(r.align_time_s + r.total_time_s + 0.05) == "walk step"
    supports = {str(s) for s in a["step_support"]}
    assert supports <= {"left", "right", "double"}


def test_a_replayed_play_trial_has_its_rows_figures() -> None:
    robot = load_robot("darwin_op")
    kick = load_kick(WALK_RIGHT)
    rows = play_trials(kick, robot, 2, 0.5, seed=3, jobs=1)
    again = replay_play_trial(kick, robot, 3, 1)
    assert again.result == rows[1] and again.result != rows[0]
    assert again.recording is not None and len(again.recording.arrays["t"]) > 10
    with pytest.raises(OptionError, match="trial"):
        replay_play_trial(kick, robot, 3, -1)
