"""Kick search by differential evolution (designer/tools/tune.py, ``tune --sampler de``): what it
changes, that it finds a longer kick, the CLI."""

from __future__ import annotations

import json
from typing import Any

import pytest

from designer.cli import main
from designer.errors import KickDesignerError
from designer.kick.io import kick_from_dict, load_kick
from designer.robot.platform import load_robot
from designer.tools.knobs import element_knobs as knobs
from designer.tools.knobs import get_value, strike_element, values
from designer.tools.tune import tune
from designer.validate.report import validate_kick

from ..conftest import ROOT

FRONT = ROOT / "kicks" / "darwin_op" / "front_right.json"


def _slowed(seconds: float = 0.3):
    """The shipped front kick with a slower strike: it rolls the ball about 1 m."""
    kick = load_kick(FRONT)
    doc = kick.model_dump()
    doc["elements"][strike_element(kick)]["duration"] = seconds
    return kick_from_dict(doc)


def test_knobs_are_the_kick_foot_in_the_wind_up_and_the_strike() -> None:
    kick = load_kick(FRONT)
    ks = knobs(kick)
    paths = [k.path for k in ks]
    assert strike_element(kick) == 3
    assert "elements[2].right_foot.x" in paths and "elements[3].right_foot.pitch" in paths
    assert "elements[3].duration" in paths and "elements[2].torso.pitch" in paths
    assert not any("left_foot" in p for p in paths)  # the support foot stays where it is
    assert values(kick, ks)[paths.index("elements[3].duration")] == kick.elements[3].duration


def test_tune_finds_a_longer_kick_and_changes_only_its_knobs() -> None:
    robot = load_robot("darwin_op")
    slow = _slowed()
    result = tune(
        slow, robot, iterations=2, popsize=1, trials=0, spans=(0.01, 8.0, 0.1), score="nominal"
    )
    assert result.after.value > result.before.value + 0.2
    assert result.after.distance_m > result.before.distance_m
    assert validate_kick(result.kick, robot).ok
    before, after = slow.model_dump(), result.kick.model_dump()
    for k in result.knobs:  # within the search range, then blank them out
        assert k.low - 1e-9 <= get_value(after, k.path) <= k.high + 1e-9
        assert k.low < get_value(before, k.path) < k.high
        for doc in (before, after):
            *parents, field = k.path.replace("[", ".").replace("]", "").split(".")
            node: Any = doc
            for p in parents:
                node = node[int(p)] if p.isdigit() else node[p]
            node.pop(field)
    assert before == after  # nothing else moved


def test_a_kick_without_a_swing_element_has_nothing_to_tune() -> None:
    doc = load_kick(FRONT).model_dump()
    for e in doc["elements"]:
        e["profile"] = "smooth"
    with pytest.raises(KickDesignerError, match="nothing to tune"):
        knobs(kick_from_dict(doc))


def test_cli_tune_writes_the_tuned_kick(tmp_path, capsys) -> None:
    src = tmp_path / "slow.json"
    src.write_text(json.dumps(_slowed().model_dump()))
    out = tmp_path / "tuned.json"
    args = ["tune", str(src), "-o", str(out), "--sampler", "de", "--iterations", "1", "--popsize"]
    args.append("1")
    assert main([*args, "--trials", "0", "--span", "0.01", "8", "0.1", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["improved"] and doc["after"]["score_m"] > doc["before"]["score_m"]
    assert load_kick(out).elements[3].duration != 0.3
    assert main([*args, "--iterations", "0"]) == 2
    assert "--iterations must be at least 1" in capsys.readouterr().err
    assert main([*args, "--span", "0.01", "0", "0.1"]) == 2
    assert "--span DEG = 0.0: must be > 0" in capsys.readouterr().err


def test_cli_tune_score_option(tmp_path, capsys) -> None:
    out = tmp_path / "tuned.json"
    args = ["tune", str(FRONT), "-o", str(out), "--iterations", "1", "--popsize", "1"]
    with pytest.raises(SystemExit) as exit_:
        main([*args, "--score", "mean"])
    assert exit_.value.code == 2
    assert "invalid choice: 'mean'" in capsys.readouterr().err
