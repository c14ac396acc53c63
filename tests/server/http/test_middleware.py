"""The API answers only its own pages: Host checked (DNS rebinding), bodies only JSON (no
``no-cors`` fetch or HTML form reaches an endpoint), no cross-origin state changes, CORS closed,
and an optional token on every request."""

from __future__ import annotations

import json
import shutil
import socket
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import pytest
from fastapi.testclient import TestClient

from server.app import Designer, start
from server.http.api import create_app
from server.http.http_protocol import HeaderDeadlineProtocol

from ...conftest import KICKS

BASE = "http://127.0.0.1:8000"
JSON = {"Content-Type": "application/json"}
FRONT_RIGHT = (KICKS / "darwin_op" / "front_right.json").read_bytes()
BODY_ENDPOINTS = [
    ("POST", "/api/validate"),
    ("POST", "/api/generate"),
    ("POST", "/api/simulate"),
    ("PUT", "/api/kicks/darwin_op/front_right"),
]


@pytest.fixture
def kicks_dir(tmp_path: Path) -> Path:
    shutil.copytree(KICKS, tmp_path / "kicks")
    return tmp_path / "kicks"


@pytest.fixture
def client(kicks_dir: Path) -> Iterator[TestClient]:
    with TestClient(create_app(kicks_dir), base_url=BASE) as c:
        yield c


def error_of(r: httpx.Response, status: int) -> dict[str, Any]:
    assert r.status_code == status, r.text
    assert r.headers["content-type"].startswith("application/json")
    body: dict[str, Any] = r.json()
    assert body["error"] and body["detail"]
    return body


def nothing_written(kicks_dir: Path) -> bool:
    on_disk = (kicks_dir / "darwin_op" / "front_right.json").read_bytes()
    return on_disk == FRONT_RIGHT and not (kicks_dir / ".results").exists()


# ---------------------------------------------------------------------------- Host


@pytest.mark.parametrize(
    "host", ["attacker.example", "attacker.example:8000", "127.0.0.1.attacker.example", ""]
)
def test_foreign_host_is_refused(client: TestClient, kicks_dir: Path, host: str) -> None:
    etag = client.get("/api/kicks/darwin_op/front_right").headers["etag"]
    h = {"Host": host}
    body = error_of(client.get("/api/kicks", headers=h), 400)
    assert "Host" in body["detail"]
    error_of(client.get("/", headers=h), 400)
    error_of(
        client.put(
            "/api/kicks/darwin_op/front_right",
            content=FRONT_RIGHT.replace(b'"duration": 0.', b'"duration": 1.', 1),
            headers=h | JSON | {"If-Match": etag},
        ),
        400,
    )
    error_of(client.delete("/api/kicks/darwin_op/front_right", headers=h | {"If-Match": etag}), 400)
    error_of(client.post("/api/simulate", content=FRONT_RIGHT, headers=h | JSON), 400)
    assert nothing_written(kicks_dir)


@pytest.mark.parametrize("host", ["127.0.0.1:8000", "localhost:8000", "[::1]:8000", "LOCALHOST"])
def test_loopback_hosts_are_served(client: TestClient, host: str) -> None:
    assert client.get("/api/robots", headers={"Host": host}).status_code == 200


def test_allowed_hosts_with_port(kicks_dir: Path) -> None:
    app = create_app(kicks_dir, allowed_hosts=["192.168.1.5:8000", "designer.local"])
    with TestClient(app, base_url="http://192.168.1.5:8000") as c:
        assert c.get("/api/robots").status_code == 200
        assert c.get("/api/robots", headers={"Host": "designer.local:1234"}).status_code == 200
        error_of(c.get("/api/robots", headers={"Host": "192.168.1.5:9000"}), 400)
        error_of(c.get("/api/robots", headers={"Host": "127.0.0.1:8000"}), 400)
    with pytest.raises(ValueError, match="allowed host"):
        create_app(kicks_dir, allowed_hosts=["http://x/"])


# ---------------------------------------------------------------------------- Content-Type


@pytest.mark.parametrize(
    "content_type",
    [
        None,
        "text/plain",
        "text/plain;charset=UTF-8",
        "application/x-www-form-urlencoded",
        "multipart/form-data; boundary=x",
        "application/jsonp",
    ],
)
@pytest.mark.parametrize(("method", "url"), BODY_ENDPOINTS)
def test_bodies_must_be_json(
    client: TestClient, kicks_dir: Path, method: str, url: str, content_type: str | None
) -> None:
    etag = client.get("/api/kicks/darwin_op/front_right").headers["etag"]
    headers = {"If-Match": etag} | ({"Content-Type": content_type} if content_type else {})
    body = error_of(client.request(method, url, content=FRONT_RIGHT, headers=headers), 415)
    assert "application/json" in body["detail"]
    assert nothing_written(kicks_dir)


def test_json_with_charset_is_accepted(client: TestClient) -> None:
    r = client.post(
        "/api/validate",
        content=FRONT_RIGHT,
        headers={"Content-Type": "application/json; charset=utf-8"},
    )
    assert r.status_code == 200, r.text


