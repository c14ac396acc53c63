"""``/api/kicks``: the kick store (list, read, create or replace, delete, history, export) and
the kick file schema."""

from __future__ import annotations

import logging
import threading
from typing import Annotated, Any

from fastapi import APIRouter, Header, Query, Request
from fastapi.responses import JSONResponse, Response

from designer.errors import KickDesignerError, PlatformError, Problem
from designer.kick.io import Kick, kick_schema
from designer.robot.platform import Robot, load_robot
from designer.tools.export import ExportFormat, ExportUnits
from designer.validate.report import validate_kick

from ...store import StoreError, check_name
from ..downloads import download, export_file
from ..http_errors import ApiError, problems_json, report_json
from ..serialize import kick_entry
from ..state import AppState, State, get_state, parse_body, robot_or_error, run_job

LOG = logging.getLogger("kick_designer.api")
KICK_BODY = {
    "required": True,
    "description": "a kick file (format kick-designer.kick/1), at most 1 MiB, "
    "Content-Type: application/json",
    "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Kick"}}},
}

FormatQuery = Annotated[ExportFormat, Query()]
"""An export's ``format`` query parameter (both export routes)."""
RateQuery = Annotated[float | None, Query(ge=1, le=2000, description="samples/s")]
"""A ``rate`` query parameter, samples/s (default: the robot's control rate)."""
UnitsQuery = Annotated[
    ExportUnits,
    Query(description="model: rad, model joint names; robot: the joint map's"),
]
"""An export's ``units`` query parameter (both export routes)."""

router = APIRouter(tags=["kicks"])


def etag(rev: str) -> str:
    return f'"{rev}"'


def kick_listing(state: AppState, robot: str) -> list[dict[str, Any]]:
    """The stored kicks of ``robot``; a file that cannot be read or parsed is listed with its
    ``error`` and ``problems``, never fatal to the listing."""
    out = []
    try:
        platform: Robot | None = load_robot(robot, state.robots_dir)
    except (PlatformError, OSError):  # listed without what needs it (a walk-kick's duration)
        platform = None
    for name in state.store.names(robot):
        item: dict[str, Any] = {"robot": robot, "name": name}
        try:
            stored = state.store.get(robot, name)
            out.append(kick_entry(stored, state.store.results.last(robot, name), platform))
        except StoreError as exc:
            problems = problems_json(exc.problems, state.scrub)
            out.append(item | {"error": state.scrub(exc.message)[:300], "problems": problems})
        except (KickDesignerError, OSError, ValueError, RecursionError) as exc:
            LOG.warning("kick %s/%s cannot be listed: %s", robot, name, type(exc).__name__)
            problem = Problem("", f"{robot}/{name}.json cannot be read as a kick file")
            out.append(item | {"error": problem.message, "problems": [problem.to_json()]})
    return out


@router.get("/api/kicks", summary="List stored kicks (of one robot)")
def get_kicks(
    state: State,
    robot: str | None = Query(default=None, description="robot id; all robots if absent"),
) -> list[dict[str, Any]]:
    if robot is not None:
        robot_or_error(state, robot)
        return kick_listing(state, robot)
    out: list[dict[str, Any]] = []
    for rid in state.store.robots():
        out += kick_listing(state, rid)
    return out


@router.get(
    "/api/kicks/{robot}/{name}",
    summary="A stored kick, with its revision in the ETag header",
    response_model=Kick,
)
def get_kick(robot: str, name: str, state: State) -> Response:
    stored = state.store.get(robot, name)
    return Response(
        stored.data, media_type="application/json", headers={"ETag": etag(stored.revision)}
    )


@router.put(
    "/api/kicks/{robot}/{name}",
    summary="Create or replace a kick (replacing needs If-Match: the revision read)",
    openapi_extra={"requestBody": KICK_BODY},
    responses={
        409: {"description": "stale revision: nothing written"},
        415: {"description": "the body is not application/json"},
        503: {"description": "every compute slot is busy: retry after Retry-After seconds"},
    },
)
async def put_kick(
    robot: str,
    name: str,
    request: Request,
    if_match: str | None = Header(default=None, description="revision being replaced"),
) -> JSONResponse:
    state = get_state(request)
    check_name(robot, "robot")
    check_name(name, "name")
    body = await request.body()

    def work(_: threading.Event) -> tuple[str, bool, dict[str, Any]]:
        kick = parse_body(body)
        bad = []
        if kick.robot != robot:
            bad.append(Problem("robot", f"{kick.robot!r} differs from {robot!r} in the URL"))
        if kick.name != name:
            bad.append(Problem("name", f"{kick.name!r} differs from {name!r} in the URL"))
        if bad:
            raise ApiError(422, "kick does not match its URL", bad[0].message, bad)
        report = validate_kick(kick, robot_or_error(state, robot))
        rev, created = state.store.put(kick, if_match, "save through the API")
        return rev, created, report_json(report, state.scrub)

    rev, created, report = await run_job(request, f"saving {robot}/{name}", work)
    return JSONResponse(
        {"robot": robot, "name": name, "revision": rev, "created": created, "report": report},
        status_code=201 if created else 200,
        headers={"ETag": etag(rev)},
    )


@router.delete(
    "/api/kicks/{robot}/{name}",
    summary="Delete a kick (If-Match required; the last version stays in the history)",
    status_code=204,
)
def delete_kick(
    robot: str,
    name: str,
    state: State,
    if_match: str | None = Header(default=None, description="revision being deleted"),
) -> Response:
    state.store.delete(robot, name, if_match)
    return Response(status_code=204)


@router.get(
    "/api/kicks/{robot}/{name}/history", summary="Replaced versions of a kick, newest first"
)
def get_history(robot: str, name: str, state: State) -> list[dict[str, Any]]:
    return [e.to_json() for e in state.store.history.entries(robot, name)]


@router.get(
    "/api/kicks/{robot}/{name}/history/{entry}",
    summary="One replaced version",
    response_model=Kick,
)
def get_history_entry(robot: str, name: str, entry: str, state: State) -> Response:
    return Response(state.store.history.read(robot, name, entry), media_type="application/json")


@router.get(
    "/api/kicks/{robot}/{name}/export",
    summary="Export a valid stored kick as a joint trajectory (csv, json, npz or ROS 2 YAML), "
    "in the model's units or the robot's own (its platform's joint map), as a download",
    response_class=Response,
    responses={503: {"description": "every compute slot is busy"}},
)
async def export_kick(
    robot: str,
    name: str,
    request: Request,
    format: FormatQuery = "csv",
    rate: RateQuery = None,
    units: UnitsQuery = "model",
) -> Response:
    state = get_state(request)

    def work(_: threading.Event) -> tuple[bytes, str]:
        stored = state.store.get(robot, name)
        r = robot_or_error(state, robot)
        data = export_file(stored.kick, r, format, units, rate, f"{robot}/{name}")
        return data, stored.revision

    data, revision = await run_job(request, f"exporting {robot}/{name}", work)
    return download(data, robot, name, format, units, {"ETag": etag(revision)})


@router.get("/api/schema", summary="The JSON Schema of kick files")
def get_schema() -> dict[str, Any]:
    return kick_schema()
