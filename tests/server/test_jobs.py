"""Bounded work: the job limiter (503 with Retry-After beyond it), work bounds (422 naming the
field), cancellation of a simulation whose client left, and an event loop that keeps serving
while a long PUT validates (a real uvicorn on a free loopback port)."""

from __future__ import annotations

import json
import shutil
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import anyio
import httpx
import pytest
import uvicorn
from fastapi.testclient import TestClient
from starlette.types import Message, Scope

from designer.errors import CancelledError
from designer.kick.io import parse_kick
from designer.robot.platform import load_robot
from server import simulation
from server.http.api import create_app
from server.jobs import BusyError, JobLimiter

from ..conftest import KICKS

BASE = "http://127.0.0.1:8000"
JSON = {"Content-Type": "application/json"}
FRONT_RIGHT = (KICKS / "darwin_op" / "front_right.json").read_bytes()


def long_kick(name: str, elements: int = 200, duration: float = 0.99) -> bytes:
    """A darwin_op kick of ``elements`` elements (front_right's, cycled) of ``duration`` s."""
    doc = json.loads(FRONT_RIGHT)
    els = doc["elements"]
    doc["elements"] = [dict(els[i % len(els)], duration=duration) for i in range(elements)]
    doc["name"] = name
    return json.dumps(doc).encode()


@pytest.fixture
def kicks_dir(tmp_path: Path) -> Path:
    shutil.copytree(KICKS, tmp_path / "kicks")
    return tmp_path / "kicks"


# ---------------------------------------------------------------------------- the limiter


def test_limiter_refuses_beyond_its_slots() -> None:
    jobs = JobLimiter(2, retry_after_s=7)
    with jobs.slot("a"), jobs.slot("b"):
        assert jobs.running == 2
        with (
            pytest.raises(BusyError, match="simulation was not started") as info,
            jobs.slot("simulation"),
        ):
            pass
        assert info.value.retry_after_s == 7
    assert jobs.running == 0
    with jobs.slot("again"):
        assert jobs.running == 1
    with pytest.raises(ValueError):
        JobLimiter(0)


def test_limiter_is_shared_between_threads() -> None:
    jobs = JobLimiter(1)
    inside, release = threading.Event(), threading.Event()

    def hold() -> None:
        with jobs.slot("editor job"):
            inside.set()
            release.wait(10)

    t = threading.Thread(target=hold)
    t.start()
    assert inside.wait(10)
    assert not jobs.try_acquire()
    release.set()
    t.join()
    assert jobs.try_acquire()
    jobs.release()


@pytest.mark.parametrize(
    ("method", "url"),
    [
        ("POST", "/api/validate"),
        ("POST", "/api/generate"),
        ("POST", "/api/simulate"),
        ("PUT", "/api/kicks/darwin_op/new_one"),
        ("GET", "/api/kicks/darwin_op/front_right/export"),
    ],
)
def test_busy_server_answers_503_with_retry_after(kicks_dir: Path, method: str, url: str) -> None:
    jobs = JobLimiter(1, retry_after_s=3)
    with TestClient(create_app(kicks_dir, jobs=jobs), base_url=BASE, headers=JSON) as c:
        with jobs.slot("a long simulation"):
            r = c.request(method, url, content=FRONT_RIGHT if method != "GET" else None)
            assert r.status_code == 503, r.text
            assert r.headers["retry-after"] == "3"
            assert "busy" in r.json()["detail"]
            # reading is not a compute job: still served
            assert c.get("/api/kicks").status_code == 200
        assert not (kicks_dir / "darwin_op" / "new_one.json").exists()
        assert c.post("/api/validate", content=FRONT_RIGHT).status_code == 200
        assert jobs.running == 0


# ---------------------------------------------------------------------------- work bounds


def test_every_compute_path_is_bounded(kicks_dir: Path) -> None:
    """A legal file of 200 × 10 s elements: 2000 s, far beyond the bounds of designer.limits."""
    huge = long_kick("huge", 200, 10.0)
    with TestClient(create_app(kicks_dir), base_url=BASE, headers=JSON) as c:
        for method, url in [
            ("POST", "/api/validate"),
            ("POST", "/api/generate"),
            ("POST", "/api/simulate"),
            ("PUT", "/api/kicks/darwin_op/huge"),
        ]:
            r = c.request(method, url, content=huge)
            assert r.status_code == 422, (url, r.text)
            (problem,) = r.json()["problems"]
            assert problem["path"] in ("rate", "duration", "trials")
            assert "2000" in problem["message"] and "limit" in problem["message"]
        assert not (kicks_dir / "darwin_op" / "huge.json").exists()
        # many trials of a kick that is fine once
        r = c.post("/api/simulate", content=long_kick("longish", 100, 0.5), params={"trials": 20})
        assert r.status_code == 422, r.text
        assert r.json()["problems"][0]["path"] == "trials"
        assert "limit" in r.json()["problems"][0]["message"]


