"""The timeline of one tab: the time slider, Play/Pause, the "now" line, the *Follow ball*
camera toggle, the *Collision shapes* toggle (the model's primitive geoms instead of the
robot's meshes) and the *Full lighting* toggle, and the playback thread that moves the time
at wall-clock speed (:data:`PLAY_FPS` frames a second at most; once the page reports the frames
it draws, each frame waits for the page to have drawn the one before, :data:`SHOWN_LABEL`).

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

from designer.kick.io import Kick

from .common import LOG, TIME_LABEL, add_markdown, assign, set_markdown
from .contract import TabApi
from .markdown import EMPTY, Markdown, join, md

PLAY_FPS = 30.0
JOIN_TIMEOUT_S = 5.0
"""How long a closing tab waits for its playback thread (one frame takes milliseconds)."""
SPEED_LABEL = "Speed"
LOOP_LABEL = "Loop"
SPEEDS = (0.1, 1.0)
"""The playback speed's range (× wall-clock time)."""
STEP_BUTTONS = ("◀ frame", "frame ▶")
"""The frame-stepping buttons: one sample back or on."""
BOUNDARY_LABEL = "Boundary drag"
"""The hidden text box the page's script writes a dragged element boundary into
(``element:duration``, s), which the server applies as that element's new duration."""
SHOWN_LABEL = "Frame shown"
"""The hidden text box the page's script writes each playback frame's number into once it has
drawn it (the now line carries it as ``data-kd-frame``): the playback sends its next frame
then, so the page never holds frames it has not drawn ahead of a Pause."""
REPORT_QUIET_MS = 100
"""The page reports no frame within this long (ms) of the user's own input (a click, a key):
viser's panel sends all its inputs' messages through one sender that keeps only the latest of
each 50 ms, so a report right after a click would take the click's place."""
FRAME_WAIT_S = 3.0
"""How long (s) a playback frame waits at most for the page to draw the one before (a page
without the script, or hidden: the playback goes on at this pace)."""
BLOCK_COLORS = ("#e7f0ff", "#fff1e0")
SELECTED_BLOCK = "#9ec5ff"
FOLLOW_LABEL = "Follow ball"

BLOCKS_SCRIPT = f"""<script>(() => {{
  const field = label => document.evaluate(
    "//label[normalize-space()='" + label + "']/following::input[1]",
    document, null, XPathResult.FIRST_ORDERED_NODE_TYPE, null).singleNodeValue;
  const type = (box, value) => {{
    const set = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    const put = text => {{
      set.call(box, text);
      box.dispatchEvent(new Event("input", {{bubbles: true}}));
    }};
    if (box.value === value) put("");  // the same text again (a drag repeated): React sends
    put(value);  // only a change
  }};
  setInterval(() => {{  // the boundary and frame boxes are the script's, not the user's: hidden
    for (const name of ["{BOUNDARY_LABEL}", "{SHOWN_LABEL}"]) {{
      const label = document.evaluate("//label[normalize-space()='" + name + "']",
        document, null, XPathResult.FIRST_ORDERED_NODE_TYPE, null).singleNodeValue;
      let row = field(name);
      while (row && label && !row.contains(label)) row = row.parentElement;
      if (row && row.style.display !== "none") row.style.display = "none";
    }}
  }}, 250);
  // viser's panel sends every input's messages through one sender that keeps only the latest
  // message of each 50 ms: a report typed just after a click would take the click's place.
  // So no report goes out within QUIET_MS of the user's own input.
  const QUIET_MS = {REPORT_QUIET_MS};
  let quietUntil = 0, shown = null;
  for (const kind of ["pointerdown", "pointerup", "keydown", "keyup", "input", "wheel"])
    addEventListener(kind, e => {{
      if (e.isTrusted) quietUntil = performance.now() + QUIET_MS;
    }}, true);
  const report = frame => {{
    if (frame !== shown) return;  // a newer frame is shown: it is reported instead
    const wait = quietUntil - performance.now();
    if (wait > 0) return void setTimeout(() => report(frame), wait);
    const box = field("{SHOWN_LABEL}");
    if (box) type(box, frame);
  }};
  new MutationObserver(() => {{
    const now = document.querySelector("[data-kd-frame]");
    const frame = now && now.dataset.kdFrame;
    if (!frame || frame === shown) return;
    shown = frame;
    setTimeout(() => report(frame), 0);  // after the task that applies (and draws) it
  }}).observe(document.documentElement,  // React may re-render the line or patch its number
    {{subtree: true, childList: true, attributes: true, attributeFilter: ["data-kd-frame"]}});
  let drag = null;  // [element, its block, the bar's width px, the kick's duration s, x0]
  addEventListener("mousedown", e => {{
    const b = e.target.closest && e.target.closest("[data-kd-element]");
    if (!b) return;
    const r = b.getBoundingClientRect();
    if (r.right - e.clientX > 6) return;  // only the block's right edge: its end
    const bar = b.parentElement.getBoundingClientRect();
    drag = [b.dataset.kdElement, b, bar.width, parseFloat(b.parentElement.dataset.kdDuration),
            e.clientX, parseFloat(b.dataset.kdDuration)];
    e.preventDefault(); e.stopPropagation();
  }}, true);
  addEventListener("mouseup", e => {{
    if (!drag) return;
    const [i, b, width, total, x0, d0] = drag;
    drag = null;
    const d = Math.max(0.01, d0 + (e.clientX - x0) / width * total);
    const box = field("{BOUNDARY_LABEL}");
    if (box && Math.abs(e.clientX - x0) > 2) type(box, i + ":" + d.toFixed(3));
    e.preventDefault(); e.stopPropagation();
  }}, true);
  addEventListener("click", e => {{
    const b = e.target.closest && e.target.closest("[data-kd-element]");
    if (!b) return;
    const i = b.dataset.kdElement;
    const row = Array.from(document.querySelectorAll("button"))
      .find(x => new RegExp("^[▶•]*\\s*" + i + " · ").test(x.textContent.trim()));
    if (row) row.click();
  }});
}})();</script>"""
"""Added to viser's page: a click on an element's block of the timeline selects it (as a click
on its row), dragging a block's right edge changes its duration (written into
:data:`BOUNDARY_LABEL`'s box, which the script hides), and each playback frame drawn is
reported (:data:`SHOWN_LABEL`'s box, hidden too)."""


