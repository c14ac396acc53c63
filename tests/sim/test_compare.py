"""``kick-designer compare``: Table I in simulation, each controller's shipped darwin_op kick."""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest

from designer.cli import main
from designer.errors import WorkLimitError
from designer.robot.platform import load_robot
from designer.sim import compare as compare_module
from designer.sim.compare import (
    CONTROLLERS,
    CompareError,
    check_kicks,
    compare,
    compare_seconds,
    figure6_path,
    shipped_kicks,
    shipped_paths,
)

from ..conftest import KICKS

PNG = b"\x89PNG\r\n\x1a\n"


def test_compare_plays_each_controller_and_reports_like_simulate_trials() -> None:
    robot = load_robot("darwin_op")
    done: list[int] = []
    result = compare(robot, trials=1, seed=3, jobs=1, progress=done.append)
    assert sum(done) == 3
    doc: dict[str, Any] = result.to_json()
    assert list(doc) == ["stationary", "walk_kick", "preview"]
    for controller in CONTROLLERS:
        s = doc[controller]
        assert isinstance(s, dict) and s["trials"] == 1 and s["falls"] == 0
        for key in ("distance_m", "start_time_s", "total_time_s"):
            assert s[key]["mean"] is not None and s[key]["std"] == 0.0
        (run,) = s["runs"]
        assert run["type"] == controller and run["kicked"]
    # the same draw for each controller: the ball at the same bearing
    bearings = {doc[c]["runs"][0]["bearing_deg"] for c in CONTROLLERS}
    assert len(bearings) == 1
    st, wk, pv = (doc[c] for c in CONTROLLERS)
    # the paper's order of times: the stationary kick stops, the others kick inside the walk
    assert st["total_time_s"]["mean"] > 3.0 * max(
        wk["total_time_s"]["mean"], pv["total_time_s"]["mean"]
    )
    assert st["distance_m"]["mean"] > wk["distance_m"]["mean"]
    table = result.table()
    assert "stationary kick" in table and "4.11" in table and "0.95" in table


def test_compare_cli_json_and_plots(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "table.png"
    code = main(["compare", "--trials", "1", "--jobs", "1", "--json", "--plot", str(out)])
    assert code == 0
    doc = json.loads(capsys.readouterr().out)
    assert set(doc) == {"stationary", "walk_kick", "preview"}
    assert doc["preview"]["kick"] == "preview_front_right"
    assert out.read_bytes().startswith(PNG)
    assert figure6_path(out).read_bytes().startswith(PNG)


def test_compare_refusals(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["compare", "--trials", "0"]) == 2
    assert "--trials 0" in capsys.readouterr().err
    assert main(["compare", "--trials", "100"]) == 1
    err = capsys.readouterr().err
    assert "trials 100" in err and "limit is 2500 s" in err
    assert main(["compare", "--robot", "no_such_robot", "--trials", "1"]) == 1
    assert "no_such_robot" in capsys.readouterr().err
    missing = tmp_path / "nowhere" / "out.png"
    assert main(["compare", "--trials", "1", "--plot", str(missing)]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_the_plot_never_replaces_a_compared_kick(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copytree(KICKS, tmp_path / "kicks")
    monkeypatch.setattr(compare_module, "DEFAULT_KICKS_DIR", tmp_path / "kicks")
    kick = shipped_paths("darwin_op")["stationary"]
    assert kick.is_relative_to(tmp_path)
    before = kick.read_bytes()
    assert main(["compare", "--trials", "1", "--plot", str(kick), "--force"]) == 2
    assert "is the input file" in capsys.readouterr().err
    assert kick.read_bytes() == before


def test_the_work_is_bounded_and_the_kicks_checked(tmp_path: Path) -> None:
    robot = load_robot("darwin_op")
    kicks = shipped_kicks(robot)
    assert compare_seconds(kicks, 20) < 2500.0
    with pytest.raises(WorkLimitError) as info:
        compare(robot, trials=60, kicks=kicks)
    assert info.value.field == "trials"
    swapped = {**kicks, "walk_kick": kicks["preview"]}
    with pytest.raises(CompareError, match=r"kicks\.walk_kick: preview_front_right has type"):
        check_kicks(robot, swapped)
    with pytest.raises(CompareError, match="missing: preview"):
        check_kicks(robot, {c: kicks[c] for c in ("stationary", "walk_kick")})
    (tmp_path / "darwin_op").mkdir()
    with pytest.raises(CompareError, match=r"front_right\.json: no stationary kick file"):
        shipped_kicks(robot, tmp_path)


def test_bench_has_its_compare_rows() -> None:
    """``kick-designer bench --only compare``: the wall time of a small compare on the pool."""
    from designer.tools.bench import bench_compare

    figures = bench_compare(trials=1)
    assert figures["compare_wall_s_trials1"] > 0.0 and figures["compare_sim_x_wall"] > 0.0
    assert figures["compare_stationary_total_s"] > figures["compare_walk_kick_total_s"]
    ratio = figures["compare_preview_distance_m"] / figures["compare_stationary_distance_m"]
    assert figures["compare_preview_over_stationary"] == pytest.approx(ratio, abs=1e-3)
