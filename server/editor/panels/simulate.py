"""The Simulate tab: simulate the kick in MuJoCo (and randomised trials) in a worker thread,
within the server's compute slots and work limits, then play the simulated robot and ball back
beside the preview. A walk-kick file or a preview kick is played as ``kick-designer play``
plays it (:func:`server.simulation.run_play`: from 0.5 m before the ball, walk to it, align,
kick inside the walk or with the hybrid controller; randomised plays with Trials > 1), recorded:
the robot walking to the ball and kicking is played back in the scene on the timeline (the
play's clock, from its first command), its runs listed and any one played back again or
rendered to a video, as a simulation's.

The ball and the surface (records of ``robots/balls.toml`` and ``robots/surfaces.toml``, the
robot's platform's by default) are chosen as ``simulate --ball/--surface`` chooses them
(:meth:`designer.robot.platform.Robot.field_named`) and go with the simulation, its trials and
its playback; *Distance with its uncertainty* runs ``simulate --uncertainty``'s function (a
walk-kick's or preview kick's: ``play --uncertainty``'s; :func:`server.simulation.run_uncertainty`)
on them, in a compute slot, cancelable."""

from __future__ import annotations

import base64
import tempfile
import threading
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import viser

from designer.errors import CancelledError
from designer.kick.io import Kick
from designer.kick.playable import check_playable
from designer.motion.trajectory import Trajectory
from designer.robot.platform import Robot
from designer.robot.playing_field import load_balls, load_surfaces
from designer.sim.render import frame_times, write_video
from designer.sim.uncertainty import uncertainty_runs
from designer.sim.world import scene_for

from ... import simulation
from .. import sim_markdown
from ..background import PanelRun, Progress, RunPanel
from ..common import add_help, add_markdown, set_html, set_markdown
from ..contract import TabApi
from ..markdown import EMPTY, Markdown, code, md
from ..session import EditError

VIDEO_SIZES: dict[str, tuple[int, int]] = {
    "320 × 240": (320, 240),
    "480 × 360": (480, 360),
    "640 × 480": (640, 480),
}
"""The video sizes offered (px): software OpenGL draws a 480 × 360 frame in about 0.3 s."""
DEFAULT_VIDEO_SIZE = "480 × 360"
VIDEO_FPS = 25.0
MAX_INLINE_VIDEO_BYTES = 4 * 1024 * 1024
"""A video up to this size is also shown in the page (sent once more, inline); larger ones are
only downloaded."""


@dataclass(frozen=True)
class SimulateHandles:
    ball: viser.GuiDropdownHandle[str]
    surface: viser.GuiDropdownHandle[str]
    trials: viser.GuiNumberHandle[int]
    seed: viser.GuiNumberHandle[int]
    run: viser.GuiButtonHandle
    cancel: viser.GuiButtonHandle
    progress: Any  # viser.GuiProgressBarHandle (not exported by viser)
    show: viser.GuiCheckboxHandle
    stale: viser.GuiMarkdownHandle
    result: viser.GuiMarkdownHandle
    legend: viser.GuiMarkdownHandle
    runs: viser.GuiMarkdownHandle
    run_pick: viser.GuiDropdownHandle[str]
    play_run: viser.GuiButtonHandle
    spread: viser.GuiButtonHandle
    spread_cancel: viser.GuiButtonHandle
    spread_progress: Any
    spread_result: viser.GuiMarkdownHandle
    video_size: viser.GuiDropdownHandle[str]
    render: viser.GuiButtonHandle
    render_cancel: viser.GuiButtonHandle
    render_progress: Any
    video_status: viser.GuiMarkdownHandle
    video_download: viser.GuiButtonHandle
    video: viser.GuiHtmlHandle


@dataclass(frozen=True)
class Video:
    """A rendered video: the MP4's bytes, its file name and what it shows."""

    data: bytes
    name: str
    frames: int
    shows: str


