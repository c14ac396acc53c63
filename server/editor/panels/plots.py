"""The Plots tab, over the kick's time (s, 0 at the kick command): COM and ZMP against the
support polygon's bounds (x forward, y left; m, stance frame), and the joints the *Joints*
picker shows (the kick leg, the support leg, the arms and head, or one joint) at once: in degrees
(one joint: with its limits), as a share of their range (0 % the lower limit, 100 % the upper
one) and their speed as a share of the servo's no-load speed (100 %: the limit Check judges,
the speeds it judges).

Every plot shows the element boundaries (dashed vertical lines, each element's number at its
start) and the timeline's time as a vertical cursor, both drawn in the browser by
:data:`PLOT_CURSOR_SCRIPT`: the boundaries from a hidden series of each sample's element index,
the cursor from the timeline slider's value, so it follows a scrub as it is dragged and the
playback at its frame rate without a redraw of the plots' data.

Beside the full-body COM and its cart-table ZMP, a stationary kick shows the multibody ZMP
that Check's balance rule judges (:func:`designer.motion.zmp.multibody_zmp`, with every body's
angular momentum: a swing leg moves it less than the cart-table model says). An edit that is
validated next (a field, a step) has its COM/ZMP plots drawn once, with the validation's ZMP; a
redraw before the kick is validated carries the cart-table ZMP in its place. A kick
played from the walk shows its controller's plan (dashed): a walk-kick file the walk's analytic
COM and reference ZMP (paper eqs. 3-4), a ``preview`` kick the preview COM and the reference
ZMP of the ZMP preview sub-controller played standing
(:func:`designer.validate.preview_rules.standing_preview`, what Check's preview rule judges; the
paper's Figure 6 in the walk is ``kick-designer walk --preview-kick ... --plot``).
While the simulated robot is shown (Simulate, on the kick as it is), the simulated COM and
measured ZMP (the MuJoCo recording's, the same run the Simulate panel reports) are drawn over
the planned ones, and the plots run to the simulation's end like the timeline (the planned
curves hold their last sample: the robot stands in its end pose; the simulation measures the
ZMP while the kick plays, its last value is held after); an edit hides them with the simulated
robot."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import viser
from viser import uplot

from designer.errors import KickDesignerError
from designer.frames import FloatArray
from designer.kick.io import Kick
from designer.robot.platform import Robot
from designer.robot.servo_line import joint_speed_limits
from designer.validate.preview_rules import standing_preview
from designer.validate.report import Report
from designer.validate.trajectory_checks import kick_joint_speeds

from ..common import TIME_LABEL
from ..compared import held_at
from ..contract import TabApi
from ..session import Preview, support_bounds

if TYPE_CHECKING:
    from ...simulation import SimOutcome

JOINTS_TITLE = "Joints (°)"
RANGES_TITLE = "Joints in their range (%: 0 lower limit, 100 upper)"
SPEEDS_TITLE = "Joint speeds (% of the servo's no-load speed)"
PICKER_HINT = (
    "the joints the three joint plots show: the kick leg, the support leg, the arms and head, "
    "or one joint (its angle with its limits)"
)

KICK_TIME_LABEL = "kick time (s)"
"""The x series' label of every plot over the kick's time: :data:`PLOT_CURSOR_SCRIPT` draws the
timeline's cursor on the plots whose x series carries it."""

CURSOR_CLASS = "kd-time-cursor"
"""The CSS class of the cursor line the page script adds to each plot."""

CURSOR_COLOR = "#e8590c"
BOUNDARY_COLOR = "#8a8a8a"
JOINT_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2")
SIM_COM_COLOR = "#7a1060"
SIM_ZMP_COLOR = "#0b5d2a"
MULTIBODY_ZMP_COLOR = "#1c7ed6"

PADDING = (10, 28, 0, 0)
"""Plot padding (top, right, bottom, left; CSS px): room for the top tick label (centred on
its tick) and the last one on the right."""

Y_AXIS_SIZE = 62.0
"""The y axis's width (CSS px): ticks, their labels ("-0.025", "-100") and the axis label."""

_X_SCALE: dict[str, uplot.Scale] = {"x": {"time": False, "auto": True}}
_CURSOR: uplot.Cursor = {"sync": {"key": "kick-designer-plots"}}  # hover one, all follow

ELEMENT_LABEL = "element"
"""The label of each plot's hidden series holding the element index of each sample (-1 after
the kick's end): :data:`PLOT_CURSOR_SCRIPT` draws the element boundaries from it."""

