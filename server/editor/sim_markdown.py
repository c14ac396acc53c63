"""The Simulate panel's markdown of a simulation (:class:`server.simulation.SimOutcome`): the
table of figures with units and a pass/fail colour, the trials' statistics, the table of runs,
the run picker's labels and a recorded play's readout. Text only, beside the panels: the
Simulate panel and the tab's timeline readout share it, and no panel imports a sibling.

Read from the typed results (:class:`designer.sim.result.SimResult`, a play's
:class:`designer.sim.play.PlayResult`) and the recording's steps; the model's names, warnings
and step names enter through :mod:`server.editor.markdown`'s :func:`~server.editor.markdown.md` and
:func:`~server.editor.markdown.text`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from designer.robot.playing_field import Ball, Surface
from designer.sim.play import PlayResult
from designer.sim.result import SimResult
from designer.sim.uncertainty import Uncertainty

from ..simulation import RunResult, SimOutcome
from .markdown import EMPTY, Markdown, join, md


def _word(word: str, colour: str) -> str:
    return f'<span style="color:{colour};font-weight:bold">{word}</span>'


PASS, WARN, FAIL = _word("pass", "#2b8a3e"), _word("near", "#d9480f"), _word("fail", "#c92a2a")
"""The result table's verdicts: a word in a colour (green, orange, red). Not emoji: headless
Chromium and many Linux desktops without a colour emoji font draw those as empty boxes."""

COP_MARGIN_BAR_M = 0.005
"""A single-support centre-of-pressure margin at or above this passes (issue 9's bar)."""

TILT_BAR_DEG = 2.0
"""A support-foot tilt at or below this passes (issue 9's bar: the foot stays flat)."""

LEGEND = Markdown(
    f"{PASS}: within the bar · {WARN}: near it (look closer) · {FAIL}: failed. Bars: no fall, "
    f"servo torque ≤ 100 % of stall, centre-of-pressure margin ≥ {COP_MARGIN_BAR_M * 1000:g} mm "
    f"and support-foot tilt ≤ {TILT_BAR_DEG:g}° through single support."
)
"""What the result table's verdict words mean: the Simulate tab's help (folded behind its
"?")."""

Row = tuple[str, str, Markdown]
"""(colour or "", figure, value with its unit and meaning) of a result table."""


def _finite(value: float | None) -> float | None:
    """``value``, or None when it is missing or not finite (as the figures' JSON has it)."""
    return None if value is None or not math.isfinite(value) else float(value)


def run_label(outcome: SimOutcome, index: int | None) -> str:
    """``nominal (unperturbed)`` or ``trial 3 (fell)``: a run as the panel's picker names it."""
    if index is None:
        return "nominal (unperturbed)" + (" (fell)" if outcome.result.fell else "")
    return f"trial {index + 1}" + (" (fell)" if outcome.trials[index].fell else "")


def perturbation_summary(p: dict[str, Any] | None) -> str:
    """One trial's perturbation (:meth:`designer.sim.perturb.Perturbation.to_json`) in a few
    words: the push, the ball's offset and bearing, friction and mass scale."""
    if not p:
        return "none"
    parts = []
    push = p.get("push")
    if isinstance(push, dict):
        fx, fy = (push.get("force_n") or [0.0, 0.0])[:2]
        parts.append(f"push {math.hypot(fx, fy):.1f} N at {push.get('time_s', 0.0):.2f} s")
    off = p.get("ball_offset_m") or [0.0, 0.0]
    parts.append(f"ball {off[0] * 100:+.1f}/{off[1] * 100:+.1f} cm")
    bearing = p.get("ball_bearing_deg")
    if isinstance(bearing, int | float):
        parts.append(f"{bearing:+.1f}°")
    friction = p.get("friction_scale")
    if isinstance(friction, int | float):
        parts.append(f"friction ×{friction:.2f}")
    mass = p.get("mass_scale_range")
    if isinstance(mass, list) and len(mass) == 2:
        parts.append(f"mass ×{mass[0]:.2f}–{mass[1]:.2f}")
    return ", ".join(parts)


def _unit(value: float | None, digits: int = 2) -> str:
    value = _finite(value)
    return "—" if value is None else f"{value:.{digits}f}"


def trials_markdown(outcome: SimOutcome) -> Markdown:
    """The table of runs: the unperturbed one, then each randomised trial (distance, direction,
    fell, start and total time), the one played back marked ▶; then each trial's perturbation."""
    if not outcome.trials:
        return EMPTY
    lines = [
        f"**Runs** (trials of seed {outcome.seed}; ▶ the one played back; pick one below to "
        "play it back)",
        "",
        "| | run | distance m | direction ° | fell | start s | total s |",
        "|---|---|---|---|---|---|---|",
    ]
    runs: list[tuple[int | None, RunResult]] = [(None, outcome.result)]
    runs += list(enumerate(outcome.trials))
    for index, r in runs:
        mark = "▶" if index == outcome.shown else ""
        name = "nominal" if index is None else f"trial {index + 1}"
        fell = f"{FAIL}: fell" if r.fell else "no"
        lines.append(
            f"| {mark} | {name} | {_unit(r.distance_m)} | {_unit(r.direction_deg, 1)} | "
            f"{fell} | {_unit(r.start_time_s)} | {_unit(r.total_time_s)} |"
        )
    lines += ["", "Perturbations (the nominal run has none):"]
    for i, r in enumerate(outcome.trials):
        ball = f"ball at {r.bearing_deg:+.1f}°; " if isinstance(r, PlayResult) else ""
        lines.append(f"- trial {i + 1}: {ball}{perturbation_summary(r.perturbation)}")
    return Markdown("\n".join(lines))  # numbers and the designer's words only


def _direction(deg: float | None) -> str:
    deg = _finite(deg)
    if deg is None:
        return "n/a"
    side = "left" if deg > 0.05 else ("right" if deg < -0.05 else "")
    return f"{abs(deg):.1f}° {side} of forward" if side else "straight forward (0.0°)"


def _launch_row(r: SimResult) -> list[Row]:
    """The strike's launch: speed and angle, and the foot's speed as it met the ball."""
    launch, angle = _finite(r.launch_speed_mps), _finite(r.launch_angle_deg)
    foot = _finite(r.foot_speed_mps)
    if launch is None or angle is None or foot is None:
        return []
    text = md("{:.2f} m/s at {:.1f}° up; the foot met it at {:.2f} m/s", launch, angle, foot)
    return [("", "Launch", text)]


def result_rows(r: SimResult) -> list[Row]:
    """The rows of one run's figures."""
    rows: list[Row] = []
    distance = _finite(r.distance_m)
    if distance is not None:
        rows.append(
            ("" if r.fell else PASS, "Distance", md("**{:.2f} m** (ball, start to rest)", distance))
        )
    rows.append(("", "Direction", Markdown(_direction(r.direction_deg))))
    speed = _finite(r.ball_speed_mps)
    if speed is not None:
        rows.append(
            ("", "Ball speed", md("{:.2f} m/s (on the ground, just after the strike)", speed))
        )
    rows += _launch_row(r)
    start = _finite(r.start_time_s)
    start_colour = "" if start is not None else FAIL
    rows.append(
        _seconds_row(start_colour, "Start time", start, "kick command → the strike", "no contact")
    )
    rows.append(_total_time_row(r, "kick command → settled in stance", "did not settle in stance"))
    rows.append(_fall_row(r))
    torque = _finite(r.max_torque_ratio)
    if torque is not None:
        where = md(", {}", r.max_torque_joint) if r.max_torque_joint else EMPTY
        saturated = "" if torque <= 1.0 else " (saturated: the servo could not follow)"
        value = md("{:.0f} % of stall{}{}", torque * 100, where, Markdown(saturated))
        rows.append((PASS if torque <= 1.0 else WARN, "Peak servo torque", value))
    cop = _finite(r.cop_margin_min_m)
    if cop is not None:
        colour = PASS if cop >= COP_MARGIN_BAR_M else (WARN if cop > 0 else FAIL)
        rows.append(
            (
                colour,
                "Balance margin",
                md(
                    "{:.1f} mm (centre of pressure inside the support sole's edge, single support)",
                    cop * 1000,
                ),
            )
        )
    tilt = _finite(r.support_tilt_max_deg)
    if tilt is not None:
        colour = PASS if tilt <= TILT_BAR_DEG else (WARN if tilt <= 2 * TILT_BAR_DEG else FAIL)
        rows.append((colour, "Support foot tilt", md("{:.1f}° max (0: flat on the ground)", tilt)))
    zmp = _finite(r.zmp_margin_min_m)
    if zmp is not None:
        value = md("{:.1f} mm (least, whole kick, both feet's polygon)", zmp * 1000)
        rows.append(("", "ZMP margin", value))
    return rows


def _table(rows: list[Row]) -> list[str]:
    return ["| | figure | value |", "|---|---|---|"] + [
        f"| {colour} | {name} | {value} |" for colour, name, value in rows
    ]


def markdown(outcome: SimOutcome) -> Markdown:
    """A kick's simulation as a designer reads it: a table of figures with units and a
    pass/fail colour, the setup, warnings, and the trials' statistics."""
    r = outcome.result
    if not isinstance(r, SimResult):
        return play_markdown(outcome)
    verdict = f"{FAIL}: the robot fell" if r.fell else f"{PASS}: the robot stood"
    lines = [f"**Simulation result** · {verdict}", "", *_table(result_rows(r)), ""]
    setup = [
        "DC-motor servos" if r.servo_model == "dc" else "ideal servos",
        "stabiliser on" if r.stabilized else "stabiliser off",
    ]
    if r.contact_body:
        setup.append(md("ball struck by {}", r.contact_body))
    lines.append("*" + ", ".join(setup) + "*")
    lines += ["", field_line(outcome)]
    lines += [md("- warning: {}", w) for w in r.warnings]
    lines += _trials_lines(outcome.stats)
    return Markdown("\n".join(lines))  # the model's names and the warnings escaped


def ball_label(ball: Ball) -> str:
    """A ball record as the picker lists it: its name, league and years."""
    return f"{ball.name}: {ball.league}, {ball.years}"


def surface_label(surface: Surface) -> str:
    """A surface record as the picker lists it: its name."""
    return surface.name


def field_line(outcome: SimOutcome) -> Markdown:
    """The ball and surface a simulation was played on (empty when unknown)."""
    ball, surface = outcome.field_ball, outcome.field_surface
    if ball is None or surface is None:
        return EMPTY
    return md(
        "*Ball*: {} ({:.0f} mm, {:.0f} g) · *surface*: {}",
        ball.name,
        ball.diameter_m * 1000,
        ball.mass_kg * 1000,
        surface.name,
    )


def uncertainty_markdown(u: Uncertainty, ball: Ball, surface: Surface) -> Markdown:
    """A kick's distance with its uncertainty (``simulate --uncertainty``'s line), on ``ball``
    and ``surface``, and each ranged figure's distances at its low and high end."""
    lines = [
        md("**Distance with its uncertainty**: {}", u.line()),
        "",
        md(
            "*{}* on *{}*; each figure at its low / high end, the rest nominal:",
            ball.name,
            surface.name,
        ),
        "",
        "| figure | low | high | distances (m) |",
        "|---|---|---|---|",
    ]
    for s in u.spreads:
        lines.append(
            md(
                "| {} | {:.4g} | {:.4g} | {:.2f} / {:.2f} |",
                s.name,
                s.low_value,
                s.high_value,
                s.low_m,
                s.high_m,
            )
        )
    if u.fixed:
        lines += ["", md("Not ranged on this robot (model values): {}", ", ".join(u.fixed))]
    return Markdown("\n".join(lines))


def _seconds_row(colour: str, name: str, seconds: float | None, meaning: str, missing: str) -> Row:
    """A row of a time: ``seconds`` (s, two decimals) with its ``meaning`` in brackets, or the
    text ``missing`` when there is none."""
    if seconds is None:
        return colour, name, Markdown(missing)
    return colour, name, md("{:.2f} s ({})", seconds, meaning)


def _total_time_row(r: RunResult, meaning: str, missing: str) -> Row:
    """The "Total time" row of a simulation's or a play's figures: passed when there is one,
    else failed if the robot fell, near the bar if it stood."""
    total = _finite(r.total_time_s)
    colour = PASS if total is not None else (FAIL if r.fell else WARN)
    return _seconds_row(colour, "Total time", total, meaning, missing)


def _fall_row(r: RunResult) -> Row:
    """The "Fall" row of a simulation's or a play's figures: none, or when it fell (s)."""
    if not r.fell:
        return PASS, "Fall", Markdown("none")
    fall_t = _finite(r.fall_time_s)
    return (
        FAIL,
        "Fall",
        md("**fell** at {:.2f} s", fall_t) if fall_t is not None else md("**fell**"),
    )


def play_rows(r: PlayResult) -> list[Row]:
    """The rows of one play's figures."""
    distance = _finite(r.distance_m)
    align = _finite(r.align_time_s)
    return [
        (
            "" if r.fell or distance is None else PASS,
            "Distance",
            md("**{:.2f} m** (ball, alignment to rest)", distance)
            if distance is not None
            else md("n/a"),
        ),
        ("", "Direction", Markdown(_direction(r.direction_deg))),
        (
            "" if align is not None else FAIL,
            "Aligned after",
            md("{:.2f} s of walking to the ball", align)
            if align is not None
            else md("never aligned"),
        ),
        _seconds_row(
            "" if r.kicked else FAIL,
            "Start time",
            _finite(r.start_time_s),
            "aligned → foot meets ball",
            "no contact",
        ),
        _total_time_row(r, "aligned → walking after the ball", "did not walk on"),
        _seconds_row(
            "",
            "Kick began",
            _finite(r.wait_time_s),
            "aligned → the kick's own motion",
            "not begun",
        ),
        _fall_row(r),
    ]


def play_markdown(outcome: SimOutcome) -> Markdown:
    """A walk-kick file's or a preview kick's play as a designer reads it: the setup, a table of
    figures with units and a verdict word in its colour, and the randomised plays' statistics."""
    r = outcome.result
    if not isinstance(r, PlayResult):
        return markdown(outcome)
    verdict = (
        f"{FAIL}: the robot fell"
        if r.fell
        else (f"{PASS}: kicked" if r.kicked else f"{FAIL}: never met the ball")
    )
    where = f" ({r.approach_m:.2f} m approach at {r.bearing_deg:+.0f}°)"
    preview = outcome.kick is not None and outcome.kick.type == "preview"
    how = "the hybrid controller's kick" if preview else "kick inside the walk"
    lines = [
        f"**Play**{where}: walk to the ball, align, {how} · {verdict}",
        "",
        *_table(play_rows(r)),
        "",
        field_line(outcome),
    ]
    lines += _trials_lines(outcome.stats, "plays")
    return Markdown("\n".join(lines))  # numbers and the designer's words only


def outcome_markdown(outcome: SimOutcome) -> Markdown:
    """:func:`play_markdown` for a walk-kick file's play, else :func:`markdown`."""
    return play_markdown(outcome) if isinstance(outcome.result, PlayResult) else markdown(outcome)


def _trials_lines(stats: dict[str, Any] | None, what: str = "trials") -> list[str]:
    """The randomised trials' (or plays') statistics (:func:`designer.sim.trials.summarize`'s
    document): falls, then mean ± std of each figure."""
    lines: list[str] = []
    if stats is not None:
        falls = stats.get("falls")
        fell_text = "1 fall" if falls == 1 else f"{falls} falls"
        kicked = stats.get("kicked")
        if isinstance(kicked, int):
            fell_text = f"{kicked} kicked, {fell_text}"
        lines.append("")  # a paragraph of its own, not a continuation of the last bullet
        lines.append(f"**{stats.get('trials')} randomised {what}**: {fell_text}")
        for key, name, unit in (
            ("distance_m", "distance", "m"),
            ("start_time_s", "start time", "s"),
            ("total_time_s", "total time", "s"),
            ("direction_deg", "direction", "°"),
        ):
            stat = stats.get(key)
            if isinstance(stat, dict):
                lines.append(f"- {name}: {_stats(stat, unit)}")
    return lines


def _stats(value: dict[str, Any], unit: str) -> str:
    """``2.10 ± 0.15 m (18 runs)`` from a statistic's mean, std and n."""
    mean, std, n = value.get("mean"), value.get("std"), value.get("n")
    if isinstance(mean, int | float) and isinstance(std, int | float):
        runs = f" ({n} runs)" if isinstance(n, int) else ""
        if n == 1:  # one run has no spread to show
            return f"{mean:.2f} {unit} (1 run)"
        return f"{mean:.2f} ± {std:.2f} {unit}{runs}"
    return "n/a (no run measured it)"


def play_readout(outcome: SimOutcome, t: float) -> Markdown | None:
    """What a recorded play is doing at ``t`` (s, the play's clock), from its own recorded
    steps and times (not the preview's clock): ``walking to the ball`` before the alignment,
    ``kicking`` until it walks on, then ``walking on``, and after the play's end ``the ball
    rolls on``; with the walk's step then, numbered from the play's first. None for an
    outcome without recorded steps."""
    steps = outcome.steps
    r = outcome.shown_result or outcome.result
    if steps is None or len(steps.t) == 0 or not isinstance(r, PlayResult):
        return None
    align, total = _finite(r.align_time_s), _finite(r.total_time_s)
    i = max(int(np.searchsorted(steps.t, t, side="right")) - 1, 0)
    name, support = steps.names[i], steps.supports[i]
    foot = EMPTY if support == "double" else md(" ({} support)", support)
    step = md("step **{}** {}{}", i, name, foot)
    if math.isfinite(r.sim_time_s) and t > r.sim_time_s + 1e-9:
        return md("after the play: the ball rolls on (last: {})", step)
    if align is None or t < align:
        phase = "walking to the ball"
    elif total is None or t < align + total:
        phase = "kicking"
    else:
        phase = "walking on"
    return md("{} · {}", phase, step)


def _run_figures(outcome: SimOutcome) -> dict[str, str]:
    """One simulation's figures by row name (m, °, s, %, mm): the unperturbed run's, then its
    randomised trials' falls and mean distance."""
    r = outcome.result
    fell = "no"
    if r.fell:
        fall_t = _finite(r.fall_time_s)
        fell = "at " + _unit(fall_t) + " s" if fall_t is not None else "yes"
    rows = {
        "kick": outcome.kick.name if outcome.kick is not None else "—",
        "distance (m)": _unit(r.distance_m),
        "direction (°)": _unit(r.direction_deg, 1),
        "start time (s)": _unit(r.start_time_s),
        "total time (s)": _unit(r.total_time_s),
        "fell": fell,
    }
    if isinstance(r, SimResult):
        torque = _finite(r.max_torque_ratio)
        cop, zmp = _finite(r.cop_margin_min_m), _finite(r.zmp_margin_min_m)
        rows |= {
            "ball speed (m/s)": _unit(r.ball_speed_mps),
            "peak servo torque (% of stall)": "—" if torque is None else f"{100 * torque:.0f}",
            "balance margin (mm)": "—" if cop is None else f"{1000 * cop:.1f}",
            "support foot tilt (°)": _unit(r.support_tilt_max_deg, 1),
            "ZMP margin (mm)": "—" if zmp is None else f"{1000 * zmp:.1f}",
        }
    else:
        rows["aligned after (s)"] = _unit(r.align_time_s)
    stats = outcome.stats
    if stats is not None:
        rows["randomised trials: falls"] = f"{stats.get('falls')} of {stats.get('trials')}"
        distance = stats.get("distance_m")
        if isinstance(distance, dict):
            rows["trials' distance"] = _stats(distance, "m")
    return rows


def runs_side_by_side(
    mine: tuple[str, SimOutcome | None], other: tuple[str, SimOutcome]
) -> Markdown:
    """Two simulations' figures side by side (``(label, outcome)`` each; ``mine`` the tab's
    latest, None before one): one row per figure either has, "—" where one has none."""
    a = _run_figures(mine[1]) if mine[1] is not None else {}
    b = _run_figures(other[1])
    names = list(dict.fromkeys([*b, *a]))
    lines = [
        md("| simulation | {} | {} |", mine[0], other[0]),
        Markdown("|:--|--:|--:|"),
    ]
    lines += [md("| {} | {} | {} |", n, a.get(n, "—"), b.get(n, "—")) for n in names]
    return join("\n", lines)
