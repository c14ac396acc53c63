"""The Plots tab: COM and ZMP against the support polygon's bounds (x forward, y left; m) and
one leg joint's angle against its limits (degrees), over the kick's time (s).

Beside the full-body COM and its cart-table ZMP, a kick played from the walk shows its
controller's plan (dashed): a walk-kick file the walk's analytic COM and reference ZMP (paper eqs.
3-4), a ``preview`` kick the preview COM and the reference ZMP of the ZMP preview sub-controller
played standing (:func:`designer.preview_validate.standing_preview`, what Check's preview rule
judges; the paper's Figure 6 in the walk is ``kick-designer walk --preview-kick ... --plot``)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import viser
from viser import uplot

from designer.errors import KickDesignerError
from designer.frames import FloatArray
from designer.kickfile import Kick
from designer.platform import Robot
from designer.preview_validate import standing_preview

from ...session import Preview, support_bounds

if TYPE_CHECKING:
    from ..tab import EditorTab

LEG_JOINT_DEFAULT = 3  # the knee

_X_SCALE: dict[str, uplot.Scale] = {"x": {"time": False, "auto": True}}


def _series(*labels_colors: tuple[str, str, bool]) -> tuple[uplot.Series, ...]:
    out: list[uplot.Series] = [{"label": "t (s)"}]
    for label, color, dashed in labels_colors:
        s: uplot.Series = {"label": label, "stroke": color, "width": 2}
        if dashed:
            s["dash"] = (6.0, 4.0)
            s["width"] = 1
        out.append(s)
    return tuple(out)


def _com_zmp_series(axis: str, plan: str | None) -> tuple[uplot.Series, ...]:
    """The COM/ZMP plot's series; with ``plan`` (its name: ``walk``, ``preview``) the plan's
    COM and reference ZMP too."""
    extra = (
        ((f"{plan} COM {axis}", "#8040c0", True), (f"reference ZMP {axis}", "#108030", True))
        if plan
        else ()
    )
    return _series(
        (f"COM {axis}", "#d0309f", False),
        (f"ZMP {axis}", "#20a050", False),
        (f"support {axis} min", "#888888", True),
        (f"support {axis} max", "#888888", True),
        *extra,
    )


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


def _com_zmp_plot(gui: viser.GuiApi, axis: str, direction: str) -> viser.GuiUplotHandle:
    return gui.add_uplot(
        tuple(np.zeros(2) for _ in range(5)),
        _com_zmp_series(axis, None),
        title=f"COM and ZMP, {axis} (m) — {direction}",
        scales=_X_SCALE,
        axes=({"label": "t (s)"}, {"label": "m"}),
        aspect=1.6,
    )


@dataclass(frozen=True)
class PlotHandles:
    x: viser.GuiUplotHandle
    y: viser.GuiUplotHandle
    joint: viser.GuiDropdownHandle[str]
    q: viser.GuiUplotHandle


class Plots:
    """The tab's plots, redrawn from the session's preview."""

    def __init__(self, tab: EditorTab) -> None:
        self.tab = tab
        gui = tab.client.gui
        names = self._joint_names()
        self.h = PlotHandles(
            x=_com_zmp_plot(gui, "x", "forward"),
            y=_com_zmp_plot(gui, "y", "left"),
            joint=gui.add_dropdown("Joint", names, initial_value=self._default_joint(names)),
            q=gui.add_uplot(
                tuple(np.zeros(2) for _ in range(4)),
                _series(
                    ("angle", "#3070e0", False),
                    ("lower", "#c03030", True),
                    ("upper", "#c03030", True),
                ),
                title="Joint angle against its limits (°)",
                scales=_X_SCALE,
                axes=({"label": "t (s)"}, {"label": "°"}),
                aspect=1.6,
            ),
        )
        self.h.joint.on_update(tab.guard(lambda _: self.update_joint()))
        self._plan: tuple[Kick | None, tuple[str, FloatArray, FloatArray] | None] = (None, None)

    def _joint_names(self) -> tuple[str, ...]:
        legs = self.tab.session.robot.spec.legs
        return tuple(legs.left + legs.right)

    def _default_joint(self, names: tuple[str, ...]) -> str:
        s = self.tab.session
        legs = s.robot.spec.legs
        kick_leg = legs.right if s.kick.kick_foot == "right" else legs.left
        return kick_leg[LEG_JOINT_DEFAULT] if kick_leg[LEG_JOINT_DEFAULT] in names else names[0]

    def robot_changed(self) -> None:
        """The joint picker lists the new robot's leg joints."""
        names = self._joint_names()
        self.h.joint.options = names
        self.h.joint.value = self._default_joint(names)

    def update(self) -> None:
        s = self.tab.session
        preview = s.preview(validate=False)
        traj = preview.traj
        b = support_bounds(s.kick, s.robot, traj, preview.walk)
        t = traj.t
        if self._plan[0] is not s.kick:
            self._plan = (s.kick, planned(preview, s.robot))
        plan = self._plan[1]
        for axis, handle, lo in (("x", self.h.x, 0), ("y", self.h.y, 2)):
            a = 0 if axis == "x" else 1
            data = [t, traj.com[:, a], traj.zmp[:, a], b[:, lo], b[:, lo + 1]]
            if plan is not None:
                data += [plan[1][:, a], plan[2][:, a]]
            series = _com_zmp_series(axis, plan[0] if plan is not None else None)
            if tuple(handle.series) != series:
                handle.series = series
            handle.data = tuple(data)
        self.update_joint()

    def update_joint(self) -> None:
        s = self.tab.session
        traj = s.preview(validate=False).traj
        name = self.h.joint.value
        if name not in s.robot.joint_names:
            return
        j = s.robot.joint_names.index(name)
        n = len(traj.t)
        self.h.q.data = (
            traj.t,
            np.degrees(traj.q[:, j]),
            np.full(n, np.degrees(s.robot.lower[j])),
            np.full(n, np.degrees(s.robot.upper[j])),
        )
