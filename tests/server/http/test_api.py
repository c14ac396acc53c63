"""The HTTP API through FastAPI's test client: every endpoint, revisions, 409s, bad input."""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest
from fastapi.testclient import TestClient
from starlette.types import Receive, Scope, Send

from designer.kick.io import parse_kick
from designer.robot.platform import load_robot
from server import simulation
from server.http.api import create_app

from ...conftest import KICKS, ROOT

BAD_KICKS = ROOT / "tests" / "bad_kicks"
BASE = "http://127.0.0.1:8000"
JSON = {"Content-Type": "application/json"}


@pytest.fixture
def kicks_dir(tmp_path: Path) -> Path:
    shutil.copytree(KICKS, tmp_path / "kicks")
    return tmp_path / "kicks"


@pytest.fixture
def client(kicks_dir: Path) -> Iterator[TestClient]:
    app = create_app(kicks_dir, editor_url="http://127.0.0.1:9999/")
    # a JSON client on the address the server listens on (the Host header is checked)
    with TestClient(app, base_url=BASE, headers=JSON) as c:
        yield c


def front_right_bytes() -> bytes:
    return (KICKS / "darwin_op" / "front_right.json").read_bytes()


def edited(data: bytes, duration: float) -> bytes:
    doc = json.loads(data)
    doc["elements"][0]["duration"] = duration
    return json.dumps(doc).encode()


def assert_error(r: httpx.Response, status: int) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/json")
    body: dict[str, Any] = r.json()
    assert set(body) >= {"error", "detail", "problems"}
    assert body["detail"]
    return body


def test_robots(client: TestClient) -> None:
    robots = client.get("/api/robots").json()
    ids = [r["id"] for r in robots]
    assert "darwin_op" in ids
    darwin = next(r for r in robots if r["id"] == "darwin_op")
    assert darwin["leg_length_m"] > 0.1
    detail = client.get("/api/robots/darwin_op").json()
    assert detail["id"] == "darwin_op"
    knee = next(j for j in detail["joints"] if j["name"] == "l_knee")
    assert knee["lower_deg"] < knee["upper_deg"]
    assert detail["stance"]["torso"]["z"] > 0.1
    assert detail["ball"]["id"] == "hl_kidsize_tennis" and detail["ball"]["sources"]
    assert detail["surface"]["rolling_deceleration_mps2"]["nominal"] == 0.35
    body = assert_error(client.get("/api/robots/no_such_robot"), 404)
    assert "no_such_robot" in body["detail"]
    assert_error(client.get("/api/robots/Bad%20Id"), 422)


def test_list_and_get_kicks(client: TestClient) -> None:
    listing = client.get("/api/kicks", params={"robot": "darwin_op"}).json()
    names = {k["name"] for k in listing}
    assert {"front_right", "front_left", "side_right"} <= names
    fr = next(k for k in listing if k["name"] == "front_right")
    assert fr["editor"] == "/open/darwin_op/front_right"
    assert fr["duration_s"] == pytest.approx(parse_kick(front_right_bytes()).duration)
    assert fr["steps"] is None and fr["elements"] == 7
    # a walk-kick: no element table, its step sequence's length (the close-up step at the
    # walk's period) instead of a duration of 0
    wk = next(k for k in listing if k["name"] == "walk_front_right")
    spec = parse_kick((KICKS / "darwin_op" / "walk_front_right.json").read_bytes()).walk
    assert spec is not None and wk["elements"] == 0 and wk["steps"] == 3
    period = load_robot("darwin_op").spec.walk.t_step_s
    assert wk["duration_s"] == pytest.approx(
        spec.support_step.period + spec.kick_step.period + period
    )
    everything = client.get("/api/kicks").json()
    assert len(everything) >= len(listing)
    assert_error(client.get("/api/kicks", params={"robot": "nobody"}), 404)
    r = client.get("/api/kicks/darwin_op/front_right")
    assert r.status_code == 200
    assert r.content == front_right_bytes()
    assert r.headers["etag"] == f'"{fr["revision"]}"'
    assert_error(client.get("/api/kicks/darwin_op/missing"), 404)


