"""The viser editor: one :class:`EditorTab` per browser tab, built in ``on_client_connect``.

Every handle is made on ``client.gui`` / ``client.scene``, so tabs never share state; each tab
owns an :class:`~server.session.EditorSession` (its copy of the kick, undo/redo). Handles are
created once per tab and updated in place; an edit regenerates the trajectory and sends the
plots, robot, markers and table in one ``client.atomic()`` batch, then validates and updates
the Check panel.

Layout: a status line and Undo/Redo/Save on top, the timeline, then tabs: *Edit* (kick fields,
the element table, the selected element's fields), *Plots*, *Check* (validation), *Simulate* and
*File* (robot and kick pickers, new/save/save as/revert, download/upload, mirror, retarget,
history). With 10+ elements the table stays one compact markdown table and only the selected
element's 22 fields are shown.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal, TypeVar, assert_never, get_args

import numpy as np
import viser
from viser import uplot

from designer.errors import KickDesignerError, Problem
from designer.kickfile import BODIES, POSE_FIELDS, Profile, dump_kick
from designer.platform import list_robots, load_robot
from designer.playable import check_playable

from . import simulation
from .jobs import JobLimiter
from .scene import RobotView
from .session import EditError, EditorSession, support_bounds
from .store import ConflictError, KickStore, StoreError, check_name

MAX_PROBLEM_BUTTONS = 16
PLAY_FPS = 30.0
LEG_JOINT_DEFAULT = 3  # the knee
MAX_MESSAGE_CHARS = 400

TopButton = Literal["Undo", "Redo", "Save"]
ElementOp = Literal["◀", "▶", "Add", "Insert", "Dup", "Del", "↑", "↓"]
FileButton = Literal["Open", "New", "Revert", "Save", "Save as", "Download", "Mirror"]
TOP_BUTTONS: tuple[TopButton, ...] = get_args(TopButton)
ELEMENT_OPS: tuple[ElementOp, ...] = get_args(ElementOp)
FILE_BUTTONS: tuple[FileButton, ...] = get_args(FileButton)
PROFILES: tuple[Profile, ...] = get_args(Profile)

UNSAVED_TEXT = "unsaved changes"
"""The header's words (in bold) while the tab has unsaved changes."""

UNSAVED_CHECK = (
    f'Array.from(document.querySelectorAll("strong")).some(e => e.textContent === "{UNSAVED_TEXT}")'
)
"""JavaScript: true while the page shows unsaved changes."""

BEFOREUNLOAD_SCRIPT = (
    '<script>addEventListener("beforeunload", e => {'
    f"if ({UNSAVED_CHECK}) {{ e.preventDefault(); e.returnValue = ''; }}"
    "});</script>"
)
"""Added to viser's page (:class:`server.viser_guard.Policy` ``page_head``): the browser asks
before leaving or reloading a tab with unsaved changes. viser runs no script sent to the GUI
(``add_html`` content is inserted as inert HTML), so the page's own script reads the header."""

_Choice = TypeVar("_Choice", bound=str)


def _pick(value: object, options: tuple[_Choice, ...]) -> _Choice:
    """``value`` as one of ``options`` (a button's label), else :class:`EditError`."""
    for option in options:
        if value == option:
            return option
    raise EditError(f"unknown action {value!r}")


@dataclass
class EditorContext:
    """What every tab shares: the store, the robots folder, the default kick to open."""

    store: KickStore
    robots_dir: str | None = None
    default_robot: str = "darwin_op"
    default_kick: str = "front_right"
    pending: list[tuple[float, str, str]] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)
    tabs: dict[int, EditorTab] = field(default_factory=dict)
    jobs: JobLimiter = field(default_factory=JobLimiter)
    """The compute slots, shared with the HTTP API when both run in one process."""

    def request_open(self, robot: str, name: str) -> None:
        """Open ``robot/name`` in the next tab that connects (the landing page's links)."""
        with self.lock:
            self.pending.append((time.monotonic(), robot, name))

    def take_pending(self) -> tuple[str, str] | None:
        with self.lock:
            fresh = [p for p in self.pending if time.monotonic() - p[0] < 60.0]
            self.pending.clear()
        return (fresh[-1][1], fresh[-1][2]) if fresh else None


def _short(text: str, n: int = 70) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"


