"""Joint-trajectory exports as plain downloads: what ``GET /api/kicks/{robot}/{name}/export``
(a stored kick) and ``POST /api/export`` (a kick in the body) share. Both call
:func:`designer.tools.export.export_bytes`, the function the CLI's ``export`` calls."""

from __future__ import annotations

from fastapi.responses import Response

from designer.kick.io import Kick
from designer.limits import check_samples
from designer.motion.trajectory import generate
from designer.robot.platform import Robot
from designer.tools.export import (
    MEDIA_TYPES,
    ExportFormat,
    ExportUnits,
    download_name,
    export_bytes,
)
from designer.validate.report import validate_kick

from .http_errors import ApiError


def export_file(
    kick: Kick,
    robot: Robot,
    fmt: ExportFormat,
    units: ExportUnits,
    rate: float | None,
    shown: str,
) -> bytes:
    """``kick`` exported on ``robot`` at ``rate`` Hz (default: the control rate); 422 for work
    beyond the limits, an invalid kick (``shown`` names it) or what the joint map refuses.
    Blocks: call it in a job (:func:`server.http.state.run_job`)."""
    rate_hz = rate or robot.control_rate
    check_samples(kick.duration, rate_hz, "rate")
    report = validate_kick(kick, robot)
    if not report.ok:
        raise ApiError(422, "invalid kick", f"{shown} is invalid: nothing exported", report.errors)
    return export_bytes(kick, generate(kick, robot, rate_hz), fmt, units, robot.joint_map)


def download(
    data: bytes,
    robot: str,
    name: str,
    fmt: ExportFormat,
    units: ExportUnits,
    headers: dict[str, str] | None = None,
) -> Response:
    """``data`` as an attachment (``Content-Disposition``) named after the robot, the kick and
    the units (:func:`designer.tools.export.download_name`), with the format's media type, so that a
    plain link downloads it."""
    filename = download_name(robot, name, fmt, units)
    return Response(
        data,
        media_type=MEDIA_TYPES[fmt],
        headers={"Content-Disposition": f'attachment; filename="{filename}"'} | (headers or {}),
    )
