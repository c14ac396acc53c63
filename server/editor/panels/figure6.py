"""The Plots tab's live Figure 6 for a ``preview`` kick: the COM and ZMP that the hybrid
controller plans across the switches walk → ZMP preview sub-controller → walk (paper Fig. 6,
sections V.C-D), redrawn from the open kick on every edit.

The trace is :func:`designer.preview.figure.hybrid_trace` (the library alone, no simulator):
walking at :data:`designer.sim.compare.FIGURE6_WALK`, the kick triggered at
:data:`designer.sim.compare.FIGURE6_TRIGGER_S`, the same figure ``compare --plot`` and ``walk
--preview-kick --plot`` draw as an image. Two plots, x (forward) and y (left), m in the walk's
world frame (the stance frame at the walk's start) over s from the first command, and a third,
the active sub-controller (0 walk, 1 handing over, 2 preview) over the same time; a line under
them gives the trigger, switch-in, strike and switch-out times. Hidden for other kick types.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import viser
from viser import uplot

from designer.errors import KickDesignerError
from designer.kick.io import Kick
from designer.preview.figure import MODES, HybridTrace, hybrid_trace
from designer.sim.compare import FIGURE6_TRIGGER_S, FIGURE6_WALK

from ..common import add_markdown, assign, set_markdown
from ..contract import TabApi
from ..markdown import Markdown, md

_X_SCALE: dict[str, uplot.Scale] = {"x": {"time": False, "auto": True}}
_COM_ZMP: tuple[uplot.Series, ...] = (
    {"label": "t (s)"},
    {"label": "COM", "stroke": "#000000", "width": 2},
    {"label": "ZMP", "stroke": "#d02020", "width": 1, "dash": (6.0, 4.0)},
)
_MODE: tuple[uplot.Series, ...] = (
    {"label": "t (s)"},
    {"label": "sub-controller (0 walk, 1 handing over, 2 preview)", "stroke": "#3070e0"},
)


def trace_of(kick: Kick, tab: TabApi) -> HybridTrace:
    """Figure 6's trace of ``kick`` on the tab's robot (:class:`KickDesignerError` when the
    hybrid controller cannot plan it)."""
    return hybrid_trace(tab.session.robot, [FIGURE6_WALK], kick, FIGURE6_TRIGGER_S)


def caption(trace: HybridTrace | None, problem: str = "") -> Markdown:
    """The times of the switches (s), or why there is no trace."""
    if trace is None:
        return md("*Figure 6: not planned: {}*", problem)
    if trace.switch_in_s is None:
        return Markdown("*Figure 6: the walk played no preview kick (it was not triggered)*")
    return md(
        "*Figure 6 (walking {:g} m/s): kick triggered at {:.2f} s, the walk hands over at "
        "{:.2f} s, strike at {:.2f} s, the walk takes the COM back at {:.2f} s.*",
        FIGURE6_WALK[0],
        trace.trigger_s,
        trace.switch_in_s,
        trace.strike_s,
        trace.switch_out_s,
    )


@dataclass(frozen=True)
class Figure6Handles:
    title: viser.GuiMarkdownHandle
    x: viser.GuiUplotHandle
    y: viser.GuiUplotHandle
    mode: viser.GuiUplotHandle
    caption: viser.GuiMarkdownHandle


class Figure6Plots:
    """The live Figure 6 of the tab's open preview kick (hidden for other types)."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        zeros = (np.zeros(2), np.zeros(2), np.zeros(2))

        def com_zmp(axis: str, direction: str) -> viser.GuiUplotHandle:
            return gui.add_uplot(
                zeros,
                _COM_ZMP,
                title=f"Fig. 6: COM and ZMP {axis} (m, {direction}), walk → preview → walk",
                scales=_X_SCALE,
                axes=({"label": "t (s)"}, {"label": "m"}),
                aspect=1.6,
                visible=False,
            )

        self.h = Figure6Handles(
            title=add_markdown(
                gui,
                Markdown("**Figure 6**: the hybrid controller's COM and ZMP across the switches"),
                visible=False,
            ),
            x=com_zmp("x", "forward"),
            y=com_zmp("y", "left"),
            mode=gui.add_uplot(
                zeros[:2],
                _MODE,
                title="Fig. 6: active sub-controller",
                scales=_X_SCALE,
                axes=({"label": "t (s)"}, {"label": "mode"}),
                aspect=3.0,
                visible=False,
            ),
            caption=add_markdown(gui, visible=False),
        )
        self.trace: HybridTrace | None = None
        self._kick: Kick | None = None

    def _show(self, visible: bool) -> None:
        for handle in (self.h.title, self.h.x, self.h.y, self.h.mode, self.h.caption):
            assign(handle, visible=visible)

    def update(self) -> None:
        """Redraw from the session's kick (traced again only when the kick changed)."""
        kick = self.tab.session.kick
        if kick.type != "preview":
            self._show(False)
            self.trace, self._kick = None, kick
            return
        self._show(True)
        if kick is self._kick:
            return
        self._kick = kick
        try:
            self.trace = trace_of(kick, self.tab)
        except KickDesignerError as exc:
            self.trace = None
            set_markdown(self.h.caption, caption(None, str(exc)))
            return
        tr = self.trace
        self.h.x.data = (tr.t, tr.com[:, 0], tr.zmp[:, 0])
        self.h.y.data = (tr.t, tr.com[:, 1], tr.zmp[:, 1])
        self.h.mode.data = (tr.t, tr.mode.astype(float))
        set_markdown(self.h.caption, caption(tr))


__all__ = ["MODES", "Figure6Plots", "caption", "trace_of"]