BOUNDARY_CLASS = "kd-element-boundary"
"""The CSS class of the boundary lines (and their element numbers) the page script draws."""

PLOT_CURSOR_SCRIPT = f"""<script>(() => {{
  let found = null;  // the time slider, looked up again only once it left the page
  const timeline = () => {{
    if (found && found.isConnected) return found;
    found = document.evaluate(
      "//label[normalize-space()='{TIME_LABEL}']/following::*[@role='slider'][1]",
      document, null, XPathResult.FIRST_ORDERED_NODE_TYPE, null).singleNodeValue;
    return found;
  }};
  const line = (chart, cls, css) => {{
    const el = document.createElement("div");
    el.className = cls;
    el.style.cssText = "position:absolute;top:0;bottom:0;width:0;pointer-events:none;" + css;
    chart.over.appendChild(el);
    return el;
  }};
  const boundaries = chart => {{
    const k = chart.series.findIndex(s => s.label === "{ELEMENT_LABEL}");
    if (k < 0) return;
    const x = chart.data[0], e = chart.data[k];
    const key = [x, e, chart.scales.x.min, chart.scales.x.max, chart.over.clientWidth];
    if (chart._kdKey && key.every((v, i) => v === chart._kdKey[i])) return;
    chart._kdKey = key;
    chart.over.querySelectorAll(".{BOUNDARY_CLASS}").forEach(el => el.remove());
    const at = [];  // [time, number of the element starting there, or null at the kick's end]
    for (let i = 0; i < x.length; i++) {{
      if (i === 0 || e[i] !== e[i - 1]) at.push([x[i], e[i] >= 0 ? e[i] : null]);
    }}
    if (x.length && e[x.length - 1] >= 0) at.push([x[x.length - 1], null]);
    for (const [t, n] of at) {{
      const px = chart.valToPos(t, "x");
      if (!(px >= -1 && px <= chart.over.clientWidth + 1)) continue;  // a pixel of rounding
      const el = line(chart, "{BOUNDARY_CLASS}", "border-left:1px dashed {BOUNDARY_COLOR};" +
        "z-index:4");
      el.style.left = px + "px";
      el.dataset.t = String(t);
      if (n !== null) {{
        el.dataset.element = String(n);
        el.textContent = String(n);
        el.style.font = "10px sans-serif";
        el.style.color = "{BOUNDARY_COLOR}";
        el.style.paddingLeft = "2px";
      }}
    }}
  }};
  const setTime = t => {{  // as a user types the time into the timeline's box
    const box = document.evaluate(
      "//label[normalize-space()='{TIME_LABEL}']" +
      "/following::input[contains(@class, 'mantine-NumberInput-input')][1]",
      document, null, XPathResult.FIRST_ORDERED_NODE_TYPE, null).singleNodeValue;
    if (!box) return;
    const set = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
    box.focus();
    set.call(box, t.toFixed(3));
    box.dispatchEvent(new Event("input", {{bubbles: true}}));
    box.dispatchEvent(new KeyboardEvent("keydown", {{key: "Enter", bubbles: true}}));
    box.blur();
  }};
  const clickable = chart => {{
    if (chart._kdClick) return;
    chart._kdClick = true;
    chart.over.addEventListener("click", e => {{
      const t = chart.posToVal(e.offsetX, "x");
      if (Number.isFinite(t)) setTime(Math.max(0, t));
    }});
  }};
  const enlarged = new WeakMap();  // an enlarged plot's .u-over -> its uPlot chart
  const chartOf = over => {{  // the chart React's UplotReact keeps in a ref, over's ancestor
    if (enlarged.has(over)) return enlarged.get(over);
    let el = over, fiber = null;
    for (; el && !fiber; el = el.parentElement) {{
      const key = Object.keys(el).find(k => k.startsWith("__reactFiber$"));
      if (key) fiber = el[key];
    }}
    let chart = null;
    for (let depth = 0; fiber && !chart && depth < 8; fiber = fiber.return, depth++) {{
      for (let h = fiber.memoizedState; h && typeof h === "object" && "next" in h; h = h.next) {{
        const v = h.memoizedState;
        if (v && typeof v === "object" && v.current && v.current.over === over) {{
          chart = v.current;
          break;
        }}
      }}
    }}
    if (chart) enlarged.set(over, chart);
    return chart;
  }};
  const draw = () => {{
    const inline = Object.values((window.__viserTestpoints || {{}}).uplots || {{}});
    const modal = Array.from(document.querySelectorAll(".mantine-Modal-body .u-over"));
    const charts = inline.map(e => e.chart).concat(modal.map(chartOf).filter(c => c));
    const slider = timeline();
    const t = slider ? parseFloat(slider.getAttribute("aria-valuenow")) : NaN;
    for (const chart of charts) {{
      if (!chart.series.length || chart.series[0].label !== "{KICK_TIME_LABEL}") continue;
      boundaries(chart);
      clickable(chart);
      const cursor = chart.over.querySelector(".{CURSOR_CLASS}") ||
        line(chart, "{CURSOR_CLASS}", "z-index:5;border-left:2px solid {CURSOR_COLOR}");
      const x = Number.isFinite(t) ? chart.valToPos(t, "x") : NaN;
      const shown = Number.isFinite(x) && x >= -1 && x <= chart.over.clientWidth + 1;
      cursor.style.display = shown ? "" : "none";
      if (shown) cursor.style.left = x + "px";
      cursor.dataset.t = String(t);
    }}
    requestAnimationFrame(draw);
  }};
  requestAnimationFrame(draw);
}})();</script>"""
"""Added to viser's page: in every plot over the kick's time, the element boundaries (dashed
lines, each element's number at its start), a click that moves the timeline to the time
clicked (typed into the timeline's time box, as a user would) and a vertical cursor at the
timeline slider's value (its ``aria-valuenow``, so it moves as the slider is dragged and as the
server moves it during playback). viser keeps each uPlot chart in
``window.__viserTestpoints.uplots``; viser runs no script sent to the GUI, so the page's own
script draws them, as DOM lines over the chart: an edit sends data only (new axes would
rebuild the charts and drop the user's zoom). A plot enlarged (viser's *Expand plot* button
opens it in a modal, a second chart viser does not list) has them too: its chart is the one
viser's React component keeps beside the modal's plot area."""


