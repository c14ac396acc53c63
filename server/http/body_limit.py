"""ASGI middleware refusing request bodies over a size limit with 413 and a JSON body."""

from __future__ import annotations

import json
from typing import Any

from starlette.types import ASGIApp, Message, Receive, Scope, Send

MAX_BODY_BYTES = 1024 * 1024


class _TooLargeError(Exception):
    pass


def _error_body(limit: int, size: int | None) -> bytes:
    got = f"{size} bytes" if size is not None else "more than that"
    return json.dumps(
        {
            "error": "request body too large",
            "detail": f"the request body is {got}; the limit is {limit} bytes (1 MiB)",
            "problems": [],
        }
    ).encode()


class TrackedSend:
    """An ASGI ``send`` that passes every message on to ``send`` and records in ``started``
    whether the response has started (its ``http.response.start`` went out): after that a
    middleware can no longer answer with a response of its own."""

    def __init__(self, send: Send) -> None:
        self.send = send
        self.started = False

    async def __call__(self, message: Message) -> None:
        if message["type"] == "http.response.start":
            self.started = True
        await self.send(message)


class BodyLimitMiddleware:
    """Answers 413 when ``Content-Length`` or the streamed body exceeds ``limit`` bytes."""

    def __init__(self, app: ASGIApp, limit: int = MAX_BODY_BYTES) -> None:
        self.app = app
        self.limit = limit

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = dict(scope.get("headers") or [])
        length = headers.get(b"content-length")
        if length is not None:
            try:
                size = int(length)
            except ValueError:
                size = -1
            if size > self.limit:
                await self._refuse(send, size)
                return
        seen = 0

        async def limited_receive() -> Message:
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.limit:
                    raise _TooLargeError
            return message

        tracked = TrackedSend(send)
        try:
            await self.app(scope, limited_receive, tracked)
        except _TooLargeError:
            if not tracked.started:
                await self._refuse(send, None)

    async def _refuse(self, send: Send, size: int | None) -> None:
        body = _error_body(self.limit, size)
        headers: list[Any] = [
            (b"content-type", b"application/json"),
            (b"content-length", str(len(body)).encode()),
            (b"connection", b"close"),
        ]
        await send({"type": "http.response.start", "status": 413, "headers": headers})
        await send({"type": "http.response.body", "body": body})
