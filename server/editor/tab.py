"""One browser tab of the editor: its session, scene, panels and timeline, and their wiring.

Every handle is made on ``client.gui`` / ``client.scene``, so tabs never share state; each tab
owns an :class:`~server.editor.session.EditorSession` (its copy of the kick, undo/redo) and a lock
(``lock``) that every callback, the playback thread and the simulation's worker take. Handles
are created once per tab (each panel's in its ``__init__``) and updated in place; an edit
regenerates the trajectory and sends the plots, robot, markers and table in one
``client.atomic()`` batch, then validates and updates the Check panel. Each panel is given the
tab as a :class:`~server.editor.contract.TabApi` and reaches no other panel: the events between
panels (:meth:`EditorTab.validated`, :meth:`EditorTab.time_moved`, :meth:`EditorTab.save`,
:meth:`EditorTab.select`) are the tab's, which passes each on to the panels it concerns.

Layout: the header (status, message, Undo/Redo/Save), the timeline (its element blocks, Speed,
Loop, frame steps), the View folder (camera presets and Reset view, Onion skin, Compare with:
:mod:`server.editor.panels.view_options`), then the tabs of
:data:`TABS`: *Edit* (kick fields, the element table, the selected element's fields; a walk-kick
file's step table and step sequence instead), *Plots*,
*Check*, *Simulate*, *File* and *Live* (the robot walking in MuJoCo: its own module,
:mod:`server.editor.live`).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numpy as np
import viser

from designer.errors import KickDesignerError
from designer.kick.io import Kick
from designer.motion.trajectory import Trajectory
from designer.preview.standing_motion import played_kick
from designer.robot.platform import list_robots, load_robot
from designer.validate.report import Report

from ..memory import release_soon
from ..simulation import SimOutcome
from ..store import StoreError
from ..viser_adapter import client_of, request_path
from .common import PAGE_SCRIPT as EDITOR_SCRIPT
from .common import element_at, kick_from_path
from .compared import Compared
from .context import EditorContext
from .inputs import enforce_rules
from .live import LIVE_KEYS_SCRIPT, LivePanel
from .markdown import md
from .panels.check import Check
from .panels.compare import ComparePanel
from .panels.element import ElementPanel
from .panels.export import ExportPanel
from .panels.figure6 import Figure6Plots
from .panels.files import Files
from .panels.gizmo_options import GizmoOptions
from .panels.header import Header
from .panels.kick_table import KickTable
from .panels.plots import PLOT_CURSOR_SCRIPT, Plots
from .panels.robustness import RobustnessPanel
from .panels.simulate import Simulate
from .panels.tune import TunePanel
from .panels.via_poses import ViaPoses
from .panels.view_options import ViewOptions
from .panels.walk_steps import WalkSteps
from .player import BLOCKS_SCRIPT, Player
from .scene import RobotView
from .session import EditError, EditorSession
from .sim_markdown import play_readout

PAGE_SCRIPT = EDITOR_SCRIPT + LIVE_KEYS_SCRIPT + PLOT_CURSOR_SCRIPT + BLOCKS_SCRIPT
"""Everything the designer adds to viser's page: the editor's scripts, the Live tab's keys and
the plots' time cursor."""