def _series(*labels_colors: tuple[str, str, bool]) -> tuple[uplot.Series, ...]:
    out: list[uplot.Series] = [
        {"label": KICK_TIME_LABEL},
        {"label": ELEMENT_LABEL, "show": False, "scale": ELEMENT_LABEL, "stroke": BOUNDARY_COLOR},
    ]
    for label, color, dashed in labels_colors:
        s: uplot.Series = {"label": label, "stroke": color, "width": 2}
        if dashed:
            s["dash"] = (6.0, 4.0)
            s["width"] = 1
        out.append(s)
    return tuple(out)


COMPARED_COLOR = "#00a0a0"
"""The kick compared (*Compare with*): its curves, as its ghost robot in the 3D view."""


def com_zmp_series(
    axis: str, plan: str | None, simulated: bool, multibody: bool = False, compared: bool = False
) -> tuple[uplot.Series, ...]:
    """The COM/ZMP plot's series; with ``multibody`` the multibody ZMP Check judges, with
    ``plan`` (its name: ``walk``, ``preview``) the plan's COM and reference ZMP too, with
    ``simulated`` the simulated COM and measured ZMP, and with ``compared`` the compared
    kick's COM and ZMP."""
    extra: tuple[tuple[str, str, bool], ...] = ()
    if multibody:
        extra += ((f"multibody ZMP {axis}", MULTIBODY_ZMP_COLOR, False),)
    if plan:
        extra += (
            (f"{plan} COM {axis}", "#8040c0", True),
            (f"reference ZMP {axis}", "#108030", True),
        )
    if simulated:
        extra += (
            (f"simulated COM {axis}", SIM_COM_COLOR, False),
            (f"simulated ZMP {axis}", SIM_ZMP_COLOR, False),
        )
    if compared:
        extra += (
            (f"compared COM {axis}", COMPARED_COLOR, False),
            (f"compared ZMP {axis}", COMPARED_COLOR, True),
        )
    return _series(
        (f"COM {axis}", "#d0309f", False),
        (f"ZMP {axis}", "#20a050", False),
        (f"support {axis} min", "#888888", True),
        (f"support {axis} max", "#888888", True),
        *extra,
    )


LIMIT_LINES = ("lower limit", "upper limit")
SPEED_LINE = ("no-load speed",)


