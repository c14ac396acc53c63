"""The editor's Compare view (server.editor.panels.compare) on a real viser server, no browser:
the three controllers' table and Figure 8, cancel, and the refusals."""

from __future__ import annotations

import re
import threading
from collections.abc import Callable
from typing import Any, cast

import pytest
import viser

from designer.errors import KickDesignerError
from server.editor.context import EditorContext
from server.editor.panels.compare import ComparePanel
from server.editor.session import EditorSession
from server.store import KickStore

PNG = b"\x89PNG\r\n\x1a\n"


class Host:
    """What the panel uses of an editor tab: a real viser server's GUI, the context (compute
    slots), the session (the robot), the lock, the closed event and the message line."""

    def __init__(self, server: viser.ViserServer, store: KickStore) -> None:
        self.client = server
        self.ctx = EditorContext(store=store)
        self.session = EditorSession.open(store, "darwin_op", "front_right")
        self.lock = threading.RLock()
        self.closed = threading.Event()
        self.messages: list[str] = []

    def guard(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        def cb(event: Any) -> None:
            with self.lock:
                try:
                    fn(event)
                except KickDesignerError as exc:
                    self.say(str(exc), True)

        return cb

    def say(self, text: str, error: bool = False) -> None:
        self.messages.append(text)


@pytest.fixture
def host(kick_store: KickStore, viser_server: viser.ViserServer) -> Host:
    return Host(viser_server, kick_store)


def panel_of(host: Host) -> ComparePanel:
    return ComparePanel(cast(Any, host))


def set_trials(panel: ComparePanel, trials: int) -> None:
    """Type into the trials field as the browser does (viser's value setter; its stubs call
    the property read-only)."""
    setattr(panel.h.trials, "value", trials)  # noqa: B010


def test_compare_view_shows_the_three_controllers_and_figure8(host: Host) -> None:
    panel = panel_of(host)
    assert panel.h.trials.value == 5
    set_trials(panel, 1)
    panel.start()
    assert panel.thread is not None
    panel.thread.join(timeout=600)
    assert panel.result is not None, panel.h.result.content
    text = re.sub(r"\\(.)", r"\1", panel.h.result.content)  # as shown: escapes undone
    for name in ("stationary kick", "walk-kick", "preview kick"):
        assert name in text
    assert "| falls |" in text and "4.11" in text  # markdown table, the paper's figure beside
    assert "± 0.00" not in text  # one trial: the mean alone (issue 23, item 15)
    header = next(line for line in text.splitlines() if line.startswith("| |"))
    assert header.count("|") == 5  # a column per controller: within the panel's width
    assert panel.png is not None and panel.png.startswith(PNG)
    assert panel.h.image.visible and panel.h.image.image.shape[0] > 100
    # Figure 6 beside it: the shipped preview kick's COM and ZMP across the switches
    assert panel.png6 is not None and panel.png6.startswith(PNG) and panel.png6 != panel.png
    assert panel.h.figure6.visible and panel.h.figure6.image.shape[0] > 100
    assert "Figure 6" in text
    assert host.ctx.jobs.running == 0  # the compute slot is given back


def test_compare_view_cancel_stops_the_run(host: Host) -> None:
    panel = panel_of(host)
    set_trials(panel, 20)
    panel.start()
    panel.cancel()
    assert panel.thread is not None
    panel.thread.join(timeout=600)
    assert panel.result is None
    assert "compare cancelled" in panel.h.result.content
    assert host.ctx.jobs.running == 0


def test_compare_view_refuses_a_busy_server_and_a_robot_without_the_kicks(host: Host) -> None:
    panel = panel_of(host)
    jobs = host.ctx.jobs
    taken = 0
    while jobs.try_acquire():
        taken += 1
    try:
        set_trials(panel, 1)
        panel.start()
        assert panel.thread is None and "compute slots are busy" in host.messages[-1]
    finally:
        for _ in range(taken):
            jobs.release()
    host.session = EditorSession.open(host.ctx.store, "nao", "front_right")
    host.guard(lambda _: panel.start())(None)
    assert "no walk-kick file for nao" in host.messages[-1]
    assert panel.thread is None
