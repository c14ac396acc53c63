"""One process serving the designer: uvicorn (FastAPI, the API and landing page) and viser.

viser is not an ASGI app, so it listens on its own port; both share the store and the core.
Both answer only the addresses they were started on (``Host``), and viser's websocket only the
designer's own pages (``Origin``, :mod:`server.guard.viser_guard`). Bound to anything but loopback,
both require an access token (given, or generated and put in the printed URLs).
"""

from __future__ import annotations

import functools
import gc
import os
import secrets
import signal
import socket
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType

import uvicorn
import viser
from fastapi import FastAPI

from designer.sim import pool

from .editor.context import EditorContext
from .editor.tab import PAGE_SCRIPT, install, tell_tab
from .guard import addresses
from .guard.viser_guard import MAX_TABS, Guard, Policy, start_viser
from .http.api import create_app
from .http.http_protocol import HeaderDeadlineProtocol
from .jobs import JobLimiter
from .store import KickStore

GRACEFUL_S = 10
"""How long a stopping server waits for requests still running (s) before closing them."""
DEFAULT_KICKS = Path(__file__).resolve().parent.parent / "kicks"


@dataclass
class Designer:
    """A running designer: ``url`` (HTTP: API and landing page) and ``editor_url`` (viser),
    both with ``?token=`` when a token is required; ``urls``/``editor_urls`` every address it
    is reached at (a wildcard host: each of this machine's addresses)."""

    url: str
    editor_url: str
    viser_server: viser.ViserServer
    http_server: uvicorn.Server
    http_thread: threading.Thread | None
    context: EditorContext
    guard: Guard
    token: str | None = None
    urls: list[str] = field(default_factory=list)
    editor_urls: list[str] = field(default_factory=list)
    kicks_dir: Path | None = None

    def stop(self) -> None:
        self.http_server.should_exit = True
        if self.http_thread is not None:
            self.http_thread.join(timeout=10)
        self.viser_server.stop()


def access_token(host: str, token: str | None) -> str | None:
    """The token the designer requires: ``token`` if given, else a generated one
    (``secrets.token_urlsafe``) for a host that is not loopback, else None."""
    if token:
        return token
    return None if addresses.is_loopback(host) else secrets.token_urlsafe(16)


