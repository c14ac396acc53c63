"""The Live tab: the tab's robot walks in MuJoCo in real time on the server, drawn in its scene.

Each browser tab runs its own :class:`designer.sim.live_walk.LiveWalk` in a background thread that
holds one of the server's compute slots (:class:`server.jobs.JobLimiter`, shared with the API
and the other tabs) while it runs: Start is refused with a message when none is free, and
Pause, a robot change and the tab's disconnection stop the thread and give the slot back.
The thread steps the simulation by the wall-clock time since its last frame (so it runs at real
time while the machine keeps up; it skips time rather than lag behind) and redraws the robot,
ball, COM, measured ZMP (centre of pressure) and support polygon in one ``client.atomic()``
batch at ``FRAME_HZ``.

Drive: the vx, vy, vyaw sliders (within the platform's [walk] limits) or the keys (the page's
:data:`LIVE_KEYS_SCRIPT` clicks the W/A/S/D/Q/E/X buttons while the Live tab is shown: W/S
forward/back, A/D left/right, Q/E turn left/right, each press a quarter of the limit; X stops).
Clicking the ground places the ball there. *Follow robot* (on by default) moves the camera
with the robot's torso, keeping the view it had when the walk started; starting the walk hides
the editor's gizmos (an editor refresh shows them again).
The kick picker lists every kick file of the robot in the library that ``play`` plays, with
its type (``stationary``; ``walk-kick, front`` / ``side``:
format 2 with its step sequence; ``preview``; left and right, whatever the store holds; read
again at each Start and robot change), and *Kick the ball* plays the one picked at the ball
where it lies with the approach controller ``play`` uses
(:func:`designer.controllers.approach.approach_for`, :meth:`designer.sim.live_walk.LiveWalk.kick`):
the robot walks to the ball and aligns; a walk-kick kicks inside the walk, a stationary kick
stops the walk, settles, kicks and walks on, a preview kick is the hybrid controller's; then the
robot walks on at the command. Each kick's result (ball distance and direction, ``play``'s
alignment, start and total times, or why nothing was kicked) is listed as the ball comes to
rest; a request while a kick is under way is refused with a message. The rolling plots show
the last ``PLOT_SECONDS`` of the COM and the measured ZMP (centre
of pressure) against the support polygon's bounds, relative to the torso (x forward, y left, m),
updated ``PLOT_HZ`` times a second. Only platforms with a walk (darwin_op, op3) can go live;
others get a message.
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import viser
from viser import uplot

from designer.controllers.approach import STATIONARY_TOLERANCE
from designer.errors import KickDesignerError
from designer.kick.io import Kick
from designer.sim.live_walk import LiveState, LiveWalk, has_walk, kick_kind
from designer.sim.play import check_play_kick

from ..store import StoreError
from .common import LOG, TYPING_JS, add_markdown, set_markdown
from .contract import TabApi
from .markdown import EMPTY, Markdown, join, md
from .scene import POLYGON_SEGMENTS, closed_loop

FRAME_HZ = 30.0
"""Scene updates a second while live."""
KEY_FRACTION = 0.25
"""One key press changes its velocity by this fraction of the platform's limit."""
KEYS = ("W", "A", "S", "D", "Q", "E", "X")
FOLLOW_LABEL = "Follow robot"
SLIDER_STEPS = (0.005, 0.005, 0.01)
"""The vx (m/s), vy (m/s) and vyaw (rad/s) sliders' steps."""


