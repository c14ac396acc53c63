"""Objectives and the Pareto pick (designer/tools/objectives.py)."""

from __future__ import annotations

import pytest

from designer.errors import TuneError
from designer.tools.candidate import Score
from designer.tools.objectives import (
    NO_TIME_S,
    OBJECTIVES,
    parse_objectives,
    parse_pick,
    pick_point,
    worst,
)


def test_each_objective_reads_its_figure_in_its_sense() -> None:
    s = Score(
        valid=True,
        distance_m=1.8,
        falls=1,
        trials=2,
        trial_mean_m=1.2,
        cop_margin_m=0.004,
        total_time_s=3.1,
        peak_torque=1.2,
    )
    got = {n: o.figure(s) for n, o in OBJECTIVES.items()}
    assert got["distance"] == 1.8 and got["trial_distance"] == 1.2 and got["falls"] == 1.0
    assert got["cop_margin"] == 0.004 and got["total_time"] == 3.1 and got["peak_torque"] == 1.2
    assert got["score"] == pytest.approx(s.value)
    fell = Score(valid=True, distance_m=1.8, fell=True, total_time_s=3.0)
    assert OBJECTIVES["distance"].figure(fell) == 0.0
    assert OBJECTIVES["total_time"].figure(fell) == NO_TIME_S
    assert OBJECTIVES["falls"].sense == "minimize" and OBJECTIVES["distance"].sense == "maximize"
    for o in OBJECTIVES.values():  # an invalid candidate is worse than any that runs
        better = o.figure(s) > worst(o.name, 2) if o.sense == "maximize" else True
        assert better or o.figure(s) < worst(o.name, 2)


def test_objectives_are_checked_against_the_kick_type() -> None:
    assert [o.name for o in parse_objectives("distance, falls", "walk_kick")] == [
        "distance",
        "falls",
    ]
    with pytest.raises(TuneError, match="'cop_margin' is not measured for walk_kick kicks"):
        parse_objectives("distance,cop_margin", "walk_kick")
    with pytest.raises(TuneError, match="'speed' is not one of score, distance"):
        parse_objectives("speed", "stationary")
    with pytest.raises(TuneError, match="'falls' given twice"):
        parse_objectives("falls,falls", "stationary")


def test_a_pick_bounds_then_orders_the_front() -> None:
    points = [
        {"distance": 1.9, "falls": 2.0},
        {"distance": 1.6, "falls": 0.0},
        {"distance": 1.4, "falls": 0.0},
        {"distance": 1.7, "falls": 0.0},
    ]
    names = ["distance", "falls"]
    assert pick_point(points, parse_pick("distance>=1.5,min:falls", names)) == 1
    assert pick_point(points, parse_pick("distance>=1.5,min:falls,max:distance", names)) == 3
    assert pick_point(points, parse_pick("max:distance", names)) == 0
    assert pick_point(points, parse_pick("distance>2", names)) is None
    with pytest.raises(TuneError, match="'speed' is not one of distance, falls"):
        parse_pick("speed>1", names)
    with pytest.raises(TuneError, match="must be NAME>=X"):
        parse_pick("distance=1", names)
