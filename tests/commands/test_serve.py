"""``kick-designer serve``: usage errors at start, the addresses and token it prints."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import pytest

from designer.cli import main
from designer.commands.serve import announce
from server.guard import addresses

from ..conftest import KICKS, ROOT

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)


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


def _serve(tmp_path: Path, *options: str) -> tuple[subprocess.Popen[str], list[str]]:
    """``kick-designer serve`` on free ports and a copy of the kicks, started as a process,
    and the lines it printed up to the API's address."""
    shutil.copytree(KICKS, tmp_path / "kicks")
    env = os.environ | {"PYTHONPATH": str(ROOT)}
    argv = [sys.executable, "-m", "designer.cli", "serve", "--port", "0", "--viser-port", "0"]
    argv += ["--kicks", str(tmp_path / "kicks"), *options]
    proc = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    assert proc.stdout is not None
    lines: list[str] = []
    while not any("API at" in line for line in lines):
        line = proc.stdout.readline()
        if not line:
            proc.wait(timeout=10)
            raise AssertionError(proc.stderr.read() if proc.stderr else "serve exited")
        lines.append(line)
    # keep reading both pipes: a full pipe (the server's log lines) would block serve's exit
    for pipe in (proc.stdout, proc.stderr):
        if pipe is not None:
            threading.Thread(target=pipe.read, daemon=True).start()
    return proc, lines


def _stop(proc: subprocess.Popen[str], sig: signal.Signals) -> int:
    proc.send_signal(sig)
    try:
        return proc.wait(timeout=30)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        raise


def test_serve_prints_urls_with_the_token(tmp_path: Path) -> None:
    proc, lines = _serve(tmp_path, "--token", "t0ken")
    try:
        editor = next(line for line in lines if "3D editor at" in line).split(" at ")[1].strip()
        assert editor.startswith("http://127.0.0.1:") and editor.endswith("/?token=t0ken")
        with urllib.request.urlopen(editor, timeout=10) as r:
            assert r.status == 200
        bare = editor.split("?")[0]
        with pytest.raises(urllib.error.HTTPError) as err:
            urllib.request.urlopen(bare, timeout=10)
        assert err.value.code == 403
    finally:
        _stop(proc, signal.SIGINT)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_as_soon_as_the_addresses_are_printed_stops_serve(
    tmp_path: Path, sig: signal.Signals
) -> None:
    """The addresses are printed before uvicorn has started: a signal then (a user's quick
    Ctrl-C, a supervisor's stop) must still end the process, with status 0."""
    proc, _ = _serve(tmp_path)
    assert _stop(proc, sig) == 0


def _children() -> dict[int, list[int]]:
    """Every process's children, from /proc (pid -> child pids)."""
    out: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
            except OSError:
                continue
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            out.setdefault(ppid, []).append(int(entry.name))
    return out


def _descendants(pid: int) -> set[int]:
    children = _children()
    found: set[int] = set()
    todo = [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.add(child)
            todo.append(child)
    return found


def _alive(pid: int) -> bool:
    """True while ``pid`` runs (a zombie, exited but not yet reaped, counts as gone)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_stopped_serve_leaves_no_process_behind(tmp_path: Path, sig: signal.Signals) -> None:
    """SIGTERM (systemd, Docker, CI) stops ``serve`` as SIGINT does: after randomised trials
    have started the trial pool, the server, its forkserver, resource tracker and workers all
    exit (SIGTERM's default action left them running)."""
    proc, lines = _serve(tmp_path)
    try:
        api = next(line for line in lines if "API at" in line).split(" at ")[1].split()[0]
        body = (KICKS / "darwin_op" / "front_right.json").read_bytes()
        request = urllib.request.Request(
            api.rstrip("/") + "/api/simulate?trials=2",
            data=body,
            headers={"Content-Type": "application/json"},
            method="POST",
        )
        with urllib.request.urlopen(request, timeout=120) as r:
            assert r.status == 200
        family = _descendants(proc.pid)
        assert len(family) >= 3  # the forkserver, the resource tracker and the workers
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    try:
        assert _stop(proc, sig) == 0
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and any(_alive(p) for p in family):
            time.sleep(0.1)
        left = sorted(p for p in family if _alive(p))
        assert not left, f"still running after serve exited: {left}"
    finally:
        for pid in family:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)  # what a failure left: not the next test's problem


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