def slider_range(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sliders' (lowest, highest) values: the velocity limits ``lo``, ``hi`` (vx, vy m/s,
    vyaw rad/s) rounded inward to the sliders' steps (:data:`SLIDER_STEPS`), so that every
    value a slider shows and sends is on its step grid and within the limits (darwin_op's
    22.9183° a step gives 1.599999 rad/s: the slider ends at 1.59)."""
    steps = np.asarray(SLIDER_STEPS)
    low = np.ceil(np.asarray(lo, dtype=float) / steps - 1e-9) * steps
    high = np.floor(np.asarray(hi, dtype=float) / steps + 1e-9) * steps
    return np.round(low, 6), np.round(high, 6)


MAX_KICKS_SHOWN = 8
PLOT_SECONDS = 5.0
"""The rolling plots show this much of the latest simulated time, s."""
PLOT_HZ = 4.0
"""Rolling plot updates a second (each sends the plotted window)."""
NO_KICKS = "(no playable kick files)"

LIVE_KEYS_SCRIPT = (
    """<script>(() => {
  """
    + TYPING_JS
    + """
  addEventListener("keydown", e => {
    if (typing(e.target) || e.altKey || e.metaKey || e.ctrlKey) return;
    const k = e.key.toUpperCase();
    if (!"WASDQEX".includes(k) || k.length !== 1) return;
    const b = Array.from(document.querySelectorAll("button"))
      .find(b => b.textContent.trim() === k && !b.disabled && b.offsetParent !== null);
    if (!b) return;
    b.click();
    e.preventDefault(); e.stopImmediatePropagation();
  }, true);
})();</script>"""
)
"""Added to viser's page: while the Live tab is shown (its W/A/S/D/Q/E/X buttons are on the
page), those keys click them instead of moving viser's camera; elsewhere the camera keeps
them."""


@dataclass(frozen=True)
class LiveHandles:
    status: viser.GuiMarkdownHandle
    start: viser.GuiButtonHandle
    pause: viser.GuiButtonHandle
    reset: viser.GuiButtonHandle
    vx: viser.GuiSliderHandle[float]
    vy: viser.GuiSliderHandle[float]
    vyaw: viser.GuiSliderHandle[float]
    keys: viser.GuiButtonGroupHandle
    kick_file: viser.GuiDropdownHandle[str]
    kick: viser.GuiButtonHandle
    follow: viser.GuiCheckboxHandle
    readout: viser.GuiMarkdownHandle
    kicks: viser.GuiMarkdownHandle
    plot_x: viser.GuiUplotHandle
    plot_y: viser.GuiUplotHandle


def _rolling_plot(gui: viser.GuiApi, axis: str, direction: str) -> viser.GuiUplotHandle:
    series: tuple[uplot.Series, ...] = (
        {"label": "t (s)"},
        {"label": f"COM {axis}", "stroke": "#d0309f", "width": 2},
        {"label": f"ZMP {axis}", "stroke": "#20a050", "width": 2},
        {"label": f"support {axis} min", "stroke": "#888888", "width": 1, "dash": (6.0, 4.0)},
        {"label": f"support {axis} max", "stroke": "#888888", "width": 1, "dash": (6.0, 4.0)},
    )
    return gui.add_uplot(
        tuple(np.zeros(2) for _ in range(5)),
        series,
        title=f"Live COM and ZMP, {axis} (m, from the torso) — {direction}",
        scales={"x": {"time": False, "auto": True}},
        axes=({"label": "t (s)"}, {"label": "m"}),
        aspect=2.0,
    )


def torso_frame(s: LiveState) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The COM (2,), the measured ZMP (2,; NaN when no foot bears weight) and the support
    polygon's bounds (4: x min, x max, y min, y max; NaN when no foot is down) of ``s``
    relative to the torso (x forward along its heading, y left), m."""
    c, si = math.cos(s.torso[2]), math.sin(s.torso[2])
    rot = np.array([[c, si], [-si, c]])  # world → torso heading
    origin = np.array(s.torso[:2])
    com = rot @ (np.asarray(s.com[:2]) - origin)
    zmp = rot @ (np.asarray(s.zmp) - origin) if np.isfinite(s.zmp).all() else np.full(2, np.nan)
    if len(s.support):
        pts = (np.asarray(s.support) - origin) @ rot.T
        bounds = np.array([pts[:, 0].min(), pts[:, 0].max(), pts[:, 1].min(), pts[:, 1].max()])
    else:
        bounds = np.full(4, np.nan)
    return com, zmp, bounds


