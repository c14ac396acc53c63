"""The viser editor answers only the designer's own pages, with its token, up to a tab limit.

viser 1.1.1 serves its client page and its websocket on one port through the ``websockets``
library (``websockets.asyncio.server.serve``, with a ``process_request`` that serves the page)
and has no option for checking ``Origin``, ``Host`` or a token. :func:`start_viser` builds the
:class:`viser.ViserServer` while ``websockets.asyncio.server.serve`` is wrapped: viser's own
call (recognised by its handler, ``WebsockServer._background_worker.<locals>.ws_handler``)
gets :class:`Guard`'s ``process_request`` in front of viser's and its handler wrapped; any other
call passes through unchanged, and the wrapper is removed as soon as viser has started. If viser
ever stops calling ``serve`` that way, :func:`start_viser` refuses to run the editor unguarded.

Refusals (HTTP 403 with a one-line text body, before any GUI message is sent):

- a ``Host`` that is not an address the server was started on (DNS rebinding), page or
  websocket;
- a websocket handshake whose ``Origin`` is not the editor's own origin or the API's;
- with a token: a request that carries it neither as ``?token=`` nor in the cookie that a page
  opened with ``?token=`` sets (viser's client drops the page's query string from its websocket
  URL, so the cookie carries the token to the handshake).

A tab beyond :attr:`Policy.max_tabs` is accepted and closed at once with code 1002 and a reason:
viser's client shows a 1002 close's reason as a "Connection rejected" notification, and keeps
retrying, so the tab connects by itself when another one closes.
"""

from __future__ import annotations

import dataclasses
import gzip
import http
import http.cookies
import secrets
import threading
from collections.abc import Awaitable, Callable
from dataclasses import dataclass
from typing import Any
from urllib.parse import parse_qs, urlsplit

import viser
import websockets.asyncio.server as ws_server
from websockets.asyncio.server import ServerConnection
from websockets.http11 import Request, Response

from designer.errors import KickDesignerError

PAGE_PREFIXES = ("/kick/",)
"""Paths served as viser's page too (the editor's ``/kick/<robot>/<name>`` addresses: the page
opens its websocket at its own path, which tells the editor the kick to open)."""

MAX_TABS = 8
"""Editor tabs (websocket connections) served at once."""

TOKEN_PARAM = "token"
TAB_LIMIT_CLOSE_CODE = 1002  # the one close code viser's client shows the reason of

ProcessRequest = Callable[[ServerConnection, Request], Any]
Handler = Callable[[ServerConnection], Awaitable[None]]


class GuardError(KickDesignerError):
    """The editor's connection handling could not be guarded: it is not started."""


@dataclass(frozen=True)
class Policy:
    """Who may connect. ``hosts``: accepted ``Host`` names (lower-case, no port, IPv6 without
    brackets); ``origins``: accepted websocket ``Origin`` values (``http://host:port``);
    ``token``: required when not None; ``cookie``: the cookie carrying it; ``page_head``: HTML
    added to the head of viser's page (a script of the designer's own)."""

    hosts: frozenset[str]
    origins: frozenset[str]
    token: str | None = None
    cookie: str = "kick_designer_token"
    max_tabs: int = MAX_TABS
    page_head: str = ""


def _host_name(value: str) -> str | None:
    try:
        return urlsplit("//" + value).hostname
    except ValueError:
        return None


def _short(value: str, n: int = 60) -> str:
    return value if len(value) <= n else value[: n - 1] + "…"


def _query_token(path: str) -> str | None:
    values = parse_qs(urlsplit(path).query).get(TOKEN_PARAM)
    return values[0] if values else None


def _cookie_token(header: str | None, name: str) -> str | None:
    if not header:
        return None
    jar = http.cookies.SimpleCookie()
    try:
        jar.load(header)
    except http.cookies.CookieError:
        return None
    morsel = jar.get(name)
    return morsel.value if morsel is not None else None


def _same(given: str | None, token: str) -> bool:
    return given is not None and secrets.compare_digest(given.encode(), token.encode())


def _header(request: Request, name: str) -> str | None:
    """The header's value, or None when it is missing or given more than once."""
    values = request.headers.get_all(name)
    return values[0] if len(values) == 1 else None


def is_websocket(request: Request) -> bool:
    """True for a websocket upgrade request (any spelling of ``Upgrade: websocket``)."""
    return any("websocket" in v.lower() for v in request.headers.get_all("Upgrade"))


def refusal(policy: Policy | None, request: Request) -> str | None:
    """Why ``request`` is refused (one line for the 403 body), or None to let it through."""
    if policy is None:
        return "the editor is starting: reload in a moment"
    host = _header(request, "Host")
    name = _host_name(host) if host else None
    if name is None or name not in policy.hosts:
        return (
            f"Host {_short(host or '')!r} is not an address this kick-designer serves "
            f"(open the address that kick-designer serve printed)"
        )
    if is_websocket(request):
        origin = _header(request, "Origin")
        if origin is None or origin.lower() not in policy.origins:
            return (
                f"Origin {_short(origin or '(none)')!r} is not the kick-designer's own page: "
                f"only its editor and its API pages may connect"
            )
    if policy.token is not None:
        given = [
            _query_token(request.path),
            _cookie_token(_header(request, "Cookie"), policy.cookie),
        ]
        if not any(_same(g, policy.token) for g in given):
            return (
                "this kick-designer needs its access token: open the address that "
                "kick-designer serve printed (it ends in ?token=...)"
            )
    return None


