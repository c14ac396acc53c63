"""The viser editor answers only its own pages: Origin, Host, token and the tab limit, checked
with a real websocket client (``websockets``) and plain HTTP against the real designer."""

from __future__ import annotations

import http.client
import shutil
import socket
import struct
import time
import urllib.error
import urllib.request
from collections.abc import Callable, Iterator
from typing import Any

import msgspec
import pytest
import viser
import zstandard
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import ClientConnection, connect
from websockets.sync.connection import Connection

from server.app import Designer, access_token, start

from .conftest import KICKS, wait_for

PROTOCOL = f"viser-v{viser.__version__}"
CAMERA = {
    "type": "ViewerCameraMessage",
    "wxyz": [1.0, 0.0, 0.0, 0.0],
    "position": [0.5, -0.5, 0.5],
    "fov": 1.0,
    "near": 0.01,
    "far": 100.0,
    "image_height": 600,
    "image_width": 800,
    "look_at": [0.0, 0.0, 0.0],
    "up_direction": [0.0, 0.0, 1.0],
}


def _start(tmp: Any, **kwargs: Any) -> Designer:
    shutil.copytree(KICKS, tmp / "kicks")
    return start(
        host="127.0.0.1",
        port=0,
        viser_port=0,
        kicks_dir=tmp / "kicks",
        full_lighting=False,
        **kwargs,
    )


@pytest.fixture(scope="module")
def designer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Designer]:
    d = _start(tmp_path_factory.mktemp("guard"), max_tabs=2)
    yield d
    d.stop()


def vport(d: Designer) -> int:
    return int(d.viser_server.get_port())


def api_port(d: Designer) -> int:
    return int(d.url.rsplit(":", 1)[1].split("/")[0])


def ws(
    d: Designer,
    origin: str | None,
    host: str = "127.0.0.1",
    path: str = "/",
    headers: dict[str, str] | None = None,
) -> ClientConnection:
    """A websocket to the editor through a loopback socket, naming ``host`` in Host."""
    sock = socket.create_connection(("127.0.0.1", vport(d)))
    return connect(
        f"ws://{host}:{vport(d)}{path}",
        sock=sock,
        origin=origin,  # type: ignore[arg-type]
        subprotocols=[PROTOCOL],  # type: ignore[list-item]
        additional_headers=headers,
        open_timeout=10,
    )


def own_origin(d: Designer) -> str:
    return f"http://127.0.0.1:{vport(d)}"


def decode(frame: bytes) -> list[dict[str, Any]]:
    """viser's server frames: sizes (2 × uint64), zstd msgpack ``{"messages": [...]}``."""
    size, csize = struct.unpack("<QQ", frame[:16])
    raw = zstandard.ZstdDecompressor().decompress(frame[16 : 16 + csize], max_output_size=size)
    return list(msgspec.msgpack.decode(raw)["messages"])