def joint_series(
    names: tuple[str, ...], limits: tuple[str, ...] = (), compared: bool = False
) -> tuple[uplot.Series, ...]:
    """One series per joint shown (labelled with its name), with ``compared`` the compared
    kick's joints, then the dashed ``limits`` lines (:data:`LIMIT_LINES`: a joint's range;
    :data:`SPEED_LINE`: the servo's no-load speed)."""
    colored = [(n, JOINT_COLORS[i % len(JOINT_COLORS)], False) for i, n in enumerate(names)]
    if compared:
        colored += [(f"compared {n}", COMPARED_COLOR, True) for n in names]
    colored += [(label, "#c03030", True) for label in limits]
    return _series(*colored)


JOINT_GROUPS = ("kick leg", "support leg", "arms and head")
"""The joint picker's groups; each joint of the robot follows them as an option of its own."""


def shown_joints(kick: Kick, robot: Robot, pick: str) -> tuple[str, ...]:
    """The joints the picker's ``pick`` shows: a group of :data:`JOINT_GROUPS` (the legs hip to
    ankle, as ``[legs]`` lists them; the arms and head in ``model.xml`` order) or one joint (an
    unknown pick: the kick leg)."""
    legs = robot.spec.legs
    kick_leg, support_leg = (
        (legs.right, legs.left)
        if kick.kick_foot == "right"
        else (
            legs.left,
            legs.right,
        )
    )
    if pick == "arms and head":
        return robot.free_joints
    if pick == "support leg":
        return tuple(support_leg)
    if pick in robot.joint_names:
        return (pick,)
    return tuple(kick_leg)


def plot_axes(y_label: str) -> tuple[uplot.Axis, ...]:
    """The axes of a plot over the kick's time: time below, ``y_label`` on the left."""
    return ({"label": KICK_TIME_LABEL}, {"label": y_label, "size": Y_AXIS_SIZE})


def planned(preview: Preview, robot: Robot) -> tuple[str, FloatArray, FloatArray] | None:
    """(name, COM (n, 2), reference ZMP (n, 2)) of the plan the kick's controller follows, at
    the preview's samples (m, stance frame), or None (a stationary kick; a preview kick whose
    plan cannot be made: Check says why)."""
    if preview.walk is not None:
        return "walk", preview.walk.planned_com, preview.walk.reference_zmp
    if preview.kick.type != "preview":
        return None
    try:
        run, lead = standing_preview(preview.kick, robot, preview.traj)
    except KickDesignerError:
        return None
    n = len(preview.traj.t)
    com = run.state[lead : lead + n, 0, :]
    ref = run.reference[lead : lead + n]
    if len(com) < n:  # hold the last sample to the trajectory's end
        pad = n - len(com)
        com = np.concatenate([com, np.repeat(com[-1:], pad, axis=0)])
        ref = np.concatenate([ref, np.repeat(ref[-1:], pad, axis=0)])
    return "preview", com, ref


@dataclass(frozen=True)
class Simulated:
    """The simulated COM (n, 2) and measured ZMP (n, 2; m, stance frame) resampled at the
    plots' times ``t`` (n,) s, which run on past the kick to the simulation's end."""

    t: FloatArray
    com: FloatArray
    zmp: FloatArray | None


def resample_simulation(outcome: SimOutcome, t_kick: FloatArray, rate: float) -> Simulated | None:
    """The recording's COM and ZMP of ``outcome`` at the kick's sample times ``t_kick`` and on,
    at ``rate`` Hz, to the recording's end (None without a recording). Ticks where no ZMP was
    measured (NaN: no foot on the ground) are bridged linearly; no measured ZMP at all: None."""
    if outcome.t is None or outcome.com is None:
        return None
    ts = np.asarray(outcome.t, dtype=float)
    more = int(np.floor((ts[-1] - t_kick[-1]) * rate + 1e-9))
    t = np.concatenate([t_kick, t_kick[-1] + np.arange(1, max(more, 0) + 1) / rate])
    com = np.stack([np.interp(t, ts, outcome.com[:, a]) for a in range(2)], axis=1)
    zmp = None
    if outcome.zmp is not None:
        ok = np.isfinite(outcome.zmp).all(axis=1)
        if ok.any():
            zmp = np.stack([np.interp(t, ts[ok], outcome.zmp[ok, a]) for a in range(2)], axis=1)
    return Simulated(t=t, com=com, zmp=zmp)


def hold(values: FloatArray, n: int) -> FloatArray:
    """``values`` (m, ...) extended to ``n`` rows by repeating its last row."""
    extra = n - len(values)
    if extra <= 0:
        return values
    return np.concatenate([values, np.repeat(values[-1:], extra, axis=0)])


