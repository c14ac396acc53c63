"""``kick-designer serve``: usage errors at start, the addresses and token it prints."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import urllib.error
import urllib.request
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from designer.cli import main
from designer.commands.serve import announce
from server import addresses

from .conftest import KICKS, ROOT


@pytest.mark.parametrize(
    ("argv", "named"),
    [
        (["--robot", "pepper"], "known robots: darwin_op, nao, nimbro_op2x, op3"),
        (["--kick", "scissor_kick"], "known kicks: front_left, front_right"),
        (["--robot", "op3", "--kick", "nope"], "known kicks: "),
        (["--port", "70000"], "not a port"),
    ],
)
def test_unknown_robot_or_kick_is_a_usage_error(
    argv: list[str], named: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["serve", "--port", "0", "--viser-port", "0", *argv]) == 2
    err = capsys.readouterr().err
    assert named in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("token", ["a b", " ", "", "t;ok", "x" * 257])
def test_a_token_outside_the_rule_is_refused_with_the_rule(
    token: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as info:
        main(["serve", "--port", "0", "--viser-port", "0", "--token", token])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    assert last.startswith("kick-designer serve: error: argument --token: ")
    assert repr(token[:40]) in last and "letters, digits or '._~-'" in last


def test_a_wildcard_host_prints_real_addresses_and_a_warning() -> None:
    shown = addresses.display_addresses("0.0.0.0")
    assert "0.0.0.0" not in shown and shown[-1] == "127.0.0.1"
    assert set(shown) <= addresses.accepted_hosts("0.0.0.0") | {"127.0.0.1"}
    fake: Any = SimpleNamespace(
        editor_urls=[addresses.url(h, 8080, "/?token=T") for h in shown],
        urls=[addresses.url(h, 8000, "/?token=T") for h in shown],
    )
    lines = announce(fake, "0.0.0.0")
    assert not any("0.0.0.0" in line and "http" in line for line in lines)
    assert any("WARNING" in line and "token" in line for line in lines)
    assert not any("WARNING" in line for line in announce(fake, "127.0.0.1"))
    assert addresses.accepted_hosts("127.0.0.1") == {"127.0.0.1", "localhost", "::1"}
    assert "attacker.example" not in addresses.accepted_hosts("0.0.0.0")


def test_serve_prints_urls_with_the_token(tmp_path: Path) -> None:
    shutil.copytree(KICKS, tmp_path / "kicks")
    env = os.environ | {"PYTHONPATH": str(ROOT)}
    argv = [sys.executable, "-m", "designer.cli", "serve", "--port", "0", "--viser-port", "0"]
    argv += ["--kicks", str(tmp_path / "kicks"), "--token", "t0ken"]
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    try:
        assert proc.stdout is not None
        lines: list[str] = []
        while not any("API at" in line for line in lines):
            line = proc.stdout.readline()
            assert line, proc.stderr.read() if proc.stderr else "serve exited"
            lines.append(line)
        editor = next(line for line in lines if "3D editor at" in line).split(" at ")[1].strip()
        assert editor.startswith("http://127.0.0.1:") and editor.endswith("/?token=t0ken")
        with urllib.request.urlopen(editor, timeout=10) as r:
            assert r.status == 200
        bare = editor.split("?")[0]
        with pytest.raises(urllib.error.HTTPError) as err:
            urllib.request.urlopen(bare, timeout=10)
        assert err.value.code == 403
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


@pytest.mark.parametrize(("argv", "full"), [([], True), (["--plain-lighting"], False)])
def test_plain_lighting_reaches_the_designer(
    argv: list[str], full: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """``--plain-lighting`` opens every tab without shadows and environment map."""
    import server.app

    seen: dict[str, Any] = {}

    def start(**kwargs: Any) -> Any:
        seen.update(kwargs)
        raise OSError("not started: the arguments were all this test needed")

    monkeypatch.setattr(server.app, "start", start)
    assert main(["serve", "--port", "0", "--viser-port", "0", *argv]) == 2
    assert seen["full_lighting"] is full