def test_put_revisions_and_conflicts(client: TestClient, kicks_dir: Path) -> None:
    r = client.get("/api/kicks/darwin_op/front_right")
    etag = r.headers["etag"]
    on_disk = kicks_dir / "darwin_op" / "front_right.json"
    # replacing without If-Match is refused
    assert_error(
        client.put("/api/kicks/darwin_op/front_right", content=edited(r.content, 0.7)), 428
    )
    # a stale revision is a conflict, and nothing is written
    body = assert_error(
        client.put(
            "/api/kicks/darwin_op/front_right",
            content=edited(r.content, 0.7),
            headers={"If-Match": '"0123456789abcdef"'},
        ),
        409,
    )
    assert "nothing was written" in body["detail"]
    assert on_disk.read_bytes() == r.content
    ok = client.put(
        "/api/kicks/darwin_op/front_right",
        content=edited(r.content, 0.7),
        headers={"If-Match": etag},
    )
    assert ok.status_code == 200, ok.text
    assert ok.json()["report"]["valid"] is True
    new_etag = ok.headers["etag"]
    assert new_etag != etag
    assert parse_kick(on_disk.read_bytes()).elements[0].duration == 0.7
    # the old revision is now stale: the second writer loses and sees the current ETag
    lost = client.put(
        "/api/kicks/darwin_op/front_right",
        content=edited(r.content, 0.8),
        headers={"If-Match": etag},
    )
    assert_error(lost, 409)
    assert lost.headers["etag"] == new_etag
    assert parse_kick(on_disk.read_bytes()).elements[0].duration == 0.7
    # history has the replaced version and serves it
    history = client.get("/api/kicks/darwin_op/front_right/history").json()
    assert len(history) == 1
    old = client.get(f"/api/kicks/darwin_op/front_right/history/{history[0]['id']}")
    assert old.status_code == 200
    assert parse_kick(old.content) == parse_kick(r.content)
    assert_error(client.get("/api/kicks/darwin_op/front_right/history/..%2F..%2Fx"), 404)
    assert_error(client.get("/api/kicks/darwin_op/front_right/history/nope"), 422)


def test_put_creates_and_checks_url(client: TestClient, kicks_dir: Path) -> None:
    doc = json.loads(front_right_bytes())
    doc["name"] = "my_kick"
    r = client.put("/api/kicks/darwin_op/my_kick", content=json.dumps(doc))
    assert r.status_code == 201, r.text
    assert (kicks_dir / "darwin_op" / "my_kick.json").is_file()
    body = assert_error(client.put("/api/kicks/darwin_op/other", content=json.dumps(doc)), 422)
    assert body["problems"][0]["path"] == "name"
    body = assert_error(client.put("/api/kicks/op3/my_kick", content=json.dumps(doc)), 422)
    assert body["problems"][0]["path"] == "robot"
    doc["robot"] = "ghost"
    assert_error(client.put("/api/kicks/ghost/my_kick", content=json.dumps(doc)), 404)
    assert not (kicks_dir / "ghost").exists()


def test_invalid_kick_files_get_the_core_messages(client: TestClient) -> None:
    data = edited(front_right_bytes(), -0.5)
    body = assert_error(client.put("/api/kicks/darwin_op/front_right", content=data), 422)
    (problem,) = body["problems"]
    assert problem["path"] == "elements[0].duration"
    assert "-0.5" in problem["message"]
    assert problem["element"] == 0
    report = client.post("/api/validate", content=data).json()
    assert report["valid"] is False
    assert report["errors"][0]["path"] == "elements[0].duration"
    body = assert_error(client.post("/api/generate", content=b"{not json"), 422)
    assert "malformed JSON" in body["problems"][0]["message"]
    dup = b'{"format": "kick-designer.kick/1", "format": "kick-designer.kick/1"}'
    report = client.post("/api/validate", content=dup).json()
    assert any("duplicate key" in p["message"] for p in report["errors"])


@pytest.mark.parametrize("path", sorted(BAD_KICKS.glob("*.json")), ids=lambda p: p.stem)
def test_validate_bad_kicks(client: TestClient, path: Path) -> None:
    r = client.post("/api/validate", content=path.read_bytes())
    assert r.status_code == 200
    report = r.json()
    assert report["valid"] is False
    assert all(p["message"] for p in report["errors"])


def test_validate_good_kick(client: TestClient) -> None:
    report = client.post("/api/validate", content=front_right_bytes()).json()
    assert report == report | {"valid": True, "errors": []}
    assert report["com_margin_min_m"] > 0


