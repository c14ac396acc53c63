"""Table I of the paper in simulation: the approach of ``play`` with each of the three kick
controllers, randomised trials each (``kick-designer compare``; an editor view can call
:func:`compare` too).

Each controller plays its shipped kick file of the platform (:data:`SHIPPED`, in
``kicks/<robot>/``): the robot starts ``approach`` m from the ball, walks to it, aligns, kicks
and walks after the ball (:func:`designer.sim.play.play`). Trial ``i`` of seed ``s`` is the
same for the three controllers (the ball's bearing and the walk's perturbation of
:func:`designer.sim.play.trial_setup`), so they are compared on the same draws. All
``3 × trials`` plays go to one executor (:mod:`designer.sim.pool`: the local pool, or Ray) in
one batch. Distances m, times s; the paper's figures (its Table I) beside them.
"""

from __future__ import annotations

import io
import threading
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import KickDesignerError, WorkLimitError
from ..kick.io import Kick, dump_kick, load_kick
from ..limits import MAX_COMPARE_SIM_SECONDS, SIM_OVERHEAD_S
from ..preview.figure import figure6_png, hybrid_trace
from ..robot.platform import DEFAULT_ROBOTS_DIR, Robot
from . import pool
from .play import PlayResult, PlaySpec, check_play_kick, check_trials, play_seconds, run_play_trial
from .play import summarize as summarize_plays

CONTROLLERS = ("stationary", "walk_kick", "preview")
"""The paper's three controllers, in Table I's order (each also a kick ``type``)."""
SHIPPED = {
    "stationary": "front_right.json",
    "walk_kick": "walk_front_right.json",
    "preview": "preview_front_right.json",
}
"""The kick file each controller plays, in ``kicks/<robot>/``."""
PAPER = {
    "stationary": {"distance_m": 4.11, "start_time_s": 2.60, "total_time_s": 4.30},
    "walk_kick": {"distance_m": 1.88, "start_time_s": 0.70, "total_time_s": 0.95},
    "preview": {"distance_m": 2.92, "start_time_s": 0.70, "total_time_s": 0.97},
}
"""The paper's Table I (DARwIn-OP, on the field): mean distance m, start and total time s."""
LABELS = {"stationary": "stationary kick", "walk_kick": "walk-kick", "preview": "preview kick"}
DEFAULT_KICKS_DIR = DEFAULT_ROBOTS_DIR.parent / "kicks"


class CompareError(KickDesignerError):
    """The comparison cannot run (a missing or wrong kick file; the message names it)."""


def shipped_paths(robot_id: str, kicks_dir: Path | None = None) -> dict[str, Path]:
    """Where each controller's kick file (:data:`SHIPPED`) of ``robot_id`` lies in
    ``kicks_dir`` (default the shipped ``kicks/``)."""
    folder = (kicks_dir or DEFAULT_KICKS_DIR) / robot_id
    return {controller: folder / SHIPPED[controller] for controller in CONTROLLERS}


def shipped_kicks(robot: Robot, kicks_dir: Path | None = None) -> dict[str, Kick]:
    """The kick file of each controller (:data:`SHIPPED`) from ``kicks_dir/<robot>/`` (default
    the shipped ``kicks/``); :class:`CompareError` naming a file that is missing, unreadable or
    not of its controller's type."""
    out: dict[str, Kick] = {}
    for controller, path in shipped_paths(robot.id, kicks_dir).items():
        if not path.is_file():
            raise CompareError(f"{path}: no {LABELS[controller]} file for {robot.id}")
        try:
            kick = load_kick(path)
        except KickDesignerError as exc:
            raise CompareError(f"{path}: {exc}") from None
        out[controller] = kick
    return out


def check_kicks(robot: Robot, kicks: Mapping[str, Kick]) -> dict[str, Kick]:
    """``kicks`` if it has one kick per controller, each of its controller's type and playable
    on ``robot`` (:func:`designer.sim.play.check_play_kick`), else :class:`CompareError`."""
    missing = [c for c in CONTROLLERS if c not in kicks]
    if missing or set(kicks) - set(CONTROLLERS):
        raise CompareError(
            f"kicks: needs exactly one kick for each of {', '.join(CONTROLLERS)}"
            f" (missing: {', '.join(missing) or 'none'})"
        )
    for controller in CONTROLLERS:
        kick = kicks[controller]
        if kick.type != controller:
            raise CompareError(
                f"kicks.{controller}: {kick.name} has type {kick.type!r}, not {controller!r}"
            )
        check_play_kick(kick, robot)
    return {c: kicks[c] for c in CONTROLLERS}