def _listen(host: str, port: int) -> socket.socket:
    """A socket bound to ``host:port`` (port 0: a free one) and listening; ``OSError`` when the
    address is taken or not this machine's."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
        sock.listen(2048)  # uvicorn's backlog: a client may connect once the URL is printed
    except OSError:
        sock.close()
        raise
    return sock


def _policy(
    hosts: frozenset[str], ports: tuple[int, int], token: str | None, max_tabs: int
) -> Policy:
    """The guard's policy for the editor on ``ports`` (viser's, then the API's): the accepted
    hosts, the origins of both servers, the token and its cookie (named after viser's port)."""
    vport = ports[0]
    origins = frozenset(addresses.url(h, p, "").lower() for h in hosts for p in ports)
    return Policy(
        hosts=hosts,
        origins=origins,
        token=token,
        cookie=f"kick_designer_token_{vport}",
        max_tabs=max_tabs,
        page_head=PAGE_SCRIPT,
    )


def _http_server(
    app: FastAPI, sock: socket.socket, background: bool
) -> tuple[uvicorn.Server, threading.Thread | None]:
    """uvicorn serving ``app`` on ``sock``, run in a daemon thread when ``background`` (else the
    caller runs it)."""
    config = uvicorn.Config(
        app,
        http=HeaderDeadlineProtocol,
        log_level="warning",
        access_log=False,
        timeout_graceful_shutdown=GRACEFUL_S,
    )
    server = uvicorn.Server(config)
    thread = None
    if background:
        thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
        thread.start()
    return server, thread


def _start_editor(
    host: str, viser_port: int, ctx: EditorContext
) -> tuple[viser.ViserServer, Guard]:
    """viser on ``host:viser_port`` behind a new guard (its policy set once the API's port is
    known), with the editor installed for every tab that connects."""
    guard = Guard()
    vs = start_viser(host, viser_port, guard)
    install(vs, ctx)
    guard.on_refused = functools.partial(tell_tab, vs, ctx)
    return vs, guard


def start(
    host: str = "127.0.0.1",
    port: int = 8000,
    viser_port: int = 8080,
    kicks_dir: str | os.PathLike[str] | None = None,
    robots_dir: str | os.PathLike[str] | None = None,
    open_robot: str = "darwin_op",
    open_kick: str = "front_right",
    background: bool = True,
    token: str | None = None,
    max_tabs: int = MAX_TABS,
    full_lighting: bool = True,
) -> Designer:
    """Start viser, then uvicorn (port 0: a free port). ``background=False``: caller runs
    ``designer.http_server.run(sockets=...)`` itself (see :func:`serve_forever`).

    ``token``: required of every client (page, websocket, API); on a host that is not loopback
    one is generated when none is given. ``max_tabs``: editor tabs served at once.
    ``full_lighting``: whether new tabs draw shadows and environment light (off for browsers
    without a GPU)."""
    kicks = Path(kicks_dir) if kicks_dir is not None else DEFAULT_KICKS
    robots = str(robots_dir) if robots_dir is not None else None
    token = access_token(host, token)
    hosts = addresses.accepted_hosts(host)
    jobs = JobLimiter()  # one set of compute slots for the API and every editor tab
    ctx = EditorContext(
        store=KickStore(kicks),
        robots_dir=robots,
        default_robot=open_robot,
        default_kick=open_kick,
        jobs=jobs,
        full_lighting=full_lighting,
    )
    vs, guard = _start_editor(host, viser_port, ctx)
    vport = vs.get_port()
    query = f"?token={token}" if token else ""
    shown = addresses.display_addresses(host)
    editor_urls = [addresses.url(h, vport, "/" + query) for h in shown]
    try:
        sock = _listen(host, port)
    except OSError:
        vs.stop()
        raise
    actual = sock.getsockname()[1]
    guard.set_policy(_policy(hosts, (vport, actual), token, max_tabs))
    app = create_app(
        kicks,
        robots,
        editor_url=editor_urls[0],
        allowed_hosts=[f"[{h}]:{actual}" if ":" in h else f"{h}:{actual}" for h in sorted(hosts)],
        token=token,
        jobs=jobs,
    )
    server, thread = _http_server(app, sock, background)
    urls = [addresses.url(h, actual, "/" + query) for h in shown]
    designer = Designer(
        urls[0], editor_urls[0], vs, server, thread, ctx, guard, token, urls, editor_urls, kicks
    )
    designer._socket = sock  # type: ignore[attr-defined]
    return designer


def freeze_startup_objects() -> None:
    """Move every object alive now (modules, models, caches built at start) out of the garbage
    collector's reach (``gc.freeze``): its full collections then walk only what requests make.
    On the development VM an edit that met a full collection waited 84–114 ms for it; with the
    start frozen, 12–15 ms. Call it once, in a process that serves (not one that starts and
    stops designers, like the tests: what it freezes is never freed)."""
    gc.collect()
    gc.freeze()


def serve_forever(designer: Designer, ready: Callable[[], None] | None = None) -> None:
    """Run uvicorn in this thread until SIGINT or SIGTERM, then stop viser and the trial pool
    (its forkserver, resource tracker and workers). ``ready`` is called once both signals are
    caught (print the addresses there): a signal that arrives before uvicorn has installed its
    own handlers still stops it. Without that, a SIGINT in uvicorn's start-up cancelled its
    lifespan task, which uvicorn swallows, and the server ran on (a CI run hung on it); and
    SIGTERM's default action ended the process at once, skipping every ``finally`` and
    ``atexit``, so the pool's processes outlived it."""

    def stop(signum: int, frame: FrameType | None) -> None:
        server = designer.http_server
        server.force_exit = server.should_exit  # a second signal: do not wait for clients
        server.should_exit = True

    previous = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        freeze_startup_objects()
        if ready is not None:
            ready()
        designer.http_server.run(sockets=[designer._socket])  # type: ignore[attr-defined]
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        designer.viser_server.stop()
        pool.shutdown()
