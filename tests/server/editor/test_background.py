"""A panel's background run (server.editor.background) on a real viser server's GUI: the worker
writes the progress bar and the result under the tab's lock, as every callback does."""

from __future__ import annotations

import threading
from typing import Any, cast

import viser

from server.editor.background import PanelRun, Progress
from server.editor.markdown import md
from server.store import KickStore

from ...conftest import wait_for
from .panels.test_compare import Host


def test_the_worker_writes_progress_and_result_under_the_tab_lock(
    kick_store: KickStore, viser_server: viser.ViserServer
) -> None:
    host = Host(viser_server, kick_store)
    gui = viser_server.gui
    job: PanelRun[int] = PanelRun(
        cast(Any, host),
        "test",
        run=gui.add_button("Run"),
        cancel=gui.add_button("Cancel"),
        progress=gui.add_progress_bar(0.0),
        result=gui.add_markdown(""),
        image=None,
    )
    reporting = threading.Event()

    def compute(progress: Progress, cancel: threading.Event, plot: bool) -> tuple[int, None]:
        reporting.set()
        progress(1)  # waits for the lock the test holds
        return 7, None

    with host.lock:  # as a callback holds it
        assert job.start(2, "runs", compute, lambda n, _: md("got {}", n), "no figure")
        assert reporting.wait(10)
        thread = job.thread
        assert thread is not None
        thread.join(0.3)
        assert thread.is_alive()  # the worker waits for the tab, not writing beside it
        assert job.progress.value == 0.0 and job.result.content == "running 2 runs…"
    wait_for(lambda: not job.running(), "the run's end")
    assert job.result.content == "got 7" and not job.progress.visible
