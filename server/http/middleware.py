"""The API's front door (ASGI middleware): whom the designer answers, and to what.

:class:`RequestGuard` checks every HTTP request, in this order, and answers a JSON error body:

1. ``Host`` must name an address the server was started on (400): a page on a DNS-rebinding
   name (``attacker.example`` resolving to 127.0.0.1) is refused, as Starlette's
   ``TrustedHostMiddleware`` does, but with the port checked too when it is given.
2. With a token, the request must carry it (401): ``Authorization: Bearer <token>``, the
   ``kick_designer_token`` cookie, or ``?token=<token>``; a GET authenticated by ``?token=`` sets
   that cookie (HttpOnly, SameSite=Strict), so the page's own requests and links carry it.
3. A state-changing method (POST, PUT, DELETE, PATCH) with a foreign ``Origin`` is refused
   (403): another web page cannot drive the API even with a ``no-cors`` fetch or an HTML form;
   nor may another site's page load anything but a page by navigation
   (``Sec-Fetch-Site: cross-site``: no ``<img>`` or ``fetch`` of ``/api``, no link to
   ``/open/...``). CORS stays closed: no response carries ``Access-Control-Allow-Origin``.
4. A request body must be ``application/json`` (415): the content types a plain HTML form or a
   ``no-cors`` fetch can send (``text/plain``, form encodings) never reach an endpoint.

Every response gets ``X-Content-Type-Options: nosniff``, ``X-Frame-Options: DENY``,
``Referrer-Policy: no-referrer`` (a token in the page's URL does not leak to links) and the
Content-Security-Policy :data:`API_CSP`: no framing, requests to this origin only, no plugins,
``<base>`` or form posts elsewhere.
"""

from __future__ import annotations

import hmac
from collections.abc import Sequence
from dataclasses import dataclass
from http.cookies import SimpleCookie
from urllib.parse import parse_qs, urlsplit

from starlette.datastructures import Headers
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .http_errors import error_body

LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "[::1]")
"""The default allowed hosts: loopback names, any port."""
TOKEN_COOKIE = "kick_designer_token"
JSON_TYPES = ("application/json",)
SAFE_METHODS = frozenset({"GET", "HEAD", "OPTIONS", "TRACE"})
API_CSP = "; ".join(
    (
        "default-src 'self'",
        "script-src 'self' 'unsafe-inline'",  # the landing page's and Swagger UI's own scripts
        "style-src 'self' 'unsafe-inline'",
        "img-src 'self' data: blob:",
        "worker-src 'self' blob:",  # ReDoc
        "connect-src 'self'",
        "object-src 'none'",
        "base-uri 'none'",
        "form-action 'self'",
        "frame-ancestors 'none'",
    )
)
"""The API's pages (landing page, /docs, /redoc) put no text from elsewhere into markup (the
landing page builds its table with ``textContent``): their inline scripts are allowed, their
requests kept to this origin and their framing refused."""
_SECURITY_HEADERS = [
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"DENY"),
    (b"referrer-policy", b"no-referrer"),
    (b"content-security-policy", API_CSP.encode()),
]


@dataclass(frozen=True)
class HostPattern:
    """An allowed host: a lower-case name or address (IPv6 in brackets) and a port, or None for
    any port."""

    host: str
    port: int | None

    def matches(self, host: str, port: int | None) -> bool:
        return self.host == host and (self.port is None or self.port == port)


def split_host(value: str) -> tuple[str, int | None] | None:
    """``(host, port)`` of a ``Host`` header or allowed-host entry (``[::1]:8000``, ``::1``,
    ``localhost``), host lower-case with IPv6 in brackets; None if malformed."""
    value = value.strip()
    if not value or any(c in value for c in "/?#@ \t\\"):
        return None
    if value.count(":") > 1 and not value.startswith("["):
        value = f"[{value}]"  # a bare IPv6 address
    try:
        parts = urlsplit(f"//{value}")
        host = parts.hostname
        port = parts.port
    except ValueError:
        return None
    if not host:
        return None
    return (f"[{host}]" if ":" in host else host), port


def host_patterns(allowed: Sequence[str]) -> list[HostPattern]:
    """Parsed allowed hosts; ValueError for an entry that is not a host[:port]."""
    out = []
    for entry in allowed:
        parsed = split_host(entry)
        if parsed is None:
            raise ValueError(f"allowed host {entry!r} is not a host name or address[:port]")
        out.append(HostPattern(*parsed))
    return out


def _default_port(scheme: str) -> int:
    return 443 if scheme in ("https", "wss") else 80


