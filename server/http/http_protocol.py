"""The API's HTTP/1.1 protocol: uvicorn's h11 protocol with a deadline on each request's headers.

uvicorn times out only an idle keep-alive connection (``timeout_keep_alive``, after a response):
a client that sends part of a request's headers and then nothing (or a byte now and then) held
its connection for ever, and 300 such clients held 300 connections. Here every request's headers
must be complete within :data:`HEADER_TIMEOUT_S` of the connection opening, or of the first byte
after the previous response; otherwise the connection is closed (uvicorn's own 400 answers
headers beyond ``h11_max_incomplete_event_size``, 16 KiB). Pass the class as
``uvicorn.Config(http=HeaderDeadlineProtocol)``.
"""

from __future__ import annotations

import asyncio

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol

HEADER_TIMEOUT_S = 10.0
"""Time a client has to send a request's headers (s)."""


class HeaderDeadlineProtocol(H11Protocol):
    """:class:`H11Protocol` closing a connection whose request headers are not all in within
    :attr:`header_timeout` seconds."""

    header_timeout = HEADER_TIMEOUT_S
    _header_deadline: asyncio.TimerHandle | None = None

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._arm()

    def data_received(self, data: bytes) -> None:
        super().data_received(data)
        if self.conn.their_state is h11.IDLE and not self.transport.is_closing():
            self._arm()  # a request begun (or none yet): its headers are still owed
        else:
            self._disarm()

    def on_response_complete(self) -> None:
        super().on_response_complete()
        self._disarm()  # idle now: uvicorn's keep-alive timeout takes over until the next byte

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        super().connection_lost(exc)

    def _arm(self) -> None:
        if self._header_deadline is None:
            self._header_deadline = self.loop.call_later(self.header_timeout, self._too_slow)

    def _disarm(self) -> None:
        if self._header_deadline is not None:
            self._header_deadline.cancel()
            self._header_deadline = None

    def _too_slow(self) -> None:
        self._header_deadline = None
        if self.conn.their_state is h11.IDLE and not self.transport.is_closing():
            self.transport.close()  # as uvicorn closes an idle keep-alive one: not logged