# ---------------------------------------------------------------------------- Origin and CORS


@pytest.mark.parametrize(
    "origin", ["http://attacker.example", "null", "http://127.0.0.1:9999", "https://127.0.0.1:8000"]
)
def test_foreign_origin_cannot_change_state(
    client: TestClient, kicks_dir: Path, origin: str
) -> None:
    etag = client.get("/api/kicks/darwin_op/front_right").headers["etag"]
    h = JSON | {"Origin": origin, "If-Match": etag}
    changed = FRONT_RIGHT.replace(b'"duration": 0.', b'"duration": 1.', 1)
    body = error_of(client.put("/api/kicks/darwin_op/front_right", content=changed, headers=h), 403)
    assert "Origin" in body["detail"]
    error_of(client.post("/api/simulate", content=FRONT_RIGHT, headers=h), 403)
    error_of(client.delete("/api/kicks/darwin_op/front_right", headers=h), 403)
    assert nothing_written(kicks_dir)


def test_cross_site_fetch_metadata_is_refused(client: TestClient, kicks_dir: Path) -> None:
    h = JSON | {"Sec-Fetch-Site": "cross-site"}
    error_of(client.post("/api/simulate", content=FRONT_RIGHT, headers=h), 403)
    assert nothing_written(kicks_dir)
    # another site's <img src> or fetch of the API, or a link that opens a kick in the editor
    no_cors = {"Sec-Fetch-Site": "cross-site", "Sec-Fetch-Mode": "no-cors"}
    error_of(client.get("/api/kicks/darwin_op/front_right/export", headers=no_cors), 403)
    link = {"Sec-Fetch-Site": "cross-site", "Sec-Fetch-Mode": "navigate"}
    error_of(client.get("/open/darwin_op/front_right", headers=link, follow_redirects=False), 403)
    # a link from another site to the landing page still works
    assert client.get("/", headers=link).status_code == 200
    same = {"Sec-Fetch-Site": "same-origin", "Sec-Fetch-Mode": "cors"}
    assert client.get("/api/kicks", headers=same).status_code == 200


def test_own_origin_may_change_state(client: TestClient, kicks_dir: Path) -> None:
    doc = json.loads(FRONT_RIGHT)
    doc["name"] = "mine"
    h = JSON | {"Origin": BASE, "Sec-Fetch-Site": "same-origin"}
    r = client.put("/api/kicks/darwin_op/mine", content=json.dumps(doc), headers=h)
    assert r.status_code == 201, r.text
    assert (kicks_dir / "darwin_op" / "mine.json").is_file()


def test_cors_stays_closed(client: TestClient) -> None:
    h = {"Origin": "http://attacker.example"}
    r = client.get("/api/kicks", headers=h)
    assert r.status_code == 200
    assert "access-control-allow-origin" not in r.headers
    preflight = client.options(
        "/api/kicks/darwin_op/front_right",
        headers=h | {"Access-Control-Request-Method": "PUT"},
    )
    assert preflight.status_code >= 400
    assert not any(k.startswith("access-control-") for k in preflight.headers)


def test_security_headers(client: TestClient) -> None:
    for r in (client.get("/"), client.get("/api/robots"), client.get("/api/nothing")):
        assert r.headers["x-content-type-options"] == "nosniff"
        assert r.headers["x-frame-options"] == "DENY"
        assert r.headers["referrer-policy"] == "no-referrer"
        csp = r.headers["content-security-policy"]
        assert "frame-ancestors 'none'" in csp and "connect-src 'self'" in csp


# ---------------------------------------------------------------------------- token


@pytest.fixture
def guarded(kicks_dir: Path) -> Iterator[TestClient]:
    app = create_app(kicks_dir, token="s3cret-Token_1")
    with TestClient(app, base_url=BASE) as c:
        yield c


@pytest.mark.parametrize(
    "url", ["/", "/api/robots", "/api/kicks", "/docs", "/openapi.json", "/static/index.html"]
)
def test_token_is_required(guarded: TestClient, url: str) -> None:
    body = error_of(guarded.get(url), 401)
    assert "token" in body["detail"]
    assert guarded.get(url).headers["www-authenticate"].startswith("Bearer")
    error_of(guarded.get(url, headers={"Authorization": "Bearer wrong"}), 401)
    error_of(guarded.get(url, params={"token": "s3cret-Token_"}), 401)


def test_token_in_header_or_query(guarded: TestClient, kicks_dir: Path) -> None:
    auth = {"Authorization": "Bearer s3cret-Token_1"}
    assert guarded.get("/api/robots", headers=auth).status_code == 200
    assert guarded.get("/api/robots", params={"token": "s3cret-Token_1"}).status_code == 200
    guarded.cookies.clear()  # that GET set the cookie
    error_of(guarded.post("/api/validate", content=FRONT_RIGHT, headers=JSON), 401)
    r = guarded.post("/api/validate", content=FRONT_RIGHT, headers=JSON | auth)
    assert r.status_code == 200, r.text


