"""The timeline's playback (server.editor.player) in a real editor tab (a websocket client of
the designer, no browser): one loop at a time, however fast Play and Pause follow each other,
and a frame that fails is said and logged, never swallowed."""

from __future__ import annotations

import logging
import threading

import pytest

from server.editor.tab import EditorTab

from ...conftest import wait_for
from .panels.test_simulate import front_tab as front_tab


@pytest.fixture
def tab(front_tab: EditorTab) -> EditorTab:
    """An editor tab on the default kick (front_right): the Simulate panel tests' tab."""
    return front_tab


def _players(tab: EditorTab) -> list[threading.Thread]:
    """The live playback threads of ``tab`` (another test's tab may still be ending its own)."""
    prefix = f"player-{tab.client.client_id}-"
    return [t for t in threading.enumerate() if t.name.startswith(prefix) and t.is_alive()]


def test_pause_then_play_at_once_leaves_one_loop(tab: EditorTab) -> None:
    player = tab.player
    with tab.lock:
        player.toggle()  # play
    first = player.thread
    assert first is not None
    wait_for(lambda: player.t > 0.05, "the first playback moving")
    with tab.lock:  # pause and play again while the first loop sleeps between frames
        player.toggle()
        player.toggle()
        assert player.playing and player.generation == 3
    second = player.thread
    assert second is not None and second is not first
    with tab.lock:
        t = player.t
    wait_for(lambda: player.t > t + 0.05, "the second playback moving")
    assert not first.is_alive()  # joined: its generation is over
    assert _players(tab) == [second]
    with tab.lock:
        player.toggle()  # pause
    second.join(timeout=5)
    assert not second.is_alive() and not player.playing


def test_closing_the_tab_joins_its_playback(tab: EditorTab) -> None:
    with tab.lock:
        tab.player.toggle()
    thread = tab.player.thread
    assert thread is not None
    wait_for(lambda: tab.player.t > 0.0, "the playback moving")
    tab.player.stop()
    assert not thread.is_alive() and not tab.player.playing


def test_a_failing_frame_is_said_and_logged(
    tab: EditorTab, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    def broken(t: float) -> None:
        raise ValueError(f"no frame at {t:.2f} s")

    monkeypatch.setattr(tab, "show_time", broken)
    with caplog.at_level(logging.ERROR, logger="kick_designer.editor"), tab.lock:
        tab.player.toggle()
    thread = tab.player.thread
    assert thread is not None
    thread.join(timeout=10)
    assert not tab.player.playing and tab.player.h.play.label == "Play"
    assert "playback stopped at t = " in tab.last_message and "ValueError" in tab.last_message
    logged = [r.exc_text or "" for r in caplog.records if "playback stopped" in r.getMessage()]
    assert logged and "ValueError: no frame at" in logged[0]  # with its traceback
