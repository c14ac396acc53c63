"""The preview kick from the walk in MuJoCo, its CLI option and Figure 6."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from designer import load_kick, load_robot
from designer.cli import main
from designer.preview_figure import MODES, figure6_png, hybrid_trace
from designer.sim.walk_run import WalkCommand, WalkOptions, simulate_walk

from .conftest import KICKS

KICK = KICKS / "darwin_op" / "preview_front_right.json"
TRIGGER_S = 1.5
BALL_BAR_M = 0.15  # the walk-kick (paper IV) reaches 0.17 m on darwin_op; the walk alone 0


@pytest.fixture(scope="module")
def kicked():
    robot = load_robot("darwin_op")
    kick = load_kick(KICK)
    opts = WalkOptions(preview_kick=(TRIGGER_S, kick))
    return simulate_walk(robot, [WalkCommand(0.12, 0.0, 0.0, 3.5)], opts).result


def test_the_preview_kick_from_the_walk_kicks_the_ball_without_a_fall(kicked) -> None:
    """Walking at 0.12 m/s the hybrid controller kicks the ball placed where the kick foot
    strikes: the kick foot hits it during the kick (not the walk afterwards), the ball rolls
    forward at least BALL_BAR_M, and the robot walks on and stops without falling."""
    r = kicked
    assert not r.fell and r.stopped
    assert r.ball_contact_s is not None and TRIGGER_S < r.ball_contact_s < TRIGGER_S + 1.5
    assert r.ball_distance_m is not None and r.ball_distance_m >= BALL_BAR_M
    assert r.ball_direction_deg is not None and abs(r.ball_direction_deg) < 20.0
    assert r.displacement_m[0] > 0.15  # it walked on after the kick (0.12 m/s, the kick 1 s)


def test_figure6_shows_a_continuous_com_across_both_switches(tmp_path: Path) -> None:
    robot = load_robot("darwin_op")
    trace = hybrid_trace(robot, [(0.12, 0.0, 0.0, 3.5)], load_kick(KICK), TRIGGER_S)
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