def test_landing_page_with_token_sets_a_strict_cookie(guarded: TestClient) -> None:
    page = guarded.get("/", params={"token": "s3cret-Token_1"})
    assert page.status_code == 200
    cookie = page.headers["set-cookie"]
    assert cookie.startswith("kick_designer_token=s3cret-Token_1")
    assert "HttpOnly" in cookie
    assert "SameSite=Strict" in cookie
    # the page's own requests and links now carry it
    assert guarded.get("/api/kicks").status_code == 200
    assert guarded.get("/docs").status_code == 200
    guarded.cookies.clear()
    error_of(guarded.get("/api/kicks"), 401)


def test_open_link_keeps_the_token_after_the_kick_path(kicks_dir: Path) -> None:
    """In token mode ``/open/ROBOT/NAME`` leads to ``/kick/ROBOT/NAME?token=T``, not into the
    token (``/?token=T/kick/...``, which the editor refuses)."""
    editor = "http://127.0.0.1:8080/?token=s3cret-Token_1"
    app = create_app(kicks_dir, editor_url=editor, token="s3cret-Token_1")
    with TestClient(app, base_url=BASE) as c:
        r = c.get(
            "/open/darwin_op/front_left",
            headers={"Authorization": "Bearer s3cret-Token_1"},
            follow_redirects=False,
        )
    assert r.status_code == 303
    expected = "http://127.0.0.1:8080/kick/darwin_op/front_left?token=s3cret-Token_1"
    assert r.headers["location"] == expected


def test_token_must_be_url_safe(kicks_dir: Path) -> None:
    with pytest.raises(ValueError, match="token"):
        create_app(kicks_dir, token="a;b")


# ---------------------------------------------------------------------------- slow clients


@pytest.fixture
def served(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[tuple[Designer, int]]:
    """A real designer (uvicorn on a loopback port) whose header deadline is 1 s."""
    monkeypatch.setattr(HeaderDeadlineProtocol, "header_timeout", 1.0)
    shutil.copytree(KICKS, tmp_path / "kicks")
    d = start(port=0, viser_port=0, kicks_dir=tmp_path / "kicks", full_lighting=False)
    try:
        yield d, int(d.url.rsplit(":", 1)[1].split("/")[0])
    finally:
        d.stop()


def _closed_within(sock: socket.socket, seconds: float) -> bool:
    """True when the server closes ``sock`` (EOF or reset) within ``seconds``."""
    sock.settimeout(seconds)
    try:
        while sock.recv(4096):
            pass
    except TimeoutError:
        return False
    except ConnectionResetError:
        pass
    return True


def test_partial_headers_are_cut_off(served: tuple[Designer, int]) -> None:
    """Clients that send part of their headers and stop, or trickle them a byte at a time, are
    closed after the header deadline; the API keeps answering meanwhile."""
    _, port = served
    host = f"Host: 127.0.0.1:{port}\r\n".encode()
    stalled = [socket.create_connection(("127.0.0.1", port)) for _ in range(30)]
    trickle = socket.create_connection(("127.0.0.1", port))
    try:
        for s in stalled:
            s.sendall(b"GET /api/robots HTTP/1.1\r\n" + host[:10])
        t0 = time.monotonic()
        request = b"GET /api/robots HTTP/1.1\r\n" + host + b"X-Slow: " + b"a" * 100
        sent = 0
        while time.monotonic() - t0 < 2.5 and sent < len(request):  # a byte every 0.1 s
            try:
                trickle.sendall(request[sent : sent + 1])
            except (BrokenPipeError, ConnectionResetError):
                break
            sent += 1
            time.sleep(0.1)
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/api/robots", timeout=10) as r:
            assert r.status == 200
        assert all(_closed_within(s, 3.0) for s in stalled)
        assert _closed_within(trickle, 3.0)
        assert sent < len(request)  # cut off before it ever finished its headers
        # a kept-alive connection owes the deadline for its next request too
        again = socket.create_connection(("127.0.0.1", port))
        with again:
            again.sendall(b"GET /api/robots HTTP/1.1\r\n" + host + b"\r\n")
            again.settimeout(10)
            assert again.recv(12).startswith(b"HTTP/1.1 200")
            again.sendall(b"GET /api/robots HTTP/1.1\r\n")
            assert _closed_within(again, 8.0)
    finally:
        for s in [*stalled, trickle]:
            s.close()


def test_a_client_that_leaves_mid_body_is_one_log_line(
    served: tuple[Designer, int], caplog: pytest.LogCaptureFixture
) -> None:
    _, port = served
    with caplog.at_level("WARNING"):
        s = socket.create_connection(("127.0.0.1", port))
        s.sendall(
            f"POST /api/validate HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            'Content-Type: application/json\r\nContent-Length: 5000\r\n\r\n{"format":'.encode()
        )
        time.sleep(0.3)
        s.close()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and not any(
            "left" in r.getMessage() for r in caplog.records
        ):
            time.sleep(0.05)
    mine = [r for r in caplog.records if r.name.startswith(("kick_designer", "uvicorn"))]
    assert [r.getMessage() for r in mine] == [
        "client left during POST /api/validate (its request body cut short): nothing done"
    ]
    assert mine[0].exc_info is None
