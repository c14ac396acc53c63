"""Each access of server.viser_adapter to viser's and mjviser's internals, against the installed
versions (which pyproject.toml pins): a new version that moved one fails here, by name."""

from __future__ import annotations

import re
import threading
import tomllib
from collections.abc import Iterator
from importlib.metadata import version
from typing import Any

import msgspec
import mujoco
import pytest
import viser
import websockets.asyncio.server as ws_server
from mjviser import ViserMujocoScene

from server import viser_adapter as va
from server.app import Designer

from ..conftest import ROOT, wait_for
from .guard.test_viser_security import CAMERA, _start, decode, gui_text, own_origin, ws


@pytest.fixture(scope="module")
def designer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Designer]:
    d = _start(tmp_path_factory.mktemp("adapter"))
    yield d
    d.stop()


def _release(text: str) -> tuple[int, ...]:
    return tuple(int(part) for part in text.split("."))


def test_the_installed_viser_and_mjviser_are_the_pinned_ones() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    for name in ("viser", "mjviser"):
        (pin,) = [r for r in project["optional-dependencies"]["web"] if re.match(rf"{name}\b", r)]
        bounds = dict(re.findall(r"(>=|<)([0-9.]+)", pin))
        assert set(bounds) == {">=", "<"}, f"{pin}: a lower and an upper bound"
        installed = _release(version(name))
        assert _release(bounds[">="]) <= installed < _release(bounds["<"]), (pin, installed)


def test_vipers_page_and_websocket_handler_are_found() -> None:
    assert va.VISER_PAGE.is_file() and b"<html" in va.VISER_PAGE.read_bytes().lower()
    seen: list[object] = []
    original = ws_server.serve

    def serve(handler: Any, *args: Any, **kwargs: Any) -> Any:
        seen.append(handler)
        return original(handler, *args, **kwargs)

    ws_server.serve = serve  # type: ignore[misc, assignment]
    try:
        server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    finally:
        ws_server.serve = original  # type: ignore[misc]
    server.stop()
    assert [h for h in seen if va.is_viser_ws_handler(h)] != []
    assert not va.is_viser_ws_handler(serve)


def test_a_connection_is_found_by_its_client_and_its_path(designer: Designer) -> None:
    server = designer.viser_server
    before = set(server.get_clients())
    with ws(designer, own_origin(designer), path="/kick/darwin_op/front_right?x=1") as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        new = wait_for(lambda: set(server.get_clients()) - before, "the client")
        (client_id,) = new
        assert va.request_path(server, client_id) == "/kick/darwin_op/front_right?x=1"
        held = va._live_connections(server)[client_id]
        assert va.client_of(server, held) == client_id
    assert va.client_of(server, object()) is None
    assert va.request_path(server, 10**9) is None


def test_gui_handles_are_read_held_and_removed(viser_server: viser.ViserServer) -> None:
    gui = viser_server.gui
    box = gui.add_checkbox("Box", initial_value=False)
    uuid = va.handle_id(box)
    assert isinstance(uuid, str) and va.input_of(gui, uuid) is box
    va.hold_value(box, True)
    assert va.held_value(box) is True and box.value is True
    box.remove()
    assert va.is_removed(box) and va.input_of(gui, uuid) is None


def test_the_gui_updates_a_page_sends_are_intercepted_and_values_sent(
    designer: Designer,
) -> None:
    before = set(designer.context.tabs)
    with ws(designer, own_origin(designer)) as conn:
        conn.send(msgspec.msgpack.encode(CAMERA))
        assert gui_text(conn, "front_right")
        tab = designer.context.tabs[
            next(iter(wait_for(lambda: set(designer.context.tabs) - before, "the tab")))
        ]
        trials = tab.simulate.h.trials
        seen = tab.rules.count  # the tab's rules intercept its updates (intercept_gui_updates)
        message = {
            "type": "GuiUpdateMessage",
            "uuid": va.handle_id(trials),
            "updates": {"value": 99},
        }
        conn.send(msgspec.msgpack.encode(message))
        wait_for(lambda: tab.rules.count > seen, "the update intercepted and refused")
        assert trials.value == 1  # viser never stored it
        message["updates"] = {"value": 4}
        conn.send(msgspec.msgpack.encode(message))  # let through to viser's own handler
        wait_for(lambda: trials.value == 4, "the update passed on to viser")
        va.hold_value(trials, 2)
        va.send_value(tab.client.gui, trials)

        def sent() -> bool:
            return any(
                m.get("type") == "GuiUpdateMessage"
                and m.get("uuid") == va.handle_id(trials)
                and m.get("updates") == {"value": 2}
                for m in decode(conn.recv(timeout=10))  # type: ignore[arg-type]
            )

        wait_for(sent, "the held value sent to the page")


def test_a_call_runs_in_vipers_callback_threads(viser_server: viser.ViserServer) -> None:
    ran: list[str] = []
    done = threading.Event()

    def fn(text: str) -> None:
        ran.append(f"{text} in {threading.current_thread().name}")
        done.set()

    va.in_callback_thread(viser_server.gui, fn, "hello")
    assert done.wait(10)
    assert ran[0].startswith("hello in ") and threading.current_thread().name not in ran[0]


MODEL = """<mujoco><worldbody>
  <geom type="box" size="1 1 0.01"/><site name="origin" size="0.01"/>
  <body name="box" pos="0 0 0.5"><freejoint/><geom type="box" size="0.1 0.1 0.1"/>
    <site name="top" pos="0 0 0.1" size="0.01"/></body>
</worldbody></mujoco>"""


def _nodes(mj: ViserMujocoScene) -> list[Any]:
    return [
        *(g.handle for g in mj._mesh_groups),
        *mj.site_handles_by_group.values(),
        *mj._fixed_geom_handles.values(),
        *mj._fixed_site_handles.values(),
    ]


def test_an_mjviser_scene_is_removed_and_its_geom_groups_shown(
    viser_server: viser.ViserServer,
) -> None:
    mj = ViserMujocoScene(viser_server, mujoco.MjModel.from_xml_string(MODEL), num_envs=1)
    nodes = _nodes(mj)
    assert len(nodes) == 4  # one of each: the box, the top site, the floor, the origin site
    group = mj._mesh_groups[0]
    va.show_geom_groups(mj, {0: False})
    assert mj.geom_groups_visible[0] is False and not group.handle.visible
    va.show_geom_groups(mj, {0: True})
    assert group.handle.visible
    va.remove_scene(mj)
    assert all(node._impl.removed for node in nodes)
