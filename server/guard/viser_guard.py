"""The viser editor answers only the designer's own pages, with its token, up to a tab limit.

viser 1.1.1 serves its client page and its websocket on one port through the ``websockets``
library (``websockets.asyncio.server.serve``, with a ``process_request`` that serves the page)
and has no option for checking ``Origin``, ``Host`` or a token. :func:`start_viser` builds the
:class:`viser.ViserServer` while ``websockets.asyncio.server.serve`` is wrapped: viser's own
call (recognised by its handler: :func:`server.viser_adapter.is_viser_ws_handler`)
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

What a tab sends is metered before viser reads it (:class:`MeteredConnection`, the connection
viser's handler is given, with :class:`Limits`): a message beyond ``max_message_bytes`` is
refused by ``websockets`` itself (``max_size``: close 1009, before it is buffered); more
messages than the token bucket allows (``rate`` a second, ``burst`` at once) or a message that
is not viser's msgpack closes the tab with 1002 and the reason. File uploads (viser's upload
button) are checked as their parts arrive: a declared size beyond ``max_upload_bytes``, more
parts than ``max_upload_parts``, parts adding up to more than was declared, or more than
``max_uploads`` transfers open at once: the transfer's messages are dropped from then on (viser
keeps at most what it was given, and frees it when the tab closes) and
:attr:`Guard.on_refused` is told why, for the tab to show.

The page runs only its own scripts and talks only to its own server (:class:`PageTemplate`):

- every response carries a Content-Security-Policy, ``X-Frame-Options: DENY``,
  ``X-Content-Type-Options: nosniff`` and ``Referrer-Policy: no-referrer``; the page's policy
  (:func:`page_csp`) allows scripts only with the response's nonce (viser's loader, the
  designer's ``page_head`` scripts, and the module script the loader creates, which the guard
  gives the nonce by patching the loader's text), WebAssembly (the loader's zstd decoder),
  connections to its own origin only (``connect-src 'self'``: the websocket), images and media
  from itself, ``data:`` and ``blob:``, no frames, no plugins, no ``<base>``, no form posts, and
  no framing (``frame-ancestors 'none'``);
- a page address naming another server (:data:`SERVER_PARAMS`: viser's client connects to
  ``?websocket=``'s address and fetches ``?playbackPath=``'s recording) is redirected to itself
  without them.

If viser's page no longer has the shape the patch expects, :func:`start_viser` refuses to start
the editor (:class:`GuardError`).
"""

from __future__ import annotations

import asyncio
import dataclasses
import http
import http.cookies
import re
import secrets
import threading
import time
import zlib
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any
from urllib.parse import parse_qs, parse_qsl, urlencode, urlsplit

import msgspec
import viser
import websockets.asyncio.server as ws_server
from websockets.asyncio.server import ServerConnection
from websockets.exceptions import ConnectionClosedError
from websockets.frames import Close
from websockets.http11 import Request, Response

from designer.errors import KickDesignerError
from designer.kick.io import MAX_FILE_BYTES

from ..viser_adapter import VISER_PAGE, is_viser_ws_handler

PAGE_PREFIXES = ("/kick/",)
"""Paths served as viser's page too (the editor's ``/kick/<robot>/<name>`` addresses: the page
opens its websocket at its own path, which tells the editor the kick to open)."""

MAX_TABS = 8
"""Editor tabs (websocket connections) served at once."""

TOKEN_PARAM = "token"
TAB_LIMIT_CLOSE_CODE = 1002  # the one close code viser's client shows the reason of

SERVER_PARAMS = frozenset({"websocket", "playbackPath"})
"""Query parameters viser's client reads as a server to talk to: ``websocket`` (the websocket
address it connects to instead of the page's own) and ``playbackPath`` (a recording it fetches
and plays instead of connecting). A page address holding one is redirected without them."""

"""The page viser serves (its only file: every other path is a 404)."""

_LOADER_MODULE = b'e.type="module";'
"""In viser's loader script: where it makes the ``<script type="module">`` holding the client
(``textContent`` set from the decompressed bundle); the guard gives it the nonce there."""

_NONCE_SLOT = b"\0"  # where the nonce goes in a page template (a page holds no NUL)

NONCE_BYTES = 18
"""Random bytes of a page's nonce (24 URL-safe base64 characters)."""

SECURITY_HEADERS = (
    ("X-Frame-Options", "DENY"),
    ("X-Content-Type-Options", "nosniff"),
    ("Referrer-Policy", "no-referrer"),
)
"""Sent with every response of the editor's port (the page, refusals, 404s)."""

