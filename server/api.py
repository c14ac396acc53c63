"""The HTTP API (FastAPI): robots, the kick store, validation, generation, simulation, export.

Every endpoint calls the core library (:mod:`designer`) and the store (:mod:`server.store`), the
same functions the viser editor calls. Bad requests get a 4xx with a JSON body
``{"error": ..., "detail": ..., "problems": [{"path", "message", "severity", "element"}]}``;
the problems are the core's own messages, naming the field, the value and the rule.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import anyio.to_thread
import numpy as np
from fastapi import FastAPI, Header, Query, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, RedirectResponse, Response
from starlette.exceptions import HTTPException as StarletteHTTPException

from designer.errors import KickFileError, PlatformError, Problem, UnknownRobotError
from designer.export import FORMATS, export_bytes
from designer.kickfile import Kick, dump_kick, kick_schema, parse_kick
from designer.limits import MAX_SAMPLES
from designer.platform import Robot, list_robots, load_robot
from designer.trajectory import Trajectory, generate
from designer.validate import validate_kick

from . import simulation
from .limits import MAX_BODY_BYTES, BodyLimitMiddleware
from .store import KickStore, StoreError, check_name

STATIC_DIR = Path(__file__).resolve().parent.parent / "static"
MAX_TRIALS = 20
_KICK_BODY = {
    "required": True,
    "description": "a kick file (format kick-designer.kick/1), at most 1 MiB",
    "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Kick"}}},
}


class ApiError(Exception):
    """A refusal with its HTTP status, a one-line message and the core's problems."""

    def __init__(
        self,
        status: int,
        error: str,
        detail: str,
        problems: list[Problem] | None = None,
        headers: dict[str, str] | None = None,
    ) -> None:
        super().__init__(detail)
        self.status = status
        self.error = error
        self.detail = detail
        self.problems = problems or []
        self.headers = headers


def error_response(
    status: int,
    error: str,
    detail: str,
    problems: list[Problem] | list[dict[str, Any]] | None = None,
    headers: dict[str, str] | None = None,
) -> JSONResponse:
    items = [p.to_json() if isinstance(p, Problem) else p for p in (problems or [])]
    return JSONResponse(
        {"error": error, "detail": detail, "problems": items}, status_code=status, headers=headers
    )


@dataclass
class AppState:
    """What the endpoints share: the store, the robots folder and the editor's address."""

    store: KickStore
    robots_dir: str | None = None
    editor_url: str | None = None
    open_in_editor: Callable[[str, str], None] | None = None
    started: float = field(default_factory=time.time)


# ---------------------------------------------------------------------------- helpers


def robot_or_error(state: AppState, robot_id: str) -> Robot:
    check_name(robot_id, "robot")
    try:
        return load_robot(robot_id, state.robots_dir)
    except UnknownRobotError as exc:
        raise ApiError(404, "unknown robot", str(exc), [Problem("robot", str(exc))]) from None
    except PlatformError as exc:
        msg = f"platform {robot_id!r} is broken: {exc}"
        raise ApiError(422, "broken platform", msg, [Problem("robot", msg)]) from None


async def kick_from_request(request: Request) -> Kick:
    """The request body parsed as a kick file, or 422 with every problem found."""
    body = await request.body()
    if len(body) > MAX_BODY_BYTES:
        raise ApiError(413, "request body too large", f"{len(body)} bytes; the limit is 1 MiB")
    try:
        return parse_kick(body, "request body")
    except KickFileError as exc:
        raise ApiError(
            422,
            "invalid kick file",
            f"the kick file has {len(exc.problems)} problem(s)",
            exc.problems,
        ) from None


def _floats(a: np.ndarray, digits: int = 6) -> list[Any]:
    return np.round(np.asarray(a, dtype=float), digits).tolist()


