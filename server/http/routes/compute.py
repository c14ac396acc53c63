"""``/api/validate``, ``/api/generate``, ``/api/simulate``, ``/api/export``, ``/api/retarget``:
the core's computations on a kick sent in the body. Each is one bounded job (:mod:`designer.limits`,
:class:`server.jobs.JobLimiter`) run off the event loop; a simulation stops starting trials once
its client has gone. An export answers with the file as an attachment (a plain download)."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from fastapi import APIRouter, Query, Request
from fastapi.responses import Response
from fastapi.types import DecoratedCallable

from designer.errors import CancelledError, KickFileError
from designer.kick.io import Kick, parse_kick
from designer.kick.playable import check_playable
from designer.limits import check_samples
from designer.motion.trajectory import generate
from designer.tools.retarget import retarget
from designer.validate.report import validate_kick

from ... import simulation
from ..downloads import download, export_file
from ..http_errors import ApiError, problems_json, report_json
from ..serialize import trajectory_json
from ..state import get_state, parse_body, robot_or_error, run_job
from .kicks import KICK_BODY, FormatQuery, RateQuery, UnitsQuery

MAX_TRIALS = 20
_RESPONSES: dict[int | str, dict[str, Any]] = {
    415: {"description": "the body is not application/json"},
    503: {"description": "every compute slot is busy: retry after Retry-After seconds"},
}

router = APIRouter(prefix="/api", tags=["compute"])


def _kick_post(
    path: str,
    summary: str,
    responses: dict[int | str, dict[str, Any]] | None = None,
    **extra: Any,
) -> Callable[[DecoratedCallable], DecoratedCallable]:
    """``router.post(path)`` for a computation on a kick sent in the body: the body described
    as :data:`server.http.routes.kicks.KICK_BODY`, the 415 and 503 answers plus ``responses``."""
    return router.post(
        path,
        summary=summary,
        openapi_extra={"requestBody": KICK_BODY},
        responses=_RESPONSES | (responses or {}),
        **extra,
    )


@_kick_post("/validate", "Validate a kick file: the file itself, then against its robot")
async def post_validate(request: Request) -> dict[str, Any]:
    state = get_state(request)
    body = await request.body()

    def work(_: threading.Event) -> dict[str, Any]:
        try:
            kick = parse_kick(body)
        except KickFileError as exc:
            return {"valid": False, "errors": problems_json(exc.problems, state.scrub)} | {
                "warnings": []
            }
        try:
            r = robot_or_error(state, kick.robot)
        except ApiError as exc:
            return {"valid": False, "errors": problems_json(exc.problems, state.scrub)} | {
                "warnings": []
            }
        return report_json(validate_kick(kick, r), state.scrub)

    return await run_job(request, "validation", work)


@_kick_post("/generate", "Generate the joint trajectory, COM and ZMP of a kick")
async def post_generate(
    request: Request,
    rate: RateQuery = None,
) -> dict[str, Any]:
    state = get_state(request)
    body = await request.body()

    def work(_: threading.Event) -> dict[str, Any]:
        kick = parse_body(body)
        r = robot_or_error(state, kick.robot)
        rate_hz = rate or r.control_rate
        check_samples(kick.duration, rate_hz, "rate")
        return trajectory_json(kick, generate(kick, r, rate_hz))

    return await run_job(request, "generation", work)


@_kick_post("/simulate", "Simulate a kick in MuJoCo with a ball (trials > 1: randomised trials)")
async def post_simulate(
    request: Request,
    trials: int = Query(default=1, ge=1, le=MAX_TRIALS, description="randomised trials"),
    seed: int = Query(default=0, ge=0, le=2**31 - 1, description="randomisation seed"),
) -> dict[str, Any]:
    state = get_state(request)
    body = await request.body()

    def work(cancel: threading.Event) -> dict[str, Any]:
        kick = parse_body(body)
        r = robot_or_error(state, kick.robot)
        simulation.check_work(kick, trials)
        traj = None if kick.is_walk_kick else generate(kick, r)
        report = validate_kick(kick, r, traj)
        if not report.ok:
            raise ApiError(422, "invalid kick", "the kick is invalid: not simulated", report.errors)
        check_playable(kick)
        if cancel.is_set():
            raise CancelledError("the client left before the simulation started")
        outcome = simulation.run(
            kick, r, trials=trials, seed=seed, cancel=cancel, trajectory=traj, record=False
        )
        doc = outcome.summary()
        state.store.save_result_if_unchanged(kick, doc)
        return doc

    return await run_job(request, "simulation", work, cancellable=True)


@_kick_post(
    "/export",
    "Export a valid kick (sent in the body) as a joint trajectory download: csv, json, "
    "npz or ROS 2 trajectory_msgs/JointTrajectory YAML, in the model's units or the robot's own",
    response_class=Response,
    responses={
        200: {
            "description": "the file, as an attachment (Content-Disposition)",
            "content": {"text/csv": {}, "application/zip": {}, "application/yaml": {}},
        }
    },
)
async def post_export(
    request: Request,
    format: FormatQuery = "csv",
    rate: RateQuery = None,
    units: UnitsQuery = "model",
) -> Response:
    """The same file as ``kick-designer export`` writes
    (:func:`designer.tools.export.export_bytes`); 422 for an invalid kick (nothing exported), or
    robot units the platform cannot give."""
    state = get_state(request)
    body = await request.body()

    def work(_: threading.Event) -> tuple[bytes, Kick]:
        kick = parse_body(body)
        r = robot_or_error(state, kick.robot)
        return export_file(kick, r, format, units, rate, f"kick {kick.name!r}"), kick

    data, kick = await run_job(request, "export", work)
    return download(data, kick.robot, kick.name, format, units)


@_kick_post(
    "/retarget", "Retarget a kick to another platform: scaled, fitted within its limits, validated"
)
async def post_retarget(
    request: Request,
    to: str = Query(description="the destination robot's id"),
    scale_time: bool = Query(default=False, description="scale durations by √(leg ratio)"),
) -> dict[str, Any]:
    """The kick on ``to`` (``kick``), its validation there (``report``), what fitting changed
    per element (``adjustments``) and, if it is still invalid, why per element
    (``unresolved``). The same function as the editor's Retarget."""
    state = get_state(request)
    body = await request.body()

    def work(_: threading.Event) -> dict[str, Any]:
        kick = parse_body(body)
        src = robot_or_error(state, kick.robot)
        dst = robot_or_error(state, to)
        result = retarget(kick, src, dst, scale_time=scale_time)
        return {
            "kick": result.kick.model_dump(mode="json"),
            "report": report_json(result.report, state.scrub),
            "adjustments": list(result.adjustments),
            "unresolved": problems_json(list(result.unresolved), state.scrub),
        }

    return await run_job(request, "retarget", work)