def gui_text(conn: Connection, wanted: str, timeout: float = 30.0) -> bool:
    """Read frames until a GUI message (a markdown, an update of one) holds ``wanted``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            frame = conn.recv(timeout=max(0.1, deadline - time.monotonic()))
        except TimeoutError:
            return False
        assert isinstance(frame, bytes)
        for m in decode(frame):
            if str(m.get("type")).startswith("Gui") and wanted in str(m):
                return True
    return False


def refused(fn: Callable[[], Any]) -> InvalidStatus:
    with pytest.raises(InvalidStatus) as err:
        fn()
    return err.value


def page(d: Designer, host: str, path: str = "/") -> http.client.HTTPResponse:
    conn = http.client.HTTPConnection("127.0.0.1", vport(d), timeout=10)
    conn.putrequest("GET", path, skip_host=True)
    conn.putheader("Host", host)
    conn.endheaders()
    return conn.getresponse()


def test_own_origin_gets_the_gui(designer: Designer) -> None:
    before = set(designer.context.tabs)
    with ws(designer, own_origin(designer)) as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(conn, "darwin_op / front_right")
        wait_for(lambda: set(designer.context.tabs) - before, "the tab")
    # the API's page (which links to the editor) may connect too
    with ws(designer, f"http://localhost:{api_port(designer)}", host="localhost") as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(conn, "darwin_op / front_right")


@pytest.mark.parametrize(
    "origin",
    ["http://attacker.example", "http://127.0.0.1:1", "null", None],
    ids=["foreign", "other-port", "null", "missing"],
)
def test_foreign_origin_is_refused_before_any_message(
    designer: Designer, origin: str | None
) -> None:
    wait_for(lambda: not designer.context.tabs, "earlier tabs to close")
    err = refused(lambda: ws(designer, origin))
    assert err.response.status_code == 403
    assert b"Origin" in err.response.body
    assert designer.guard.open_tabs == 0
    assert not designer.context.tabs
    assert "Origin" in designer.guard.refused[-1]


def test_foreign_host_is_refused_page_and_websocket(designer: Designer) -> None:
    err = refused(lambda: ws(designer, "http://attacker.example", host="attacker.example"))
    assert err.response.status_code == 403
    # DNS rebinding: the attacker's name resolves here, the page's own origin is that name
    err = refused(
        lambda: ws(designer, f"http://attacker.example:{vport(designer)}", host="attacker.example")
    )
    assert err.response.status_code == 403
    assert b"Host" in err.response.body
    r = page(designer, f"attacker.example:{vport(designer)}")
    assert r.status == 403
    assert b"<html" not in r.read().lower()
    ok = page(designer, f"127.0.0.1:{vport(designer)}")
    assert ok.status == 200
    assert b"<html" in ok.read().lower()


def test_tabs_beyond_the_limit_are_told_why(designer: Designer) -> None:
    with ws(designer, own_origin(designer)) as a, ws(designer, own_origin(designer)) as b:
        wait_for(lambda: designer.guard.open_tabs == 2, "two tabs")
        third = ws(designer, own_origin(designer))
        with pytest.raises(ConnectionClosed) as err:
            third.recv(timeout=10)
        assert err.value.rcvd is not None
        assert err.value.rcvd.code == 1002  # viser's client shows this reason to the user
        assert "already serves 2 editor tabs" in err.value.rcvd.reason
        assert a.protocol.state.name == "OPEN" and b.protocol.state.name == "OPEN"
    wait_for(lambda: designer.guard.open_tabs == 0, "the tabs to close")
    with ws(designer, own_origin(designer)) as again:
        again.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(again, "front_right")


def test_token_is_required_when_set(tmp_path: Any) -> None:
    d = _start(tmp_path, token="s3cret-token")
    try:
        assert d.editor_url.endswith("/?token=s3cret-token")
        assert refused(lambda: ws(d, own_origin(d))).response.status_code == 403
        wrong = refused(lambda: ws(d, own_origin(d), path="/?token=nope"))
        assert b"token" in wrong.response.body
        assert page(d, f"127.0.0.1:{vport(d)}").status == 403
        # the page opened with the token sets the cookie that the websocket then carries
        r = page(d, f"127.0.0.1:{vport(d)}", "/?token=s3cret-token")
        assert r.status == 200
        cookie = r.getheader("Set-Cookie") or ""
        assert "s3cret-token" in cookie and "HttpOnly" in cookie and "SameSite=Strict" in cookie
        jar = cookie.split(";")[0]
        with ws(d, own_origin(d), headers={"Cookie": jar}) as conn:
            conn.send(msgspec.msgpack.encode(CAMERA))
            assert gui_text(conn, "front_right")
        with ws(d, own_origin(d), path="/?token=s3cret-token") as conn:
            conn.send(msgspec.msgpack.encode(CAMERA))
            assert gui_text(conn, "front_right")
        # the token does not replace the Origin check
        bad = refused(lambda: ws(d, "http://attacker.example", headers={"Cookie": jar}))
        assert bad.response.status_code == 403
    finally:
        d.stop()


def test_a_host_that_is_not_loopback_gets_a_token() -> None:
    assert access_token("127.0.0.1", None) is None
    assert access_token("localhost", None) is None
    generated = access_token("0.0.0.0", None)
    assert generated is not None and len(generated) >= 16
    assert access_token("0.0.0.0", None) != generated
    assert access_token("192.168.1.5", "mine") == "mine"
    assert access_token("127.0.0.1", "mine") == "mine"


def test_the_api_and_the_editor_share_one_set_of_compute_slots(designer: Designer) -> None:
    """With every slot held (as by editor tabs simulating), the API answers 503, not a job."""
    jobs = designer.context.jobs
    held = 0
    while jobs.try_acquire():
        held += 1
    try:
        body = (KICKS / "darwin_op" / "front_right.json").read_bytes()
        request = urllib.request.Request(
            f"http://127.0.0.1:{api_port(designer)}/api/simulate",
            data=body,
            headers={"Content-Type": "application/json"},
            method="POST",
        )
        with pytest.raises(urllib.error.HTTPError) as refused:
            urllib.request.urlopen(request, timeout=30)
        assert refused.value.code == 503
        assert refused.value.headers["Retry-After"]
    finally:
        for _ in range(held):
            jobs.release()
    assert held >= 1
