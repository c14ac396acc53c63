import json
import os
import shutil
import stat
import subprocess
import sys
import types
from pathlib import Path

import pytest

from designer.cli import main
from designer.commands.common import plural
from designer.commands.schema import schema_text
from designer.kick.io import load_kick
from designer.robot.platform import load_robot

from .conftest import KICKS, ROOT
from .kick.test_io import BAD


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


def test_every_subcommand_has_help_and_its_arguments_only_in_its_own_parser(capsys):
    from designer.cli import COMMANDS, build_parser

    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    listed = capsys.readouterr().out
    # a module named after a Python keyword carries a trailing underscore (import_: import)
    assert all(name.rstrip("_").replace("_", "-") in listed for name in COMMANDS)
    for name in ("export", "preview-gains"):
        with pytest.raises(SystemExit):
            main([name, "--help"])
        assert "--robots" in capsys.readouterr().out
    argv = ["export", "k.json", "-o", "out.json", "--format", "json"]
    assert build_parser("export").parse_args(argv).format == "json"
    assert build_parser().parse_args(argv).format == "json"
    with pytest.raises(SystemExit):  # the parser of --help alone: export's arguments not added
        build_parser("").parse_args(argv)
    capsys.readouterr()


def test_bench_cli_section_times_the_help_start(capsys):
    assert main(["bench", "--only", "cli", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    cli = figures["cli"]
    assert list(figures) == ["cli"]
    assert list(cli) == ["cli_startup_s", "cli_startup_in_mujoco_steps", "baseline_mujoco_step_us"]
    assert cli["cli_startup_s"] > 0
    # the start over one raw MuJoCo step measured in the same run (designer/tools/bench_baseline)
    steps = cli["cli_startup_s"] / (cli["baseline_mujoco_step_us"] * 1e-6)
    assert cli["cli_startup_in_mujoco_steps"] == pytest.approx(steps, rel=1e-3)


def test_bench_json_is_all_its_stdout(capsys, monkeypatch):
    """What a measured section prints (viser's banner when the web section starts a designer)
    goes to stderr: ``bench --json``'s stdout stays one JSON document."""
    from designer.commands import bench

    def chatty() -> dict[str, float]:
        print("(viser) Server stopped")
        return {"x": 1.0}

    section = types.ModuleType("chatty_section")
    section.chatty = chatty  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "chatty_section", section)
    monkeypatch.setattr(bench, "OPTIONAL", (("cli", "chatty_section", "chatty"),))
    assert main(["bench", "--only", "cli", "--json"]) == 0
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert list(doc) == ["cli"] and doc["cli"]["x"] == 1.0  # with the run's baseline beside it
    assert "Server stopped" in err


def test_schema_command_matches_published_copy(capsys):
    assert main(["schema"]) == 0
    assert capsys.readouterr().out == (ROOT / "kicks" / "kick.schema.json").read_text()
    assert schema_text() == (ROOT / "kicks" / "kick.schema.json").read_text()


def test_mirror_command(tmp_path):
    out = tmp_path / "left.json"
    assert main(["mirror", str(KICKS / "darwin_op" / "front_right.json"), str(out)]) == 0
    assert load_kick(out) == load_kick(KICKS / "darwin_op" / "front_left.json")


def test_mirror_command_mirrors_arm_targets_by_the_robots_axes(tmp_path):
    doc = json.loads((KICKS / "op3" / "front_left.json").read_text())
    doc["format"] = "kick-designer.kick/4"
    doc["elements"][1]["joint_targets"] = {"l_el": 40.0, "r_sho_pitch": -20.0}
    src, out = tmp_path / "in.json", tmp_path / "out.json"
    src.write_text(json.dumps(doc))
    assert main(["mirror", str(src), str(out)]) == 0
    # OP3's elbows turn about x: the angle negates (the name alone says nothing of it)
    assert load_kick(out).elements[1].joint_targets == {"r_el": -40.0, "l_sho_pitch": -20.0}


def test_export_command_and_refusal(tmp_path, capsys):
    out = tmp_path / "k.csv"
    args = ["export", str(KICKS / "darwin_op" / "front_right.json"), "--format", "csv"]
    assert main([*args, "--rate", "50", "-o", str(out)]) == 0
    assert out.read_text().startswith("time,head_pan,")
    bad = tmp_path / "bad.csv"
    assert main(["export", str(BAD / "too_fast.json"), "-o", str(bad)]) == 1
    assert not bad.exists()
    assert "MX-28's 5.24 rad/s no-load speed" in capsys.readouterr().err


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


# ---------------------------------------------------------------------------- hostile files


def _run(*args: str, timeout: float = 120) -> subprocess.CompletedProcess[str]:
    """The command line in a subprocess (a hang fails the test instead of stalling it)."""
    return subprocess.run(
        [sys.executable, "-m", "designer.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=ROOT,
    )


def test_validate_folder_with_fifo_loop_deep_and_huge_numbers(tmp_path):
    folder = tmp_path / "kicks"
    folder.mkdir()
    shutil.copy(KICKS / "darwin_op" / "front_right.json", folder / "good.json")
    os.mkfifo(folder / "pipe.json")
    (folder / "loop.json").symlink_to("loop.json")
    (folder / "deep.json").write_text("[" * 10_000 + "]" * 10_000)
    (folder / "digits.json").write_text('{"format": ' + "1" * 5000 + "}")
    proc = _run("validate", str(folder))
    out = proc.stdout + proc.stderr
    assert proc.returncode == 2, out  # unreadable files: an I/O error
    assert "Traceback" not in out
    assert f"{folder / 'pipe.json'}: cannot be read: is a FIFO" in out
    assert f"{folder / 'loop.json'}: cannot be read: symbolic link loop" in out
    assert "nesting deeper than 32 levels" in out
    assert f"{folder / 'digits.json'}: format: a number of 5000 digits" in out
    assert "numbers may have at most 64 digits" in out
    assert f"{folder / 'good.json'}: ok" in out  # the rest of the folder is still checked
    assert "5 files, 2 invalid, 2 unreadable" in proc.stderr
    # without the unreadable ones: invalid files give exit 1
    (folder / "pipe.json").unlink()
    (folder / "loop.json").unlink()
    assert _run("validate", str(folder)).returncode == 1


def test_validate_usage_errors(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["validate", str(tmp_path / "empty")]) == 2
    assert "holds no kick files" in capsys.readouterr().err
    (tmp_path / "x.json").mkdir()
    assert main(["validate", str(tmp_path / "x.json")]) == 2
    assert "is a folder, not a kick file" in capsys.readouterr().err


def test_validate_strict_says_what_failed_and_plurals(capsys, tmp_path):
    data = json.loads((KICKS / "darwin_op" / "front_right.json").read_text())
    data["elements"][0]["duration"] = 0.3  # a fast torso shift: valid, with one ZMP warning
    path = str(tmp_path / "front_right.json")
    Path(path).write_text(json.dumps(data))
    assert main(["validate", path]) == 0
    captured = capsys.readouterr()
    assert f"{path}: ok (1 warning)" in captured.out
    assert "1 file, 0 invalid" in captured.err
    assert main(["validate", "--strict", path]) == 1
    captured = capsys.readouterr()
    assert f"{path}: fails --strict (1 warning, listed above)" in captured.out
    assert "warning: " in captured.out and "ok" not in captured.out
    assert main(["validate", str(BAD / "zero_duration.json")]) == 1
    assert "invalid (1 error)" in capsys.readouterr().out


def test_plural():
    assert plural(1, "fall") == "1 fall"
    assert plural(0, "fall") == "0 falls"
    assert plural(2, "trial") == "2 trials"


def test_export_output_rules(tmp_path, capsys):
    kick = str(KICKS / "darwin_op" / "front_right.json")
    read_only = tmp_path / "ro.csv"
    read_only.write_text("keep")
    read_only.chmod(0o444)
    assert main(["export", kick, "-o", str(read_only)]) == 2
    assert "read-only" in capsys.readouterr().err
    assert read_only.read_text() == "keep"
    assert main(["export", kick, "-o", str(read_only), "--force"]) == 0
    assert read_only.read_text().startswith("time,")
    assert stat.S_IMODE(read_only.stat().st_mode) == 0o444  # its mode is kept
    target = tmp_path / "target.csv"
    target.write_text("keep")
    (tmp_path / "link.csv").symlink_to(target)
    assert main(["export", kick, "-o", str(tmp_path / "link.csv")]) == 2
    assert "symbolic link" in capsys.readouterr().err
    assert target.read_text() == "keep"
    assert main(["export", kick, "-o", str(tmp_path / "missing" / "k.csv")]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert not (tmp_path / "missing").exists()
    old = os.umask(0o022)
    try:
        assert main(["export", kick, "-o", str(tmp_path / "new.csv")]) == 0
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "new.csv").stat().st_mode) == 0o644


def test_export_help_says_what_happens_to_links_and_folders(capsys):
    with pytest.raises(SystemExit):
        main(["export", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "symbolic link at OUT is refused" in text
    assert "folder of OUT must exist" in text
    assert "--force" in text


@pytest.mark.parametrize(
    "args",
    [
        ["validate", "{f}"],
        ["export", "{f}", "-o", "{out}"],
        ["mirror", "{f}", "{out}"],
        ["simulate", "{f}"],
        ["render", "{f}", "-o", "{out}.mp4"],
        ["tune", "{f}", "-o", "{out}"],
    ],
)
def test_missing_file_is_exit_2_with_one_line(args, tmp_path, capsys):
    missing = str(tmp_path / "no_such.json")
    argv = [a.format(f=missing, out=tmp_path / "out") for a in args]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such file" in err[0] and "Errno" not in err[0], err


@pytest.mark.parametrize(
    "args",
    [["simulate", "{f}"], ["render", "{f}", "-o", "{out}.mp4"], ["tune", "{f}", "-o", "{out}"]],
)
def test_sim_commands_refuse_invalid_kicks(args, tmp_path, capsys):
    argv = [a.format(f=BAD / "too_fast.json", out=tmp_path / "out") for a in args]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert "over the Dynamixel MX-28's 5.24 rad/s no-load speed" in err
    assert "fails validation (5 errors): not run (--force runs it anyway)" in err
    assert not list(tmp_path.iterdir())


def test_misspelt_option_shows_the_subcommands_usage(capsys):
    with pytest.raises(SystemExit) as info:
        main(["simulate", str(KICKS / "darwin_op" / "front_right.json"), "--trails", "5"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: kick-designer simulate")
    assert "did you mean --trials?" in err
    with pytest.raises(SystemExit):  # no abbreviations: --tri is not --trials
        main(["simulate", str(KICKS / "darwin_op" / "front_right.json"), "--tri", "5"])
    assert "usage: kick-designer simulate" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "runs"),
    [
        (["simulate", str(KICKS / "darwin_op" / "front_right.json")], "simulations"),
        (["play", str(KICKS / "darwin_op" / "walk_front_right.json")], "plays"),
        (["walk", "--robot", "darwin_op", "--command", "0.1", "0", "0", "1"], "walks"),
    ],
)
def test_trials_without_randomize_or_below_one_are_refused(args, runs, capsys):
    assert main([*args, "--trials", "5"]) == 2
    assert f"5 identical {runs}: add --randomize" in capsys.readouterr().err
    assert main([*args, "--trials", "0"]) == 2
    assert "--trials 0: must be at least 1" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args",
    [
        [
            "play",
            str(KICKS / "darwin_op" / "walk_front_right.json"),
            "--trials",
            "2",
            "--randomize",
        ],
        ["simulate", str(KICKS / "darwin_op" / "front_right.json"), "--trials", "2", "--randomize"],
        ["compare", "--robot", "darwin_op", "--trials", "2"],
        ["robustness", str(KICKS / "darwin_op" / "front_right.json")],
    ],
)
def test_fewer_than_one_job_is_refused_in_the_same_words(args, capsys):
    assert main([*args, "--jobs", "0"]) == 2
    assert f"kick-designer {args[0]}: --jobs 0: must be at least 1" in capsys.readouterr().err


def test_ball_offset_into_the_foot_is_refused_with_the_limit(capsys):
    kick = str(KICKS / "darwin_op" / "front_right.json")
    assert main(["simulate", kick, "--ball-offset", "-0.01", "0"]) == 2
    err = capsys.readouterr().err
    assert "puts the ball 10.0 mm into the right foot" in err
    radius = load_robot("darwin_op").ball.radius_m  # the platform's ball (robots/balls.toml)
    assert "DX ≥ 0.0000 m" in err and f"radius {radius:.4f} m" in err
    side = str(KICKS / "darwin_op" / "side_right.json")
    assert main(["render", side, "-o", "x.mp4", "--ball-offset", "0", "0.01"]) == 2
    assert "DY ≤ 0.0000 m" in capsys.readouterr().err


def _long_kick(tmp_path) -> str:
    doc = json.loads((KICKS / "darwin_op" / "front_right.json").read_text())
    last = dict(doc["elements"][-1], support="double", duration=10.0, profile="smooth")
    doc["elements"] += [last] * 30  # 300 s more: beyond MAX_SAMPLES at 100 Hz
    path = tmp_path / "long.json"
    path.write_text(json.dumps(doc))
    return str(path)


@pytest.mark.parametrize("command", ["export", "simulate"])
def test_work_limit_is_exit_1_with_one_line(command, tmp_path, capsys):
    argv = [command, _long_kick(tmp_path)]
    if command == "export":
        argv += ["-o", str(tmp_path / "out.csv")]
    assert main(argv) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "the limit is 20000 samples" in err[0], err


def test_mirror_refuses_a_bad_name(tmp_path, capsys):
    out = tmp_path / "m.json"
    src = str(KICKS / "darwin_op" / "front_right.json")
    assert main(["mirror", src, str(out), "--name", "Bad Name"]) == 2
    assert "--name 'Bad Name'" in capsys.readouterr().err
    assert not out.exists()


def test_validate_json_lists_unreadable_files(tmp_path, capsys):
    shutil.copy(KICKS / "darwin_op" / "front_right.json", tmp_path / "good.json")
    os.mkfifo(tmp_path / "pipe.json")
    assert main(["validate", "--json", str(tmp_path)]) == 2
    doc = json.loads(capsys.readouterr().out)
    by_file = {Path(f["file"]).name: f for f in doc["files"]}
    assert doc["valid"] is False
    assert by_file["good.json"]["valid"] is True
    assert by_file["pipe.json"] == {
        "file": str(tmp_path / "pipe.json"),
        "valid": False,
        "unreadable": "is a FIFO (named pipe), not a regular file",
    }


def test_a_reader_that_goes_away_ends_the_command_quietly():
    """``kick-designer schema | head -c 1``: the pipe closes before the schema is written; the
    command ends with 141 (as a SIGPIPE-killed command) and prints nothing to stderr."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "designer.cli", "schema"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=ROOT,
    )
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # before the interpreter has started: every write meets a closed pipe
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=120) == 141
    assert err == ""