def _count(n: int, noun: str) -> str:
    """``1 error``, ``2 errors``."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


class EditorTab:
    """The GUI, scene and session of one browser tab."""

    def __init__(self, client: viser.ClientHandle, ctx: EditorContext) -> None:
        self.client = client
        self.ctx = ctx
        self.lock = threading.RLock()
        self.t_now = 0.0
        self.playing = False
        self.show_simulated = False
        self.sim_outcome: simulation.SimOutcome | None = None
        self.sim_thread: threading.Thread | None = None
        self.closed = threading.Event()
        self.last_message = ""
        self.modal: Any = None
        self._play_thread: threading.Thread | None = None
        self._shown_name: tuple[str, str] | None = None
        self.session, opening_problem = self._initial_session()
        client.scene.set_up_direction("+z")
        size = self.session.robot.leg_length / 0.22
        client.camera.position = (0.55 * size, -0.75 * size, 0.45 * size)
        client.camera.look_at = (0.0, 0.0, 0.14 * size)
        self.view = RobotView(client, self.session.robot, self._on_gizmo)
        self._build_gui()
        self.refresh()
        if opening_problem:
            self.say(opening_problem, error=True)

    def _initial_session(self) -> tuple[EditorSession, str]:
        """The session on the kick asked for (the landing page's link, else the default), or a
        new kick and the reason the one asked for could not be opened."""
        wanted = self.ctx.take_pending() or (self.ctx.default_robot, self.ctx.default_kick)
        try:
            return EditorSession.open(self.ctx.store, *wanted, robots_dir=self.ctx.robots_dir), ""
        except (StoreError, KickDesignerError) as exc:
            problem = exc.message if isinstance(exc, StoreError | EditError) else str(exc)
            robot_id = wanted[0] if wanted[0] in list_robots(self.ctx.robots_dir) else None
            robot_id = robot_id or list_robots(self.ctx.robots_dir)[0]
            robot = load_robot(robot_id, self.ctx.robots_dir)
            session = EditorSession.blank(robot, robots_dir=self.ctx.robots_dir)
            return session, f"{wanted[0]}/{wanted[1]} not opened: {problem}"

    # ------------------------------------------------------------------ building

    def _build_gui(self) -> None:
        gui = self.client.gui
        gui.configure_theme(control_width="large", dark_mode=False)
        self.status = gui.add_markdown("")
        self.message = gui.add_markdown("")
        row = gui.add_button_group("Edit", TOP_BUTTONS)
        row.on_click(self._guard(self._on_top_button))
        self.top_buttons = row
        with gui.add_folder("Timeline"):
            self.scrubber = gui.add_slider("Time (s)", min=0.0, max=1.0, step=0.01, initial_value=0)
            self.scrubber.on_update(self._guard(self._on_scrub))
            self.play = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
            self.play.on_click(self._guard(lambda _: self.toggle_play()))
            self.now_md = gui.add_markdown("")
        tabs = gui.add_tab_group()
        with tabs.add_tab("Edit", viser.Icon.PENCIL):
            self._build_edit_tab()
        with tabs.add_tab("Plots", viser.Icon.CHART_LINE):
            self._build_plots()
        with tabs.add_tab("Check", viser.Icon.CHECKLIST):
            self._build_check()
        with tabs.add_tab("Simulate", viser.Icon.BALL_FOOTBALL):
            self._build_simulate()
        with tabs.add_tab("File", viser.Icon.FOLDER):
            self._build_file()

    def _build_edit_tab(self) -> None:
        gui = self.client.gui
        k = self.session.kick
        self.kick_type = gui.add_dropdown(
            "Kick type", ("stationary", "walk_kick", "preview"), initial_value=k.type
        )
        self.kick_type.on_update(self._input(lambda v: self.session.set_kick_field("type", v)))
        self.kick_foot = gui.add_dropdown("Kick foot", ("left", "right"), initial_value=k.kick_foot)
        self.kick_foot.on_update(self._input(lambda v: self.session.set_kick_field("kick_foot", v)))
        self.table = gui.add_markdown("")
        self.element_pick = gui.add_dropdown("Element", ("0",), initial_value="0")
        self.element_pick.on_update(self._input(lambda v: self.session.select(int(v.split()[0]))))
        ops = gui.add_button_group("", ELEMENT_OPS)
        ops.on_click(self._guard(self._on_element_op))
        self.element_ops = ops
        self.fields: dict[str, Any] = {}
        self.fields["label"] = gui.add_text("Label", initial_value="")
        self.fields["support"] = gui.add_dropdown(
            "Support", ("double", "left", "right"), initial_value="double"
        )
        self.fields["duration"] = gui.add_number(
            "Duration (s)", initial_value=0.5, min=0.001, max=10.0, step=0.01
        )
        self.fields["profile"] = gui.add_dropdown("Profile", PROFILES, initial_value="smooth")
        for name in ("label", "support", "duration", "profile"):
            self.fields[name].on_update(self._field_cb(name))
        for body in BODIES:
            with gui.add_folder(body.replace("_", " ").title()):
                for f in POSE_FIELDS:
                    unit = "m" if f in "xyz" else "°"
                    step = 0.001 if f in "xyz" else 0.5
                    h = gui.add_number(f"{f} ({unit})", initial_value=0.0, step=step)
                    h.on_update(self._field_cb(f"{body}.{f}"))
                    self.fields[f"{body}.{f}"] = h

    def _build_plots(self) -> None:
        gui = self.client.gui
        x_scale: dict[str, uplot.Scale] = {"x": {"time": False, "auto": True}}
        axes: tuple[uplot.Axis, ...] = ({"label": "t (s)"}, {"label": "m"})

        def series(*labels_colors: tuple[str, str, bool]) -> tuple[uplot.Series, ...]:
            out: list[uplot.Series] = [{"label": "t (s)"}]
            for label, color, dashed in labels_colors:
                s: uplot.Series = {"label": label, "stroke": color, "width": 2}
                if dashed:
                    s["dash"] = (6.0, 4.0)
                    s["width"] = 1
                out.append(s)
            return tuple(out)

        empty = tuple(np.zeros(2) for _ in range(5))

        def com_zmp_plot(axis: str, direction: str) -> Any:
            return gui.add_uplot(
                empty,
                series(
                    (f"COM {axis}", "#d0309f", False),
                    (f"ZMP {axis}", "#20a050", False),
                    (f"support {axis} min", "#888888", True),
                    (f"support {axis} max", "#888888", True),
                ),
                title=f"COM and ZMP, {axis} (m) — {direction}",
                scales=x_scale,
                axes=axes,
                aspect=1.6,
            )

        self.plot_x = com_zmp_plot("x", "forward")
        self.plot_y = com_zmp_plot("y", "left")
        legs = self.session.robot.spec.legs
        names = tuple(legs.left + legs.right)
        self.joint_pick = gui.add_dropdown("Joint", names, initial_value=self._default_joint(names))
        self.joint_pick.on_update(self._guard(lambda _: self._update_joint_plot()))
        self.plot_q = gui.add_uplot(
            tuple(np.zeros(2) for _ in range(4)),
            series(
                ("angle", "#3070e0", False), ("lower", "#c03030", True), ("upper", "#c03030", True)
            ),
            title="Joint angle against its limits (°)",
            scales=x_scale,
            axes=({"label": "t (s)"}, {"label": "°"}),
            aspect=1.6,
        )

    def _default_joint(self, names: tuple[str, ...]) -> str:
        legs = self.session.robot.spec.legs
        kick_leg = legs.right if self.session.kick.kick_foot == "right" else legs.left
        return kick_leg[LEG_JOINT_DEFAULT] if kick_leg[LEG_JOINT_DEFAULT] in names else names[0]

    def _build_check(self) -> None:
        gui = self.client.gui
        self.check_md = gui.add_markdown("")
        self.problem_buttons = []
        for i in range(MAX_PROBLEM_BUTTONS):
            b = gui.add_button(f"problem {i}", visible=False)
            b.on_click(self._guard(self._problem_click(i)))
            self.problem_buttons.append(b)
        self._problem_elements: list[int | None] = [None] * MAX_PROBLEM_BUTTONS

    def _build_simulate(self) -> None:
        gui = self.client.gui
        self.sim_trials = gui.add_number("Trials", initial_value=1, min=1, max=20, step=1)
        self.sim_seed = gui.add_number("Seed", initial_value=0, min=0, max=2**31 - 1, step=1)
        self.sim_button = gui.add_button("Simulate", icon=viser.Icon.PLAYER_PLAY)
        self.sim_button.on_click(self._guard(lambda _: self.start_simulation()))
        self.sim_progress = gui.add_progress_bar(0.0, visible=False, animated=True)
        self.sim_show = gui.add_checkbox(
            "Show simulated robot and ball (beside the preview)", initial_value=False
        )
        self.sim_show.on_update(self._guard(self._on_sim_show))
        self.sim_stale = gui.add_markdown("")
        self.sim_md = gui.add_markdown("")

    def _build_file(self) -> None:
        gui = self.client.gui
        robots = tuple(list_robots(self.ctx.robots_dir))
        self.robot_pick = gui.add_dropdown("Robot", robots, initial_value=self.session.robot.id)
        self.robot_pick.on_update(self._guard(lambda _: self._refresh_kick_list()))
        self.kick_pick = gui.add_dropdown("Kick", ("",), initial_value="")
        open_row = gui.add_button_group("", ("Open", "New", "Revert"))
        open_row.on_click(self._guard(self._on_file_button))
        self.new_name = gui.add_text("Name", initial_value=self.session.kick.name)
        save_row = gui.add_button_group("", ("Save", "Save as"))
        save_row.on_click(self._guard(self._on_file_button))
        io_row = gui.add_button_group("", ("Download", "Mirror"))
        io_row.on_click(self._guard(self._on_file_button))
        self.upload = gui.add_upload_button(
            "Upload kick (JSON)", icon=viser.Icon.UPLOAD, mime_type="application/json"
        )
        self.upload.on_upload(self._guard(self._on_upload))
        with gui.add_folder("Retarget"):
            self.retarget_pick = gui.add_dropdown(
                "To robot", robots, initial_value=self.session.robot.id
            )
            self.retarget_time = gui.add_checkbox("Scale durations (√ leg)", initial_value=False)
            self.retarget_button = gui.add_button("Retarget")
            self.retarget_button.on_click(self._guard(lambda _: self._retarget()))
        with gui.add_folder("History", expand_by_default=False):
            self.history_pick = gui.add_dropdown("Version", ("",), initial_value="")
            self.history_button = gui.add_button("Restore into the editor")
            self.history_button.on_click(self._guard(lambda _: self._restore()))
        self._refresh_kick_list()

    # ------------------------------------------------------------------ callback plumbing

    def _guard(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        """Run a callback under the tab lock; user-visible errors become messages."""

        def cb(event: Any) -> None:
            with self.lock:
                try:
                    fn(event)
                except EditError as exc:
                    self.say(exc.message, error=True)
                    self.refresh()
                except StoreError as exc:
                    self.say(exc.message, error=True)
                except KickDesignerError as exc:
                    self.say(str(exc), error=True)

        return cb

    def _input(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        """A callback for an input: acts only on the user's changes, not the server's."""

        def cb(event: Any) -> None:
            if event.client is None:
                return
            fn(event.target.value)
            self.refresh()

        return self._guard(cb)

    def _field_cb(self, path: str) -> Callable[[Any], None]:
        def cb(event: Any) -> None:
            if event.client is None:
                return
            self.edit_field(path, event.target.value)

        return self._guard(cb)

    def edit_field(self, path: str, value: Any) -> float:
        """Set a field of the selected element and redraw; returns the edit-to-preview time, s
        (regenerated trajectory, plots, robot and markers sent), before validation runs."""
        t0 = time.perf_counter()
        try:
            self.session.set_field(self.session.selected, path, value)
        except EditError:
            self.refresh()  # put the field back to the kick's value
            raise
        self.say("")
        self.refresh(validate=False)
        elapsed = time.perf_counter() - t0
        self.refresh_validation()
        return elapsed

    def say(self, text: str, error: bool = False) -> None:
        """Show a message in the panel (and as a notification for errors)."""
        text = _short(text, MAX_MESSAGE_CHARS)
        self.last_message = text
        self.message.content = (f"**! {text}**" if error else f"*{text}*") if text else ""
        if error:
            self.client.add_notification(
                "Refused" if "refused" in text.lower() else "Problem",
                text,
                color="red",
                auto_close_seconds=8.0,
            )

    # ------------------------------------------------------------------ refresh

    def refresh(self, validate: bool = True) -> None:
        """Regenerate and redraw: plots, robot, markers, path, gizmos, table, fields, the
        simulation panel (marked out of date after an edit) and every field showing the name."""
        s = self.session
        p = s.preview(validate=False)
        traj = p.traj
        with self.client.atomic():
            end = self._timeline_end()
            self.scrubber.max = max(end, 0.01)
            self.scrubber.step = 1.0 / traj.rate
            self.t_now = min(self.t_now, end)
            self._update_plots()
            self.view.show_path(s.kick, traj)
            self.view.place_gizmos(s.kick, s.selected)
            self._show_time(self.t_now)
            self._update_table()
            self._update_fields()
            self._update_status()
            self._update_sim_panel()
            self._follow_name()
        self.client.flush()
        if validate:
            self.refresh_validation()

    def refresh_validation(self) -> None:
        report = self.session.preview(validate=True).report
        assert report is not None
        items = [*report.errors, *report.warnings]
        lines = []
        if report.ok and not report.warnings:
            lines.append("**valid**, no warnings")
        else:
            lines.append(
                f"{'**valid**' if report.ok else '**INVALID**'}: "
                f"{_count(len(report.errors), 'error')}, "
                f"{_count(len(report.warnings), 'warning')}"
            )
        margins = [
            f"{what} margin min {value * 1000:.1f} mm"
            for what, value in (("COM", report.com_margin_min_m), ("ZMP", report.zmp_margin_min_m))
            if value is not None
        ]
        if margins:
            lines.append(", ".join(margins))
        for p in items:
            tag = "error" if p.severity == "error" else "warning"
            lines.append(f"- **{tag}** `{p.path or '(kick)'}`: {p.message}")
        with self.client.atomic():
            self.check_md.content = "\n".join(lines)
            for i, b in enumerate(self.problem_buttons):
                if i < len(items):
                    p = items[i]
                    mark = "[error]" if p.severity == "error" else "[warning]"
                    where = f"E{p.element}" if p.element is not None else "kick"
                    b.label = _short(f"{mark} {where} · {p.path}: {p.message}", 60)
                    b.hint = p.message
                    b.visible = True
                    self._problem_elements[i] = p.element
                else:
                    b.visible = False
            self._update_table(report.errors + report.warnings)
            self._update_status(report)

    def _update_status(self, report: Any = None) -> None:
        """The header: robot / name, revision, unsaved changes, and the validation state
        (``report``, else the current kick's when it has been validated)."""
        s = self.session
        report = report if report is not None else s.preview(validate=False).report
        rev = s.origin.revision if s.origin else "not saved"
        dirty = f" · **{UNSAVED_TEXT}**" if s.dirty else ""
        state = ""
        if report is not None:
            state = " · valid" if report.ok else f" · **{_count(len(report.errors), 'error')}**"
        self.status.content = (
            f"**{s.robot.id} / {s.kick.name}** ({s.kick.type}, {s.kick.kick_foot} foot, "
            f"{s.kick.duration:.2f} s) · revision `{rev}`{dirty}{state}"
        )

    def _follow_name(self) -> None:
        """Every field showing the kick's name follows the kick (Mirror, Undo, Upload...)."""
        s = self.session
        shown = (s.robot.id, s.kick.name)
        if shown != self._shown_name:
            self._shown_name = shown
            self.new_name.value = s.kick.name
            self._refresh_kick_list()

    def _update_sim_panel(self) -> None:
        o = self.sim_outcome
        stale = o is not None and o.kick != self.session.kick
        self.sim_stale.content = (
            "**Out of date**: the kick changed since this simulation (its robot and ball are "
            "hidden); Simulate again, or Undo back to the simulated kick."
            if stale
            else ""
        )

    def _update_plots(self) -> None:
        s = self.session
        traj = s.preview(validate=False).traj
        b = support_bounds(s.kick, s.robot, traj)
        t = traj.t
        self.plot_x.data = (t, traj.com[:, 0], traj.zmp[:, 0], b[:, 0], b[:, 1])
        self.plot_y.data = (t, traj.com[:, 1], traj.zmp[:, 1], b[:, 2], b[:, 3])
        self._update_joint_plot()

    def _update_joint_plot(self) -> None:
        s = self.session
        traj = s.preview(validate=False).traj
        name = self.joint_pick.value
        if name not in s.robot.joint_names:
            return
        j = s.robot.joint_names.index(name)
        n = len(traj.t)
        self.plot_q.data = (
            traj.t,
            np.degrees(traj.q[:, j]),
            np.full(n, np.degrees(s.robot.lower[j])),
            np.full(n, np.degrees(s.robot.upper[j])),
        )

    def _update_table(self, problems: list[Problem] | None = None) -> None:
        s = self.session
        counts: dict[int, int] = {}
        for p in problems or []:
            if p.element is not None:
                counts[p.element] = counts.get(p.element, 0) + 1
        traj = s.preview(validate=False).traj
        k = int(np.clip(round(self.t_now * traj.rate), 0, len(traj.t) - 1))
        playing = int(traj.element[k])
        rows = ["| | # | label | support | s | ! |", "|---|---|---|---|---|---|"]
        for i, e in enumerate(s.kick.elements):
            mark = ("▶" if i == s.selected else "") + ("•" if i == playing else "")
            label = _short(e.label or "—", 28).replace("|", "/")
            flag = f"{counts[i]}" if i in counts else ""
            row = f"| {mark} | {i} | {label} | {e.support} | {e.duration:g} | {flag} |"
            rows.append(row.replace(f"| {i} |", f"| **{i}** |") if i == s.selected else row)
        self.table.content = "\n".join(rows)
        options = tuple(f"{i} {_short(e.label, 24)}" for i, e in enumerate(s.kick.elements))
        if tuple(self.element_pick.options) != options:
            self.element_pick.options = options
        self.element_pick.value = options[s.selected]

    def _update_fields(self) -> None:
        s = self.session
        e = s.kick.elements[s.selected]
        self.fields["label"].value = e.label
        self.fields["support"].value = e.support
        self.fields["duration"].value = e.duration
        self.fields["profile"].value = e.profile
        for body in BODIES:
            pose = e.pose(body)
            for f in POSE_FIELDS:
                self.fields[f"{body}.{f}"].value = getattr(pose, f)
        self.kick_type.value = s.kick.type
        self.kick_foot.value = s.kick.kick_foot

    def _sim_visible(self) -> bool:
        """True when the simulated robot is shown: asked for, and simulated on this kick."""
        o = self.sim_outcome
        return (
            self.show_simulated
            and o is not None
            and o.t is not None
            and o.kick == self.session.kick
        )

    def _timeline_end(self) -> float:
        """The scrubber's end, s: the kick, or the simulated recording when it is shown."""
        end = float(self.session.preview(validate=False).traj.t[-1])
        if self._sim_visible():
            assert self.sim_outcome is not None and self.sim_outcome.t is not None
            end = max(end, float(self.sim_outcome.t[-1]))
        return end

    def _show_time(self, t: float) -> None:
        """Show time ``t`` (s, up to the timeline's end): the preview at its sample (its last
        after the kick's end) and the simulated robot and ball when shown."""
        s = self.session
        traj = s.preview(validate=False).traj
        t = float(np.clip(t, 0.0, self._timeline_end()))
        k = int(np.clip(round(t * traj.rate), 0, len(traj.t) - 1))
        o = self.sim_outcome
        if self._sim_visible() and o is not None and o.t is not None:
            j = int(np.clip(np.searchsorted(o.t, t), 0, len(o.t) - 1))
            self.view.show_sim(
                o.qpos[j] if o.qpos is not None else None, o.ball[j] if o.ball is not None else None
            )
        else:
            self.view.show_sim(None, None)
        self.view.show_sample(s.kick, traj, k)  # the kinematic preview, beside the simulation
        self.scrubber.value = round(t, 4)
        e = int(traj.element[k])
        label = s.kick.elements[e].label or ""
        after = " (after the kick: the simulated ball rolls on)" if t > traj.t[-1] + 1e-9 else ""
        self.now_md.content = f"t = {t:.2f} s · element **{e}** {label}{after}"

    # ------------------------------------------------------------------ handlers

    def _on_top_button(self, event: Any) -> None:
        which = _pick(event.target.value, TOP_BUTTONS)
        match which:
            case "Undo":
                if not self.session.undo():
                    self.say("nothing to undo")
            case "Redo":
                if not self.session.redo():
                    self.say("nothing to redo")
            case "Save":
                self.save()
                return
            case _:
                assert_never(which)
        self.refresh()

    def _on_scrub(self, event: Any) -> None:
        if event.client is None:
            return
        self.t_now = float(event.target.value)
        with self.client.atomic():
            self._show_time(self.t_now)
            self._update_table()

    def _on_element_op(self, event: Any) -> None:
        s = self.session
        i = s.selected
        op = _pick(event.target.value, ELEMENT_OPS)
        match op:
            case "◀":
                s.select(max(0, i - 1))
            case "▶":
                s.select(min(len(s.kick.elements) - 1, i + 1))
            case "Add":
                s.add_element()
            case "Insert":
                s.insert_element(i)
            case "Dup":
                s.duplicate_element(i)
            case "Del":
                s.delete_element(i)
            case "↑":
                s.move_element(i, -1)
            case "↓":
                s.move_element(i, +1)
            case _:
                assert_never(op)
        self.say("")
        self.refresh()

    def _problem_click(self, i: int) -> Callable[[Any], None]:
        def cb(_: Any) -> None:
            element = self._problem_elements[i]
            if element is not None and element < len(self.session.kick.elements):
                self.session.select(element)
                traj = self.session.preview(validate=False).traj
                self.t_now = float(traj.boundaries[element])
                self.refresh()

        return cb

    def _on_gizmo(self, body: str, phase: str, pose: tuple[float, ...]) -> None:
        with self.lock:
            s = self.session
            if phase == "start":
                s.end_gesture()
                return
            try:
                s.set_pose(s.selected, body, pose, coalesce=("drag", s.selected, body))
                self.say("")
            except EditError as exc:
                self.say(exc.message, error=phase == "end")
                self.view.place_gizmos(s.kick, s.selected)  # snap back: refused, visibly
            if phase == "end":
                s.end_gesture()
            self.refresh(validate=phase == "end")

    # ------------------------------------------------------------------ timeline

    def toggle_play(self) -> None:
        if self.playing:
            self.playing = False
            self.play.label = "Play"
            self.play.icon = viser.Icon.PLAYER_PLAY
            return
        self.playing = True
        self.play.label = "Pause"
        self.play.icon = viser.Icon.PLAYER_PAUSE
        self._play_thread = threading.Thread(target=self._play_loop, daemon=True)
        self._play_thread.start()

    def _play_loop(self) -> None:
        start_wall = time.monotonic()
        with self.lock:
            duration = self._timeline_end()
            start_t = 0.0 if self.t_now >= duration - 1e-6 else self.t_now
        while self.playing:
            t = start_t + (time.monotonic() - start_wall)
            with self.lock:
                if t >= duration:
                    t = duration
                self.t_now = t
                try:
                    with self.client.atomic():
                        self._show_time(t)
                        self._update_table()
                except Exception:
                    self.playing = False
                    return
            if t >= duration:
                with self.lock:
                    self.playing = False
                    self.play.label = "Play"
                    self.play.icon = viser.Icon.PLAYER_PLAY
                return
            time.sleep(1.0 / PLAY_FPS)

    # ------------------------------------------------------------------ file

    def _refresh_kick_list(self) -> None:
        robot = self.robot_pick.value
        names = tuple(self.ctx.store.names(robot)) or ("",)
        self.kick_pick.options = names
        current = self.session.kick.name if self.session.robot.id == robot else names[0]
        self.kick_pick.value = current if current in names else names[0]
        self._refresh_history()

    def _refresh_history(self) -> None:
        o = self.session.origin
        entries = self.ctx.store.history(o.robot, o.name) if o else []
        ids = tuple(e.id for e in entries) or ("",)
        self.history_pick.options = ids
        self.history_pick.value = ids[0]

    def _on_file_button(self, event: Any) -> None:
        which = _pick(event.target.value, FILE_BUTTONS)
        s = self.session
        match which:
            case "Open":
                robot, name = self.robot_pick.value, self.kick_pick.value
                self._unless_unsaved(f"Open {robot}/{name}", lambda: self.open_kick(robot, name))
            case "New":
                name = check_name(self.new_name.value, "name")
                robot_id = self.robot_pick.value
                self._unless_unsaved(
                    f"New {robot_id}/{name}", lambda: self.new_kick(robot_id, name)
                )
            case "Revert":
                self._unless_unsaved("Revert to the stored version", self.revert)
            case "Save":
                self.save()
            case "Save as":
                self.save(name=self.new_name.value)
            case "Download":
                data = dump_kick(s.kick).encode()
                self.client.send_file_download(f"{s.kick.name}.json", data)
                self.say(f"downloaded {s.kick.name}.json")
            case "Mirror":
                s.mirror()
                self.say(f"mirrored: now {s.kick.name} ({s.kick.kick_foot} foot)")
                self.refresh()
            case _:
                assert_never(which)

    def confirm(self, title: str, text: str, action: str, then: Callable[[], None]) -> None:
        """Ask in a modal; ``then()`` runs (under the tab lock) only if ``action`` is clicked."""
        gui = self.client.gui
        if self.modal is not None:
            self.modal.close()
        with gui.add_modal(title) as modal:
            gui.add_markdown(text)
            row = gui.add_button_group("", (action, "Cancel"))
        self.modal = modal

        def clicked(event: Any) -> None:
            modal.close()
            if self.modal is modal:
                self.modal = None
            if event.target.value == action:
                then()

        row.on_click(self._guard(clicked))

    def _unless_unsaved(self, what: str, then: Callable[[], None]) -> None:
        """Run ``then`` now, or after the user agrees to drop the tab's unsaved changes."""
        s = self.session
        if not s.dirty:
            then()
            return
        self.confirm(
            "Unsaved changes",
            f"**{s.robot.id}/{s.kick.name}** has unsaved changes. {what} drops them "
            "(Save or Save as first to keep them).",
            "Drop the changes",
            then,
        )

    def open_kick(self, robot: str, name: str) -> None:
        session = EditorSession.open(self.ctx.store, robot, name, self.ctx.robots_dir)
        self._replace_session(session)
        self.say(f"opened {robot}/{name}")

    def new_kick(self, robot_id: str, name: str) -> None:
        robot = load_robot(robot_id, self.ctx.robots_dir)
        self._replace_session(EditorSession.blank(robot, name, self.ctx.robots_dir))
        self.say(f"new kick {robot.id}/{name}: edit it, then Save")

    def revert(self) -> None:
        self.session.revert(self.ctx.store)
        self.say("reverted to the stored version")
        self.refresh()

    def _replace_session(self, session: EditorSession) -> None:
        old_robot = self.session.robot
        self.session = session
        self.sim_outcome = None
        self.show_simulated = False
        self.t_now = 0.0
        if session.robot is not old_robot:
            self._robot_changed()
        self.refresh()

    def _robot_changed(self) -> None:
        s = self.session
        self.view.build(s.robot)
        legs = s.robot.spec.legs
        names = tuple(legs.left + legs.right)
        self.joint_pick.options = names
        self.joint_pick.value = self._default_joint(names)
        self.robot_pick.value = s.robot.id

    def save(self, name: str | None = None, replace: str | None = None) -> None:
        """Save (``name`` None) or Save as ``name``; Save as onto an existing kick asks first
        (and then replaces only the revision the user was asked about)."""
        s = self.session
        try:
            rev = s.save(self.ctx.store, name=name, replace=replace)
        except ConflictError as exc:
            target = f"{s.robot.id}/{name or s.kick.name}"
            current = exc.current
            if name is not None and current is not None and replace is None:
                self.confirm(
                    f"Replace {target}?",
                    f"**{target}** already exists (revision `{current}`). Replace it with "
                    f"this kick ({s.kick.kick_foot} foot)? The replaced version stays in its "
                    "history.",
                    f"Replace {name}",
                    lambda: self.save(name=name, replace=current),
                )
                return
            self.say(
                f"not saved: {exc.message}. Your edits are kept; Save as another name, or "
                f"Revert to load the stored version.",
                error=True,
            )
            return
        report = s.preview().report
        n = 0 if report is None else len(report.errors)
        extra = f" ({_count(n, 'validation error')})" if n else ""
        self.say(f"saved {s.robot.id}/{s.kick.name} as revision {rev}{extra}")
        self._refresh_kick_list()
        self.refresh(validate=False)

    def _on_upload(self, event: Any) -> None:
        f = event.target.value
        data = f.content
        if len(data) > 1024 * 1024:
            self.say(f"upload refused: {f.name} is {len(data)} bytes; the limit is 1 MiB", True)
            return
        old_robot = self.session.robot
        report = self.session.load_bytes(data)
        if self.session.robot is not old_robot:
            self._robot_changed()
        n = len(report.errors)
        self.say(f"uploaded {f.name}" + (f": {_count(n, 'validation error')}" if n else ": valid"))
        self.refresh()

    def _retarget(self) -> None:
        src = self.session.robot.id
        report = self.session.retarget(self.retarget_pick.value, self.retarget_time.value)
        self._robot_changed()
        n = len(report.errors)
        self.say(
            f"retargeted from {src} to {self.session.robot.id}: "
            + (f"{_count(n, 'validation error')} there" if n else "valid there")
            + ". Save as to keep it."
        )
        self._refresh_kick_list()
        self.refresh()

    def _restore(self) -> None:
        entry = self.history_pick.value
        if not entry:
            self.say("no earlier versions stored")
            return
        self.session.restore(self.ctx.store, entry)
        self.say(f"restored version {entry} into the editor: Save to keep it, Undo to go back")
        self.refresh()

    # ------------------------------------------------------------------ simulation

    def start_simulation(self) -> None:
        if self.sim_thread is not None and self.sim_thread.is_alive():
            self.say("a simulation is already running")
            return
        report = self.session.preview().report
        if report is not None and not report.ok:
            self.say("the kick is invalid: fix the errors in Check before simulating", True)
            return
        kick, robot = self.session.kick, self.session.robot
        trials = int(self.sim_trials.value)
        seed = int(self.sim_seed.value)
        check_playable(kick)  # refusals are shown by the caller (_guard)
        simulation.check_work(kick, trials)
        if not self.ctx.jobs.try_acquire():
            self.say(
                f"all {self.ctx.jobs.slots} compute slots are busy (other tabs or API clients): "
                "try again in a moment",
                True,
            )
            return
        self.sim_progress.value = 0.0
        self.sim_progress.visible = True
        self.sim_button.disabled = True
        self.sim_md.content = f"simulating {trials} trial(s)…"

        def progress(fraction: float) -> None:
            self.sim_progress.value = float(np.clip(fraction * 100.0, 0, 100))

        def work() -> None:
            try:
                outcome = simulation.run(
                    kick, robot, trials=trials, seed=seed, progress=progress, cancel=self.closed
                )
            except Exception as exc:  # shown in the panel: the tab goes on either way
                why = str(exc) if isinstance(exc, KickDesignerError) else type(exc).__name__
                with self.lock:
                    self.sim_md.content = f"**simulation failed:** {_short(why, 300)}"
                    self.sim_button.disabled = False
                    self.sim_progress.visible = False
                return
            finally:
                self.ctx.jobs.release()
            with self.lock:
                self.sim_outcome = outcome
                self.sim_md.content = simulation.markdown(outcome)
                self.sim_button.disabled = False
                self.sim_progress.value = 100.0
                self.sim_progress.visible = False
                self.ctx.store.save_result_if_unchanged(kick, outcome.summary())
                if outcome.t is not None:
                    self.sim_show.value = True
                    self.show_simulated = True
                    self.t_now = 0.0
                self.refresh(validate=False)

        self.sim_thread = threading.Thread(target=work, daemon=True)
        self.sim_thread.start()

    def _on_sim_show(self, event: Any) -> None:
        if event.client is None:
            return
        self.show_simulated = bool(event.target.value) and self.sim_outcome is not None
        self.refresh(validate=False)

    # ------------------------------------------------------------------ teardown

    def close(self) -> None:
        self.playing = False
        self.closed.set()  # a running simulation starts no further trial


def install(server: viser.ViserServer, ctx: EditorContext) -> None:
    """Give every tab that connects to ``server`` its own :class:`EditorTab`."""

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        tab = EditorTab(client, ctx)
        with ctx.lock:
            ctx.tabs[client.client_id] = tab
        if client.client_id not in server.get_clients():  # it closed while being built
            with ctx.lock:
                ctx.tabs.pop(client.client_id, None)
            tab.close()

    @server.on_client_disconnect
    def _(client: viser.ClientHandle) -> None:
        with ctx.lock:
            tab = ctx.tabs.pop(client.client_id, None)
        if tab is not None:
            tab.close()