OTHER_CSP = "default-src 'none'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'"
"""The policy of every response but the page (a refusal's text, a 404): nothing runs."""


def page_csp(nonce: str) -> str:
    """The page's Content-Security-Policy with script nonce ``nonce``: what viser's client needs
    (WebAssembly, ``blob:`` workers, ``data:``/``blob:`` images, media and fetches, inline
    styles of its CSS-in-JS) and nothing else."""
    return "; ".join(
        (
            "default-src 'none'",
            f"script-src 'nonce-{nonce}' 'wasm-unsafe-eval'",
            "style-src 'self' 'unsafe-inline'",
            "img-src 'self' data: blob:",
            "font-src 'self' data:",
            "media-src 'self' data: blob:",
            "connect-src 'self' data: blob:",
            "worker-src 'self' blob:",
            "frame-src 'none'",
            "object-src 'none'",
            "base-uri 'none'",
            "form-action 'none'",
            "frame-ancestors 'none'",
        )
    )


ProcessRequest = Callable[[ServerConnection, Request], Any]
Handler = Callable[[ServerConnection], Awaitable[None]]


class GuardError(KickDesignerError):
    """The editor's connection handling could not be guarded: it is not started."""


@dataclass(frozen=True)
class Limits:
    """What one tab may send. ``max_message_bytes``: one websocket message (viser's upload
    button sends 512 KiB parts); ``rate``, ``burst``: messages a second, and at once (viser's
    client throttles each GUI input to one update per 50 ms and the camera to one per 20 ms);
    ``max_upload_bytes``: one uploaded file (the kick file limit); ``max_upload_parts``: parts
    of one upload; ``max_uploads``: uploads in progress at once."""

    max_message_bytes: int = MAX_FILE_BYTES + 64 * 1024
    """(Given to :func:`start_viser`: ``websockets`` enforces it.)"""
    rate: float = 200.0
    burst: int = 400
    max_upload_bytes: int = MAX_FILE_BYTES
    max_upload_parts: int = 16
    max_uploads: int = 2


@dataclass(frozen=True)
class Policy:
    """Who may connect. ``hosts``: accepted ``Host`` names (lower-case, no port, IPv6 without
    brackets); ``origins``: accepted websocket ``Origin`` values (``http://host:port``);
    ``token``: required when not None; ``cookie``: the cookie carrying it; ``page_head``: HTML
    added to the head of viser's page (a script of the designer's own); ``limits``: what a tab
    may send."""

    hosts: frozenset[str]
    origins: frozenset[str]
    token: str | None = None
    cookie: str = "kick_designer_token"
    max_tabs: int = MAX_TABS
    page_head: str = ""
    limits: Limits = field(default_factory=Limits)


def _deflate(data: bytes) -> bytes:
    """``data`` as raw deflate blocks ending on a byte boundary (a sync flush): such pieces
    joined, then :data:`_DEFLATE_END`, are one deflate stream."""
    c = zlib.compressobj(6, zlib.DEFLATED, -zlib.MAX_WBITS)
    return c.compress(data) + c.flush(zlib.Z_SYNC_FLUSH)


_DEFLATE_END = zlib.compressobj(6, zlib.DEFLATED, -zlib.MAX_WBITS).flush()  # an empty last block
_GZIP_HEADER = b"\x1f\x8b\x08\x00\x00\x00\x00\x00\x00\xff"  # deflate, no name, no time


