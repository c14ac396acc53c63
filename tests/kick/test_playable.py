"""Kick types without a controller (a walk_kick without its step sequence) are said to be so
everywhere; preview kicks are played by the hybrid walk controller and walk-kick files (format 2)
inside the walk, and both are refused, with where they are played, by the stationary one
(simulate, export, the API)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from fastapi.testclient import TestClient

from designer.cli import main
from designer.errors import NotPlayableError
from designer.kick.io import Kick, dump_kick, load_kick
from designer.kick.playable import PLAYABLE_TYPES, check_playable, not_playable
from designer.motion.trajectory import generate
from designer.robot.platform import load_robot
from designer.sim.run import simulate
from designer.tools.export import export_bytes
from designer.validate.report import validate_kick
from server.http.api import create_app

from ..conftest import KICKS

FRONT = KICKS / "darwin_op" / "front_right.json"
UNPLAYABLE = ("walk_kick",)
PREVIEW = KICKS / "darwin_op" / "preview_front_right.json"
ELSEWHERE = {"walk_kick": "not yet playable", "preview": "played by the hybrid walk controller"}


def relabelled(kind: str) -> Kick:
    return load_kick(FRONT).model_copy(update={"type": kind})


def test_the_three_controllers_exist() -> None:
    assert frozenset({"stationary", "walk_kick", "preview"}) == PLAYABLE_TYPES
    check_playable(load_kick(FRONT))  # no error
    check_playable(load_kick(PREVIEW), "preview")
    with pytest.raises(NotPlayableError, match="played by the stationary kick controller"):
        check_playable(load_kick(FRONT), "preview")


def test_a_walk_kick_file_is_playable_but_only_inside_the_walk(
    capsys: pytest.CaptureFixture[str],
) -> None:
    kick = load_kick(KICKS / "darwin_op" / "walk_front_right.json")
    assert not_playable(kick) is None
    report = validate_kick(kick, load_robot(kick.robot))
    assert report.ok and not [p for p in report.warnings if p.path == "type"]
    with pytest.raises(NotPlayableError, match="kick-designer play"):
        simulate(kick, load_robot(kick.robot))
    assert main(["simulate", str(KICKS / "darwin_op" / "walk_front_right.json")]) == 1
    assert "plays inside the walk" in capsys.readouterr().err


def test_a_preview_kick_validates_without_the_type_warning() -> None:
    kick = load_kick(PREVIEW)
    report = validate_kick(kick, load_robot(kick.robot))
    assert report.ok, report.errors
    assert not [p for p in report.warnings if p.path == "type"]


@pytest.mark.parametrize("kind", UNPLAYABLE)
def test_validation_warns_that_the_type_is_not_playable(kind: str) -> None:
    kick = relabelled(kind)
    report = validate_kick(kick, load_robot(kick.robot))
    said = [p for p in report.warnings if p.path == "type"]
    assert said and "not yet playable" in said[0].message and repr(kind) in said[0].message


@pytest.mark.parametrize("kind", [*UNPLAYABLE, "preview"])
def test_export_and_simulation_refuse_the_type(kind: str) -> None:
    kick = relabelled(kind)
    robot = load_robot(kick.robot)
    with pytest.raises(NotPlayableError, match=ELSEWHERE[kind]):
        export_bytes(kick, generate(kick, robot), "csv")
    with pytest.raises(NotPlayableError, match=ELSEWHERE[kind]):
        simulate(kick, robot)


def test_the_cli_refuses_with_the_reason(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "walk.json"
    path.write_text(dump_kick(relabelled("walk_kick")))
    assert main(["validate", str(path)]) == 0  # a valid element table, with its warning
    assert "not yet playable" in capsys.readouterr().out
    assert main(["validate", "--strict", str(path)]) == 1
    capsys.readouterr()
    out = tmp_path / "walk.csv"
    assert main(["export", str(path), "-o", str(out)]) == 1
    assert "not yet playable" in capsys.readouterr().err and not out.exists()
    assert main(["simulate", str(path)]) == 1
    assert "not yet playable" in capsys.readouterr().err


def test_the_api_refuses_with_422(tmp_path: Path) -> None:
    shutil.copytree(KICKS, tmp_path / "kicks")
    # a preview file (valid) under a stationary file's name: the stationary kick's front_right
    # relabelled is not valid as a preview kick at the authors' walk height (issue 22)
    kick = load_kick(PREVIEW).model_copy(update={"name": "front_right"})
    (tmp_path / "kicks" / "darwin_op" / "front_right.json").write_text(dump_kick(kick))
    app = create_app(tmp_path / "kicks")
    headers = {"Content-Type": "application/json"}
    with TestClient(app, base_url="http://127.0.0.1:8000", headers=headers) as c:
        body = json.dumps(json.loads(dump_kick(kick)))
        for r in (
            c.post("/api/simulate", content=body),
            c.get("/api/kicks/darwin_op/front_right/export"),
        ):
            assert r.status_code == 422, r.text
            assert ELSEWHERE["preview"] in r.json()["detail"]
            assert r.json()["problems"][0]["path"] == "type"