def trajectory_json(kick: Kick, traj: Trajectory) -> dict[str, Any]:
    """A trajectory as JSON: s, rad, m; poses are (x, y, z, roll, pitch, yaw) in m and rad."""
    return {
        "kick": kick.name,
        "robot": kick.robot,
        "rate_hz": traj.rate,
        "duration_s": float(traj.t[-1]),
        "joint_names": list(traj.joint_names),
        "units": {"t": "s", "q": "rad", "com": "m", "zmp": "m", "poses": "m, rad"},
        "t": _floats(traj.t),
        "q": _floats(traj.q),
        "com": _floats(traj.com),
        "zmp": _floats(traj.zmp),
        "left_foot": _floats(traj.left_foot),
        "torso": _floats(traj.torso),
        "right_foot": _floats(traj.right_foot),
        "element": traj.element.astype(int).tolist(),
        "boundaries": _floats(traj.boundaries),
        "reachable": traj.reachable.astype(bool).tolist(),
    }


def check_samples(kick: Kick, rate: float) -> None:
    n = math.floor(kick.duration * rate) + 1
    if n > MAX_SAMPLES:
        msg = (
            f"rate {rate:g} Hz × duration {kick.duration:g} s = {n} samples; "
            f"the limit is {MAX_SAMPLES}"
        )
        raise ApiError(422, "too many samples", msg, [Problem("rate", msg)])


def robot_summary(robot: Robot) -> dict[str, Any]:
    spec = robot.spec
    return {
        "id": robot.id,
        "name": spec.name,
        "size_class": spec.size_class,
        "mass_kg": round(robot.mass, 4),
        "leg_length_m": round(robot.leg_length, 4),
        "control_rate_hz": spec.control_rate_hz,
    }


def robot_detail(robot: Robot) -> dict[str, Any]:
    spec = robot.spec
    return robot_summary(robot) | {
        "servo": spec.servo.model_dump(),
        "com_margin_m": spec.com_margin_m,
        "fall_height_m": spec.fall_height_m,
        "joints": [
            {
                "name": n,
                "lower_deg": round(math.degrees(lo), 4),
                "upper_deg": round(math.degrees(hi), 4),
                "stance_deg": round(math.degrees(q), 4),
            }
            for n, lo, hi, q in zip(
                robot.joint_names, robot.lower, robot.upper, robot.q_stance, strict=True
            )
        ],
        "legs": {"left": spec.legs.left, "right": spec.legs.right, "ik": spec.legs.ik},
        "stance": {
            b: robot.stance_pose(b).model_dump() for b in ("left_foot", "torso", "right_foot")
        },
        "foot_polygon_m": [list(p) for p in spec.foot.polygon],
        "ball": spec.ball.model_dump(),
    }


def kick_listing(state: AppState, robot: str) -> list[dict[str, Any]]:
    out = []
    for name in state.store.names(robot):
        item: dict[str, Any] = {"robot": robot, "name": name}
        try:
            stored = state.store.get(robot, name)
        except StoreError as exc:
            item |= {"error": exc.message, "problems": [p.to_json() for p in exc.problems]}
            out.append(item)
            continue
        k = stored.kick
        last = state.store.last_result(robot, name)
        if last is not None:
            last = last | {"current": last.get("revision") == stored.revision}
        item |= {
            "revision": stored.revision,
            "type": k.type,
            "kick_foot": k.kick_foot,
            "description": k.description,
            "elements": len(k.elements),
            "duration_s": round(k.duration, 6),
            "modified": stored.modified,
            "last_simulation": last,
            "editor": f"/open/{robot}/{name}",
        }
        out.append(item)
    return out


def _etag(rev: str) -> str:
    return f'"{rev}"'


# ---------------------------------------------------------------------------- the app


