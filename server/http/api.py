"""The HTTP API (FastAPI): robots, the kick store, validation, generation, simulation, export.

Every endpoint calls the core library (:mod:`designer`) and the store (:mod:`server.store`), the
same functions the viser editor calls. :func:`create_app` assembles the routers of
:mod:`server.http.routes`, the error handlers of :mod:`server.http.http_errors` and the middleware
of :mod:`server.http.middleware` (Host, token, Origin and Content-Type checks) and
:mod:`server.http.body_limit` (body size). Bad requests get a 4xx with a JSON body
``{"error": ..., "detail": ..., "problems": [{"path", "message", "severity", "element"}]}``;
the problems are the core's own messages, naming the field, the value and the rule.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from fastapi import FastAPI

from designer.robot.platform import robots_dir as default_robots_dir

from ..guard.addresses import token_problem
from ..jobs import JobLimiter
from ..store import KickStore
from .body_limit import MAX_BODY_BYTES, BodyLimitMiddleware
from .http_errors import (
    ApiError,
    CatchAllMiddleware,
    PathScrubber,
    error_response,
    install_handlers,
)
from .middleware import LOOPBACK_HOSTS, RequestGuard, host_patterns
from .routes import compute, kicks, pages, robots
from .state import AppState

__all__ = ["ApiError", "AppState", "create_app", "error_response"]


def _app_state(
    kicks_dir: str | os.PathLike[str],
    robots_dir: str | os.PathLike[str] | None,
    editor_url: str | None,
    jobs: JobLimiter | None,
) -> AppState:
    """What the routes share: the kick store, the robots folder, the editor's address, the job
    limiter and a scrubber that shows the two folders' paths as ``""`` and ``robots/``."""
    robots_path = str(robots_dir) if robots_dir is not None else None
    store = KickStore(os.fspath(kicks_dir))
    scrub = PathScrubber([(store.root, ""), (default_robots_dir(robots_path), "robots/")])
    return AppState(
        store=store,
        robots_dir=robots_path,
        editor_url=editor_url,
        jobs=jobs if jobs is not None else JobLimiter(),
        scrub=scrub,
    )


def create_app(
    kicks_dir: str | os.PathLike[str],
    robots_dir: str | os.PathLike[str] | None = None,
    editor_url: str | None = None,
    *,
    allowed_hosts: Sequence[str] | None = None,
    token: str | None = None,
    jobs: JobLimiter | None = None,
) -> FastAPI:
    """The FastAPI app serving ``kicks_dir`` for the robots in ``robots_dir``.

    ``editor_url`` is the viser editor's address (the landing page links to it; ``/open/ROBOT/NAME``
    redirects to the editor's page for that kick, ``/kick/ROBOT/NAME``).

    ``allowed_hosts``: the values of the ``Host`` header the app answers, each ``host`` (any
    port) or ``host:port`` (IPv6 in brackets: ``[::1]:8000``); pass the addresses the server
    was started on (``serve --host``). Default: the loopback names ``127.0.0.1``,
    ``localhost`` and ``[::1]``, any port. Any other Host (DNS rebinding) gets 400.

    ``token``: when set, every request (API, pages, docs) must carry it, as
    ``Authorization: Bearer <token>``, the ``kick_designer_token`` cookie, or ``?token=<token>``
    (a GET with it sets the cookie: HttpOnly, SameSite=Strict); else 401. Letters, digits and
    ``._~-`` only (``secrets.token_urlsafe()`` makes one). Required in practice when
    ``allowed_hosts`` reaches beyond loopback.

    ``jobs``: the limiter of concurrent compute jobs (validation, generation, export,
    simulation, saving); share one with the editor. Default: one slot per core; a request
    beyond it gets 503 with ``Retry-After``.
    """
    if token is not None and (problem := token_problem(token)) is not None:
        raise ValueError(f"token: {problem}")
    hosts = tuple(allowed_hosts) if allowed_hosts is not None else LOOPBACK_HOSTS
    host_patterns([h for h in hosts if h != "*"])  # ValueError now, not at the first request
    state = _app_state(kicks_dir, robots_dir, editor_url, jobs)
    app = FastAPI(
        title="kick-designer",
        version="0.1.0",
        description="Design, validate, simulate and export humanoid robot kicks. "
        "Units: metres, degrees in kick files, radians in trajectories, seconds. "
        "Request bodies are application/json (else 415); compute endpoints answer 503 with "
        "Retry-After when every compute slot is busy.",
        separate_input_output_schemas=False,
        docs_url=None,
        redoc_url=None,
    )
    app.state.designer = state
    install_handlers(app, state.scrub)
    for module in (robots, kicks, compute, pages):
        app.include_router(module.router)
    # the last added is the outermost: catch-all, then the guard, then the body limit
    app.add_middleware(BodyLimitMiddleware, limit=MAX_BODY_BYTES)
    app.add_middleware(
        RequestGuard,
        allowed_hosts=hosts,
        token=token,
    )
    app.add_middleware(CatchAllMiddleware)
    return app