class Guard:
    """Checks every request to viser against a :class:`Policy` and counts the open tabs.

    ``policy`` is None until the designer knows its ports (:meth:`set_policy`): until then every
    request is refused.
    """

    def __init__(self) -> None:
        self.policy: Policy | None = None
        self._lock = threading.Lock()
        self._open = 0
        self.refused: list[str] = []  # the last refusals, newest last (at most 20)
        self._pages: dict[tuple[bytes, str], bytes] = {}

    def set_policy(self, policy: Policy) -> None:
        self.policy = policy

    @property
    def open_tabs(self) -> int:
        with self._lock:
            return self._open

    def _note(self, reason: str) -> None:
        with self._lock:
            self.refused.append(reason)
            del self.refused[:-20]

    def wrap_process_request(self, inner: ProcessRequest | None) -> ProcessRequest:
        """``process_request`` refusing what :func:`refusal` refuses, then viser's; a page
        opened with a valid ``?token=`` gets the token cookie."""

        def process_request(connection: ServerConnection, request: Request) -> Any:
            policy = self.policy
            reason = refusal(policy, request)
            if reason is not None:
                self._note(reason)
                return connection.respond(http.HTTPStatus.FORBIDDEN, reason + "\n")
            if not is_websocket(request) and request.path.startswith(PAGE_PREFIXES):
                query = urlsplit(request.path).query
                request = dataclasses.replace(request, path="/" + (f"?{query}" if query else ""))
            response = inner(connection, request) if inner is not None else None
            assert policy is not None
            if isinstance(response, Response) and policy.page_head:
                self._add_head(response, policy.page_head)
            if (
                isinstance(response, Response)
                and policy.token is not None
                and _same(_query_token(request.path), policy.token)
            ):
                response.headers["Set-Cookie"] = (
                    f"{policy.cookie}={policy.token}; Path=/; HttpOnly; SameSite=Strict"
                )
            return response

        return process_request

    def _add_head(self, response: Response, head: str) -> None:
        """Insert ``head`` after ``<head>`` of an HTML page (gzipped or not), in place."""
        if response.status_code != 200 or "text/html" not in response.headers.get(
            "Content-Type", ""
        ):
            return
        encoding = response.headers.get("Content-Encoding", "identity")
        original = bytes(response.body)
        key = (original[:64] + original[-64:], encoding)
        cached = self._pages.get(key)
        if cached is None:
            html = gzip.decompress(original) if encoding == "gzip" else original
            html = html.replace(b"<head>", b"<head>" + head.encode(), 1)
            cached = gzip.compress(html) if encoding == "gzip" else html
            with self._lock:
                self._pages[key] = cached
        body = cached
        response.body = body
        del response.headers["Content-Length"]  # Headers holds every value set: replace it
        response.headers["Content-Length"] = str(len(body))

    def wrap_handler(self, inner: Handler) -> Handler:
        """viser's connection handler, refused (closed with a reason) beyond the tab limit."""

        async def handler(connection: ServerConnection) -> None:
            limit = self.policy.max_tabs if self.policy is not None else 0
            with self._lock:
                full = self._open >= limit
                if not full:
                    self._open += 1
            if full:
                reason = (
                    f"this kick-designer already serves {limit} editor tabs: close one, "
                    f"this tab then connects by itself"
                )
                self._note(reason)
                await connection.close(TAB_LIMIT_CLOSE_CODE, reason)
                return
            try:
                await inner(connection)
            finally:
                with self._lock:
                    self._open -= 1

        return handler


_PATCH_LOCK = threading.Lock()
_VISER_HANDLER = "WebsockServer._background_worker.<locals>.ws_handler"


def start_viser(host: str, port: int, guard: Guard) -> viser.ViserServer:
    """A started :class:`viser.ViserServer` on ``host:port`` whose page and websocket go
    through ``guard``; :class:`GuardError` (nothing left running) if viser could not be hooked."""
    original = ws_server.serve
    hooked: list[bool] = []

    def serve(handler: Any, *args: Any, **kwargs: Any) -> Any:
        if getattr(handler, "__qualname__", "") == _VISER_HANDLER:
            kwargs["process_request"] = guard.wrap_process_request(kwargs.get("process_request"))
            handler = guard.wrap_handler(handler)
            hooked.append(True)
        return original(handler, *args, **kwargs)

    with _PATCH_LOCK:
        ws_server.serve = serve  # type: ignore[misc, assignment]
        try:
            vs = viser.ViserServer(host=host, port=port, verbose=False)
        finally:
            ws_server.serve = original  # type: ignore[misc]
    if not hooked:
        vs.stop()
        raise GuardError(
            f"viser {viser.__version__} no longer starts its server through "
            "websockets.asyncio.server.serve: the editor cannot check Origin, Host or the token, "
            "so it is not started"
        )
    return vs
