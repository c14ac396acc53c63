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
import weakref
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
from server.editor.markdown import text
from server.guard.viser_guard import Limits, Meter

from ...conftest import KICKS, wait_for

pytestmark = pytest.mark.slow  # among the suite's longest (README: Tests)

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


def _strings(value: Any) -> Iterator[str]:
    """Every string in a decoded message (its values, nested)."""
    if isinstance(value, str):
        yield value
    elif isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, list | tuple):
        for v in value:
            yield from _strings(v)


def gui_text(conn: Connection, wanted: str, timeout: float = 30.0) -> bool:
    """Read frames until a GUI message (a markdown, an update of one) holds ``wanted``, as
    text or as markdown (escaped: :func:`server.editor.markdown.text`)."""
    forms = (wanted, text(wanted))
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            frame = conn.recv(timeout=max(0.1, deadline - time.monotonic()))
        except TimeoutError:
            return False
        assert isinstance(frame, bytes)
        for m in decode(frame):
            if str(m.get("type")).startswith("Gui") and any(
                f in v for v in _strings(m) for f in forms
            ):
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
        assert gui_text(conn, "front_right")
        wait_for(lambda: set(designer.context.tabs) - before, "the tab")
    # the API's page (which links to the editor) may connect too
    with ws(designer, f"http://localhost:{api_port(designer)}", host="localhost") as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(conn, "front_right")


@pytest.mark.parametrize(
    "origin",
    ["http://attacker.example", "http://127.0.0.1:1", "null", None],
    ids=["foreign", "other-port", "null", "missing"],
)
def test_foreign_origin_is_refused_before_any_message(
    designer: Designer, origin: str | None
) -> None:
    # an earlier test's tab closes on the server's loop: both its session and its count gone
    wait_for(
        lambda: not designer.context.tabs and designer.guard.open_tabs == 0,
        "earlier tabs to close",
        state=lambda: f"{len(designer.context.tabs)} tabs, open_tabs {designer.guard.open_tabs}",
    )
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


# ---------------------------------------------------------------------------- what a tab sends


def gui_uuid(conn: Connection, kind: str, label: str, timeout: float = 30.0) -> str:
    """The uuid of the first GUI element of message type ``kind`` labelled ``label``."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        frame = conn.recv(timeout=max(0.1, deadline - time.monotonic()))
        assert isinstance(frame, bytes)
        for m in decode(frame):
            if m.get("type") == kind and m.get("props", {}).get("label") == label:
                return str(m["uuid"])
    raise AssertionError(f"no {kind} {label!r}")


def send(conn: Connection, **message: Any) -> None:
    conn.send(msgspec.msgpack.encode(message))


def upload_start(conn: Connection, button: str, transfer: str, size: int, parts: int) -> None:
    send(
        conn,
        type="FileTransferStartUpload",
        source_component_uuid=button,
        transfer_uuid=transfer,
        filename="kick.json",
        mime_type="application/json",
        size_bytes=size,
        part_count=parts,
    )


def upload_part(conn: Connection, button: str, transfer: str, index: int, content: bytes) -> None:
    send(
        conn,
        type="FileTransferPart",
        source_component_uuid=button,
        transfer_uuid=transfer,
        part_index=index,
        content=content,
    )


def the_tab(d: Designer, before: set[int]) -> Any:
    wait_for(lambda: set(d.context.tabs) - before, "the tab")
    return d.context.tabs[next(iter(set(d.context.tabs) - before))]


def buffered(tab: Any) -> int:
    """Bytes viser holds for the tab's uploads in progress."""
    states = tab.client.gui._current_file_upload_states
    return sum(len(p) for s in list(states.values()) for p in s["parts"].values())


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


def test_the_meter_allows_a_burst_then_the_rate() -> None:
    clock = Clock()
    meter = Meter(Limits(rate=10.0, burst=5), clock)
    message = msgspec.msgpack.encode(CAMERA)
    assert [meter.check(message)[0] for _ in range(6)] == ["pass"] * 5 + ["close"]
    clock.t = 0.25  # 2.5 messages' worth
    assert [meter.check(message)[0] for _ in range(3)] == ["pass", "pass", "close"]
    assert "more than 5 messages at once" in meter.check(message)[1]
    assert meter.check(b"\xc1")[0] == "close"  # not msgpack
    assert Meter(Limits()).check("text")[0] == "close"