def test_generate(client: TestClient) -> None:
    r = client.post("/api/generate", content=front_right_bytes(), params={"rate": 50})
    assert r.status_code == 200, r.text
    traj = r.json()
    kick = parse_kick(front_right_bytes())
    n = len(traj["t"])
    assert traj["t"][-1] == pytest.approx(kick.duration, abs=0.02)
    assert np.asarray(traj["q"]).shape == (n, len(traj["joint_names"]))
    assert np.asarray(traj["com"]).shape == (n, 3)
    assert np.asarray(traj["zmp"]).shape == (n, 2)
    assert np.asarray(traj["right_foot"]).shape == (n, 6)
    assert all(traj["reachable"])
    assert max(traj["element"]) == len(kick.elements) - 1
    assert_error(client.post("/api/generate", content=front_right_bytes(), params={"rate": 0}), 422)
    body = assert_error(
        client.post("/api/generate", content=front_right_bytes(), params={"rate": "nan"}), 422
    )
    assert body["problems"][0]["path"] == "rate"


def test_export_formats(client: TestClient) -> None:
    r = client.get("/api/kicks/darwin_op/front_right/export", params={"format": "csv", "rate": 50})
    assert r.status_code == 200
    assert "attachment" in r.headers["content-disposition"]
    rows = list(csv.reader(io.StringIO(r.text)))
    assert rows[0][0] == "time"
    assert len(rows) - 1 == len(
        client.post("/api/generate", content=front_right_bytes(), params={"rate": 50}).json()["t"]
    )
    j = client.get("/api/kicks/darwin_op/front_right/export", params={"format": "json"})
    assert j.json()["format"] == "kick-designer.trajectory/1"
    z = client.get("/api/kicks/darwin_op/front_right/export", params={"format": "npz"})
    with np.load(io.BytesIO(z.content)) as npz:
        assert npz["q_rad"].shape[0] == npz["time_s"].shape[0]
    assert_error(
        client.get("/api/kicks/darwin_op/front_right/export", params={"format": "xls"}), 422
    )
    assert_error(client.get("/api/kicks/darwin_op/nope/export"), 404)


def test_export_refuses_invalid_stored_kick(client: TestClient) -> None:
    doc = json.loads((BAD_KICKS / "com_outside.json").read_bytes())
    if doc.get("robot") != "darwin_op":
        pytest.skip("com_outside.json is not a darwin_op kick")
    doc["name"] = "leaning"
    put = client.put("/api/kicks/darwin_op/leaning", content=json.dumps(doc))
    assert put.status_code == 201
    assert put.json()["report"]["valid"] is False
    body = assert_error(client.get("/api/kicks/darwin_op/leaning/export"), 422)
    assert "nothing exported" in body["detail"]
    assert body["problems"]


def test_delete(client: TestClient, kicks_dir: Path) -> None:
    etag = client.get("/api/kicks/darwin_op/side_right").headers["etag"]
    assert_error(client.delete("/api/kicks/darwin_op/side_right"), 428)
    assert_error(
        client.delete("/api/kicks/darwin_op/side_right", headers={"If-Match": '"abc"'}), 409
    )
    assert (kicks_dir / "darwin_op" / "side_right.json").is_file()
    r = client.delete("/api/kicks/darwin_op/side_right", headers={"If-Match": etag})
    assert r.status_code == 204
    assert not (kicks_dir / "darwin_op" / "side_right.json").exists()
    assert len(client.get("/api/kicks/darwin_op/side_right/history").json()) == 1
    assert_error(client.delete("/api/kicks/darwin_op/side_right", headers={"If-Match": etag}), 404)


@pytest.mark.parametrize(
    "url",
    [
        "/api/kicks/darwin_op/..%2F..%2F..%2Fetc%2Fpasswd",
        "/api/kicks/..%2F..%2Fetc/passwd",
        "/api/kicks/darwin_op/%2Fetc%2Fpasswd",
        "/api/kicks/darwin_op/%2E%2E",
        "/api/kicks/darwin_op/front_right%00",
        "/api/kicks/darwin_op/fr%C3%B6nt",
        "/api/kicks/darwin_op/FRONT_RIGHT",
        "/api/kicks/%2E%2E/front_right",
        "/api/robots/..%2Fdarwin_op",
        "/static/..%2F..%2Fpyproject.toml",
        "/static/%2E%2E%2Fpyproject.toml",
    ],
)
def test_path_traversal_is_refused(client: TestClient, url: str) -> None:
    r = client.get(url)
    assert 400 <= r.status_code < 500
    assert r.headers["content-type"].startswith("application/json")
    assert "[tool.ruff]" not in r.text
    assert "root:" not in r.text


