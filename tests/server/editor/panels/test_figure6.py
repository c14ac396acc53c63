"""The Plots tab's live Figure 6 (server.editor.panels.figure6) on a real viser server, no
browser: a preview kick shows the hybrid controller's COM and ZMP across the switches walk →
preview → walk, follows an edit, and hides for the other kick types."""

from __future__ import annotations

import threading
from typing import Any, cast

import numpy as np
import pytest
import viser

from designer.preview.figure import MODES
from server.editor.panels.figure6 import Figure6Plots
from server.editor.session import EditorSession
from server.store import KickStore


class Host:
    """What the panel uses of an editor tab: a real viser server's GUI and the session."""

    def __init__(self, server: viser.ViserServer, store: KickStore) -> None:
        self.client = server
        self.store = store
        self.session = EditorSession.open(store, "darwin_op", "preview_front_right")
        self.lock = threading.RLock()


@pytest.fixture
def host(kick_store: KickStore, viser_server: viser.ViserServer) -> Host:
    return Host(viser_server, kick_store)


def test_a_preview_kick_shows_figure6_across_both_switches(host: Host) -> None:
    panel = Figure6Plots(cast(Any, host))
    panel.update()
    h = panel.h
    assert h.x.visible and h.y.visible and h.mode.visible
    t, com, zmp = (np.asarray(a) for a in h.x.data)
    mode = np.asarray(h.mode.data[1])
    assert len(t) == len(com) == len(zmp) == len(mode) > 100
    # walk, then the preview sub-controller, then the walk again: both switches are drawn
    preview = np.flatnonzero(mode == MODES.index("preview"))
    assert (
        preview.size > 50
        and (mode[: preview[0]] == 0).any()
        and (mode[preview[-1] + 1 :] == 0).any()
    )
    tr = panel.trace
    assert tr is not None and tr.switch_in_s is not None and tr.switch_out_s is not None
    assert t[preview[0]] == pytest.approx(tr.switch_in_s, abs=0.011)
    # the COM is continuous across both switches (eqs. 13-15: no jump beyond one tick's motion)
    for i in (preview[0], preview[-1] + 1):
        assert abs(com[i] - com[i - 1]) < 0.005
    # y: the COM swings over the support foot during the kick, beyond its walking sway
    y = np.asarray(h.y.data[1])
    assert np.ptp(y[preview]) > 0.02
    assert f"{tr.switch_in_s:.2f} s" in h.caption.content and "strike" in h.caption.content


def test_figure6_follows_an_edit_and_hides_for_a_stationary_kick(host: Host) -> None:
    panel = Figure6Plots(cast(Any, host))
    panel.update()
    before = panel.trace
    assert before is not None and before.switch_out_s is not None
    lift = host.session.kick.elements[0].duration
    host.session.set_field(0, "duration", lift + 0.1)  # a 0.1 s longer lift: a longer kick step
    panel.update()
    after = panel.trace
    assert after is not None and after.switch_out_s is not None
    assert after.switch_out_s == pytest.approx(before.switch_out_s + 0.1, abs=0.011)
    assert float(np.asarray(panel.h.x.data[0])[-1]) >= after.switch_out_s
    host.session = EditorSession.open(host.store, "darwin_op", "front_right")
    panel.update()
    assert not panel.h.x.visible and not panel.h.mode.visible and panel.trace is None
