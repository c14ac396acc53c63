"""The preview kick from the walk in MuJoCo: its strength and speed (issue 11), its CLI option and
Figure 6."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from designer import load_kick, load_robot
from designer.cli import main
from designer.preview.figure import MODES, figure6_png, hybrid_trace
from designer.sim.walk_run import WalkCommand, WalkOptions, WalkResult, simulate_walk

from ..conftest import KICKS

KICK = KICKS / "darwin_op" / "preview_front_right.json"
TRIGGER_S = 1.5
WALK = (0.12, 0.0, 0.0, 3.5)
STATIONARY_M = 1.65  # darwin_op front_right under `simulate` (README, "Simulation")
RATIO_BAR = 0.7  # issue 11: the preview kick reaches 0.7 of the stationary distance
BALL_BAR_M = RATIO_BAR * STATIONARY_M  # measured 1.34 m (0.88 m before the follow-through)
NEAR_BAR_M = 1.0  # the ball 1 cm nearer or farther, or 1 cm aside (measured 1.29-1.40 m)
START_BAR_S = 1.0  # from alignment: the walk step before the kick, then the kick to the ball
TOTAL_BAR_S = 1.3  # from alignment to walking again
CONVERGED = 0.05  # relative change of the distance at a 4x finer physics step


NEARER_MEETS_THE_LIFT = pytest.mark.xfail(
    strict=True,
    reason="issue 22: with the ball 1 cm nearer than where darwin_op's preview kick meets it, "
    "the lifting kick foot (its toe 1.2 cm forward and up before the wind-up pulls it back) "
    "meets the ball first: 0.33 m walking, a fall standing; play aligns the ball 0-2 cm beyond "
    "(designer/walk/README.md)",
)


def _kick(path: Path, offset: tuple[float, float] = (0.0, 0.0), **kw: object) -> WalkResult:
    kick = load_kick(path)
    robot = load_robot(kick.robot)
    opts = WalkOptions(preview_kick=(TRIGGER_S, kick), ball_offset_m=offset, **kw)  # type: ignore[arg-type]
    return simulate_walk(robot, [WalkCommand(*WALK)], opts).result


@pytest.fixture(scope="module")
def kicked() -> WalkResult:
    return _kick(KICK)


def test_the_preview_kick_from_the_walk_kicks_the_ball_without_a_fall(kicked) -> None:
    """Walking at 0.12 m/s the hybrid controller kicks the ball placed where the kick foot
    strikes: the kick foot hits it during the kick (not the walk afterwards), the ball rolls
    forward at least BALL_BAR_M, and the robot walks on and stops without falling."""
    r = kicked
    assert not r.fell and r.stopped
    assert r.ball_contact_s is not None and TRIGGER_S < r.ball_contact_s < TRIGGER_S + 1.5
    assert r.ball_distance_m is not None and r.ball_distance_m >= BALL_BAR_M, r.ball_distance_m
    assert r.ball_direction_deg is not None and abs(r.ball_direction_deg) < 20.0
    assert r.displacement_m[0] > 0.15  # it walked on after the kick (0.12 m/s, the kick 1 s)


def test_the_preview_kick_is_as_fast_as_the_paper_asks(kicked) -> None:
    """From alignment (the walk step on the kick foot before the handover) the ball is hit
    within START_BAR_S and the robot walks again within TOTAL_BAR_S (paper: 0.70 / 0.97 s)."""
    robot = load_robot("darwin_op")
    trace = hybrid_trace(robot, [WALK], load_kick(KICK), TRIGGER_S)
    assert trace.switch_in_s is not None and trace.switch_out_s is not None
    aligned = trace.switch_in_s - robot.spec.walk.t_step_s
    assert kicked.ball_contact_s is not None
    assert kicked.ball_contact_s - aligned <= START_BAR_S
    assert trace.switch_out_s - aligned <= TOTAL_BAR_S


@pytest.mark.parametrize(
    "offset",
    [(0.01, 0.0), pytest.param((-0.01, 0.0), marks=NEARER_MEETS_THE_LIFT), (0.0, 0.01)],
    ids=["far", "near", "aside"],
)
def test_the_strength_holds_when_the_ball_moves_a_centimetre(offset) -> None:
    r = _kick(KICK, offset)
    assert not r.fell
    assert r.ball_distance_m is not None and r.ball_distance_m >= NEAR_BAR_M, r.ball_distance_m


@NEARER_MEETS_THE_LIFT
def test_standing_the_ball_placed_nearer_is_put_clear_of_the_kick_foot() -> None:
    """Standing, the kick foot stands level with the support foot and the ball's place (1 cm
    inside the kick foot's stance toe line) 1 cm nearer would overlap it: the ball is put where
    a ball the robot walked up to would lie, touching the toe, and the kick still reaches the
    bar (before: MuJoCo fired the overlapping ball out of the foot, 0.16 m)."""
    kick = load_kick(KICK)
    robot = load_robot("darwin_op")
    opts = WalkOptions(preview_kick=(TRIGGER_S, kick), ball_offset_m=(-0.01, 0.0))
    r = simulate_walk(robot, [WalkCommand(0.0, 0.0, 0.0, 3.5)], opts).result
    assert not r.fell
    assert r.ball_distance_m is not None and r.ball_distance_m >= NEAR_BAR_M, r.ball_distance_m


def test_the_distance_converges_at_a_finer_physics_step(kicked) -> None:
    fine = _kick(KICK, timestep=0.00025)
    assert kicked.ball_distance_m is not None and fine.ball_distance_m is not None
    change = abs(kicked.ball_distance_m - fine.ball_distance_m) / fine.ball_distance_m
    assert change < CONVERGED, (kicked.ball_distance_m, fine.ball_distance_m)


def test_the_left_preview_kick_mirrors_the_right() -> None:
    r = _kick(KICKS / "darwin_op" / "preview_front_left.json")
    assert not r.fell and r.stopped
    assert r.ball_distance_m is not None and r.ball_distance_m >= BALL_BAR_M
    assert r.ball_direction_deg is not None and abs(r.ball_direction_deg) < 20.0


@pytest.mark.parametrize("foot", ["right", "left"])
def test_op3_kicks_from_its_walk_without_a_fall(foot: str) -> None:
    """The other walking platform: op3's 0.30 s steps are no whole number of its 8 ms control
    periods, so its kick starts at the first tick after the walk hands over."""
    r = _kick(KICKS / "op3" / f"preview_front_{foot}.json")
    assert not r.fell and r.stopped
    assert r.ball_contact_s is not None
    assert r.ball_distance_m is not None and r.ball_distance_m >= 0.3, r.ball_distance_m


def test_figure6_shows_a_continuous_com_across_both_switches(tmp_path: Path) -> None:
    robot = load_robot("darwin_op")
    trace = hybrid_trace(robot, [WALK], load_kick(KICK), TRIGGER_S)
    assert trace.switch_in_s is not None and trace.switch_out_s is not None
    preview = trace.mode == MODES.index("preview")
    assert preview.any() and not preview[-1]
    # the plotted COM: no sample-to-sample step anywhere (a jump of 1 mm in a tick would be
    # 0.1 m/s), the walk's and the preview's COM meeting at both switches
    step = np.abs(np.diff(trace.com, axis=0)).max()
    assert step < 0.004, step
    dv = np.abs(np.diff(trace.com, n=2, axis=0)).max()
    assert dv < 3e-4, dv  # < 0.03 m/s change per 10 ms tick
    png = figure6_png(trace)
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_walk_preview_kick_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "fig6.png"
    args = ["walk", "--robot", "darwin_op", "--command", "0.12", "0", "0", "3"]
    assert main([*args, "--preview-kick", "1.5", str(KICK), "--plot", str(out)]) == 0
    text = capsys.readouterr().out
    assert "preview kick preview_front_right" in text and "walking again at" in text
    assert "ball " in text and "no fall" in text
    assert out.read_bytes()[:4] == b"\x89PNG"
    # errors: named, no traceback
    assert main([*args, "--preview-kick", "9", str(KICK)]) == 2
    assert "--preview-kick TIME 9" in capsys.readouterr().err
    stationary = KICKS / "darwin_op" / "front_right.json"
    assert main([*args, "--preview-kick", "1", str(stationary)]) == 1
    assert "not 'preview'" in capsys.readouterr().err
    assert main([*args, "--plot", str(out)]) == 2
    assert "give --preview-kick" in capsys.readouterr().err
    assert main([*args, "--preview-kick", "1", str(tmp_path / "none.json")]) == 2