def test_traversal_writes_are_refused(client: TestClient, kicks_dir: Path) -> None:
    doc = json.loads(front_right_bytes())
    doc["name"] = "../../evil"
    r = client.put("/api/kicks/darwin_op/..%2F..%2Fevil", content=json.dumps(doc))
    assert 400 <= r.status_code < 500
    assert not (kicks_dir.parent / "evil.json").exists()
    assert not list(kicks_dir.parent.rglob("evil*"))


def test_oversize_bodies_get_413(client: TestClient) -> None:
    big = b" " * (1024 * 1024 + 1)
    for method, url in [
        ("POST", "/api/validate"),
        ("POST", "/api/generate"),
        ("PUT", "/api/kicks/darwin_op/front_right"),
        ("POST", "/api/simulate"),
    ]:
        body = assert_error(client.request(method, url, content=big), 413)
        assert "1 MiB" in body["detail"]

    def chunks() -> Iterator[bytes]:  # no Content-Length: the stream is counted
        for _ in range(3):
            yield b" " * (512 * 1024)

    assert_error(client.post("/api/validate", content=chunks()), 413)


def test_schema_and_docs(client: TestClient) -> None:
    schema = client.get("/api/schema").json()
    assert schema["title"].startswith("kick-designer kick file")
    assert "elements" in schema["properties"]
    assert client.get("/docs").status_code == 200
    spec = client.get("/openapi.json").json()
    assert "/api/kicks/{robot}/{name}" in spec["paths"]
    assert "Kick" in spec["components"]["schemas"]


def test_unknown_routes_and_methods_are_json(client: TestClient) -> None:
    assert_error(client.get("/api/nothing"), 404)
    assert_error(client.patch("/api/kicks/darwin_op/front_right"), 405)


def test_simulate_refuses_invalid_kick(client: TestClient) -> None:
    body = assert_error(client.post("/api/simulate", content=edited(front_right_bytes(), -1)), 422)
    assert body["problems"][0]["path"] == "elements[0].duration"
    assert_error(
        client.post("/api/simulate", content=front_right_bytes(), params={"trials": 0}), 422
    )