class EditorTab:
    """The GUI, scene and session of one browser tab."""

    def __init__(
        self,
        client: viser.ClientHandle,
        ctx: EditorContext,
        wanted: tuple[str, str] | None = None,
    ) -> None:
        self.client = client
        self.ctx = ctx
        self.lock = threading.RLock()
        self.closed = threading.Event()
        with self.lock:  # a callback (its input's message can come at once) waits for the tab
            self._build(client, wanted)

    def _build(self, client: viser.ClientHandle, wanted: tuple[str, str] | None) -> None:
        """Make the tab's scene, panels and first view (under the tab lock)."""
        self.session, opening_problem = self._initial_session(wanted)
        self._played: tuple[Kick, Trajectory] | None = None  # a preview kick's played motion
        client.scene.set_up_direction("+z")
        self.view = RobotView(client, self.session.robot, self._on_gizmo, self._on_via)
        self.view.frame(self.session.preview(validate=False).traj)
        gui = client.gui
        gui.configure_theme(control_width="large", dark_mode=False)
        self.header = Header(self)
        self.rules = enforce_rules(gui, self._refused, self.closed)
        self.player = Player(self)
        self.view_options = ViewOptions(self)
        tabs = gui.add_tab_group()
        with tabs.add_tab("Edit", viser.Icon.PENCIL):
            self.kick_table = KickTable(self)
            self.gizmo_options = GizmoOptions(self)
            self.via_poses = ViaPoses(self)
            self.element = ElementPanel(self)
            self.walk_steps = WalkSteps(self)
        with tabs.add_tab("Plots", viser.Icon.CHART_LINE):
            self.plots = Plots(self)
            self.figure6 = Figure6Plots(self)  # a preview kick's Fig. 6 (hidden otherwise)
        with tabs.add_tab("Check", viser.Icon.CHECKLIST):
            self.check = Check(self)
        with tabs.add_tab("Simulate", viser.Icon.BALL_FOOTBALL):
            self.simulate = Simulate(self)
            self.robustness = RobustnessPanel(self)
            self.compare = ComparePanel(self)
            self.tune = TunePanel(self)
        with tabs.add_tab("File", viser.Icon.FOLDER):
            self.files = Files(self)
            self.export = ExportPanel(self)
        with tabs.add_tab("Live", viser.Icon.WALK):
            self.live = LivePanel(self)
        self.refresh()
        if opening_problem:
            self.say(opening_problem, error=True)

    def _initial_session(self, wanted: tuple[str, str] | None) -> tuple[EditorSession, str]:
        """The session on the kick asked for (``wanted``: the page's address, ``/kick/ROBOT/NAME``,
        where ``/open`` links redirect; else the default), or a new kick and the reason the one
        asked for could not be opened."""
        wanted = wanted or (self.ctx.default_robot, self.ctx.default_kick)
        try:
            return EditorSession.open(self.ctx.store, *wanted, robots_dir=self.ctx.robots_dir), ""
        except (StoreError, KickDesignerError) as exc:
            problem = exc.message if isinstance(exc, StoreError | EditError) else str(exc)
            robot_id = wanted[0] if wanted[0] in list_robots(self.ctx.robots_dir) else None
            robot_id = robot_id or list_robots(self.ctx.robots_dir)[0]
            robot = load_robot(robot_id, self.ctx.robots_dir)
            session = EditorSession.blank(robot, robots_dir=self.ctx.robots_dir)
            return session, f"{wanted[0]}/{wanted[1]} not opened: {problem}"

    # ------------------------------------------------------------------ callback plumbing

    def guard(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        """Run a callback under the tab lock; user-visible errors become messages. Once the tab
        is closed, callbacks still queued (a flood of GUI messages) do nothing."""

        def cb(event: Any) -> None:
            if self.closed.is_set():
                return
            with self.lock:
                if self.closed.is_set():
                    return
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

    def on_input(self, fn: Callable[[Any], None]) -> Callable[[Any], None]:
        """A callback for an input: acts only on the user's changes, not the server's."""

        def cb(event: Any) -> None:
            if event.client is None:
                return
            fn(event.target.value)
            self.say("")  # an edit went through: a refusal or note said before is no longer true
            self.refresh()

        return self.guard(cb)

    def _refused(self, message: str) -> None:
        """An update the page sent that broke its input's rules (:mod:`server.editor.inputs`):
        said (the field is put back by the check itself)."""
        with self.lock:
            self.say(message, error=True)

    def say(self, text: str, error: bool = False) -> None:
        """Show a message in the header (and as a notification for errors)."""
        self.header.say(text, error)

    @property
    def last_message(self) -> str:
        return self.header.last_message

    def edit_field(self, path: str, value: Any) -> float:
        """Set a field of the selected element (see :meth:`ElementPanel.edit`); returns the
        edit-to-preview time, s."""
        return self.element.edit(path, value)

    # ------------------------------------------------------------------ refresh

    def refresh(self, validate: bool = True, validation_follows: bool = False) -> None:
        """Regenerate and redraw: plots, robot, markers, path, gizmos, table, fields, the
        simulation panel (marked out of date after an edit) and every field showing the name.
        With ``validate``, or ``validation_follows`` (the caller validates next), the COM/ZMP
        plots of a kick not validated yet are left to :meth:`validated`: drawn once, with the
        multibody ZMP."""
        s = self.session
        preview = s.preview(validate=False)
        traj = preview.traj
        later = (validate or validation_follows) and preview.report is None
        with self.client.atomic():
            self.player.set_range(self.timeline_end(), traj.rate)
            self.plots.update(com=not (later and self.plots.shows_multibody_zmp()))
            self.figure6.update()
            self.view.show_path(s.kick, traj)
            if preview.walk is not None:  # a walk-kick: no element poses to drag
                self.view.ball.position = preview.walk.ball
                self.view.hide_gizmos()
                self.view.show_via_path(s.kick, traj, None)
            else:
                self.view.place_ball(s.kick, traj)
                self.via_poses.update()  # the via pose picked, before the handles are placed
                self.view.place_gizmos(s.kick, s.selected)
                self.view.show_via_path(s.kick, traj, s.selected)
            self.view_options.update()
            self.show_time(self.player.t)
            self.kick_table.update()
            self.element.update()
            self.walk_steps.update()
            if preview.walk is not None:
                self.via_poses.update()  # hidden
            self.kick_table.update_kick_fields()
            self.header.update()
            self.simulate.update()
            self.files.follow_name()
        self.client.flush()
        if validate:
            self.refresh_validation()

    def refresh_validation(self) -> None:
        """Validate the kick and show the report (the Check panel, then :meth:`validated`)."""
        self.check.refresh()

    # ------------------------------------------------------------------ events between panels

    def validated(self, report: Report) -> None:
        """The Check panel judged the kick: the element table counts the problems, the
        element's fields mark the errors, the header shows the validity, the plots the
        multibody ZMP the report judged; the timeline's blocks and the comparison's table
        follow the kick here, after its preview is shown (the preview is what an edit waits
        for)."""
        self.plots.validated()
        self.player.show_blocks(self.session.kick, self.session.selected)
        self.view_options.show_table()
        self.kick_table.update(report.errors + report.warnings)
        self.element.mark(report.errors)
        self.header.update(report)

    def time_moved(self) -> None:
        """The timeline moved (scrub or playback): the table marks the element playing."""
        self.kick_table.update()

    def save(self) -> None:
        """Save the kick (the header's Save: the File panel saves)."""
        self.files.save()
        self.view_options.list_sources()

    def simulated(self, outcome: SimOutcome) -> None:
        """A simulation finished: the View folder keeps it to compare with."""
        self.view_options.add_run(outcome)

    @property
    def time(self) -> float:
        """The timeline's time, s (the player's)."""
        return self.player.t

    @time.setter
    def time(self, t: float) -> None:
        self.player.t = t

    @property
    def compared(self) -> Compared | None:
        """The kick compared (the View folder's *Compare with*)."""
        return self.view_options.compared

    @property
    def sim_outcome(self) -> SimOutcome | None:
        """The Simulate panel's last outcome on this kick."""
        return self.simulate.outcome

    def sim_visible(self) -> bool:
        """True when the simulated robot is shown: asked for, and simulated on this kick."""
        return self.simulate.visible()

    def select(self, i: int) -> None:
        """Select element ``i`` and move the timeline to its end, where the robot stands in the
        element's target poses: the gizmos sit on the bodies they move."""
        if not self.session.kick.elements:
            return  # a walk-kick: its steps are not elements
        self.session.select(i)
        self.player.t = self.element_end(self.session.selected)
        self.refresh()

    def element_end(self, i: int) -> float:
        """The end time of element ``i``, s."""
        return float(self.session.preview(validate=False).traj.boundaries[i + 1])

    def timeline_end(self) -> float:
        """The timeline's end, s: the kick, or the simulated recording when it is shown."""
        end = float(self.session.preview(validate=False).traj.t[-1])
        o = self.simulate.outcome
        if self.sim_visible() and o is not None and o.t is not None:
            end = max(end, float(o.t[-1]))
        return end

    def show_time(self, t: float) -> None:
        """Show time ``t`` (s, up to the timeline's end): the preview at its sample (its last
        after the kick's end) and the simulated robot and ball when shown."""
        s = self.session
        preview = s.preview(validate=False)
        traj = preview.traj
        t = float(np.clip(t, 0.0, self.timeline_end()))
        k = int(np.clip(round(t * traj.rate), 0, len(traj.t) - 1))
        o = self.simulate.outcome
        if self.sim_visible() and o is not None and o.t is not None:
            j = int(np.clip(np.searchsorted(o.t, t), 0, len(o.t) - 1))
            self.view.show_sim(
                o.qpos[j] if o.qpos is not None else None, o.ball[j] if o.ball is not None else None
            )
            if self.player.following and o.ball is not None:
                self.view.follow(self.view.sim_ball.position)  # the ball as drawn
        else:
            self.view.show_sim(None, None)
        self.view_options.show_time(t)
        if self.view_options.preset == "follow kick foot" and not self.player.following:
            self.view.follow_foot(s.kick, traj, k)
        e = int(traj.element[k])
        after = " (after the kick: the simulated ball rolls on)" if t > traj.t[-1] + 1e-9 else ""
        if preview.walk is not None:
            support = preview.walk.support_at(k)
            self.view.show_sample(s.kick, traj, k, support)
            played = play_readout(o, t) if self.sim_visible() and o is not None else None
            if played is not None:  # the recorded play, on its own clock and steps
                self.player.show(t, md("t = {:.2f} s · play: {}", t, played))
                return
            step = preview.walk.steps[e].name
            self.player.show(
                t, md("t = {:.2f} s · step **{}** {} ({} support){}", t, e, step, support, after)
            )
            return
        shown = self.drawn(s.kick, traj)  # the kinematic preview, beside the simulation
        self.view.show_sample(
            s.kick, shown, int(np.clip(round(t * shown.rate), 0, len(shown.t) - 1))
        )
        e = element_at(traj.boundaries, t)
        label = s.kick.elements[e].label or ""
        self.player.show(t, md("t = {:.2f} s · element **{}** {}{}", t, e, label, after))

    def drawn(self, kick: Kick, traj: Trajectory) -> Trajectory:
        """The samples the robot is drawn from: ``traj``, but for a ``preview`` kick what the
        hybrid controller plays of its elements from standing
        (:func:`designer.preview.standing_motion.played_kick`, on the element table's clock;
        computed once per kick): its element poses are the walk's posture plus a change, relative to
        the support foot, and solved at the platform's stance height they stretch the legs."""
        if kick.type != "preview":
            return traj
        if self._played is None or self._played[0] is not kick:
            try:
                played = played_kick(kick, self.session.robot)
            except KickDesignerError:  # the controller refuses it: Check says why
                played = traj
            self._played = (kick, played)
        return self._played[1]

    # ------------------------------------------------------------------ session changes

    def replace_session(self, session: EditorSession) -> None:
        """Edit ``session`` from now on (Open, New): the simulation and robustness results
        are dropped (and the comparison when the robot changes), time is 0."""
        old_robot = self.session.robot
        self.session = session
        self.simulate.forget()
        self.robustness.forget()
        self.view_options.list_sources()
        self.tune.forget()
        self.player.t = 0.0
        if session.robot is not old_robot:
            self.robot_changed()
        else:
            self.view.frame(session.preview(validate=False).traj)
        self.refresh()

    def robot_changed(self) -> None:
        """Rebuild what depends on the robot: its scene (framed by the camera), the joint
        picker, the robot picker."""
        self.view.build(self.session.robot)
        self.view.frame(self.session.preview(validate=False).traj)
        self.player.robot_changed()
        self.element.robot_changed()
        self.compare.forget()
        self.view_options.forget()
        self.view_options.drop_runs()
        self.plots.robot_changed()
        self.files.robot_changed()
        self.export.robot_changed()
        self.live.robot_changed()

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
                self.view.drop_drags()
                self.view.place_gizmos(s.kick, s.selected)  # snap back: refused, visibly
            if phase == "end":
                s.end_gesture()
            self.refresh(validate=phase == "end")

    def _on_via(self, k: int, phase: str, pose: tuple[float, ...] | None) -> None:
        """A via handle's event: a click picks via pose ``k``; a drag moves it (one undo step)."""
        with self.lock:
            if self.closed.is_set():
                return
            s = self.session
            if phase in ("click", "start"):
                s.end_gesture()
                if k < len(s.kick.elements[s.selected].via):
                    self.via_poses.picked(k)
                return
            assert pose is not None
            try:
                s.set_via(s.selected, k, pose, coalesce=("via", s.selected, k))
                self.say("")
            except EditError as exc:
                self.say(exc.message, error=phase == "end")
                self.view.drop_drags()
                self.view.place_vias(s.kick.elements[s.selected])  # snap back: refused
            if phase == "end":
                s.end_gesture()
            self.refresh(validate=phase == "end")

    # ------------------------------------------------------------------ teardown

    def close(self) -> None:
        self.closed.set()  # first: queued callbacks and the tab's threads see it at once
        self.player.stop()
        self.live.close()
        self.simulate.cancel()  # a running simulation starts no further trial, a video no frame
        self.robustness.cancel()  # nor a robustness grid a further run
        self.compare.cancel()  # nor a comparison a further play
        self.tune.cancel()  # nor a study a further candidate
        self.check.cancel()  # nor the least-duration search a further generation


def requested_kick(server: viser.ViserServer, client: viser.ClientHandle) -> tuple[str, str] | None:
    """The kick named by the address ``client``'s page was opened at (``/kick/<robot>/<name>``:
    viser's client opens its websocket at its page's path), else None."""
    path = request_path(server, client.client_id)
    return kick_from_path(path) if path is not None else None


def tell_tab(server: viser.ViserServer, ctx: EditorContext, connection: object, text: str) -> None:
    """Show ``text`` as an error in the tab whose websocket is ``connection`` (as viser holds
    it), if that tab is still open."""
    client_id = client_of(server, connection)
    with ctx.lock:
        tab = ctx.tabs.get(client_id) if client_id is not None else None
    if tab is not None:
        tab.guard(lambda _: tab.say(text, error=True))(None)


def install(server: viser.ViserServer, ctx: EditorContext) -> None:
    """Give every tab that connects to ``server`` its own :class:`EditorTab`."""

    @server.on_client_connect
    def _(client: viser.ClientHandle) -> None:
        tab = EditorTab(client, ctx, requested_kick(server, client))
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
            del tab
            release_soon()  # what the tab held, back to the operating system