@dataclass(frozen=True)
class PageTemplate:
    """viser's page with the designer's ``<head>`` scripts, split at each place a response's
    nonce goes (every ``<script>`` tag's ``nonce`` attribute, and the module script viser's
    loader creates); each part also deflated once, so a gzipped page costs only its nonces'
    compression."""

    parts: tuple[bytes, ...]
    deflated: tuple[bytes, ...]

    @classmethod
    def build(cls, page: bytes, head: str = "") -> PageTemplate:
        """The template of viser's ``page`` with ``head`` (``<script>`` tags without
        attributes) after its ``<head>``; :class:`GuardError` if the page is not the shape
        the nonces are put in (one ``<head>``, one ``<script`` tag: the loader, one place where
        it makes the module script)."""
        problems = [
            f"{count} {what!r} (expected 1)"
            for what, count in (
                ("<head>", page.count(b"<head>")),
                ("<script", page.count(b"<script")),
                (_LOADER_MODULE.decode(), page.count(_LOADER_MODULE)),
            )
            if count != 1
        ]
        if _NONCE_SLOT in page:
            problems.append("a NUL byte in the page")
        if head.count("<script") != head.count("<script>"):
            problems.append("a page_head script tag with attributes")
        if problems:
            raise GuardError(
                f"viser {viser.__version__}'s page is not the shape the editor's "
                f"Content-Security-Policy patches ({'; '.join(problems)}): the editor is not "
                "started"
            )
        slot = b'nonce="' + _NONCE_SLOT + b'"'
        html = page.replace(b"<script", b"<script " + slot, 1)
        html = html.replace(_LOADER_MODULE, _LOADER_MODULE + b"e.nonce=" + slot[6:] + b";", 1)
        own = head.encode().replace(b"<script>", b"<script " + slot + b">")
        html = html.replace(b"<head>", b"<head>" + own, 1)
        parts = tuple(html.split(_NONCE_SLOT))
        return cls(parts=parts, deflated=tuple(_deflate(p) for p in parts))

    def render(self, nonce: str) -> bytes:
        """The page with ``nonce`` (URL-safe base64) in every slot."""
        return nonce.encode().join(self.parts)

    def render_gzip(self, nonce: str) -> bytes:
        """:meth:`render`, gzipped."""
        n = nonce.encode()
        crc = 0
        for i, part in enumerate(self.parts):
            crc = zlib.crc32(part, crc if i == 0 else zlib.crc32(n, crc))
        size = sum(map(len, self.parts)) + len(n) * (len(self.parts) - 1)
        body = _deflate(n).join(self.deflated) + _DEFLATE_END
        trailer = crc.to_bytes(4, "little") + (size & 0xFFFFFFFF).to_bytes(4, "little")
        return _GZIP_HEADER + body + trailer


def _secure(response: Response, csp: str) -> Response:
    """``response`` with :data:`SECURITY_HEADERS` and the Content-Security-Policy ``csp``."""
    for name, value in (*SECURITY_HEADERS, ("Content-Security-Policy", csp)):
        if name in response.headers:
            del response.headers[name]
        response.headers[name] = value
    return response


_SAFE_PATH = re.compile(r"/(?:[A-Za-z0-9_.~-]+/?)*")


def without_server_params(path: str) -> str | None:
    """``path`` (a page request's path and query) without :data:`SERVER_PARAMS`, or None when
    it names none. The path is kept only if it is a plain one (else ``/``: never a redirect to
    ``//elsewhere``)."""
    parts = urlsplit(path)
    query = parse_qsl(parts.query, keep_blank_values=True)
    if not any(k in SERVER_PARAMS for k, _ in query):
        return None
    kept = urlencode([(k, v) for k, v in query if k not in SERVER_PARAMS])
    where = parts.path if _SAFE_PATH.fullmatch(parts.path) else "/"
    return where + (f"?{kept}" if kept else "")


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


class _Kind(msgspec.Struct):
    type: str


class _Upload(msgspec.Struct):
    """The fields of viser's ``FileTransferStartUpload`` and ``FileTransferPart`` checked here."""

    type: str
    transfer_uuid: str
    filename: str = ""
    size_bytes: int = 0
    part_count: int = 0
    part_index: int = -1
    content: bytes = b""


_START = "FileTransferStartUpload"
_PART = "FileTransferPart"


@dataclass
class _Transfer:
    name: str
    size: int
    parts: int
    received: int = 0
    seen: set[int] = field(default_factory=set)
    refused: bool = False
    passed: bool = False  # its start reached viser, which buffers its parts until complete

    @property
    def held(self) -> bool:
        """viser holds parts of it (a refused one's until the tab closes)."""
        return self.passed and len(self.seen) < self.parts


