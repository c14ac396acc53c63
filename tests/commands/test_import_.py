"""``kick-designer import upenn``: the fixtures' tables written as kick files, bad Lua and bad
options refused with one message and an exit code (never a traceback); ``compare --kicks
authors`` on them."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

pytest.importorskip("lupa")

from designer.cli import main
from designer.kick.io import load_kick

from ..tools.test_upenn_import import FIXTURES

KICK = str(FIXTURES / "Config_Test_Kick.lua")
WALK = str(FIXTURES / "Config_Test_Walk.lua")


def test_import_writes_one_file_per_entry(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["import", "upenn", KICK, "--walk", WALK, "-o", str(tmp_path)]) == 0
    assert main(["import", "upenn", WALK, "-o", str(tmp_path)]) == 0
    out, err = capsys.readouterr()
    names = sorted(p.stem for p in tmp_path.glob("*.json"))
    assert names == [
        "upenn_kick_forward_left",
        "upenn_kick_forward_right",
        "upenn_kick_side_left",
        "upenn_kick_side_right",
        "upenn_walk_front_left",
        "upenn_walk_front_right",
        "upenn_walk_side_left",
        "upenn_walk_side_right",
    ]
    assert "wrote " in out and "left out walk.walkKickDef['FrontLeft2']: 4 steps" in err
    assert load_kick(tmp_path / "upenn_kick_forward_right.json").type == "stationary"
    # a second import refuses to replace the kick files unless --force
    assert main(["import", "upenn", WALK, "-o", str(tmp_path)]) == 2
    assert main(["import", "upenn", WALK, "-o", str(tmp_path), "--force"]) == 0


def test_import_of_one_entry_to_a_file(tmp_path: Path) -> None:
    out = tmp_path / "mine.json"
    args = ["import", "upenn", KICK, "--walk", WALK, "--kick", "kickSideRight", "-o", str(out)]
    assert main(args) == 0
    assert load_kick(out).name == "upenn_kick_side_right"


@pytest.mark.parametrize(
    ("lua", "extra", "code", "message"),
    [
        ("kick = {def = {}\n", [], 1, "bad.lua:2: "),
        ("os.execute('ls')", [], 1, "bad.lua:1: attempt to index a nil value (global 'os')"),
        ("while true do end", [], 1, "runs too long"),
        (
            "kick = {def = {k = {supportLeg = 0, def = {{1, 0.6, {0, 0, 0}}}}}}",
            [],
            1,
            "pass --walk",
        ),
        ("x = 1", ["--walk", WALK], 1, "nothing to import"),
        (Path(WALK).read_text(), ["-o", "/no/such/folder"], 2, "no such folder"),
    ],
)
def test_bad_input_is_one_message_and_an_exit_code(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    lua: str,
    extra: list[str],
    code: int,
    message: str,
) -> None:
    bad = tmp_path / "bad.lua"
    bad.write_text(lua)
    args = ["import", "upenn", str(bad), "-o", str(tmp_path), *extra]
    assert main(args) == code
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err
    assert err.startswith("kick-designer import: ")


def test_several_kicks_to_one_file_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["import", "upenn", WALK, "-o", str(tmp_path / "x.json")]) == 2
    assert "a .json file holds one kick, the import gives 4" in capsys.readouterr().err


def test_compare_kicks_authors_needs_their_folder(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    monkeypatch.delenv("KICK_DESIGNER_UPENN", raising=False)
    assert main(["compare", "--kicks", "authors", "--trials", "1"]) == 2
    assert "--upenn DIR or $KICK_DESIGNER_UPENN" in capsys.readouterr().err
    assert main(["compare", "--kicks", "authors", "--upenn", str(tmp_path), "--trials", "1"]) == 1
    assert "neither Config_OP_Kick.lua and Config_OP_Walk.lua" in capsys.readouterr().err


@pytest.mark.slow
def test_compare_kicks_authors_plays_the_imported_kicks_with_todays_keys(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    shutil.copyfile(KICK, tmp_path / "Config_OP_Kick.lua")
    shutil.copyfile(WALK, tmp_path / "Config_OP_Walk.lua")
    args = ["compare", "--trials", "1", "--jobs", "1", "--json"]
    assert main([*args, "--kicks", "authors", "--upenn", str(tmp_path)]) == 0
    authors = json.loads(capsys.readouterr().out)
    assert main(args) == 0
    shipped = json.loads(capsys.readouterr().out)
    assert authors.keys() == shipped.keys()
    for controller in authors:
        assert authors[controller].keys() == shipped[controller].keys()
    assert authors["stationary"]["kick"] == "upenn_kick_forward_right"
    assert authors["walk_kick"]["kick"] == "upenn_walk_front_right"
    assert authors["preview"]["kick"] == shipped["preview"]["kick"]
