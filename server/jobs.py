"""A cap on concurrent compute jobs (validation, generation, export, simulation).

One :class:`JobLimiter` is shared by whoever starts heavy work (the HTTP API, and the viser editor
can use the same instance): a job either gets a slot at once or is refused with
:class:`BusyError` (HTTP 503 with ``Retry-After``), so requests never queue up behind each other
unseen. Non-blocking, thread-safe and usable from the event loop or from threads.
"""

from __future__ import annotations

import contextlib
import os
import threading
from collections.abc import Iterator

from designer.errors import KickDesignerError

DEFAULT_RETRY_AFTER_S = 5
"""Seconds a refused client is told to wait (a typical validation or simulation takes 1–5 s)."""


def default_slots() -> int:
    """One job per core (at least 1)."""
    return max(1, os.cpu_count() or 1)


class BusyError(KickDesignerError):
    """Every job slot is taken; ``retry_after_s`` is how long to wait before trying again (s)."""

    def __init__(self, slots: int, what: str, retry_after_s: int = DEFAULT_RETRY_AFTER_S) -> None:
        self.slots = slots
        self.what = what
        self.retry_after_s = retry_after_s
        super().__init__(
            f"the server is busy: {slots} of {slots} compute job(s) are running; "
            f"{what} was not started, retry in {retry_after_s} s"
        )


class JobLimiter:
    """At most ``slots`` jobs at once; :meth:`slot` refuses the next one instead of waiting."""

    def __init__(self, slots: int | None = None, retry_after_s: int = DEFAULT_RETRY_AFTER_S):
        self.slots = default_slots() if slots is None else slots
        if self.slots < 1:
            raise ValueError(f"slots must be at least 1, got {self.slots}")
        self.retry_after_s = retry_after_s
        self._free = threading.BoundedSemaphore(self.slots)
        self._lock = threading.Lock()
        self._running = 0

    @property
    def running(self) -> int:
        """Jobs holding a slot now."""
        return self._running

    def try_acquire(self) -> bool:
        """Take a slot if one is free (never blocks); True if taken. Pair with :meth:`release`."""
        if not self._free.acquire(blocking=False):
            return False
        with self._lock:
            self._running += 1
        return True

    def release(self) -> None:
        """Give back a slot taken by :meth:`try_acquire`."""
        with self._lock:
            self._running -= 1
        self._free.release()

    @contextlib.contextmanager
    def slot(self, what: str = "the job") -> Iterator[None]:
        """Hold a slot for the ``with`` block, or raise :class:`BusyError` naming ``what``."""
        if not self.try_acquire():
            raise BusyError(self.slots, what, self.retry_after_s)
        try:
            yield
        finally:
            self.release()
