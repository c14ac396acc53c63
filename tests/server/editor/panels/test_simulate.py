"""The Simulate tab on a walk-kick file (server.editor.panels.simulate, server.simulation),
in a real editor tab of the real designer reached by a websocket client, no browser: the play
is recorded and played back in the scene on the timeline; with Trials > 1 the table of runs,
and any run played back again with its row's figures; the video renderer takes the play."""

from __future__ import annotations

import shutil
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import msgspec
import numpy as np
import pytest
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import ClientConnection

from designer.kick.io import load_kick
from designer.kick.playable import check_playable
from designer.motion.trajectory import generate
from designer.sim.play import play
from designer.sim.render import frames
from designer.sim.world import scene_for
from server.app import Designer, start
from server.editor.session import EditorSession
from server.editor.tab import EditorTab

from ....conftest import KICKS, spy_calls, wait_for
from ....sim.test_render import gl_or_skip
from ...guard.test_viser_security import CAMERA, own_origin, ws


@pytest.fixture
def front_tab(tmp_path: Path) -> Iterator[EditorTab]:
    """An editor tab (a websocket client connected to the designer) on its default kick,
    front_right."""
    shutil.copytree(KICKS, tmp_path / "kicks")
    d: Designer = start(host="127.0.0.1", port=0, viser_port=0, kicks_dir=tmp_path / "kicks")
    try:
        with ws(d, own_origin(d)) as conn:
            conn.send(msgspec.msgpack.encode(CAMERA))
            # read what the tab sends (the scene on every redraw), as a page does: an unread
            # socket fills up and its close waits for the close timeout
            threading.Thread(target=_drain, args=(conn,), daemon=True).start()
            yield wait_for(lambda: next(iter(d.context.tabs.values()), None), "the tab")
    finally:
        d.stop()


@pytest.fixture
def tab(front_tab: EditorTab) -> EditorTab:
    """The tab of :func:`front_tab` on walk_front_right after simulating front_right."""
    t = front_tab
    with t.lock:
        t.simulate.start()  # the element-table kick, as before: a simulation
    _finish(t)
    o = t.simulate.outcome
    assert o is not None and o.play_approach_m is None and o.com is not None
    assert "**Simulation result**" in t.simulate.h.result.content
    with t.lock:
        t.replace_session(EditorSession.open(t.ctx.store, "darwin_op", "walk_front_right"))
    return t


def test_simulate_runs_the_validated_trajectory(
    front_tab: EditorTab, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Simulate with trials checks the kick once and generates no trajectory in the server's
    process: the nominal run starts from the one the tab's validation generated (the trials'
    worker processes make their own from the kick's text)."""
    t = front_tab
    with t.lock:
        t.session.preview()  # validated, as the page shows it before Simulate
    generated = spy_calls(monkeypatch, generate)
    checked = spy_calls(monkeypatch, check_playable)
    inputs: Any = t.simulate.h
    inputs.trials.value = 2
    with t.lock:
        t.simulate.start()
    _finish(t)
    o = t.simulate.outcome
    assert o is not None and len(o.trials) == 2, t.simulate.h.result.content
    assert (len(generated), len(checked)) == (0, 1)
    assert o.summary()["result"]["trials"]["trials"] == 2


def _drain(conn: ClientConnection) -> None:
    try:
        while True:
            conn.recv()
    except ConnectionClosed:
        pass


def _finish(tab: EditorTab) -> None:
    thread = tab.simulate.job.thread
    assert thread is not None
    thread.join(timeout=600)
    assert not tab.simulate.running()


def test_a_walk_kick_plays_back_on_the_timeline_with_its_runs(tab: EditorTab) -> None:
    sim = tab.simulate
    kick, robot = tab.session.kick, tab.session.robot
    assert kick.is_walk_kick
    inputs: Any = sim.h  # viser's number handles type their value's setter narrowly
    inputs.trials.value = 2
    inputs.seed.value = 3
    with tab.lock:
        sim.start()
    _finish(tab)
    o: Any = sim.outcome
    assert o is not None and o.play_approach_m == 0.5, sim.h.result.content
    # the nominal play, recorded: the same figures as play's
    assert o.result.to_json() == play(kick, robot, 0.5).to_json()
    assert "**Play**" in sim.h.result.content and "Aligned after" in sim.h.result.content
    assert "2 randomised plays" in sim.h.result.content
    # the simulated robot and ball on the timeline, from the play's first command
    assert sim.visible() and o.t is not None and o.qpos is not None and o.ball is not None
    assert o.qpos.shape == (len(o.t), robot.mj_model.nq)
    assert tab.timeline_end() == pytest.approx(float(o.t[-1]))
    with tab.lock:
        tab.show_time(0.0)
        start_ball = np.array(tab.view.sim_ball.position)
        tab.show_time(float(o.t[-1]))
        end_ball = np.array(tab.view.sim_ball.position)
    assert float(np.hypot(*(end_ball - start_ball)[:2])) == pytest.approx(
        o.result.distance_m, abs=0.02
    )
    assert o.com is None  # not on the kick preview's clock: no COM/ZMP over the plots
    # the table of runs and the picker
    assert "| trial 2 |" in sim.h.runs.content and "ball at" in sim.h.runs.content
    assert sim.h.play_run.visible and len(sim.h.run_pick.options) == 3
    assert not sim.h.render.disabled
    row = o.trials[1]
    with tab.lock:
        sim.play_back(1)
    _finish(tab)
    again: Any = sim.outcome
    assert again.shown == 1 and again.shown_result.to_json() == row.to_json(), sim.h.result.content
    assert "Played back: trial 2" in sim.h.result.content
    assert again.trials == o.trials and again.t is not None
    assert not np.array_equal(again.ball[-1], o.ball[-1])  # another run is shown


def test_the_video_renderer_takes_a_played_walk_kick() -> None:
    from designer.robot.platform import load_robot
    from designer.sim.play import play_run

    gl_or_skip()
    robot = load_robot("darwin_op")
    run = play_run(load_kick(KICKS / "darwin_op" / "walk_front_right.json"), robot, record=True)
    assert run.recording is not None
    pictures = list(frames(scene_for(robot), run.recording, (64, 48), fps=1.0))
    assert len(pictures) == int(run.recording.arrays["t"][-1]) + 1
    assert pictures[0].shape == (48, 64, 3) and pictures[0].std() > 0
