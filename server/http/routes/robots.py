"""``/api/robots``: the robot platforms."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter

from designer.errors import PlatformError
from designer.robot.platform import list_robots, load_robot

from ..serialize import robot_detail, robot_summary
from ..state import State, robot_or_error

router = APIRouter(prefix="/api/robots", tags=["robots"])


@router.get("", summary="List the robot platforms")
def get_robots(state: State) -> list[dict[str, Any]]:
    """Every platform folder; a broken one is listed with its ``error`` (not fatal)."""
    out = []
    for rid in list_robots(state.robots_dir):
        try:
            out.append(robot_summary(load_robot(rid, state.robots_dir)))
        except (PlatformError, OSError) as exc:
            text = str(exc) if isinstance(exc, PlatformError) else "the folder cannot be read"
            out.append({"id": rid, "error": state.scrub(text)[:300]})
    return out


@router.get("/{robot_id}", summary="One platform in detail")
def get_robot(robot_id: str, state: State) -> dict[str, Any]:
    return robot_detail(robot_or_error(state, robot_id))