def test_landing_page_and_open_link(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200
    assert "text/html" in page.headers["content-type"]
    r = client.get("/open/darwin_op/front_left", follow_redirects=False)
    assert r.status_code == 303
    # the kick's own editor page, so the tab that follows the link opens it (no shared queue)
    assert r.headers["location"] == "http://127.0.0.1:9999/kick/darwin_op/front_left"
    assert_error(client.get("/open/darwin_op/nope", follow_redirects=False), 404)
    assert client.get("/api/editor").json() == {"url": "http://127.0.0.1:9999/"}


def test_simulate_and_landing_figures(client: TestClient) -> None:

    r = client.post("/api/simulate", content=front_right_bytes())
    assert r.status_code == 200, r.text
    result = r.json()["result"]
    for key in ("distance_m", "start_time_s", "total_time_s", "fell"):
        assert key in result
    assert result["distance_m"] > 0.05
    assert result["fell"] is False
    # the stored kick's figures are remembered for the landing page
    listing = client.get("/api/kicks", params={"robot": "darwin_op"}).json()
    fr = next(k for k in listing if k["name"] == "front_right")
    assert fr["last_simulation"]["current"] is True
    assert fr["last_simulation"]["result"]["result"]["distance_m"] == result["distance_m"]
    trials = client.post("/api/simulate", content=front_right_bytes(), params={"trials": 2})
    assert trials.status_code == 200
    assert trials.json()["result"]["trials"]["trials"] == 2
    assert len(trials.json()["trials"]) == 2


def test_simulate_records_only_what_it_returns(
    client: TestClient, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The answer holds figures, not a time series: the run is simulated unrecorded, once, on
    the trajectory its validation generated (one plan, no second generation)."""
    real = simulation.simulate
    seen: list[tuple[bool, bool]] = []

    def spy(kick: Any, robot: Any, options: Any = None, plan: Any = None) -> Any:
        seen.append((options.record, plan is not None))
        return real(kick, robot, options, plan)

    monkeypatch.setattr(simulation, "simulate", spy)
    r = client.post("/api/simulate", content=front_right_bytes())
    assert r.status_code == 200, r.text
    assert seen == [(False, True)]
    assert set(r.json()) == {"result", "trials"}


@pytest.mark.parametrize("block", ["file", "symlink"])
def test_simulate_answers_when_the_result_cache_cannot_be_written(
    client: TestClient, kicks_dir: Path, block: str, caplog: pytest.LogCaptureFixture
) -> None:
    """The result cache is best effort: a ``.results`` that is a file (the write fails: it was
    503) or a symbolic link (refused as unsafe: it was 409) costs a warning, not the answer."""
    results = kicks_dir / ".results"
    if block == "file":
        results.write_text("not a folder\n")
    else:
        (kicks_dir.parent / "elsewhere").mkdir()
        results.symlink_to(kicks_dir.parent / "elsewhere")
    with caplog.at_level("WARNING", logger="kick_designer.store"):
        r = client.post("/api/simulate", content=front_right_bytes())
    assert r.status_code == 200, r.text
    assert r.json()["result"]["distance_m"] > 0.05
    assert any("not cached" in m and ".results" in m for m in caplog.messages)
    if block == "symlink":
        assert results.is_symlink() and not any((kicks_dir.parent / "elsewhere").iterdir())
    else:
        assert results.read_text() == "not a folder\n"


# ---------------------------------------------------------------------------- no 500, ever


def _no_server_paths(text: str, kicks_dir: Path) -> None:
    for path in (str(kicks_dir), str(kicks_dir.parent), str(ROOT), "/tmp/", "/home/", "/usr/"):
        assert path not in text


def test_bad_files_in_the_store_are_listed_as_invalid(client: TestClient, kicks_dir: Path) -> None:
    robot = kicks_dir / "darwin_op"
    (robot / "deep.json").write_text("[" * 10_000 + "]" * 10_000)
    (robot / "broken.json").write_text("{not json")
    (robot / "folder.json").mkdir()
    r = client.get("/api/kicks", params={"robot": "darwin_op"})
    assert r.status_code == 200, r.text
    listing = {k["name"]: k for k in r.json()}
    assert {"front_right", "deep", "broken"} <= set(listing)
    assert listing["front_right"]["revision"]
    for name in ("deep", "broken"):
        assert listing[name]["error"]
        assert listing[name]["problems"]
    assert client.get("/api/kicks").status_code == 200
    _no_server_paths(r.text, kicks_dir)
    one = client.get("/api/kicks/darwin_op/broken")
    assert one.status_code == 422
    assert one.json()["error"] == "invalid stored kick"  # titled by its class, not its status


@pytest.mark.parametrize("make", ["directory", "robot_file"])
def test_odd_store_entries_get_4xx_without_paths(
    client: TestClient, kicks_dir: Path, make: str
) -> None:
    if make == "directory":
        (kicks_dir / "darwin_op" / "folder.json").mkdir()
        url = "/api/kicks/darwin_op/folder"
    else:
        shutil.rmtree(kicks_dir / "op3")
        (kicks_dir / "op3").write_text("not a folder")
        url = "/api/kicks/op3/front_right"
    for r in (client.get(url), client.get(url + "/export")):
        assert 400 <= r.status_code < 500, r.text
        assert r.headers["content-type"].startswith("application/json")
        _no_server_paths(r.text, kicks_dir)
        assert "Error" not in r.json()["detail"]  # no exception class names or text


def test_error_bodies_are_bounded(client: TestClient) -> None:
    """An 883 KB body of duplicate keys came back as 8.7 MB."""
    dup = b"{" + b",".join([b'"format": "kick-designer.kick/1"'] * 27_000) + b"}"
    assert len(dup) > 800_000
    for r in (
        client.post("/api/validate", content=dup),
        client.post("/api/generate", content=dup),
        client.put("/api/kicks/darwin_op/front_right", content=dup),
    ):
        assert len(r.content) < 20_000, (r.request.url, len(r.content))
        body = r.json()
        problems = body.get("problems", body.get("errors"))
        assert any("duplicate key" in p["message"] for p in problems)
        assert "more" in problems[-1]["message"]


def test_unexpected_exceptions_leave_no_trace_in_the_body(
    caplog: pytest.LogCaptureFixture,
) -> None:
    from server.http.http_errors import CatchAllMiddleware

    async def broken(scope: Scope, receive: Receive, send: Send) -> None:
        raise RuntimeError("secret /home/someone/kicks/x.json")

    r = TestClient(CatchAllMiddleware(broken)).get("/")
    assert r.status_code == 500
    assert r.headers["connection"] == "close"
    assert r.json()["error"] == "internal error"
    assert "secret" not in r.text and "/home" not in r.text
    assert "RuntimeError: secret" in caplog.text  # the traceback goes to the log (stderr)


def test_docs_use_local_assets(client: TestClient) -> None:
    page = client.get("/docs")
    assert page.status_code == 200
    assert "http://" not in page.text and "https://" not in page.text
    for asset in ("swagger-ui-bundle.js", "swagger-ui.css"):
        assert f"/docs-assets/{asset}" in page.text
        r = client.get(f"/docs-assets/{asset}")
        assert r.status_code == 200
        assert len(r.content) > 10_000
    redoc = client.get("/redoc")
    assert redoc.status_code == 200
    assert "/docs-assets/redoc.standalone.js" in redoc.text
    assert "fonts.googleapis" not in redoc.text
    assert_error(client.get("/docs-assets/..%2Fcore.py"), 404)


def test_server_paths_are_scrubbed(kicks_dir: Path) -> None:
    from server.http.http_errors import PathScrubber

    scrub = PathScrubber([(kicks_dir, "")])
    assert scrub(f"{kicks_dir}/darwin_op/x.json is outside the store") == (
        "darwin_op/x.json is outside the store"
    )
    assert "/home" not in scrub("cannot open /home/someone/robots/nao/model.xml")
    assert scrub("no endpoint GET /api/running: see /docs") == (
        "no endpoint GET /api/running: see /docs"
    )


def test_retarget_lands_a_valid_kick_and_says_what_it_fitted(client: TestClient) -> None:
    r = client.post("/api/retarget?to=op3", content=front_right_bytes())
    assert r.status_code == 200, r.text
    doc = r.json()
    assert doc["kick"]["robot"] == "op3"
    assert doc["report"]["valid"] and doc["unresolved"] == []
    assert doc["adjustments"] and doc["adjustments"][0].startswith("elements[")
    again = client.post("/api/validate", content=json.dumps(doc["kick"]).encode()).json()
    assert again["valid"], again["errors"]
    body = assert_error(
        client.post("/api/retarget?to=terminator", content=front_right_bytes()), 404
    )
    assert "terminator" in body["detail"]


def test_the_first_version_outlives_many_saves_and_restores(client: TestClient) -> None:
    url = "/api/kicks/darwin_op/front_right"
    first = client.get(url)
    etag = first.headers["etag"]
    for i in range(25):
        r = client.put(
            url, content=edited(first.content, 0.5 + 0.01 * i), headers={"If-Match": etag}
        )
        assert r.status_code == 200, r.text
        etag = r.headers["etag"]
    history = client.get(f"{url}/history").json()
    oldest = history[-1]
    assert oldest["first"] is True and not any(e["first"] for e in history[:-1])
    assert oldest["revision"] == first.headers["etag"].strip('"')
    kept = client.get(f"{url}/history/{oldest['id']}")
    assert kept.content == first.content
    restored = client.put(url, content=kept.content, headers={"If-Match": etag})
    assert restored.status_code == 200, restored.text
    assert client.get(url).content == first.content


def test_a_robot_whose_model_names_a_fifo_is_listed_broken_and_blocks_nothing(
    kicks_dir: Path, tmp_path: Path
) -> None:
    robots = tmp_path / "robots"
    for rid in ("darwin_op", "op3"):
        shutil.copytree(ROOT / "robots" / rid, robots / rid)
    model = robots / "darwin_op" / "model.xml"
    model.write_text(model.read_text().replace("</mujoco>", '<include file="x.xml"/></mujoco>'))
    os.mkfifo(robots / "darwin_op" / "x.xml")
    app = create_app(kicks_dir, robots_dir=robots, editor_url="http://127.0.0.1:9999/")
    answers: list[httpx.Response] = []

    def ask() -> None:
        with TestClient(app, base_url=BASE, headers=JSON) as c:
            answers.append(c.get("/api/robots"))
            answers.append(c.get("/api/robots/darwin_op"))
            answers.append(c.get("/api/robots/op3"))  # a later load still answers

    worker = threading.Thread(target=ask, daemon=True)
    worker.start()
    worker.join(timeout=120)  # hang guard, not a timing assertion
    assert len(answers) == 3, "the server blocked"
    listed = {r["id"]: r for r in answers[0].json()}
    assert "is a FIFO" in listed["darwin_op"]["error"] and "error" not in listed["op3"]
    assert 400 <= answers[1].status_code < 500 and "is a FIFO" in answers[1].text
    assert answers[2].status_code == 200
