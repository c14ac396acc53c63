"""``kick-designer ball``: the drop and roll-out tests of a robot's ball, as JSON, held against
the records' sources; a bad name is a usage error naming it."""

from __future__ import annotations

import json

import pytest

from designer.cli import main
from designer.robot.platform import load_robot


def test_ball_json_meets_the_robots_ball_sources(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ball", "--robot", "nao", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["ball"]["id"] == "spl_street_hockey" and doc["surface"]["id"] == "spl_turf"
    assert {"impact_mps", "restitution"} <= doc["drop"][0].keys()
    assert {"speed_mps", "deceleration_mps2"} <= doc["roll"][0].keys()
    e = load_robot("nao").ball.restitution.nominal
    assert all(abs(d["restitution"] - e) <= 0.05 for d in doc["drop"] + doc["drop_finer"])
    assert [d["impact_mps"] for d in doc["drop"][:5]] == [0.5, 1.0, 1.5, 2.0, 3.0]
    assert all(r["deceleration_mps2"] == pytest.approx(0.35, rel=0.1) for r in doc["roll"])


def test_ball_on_another_surface(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["ball", "--robot", "darwin_op", "--ball", "hl_adultsize_fifa5", "--surface", "hl_turf"]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "FIFA size 5" in out and "meets its sources" in out


def test_an_unknown_surface_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["ball", "--surface", "ice"]) == 2
    assert "surface 'ice': unknown; known are hl_carpet" in capsys.readouterr().err