class LivePanel:
    """The Live tab of one browser tab: its simulation, thread and compute slot."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.sim: LiveWalk | None = None
        self.lock = threading.Lock()  # the simulation: the thread and the callbacks
        self.running = threading.Event()
        self.thread: threading.Thread | None = None
        self.results: list[Markdown] = []
        self._last_kick: Any = None
        self.frames = 0
        self.sim_seconds = 0.0
        self.wall_seconds = 0.0
        self.compute_seconds = 0.0
        gui = tab.client.gui
        lo, hi = self._limits()
        self.h = LiveHandles(
            status=add_markdown(gui),
            start=gui.add_button("Start live", icon=viser.Icon.PLAYER_PLAY),
            pause=gui.add_button("Pause live", icon=viser.Icon.PLAYER_PAUSE, disabled=True),
            reset=gui.add_button("Reset live", icon=viser.Icon.REFRESH),
            vx=gui.add_slider(
                "vx (m/s)", min=lo[0], max=hi[0], step=SLIDER_STEPS[0], initial_value=0.0
            ),
            vy=gui.add_slider(
                "vy (m/s)", min=lo[1], max=hi[1], step=SLIDER_STEPS[1], initial_value=0.0
            ),
            vyaw=gui.add_slider(
                "vyaw (rad/s)", min=lo[2], max=hi[2], step=SLIDER_STEPS[2], initial_value=0.0
            ),
            keys=gui.add_button_group("Keys", KEYS),
            kick_file=gui.add_dropdown("Kick", (NO_KICKS,), initial_value=NO_KICKS),
            kick=gui.add_button("Kick the ball", icon=viser.Icon.BALL_FOOTBALL),
            follow=gui.add_checkbox(
                FOLLOW_LABEL,
                initial_value=True,
                hint="The camera keeps the walking robot in view, from the view it had when the "
                "walk started. Turn it off to move the camera freely.",
            ),
            readout=add_markdown(gui),
            kicks=add_markdown(gui),
            plot_x=_rolling_plot(gui, "x", "forward"),
            plot_y=_rolling_plot(gui, "y", "left"),
        )
        h = self.h
        h.start.on_click(tab.guard(lambda _: self.start()))
        h.pause.on_click(tab.guard(lambda _: self.pause()))
        h.reset.on_click(tab.guard(lambda _: self.reset()))
        for s in (h.vx, h.vy, h.vyaw):
            s.on_update(tab.guard(self._on_slider))
        h.keys.on_click(tab.guard(lambda e: self.key(str(e.target.value))))
        h.kick.on_click(tab.guard(lambda _: self.kick(str(self.h.kick_file.value))))
        h.follow.on_update(tab.guard(lambda _: self.tab.view.unfollow()))
        self._trace: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]] = []
        """(t, COM, ZMP, support bounds) per frame, torso frame (:func:`torso_frame`)."""
        self._last_plot = -math.inf
        self._labels: dict[str, str] = {}
        """The picker's labels (``name (type)``) → kick names."""
        self.refresh_kicks()
        self._show_status()

    # ------------------------------------------------------------------ helpers

    def _limits(self) -> tuple[np.ndarray, np.ndarray]:
        """The sliders' ranges (:func:`slider_range` of the robot's walk velocity limits)."""
        robot = self.tab.session.robot
        if not has_walk(robot):
            return np.array([-0.1, -0.1, -0.5]), np.array([0.1, 0.1, 0.5])
        return slider_range(*robot.spec.walk.velocity_limits)

    def _show_status(self, extra: Markdown = EMPTY) -> None:
        robot = self.tab.session.robot
        if not has_walk(robot):
            text = md(
                "**{} has no walk** (its [walk] has no velocity limits): only darwin_op and op3 "
                "walk live.",
                robot.id,
            )
        elif self.running.is_set():
            text = md(
                "**live**: walking in MuJoCo in real time; click the ground to place the ball."
            )
        elif self.sim is not None:
            text = md("**paused**")
        else:
            text = md("Start walks the robot in MuJoCo in real time (one compute slot).")
        set_markdown(self.h.status, md("{}\n\n{}", text, extra) if extra else text)

    def library_kicks(self) -> dict[str, Kick]:
        """The robot's kick files in the store that ``play`` plays (``stationary``,
        ``walk_kick`` with its step sequence, ``preview``), by name; files the store cannot
        read are left out."""
        store = self.tab.ctx.store
        robot = self.tab.session.robot
        out: dict[str, Kick] = {}
        for name in store.names(robot.id):
            try:
                kick = store.get(robot.id, name).kick
                check_play_kick(kick, robot)
            except (StoreError, KickDesignerError):
                continue
            out[name] = kick
        return out

    def refresh_kicks(self) -> None:
        """The kick picker lists the library's playable kick files for the robot, each as
        ``name (type)`` (the one picked kept when it is still there, else the first right-foot
        front walk-kick, else the first)."""
        self._labels = {kick_label(k): n for n, k in self.library_kicks().items()}
        names = tuple(self._labels) or (NO_KICKS,)
        picked = self.h.kick_file.value
        if tuple(self.h.kick_file.options) != names:
            self.h.kick_file.options = names
        if picked not in names:
            front = [n for n in names if n.startswith("walk_front_right")]
            picked = front[0] if front else names[0]
        self.h.kick_file.value = picked

    def _ensure_sim(self) -> LiveWalk:
        robot = self.tab.session.robot
        if self.sim is None or self.sim.robot is not robot:
            self.sim = LiveWalk(robot)
            self._last_kick = None
        return self.sim

    # ------------------------------------------------------------------ actions

    def start(self) -> None:
        """Start (or resume) the live walk in its thread, within one compute slot."""
        if self.running.is_set():
            return
        robot = self.tab.session.robot
        if not has_walk(robot):
            self._show_status()
            self.tab.say(f"{robot.id} has no walk: only darwin_op and op3 walk live", error=True)
            return
        self.refresh_kicks()
        jobs = self.tab.ctx.jobs
        if not jobs.try_acquire():
            msg = (
                f"the server is busy: {jobs.slots} of {jobs.slots} compute job(s) are running;"
                " the live walk was not started, try again when one ends"
            )
            self._show_status(md("{}", msg))
            self.tab.say(msg, error=True)
            return
        try:
            with self.lock:
                self._ensure_sim()
                self._set_command()
            self.running.set()
            self.thread = threading.Thread(target=self._run, name="live-walk", daemon=True)
            self.thread.start()
        except BaseException:
            self.running.clear()
            jobs.release()
            raise
        self.tab.client.scene.on_click()(self._on_ground_click)
        view = self.tab.view
        view.unfollow()  # Follow robot keeps the camera's view as it is now
        view.hide_gizmos()  # the editor's element poses: nothing the live robot follows
        self.h.start.disabled = True
        self.h.pause.disabled = False
        self._show_status()

    def pause(self) -> None:
        """Stop the thread (the simulation is kept: Start resumes it) and free the slot."""
        self._stop_thread()
        self.h.start.disabled = False
        self.h.pause.disabled = True
        self._show_status()

    def _stop_thread(self) -> None:
        if not self.running.is_set():
            return
        self.running.clear()
        thread = self.thread
        if thread is not None and thread is not threading.current_thread():
            thread.join(timeout=5.0)
        self.thread = None
        with contextlib.suppress(Exception):  # the client may be gone (disconnect)
            self.tab.client.scene.remove_click_callback()

    def reset(self) -> None:
        """The robot back at its stance, the ball parked, the command zero."""
        with self.lock:
            self._ensure_sim().reset()
            self._last_kick = None
            self.results.clear()
            for s in (self.h.vx, self.h.vy, self.h.vyaw):
                s.value = 0.0
            state = self._ensure_sim().state()
        set_markdown(self.h.kicks, EMPTY)
        self._trace.clear()
        self._draw(state)

    def close(self) -> None:
        """The tab closed: stop the thread, free the slot."""
        self._stop_thread()

    def robot_changed(self) -> None:
        """Another robot was opened: the live walk stops and is dropped; the sliders follow
        the new robot's limits."""
        self.pause()
        with self.lock:
            self.sim = None
        lo, hi = self._limits()
        for k, s in enumerate((self.h.vx, self.h.vy, self.h.vyaw)):
            s.value = 0.0
            s.min, s.max = float(lo[k]), float(hi[k])
        self._trace.clear()
        self.refresh_kicks()
        self._show_status()

    def _on_slider(self, event: Any) -> None:
        if event.client is None:
            return
        with self.lock:
            if self.sim is not None:
                self._set_command()

    def _set_command(self) -> None:
        assert self.sim is not None
        self.sim.set_command(
            float(self.h.vx.value), float(self.h.vy.value), float(self.h.vyaw.value)
        )

    def key(self, key: str) -> None:
        """One key press: W/S vx ±, A/D vy ±, Q/E vyaw ± (a quarter of the limit), X stop."""
        lo, hi = self._limits()
        step = KEY_FRACTION * np.maximum(hi, -lo)
        moves = {"W": (0, 1), "S": (0, -1), "A": (1, 1), "D": (1, -1), "Q": (2, 1), "E": (2, -1)}
        sliders = (self.h.vx, self.h.vy, self.h.vyaw)
        if key == "X":
            for s in sliders:
                s.value = 0.0
        elif key in moves:
            k, sign = moves[key]
            v = float(sliders[k].value) + sign * float(step[k])
            sliders[k].value = float(np.clip(round(v, 6), lo[k], hi[k]))
        else:
            return
        with self.lock:
            if self.sim is not None:
                self._set_command()

    def kick(self, name: str) -> None:
        """Kick the ball where it lies with the library's kick file ``name`` (or its picker
        label ``name (type)``): walk to it, align, kick with its controller (the live walk must
        be running). Refusals are shown as messages."""
        if not self.running.is_set():
            self.tab.say("start the live walk first: the kick is played by the walk", error=True)
            return
        name = self._labels.get(name, name)
        kicks = self.library_kicks()
        kick = kicks.get(name)
        if kick is None:
            self.refresh_kicks()
            self.tab.say(
                f"{name!r} is not a playable kick file of {self.tab.session.robot.id} in the"
                " library" + (f" (it holds {', '.join(kicks)})" if kicks else " (it holds none)"),
                error=True,
            )
            return
        with self.lock:
            assert self.sim is not None
            self.sim.kick(kick)  # a LiveKickError is the tab's message (tab.guard)
        self._show_status(md("**{}** ({}): {}", name, kick_kind(kick), kick_plan(kick)))

    def place_ball(self, xy: tuple[float, float]) -> None:
        """Put the live ball at ``xy`` (m, world frame)."""
        with self.lock:
            self._ensure_sim().place_ball(xy)

    def _on_ground_click(self, event: Any) -> None:
        o = np.asarray(event.ray_origin, dtype=float)
        d = np.asarray(event.ray_direction, dtype=float)
        if d[2] >= -1e-6:
            return  # the ray never meets the ground
        s = -o[2] / d[2]
        p = o + s * d
        if not (math.isfinite(p[0]) and math.isfinite(p[1])):
            return
        self.place_ball((float(p[0]), float(p[1])))

    # ------------------------------------------------------------------ the thread

    def _run(self) -> None:
        """Step by the wall clock and draw at ``FRAME_HZ`` until paused or the tab closes."""
        jobs = self.tab.ctx.jobs
        period = 1.0 / FRAME_HZ
        last = time.perf_counter()
        owed = 0.0
        try:
            while self.running.is_set() and not self.tab.closed.is_set():
                now = time.perf_counter()
                owed = min(owed + now - last, 0.25)
                self.wall_seconds += now - last
                last = now
                with self.lock:
                    sim = self.sim
                    if sim is None:
                        break
                    ticks = sim.step(owed)
                    owed -= ticks * sim.ctrl_dt
                    self.sim_seconds += ticks * sim.ctrl_dt
                    state = sim.state()
                self.compute_seconds += time.perf_counter() - now
                if self.tab.lock.acquire(timeout=period):  # a callback may be pausing us
                    try:
                        if self.running.is_set():
                            self._draw(state)
                    finally:
                        self.tab.lock.release()
                self.frames += 1
                time.sleep(max(0.0, period - (time.perf_counter() - now)))
        except Exception as exc:  # logged, and said while the tab is open (else its client is gone)
            LOG.exception("the live walk stopped")
            if not self.tab.closed.is_set():
                with self.tab.lock:
                    self.tab.say(
                        f"the live walk stopped: {type(exc).__name__} (in the server's log)", True
                    )
        finally:
            self.running.clear()
            jobs.release()

    @property
    def speed(self) -> float:
        """Simulated over wall-clock seconds while live (1 when keeping up)."""
        return self.sim_seconds / self.wall_seconds if self.wall_seconds > 0 else 0.0

    @property
    def headroom(self) -> float:
        """Simulated seconds per second of stepping and reading (how far beyond 1× the machine
        could run)."""
        return self.sim_seconds / self.compute_seconds if self.compute_seconds > 0 else 0.0

    def _draw(self, s: LiveState) -> None:
        view = self.tab.view
        client = self.tab.client
        with client.atomic():
            view.show_sim(None, None)
            view.show_qpos(np.asarray(s.qpos))
            view.ball.position = np.array(s.ball)
            view.com.position = np.array(s.com)
            view.com_ground.position = (float(s.com[0]), float(s.com[1]), 0.002)
            if np.isfinite(s.zmp).all():
                view.zmp.position = (float(s.zmp[0]), float(s.zmp[1]), 0.003)
            if len(s.support):
                view.polygon.points = closed_loop(np.asarray(s.support), POLYGON_SEGMENTS, 0.001)
            if self.h.follow.value:
                view.follow(np.array([s.torso[0], s.torso[1], 0.0]))
            zmp = (
                f"({s.zmp[0]:+.3f}, {s.zmp[1]:+.3f}) m"
                if np.isfinite(s.zmp).all()
                else "— (no foot bears weight)"
            )
            fell = " · **fell** (Reset)" if s.fell else ""
            readout = Markdown(  # numbers and the walk's own words
                f"t = {s.t:.2f} s · speed {self.speed:.2f}× real time (could run"
                f" {self.headroom:.1f}×){fell}\n\n"
                f"torso ({s.torso[0]:+.3f}, {s.torso[1]:+.3f}) m, yaw"
                f" {math.degrees(s.torso[2]):+.1f}°\n\n"
                f"COM ({s.com[0]:+.3f}, {s.com[1]:+.3f}, {s.com[2]:.3f}) m · ZMP {zmp}\n\n"
                f"command vx {s.command[0]:+.3f} m/s, vy {s.command[1]:+.3f} m/s, vyaw"
                f" {s.command[2]:+.2f} rad/s"
            )
            phase = md(" · {}", s.phase) if s.phase else md(" · kicking") if s.kicking else EMPTY
            aligning = aligning_text(s) if s.aligning else EMPTY
            set_markdown(self.h.readout, md("{}{}{}", readout, phase, aligning))
            k = s.kick
            if k is not None and k.done and k is not self._last_kick:
                self._last_kick = k
                self.results.insert(0, kick_text(k))
                del self.results[MAX_KICKS_SHOWN:]
                set_markdown(
                    self.h.kicks, md("**Kicks** (newest first)\n\n{}", join("\n", self.results))
                )
                self._show_status()  # the kick's own line is done
            self._plot(s)

    def _plot(self, s: LiveState) -> None:
        """Record the frame; redraw the rolling plots at ``PLOT_HZ``."""
        com, zmp, bounds = torso_frame(s)
        if self._trace and s.t < self._trace[-1][0]:
            self._trace.clear()  # reset: time starts again
        self._trace.append((s.t, com, zmp, bounds))
        while self._trace and self._trace[0][0] < s.t - PLOT_SECONDS:
            self._trace.pop(0)
        now = time.monotonic()
        if now - self._last_plot < 1.0 / PLOT_HZ or len(self._trace) < 2:
            return
        self._last_plot = now
        t = np.array([row[0] for row in self._trace])
        c = np.array([row[1] for row in self._trace])
        z = filled(np.array([row[2] for row in self._trace]))
        b = filled(np.array([row[3] for row in self._trace]))
        self.h.plot_x.data = (t, c[:, 0], z[:, 0], b[:, 0], b[:, 1])
        self.h.plot_y.data = (t, c[:, 1], z[:, 1], b[:, 2], b[:, 3])