class Simulate(RunPanel):
    """The simulation of one tab: its outcome, whether it is shown, its background runs (the
    simulation or a trial's playback; the video)."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        self.outcome: simulation.SimOutcome | None = None
        self.show = False
        self.video: Video | None = None
        self.balls: dict[str, str] = {}
        """The ball picker's labels → record ids (:meth:`list_field`); so ``surfaces``."""
        self.surfaces: dict[str, str] = {}
        self.spread_kick: Kick | None = None
        """The kick the distance with its uncertainty shown was computed on (None: none)."""
        gui = tab.client.gui
        self.h = _handles(gui)
        h = self.h
        self.job: PanelRun[Any] = PanelRun(
            tab, "simulation", h.run, h.cancel, h.progress, h.result, None, also=(h.play_run,)
        )
        self.video_job: PanelRun[Video] = PanelRun(
            tab, "video", h.render, h.render_cancel, h.render_progress, h.video_status, None
        )
        self.spread_job: PanelRun[Any] = PanelRun(
            tab, "uncertainty", h.spread, h.spread_cancel, h.spread_progress, h.spread_result, None
        )
        self.list_field()
        h.run.on_click(tab.guard(lambda _: self.start()))
        h.cancel.on_click(tab.guard(lambda _: self.job.cancel()))
        h.play_run.on_click(tab.guard(lambda _: self.play_back(self.picked())))
        h.render.on_click(tab.guard(lambda _: self.render()))
        h.render_cancel.on_click(tab.guard(lambda _: self.video_job.cancel()))
        h.spread.on_click(tab.guard(lambda _: self.start_uncertainty()))
        h.spread_cancel.on_click(tab.guard(lambda _: self.spread_job.cancel()))
        h.video_download.on_click(tab.guard(lambda _: self.download_video()))
        h.show.on_update(tab.guard(self._on_show))

    def cancel(self) -> None:
        """Start no further part of the simulation or the video (the tab closes, or Cancel)."""
        self.job.cancel()
        self.video_job.cancel()
        self.spread_job.cancel()

    def forget(self) -> None:
        """Drop the outcome, its result, runs and video (another kick or robot was opened): a
        simulation or video still running is cancelled and shows nothing."""
        self.job.clear()
        self.video_job.clear()
        self.spread_job.clear()
        self.spread_kick = None
        self.list_field()
        self.outcome = None
        self.show = False
        self.video = None
        h = self.h
        h.show.value = False
        set_html(h.video, "")
        h.video.visible = h.video_download.visible = False
        self._show_runs()
        self.update()

    def list_field(self) -> None:
        """List the balls and surfaces of the robot's platforms folder in the pickers, each
        set to the robot's own (its platform's ``[ball]`` and ``[surface]``)."""
        robot = self.tab.session.robot
        root = robot.folder.parent
        self.balls = {sim_markdown.ball_label(b): k for k, b in load_balls(root).items()}
        self.surfaces = {sim_markdown.surface_label(v): k for k, v in load_surfaces(root).items()}
        h = self.h
        h.ball.options = tuple(self.balls)
        h.ball.value = sim_markdown.ball_label(robot.ball)
        h.surface.options = tuple(self.surfaces)
        h.surface.value = sim_markdown.surface_label(robot.surface)

    def field_robot(self) -> Robot:
        """The tab's robot on the ball and surface picked (``simulate --ball/--surface``)."""
        h = self.h
        ball, surface = self.balls.get(h.ball.value), self.surfaces.get(h.surface.value)
        if ball is None or surface is None:
            raise EditError(f"pick a ball and a surface of the lists (got {h.ball.value!r})")
        return self.tab.session.robot.field_named(ball, surface)

    def visible(self) -> bool:
        """True when the simulated robot is shown: asked for, and simulated on this kick."""
        o = self.outcome
        return self.show and o is not None and o.t is not None and o.kick == self.tab.session.kick

    def update(self) -> None:
        """Mark the result (and the distance with its uncertainty) out of date when the kick
        changed since it was simulated."""
        o = self.outcome
        kick = self.tab.session.kick
        stale = o is not None and o.kick != kick
        notes = []
        if stale:
            notes.append(
                "**Out of date**: the kick changed since this simulation (its robot and ball are "
                "hidden); Simulate again, or Undo back to the simulated kick."
            )
        if self.spread_kick is not None and self.spread_kick != kick:
            notes.append(
                "**Out of date**: the distance with its uncertainty below is of the kick "
                "before your edits."
            )
        set_markdown(self.h.stale, Markdown("\n\n".join(notes)))
        self.h.render.disabled = (
            o is None or o.recording is None or stale or self.video_job.running()
        )

    def _runner(
        self, robot: Robot, trials: int, traj: Trajectory
    ) -> tuple[Callable[..., simulation.SimOutcome], str]:
        """The run for the tab's kick on ``robot`` (refused when it cannot be run so, or
        beyond the work limits) and what it is called: a walk-kick file or a preview kick
        played from the walk as ``kick-designer play`` plays it (as the Live tab and Compare
        do), recorded; a stationary kick simulated from its trajectory ``traj`` (validated,
        generated once)."""
        kick = self.tab.session.kick
        if kick.is_walk_kick or kick.type == "preview":
            simulation.check_play_work(kick, robot, trials)
            what = (
                f"play(s) of {kick.name}: walking to the ball "
                f"{simulation.PLAY_APPROACH_M:g} m ahead, aligning, kicking"
            )
            return simulation.run_play, what
        check_playable(kick)  # refusals are shown by the caller (tab.guard)
        simulation.check_work(kick, trials)
        return partial(simulation.run, trajectory=traj), "simulation(s)"

    def start(self) -> None:
        """Start the simulation in a worker thread (refused, with the reason, when invalid,
        not playable, beyond the work limits or when every compute slot is busy)."""
        tab = self.tab
        h = self.h
        if self.running():
            tab.say("a simulation is already running")
            return
        preview = tab.session.preview()
        report = preview.report
        if report is not None and not report.ok:
            tab.say("the kick is invalid: fix the errors in Check before simulating", True)
            return
        kick, robot = tab.session.kick, self.field_robot()
        trials = int(h.trials.value)
        seed = int(h.seed.value)
        runner, what = self._runner(robot, trials, preview.traj)
        parts = simulation.runs_for(trials)

        def compute(
            progress: Progress, cancel: threading.Event, _: bool
        ) -> tuple[simulation.SimOutcome, None]:
            done = 0

            def fraction(f: float) -> None:
                nonlocal done
                now = round(f * parts)
                progress(now - done)
                done = now

            outcome = runner(
                kick, robot, trials=trials, seed=seed, progress=fraction, cancel=cancel
            )
            return outcome, None

        def finish(outcome: simulation.SimOutcome, _: bytes | None) -> Markdown:
            self.outcome = outcome
            tab.simulated(outcome)
            if robot is tab.session.robot:  # the library keeps the robot's own ball's figures
                tab.ctx.store.save_result_if_unchanged(kick, outcome.summary())
            tab.view.size_sim_ball(robot.ball.radius_m)
            if outcome.t is not None:
                h.show.value = True
                self.show = True
                tab.time = 0.0
            self._show_runs()
            tab.refresh(validate=False)
            return sim_markdown.outcome_markdown(outcome)

        self.job.start(parts, what, compute, finish, "")

    def start_uncertainty(self) -> None:
        """Run the kick at both ends of every ranged figure on the ball and surface picked
        (``simulate --uncertainty``, a walk-kick's or preview kick's plays as ``play
        --uncertainty``: several simulations) in a worker thread in a compute slot, then show
        its line; refused, with the reason, for an invalid kick or beyond the work bound."""
        tab = self.tab
        kick = tab.session.kick
        preview = tab.session.preview()
        if preview.report is not None and not preview.report.ok:
            tab.say("the kick is invalid: fix the errors in Check before simulating", True)
            return
        if not (kick.is_walk_kick or kick.type == "preview"):
            check_playable(kick)
        robot = self.field_robot()
        simulation.check_uncertainty_work(kick, robot)

        def compute(
            progress: Progress, cancel: threading.Event, _: bool
        ) -> tuple[simulation.Uncertainty, None]:
            u = simulation.run_uncertainty(kick, robot, progress, cancel, trajectory=preview.traj)
            return u, None

        def finish(u: simulation.Uncertainty, _: bytes | None) -> Markdown:
            self.spread_kick = kick
            self.update()
            return sim_markdown.uncertainty_markdown(u, robot.ball, robot.surface)

        runs = uncertainty_runs(robot)
        self.spread_job.start(
            runs, "simulations (each ranged figure at both ends)", compute, finish, ""
        )

    # ------------------------------------------------------------------ runs

    def _show_runs(self) -> None:
        """The table of runs and the picker of the run to play back (with trials only)."""
        o = self.outcome
        h = self.h
        has_trials = o is not None and bool(o.trials)
        set_markdown(h.runs, sim_markdown.trials_markdown(o) if o is not None else EMPTY)
        h.run_pick.visible = h.play_run.visible = has_trials
        if o is not None and has_trials:
            labels = self.run_labels()
            h.run_pick.options = tuple(labels)
            shown = next(k for k, v in labels.items() if v == o.shown)
            h.run_pick.value = shown

    def run_labels(self) -> dict[str, int | None]:
        """The runs to play back, by label: the unperturbed run (None), then trial i (0-based
        index, labelled from 1)."""
        o = self.outcome
        if o is None:
            return {}
        out: dict[str, int | None] = {sim_markdown.run_label(o, None): None}
        for i in range(len(o.trials)):
            out[sim_markdown.run_label(o, i)] = i
        return out

    def picked(self) -> int | None:
        """The run picked for playback (None: the unperturbed run)."""
        labels = self.run_labels()
        if self.h.run_pick.value not in labels:
            raise EditError("pick a run to play back: Simulate with Trials > 1 first")
        return labels[self.h.run_pick.value]

    def play_back(self, index: int | None) -> None:
        """Re-simulate run ``index`` (a trial, from the seed and its index: the same
        perturbation and figures; None: the unperturbed run) recorded, in a worker thread in a
        compute slot, then play it in the scene on the timeline."""
        tab = self.tab
        o = self.outcome
        if o is None or o.kick is None:
            tab.say("nothing simulated yet: Simulate first", True)
            return
        if o.kick != tab.session.kick:
            tab.say("the kick changed since the simulation: Simulate again first", True)
            return
        robot = tab.session.robot
        label = sim_markdown.run_label(o, index)

        def compute(
            progress: Progress, cancel: threading.Event, _: bool
        ) -> tuple[simulation.SimOutcome, None]:
            if cancel.is_set():
                raise CancelledError("cancelled before the run started")
            again = simulation.replay(o, robot, index)
            progress(1)
            return again, None

        def finish(again: simulation.SimOutcome, _: bytes | None) -> Markdown:
            self.outcome = again
            h = self.h
            h.show.value = True
            self.show = True
            tab.time = 0.0
            self._show_runs()
            tab.refresh(validate=False)
            return md(
                "{}\n\n**Played back: {}** (re-simulated from seed {}); press Play or move the "
                "timeline.",
                sim_markdown.outcome_markdown(again),
                label,
                again.seed,
            )

        self.job.start(1, f"re-simulation of {label}", compute, finish, "")

    # ------------------------------------------------------------------ video

    def render(self) -> None:
        """Render the shown run (the simulated kick, or the trial played back) to an MP4 in a
        worker thread in a compute slot (cancelable, one frame at a time), then send it to the
        browser as a download and show it in the page."""
        tab = self.tab
        o = self.outcome
        if o is None or o.recording is None or o.kick != tab.session.kick:
            tab.say("nothing simulated on this kick: Simulate first, then Render video", True)
            return
        rec = o.recording
        robot = o.on_field(tab.session.robot)
        size = VIDEO_SIZES.get(self.h.video_size.value, VIDEO_SIZES[DEFAULT_VIDEO_SIZE])
        frames = len(frame_times(rec.t, VIDEO_FPS))
        label = sim_markdown.run_label(o, o.shown)
        suffix = "" if o.shown is None else f"_trial{o.shown + 1}"
        name = f"{robot.id}_{o.kick.name if o.kick else 'kick'}{suffix}.mp4"

        def compute(progress: Progress, cancel: threading.Event, _: bool) -> tuple[Video, None]:
            with tempfile.TemporaryDirectory(prefix="kick-video-") as folder:
                path = Path(folder) / "video.mp4"
                n = write_video(
                    path, scene_for(robot), rec, size, VIDEO_FPS, progress=progress, cancel=cancel
                )
                return Video(path.read_bytes(), name, n, label), None

        def finish(video: Video, _: bytes | None) -> Markdown:
            self.video = video
            self.download_video()
            h = self.h
            h.video_download.visible = True
            if len(video.data) <= MAX_INLINE_VIDEO_BYTES:
                b64 = base64.b64encode(video.data).decode("ascii")
                set_html(
                    h.video,
                    '<video controls loop muted playsinline style="width:100%" '
                    f'src="data:video/mp4;base64,{b64}"></video>',
                )
                h.video.visible = True
            return md(
                "**Video** of {}: {} frames, {} × {} px at {:g} fps, {:.0f} KiB; downloaded as {}",
                label,
                video.frames,
                size[0],
                size[1],
                VIDEO_FPS,
                len(video.data) / 1024,
                code(video.name),
            )

        w, h_ = size
        self.video_job.start(frames, f"frames ({w} × {h_} px)", compute, finish, "")
        self.update()

    def download_video(self) -> None:
        """Send the last rendered video to the browser as a file (saved at once)."""
        video = self.video
        if video is None:
            self.tab.say("no video rendered yet: Render video first", True)
            return
        self.tab.client.send_file_download(video.name, video.data, save_immediately=True)
        self.tab.say(f"downloaded {video.name} ({len(video.data) / 1024:.0f} KiB)")

    def _on_show(self, event: Any) -> None:
        if event.client is None:
            return
        self.show = bool(event.target.value) and self.outcome is not None
        self.tab.refresh(validate=False)