# ---------------------------------------------------------------------------- cancellation


def test_simulation_cancelled_after_the_recorded_run_starts_no_trials() -> None:
    kick = parse_kick(FRONT_RIGHT)
    robot = load_robot("darwin_op")
    cancel = threading.Event()
    calls: list[float] = []

    def progress(fraction: float) -> None:
        calls.append(fraction)
        cancel.set()  # the client goes away as the recorded simulation ends

    with pytest.raises(CancelledError, match="trials"):
        simulation.run(kick, robot, trials=4, progress=progress, cancel=cancel)
    assert calls == [pytest.approx(1 / 5)]  # the recorded run only: no trial finished


def test_simulation_already_cancelled_does_not_start() -> None:
    cancel = threading.Event()
    cancel.set()
    with pytest.raises(CancelledError):
        simulation.run(parse_kick(FRONT_RIGHT), load_robot("darwin_op"), trials=4, cancel=cancel)


def _scope(path: str, query: bytes, body: bytes) -> Scope:
    return {
        "type": "http",
        "asgi": {"version": "3.0"},
        "http_version": "1.1",
        "method": "POST",
        "scheme": "http",
        "path": path,
        "raw_path": path.encode(),
        "query_string": query,
        "root_path": "",
        "headers": [
            (b"host", b"127.0.0.1:8000"),
            (b"content-type", b"application/json"),
            (b"content-length", str(len(body)).encode()),
        ],
        "client": ("127.0.0.1", 50000),
        "server": ("127.0.0.1", 8000),
    }


def test_dropped_simulate_request_runs_nothing(kicks_dir: Path) -> None:
    """The client sends ``/api/simulate?trials=4`` and is gone before the job starts."""
    jobs = JobLimiter(1)
    app = create_app(kicks_dir, jobs=jobs)
    messages: list[Message] = [{"type": "http.request", "body": FRONT_RIGHT}]
    sent: list[Message] = []

    async def receive() -> Message:
        if messages:
            return messages.pop(0)
        return {"type": "http.disconnect"}

    async def send(message: Message) -> None:
        sent.append(message)

    anyio.run(app, _scope("/api/simulate", b"trials=4", FRONT_RIGHT), receive, send)
    assert sent[0]["status"] == 499
    # the stored kick's figures were not computed, so not saved
    assert not (kicks_dir / ".results").exists()
    assert jobs.running == 0


# ---------------------------------------------------------------------------- a real server


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture
def server(kicks_dir: Path) -> Iterator[tuple[str, JobLimiter]]:
    jobs = JobLimiter(2)
    port = _free_port()
    app = create_app(kicks_dir, jobs=jobs)
    srv = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=srv.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not srv.started and time.monotonic() < deadline:
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}", jobs
    srv.should_exit = True
    thread.join(10)


def test_gets_are_served_while_a_long_put_validates(
    server: tuple[str, JobLimiter], kicks_dir: Path
) -> None:
    url, jobs = server
    body = long_kick("long_one")
    result: dict[str, Any] = {}

    def put() -> None:
        r = httpx.put(f"{url}/api/kicks/darwin_op/long_one", content=body, headers=JSON, timeout=60)
        result["status"] = r.status_code

    t = threading.Thread(target=put)
    t.start()
    deadline = time.monotonic() + 30
    while jobs.running == 0 and time.monotonic() < deadline:
        time.sleep(0.005)
    assert jobs.running == 1, "the PUT never started validating"
    r = httpx.get(f"{url}/api/robots", timeout=60)
    still_validating = jobs.running == 1
    t.join(60)
    assert r.status_code == 200
    assert result["status"] == 201
    assert still_validating, "the GET was answered only after the PUT finished"
    assert (kicks_dir / "darwin_op" / "long_one.json").is_file()
