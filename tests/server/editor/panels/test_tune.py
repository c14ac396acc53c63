"""The editor's Tune view (server.editor.panels.tune) on a real viser server, no browser: a
study of a walk-kick recorded in the kick library's storage, and the refusals."""

from __future__ import annotations

from typing import Any, cast

import optuna
import pytest

from designer.tools.study import STUDIES_FILE, storage_url
from server.editor.panels.tune import TunePanel
from server.editor.session import EditorSession

from .test_compare import Host, host

__all__ = ["host"]  # the fixture, imported for pytest


def panel_of(h: Host) -> TunePanel:
    return TunePanel(cast(Any, h))


def test_a_walk_kick_study_lands_in_the_kick_librarys_storage(host: Host) -> None:
    host.session = EditorSession.open(host.ctx.store, "darwin_op", "walk_front_right")
    panel = panel_of(host)
    for handle, value in ((panel.h.candidates, "4"), (panel.h.trials, "0")):
        setattr(handle, "value", value)  # noqa: B010  (viser's setter, read-only in its stubs)
    setattr(panel.h.objectives, "value", "distance,falls")  # noqa: B010
    panel.start()
    assert panel.thread is not None
    panel.thread.join(timeout=600)
    assert panel.outcome is not None, panel.h.result.content
    doc = panel.outcome.summary
    assert doc["type"] == "walk_kick" and doc["candidates"] == 4 and doc["pareto"]
    assert "Tune" in panel.h.result.content and panel.h.image.visible
    url = storage_url(str(host.ctx.store.root / STUDIES_FILE), host.ctx.store.root)
    names = [s.study_name for s in optuna.get_all_study_summaries(url)]
    assert names == [doc["study"]] and doc["study"].startswith("editor/darwin_op/walk_front")
    assert host.ctx.jobs.running == 0


@pytest.mark.parametrize(
    ("knobs", "candidates", "trials", "message"),
    [
        ("elements[3].duration=0.3:0.2", "4", "0", "LOW 0.3 must be below HIGH 0.2"),
        ("", "16", "2", "the limit is 400 s"),
    ],
)
def test_bad_inputs_are_refused_by_name(
    host: Host, knobs: str, candidates: str, trials: str, message: str
) -> None:
    panel = panel_of(host)
    for handle, value in ((panel.h.knobs, knobs), (panel.h.candidates, candidates)):
        setattr(handle, "value", value)  # noqa: B010
    setattr(panel.h.trials, "value", trials)  # noqa: B010
    panel.start()
    assert panel.thread is None and any(message in m for m in host.messages), host.messages
    panel.load()
    assert "no Pareto point to load" in host.messages[-1]
