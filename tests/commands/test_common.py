"""Output files of the commands (designer/commands/common.py): the input file is never
replaced, an existing kick file only with --force, other outputs are remade."""

from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest

from designer.cli import main
from designer.commands.common import is_kick_file, output_refusal

from ..conftest import KICKS

FRONT_RIGHT = KICKS / "darwin_op" / "front_right.json"


@pytest.fixture
def kick(tmp_path: Path) -> Path:
    path = tmp_path / "in.json"
    shutil.copy(FRONT_RIGHT, path)
    return path


def test_export_never_writes_over_its_input(kick: Path, tmp_path: Path, capsys) -> None:
    before = kick.read_bytes()
    same = tmp_path / "sub" / ".." / "in.json"  # the same file, spelt otherwise
    (tmp_path / "sub").mkdir()
    hard = tmp_path / "hard.json"
    os.link(kick, hard)
    for out in (kick, same):
        for force in ([], ["--force"]):
            assert main(["export", str(kick), "-o", str(out), *force]) == 2
            err = capsys.readouterr().err
            assert f"{out} is the input file {kick}: not replaced" in err
    assert main(["export", str(hard), "-o", str(kick), "--force"]) == 2  # a hard link of it
    assert "is the input file" in capsys.readouterr().err
    assert kick.read_bytes() == before


def test_an_existing_kick_file_is_replaced_only_with_force(kick: Path, tmp_path: Path, capsys):
    other = tmp_path / "other.json"
    shutil.copy(KICKS / "darwin_op" / "front_left.json", other)
    before = other.read_bytes()
    assert main(["export", str(kick), "-o", str(other)]) == 2
    assert f"{other} is an existing kick file: not replaced (--force replaces it)" in (
        capsys.readouterr().err
    )
    assert other.read_bytes() == before
    assert main(["export", str(kick), "-o", str(other), "--force"]) == 0
    assert other.read_text().startswith("time,")


def test_other_existing_outputs_are_remade(kick: Path, tmp_path: Path) -> None:
    out = tmp_path / "k.csv"
    out.write_text('{"not": "a kick"}')
    assert main(["export", str(kick), "-o", str(out)]) == 0
    assert out.read_text().startswith("time,")
    assert main(["export", str(kick), "-o", str(out)]) == 0  # again: a CSV is remade


def test_an_invalid_kick_file_is_still_a_kick_file(tmp_path: Path) -> None:
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "kick-designer.kick/1", "robot": "darwin_op", "elements": 3}')
    assert is_kick_file(broken)
    unversioned = tmp_path / "unversioned.json"
    unversioned.write_text('{"robot": "darwin_op", "type": "stationary"}')
    assert is_kick_file(unversioned)
    for text in ("time,head_pan\n", "[1, 2]", '{"robot": "darwin_op"}'):
        (tmp_path / "x").write_text(text)
        assert not is_kick_file(tmp_path / "x")
    assert not is_kick_file(tmp_path / "missing.json")


def test_a_fifo_at_the_output_is_judged_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "out.csv"
    os.mkfifo(fifo)
    answer: list[bool] = []
    worker = threading.Thread(target=lambda: answer.append(is_kick_file(fifo)), daemon=True)
    worker.start()
    worker.join(timeout=10)  # hang guard: a blocking open never returns
    assert answer == [False]


@pytest.mark.parametrize(
    "args",
    [
        ["mirror", "{k}", "{out}"],
        ["tune", "{k}", "-o", "{out}"],
        ["simulate", "{k}", "--record", "{out}"],
        ["robustness", "{k}", "--plot", "{out}"],
        ["walk", "--robot", "darwin_op", "--command", "0.1", "0", "0", "1", "--record", "{out}"],
    ],
)
def test_every_command_with_an_output_keeps_kick_files(args, kick: Path, tmp_path, capsys) -> None:
    other = tmp_path / "other.json"
    shutil.copy(FRONT_RIGHT, other)
    for out, message in ((kick, "is the input file"), (other, "is an existing kick file")):
        if out == kick and "{k}" not in args:
            continue
        before = out.read_bytes()
        argv = [a.format(k=kick, out=out) for a in args]
        assert main(argv) == 2
        assert message in capsys.readouterr().err
        assert out.read_bytes() == before


def test_mirror_writes_a_new_kick_and_refuses_its_input(kick: Path, tmp_path: Path) -> None:
    assert output_refusal(str(kick), force=True, inputs=[str(kick)]) is not None
    out = tmp_path / "left.json"
    assert main(["mirror", str(kick), str(out)]) == 0
    assert main(["mirror", str(kick), str(out)]) == 2  # now a kick file
    assert main(["mirror", str(kick), str(out), "--force"]) == 0


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "front_right.json", "--ball", "beach"],
        ["play", "front_right.json", "--ball", "beach"],
        ["compare", "--robot", "darwin_op", "--ball", "beach"],
        ["ball", "--robot", "darwin_op", "--ball", "beach"],
    ],
)
def test_every_command_that_plays_a_ball_refuses_an_unknown_one(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    kick = str(KICKS / "darwin_op" / "front_right.json")
    assert main([kick if a == "front_right.json" else a for a in args]) == 2
    assert "ball 'beach': unknown; known are" in capsys.readouterr().err