class Meter:
    """One tab's message budget and its uploads in progress (see :class:`Limits`).

    :meth:`check` gives, for each message as received: ``("pass", "")``, ``("drop", why)`` (a
    refused upload's message: viser must not see it; ``why`` is set once, for the tab to be
    told) or ``("close", why)``."""

    MAX_REFUSED = 64
    """Refused transfers remembered (their later parts are dropped); beyond it: close."""

    def __init__(self, limits: Limits, clock: Callable[[], float] = time.monotonic) -> None:
        self.limits = limits
        self._clock = clock
        self._tokens = float(limits.burst)
        self._at = clock()
        self._transfers: dict[str, _Transfer] = {}

    def _spend(self) -> bool:
        now = self._clock()
        self._tokens = min(
            float(self.limits.burst), self._tokens + (now - self._at) * self.limits.rate
        )
        self._at = now
        if self._tokens < 1.0:
            return False
        self._tokens -= 1.0
        return True

    def check(self, raw: bytes | str) -> tuple[str, str]:
        if not self._spend():
            return "close", (
                f"this tab sent more than {self.limits.burst} messages at once "
                f"({self.limits.rate:.0f} a second): reconnecting"
            )
        if not isinstance(raw, bytes):
            return "close", "this tab sent a text message: viser's client sends only binary ones"
        try:
            kind = msgspec.msgpack.decode(raw, type=_Kind).type
            if kind not in (_START, _PART):
                return "pass", ""
            upload = msgspec.msgpack.decode(raw, type=_Upload)
        except (msgspec.DecodeError, msgspec.ValidationError):
            return "close", "this tab sent a message that is not viser's: reconnecting"
        if kind == _START:
            return self._start(upload)
        return self._part(upload)

    def _refuse(self, transfer: _Transfer, why: str) -> tuple[str, str]:
        transfer.refused = True
        return "drop", f"upload refused: {transfer.name[:60]} {why}"

    def _start(self, m: _Upload) -> tuple[str, str]:
        lim = self.limits
        if m.transfer_uuid in self._transfers:
            return "drop", ""
        if len(self._transfers) >= self.MAX_REFUSED:
            return "close", "this tab started too many uploads: reconnecting"
        t = _Transfer(m.filename or "the file", m.size_bytes, m.part_count)
        self._transfers[m.transfer_uuid] = t
        held = sum(x.held for x in self._transfers.values())
        if held >= lim.max_uploads and m.size_bytes != 0:  # an empty one is finished at once
            return self._refuse(t, f"(at most {lim.max_uploads} uploads at once)")
        if not 0 <= m.size_bytes <= lim.max_upload_bytes:
            return self._refuse(
                t,
                f"is {m.size_bytes} bytes; the limit is {lim.max_upload_bytes / 2**20:g} MiB",
            )
        if not (m.part_count > 0 or m.size_bytes == 0) or m.part_count > min(
            lim.max_upload_parts, max(1, m.size_bytes)
        ):
            return self._refuse(t, f"comes in {m.part_count} parts, more than it needs")
        t.passed = True
        if m.part_count == 0:  # an empty file: viser finishes it now
            del self._transfers[m.transfer_uuid]
        return "pass", ""

    def _part(self, m: _Upload) -> tuple[str, str]:
        t = self._transfers.get(m.transfer_uuid)
        if t is None or t.refused:
            return "drop", ""  # viser ignores a part of no transfer it knows
        if not 0 <= m.part_index < t.parts or m.part_index in t.seen:
            return "drop", ""  # viser drops these too
        t.received += len(m.content)
        if t.received > t.size:
            return self._refuse(t, f"sent more than the {t.size} bytes it declared")
        t.seen.add(m.part_index)
        if len(t.seen) == t.parts:
            del self._transfers[m.transfer_uuid]  # complete: viser hands it to the tab
        return "pass", ""


_CLOSING: set[asyncio.Task[None]] = set()
"""Closing handshakes under way (held so that they are not garbage-collected)."""


