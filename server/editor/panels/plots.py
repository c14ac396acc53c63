"""The Plots tab: COM and ZMP against the support polygon's bounds (x forward, y left; m) and
one leg joint's angle against its limits (degrees), over the kick's time (s)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import viser
from viser import uplot

from ...session import support_bounds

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


def _com_zmp_plot(gui: viser.GuiApi, axis: str, direction: str) -> viser.GuiUplotHandle:
    return gui.add_uplot(
        tuple(np.zeros(2) for _ in range(5)),
        _series(
            (f"COM {axis}", "#d0309f", False),
            (f"ZMP {axis}", "#20a050", False),
            (f"support {axis} min", "#888888", True),
            (f"support {axis} max", "#888888", True),
        ),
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
        traj = s.preview(validate=False).traj
        b = support_bounds(s.kick, s.robot, traj)
        t = traj.t
        self.h.x.data = (t, traj.com[:, 0], traj.zmp[:, 0], b[:, 0], b[:, 1])
        self.h.y.data = (t, traj.com[:, 1], traj.zmp[:, 1], b[:, 2], b[:, 3])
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