def _start_msg(transfer: str, size: int, parts: int) -> bytes:
    return msgspec.msgpack.encode(
        {"type": "FileTransferStartUpload", "transfer_uuid": transfer, "filename": "k.json"}
        | {"size_bytes": size, "part_count": parts, "mime_type": "", "source_component_uuid": "b"}
    )


def _part_msg(transfer: str, index: int, content: bytes) -> bytes:
    return msgspec.msgpack.encode(
        {"type": "FileTransferPart", "transfer_uuid": transfer, "part_index": index}
        | {"content": content, "source_component_uuid": "b"}
    )


def test_the_meter_checks_uploads_as_their_parts_arrive() -> None:
    meter = Meter(Limits(max_upload_bytes=1000, max_upload_parts=4, max_uploads=2))
    # declared too big, or in too many parts: refused at the start, its parts never pass
    verdict, why = meter.check(_start_msg("big", 25 << 20, 50))
    assert verdict == "drop" and "is 26214400 bytes; the limit is" in why
    assert meter.check(_part_msg("big", 0, b"x" * 500)) == ("drop", "")
    assert meter.check(_start_msg("many", 1000, 1000))[0] == "drop"
    assert meter.check(_start_msg("zero", 10, 0))[0] == "drop"
    # parts adding up to more than declared: refused at the part that overflows
    assert meter.check(_start_msg("lie", 600, 2)) == ("pass", "")
    assert meter.check(_part_msg("lie", 0, b"x" * 500)) == ("pass", "")
    verdict, why = meter.check(_part_msg("lie", 1, b"x" * 500))
    assert verdict == "drop" and "more than the 600 bytes it declared" in why
    assert meter.check(_part_msg("lie", 1, b"x" * 100)) == ("drop", "")
    # a part of no transfer, a repeated one, one out of range: dropped
    assert meter.check(_part_msg("nobody", 0, b"x"))[0] == "drop"
    assert meter.check(_start_msg("ok", 10, 2)) == ("pass", "")
    assert meter.check(_part_msg("ok", 0, b"x" * 5)) == ("pass", "")
    assert meter.check(_part_msg("ok", 0, b"x" * 5)) == ("drop", "")
    assert meter.check(_part_msg("ok", 7, b"x" * 5)) == ("drop", "")
    # "lie" (held by viser until the tab closes) and "ok" are two uploads: a third waits
    verdict, why = meter.check(_start_msg("third", 10, 1))
    assert verdict == "drop" and "at most 2 uploads at once" in why
    assert meter.check(_part_msg("ok", 1, b"x" * 5)) == ("pass", "")  # "ok" complete
    assert meter.check(_start_msg("fourth", 10, 1)) == ("pass", "")
    assert meter.check(_start_msg("empty", 0, 0)) == ("pass", "")


def test_an_oversized_upload_is_refused_as_it_arrives(designer: Designer) -> None:
    """A declared 25 MiB upload in 1000 parts is refused at its start and none of its parts is
    buffered; parts beyond the declared size are refused as they come; a message beyond the
    limit closes the tab (1009); what viser buffered is freed when the tab closes."""
    wait_for(lambda: not designer.context.tabs, "earlier tabs to close")
    with ws(designer, own_origin(designer)) as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        button = gui_uuid(conn, "GuiUploadButtonMessage", "Upload kick (JSON)")
        tab = the_tab(designer, set())
        upload_start(conn, button, "t-big", 25 << 20, 1000)
        for i in range(8):
            upload_part(conn, button, "t-big", i, b"\0" * (512 * 1024))
        assert gui_text(conn, "upload refused: kick.json is 26214400 bytes")
        assert buffered(tab) == 0
        upload_start(conn, button, "t-lie", 600_000, 2)
        upload_part(conn, button, "t-lie", 0, b"\0" * (512 * 1024))
        upload_part(conn, button, "t-lie", 1, b"\0" * (512 * 1024))
        assert gui_text(conn, "sent more than the 600000 bytes it declared")
        assert buffered(tab) == 512 * 1024  # the one part within what it declared
        states = tab.client.gui._current_file_upload_states
        upload_part(conn, button, "t-lie", 1, b"\0" * (2 << 20))
        with pytest.raises(ConnectionClosed) as err:
            while True:
                conn.recv(timeout=10)
        assert err.value.rcvd is not None and err.value.rcvd.code == 1009
    wait_for(lambda: not designer.context.tabs, "the tab to close")
    assert not states  # freed with the tab


