"""Every use of viser's and mjviser's private internals, in one place: the rest of ``server/``
calls these functions and touches no private name of either library.

Each function names what it reaches. They are written against the versions ``pyproject.toml``
pins (``viser>=1.1.1,<1.2``, ``mjviser>=0.0.14,<0.0.15``) and ``tests/server/test_viser_adapter.py``
tests each access against the installed ones, so that a new version that moved one fails
there, by name, rather than in a browser.

- viser's server: its websocket server's live connections (``_websock_server.
  _live_connections``: client id → the ``websockets`` connection), the qualified name of the
  websocket handler it passes to ``websockets.asyncio.server.serve`` and its page's file.
- viser's GUI: a tab's GUI-update handler (``GuiApi._handle_gui_updates``, registered on
  ``_websock_interface`` for :class:`viser._messages.GuiUpdateMessage`), its inputs by id
  (``_gui_input_handle_from_uuid``), its callback thread pool (``_thread_executor``) and an
  input handle's state (``_impl``: ``uuid``, ``value``, ``removed``).
- mjviser's scene: the handles it made (``_mesh_groups``, ``_fixed_geom_handles``,
  ``_fixed_site_handles`` beside the public ``site_handles_by_group``), its visibility sync
  (``_sync_visibilities``) and change hook (``_apply_visualization_change``), all under its
  own lock (``_update_lock``), as mjviser's own methods take it.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from pathlib import Path
from typing import Any

import viser
from mjviser import ViserMujocoScene
from viser import _messages
from viser.infra import ClientId

GuiUpdate = _messages.GuiUpdateMessage
"""The message a page sends when one of its inputs changes (``uuid``, ``updates``)."""

GuiUpdateHandler = Callable[[ClientId, GuiUpdate], Coroutine[Any, Any, None]]
"""An async handler of a page's GUI update, as viser's websocket interface calls it."""

VISER_PAGE = Path(viser.__file__).resolve().parent / "client" / "build" / "index.html"
"""viser's built page (its client), which the guard serves with the designer's head."""

VISER_WS_HANDLER = "WebsockServer._background_worker.<locals>.ws_handler"
"""The qualified name of the handler viser passes to ``websockets.asyncio.server.serve``."""


# ---------------------------------------------------------------------- viser's server


def is_viser_ws_handler(handler: object) -> bool:
    """True when ``handler`` (given to ``websockets.asyncio.server.serve``) is viser's own
    websocket handler."""
    return getattr(handler, "__qualname__", "") == VISER_WS_HANDLER


def _live_connections(server: viser.ViserServer) -> dict[int, Any]:
    """Client id → the ``websockets`` connection viser holds for it (a copy)."""
    live = getattr(getattr(server, "_websock_server", None), "_live_connections", None)
    return dict(live) if isinstance(live, dict) else {}


def request_path(server: viser.ViserServer, client_id: int) -> str | None:
    """The path (and query) ``client_id``'s websocket was opened at, None when unknown (viser's
    client opens its websocket at its page's path)."""
    request = getattr(_live_connections(server).get(client_id), "request", None)
    path = getattr(request, "path", None)
    return path if isinstance(path, str) else None


def client_of(server: viser.ViserServer, connection: object) -> int | None:
    """The client id whose websocket is ``connection`` (as viser holds it), None if none."""
    return next((cid for cid, c in _live_connections(server).items() if c is connection), None)


# ---------------------------------------------------------------------- viser's GUI


def intercept_gui_updates(gui: viser.GuiApi, handler: GuiUpdateHandler) -> GuiUpdateHandler:
    """Make ``handler`` receive every GUI update ``gui``'s page sends, instead of viser; returns
    viser's own handler, which ``handler`` calls for the updates it lets through."""
    viser_handler: GuiUpdateHandler = gui._handle_gui_updates
    gui._websock_interface.unregister_handler(GuiUpdate, viser_handler)
    gui._websock_interface.register_handler(GuiUpdate, handler)
    return viser_handler


def input_of(gui: viser.GuiApi, uuid: str) -> Any | None:
    """``gui``'s input handle of id ``uuid``, None when there is none or it was removed."""
    handle = gui._gui_input_handle_from_uuid.get(uuid)
    return None if handle is None or handle._impl.removed else handle


def handle_id(handle: Any) -> str:
    """The id viser gives a GUI handle (the ``uuid`` its messages carry)."""
    return str(handle._impl.uuid)


def is_removed(handle: Any) -> bool:
    """True once ``handle`` has been removed from its GUI."""
    return bool(handle._impl.removed)


def held_value(handle: Any) -> Any:
    """The value the server holds for an input (what its page last had accepted)."""
    return handle._impl.value


def hold_value(handle: Any, value: Any) -> None:
    """Hold ``value`` for an input on the server without sending it to the page (nor running
    its callbacks)."""
    handle._impl.value = value


def send_value(gui: viser.GuiApi, handle: Any) -> None:
    """Send the value the server holds for ``handle`` to ``gui``'s page."""
    gui._websock_interface.queue_message(
        GuiUpdate(handle_id(handle), {"value": held_value(handle)})
    )


def in_callback_thread(gui: viser.GuiApi, fn: Callable[[str], None], text: str) -> None:
    """Run ``fn(text)`` in the thread pool where viser runs ``gui``'s callbacks."""
    gui._thread_executor.submit(fn, text)


# ---------------------------------------------------------------------- mjviser's scene


def remove_scene(mj: ViserMujocoScene) -> None:
    """Remove every node ``mj`` made for its model (its mesh groups, site batches, fixed
    geoms and sites), under mjviser's own lock."""
    with mj._update_lock:
        for group in mj._mesh_groups:
            group.handle.remove()
        for batch in mj.site_handles_by_group.values():
            batch.remove()
        for fixed in mj._fixed_geom_handles.values():
            fixed.remove()
        for site in mj._fixed_site_handles.values():
            site.remove()


def show_geom_groups(mj: ViserMujocoScene, visible: dict[int, bool]) -> None:
    """Show or hide ``mj``'s geom groups (group → shown) and re-pose what is shown from its last
    body poses (mjviser moves only visible nodes), as its own GUI's toggles do."""

    def mutate() -> None:
        for group, shown in visible.items():
            mj.geom_groups_visible[group] = shown
        mj._sync_visibilities()

    mj._apply_visualization_change(mutate)