def _plot(
    gui: viser.GuiApi, title: str, series: tuple[uplot.Series, ...], y_label: str
) -> viser.GuiUplotHandle:
    return gui.add_uplot(
        tuple(np.zeros(2) for _ in series),
        series,
        title=title,
        scales=_X_SCALE,
        axes=plot_axes(y_label),
        cursor=_CURSOR,
        padding=PADDING,
        aspect=1.5,
    )


@dataclass(frozen=True)
class PlotHandles:
    x: viser.GuiUplotHandle
    y: viser.GuiUplotHandle
    picker: viser.GuiDropdownHandle[str]
    """*Joints*: the joints the three joint plots show (:func:`shown_joints`)."""
    joints: viser.GuiUplotHandle
    ranges: viser.GuiUplotHandle
    speeds: viser.GuiUplotHandle


class Plots:
    """The tab's plots, redrawn from the session's preview (and the simulation when shown)."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        names = self.shown()
        self.h = PlotHandles(
            x=_plot(gui, "COM and ZMP, x (m) — forward", com_zmp_series("x", None, False), "m"),
            y=_plot(gui, "COM and ZMP, y (m) — left", com_zmp_series("y", None, False), "m"),
            picker=gui.add_dropdown(
                "Joints", self._options(), initial_value=JOINT_GROUPS[0], hint=PICKER_HINT
            ),
            joints=_plot(gui, JOINTS_TITLE, joint_series(names), "°"),
            ranges=_plot(gui, RANGES_TITLE, joint_series(names, LIMIT_LINES), "% of range"),
            speeds=_plot(gui, SPEEDS_TITLE, joint_series(names, SPEED_LINE), "% of no-load"),
        )
        self.h.picker.on_update(tab.guard(self._picked))
        self._plan: tuple[Kick | None, tuple[str, FloatArray, FloatArray] | None] = (None, None)
        self._sim: tuple[object, Kick | None, Simulated | None] = (None, None, None)
        self._judged: Report | None = None  # the report whose ZMP the COM/ZMP plots carry

    def _options(self) -> tuple[str, ...]:
        return (*JOINT_GROUPS, *self.tab.session.robot.joint_names)

    def shown(self) -> tuple[str, ...]:
        """The joints the joint plots show (the picker's choice; the kick leg before it is
        built)."""
        h = getattr(self, "h", None)
        pick = h.picker.value if h is not None else JOINT_GROUPS[0]
        return shown_joints(self.tab.session.kick, self.tab.session.robot, pick)

    def _picked(self, event: Any) -> None:
        if event.client is not None:
            self.update(com=False)

    def pick(self, choice: str) -> None:
        """Show ``choice`` (a group of :data:`JOINT_GROUPS` or a joint) in the joint plots, as
        the picker does."""
        self.h.picker.value = choice
        self.update(com=False)

    def robot_changed(self) -> None:
        """The picker lists the new robot's joints (a joint it lacks: back to the kick leg);
        :meth:`update` labels them."""
        options = self._options()
        if tuple(self.h.picker.options) != options:
            if self.h.picker.value not in options:
                self.h.picker.value = JOINT_GROUPS[0]
            self.h.picker.options = options

    def simulated(self) -> Simulated | None:
        """The shown simulation's COM and ZMP at the plots' times, or None when the simulated
        robot is not shown (none run, hidden, or the kick edited since)."""
        o = self.tab.sim_outcome
        if o is None or not self.tab.sim_visible():
            return None
        traj = self.tab.session.preview(validate=False).traj
        if self._sim[0] is not o or self._sim[1] is not self.tab.session.kick:
            self._sim = (o, self.tab.session.kick, resample_simulation(o, traj.t, traj.rate))
        return self._sim[2]

    def shows_multibody_zmp(self) -> bool:
        """True when the COM/ZMP plots carry the multibody ZMP Check judges (a stationary
        kick's element table)."""
        s = self.tab.session
        return s.kick.type == "stationary" and bool(s.kick.elements)

    def validated(self) -> None:
        """The kick was validated: draw the multibody ZMP the report judged, if shown and not
        drawn yet (the COM/ZMP plots only: the joints' are unchanged)."""
        report = self.tab.session.preview(validate=False).report
        if self.shows_multibody_zmp() and report is not self._judged:
            self.update(joints=False)

    def update(self, joints: bool = True, com: bool = True) -> None:
        """Redraw the COM/ZMP plots (with ``com``) and the kick leg's joint plots (with
        ``joints``)."""
        s = self.tab.session
        preview = s.preview(validate=False)
        traj = preview.traj
        sim = self.simulated()
        t = sim.t if sim is not None else traj.t
        n = len(t)
        element = np.full(n, -1.0)  # -1: after the kick (the simulation's roll)
        element[: len(traj.t)] = traj.element
        if com:
            self._update_com(preview, sim, t, element)
        if not joints:
            return
        self._update_joints(preview, t, element)

    def _update_joints(self, preview: Preview, t: FloatArray, element: FloatArray) -> None:
        """Redraw the joint plots of the picked joints at times ``t``: degrees (one joint: with
        its limits), share of the range, and speed as a share of the servo's no-load speed
        (what Check judges)."""
        s, traj, n = self.tab.session, preview.traj, len(t)
        names = self.shown()
        index = [s.robot.joint_names.index(name) for name in names]
        q = hold(np.degrees(traj.q[:, index]), n)
        lower = np.degrees(s.robot.lower[index])
        upper = np.degrees(s.robot.upper[index])
        c = self.tab.compared
        qc = [] if c is None else list(held_at(c.traj, np.degrees(c.traj.q[:, index]), t).T)
        one = LIMIT_LINES if len(names) == 1 else ()
        bounds = [np.full(n, lower[0]), np.full(n, upper[0])] if one else []
        series = joint_series(names, one, bool(qc))
        self._set(self.h.joints, [t, element, *q.T, *qc, *bounds], series)
        share = 100.0 * (q - lower) / np.maximum(upper - lower, 1e-9)
        limits = [np.zeros(n), np.full(n, 100.0)]
        self._set(self.h.ranges, [t, element, *share.T, *limits], joint_series(names, LIMIT_LINES))
        speed = kick_joint_speeds(s.kick, s.robot, traj)[:, index] if s.kick.elements else None
        no_load = joint_speed_limits(s.robot)[index]
        pct = np.zeros((n, len(index))) if speed is None else hold(100.0 * speed / no_load, n)
        pct[len(traj.t) :] = 0.0  # standing in its end pose after the kick
        self._set(
            self.h.speeds, [t, element, *pct.T, np.full(n, 100.0)], joint_series(names, SPEED_LINE)
        )

    def _update_com(
        self, preview: Preview, sim: Simulated | None, t: FloatArray, element: FloatArray
    ) -> None:
        """Redraw the COM/ZMP plots at times ``t`` (the samples' ``element`` indices)."""
        s = self.tab.session
        traj = preview.traj
        n = len(t)
        b = support_bounds(s.kick, s.robot, traj, preview.walk)
        if self._plan[0] is not s.kick:
            self._plan = (s.kick, planned(preview, s.robot))
        plan = self._plan[1]
        # a stationary kick's multibody ZMP, once validated (until then, the cart-table one)
        multibody = self.shows_multibody_zmp()
        report = preview.report
        judged = report.zmp if report is not None and report.zmp is not None else traj.zmp
        for axis, handle, lo in (("x", self.h.x, 0), ("y", self.h.y, 2)):
            a = 0 if axis == "x" else 1
            data = [t, element, hold(traj.com[:, a], n), hold(traj.zmp[:, a], n)]
            data += [hold(b[:, lo], n), hold(b[:, lo + 1], n)]
            if multibody:
                data.append(hold(judged[:, a], n))
            if plan is not None:
                data += [hold(plan[1][:, a], n), hold(plan[2][:, a], n)]
            simulated = sim is not None
            if sim is not None:
                zmp = sim.zmp[:, a] if sim.zmp is not None else hold(traj.zmp[:, a], n)
                data += [sim.com[:, a], zmp]
            c = self.tab.compared
            if c is not None:
                data += [held_at(c.traj, c.traj.com[:, a], t), held_at(c.traj, c.traj.zmp[:, a], t)]
            plan_name = plan[0] if plan else None
            series = com_zmp_series(axis, plan_name, simulated, multibody, c is not None)
            self._set(handle, data, series)
        self._judged = report if multibody else None

    @staticmethod
    def _set(
        handle: viser.GuiUplotHandle, data: list[FloatArray], series: tuple[uplot.Series, ...]
    ) -> None:
        """Send ``data`` (and ``series`` when they changed) to ``handle`` (the caller's
        ``client.atomic()`` sends both in one batch)."""
        if tuple(handle.series) != series:
            handle.series = series
        handle.data = tuple(data)  # viser casts (copies) each array to float64
