import json
import subprocess
import sys

from designer.cli import main
from designer.commands.schema import schema_text
from designer.kickfile import load_kick

from .conftest import KICKS, ROOT
from .test_kickfile import BAD


def test_validate_exit_codes(capsys):
    assert main(["validate", str(KICKS)]) == 0
    assert main(["validate", str(BAD / "unreachable.json")]) == 1
    out = capsys.readouterr().out
    assert "bad_kicks/unreachable.json: elements[3].right_foot: unreachable" in out
    assert main(["validate", "no/such/file.json"]) == 2


def test_validate_json_report(capsys):
    assert main(["validate", "--json", str(BAD / "nan.json"), str(KICKS / "op3")]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["valid"] is False
    by_file = {f["file"]: f for f in doc["files"]}
    nan = by_file[str(BAD / "nan.json")]
    assert nan["errors"][0]["path"] == "elements[1].right_foot.z"
    assert all(f["valid"] for name, f in by_file.items() if "op3" in name)


def test_no_traceback_on_bad_input():
    proc = subprocess.run(
        [sys.executable, "-m", "designer.cli", "validate", str(BAD / "malformed.json")],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr + proc.stdout
    assert "malformed JSON at line 41 column 25" in proc.stdout


def test_every_subcommand_has_help(capsys):
    for cmd in ("validate", "schema", "mirror", "export", "robots", "bench"):
        try:
            main([cmd, "--help"])
        except SystemExit as exc:
            assert exc.code == 0
        assert "--robots" in capsys.readouterr().out


def test_schema_command_matches_published_copy(capsys):
    assert main(["schema"]) == 0
    assert capsys.readouterr().out == (ROOT / "kicks" / "kick.schema.json").read_text()
    assert schema_text() == (ROOT / "kicks" / "kick.schema.json").read_text()


def test_mirror_command(tmp_path):
    out = tmp_path / "left.json"
    assert main(["mirror", str(KICKS / "darwin_op" / "front_right.json"), str(out)]) == 0
    assert load_kick(out) == load_kick(KICKS / "darwin_op" / "front_left.json")


def test_export_command_and_refusal(tmp_path, capsys):
    out = tmp_path / "k.csv"
    args = ["export", str(KICKS / "darwin_op" / "front_right.json"), "--format", "csv"]
    assert main([*args, "--rate", "50", "-o", str(out)]) == 0
    assert out.read_text().startswith("time,head_pan,")
    bad = tmp_path / "bad.csv"
    assert main(["export", str(BAD / "too_fast.json"), "-o", str(bad)]) == 1
    assert not bad.exists()
    assert "MX-28's 5.76 rad/s no-load speed" in capsys.readouterr().err


def test_robots_command(capsys):
    assert main(["robots", "--json"]) == 0
    rows = {r["id"]: r for r in json.loads(capsys.readouterr().out)["robots"]}
    assert rows["darwin_op"]["dof"] == 20 and rows["darwin_op"]["control_rate_hz"] == 100
    assert rows["nao"]["ik"] == "numeric"


def test_robots_option_points_elsewhere(tmp_path, capsys):
    assert main(["robots", "--robots", str(tmp_path)]) == 0
    assert str(tmp_path) in capsys.readouterr().out
    assert main(["validate", "--robots", str(tmp_path), str(KICKS / "op3")]) == 1
    assert "unknown robot 'op3'" in capsys.readouterr().out


def test_robots_folder_that_does_not_exist(capsys):
    assert main(["robots", "--robots", "/no/such/folder"]) == 2
    assert "no such folder" in capsys.readouterr().err