def create_app(
    kicks_dir: str | os.PathLike[str],
    robots_dir: str | os.PathLike[str] | None = None,
    editor_url: str | None = None,
    open_in_editor: Callable[[str, str], None] | None = None,
) -> FastAPI:
    """The FastAPI app serving ``kicks_dir`` for the robots in ``robots_dir``.

    ``editor_url`` is the viser editor's address (the landing page links to it);
    ``open_in_editor(robot, name)`` asks the editor to open a kick in the next tab that connects.
    """
    state = AppState(
        store=KickStore(kicks_dir),
        robots_dir=str(robots_dir) if robots_dir is not None else None,
        editor_url=editor_url,
        open_in_editor=open_in_editor,
    )
    app = FastAPI(
        title="kick-designer",
        version="0.1.0",
        description="Design, validate, simulate and export humanoid robot kicks. "
        "Units: metres, degrees in kick files, radians in trajectories, seconds.",
        separate_input_output_schemas=False,
    )
    app.state.designer = state
    app.add_middleware(BodyLimitMiddleware, limit=MAX_BODY_BYTES)

    @app.exception_handler(ApiError)
    async def _api_error(_: Request, exc: ApiError) -> JSONResponse:
        return error_response(exc.status, exc.error, exc.detail, exc.problems, exc.headers)

    @app.exception_handler(StoreError)
    async def _store_error(_: Request, exc: StoreError) -> JSONResponse:
        headers = None
        current = getattr(exc, "current", None)
        if current:
            headers = {"ETag": _etag(current)}
        titles = {404: "not found", 409: "conflict", 422: "bad name", 428: "If-Match required"}
        return error_response(
            exc.status, titles.get(exc.status, "refused"), exc.message, exc.problems, headers
        )

    @app.exception_handler(RequestValidationError)
    async def _request_error(_: Request, exc: RequestValidationError) -> JSONResponse:
        problems = []
        for item in exc.errors():
            loc = [str(k) for k in item.get("loc", ())]
            where = ".".join(loc[1:]) if len(loc) > 1 else ".".join(loc)
            got = item.get("input")
            got_text = "" if got is None else f" (got {got!r:.80})"
            problems.append(Problem(where, f"{item.get('msg', 'invalid')}{got_text}"))
        detail = "; ".join(f"{p.path}: {p.message}" for p in problems)
        return error_response(422, "invalid request", detail, problems)

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = str(exc.detail)
        if exc.status_code == 404:
            detail = f"no endpoint {request.method} {request.url.path}: see /docs"
        elif exc.status_code == 405:
            detail = f"{request.method} is not allowed on {request.url.path}: see /docs"
        return error_response(exc.status_code, str(exc.detail).lower(), detail)

    @app.exception_handler(Exception)
    async def _unexpected(_: Request, exc: Exception) -> JSONResponse:  # pragma: no cover
        return error_response(500, "internal error", f"{type(exc).__name__}: {exc}")

    # ------------------------------------------------------------------ robots

    @app.get("/api/robots", tags=["robots"], summary="List the robot platforms")
    def get_robots() -> list[dict[str, Any]]:
        out = []
        for rid in list_robots(state.robots_dir):
            try:
                out.append(robot_summary(load_robot(rid, state.robots_dir)))
            except PlatformError as exc:
                out.append({"id": rid, "error": str(exc)})
        return out

    @app.get("/api/robots/{robot_id}", tags=["robots"], summary="One platform in detail")
    def get_robot(robot_id: str) -> dict[str, Any]:
        return robot_detail(robot_or_error(state, robot_id))

    # ------------------------------------------------------------------ kicks

    @app.get("/api/kicks", tags=["kicks"], summary="List stored kicks (of one robot)")
    def get_kicks(
        robot: str | None = Query(default=None, description="robot id; all robots if absent"),
    ) -> list[dict[str, Any]]:
        if robot is not None:
            robot_or_error(state, robot)
            return kick_listing(state, robot)
        out: list[dict[str, Any]] = []
        for rid in state.store.robots():
            out += kick_listing(state, rid)
        return out

    @app.get(
        "/api/kicks/{robot}/{name}",
        tags=["kicks"],
        summary="A stored kick, with its revision in the ETag header",
        response_model=Kick,
    )
    def get_kick(robot: str, name: str) -> Response:
        stored = state.store.get(robot, name)
        return Response(
            stored.data, media_type="application/json", headers={"ETag": _etag(stored.revision)}
        )

    @app.put(
        "/api/kicks/{robot}/{name}",
        tags=["kicks"],
        summary="Create or replace a kick (replacing needs If-Match: the revision read)",
        openapi_extra={"requestBody": _KICK_BODY},
        responses={409: {"description": "stale revision: nothing written"}},
    )
    async def put_kick(
        robot: str,
        name: str,
        request: Request,
        if_match: str | None = Header(default=None, description="revision being replaced"),
    ) -> JSONResponse:
        check_name(robot, "robot")
        check_name(name, "name")
        kick = await kick_from_request(request)
        bad = []
        if kick.robot != robot:
            bad.append(Problem("robot", f"{kick.robot!r} differs from {robot!r} in the URL"))
        if kick.name != name:
            bad.append(Problem("name", f"{kick.name!r} differs from {name!r} in the URL"))
        if bad:
            raise ApiError(422, "kick does not match its URL", bad[0].message, bad)
        r = robot_or_error(state, robot)
        report = validate_kick(kick, r)
        rev, created = state.store.put(kick, if_match)
        return JSONResponse(
            {"robot": robot, "name": name, "revision": rev, "created": created}
            | {"report": report.to_json()},
            status_code=201 if created else 200,
            headers={"ETag": _etag(rev)},
        )

    @app.delete(
        "/api/kicks/{robot}/{name}",
        tags=["kicks"],
        summary="Delete a kick (If-Match required; the last version stays in the history)",
        status_code=204,
    )
    def delete_kick(
        robot: str,
        name: str,
        if_match: str | None = Header(default=None, description="revision being deleted"),
    ) -> Response:
        state.store.delete(robot, name, if_match)
        return Response(status_code=204)

    @app.get(
        "/api/kicks/{robot}/{name}/history",
        tags=["kicks"],
        summary="Replaced versions of a kick, newest first",
    )
    def get_history(robot: str, name: str) -> list[dict[str, Any]]:
        return [e.to_json() for e in state.store.history(robot, name)]

    @app.get(
        "/api/kicks/{robot}/{name}/history/{entry}",
        tags=["kicks"],
        summary="One replaced version",
        response_model=Kick,
    )
    def get_history_entry(robot: str, name: str, entry: str) -> Response:
        data = state.store.read_history(robot, name, entry)
        return Response(data, media_type="application/json")

    @app.get(
        "/api/kicks/{robot}/{name}/export",
        tags=["kicks"],
        summary="Export a valid stored kick as a joint trajectory (csv, json or npz)",
        response_class=Response,
    )
    def export_kick(
        robot: str,
        name: str,
        format: Literal["csv", "json", "npz"] = Query(default="csv"),
        rate: float | None = Query(default=None, ge=1, le=2000, description="samples/s"),
    ) -> Response:
        stored = state.store.get(robot, name)
        r = robot_or_error(state, robot)
        rate_hz = rate or r.control_rate
        check_samples(stored.kick, rate_hz)
        report = validate_kick(stored.kick, r)
        if not report.ok:
            raise ApiError(
                422, "invalid kick", f"{robot}/{name} is invalid: nothing exported", report.errors
            )
        data = export_bytes(stored.kick, generate(stored.kick, r, rate_hz), format)
        media = {"csv": "text/csv", "json": "application/json", "npz": "application/zip"}
        return Response(
            data,
            media_type=media[format],
            headers={
                "Content-Disposition": f'attachment; filename="{robot}_{name}.{format}"',
                "ETag": _etag(stored.revision),
            },
        )

    assert set(FORMATS) == {"csv", "json", "npz"}

    # ------------------------------------------------------------------ computing

    @app.post(
        "/api/validate",
        tags=["compute"],
        summary="Validate a kick file: the file itself, then against its robot",
        openapi_extra={"requestBody": _KICK_BODY},
    )
    async def post_validate(request: Request) -> dict[str, Any]:
        body = await request.body()
        try:
            kick = parse_kick(body)
        except KickFileError as exc:
            return {"valid": False, "errors": [p.to_json() for p in exc.problems], "warnings": []}
        try:
            r = robot_or_error(state, kick.robot)
        except ApiError as exc:
            return {"valid": False, "errors": [p.to_json() for p in exc.problems], "warnings": []}
        # CPU work off the event loop, so other requests keep being served
        report = await anyio.to_thread.run_sync(validate_kick, kick, r)
        return report.to_json()

    @app.post(
        "/api/generate",
        tags=["compute"],
        summary="Generate the joint trajectory, COM and ZMP of a kick",
        openapi_extra={"requestBody": _KICK_BODY},
    )
    async def post_generate(
        request: Request,
        rate: float | None = Query(default=None, ge=1, le=2000, description="samples/s"),
    ) -> dict[str, Any]:
        kick = await kick_from_request(request)
        r = robot_or_error(state, kick.robot)
        rate_hz = rate or r.control_rate
        check_samples(kick, rate_hz)
        traj = await anyio.to_thread.run_sync(generate, kick, r, rate_hz)
        return trajectory_json(kick, traj)

    @app.post(
        "/api/simulate",
        tags=["compute"],
        summary="Simulate a kick in MuJoCo with a ball (trials > 1: randomised trials)",
        openapi_extra={"requestBody": _KICK_BODY},
    )
    async def post_simulate(
        request: Request,
        trials: int = Query(default=1, ge=1, le=MAX_TRIALS, description="randomised trials"),
        seed: int = Query(default=0, ge=0, le=2**31 - 1, description="randomisation seed"),
    ) -> dict[str, Any]:
        kick = await kick_from_request(request)
        r = robot_or_error(state, kick.robot)
        report = await anyio.to_thread.run_sync(validate_kick, kick, r)
        if not report.ok:
            raise ApiError(422, "invalid kick", "the kick is invalid: not simulated", report.errors)
        result = await anyio.to_thread.run_sync(
            lambda: simulation.run(kick, r, trials=trials, seed=seed)
        )
        doc = result.summary()
        stored = state.store.read(kick.robot, kick.name)
        if stored is not None and stored[0] == dump_kick(kick).encode():
            state.store.save_result(kick.robot, kick.name, stored[1], doc)
        return doc

    @app.get("/api/schema", tags=["kicks"], summary="The JSON Schema of kick files")
    def get_schema() -> dict[str, Any]:
        return kick_schema()

    # ------------------------------------------------------------------ pages

    @app.get("/api/editor", tags=["pages"], summary="Where the viser editor listens")
    def get_editor() -> dict[str, Any]:
        return {"url": state.editor_url}

    @app.get("/open/{robot}/{name}", tags=["pages"], summary="Open a kick in the editor")
    def open_kick(robot: str, name: str) -> Response:
        state.store.get(robot, name)
        if state.editor_url is None or state.open_in_editor is None:
            raise ApiError(409, "no editor", "the viser editor is not running in this server")
        state.open_in_editor(robot, name)
        return RedirectResponse(state.editor_url, status_code=303)

    @app.get("/", include_in_schema=False)
    def index() -> Response:
        page = STATIC_DIR / "index.html"
        if not page.is_file():
            return JSONResponse({"api": "/docs"})
        return FileResponse(page, media_type="text/html")

    @app.get("/static/{file}", include_in_schema=False)
    def static_file(file: str) -> Response:
        check_name(file.replace(".", "-"), "file")
        path = (STATIC_DIR / file).resolve()
        if not path.is_relative_to(STATIC_DIR) or not path.is_file():
            raise ApiError(404, "not found", f"no static file {file!r}")
        return FileResponse(path)

    return app