def compare_seconds(kicks: Mapping[str, Kick], trials: int) -> float:
    """Simulated seconds ``trials`` plays of each kick may take at most (each play's bound,
    :func:`designer.sim.play.play_seconds`, plus the settle and the ball's roll,
    :data:`designer.limits.SIM_OVERHEAD_S`), or :class:`designer.errors.WorkLimitError`
    naming ``trials`` beyond :data:`designer.limits.MAX_COMPARE_SIM_SECONDS`."""
    each = sum(play_seconds(k) + SIM_OVERHEAD_S for k in kicks.values())
    seconds = each * trials
    if seconds > MAX_COMPARE_SIM_SECONDS:
        most = int(MAX_COMPARE_SIM_SECONDS // each)
        raise WorkLimitError(
            "trials",
            f"trials {trials}: {trials} × {len(kicks)} plays of at most {each:g} simulated s"
            f" together = {seconds:g} s; the limit is {MAX_COMPARE_SIM_SECONDS:g} s (at most"
            f" {most} trials)",
        )
    return seconds


@dataclass(frozen=True)
class Comparison:
    """The plays of each controller (:data:`CONTROLLERS`), in trial order."""

    robot: str
    trials: int
    seed: int
    approach_m: float
    kicks: dict[str, str]
    results: dict[str, tuple[PlayResult, ...]]
    executor: str = "pool"

    def summary(self, controller: str) -> dict[str, object]:
        """``controller``'s figures, shaped like ``simulate --trials --json`` (``trials``,
        ``falls``, ``distance_m``, ``start_time_s``, ``total_time_s``, ``wait_time_s`` with
        ``mean``, ``std``, ``n``, and ``runs``), with its ``kick`` and the ``paper``'s figures."""
        doc = summarize_plays(list(self.results[controller]))
        return {"kick": self.kicks[controller], **doc, "paper": dict(PAPER[controller])}

    def to_json(self) -> dict[str, object]:
        """``compare --json``: one object per controller (:meth:`summary`)."""
        return {c: self.summary(c) for c in CONTROLLERS}

    def distances(self, controller: str) -> list[float]:
        """The ball distances (m) of ``controller``'s plays that reached the alignment."""
        return [r.distance_m for r in self.results[controller] if r.distance_m is not None]

    def table(self) -> str:
        """The figures beside the paper's, as text (mean ± std over the trials)."""

        def ms(x: object, digits: int) -> str:
            if not isinstance(x, dict) or x.get("mean") is None:
                return "n/a"
            return f"{x['mean']:.{digits}f} ± {x['std']:.{digits}f}"

        head = (
            f"{'':<16}{'falls':>7}  {'distance m':>13}  {'start s':>13}  {'total s':>13}"
            f"   | paper: {'distance m':>10} {'start s':>8} {'total s':>8}"
        )
        lines = [
            f"{self.robot}: {self.trials} randomised trial(s) per controller (seed {self.seed},"
            f" ball {self.approach_m:g} m ahead at a bearing within ±30°, on {self.executor})",
            head,
        ]
        for c in CONTROLLERS:
            s = self.summary(c)
            p = PAPER[c]
            falls = f"{s['falls']}/{s['trials']}"
            lines.append(
                f"{LABELS[c]:<16}{falls:>7}  {ms(s['distance_m'], 2):>13}  "
                f"{ms(s['start_time_s'], 2):>13}  {ms(s['total_time_s'], 2):>13}   | "
                f"{'':7}{p['distance_m']:>10.2f} {p['start_time_s']:>8.2f}"
                f" {p['total_time_s']:>8.2f}"
            )
        st = self.summary("stationary")["distance_m"]
        pv = self.summary("preview")["distance_m"]
        if isinstance(st, dict) and isinstance(pv, dict) and st["mean"] and pv["mean"]:
            ratio = float(pv["mean"]) / float(st["mean"])
            lines.append(f"preview / stationary distance: {ratio:.2f} (paper 0.71)")
        return "\n".join(lines)


def compare(
    robot: Robot,
    trials: int = 20,
    seed: int = 0,
    *,
    kicks: Mapping[str, Kick] | None = None,
    approach: float = 0.5,
    executor: pool.Executor | None = None,
    jobs: int | None = None,
    progress: Callable[[int], Any] | None = None,
    cancel: threading.Event | None = None,
) -> Comparison:
    """Play each controller's kick (``kicks``, default :func:`shipped_kicks`) ``trials``
    randomised times on ``robot`` from ``approach`` m, at most ``jobs`` at a time on
    ``executor`` (default the local pool; ``jobs=1`` in this process). ``progress(1)`` as each
    play finishes; once ``cancel`` is set no further play starts
    (:class:`designer.errors.CancelledError`). Bounded by :func:`compare_seconds`."""
    check_trials(trials)
    chosen = check_kicks(robot, kicks if kicks is not None else shipped_kicks(robot))
    compare_seconds(chosen, trials)
    robots_dir = str(robot.folder.parent)
    specs = [
        PlaySpec(
            dump_kick(chosen[c]),
            robot.id,
            robots_dir,
            approach,
            seed,
            i,
            True,
            ball=robot.ball,
            surface=robot.surface,
        )
        for c in CONTROLLERS
        for i in range(trials)
    ]
    runner = executor or pool.LocalExecutor()
    runs = runner.map(
        run_play_trial, specs, jobs=jobs, progress=progress, cancel=cancel, what="plays"
    )
    results = {c: tuple(runs[k * trials : (k + 1) * trials]) for k, c in enumerate(CONTROLLERS)}
    return Comparison(
        robot=robot.id,
        trials=trials,
        seed=seed,
        approach_m=approach,
        kicks={c: chosen[c].name for c in CONTROLLERS},
        results=results,
        executor=runner.name,
    )


def figure8_png(comparison: Comparison) -> bytes:
    """The paper's Figure 8 as PNG bytes: box plots of the ball distances (m) of each
    controller's trials, the paper's means marked. Needs matplotlib (the ``plot`` extra);
    draws with the Agg canvas, never a window."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(7, 5), dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    data = [comparison.distances(c) for c in CONTROLLERS]
    labels = [f"{LABELS[c]}\n({comparison.kicks[c]})" for c in CONTROLLERS]
    ax.boxplot([d if d else [float("nan")] for d in data], tick_labels=labels)
    for k, c in enumerate(CONTROLLERS):
        ax.plot(
            k + 1, PAPER[c]["distance_m"], marker="D", color="tab:red", linestyle="none",
            label="paper (Table I)" if k == 0 else None,
        )  # fmt: skip
    ax.set_ylabel("ball distance, m")
    ax.set_title(
        f"{comparison.robot}: ball distance over {comparison.trials} randomised trials"
        " (paper Fig. 8)"
    )
    ax.grid(alpha=0.3, axis="y")
    ax.legend(loc="upper right", fontsize="small")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()


FIGURE6_WALK = (0.1, 0.0, 0.0, 3.0)
"""Figure 6's walk: 0.1 m/s forward for 3 s (vx m/s, vy m/s, vyaw rad/s, s)."""
FIGURE6_TRIGGER_S = 1.0
"""Figure 6's preview kick is triggered this long into the walk (s)."""


def figure6_of(robot: Robot, kick: Kick) -> bytes:
    """Figure 6 (:func:`designer.preview.figure.figure6_png`) of the preview ``kick`` from a
    walk at :data:`FIGURE6_WALK`, triggered at :data:`FIGURE6_TRIGGER_S`."""
    return figure6_png(hybrid_trace(robot, [FIGURE6_WALK], kick, FIGURE6_TRIGGER_S))


def figure6_path(plot: str | Path) -> Path:
    """Where ``--plot OUT.png`` puts Figure 6: ``OUT.figure6.png`` beside it."""
    p = Path(plot)
    return p.with_name(f"{p.stem}.figure6{p.suffix or '.png'}")
