"""The timeline of one tab: the time slider, Play/Pause, the "now" line, the *Follow ball*
camera toggle, the *Collision shapes* toggle (the model's primitive geoms instead of the
robot's meshes) and the *Full lighting* toggle, and the playback thread that moves the time
at wall-clock speed (:data:`PLAY_FPS` frames a second).

One playback loop runs at a time: each Play starts a new *generation* and a new thread, which
first joins the thread of the generation before it (a loop ends as soon as its generation is
no longer the player's; joined outside the tab's lock, which the old loop may be waiting for).
A frame that fails stops the playback, is logged and said in the header, never swallowed."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass
from typing import Any

import viser

from .common import LOG, TIME_LABEL, add_markdown, set_markdown
from .contract import TabApi
from .markdown import Markdown

PLAY_FPS = 30.0
JOIN_TIMEOUT_S = 5.0
"""How long a closing tab waits for its playback thread (one frame takes milliseconds)."""
FOLLOW_LABEL = "Follow ball"
COLLISION_LABEL = "Collision shapes"
LIGHTING_LABEL = "Full lighting"


@dataclass(frozen=True)
class TimelineHandles:
    scrubber: viser.GuiSliderHandle[float]
    play: viser.GuiButtonHandle
    now: viser.GuiMarkdownHandle
    follow: viser.GuiCheckboxHandle
    collision: viser.GuiCheckboxHandle
    lighting: viser.GuiCheckboxHandle


class Player:
    """The tab's time ``t`` (s, 0 at the kick command) and its playback."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.t = 0.0
        self.playing = False
        self.generation = 0
        """Bumped by every Play, Pause and stop: a loop of an older generation ends."""
        self._thread: threading.Thread | None = None
        gui = tab.client.gui
        with gui.add_folder("Timeline"):
            self.h = TimelineHandles(
                scrubber=gui.add_slider(TIME_LABEL, min=0.0, max=1.0, step=0.01, initial_value=0.0),
                play=gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY),
                now=add_markdown(gui),
                follow=gui.add_checkbox(
                    FOLLOW_LABEL,
                    initial_value=False,
                    hint="Keep the simulated ball in view: the camera moves with it as the "
                    "simulated kick plays, keeping your zoom and orbit around it. Unticked, "
                    "the camera goes back to the view from before.",
                ),
                collision=gui.add_checkbox(
                    COLLISION_LABEL,
                    initial_value=False,
                    hint="Draw the model's primitive geoms (the shapes MuJoCo collides, and its "
                    "simple visuals) instead of the robot's meshes. On and greyed out for a robot "
                    "without licensed meshes here.",
                ),
                lighting=gui.add_checkbox(
                    LIGHTING_LABEL,
                    initial_value=tab.ctx.full_lighting,
                    hint="Shadows and the environment's light and reflections. Turn it off on a "
                    "machine without a GPU: drawn in software, it costs most of each frame.",
                ),
            )
        self.h.scrubber.on_update(tab.guard(self._on_scrub))
        self.h.play.on_click(tab.guard(lambda _: self.toggle()))
        self.h.follow.on_update(tab.guard(self._on_follow))
        self.h.collision.on_update(tab.guard(self._on_collision))
        self.h.lighting.on_update(tab.guard(self._on_lighting))
        if not tab.ctx.full_lighting:
            tab.view.set_lighting(False)
        self.robot_changed()

    def robot_changed(self) -> None:
        """The *Collision shapes* toggle for the tab's robot: off and enabled when the robot is
        drawn with meshes; on and disabled when its primitives are all there is to draw."""
        view = self.tab.view
        c = self.h.collision
        c.disabled = not view.has_meshes
        c.value = view.collision_shown or not view.has_meshes

    def _on_collision(self, event: Any) -> None:
        if event.client is None:
            return
        self.tab.view.show_collision(bool(self.h.collision.value))

    def _on_lighting(self, event: Any) -> None:
        if event.client is None:
            return
        self.tab.view.set_lighting(bool(self.h.lighting.value))

    @property
    def following(self) -> bool:
        """True when the camera follows the simulated ball."""
        return bool(self.h.follow.value)

    def _on_follow(self, event: Any) -> None:
        if event.client is None:
            return
        if self.following:
            self.tab.view.unfollow()  # from the camera's view now
            self.tab.show_time(self.t)  # onto the ball now, not at the next frame
        else:
            self.tab.view.restore_view()  # back to the view from before Follow ball

    def set_range(self, end: float, rate: float) -> None:
        """The slider's range, 0…``end`` s, in steps of one sample at ``rate`` Hz."""
        self.h.scrubber.max = max(end, 0.01)
        self.h.scrubber.step = 1.0 / rate
        self.t = min(self.t, end)

    def show(self, t: float, text: Markdown) -> None:
        """Put the slider at ``t`` and the "now" line to ``text``."""
        self.h.scrubber.value = round(t, 4)
        set_markdown(self.h.now, text)

    def _on_scrub(self, event: Any) -> None:
        if event.client is None:
            return
        self.t = float(event.target.value)
        with self.tab.client.atomic():
            self.tab.show_time(self.t)
            self.tab.time_moved()

    def _set_button(self, playing: bool) -> None:
        self.h.play.label = "Pause" if playing else "Play"
        self.h.play.icon = viser.Icon.PLAYER_PAUSE if playing else viser.Icon.PLAYER_PLAY

    def toggle(self) -> None:
        """Play from the current time (from 0 when at the end), or pause."""
        if self.playing:
            self.pause()
            return
        self.playing = True
        self.generation += 1
        self._set_button(True)
        self._thread = threading.Thread(
            target=self._loop,
            args=(self.generation, self._thread),
            name=f"player-{self.tab.client.client_id}-{self.generation}",
            daemon=True,
        )
        self._thread.start()

    def pause(self) -> None:
        """Stop the playback where it is (its loop ends at its next frame)."""
        self.playing = False
        self.generation += 1
        self._set_button(False)

    @property
    def thread(self) -> threading.Thread | None:
        """The thread of the latest Play (None before the first)."""
        return self._thread

    def stop(self) -> None:
        """End the playback for good (the tab closes; called outside the tab's lock): its loop
        ends and is joined."""
        with self.tab.lock:
            self.playing = False
            self.generation += 1
            thread = self._thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(JOIN_TIMEOUT_S)

    def _current(self, generation: int) -> bool:
        return generation == self.generation and not self.tab.closed.is_set()

    def _loop(self, generation: int, before: threading.Thread | None) -> None:
        """The playback thread of ``generation``: :meth:`_play`, its failure logged and said."""
        try:
            self._play(generation, before)
        except Exception as exc:  # shown and logged; the tab goes on, paused
            LOG.exception("playback stopped at t = %.3f s", self.t)
            with self.tab.lock:
                if self._current(generation):
                    self.pause()
                    self.tab.say(
                        f"playback stopped at t = {self.t:.2f} s: {type(exc).__name__}"
                        " (in the server's log)",
                        error=True,
                    )

    def _play(self, generation: int, before: threading.Thread | None) -> None:
        """After ``before`` (the previous loop's thread) has ended, move the time at wall-clock
        speed until the timeline's end or until ``generation`` is no longer the player's."""
        if before is not None:
            before.join()  # its generation is over: it ends at its next frame
        tab = self.tab
        start_wall = time.monotonic()
        with tab.lock:
            if not self._current(generation):
                return
            duration = tab.timeline_end()
            start_t = 0.0 if self.t >= duration - 1e-6 else self.t
        while True:
            t = start_t + (time.monotonic() - start_wall)
            with tab.lock:
                if not self._current(generation):
                    return
                self.t = t = min(t, duration)
                with tab.client.atomic():
                    tab.show_time(t)
                    tab.time_moved()
                if t >= duration:
                    self.playing = False
                    self._set_button(False)
                    return
            time.sleep(1.0 / PLAY_FPS)
