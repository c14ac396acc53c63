"""The selected element's via poses (format 4, :mod:`designer.kick.via`) as handles in the 3D
view: one viser transform control each (a small one, with a dot in its body's colour), on the
drawn path where the body passes the pose. A pool of :data:`designer.kick.via.MAX_VIA` handles
is made once per robot; placing them moves and shows those the element needs and hides the rest
(stance frame, m; quaternions viser's wxyz)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import viser

from designer.frames import matrix_to_wxyz
from designer.kick.io import Element
from designer.kick.via import MAX_VIA

from .gizmo_drag import GizmoFrame, gizmo_rotation

VIA_SCALE = 0.3
"""A via handle's size, a fraction of the leg length (the body gizmos' is 0.6)."""
SELECTED_COLOR = (255, 255, 255)
"""The selected via pose's dot."""


def via_key(index: int) -> str:
    """The drag key of via handle ``index`` (beside the bodies' gizmos, keyed by body)."""
    return f"via[{index}]"


class ViaHandles:
    """The pool of via handles of one tab's scene."""

    def __init__(
        self,
        scene: viser.SceneApi,
        size: float,
        colors: dict[str, tuple[int, int, int]],
        on_update: Callable[[int], Callable[[Any], None]],
        on_click: Callable[[int], None],
    ) -> None:
        """``size`` the leg length (m); ``colors`` each body's; ``on_update(k)`` handle ``k``'s
        drag callback; ``on_click(k)`` called when its dot is clicked."""
        self.colors = colors
        self.controls: list[viser.TransformControlsHandle] = []
        self.dots: list[viser.IcosphereHandle] = []
        for k in range(MAX_VIA):
            g = scene.add_transform_controls(
                f"/via/{k}",
                scale=VIA_SCALE * size,
                line_width=1.5,
                depth_test=False,
                visible=False,
            )
            g.on_update(on_update(k))
            dot = scene.add_icosphere(
                f"/via/{k}/dot", radius=0.006 * size / 0.22, color=SELECTED_COLOR
            )
            dot.on_click(lambda _, k=k: on_click(k))
            self.controls.append(g)
            self.dots.append(dot)

    @property
    def nodes(self) -> list[Any]:
        """Every scene node of the pool (removed when the robot changes)."""
        return [*self.dots, *self.controls]

    def place(
        self,
        element: Element | None,
        frame: GizmoFrame,
        selected: int | None,
        dragged: set[int],
    ) -> dict[int, tuple[float, ...]]:
        """Show ``element``'s via poses (none for None), each oriented in ``frame``, the
        ``selected`` one's dot white; handles being ``dragged`` stay in the user's hand.
        Returns each shown handle's pose (m, degrees)."""
        vias = element.via if element is not None else []
        placed: dict[int, tuple[float, ...]] = {}
        for k, g in enumerate(self.controls):
            shown = k < len(vias)
            if shown:
                pose = vias[k].pose.as_tuple()
                placed[k] = pose
                if k not in dragged:
                    g.position = np.asarray(pose[:3], dtype=float)
                    g.wxyz = matrix_to_wxyz(gizmo_rotation(pose, frame))
                color = SELECTED_COLOR if k == selected else self.colors[vias[k].body]
                if tuple(self.dots[k].color) != color:
                    self.dots[k].color = color
            if g.visible != shown:
                g.visible = shown
        return placed