def _handles(gui: viser.GuiApi) -> SimulateHandles:
    """The Simulate tab's inputs, buttons and outputs, in the order shown."""
    return SimulateHandles(
        ball=gui.add_dropdown("Ball", ("",), initial_value=""),
        surface=gui.add_dropdown("Surface", ("",), initial_value=""),
        trials=gui.add_number("Trials", initial_value=1, min=1, max=20, step=1),
        seed=gui.add_number("Seed", initial_value=0, min=0, max=2**31 - 1, step=1),
        run=gui.add_button("Simulate", icon=viser.Icon.PLAYER_PLAY),
        cancel=gui.add_button("Cancel simulation", visible=False, color="red"),
        progress=gui.add_progress_bar(0.0, visible=False, animated=True),
        show=gui.add_checkbox(
            "Show simulated robot and ball (beside the preview)", initial_value=False
        ),
        stale=add_markdown(gui),
        result=add_markdown(gui),
        legend=add_help(gui, sim_markdown.LEGEND),
        runs=add_markdown(gui),
        run_pick=gui.add_dropdown("Run", (NOMINAL,), initial_value=NOMINAL, visible=False),
        play_run=gui.add_button("Play back this run", visible=False),
        spread=gui.add_button("Distance with its uncertainty", icon=viser.Icon.CHART_DOTS),
        spread_cancel=gui.add_button("Cancel uncertainty", visible=False, color="red"),
        spread_progress=gui.add_progress_bar(0.0, visible=False, animated=True),
        spread_result=add_markdown(gui),
        video_size=gui.add_dropdown(
            "Video size", tuple(VIDEO_SIZES), initial_value=DEFAULT_VIDEO_SIZE
        ),
        render=gui.add_button("Render video", icon=viser.Icon.MOVIE, disabled=True),
        render_cancel=gui.add_button("Cancel video", visible=False, color="red"),
        render_progress=gui.add_progress_bar(0.0, visible=False, animated=True),
        video_status=add_markdown(gui),
        video_download=gui.add_button("Download video", icon=viser.Icon.DOWNLOAD, visible=False),
        video=gui.add_html("", visible=False),
    )


NOMINAL = "nominal (unperturbed)"
