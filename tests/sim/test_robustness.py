"""The robustness grids (designer.sim.robustness) and ``kick-designer robustness``."""

from __future__ import annotations

import io
import json
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from designer.cli import main
from designer.kick.io import Kick
from designer.limits import MAX_ROBUSTNESS_SIM_SECONDS
from designer.robot.platform import Robot
from designer.sim.robustness import (
    DEPTHS_M,
    PUSH_SCALES,
    SIDES_M,
    Grid,
    Robustness,
    plot_png,
    push_times,
    robustness,
)
from designer.sim.trials import single_support_window

from ..conftest import ROOT

FRONT = str(ROOT / "kicks" / "darwin_op" / "front_right.json")
BAD = ROOT / "tests" / "bad_kicks"
PNG = b"\x89PNG\r\n\x1a\n"
TINY = ("--grid", "1", "1", "1")  # one placement, one push time: 2 + 12 runs


def test_the_default_grid_is_the_issues_grid(front_right: Kick) -> None:
    grid = Grid()
    assert grid == Grid.even(6, 5, 8)
    assert np.allclose(grid.depths_m, np.arange(-0.01, 0.041, 0.01))
    assert np.allclose(grid.sides_m, np.arange(-0.02, 0.021, 0.01))
    assert grid.push_scales == (3.0, 4.0, 5.0)
    assert grid.runs == 2 * (6 * 5 + 2 * 3 * 8)  # stabiliser on/off × (placements + pushes)
    times = push_times(front_right, 8)
    t0, t1 = single_support_window(front_right)
    assert len(times) == 8 and times[0] == pytest.approx(t0)
    assert times[-1] == pytest.approx(t1 - 0.1)  # the last push ends with single support
    assert np.all(np.diff(times) > 0)


def test_grid_shape_and_a_ball_four_cm_deep_kicks_differently(
    darwin: Robot, front_right: Kick
) -> None:
    grid = Grid(depths_m=(0.0, 0.04), sides_m=(0.0,), push_scales=(3.0,), push_times=1)
    report = robustness(front_right, darwin, grid, jobs=2)
    assert report.placement_distance_m.shape == (2, 2, 1)
    assert report.placement_fell.shape == (2, 2, 1)
    assert report.push_distance_m.shape == (2, 2, 1, 1)  # stabiliser, direction, scale, time
    assert not report.placement_distance_m.flags.writeable
    nominal, deep = report.placement_distance_m[0, :, 0]
    assert nominal > 1.0
    # the kick re-tuned for the DC servos meets a deeper ball nearer its peak foot speed: 1.75 m
    # against 1.65 m (the kick tuned for the ideal servos: 1.18 against 1.30 m)
    assert abs(deep - nominal) > 0.05
    doc = report.to_json()
    json.dumps(doc)
    assert doc["summary"]["nominal_distance_m"]["on"] == pytest.approx(nominal, abs=1e-4)


def test_same_seed_same_grid_whatever_the_jobs(darwin: Robot, front_right: Kick) -> None:
    grid = Grid(depths_m=(0.01,), sides_m=(0.0,), push_scales=(3.0,), push_times=1)
    here = robustness(front_right, darwin, grid, seed=5, jobs=1)
    pooled = robustness(front_right, darwin, grid, seed=5, jobs=2)
    assert here.to_json() == pooled.to_json()
    nominal = robustness(front_right, darwin, grid, jobs=2)
    assert nominal.to_json()["placements"] != here.to_json()["placements"]  # seed 5's robot


def _report() -> Robustness:
    grid = Grid()
    place = (2, len(DEPTHS_M), len(SIDES_M))
    push = (2, 2, len(PUSH_SCALES), 8)
    rng = np.random.default_rng(0)
    return Robustness(
        kick="k",
        robot="r",
        seed=None,
        grid=grid,
        placed_depth_m=tuple(max(d, 0.0) for d in DEPTHS_M),
        push_times_s=tuple(np.linspace(0.6, 2.6, 8)),
        push_force_n=(5.0, 6.6, 8.3),
        placement_distance_m=rng.uniform(0, 2, place),
        placement_fell=rng.uniform(size=place) < 0.2,
        push_distance_m=rng.uniform(0, 2, push),
        push_fell=rng.uniform(size=push) < 0.3,
    )


def test_plot_is_a_png() -> None:
    pytest.importorskip("matplotlib")
    data = plot_png(_report())
    assert data.startswith(PNG)
    from matplotlib import image

    pixels = image.imread(io.BytesIO(data), format="png")
    assert pixels.shape[0] >= 600 and pixels.shape[1] >= 900


def test_cli_json_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "grid.png"
    assert main(["robustness", FRONT, *TINY, "--json", "--plot", str(out), "--jobs", "2"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["executor"] == "pool"
    assert np.asarray(doc["placements"]["distance_m"]).shape == (2, 1, 1)
    assert np.asarray(doc["pushes"]["fell"]).shape == (2, 2, 3, 1)
    assert out.read_bytes().startswith(PNG)


def test_cli_exit_codes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robustness", str(tmp_path / "missing.json")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert main(["robustness", str(BAD / "too_fast.json")]) == 1  # validated first
    assert "fails validation" in capsys.readouterr().err
    assert main(["robustness", FRONT, "--jobs", "0"]) == 2
    assert "--jobs 0: must be at least 1" in capsys.readouterr().err
    assert main(["robustness", FRONT, "--grid", "0", "5", "8"]) == 2
    assert "--grid DEPTHS = 0: must be from 1 to 50" in capsys.readouterr().err
    # the whole grid's simulated seconds are bounded, checked before any run
    assert main(["robustness", FRONT, "--grid", "50", "50", "50"]) == 1
    err = capsys.readouterr().err
    assert f"the limit is {MAX_ROBUSTNESS_SIM_SECONDS:g} s" in err and "grid" in err
    # outputs: read-only refused, a link never written through, a missing folder refused
    read_only = tmp_path / "ro.png"
    read_only.write_bytes(b"keep")
    read_only.chmod(0o444)
    assert main(["robustness", FRONT, "--plot", str(read_only)]) == 2
    assert "read-only" in capsys.readouterr().err
    assert read_only.read_bytes() == b"keep"
    assert stat.S_IMODE(read_only.stat().st_mode) == 0o444
    link = tmp_path / "link.png"
    link.symlink_to(tmp_path / "target.png")
    assert main(["robustness", FRONT, "--plot", str(link)]) == 2
    assert "symbolic link" in capsys.readouterr().err
    assert main(["robustness", FRONT, "--plot", str(tmp_path / "no" / "x.png")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert not os.path.exists(tmp_path / "target.png")