def test_an_upload_within_the_limits_reaches_the_tab(designer: Designer) -> None:
    wait_for(lambda: not designer.context.tabs, "earlier tabs to close")
    data = (KICKS / "darwin_op" / "front_left.json").read_bytes()
    with ws(designer, own_origin(designer)) as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        button = gui_uuid(conn, "GuiUploadButtonMessage", "Upload kick (JSON)")
        the_tab(designer, set())  # built: its Upload button has its callback
        upload_start(conn, button, "t-ok", len(data), 2)
        half = len(data) // 2
        upload_part(conn, button, "t-ok", 0, data[:half])
        upload_part(conn, button, "t-ok", 1, data[half:])
        assert gui_text(conn, "uploaded kick.json")


def test_a_message_flood_closes_the_tab_and_its_queue(designer: Designer) -> None:
    """12,000 GUI updates sent at once: the tab is closed with the reason once the burst is
    spent, what it had queued is dropped with it, and the next tab is served as usual."""
    wait_for(lambda: not designer.context.tabs, "earlier tabs to close")
    with ws(designer, own_origin(designer)) as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        duration = gui_uuid(conn, "GuiNumberMessage", "Duration (s)")
        tab = the_tab(designer, set())
        sent = 0
        with pytest.raises(ConnectionClosed) as err:
            for i in range(12_000):
                send(conn, type="GuiUpdateMessage", uuid=duration, updates={"value": 0.3 + i % 2})
                sent += 1
            while True:
                conn.recv(timeout=30)
        assert err.value.rcvd is not None and err.value.rcvd.code == 1002
        assert "more than 400 messages at once" in err.value.rcvd.reason
    wait_for(lambda: not designer.context.tabs and tab.closed.is_set(), "the flooding tab to close")
    ran: list[bool] = []
    tab.guard(lambda _: ran.append(True))(None)  # what is still queued for it does nothing
    assert not ran
    with ws(designer, own_origin(designer)) as again:
        again.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(again, "front_right")


def _tab_refs(d: Designer) -> list[weakref.ref[Any]]:
    """Weak references to the open tab, its session, scene and client handle (no strong one is
    left in the caller's frame)."""
    tab = the_tab(d, set())
    return [weakref.ref(x) for x in (tab, tab.session, tab.view, tab.client)]


def test_a_closed_tab_leaves_nothing_behind(designer: Designer) -> None:
    """Tabs opened and closed leave no tab, session, scene or client handle alive, and viser no
    per-client state: the collection the guard runs once viser is done with a tab frees them
    (they hold each other through callbacks), with no collection by the test."""
    wait_for(lambda: not designer.context.tabs, "earlier tabs to close")
    websock = designer.viser_server._websock_server
    refs: list[weakref.ref[Any]] = []
    for _ in range(3):
        with ws(designer, own_origin(designer)) as conn:
            conn.send(msgspec.msgpack.encode(CAMERA))
            assert gui_text(conn, "front_right")
            refs += _tab_refs(designer)
        wait_for(lambda: not designer.context.tabs, "the tab to close")
    wait_for(lambda: all(r() is None for r in refs), "the closed tabs to be freed")
    assert not designer.viser_server.get_clients()
    assert not websock._client_state_from_id and not websock._live_connections
    assert designer.guard.open_tabs == 0