class RequestGuard:
    """The checks of the module docstring. ``allowed_hosts`` entries are ``host`` (any port) or
    ``host:port``; ``["*"]`` allows any host (not recommended). ``token`` None: no token."""

    def __init__(
        self,
        app: ASGIApp,
        allowed_hosts: Sequence[str] = LOOPBACK_HOSTS,
        token: str | None = None,
        body_types: Sequence[str] = JSON_TYPES,
    ) -> None:
        self.app = app
        self.any_host = "*" in allowed_hosts
        self.patterns = host_patterns([h for h in allowed_hosts if h != "*"])
        self.token = token.encode() if token else None
        self.body_types = frozenset(t.lower() for t in body_types)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = Headers(scope=scope)
        method = str(scope.get("method", "GET")).upper()
        scheme = str(scope.get("scheme", "http"))

        host = split_host(headers.get("host", ""))
        if host is None or not self._host_ok(*host, scheme):
            shown = headers.get("host", "")[:80]
            await self._refuse(
                send,
                400,
                "invalid host",
                f"Host {shown!r} is not an address this server was started on",
            )
            return

        set_cookie = False
        if self.token is not None:
            how = self._token_source(scope, headers)
            if how is None:
                await self._refuse(
                    send,
                    401,
                    "token required",
                    "this server needs its token: open the URL `kick-designer serve` printed "
                    "(it carries ?token=...), or send Authorization: Bearer <token>",
                    [(b"www-authenticate", b'Bearer realm="kick-designer"')],
                )
                return
            set_cookie = how == "query" and method == "GET"

        if self._cross_site_fetch(headers, method, str(scope.get("path", ""))):
            await self._refuse(
                send,
                403,
                "cross-site request refused",
                "another site's page may link to the designer's pages, not call its API",
            )
            return

        if method not in SAFE_METHODS:
            refusal = self._write_refusal(headers, host, scheme)
            if refusal is not None:
                await self._refuse(send, *refusal)
                return

        extra = self._response_headers(set_cookie)

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                message = dict(message)
                message["headers"] = [*message.get("headers", []), *extra]
            await send(message)

        await self.app(scope, receive, send_with_headers)

    # ------------------------------------------------------------------ checks

    def _write_refusal(
        self, headers: Headers, host: tuple[str, int | None], scheme: str
    ) -> tuple[int, str, str] | None:
        """(status, error, detail) refusing a request that may write (not a safe method): from
        another origin, or with a body of a type other than ``body_types``; else ``None``."""
        refusal = self._cross_origin(headers, host, scheme)
        if refusal is not None:
            return 403, "cross-origin request refused", refusal
        if self._has_body(headers):
            media = headers.get("content-type", "").split(";", 1)[0].strip().lower()
            if media not in self.body_types:
                shown = headers.get("content-type", "(none)")[:80]
                return (
                    415,
                    "unsupported media type",
                    f"Content-Type {shown!r} is not accepted: send the body as "
                    f"{', '.join(sorted(self.body_types))}",
                )
        return None

    def _response_headers(self, set_cookie: bool) -> list[tuple[bytes, bytes]]:
        """The headers added to every answer: the security headers, and the token's cookie
        when ``set_cookie`` (the token came in the query of a GET)."""
        extra = list(_SECURITY_HEADERS)
        if set_cookie and self.token is not None:
            cookie = f"{TOKEN_COOKIE}={self.token.decode()}; Path=/; HttpOnly; SameSite=Strict"
            extra.append((b"set-cookie", cookie.encode()))
        return extra

    def _host_ok(self, host: str, port: int | None, scheme: str) -> bool:
        if self.any_host:
            return True
        port = port if port is not None else _default_port(scheme)
        return any(p.matches(host, port) for p in self.patterns)

    def _token_source(self, scope: Scope, headers: Headers) -> str | None:
        assert self.token is not None
        auth = headers.get("authorization", "")
        if auth[:7].lower() == "bearer " and self._same(auth[7:].strip()):
            return "header"
        cookies = SimpleCookie()
        try:
            cookies.load(headers.get("cookie", ""))
        except Exception:  # a malformed cookie header is no token
            cookies = SimpleCookie()
        morsel = cookies.get(TOKEN_COOKIE)
        if morsel is not None and self._same(morsel.value):
            return "cookie"
        query = parse_qs(scope.get("query_string", b"").decode("latin-1"))
        if any(self._same(v) for v in query.get("token", [])):
            return "query"
        return None

    def _same(self, given: str) -> bool:
        assert self.token is not None
        return hmac.compare_digest(given.encode("utf-8", "replace"), self.token)

    @staticmethod
    def _cross_origin(headers: Headers, host: tuple[str, int | None], scheme: str) -> str | None:
        origin = headers.get("origin")
        if origin is not None:
            parts = urlsplit(origin) if origin != "null" else None
            own = (host[0], host[1] if host[1] is not None else _default_port(scheme))
            if parts is not None and parts.scheme == scheme:
                theirs = split_host(parts.netloc)
                if theirs is not None:
                    port = theirs[1] if theirs[1] is not None else _default_port(parts.scheme)
                    if (theirs[0], port) == own:
                        return None
            return (
                f"Origin {origin[:80]!r} is not this server's: "
                "only the designer's own pages may change its state"
            )
        if headers.get("sec-fetch-site", "").lower() == "cross-site":
            return "a cross-site request may not change the designer's state"
        return None

    @staticmethod
    def _cross_site_fetch(headers: Headers, method: str, path: str) -> bool:
        """A browser's cross-site request that is not a plain navigation to a page (an
        ``<img>``, ``<script>`` or ``fetch`` from another site, or a link to ``/open/...``,
        which changes what the editor opens). Browsers without fetch metadata send none of
        these headers: the Origin and Content-Type checks still hold for them."""
        if headers.get("sec-fetch-site", "").lower() != "cross-site":
            return False
        navigation = headers.get("sec-fetch-mode", "").lower() == "navigate"
        return method not in SAFE_METHODS or not navigation or path.startswith("/open/")

    @staticmethod
    def _has_body(headers: Headers) -> bool:
        if "transfer-encoding" in headers:
            return True
        length = headers.get("content-length", "0").strip()
        return not (length.isdigit() and int(length) == 0)

    @staticmethod
    async def _refuse(
        send: Send,
        status: int,
        error: str,
        detail: str,
        more: list[tuple[bytes, bytes]] | None = None,
    ) -> None:
        body, headers = error_body(status, error, detail)
        # the body was not read: close the connection rather than parse what follows
        headers += [*_SECURITY_HEADERS, *(more or []), (b"connection", b"close")]
        await send({"type": "http.response.start", "status": status, "headers": headers})
        await send({"type": "http.response.body", "body": body})
