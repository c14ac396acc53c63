"""The File tab's joint-trajectory export: the kick's generated joint trajectory as CSV, JSON,
NPZ or ROS 2 ``JointTrajectory`` YAML, in the model's or the robot's own units, at a chosen rate,
sent to the browser as a plain file download. The bytes come from
:func:`server.http.downloads.export_file`, the function behind ``GET /api/kicks/.../export`` and
``POST /api/export``, which calls :func:`designer.tools.export.export_bytes`, the CLI's
``export``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import viser

from designer.errors import OptionError
from designer.tools.export import FORMATS, UNITS, ExportFormat, ExportUnits, download_name

from ...http.downloads import export_file
from ..common import pick
from ..contract import TabApi
from ..inputs import number_input

FORMAT_LABELS: dict[str, ExportFormat] = {
    "CSV (time, one column a joint)": "csv",
    "JSON (kick-designer.trajectory/1)": "json",
    "NPZ (numpy arrays)": "npz",
    "ROS 2 JointTrajectory (YAML)": "ros2",
}
"""The format picker's labels, by format (every format of :data:`designer.tools.export.FORMATS`)."""

UNIT_LABELS: dict[str, ExportUnits] = {
    "model (rad, zero at the straight pose)": "model",
    "robot (its joint names, signs and servo units)": "robot",
}
"""The units picker's labels, by unit system (:data:`designer.tools.export.UNITS`)."""

assert set(FORMAT_LABELS.values()) == set(FORMATS) and set(UNIT_LABELS.values()) == set(UNITS)

MAX_RATE_HZ = 2000.0
"""The highest rate offered (the work limit on samples bounds the product with the duration)."""


@dataclass(frozen=True)
class ExportHandles:
    format: viser.GuiDropdownHandle[str]
    units: viser.GuiDropdownHandle[str]
    rate: viser.GuiNumberHandle[float]
    export: viser.GuiButtonHandle


class ExportPanel:
    """The export controls of one tab."""

    def __init__(self, tab: TabApi) -> None:
        self.tab = tab
        gui = tab.client.gui
        with gui.add_folder("Export joint trajectory", expand_by_default=False):
            self.h = ExportHandles(
                format=gui.add_dropdown(
                    "Format", tuple(FORMAT_LABELS), initial_value=next(iter(FORMAT_LABELS))
                ),
                units=gui.add_dropdown(
                    "Units", tuple(UNIT_LABELS), initial_value=next(iter(UNIT_LABELS))
                ),
                rate=number_input(
                    gui,
                    "Rate (Hz)",
                    initial_value=float(tab.session.robot.control_rate),
                    min=1.0,
                    max=MAX_RATE_HZ,
                    step=1.0,
                ),
                export=gui.add_button("Export trajectory", icon=viser.Icon.DOWNLOAD),
            )
        self.h.export.on_click(tab.guard(self._on_export))

    def robot_changed(self) -> None:
        """Offer the new robot's control rate."""
        self.h.rate.value = float(self.tab.session.robot.control_rate)

    def _on_export(self, _: object) -> None:
        self.export()

    def export(self) -> tuple[str, bytes]:
        """Export the working kick as chosen and send it to the browser as a file (saved at
        once, not a notification link); returns the file name and bytes. A rate that is not a
        number in (0, 2000] Hz, work beyond the limits, an invalid kick or a joint map that
        refuses raise (shown by the tab's guard)."""
        tab = self.tab
        s = tab.session
        fmt = FORMAT_LABELS[pick(self.h.format.value, tuple(FORMAT_LABELS))]
        units = UNIT_LABELS[pick(self.h.units.value, tuple(UNIT_LABELS))]
        rate = float(self.h.rate.value)
        if not (math.isfinite(rate) and 0.0 < rate <= MAX_RATE_HZ):
            raise OptionError("rate", f"rate {rate:g} Hz: must be a number in (0, {MAX_RATE_HZ:g}]")
        data = export_file(s.kick, s.robot, fmt, units, rate, f"{s.robot.id}/{s.kick.name}")
        name = download_name(s.robot.id, s.kick.name, fmt, units)
        tab.client.send_file_download(name, data, save_immediately=True)
        tab.say(f"exported {name} ({len(data)} bytes, {rate:g} Hz, {units} units)")
        return name, data
