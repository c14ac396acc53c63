"""The API's error bodies and exception handlers.

Every refusal is JSON ``{"error": ..., "detail": ..., "problems": [{"path", "message",
"severity", "element"}]}``. Bodies are bounded whatever the input: at most :data:`MAX_PROBLEMS`
problems (the rest counted in a last one), messages cut to :data:`MAX_MESSAGE` characters, and
absolute server paths replaced by ``<server>`` (see :class:`PathScrubber`). An unexpected
exception is logged with its traceback to stderr and answered without its text.
"""

from __future__ import annotations

import logging
import os
import re
import sys
import tempfile
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.requests import ClientDisconnect
from starlette.types import ASGIApp, Receive, Scope, Send

from designer.errors import CancelledError, KickDesignerError, Problem, WorkLimitError

from ..jobs import BusyError
from ..store import StoreError
from .body_limit import TrackedSend

LOG = logging.getLogger("kick_designer.api")

MAX_PROBLEMS = 50
"""Problems one response lists (errors and warnings each); the rest are counted."""
MAX_MESSAGE = 300
"""Characters of one message or detail; longer ones are cut with an ellipsis."""
MAX_PATH = 120
"""Characters of one problem path (a JSON path into deeply nested input can be long)."""

_SYSTEM_PATH = re.compile(
    r"(?<![\w.])/(?:home|root|tmp|var|usr|opt|srv|mnt|media|work|private|Users|etc|proc|run)"
    r"(?:/[^\s'\"`:,;)\]}]*|(?![\w.-]))"
)


class ApiError(KickDesignerError):
    """A refusal with its HTTP status, a one-line message and the core's problems."""

    def __init__(
        self,
        status: int,
        error: str,
        detail: str,
        problems: Sequence[Problem] | None = None,
        headers: dict[str, str] | None = None,
    ) -> None:
        super().__init__(detail)
        self.status = status
        self.error = error
        self.detail = detail
        self.problems = list(problems or [])
        self.headers = headers


class PathScrubber:
    """Replaces absolute server paths in text sent to clients.

    The store and robots folders become relative (``darwin_op/x.json``, ``robots/nao``); any
    other absolute path under a system folder becomes ``<server>``.
    """

    def __init__(self, roots: Iterable[tuple[str | os.PathLike[str], str]] = ()) -> None:
        pairs: list[tuple[str, str]] = []
        for root, label in roots:
            for form in {str(Path(root)), str(Path(root).resolve())}:
                pairs.append((form.rstrip("/") + "/", label))
                pairs.append((form.rstrip("/"), label.rstrip("/") or "."))
        for root in {sys.prefix, sys.base_prefix, tempfile.gettempdir(), str(Path.home())}:
            pairs.append((root.rstrip("/") + "/", "<server>/"))
        # longest first, so a store inside the temp folder is made relative, not hidden
        self.pairs = sorted(set(pairs), key=lambda p: -len(p[0]))

    def __call__(self, text: str) -> str:
        for root, label in self.pairs:
            if root and root in text:
                text = text.replace(root, label)
        return _SYSTEM_PATH.sub("<server>", text)


_DEFAULT_SCRUB = PathScrubber()