def filled(a: np.ndarray) -> np.ndarray:
    """``a`` (n, k) with each NaN replaced by the latest finite value above it in its column (0
    before any): the plots draw no gaps (no foot bearing weight, for a frame)."""
    out = np.array(a, dtype=float)
    for j in range(out.shape[1]):
        col = out[:, j]
        ok = np.isfinite(col)
        idx = np.where(ok, np.arange(len(col)), 0)
        np.maximum.accumulate(idx, out=idx)
        col[:] = np.where(ok[idx], col[idx], 0.0)
    return out


def aligning_text(s: LiveState) -> Markdown:
    """The readout's line while a kick is being aligned: its file and alignment error."""
    e = s.align_error
    err = (
        f": error ({e[0]:+.3f} m, {e[1]:+.3f} m, {math.degrees(e[2]):+.1f}°)"
        if e is not None
        else ""
    )
    return md("\n\naligning **{}** to the ball{}", s.aligning, Markdown(err))  # err: numbers


def kick_label(kick: Kick) -> str:
    """The picker's line for ``kick``: its name and what plays it."""
    return f"{kick.name} ({kick_kind(kick)})"


def kick_plan(kick: Kick) -> str:
    """What the robot does for ``kick`` (the status line while it runs)."""
    if kick.type == "stationary":
        t = STATIONARY_TOLERANCE
        return (
            f"walking to the ball, stopping within ±{t.x_m:g} m, ±{t.y_m:g} m,"
            f" ±{t.yaw_deg:g}°"
            " of the kick's place, settling, kicking, then walking on"
        )
    if kick.type == "preview":
        return (
            "walking to the ball; the preview kick inside the walk once the support step is aligned"
        )
    a = kick.walk.alignment if kick.walk is not None else None
    tol = f" (±{a.x:g} m, ±{a.y:g} m, ±{a.yaw:g}°)" if a is not None else ""
    return f"walking to the ball and aligning within its tolerances{tol}, then kicking in the walk"


def kick_text(k: Any) -> Markdown:
    """One line of the kick list: the file (or foot) and its type, the ball's travel and
    direction, the alignment, start and total times (s, ``play``'s) — or why nothing was
    kicked."""
    what = k.kick or f"{k.foot} walk-kick"
    if k.type:
        what += f" ({k.type})"
    if k.failed and k.distance_m <= 0.01:
        return md("- {}: **not kicked**: {}", what, k.failed)
    how = "gave up (ball never came to rest)" if k.timed_out else "ball rolled"
    times = ""
    if k.align_time_s is not None:
        times = f" · aligned after {k.align_time_s:.2f} s"
        if k.start_time_s is not None:
            times += f", met the ball {k.start_time_s:.2f} s later"
        if k.total_time_s is not None:
            times += f", walking again {k.total_time_s:.2f} s after the alignment"
    tail = md(" · {}", k.failed) if k.failed else EMPTY
    return md(
        "- {}: {} **{:.2f} m** at {:+.1f}°{}{}",
        what,
        how,
        k.distance_m,
        k.direction_deg,
        Markdown(times),  # numbers and the designer's words
        tail,
    )