def element_blocks(kick: Kick, selected: int) -> Markdown:
    """The timeline's element blocks: one per element, its width its share of the kick's
    duration, its number and label on it, the selected one highlighted."""
    total = max(kick.duration, 1e-9)
    spans = [
        md(
            '<span data-kd-element="{}" data-kd-duration="{}" title="{} {}" style="display:'
            "inline-block;box-sizing:border-box;width:{:.3f}%;overflow:hidden;white-space:nowrap;"
            "font-size:11px;padding:2px 3px;border:1px solid #888;border-right:4px solid #555;"
            'cursor:pointer;background:{}">{} {}</span>',
            i,
            e.duration,
            i,
            e.label,
            100.0 * e.duration / total,
            Markdown(SELECTED_BLOCK if i == selected else BLOCK_COLORS[i % 2]),
            i,
            e.label,
        )
        for i, e in enumerate(kick.elements)
    ]
    if not spans:
        return EMPTY
    head = md('<span data-kd-duration="{}" style="display:flex">', total)
    return join("", [head, *spans, Markdown("</span>")])


COLLISION_LABEL = "Collision shapes"
LIGHTING_LABEL = "Full lighting"


@dataclass(frozen=True)
class TimelineHandles:
    scrubber: viser.GuiSliderHandle[float]
    play: viser.GuiButtonHandle
    blocks: viser.GuiMarkdownHandle
    boundary: viser.GuiTextHandle
    shown: viser.GuiTextHandle
    step: viser.GuiButtonGroupHandle
    speed: viser.GuiSliderHandle[float]
    loop: viser.GuiCheckboxHandle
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
        self.frame = 0  # the last playback frame sent (the now line carries its number)
        self._drawn = threading.Event()  # set once the page has drawn frame `frame`
        self.paced = False  # the page reports the frames it draws: each waits for the last
        self.unreported = 0  # frames sent on after FRAME_WAIT_S with no report of the last
        gui = tab.client.gui
        with gui.add_folder("Timeline"):
            self.h = TimelineHandles(
                scrubber=gui.add_slider(TIME_LABEL, min=0.0, max=1.0, step=0.01, initial_value=0.0),
                blocks=add_markdown(gui),
                boundary=gui.add_text(BOUNDARY_LABEL, initial_value=""),
                shown=gui.add_text(SHOWN_LABEL, initial_value=""),
                play=gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY),
                step=gui.add_button_group("Step", STEP_BUTTONS),
                speed=gui.add_slider(
                    SPEED_LABEL, min=SPEEDS[0], max=SPEEDS[1], step=0.05, initial_value=1.0
                ),
                loop=gui.add_checkbox(
                    LOOP_LABEL, initial_value=False, hint="Play again from the start at the end."
                ),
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
        self.h.step.on_click(tab.guard(self._on_step))
        self.h.boundary.on_update(tab.guard(self._on_boundary))
        self.h.shown.on_update(self._on_shown)  # not under the tab's lock: a playback waits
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
        assign(self.h.scrubber, max=max(end, 0.01), step=1.0 / rate)
        self.t = min(self.t, end)

    def show(self, t: float, text: Markdown) -> None:
        """Put the slider at ``t`` and the "now" line to ``text`` (with the playback frame's
        number, for the page to report it drawn)."""
        self.h.scrubber.value = round(t, 4)
        set_markdown(self.h.now, md('{}<span data-kd-frame="{}"></span>', text, self.frame))

    def _on_shown(self, event: Any) -> None:
        """The page drew playback frame ``value``: the next may be sent."""
        if event.client is None:
            return
        self.paced = True  # the page reports what it draws: wait for it from now on
        value = str(self.h.shown.value)
        if value.isdigit() and int(value) >= self.frame:
            self._drawn.set()

    def _on_scrub(self, event: Any) -> None:
        if event.client is None:
            return
        self.t = float(event.target.value)
        with self.tab.client.atomic():
            self.tab.show_time(self.t)
            self.tab.time_moved()

    def show_blocks(self, kick: Kick, selected: int) -> None:
        """The element blocks of ``kick`` (none for a walk-kick's steps)."""
        set_markdown(self.h.blocks, element_blocks(kick, selected))

    def _on_boundary(self, event: Any) -> None:
        """A dragged block edge (``element:duration``): that element's new duration."""
        if event.client is None or not self.h.boundary.value:
            return
        text = str(self.h.boundary.value)
        self.h.boundary.value = ""
        element, _, duration = text.partition(":")
        if not element.isdigit():
            self.tab.say(f"{BOUNDARY_LABEL}: {text!r} is not element:duration", error=True)
            return
        self.tab.session.set_field(int(element), "duration", duration)
        self.tab.select(int(element))

    def _on_step(self, event: Any) -> None:
        self.step(-1 if event.target.value == STEP_BUTTONS[0] else 1)

    def step(self, frames: int) -> None:
        """Pause and move the time ``frames`` samples (one sample: the slider's step)."""
        if self.playing:
            self.pause()
        step = float(self.h.scrubber.step)
        k = round(self.t / step) + frames
        self.t = min(max(k * step, 0.0), float(self.h.scrubber.max))
        with self.tab.client.atomic():
            self.tab.show_time(self.t)
            self.tab.time_moved()

    def move_to(self, t: float) -> None:
        """Move the time to ``t`` (s, within the timeline) and show it (a click on a plot)."""
        self.t = min(max(float(t), 0.0), float(self.h.scrubber.max))
        with self.tab.client.atomic():
            self.tab.show_time(self.t)
            self.tab.time_moved()

    @property
    def speed(self) -> float:
        """The playback speed (× wall-clock), within :data:`SPEEDS`."""
        return min(max(float(self.h.speed.value), SPEEDS[0]), SPEEDS[1])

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
        time.sleep(1.0 / PLAY_FPS)  # Play's button goes to the page alone, ahead of a frame
        while True:
            with tab.lock:
                if not self._current(generation):
                    return
                t = start_t + (time.monotonic() - start_wall) * self.speed
                if t >= duration and bool(self.h.loop.value):
                    start_t, start_wall, t = 0.0, time.monotonic(), 0.0  # again from the start
                self.t = t = min(t, duration)
                self.frame += 1
                self._drawn.clear()
                sent = time.monotonic()
                with tab.client.atomic():
                    tab.show_time(t)
                    tab.time_moved()
                if t >= duration:
                    self.playing = False
                    self._set_button(False)
                    return
            if self.paced and not self._drawn.wait(FRAME_WAIT_S):
                self.unreported += 1
            time.sleep(max(0.0, sent + 1.0 / PLAY_FPS - time.monotonic()))