def cut(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` of at most ``limit`` characters (an ellipsis marks a cut)."""
    return text if len(text) <= limit else text[: limit - 1] + "…"


def problem_json(
    p: Problem | dict[str, Any], scrub: PathScrubber = _DEFAULT_SCRUB
) -> dict[str, Any]:
    """One problem as JSON, its path and message bounded and scrubbed."""
    d = p.to_json() if isinstance(p, Problem) else dict(p)
    d["path"] = cut(scrub(str(d.get("path", ""))), MAX_PATH)
    d["message"] = cut(scrub(str(d.get("message", ""))))
    d.setdefault("severity", "error")
    d.setdefault("element", None)
    return d


def problems_json(
    problems: Sequence[Problem | dict[str, Any]], scrub: PathScrubber = _DEFAULT_SCRUB
) -> list[dict[str, Any]]:
    """At most :data:`MAX_PROBLEMS` problems as JSON; a last one counts those left out."""
    out = [problem_json(p, scrub) for p in problems[:MAX_PROBLEMS]]
    if len(problems) > MAX_PROBLEMS:
        rest = len(problems) - MAX_PROBLEMS
        severity = out[-1]["severity"] if out else "error"
        out.append(
            {
                "path": "",
                "message": f"… and {rest} more (only the first {MAX_PROBLEMS} are listed)",
                "severity": severity,
                "element": None,
            }
        )
    return out


def report_json(report: Any, scrub: PathScrubber = _DEFAULT_SCRUB) -> dict[str, Any]:
    """A :class:`designer.validate.report.Report` as JSON, its problem lists bounded."""
    doc: dict[str, Any] = report.to_json()
    doc["errors"] = problems_json(report.errors, scrub)
    doc["warnings"] = problems_json(report.warnings, scrub)
    return doc


def error_response(
    status: int,
    error: str,
    detail: str,
    problems: Sequence[Problem | dict[str, Any]] | None = None,
    headers: dict[str, str] | None = None,
    scrub: PathScrubber = _DEFAULT_SCRUB,
) -> JSONResponse:
    """The JSON error body, bounded and without server paths."""
    return JSONResponse(
        {
            "error": cut(error, 80),
            "detail": cut(scrub(detail)),
            "problems": problems_json(list(problems or []), scrub),
        },
        status_code=status,
        headers=headers,
    )


def error_body(status: int, error: str, detail: str) -> tuple[bytes, list[tuple[bytes, bytes]]]:
    """Bytes and raw headers of an error body, for ASGI middleware that answers by itself."""
    resp = error_response(status, error, detail)
    return bytes(resp.body), [(k, v) for k, v in resp.raw_headers]


def _etag(rev: str) -> str:
    return f'"{rev}"'


def request_problems(exc: RequestValidationError) -> list[Problem]:
    """One problem per field FastAPI refused, at its path in the request (the body's, the
    query's, ...) and with the value it got (cut to 80 characters)."""
    problems = []
    for item in exc.errors():
        loc = [str(k) for k in item.get("loc", ())]
        where = ".".join(loc[1:]) if len(loc) > 1 else ".".join(loc)
        got = item.get("input")
        got_text = "" if got is None else f" (got {got!r:.80})"
        problems.append(Problem(where, f"{item.get('msg', 'invalid')}{got_text}"))
    return problems


def _http_detail(request: Request, exc: StarletteHTTPException) -> str:
    """The detail of Starlette's refusal: a 404 or 405 names the method and path."""
    if exc.status_code == 404:
        return f"no endpoint {request.method} {request.url.path}: see /docs"
    if exc.status_code == 405:
        return f"{request.method} is not allowed on {request.url.path}: see /docs"
    return str(exc.detail)


def install_handlers(app: FastAPI, scrub: PathScrubber) -> None:
    """Register the handlers mapping the project's errors to JSON bodies."""

    @app.exception_handler(ApiError)
    async def _api_error(_: Request, exc: ApiError) -> JSONResponse:
        return error_response(
            exc.status, exc.error, exc.detail, exc.problems, exc.headers, scrub=scrub
        )

    @app.exception_handler(StoreError)
    async def _store_error(_: Request, exc: StoreError) -> JSONResponse:
        current = getattr(exc, "current", None)
        headers = {"ETag": _etag(current)} if current else None
        return error_response(
            exc.status, exc.title, exc.message, exc.problems, headers, scrub=scrub
        )

    @app.exception_handler(WorkLimitError)
    async def _work_limit(_: Request, exc: WorkLimitError) -> JSONResponse:
        return error_response(422, "too much work", exc.message, exc.problems, scrub=scrub)

    @app.exception_handler(KickDesignerError)
    async def _refused(_: Request, exc: KickDesignerError) -> JSONResponse:
        # any other refusal the core raises on purpose (a kick type without a controller, say):
        # the client's to fix; the more specific handlers above and below win by class
        problems = getattr(exc, "problems", None)
        return error_response(422, "refused", exc.message, problems, scrub=scrub)

    @app.exception_handler(BusyError)
    async def _busy(_: Request, exc: BusyError) -> JSONResponse:
        headers = {"Retry-After": str(exc.retry_after_s)}
        return error_response(503, "busy", str(exc), headers=headers, scrub=scrub)

    @app.exception_handler(CancelledError)
    async def _cancelled(_: Request, exc: CancelledError) -> JSONResponse:
        # the client has gone; this body is for logs and proxies only
        return error_response(499, "cancelled", str(exc), scrub=scrub)

    @app.exception_handler(RequestValidationError)
    async def _request_error(_: Request, exc: RequestValidationError) -> JSONResponse:
        problems = request_problems(exc)
        detail = "; ".join(f"{p.path}: {p.message}" for p in problems[:3])
        return error_response(422, "invalid request", detail, problems, scrub=scrub)

    @app.exception_handler(StarletteHTTPException)
    async def _http_error(request: Request, exc: StarletteHTTPException) -> JSONResponse:
        detail = _http_detail(request, exc)
        headers = dict(exc.headers) if exc.headers else None
        return error_response(
            exc.status_code, str(exc.detail).lower(), detail, headers=headers, scrub=scrub
        )


def unexpected_status(exc: BaseException) -> tuple[int, str, str]:
    """Status, title and message for an exception nobody raised on purpose (no exception text:
    it may hold server paths or a large excerpt of the input)."""
    if isinstance(exc, RecursionError):
        return 422, "nested too deeply", "the input is nested too deeply to be read"
    if isinstance(exc, IsADirectoryError | NotADirectoryError):
        return 422, "not a regular file", "a stored path is not a regular file"
    if isinstance(exc, MemoryError):
        return 503, "out of memory", "the server ran out of memory for this request"
    if isinstance(exc, OSError):
        return 500, "storage error", "the server could not read or write a file (see its log)"
    return 500, "internal error", "an unexpected error; the traceback is in the server's log"


class CatchAllMiddleware:
    """Answers any exception that escapes the app with a JSON body free of its text (5xx or, for
    deep nesting, 422), and logs the traceback to stderr. A response already started is cut
    (the exception is re-raised, so the server closes the connection)."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        tracked = TrackedSend(send)
        try:
            await self.app(scope, receive, tracked)
        except ClientDisconnect:
            # the client left before its body was all sent: nobody to answer, nothing wrong here
            LOG.warning(
                "client left during %s %s (its request body cut short): nothing done",
                scope.get("method"),
                scope.get("path"),
            )
        except Exception as exc:
            LOG.exception("unexpected error in %s %s", scope.get("method"), scope.get("path"))
            if tracked.started:
                raise
            status, title, detail = unexpected_status(exc)
            body, headers = error_body(status, title, detail)
            headers.append((b"connection", b"close"))
            await send({"type": "http.response.start", "status": status, "headers": headers})
            await send({"type": "http.response.body", "body": body})
