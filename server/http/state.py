"""What the API's routers share: the store, the robots, the job limiter, and the helpers that
turn a request into core calls (robot lookup, kick parsing, bounded jobs off the event loop)."""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Annotated, TypeVar

import anyio
import anyio.to_thread
from fastapi import Depends, Request

from designer.errors import CancelledError, KickFileError, PlatformError, Problem, UnknownRobotError
from designer.kick.io import Kick, parse_kick
from designer.robot.platform import Robot, load_robot

from ..jobs import JobLimiter
from ..store import KickStore, check_name
from .body_limit import MAX_BODY_BYTES
from .http_errors import ApiError, PathScrubber

T = TypeVar("T")
DISCONNECT_POLL_S = 0.1
"""How often a cancellable job checks whether its client is still there (s)."""


@dataclass
class AppState:
    """What the endpoints share: the store, the robots folder, the editor's address, the job
    limiter and the scrubber of server paths."""

    store: KickStore
    robots_dir: str | None = None
    editor_url: str | None = None
    jobs: JobLimiter = field(default_factory=JobLimiter)
    scrub: PathScrubber = field(default_factory=PathScrubber)
    started: float = field(default_factory=time.time)


def get_state(request: Request) -> AppState:
    """The :class:`AppState` of the app serving ``request`` (a FastAPI dependency)."""
    state = request.app.state.designer
    assert isinstance(state, AppState)
    return state


State = Annotated[AppState, Depends(get_state)]
"""The app's state as an endpoint parameter."""


def robot_or_error(state: AppState, robot_id: str) -> Robot:
    """The platform ``robot_id``, or 404 (unknown) / 422 (broken folder). Reads files: call it
    off the event loop."""
    check_name(robot_id, "robot")
    try:
        return load_robot(robot_id, state.robots_dir)
    except UnknownRobotError as exc:
        raise ApiError(404, "unknown robot", str(exc), [Problem("robot", str(exc))]) from None
    except (PlatformError, OSError) as exc:
        text = str(exc) if isinstance(exc, PlatformError) else type(exc).__name__
        msg = f"platform {robot_id!r} is broken: {state.scrub(text)}"
        raise ApiError(422, "broken platform", msg, [Problem("robot", msg)]) from None


def parse_body(body: bytes) -> Kick:
    """The request body parsed as a kick file, or 422 with every problem found."""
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


async def _watch_disconnect(request: Request, cancel: threading.Event) -> None:
    while not await request.is_disconnected():
        await anyio.sleep(DISCONNECT_POLL_S)
    cancel.set()


async def run_job(
    request: Request,
    what: str,
    work: Callable[[threading.Event], T],
    *,
    cancellable: bool = False,
) -> T:
    """Run ``work(cancel)`` in a worker thread holding one of the limiter's slots (else
    :class:`server.jobs.BusyError`, 503). With ``cancellable``, ``cancel`` is set as soon as the
    client disconnects (and the job is not started at all if it already has); ``work`` passes it
    on to the core (:func:`designer.sim.trials.run_trials`). The slot is held until the thread
    ends, even when the request is cancelled."""
    state = get_state(request)
    cancel = threading.Event()
    with state.jobs.slot(what):
        if cancellable and await request.is_disconnected():
            raise CancelledError(f"the client left before {what} started")
        if not cancellable:
            return await anyio.to_thread.run_sync(work, cancel)
        failure: Exception | None = None
        async with anyio.create_task_group() as tg:
            tg.start_soon(_watch_disconnect, request, cancel)
            try:
                result = await anyio.to_thread.run_sync(work, cancel)
            except Exception as exc:  # raised below, outside the task group (no ExceptionGroup)
                failure = exc
            finally:
                tg.cancel_scope.cancel()
        if failure is not None:
            raise failure
        return result