class MeteredConnection:
    """The connection viser's handler is given: ``connection`` with :meth:`recv` passing only
    what ``meter`` lets through (everything else is ``connection``'s own)."""

    def __init__(
        self,
        connection: ServerConnection,
        meter: Meter,
        on_refused: Callable[[Any, str], None] | None,
    ) -> None:
        self._connection = connection
        self._meter = meter
        self._on_refused = on_refused

    def __getattr__(self, name: str) -> Any:
        return getattr(self._connection, name)

    def _tell(self, why: str) -> None:
        if why and self._on_refused is not None:
            asyncio.get_running_loop().run_in_executor(None, self._on_refused, self, why)

    async def recv(self, decode: bool | None = None) -> Any:
        while True:
            raw = await self._connection.recv(decode)
            verdict, why = self._meter.check(raw)
            if verdict == "pass":
                return raw
            if verdict == "close":
                # closed now for viser (its handler ends, the tab closes and what it queued is
                # dropped), the closing handshake in the background: awaiting it here waited
                # up to its 10 s timeout for a client too busy sending to read
                closing = asyncio.get_running_loop().create_task(
                    self._connection.close(TAB_LIMIT_CLOSE_CODE, why)
                )
                _CLOSING.add(closing)
                closing.add_done_callback(_CLOSING.discard)
                raise ConnectionClosedError(None, Close(TAB_LIMIT_CLOSE_CODE, why))
            self._tell(why)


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
        self.viser_page: bytes | None = None  # viser's page, checked (:func:`start_viser`)
        self.page: PageTemplate | None = None  # the page served, with the policy's head
        self.on_refused: Callable[[Any, str], None] | None = None
        """Called (in a worker thread) with the connection viser was given and the reason
        when a tab's upload is refused: the editor shows it in that tab."""

    def set_policy(self, policy: Policy) -> None:
        """Serve by ``policy`` from now on (:class:`GuardError` if its ``page_head`` cannot be
        given nonces)."""
        self.page = PageTemplate.build(self.viser_page or VISER_PAGE.read_bytes(), policy.page_head)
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
        """``process_request`` refusing what :func:`refusal` refuses and redirecting a page
        address that names another server (:func:`without_server_params`), then viser's, with
        the page's nonces and every response's security headers; a page opened with a valid
        ``?token=`` gets the token cookie."""

        def process_request(connection: ServerConnection, request: Request) -> Any:
            policy = self.policy
            reason = refusal(policy, request)
            if reason is not None:
                self._note(reason)
                refused = connection.respond(http.HTTPStatus.FORBIDDEN, reason + "\n")
                return _secure(refused, OTHER_CSP)
            page = not is_websocket(request)
            own = without_server_params(request.path) if page else None
            if own is not None:
                moved = connection.respond(
                    http.HTTPStatus.FOUND, "this editor connects only to its own server\n"
                )
                moved.headers["Location"] = own
                return _secure(moved, OTHER_CSP)
            if page and request.path.startswith(PAGE_PREFIXES):
                query = urlsplit(request.path).query
                request = dataclasses.replace(request, path="/" + (f"?{query}" if query else ""))
            response = inner(connection, request) if inner is not None else None
            assert policy is not None
            if isinstance(response, Response):
                self._serve_page(response)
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

    def _serve_page(self, response: Response) -> None:
        """viser's response, in place: its page (the one HTML it serves) replaced by
        :attr:`page` with a new nonce and :func:`page_csp`; anything else gets
        :data:`OTHER_CSP`; both the security headers."""
        is_page = response.status_code == 200 and "text/html" in response.headers.get(
            "Content-Type", ""
        )
        if not is_page or self.page is None:
            _secure(response, OTHER_CSP)
            return
        nonce = secrets.token_urlsafe(NONCE_BYTES)
        gzipped = response.headers.get("Content-Encoding", "identity") == "gzip"
        body = self.page.render_gzip(nonce) if gzipped else self.page.render(nonce)
        response.body = body
        del response.headers["Content-Length"]  # Headers holds every value set: replace it
        response.headers["Content-Length"] = str(len(body))
        response.headers["Cache-Control"] = "no-store"  # a nonce serves one response
        _secure(response, page_csp(nonce))

    def wrap_handler(self, inner: Handler) -> Handler:
        """viser's connection handler, refused (closed with a reason) beyond the tab limit, given
        the connection as a :class:`MeteredConnection`."""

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
            limits = self.policy.limits if self.policy is not None else Limits()
            metered = MeteredConnection(connection, Meter(limits), self.on_refused)
            try:
                await inner(metered)  # type: ignore[arg-type]
            finally:
                with self._lock:
                    self._open -= 1

        return handler


_PATCH_LOCK = threading.Lock()


def start_viser(
    host: str, port: int, guard: Guard, max_message_bytes: int = Limits.max_message_bytes
) -> viser.ViserServer:
    """A started :class:`viser.ViserServer` on ``host:port`` whose page and websocket go
    through ``guard``, refusing websocket messages beyond ``max_message_bytes`` (viser's own
    limit is 50 MiB); :class:`GuardError` (nothing left running) if viser could not be
    hooked."""
    original = ws_server.serve
    hooked: list[bool] = []

    def serve(handler: Any, *args: Any, **kwargs: Any) -> Any:
        if is_viser_ws_handler(handler):
            kwargs["process_request"] = guard.wrap_process_request(kwargs.get("process_request"))
            kwargs["max_size"] = max_message_bytes
            handler = guard.wrap_handler(handler)
            hooked.append(True)
        return original(handler, *args, **kwargs)

    guard.viser_page = VISER_PAGE.read_bytes() if VISER_PAGE.is_file() else b""
    PageTemplate.build(guard.viser_page)  # GuardError before anything starts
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
