"""Giving the memory a closed editor tab used back to the operating system.

A tab's scene, panels and session hold each other through their callbacks (reference cycles),
so they are freed by the garbage collector's next full pass, not when the tab closes; and glibc
keeps freed heap pages for reuse instead of returning them. Opening and closing 40 tabs grew the
server by ≈ 30 MB with no tab object left alive (tracemalloc: +64 KB of Python objects over 10
tabs); a collection and ``malloc_trim(0)`` shortly after each close return it
(tests/server/guard/test_viser_security.py).
"""

from __future__ import annotations

import ctypes
import gc
import sys
import threading
from collections.abc import Callable

RELEASE_DELAY_S = 0.5
"""Wait after a tab closes before collecting (s): viser's worker still holds the tab's client
handle until the disconnect callback that closed it has returned; closes within it share one
collection."""


def _malloc_trim() -> Callable[[int], int] | None:
    """glibc's ``malloc_trim``, or None where the C library has none (macOS, musl)."""
    if not sys.platform.startswith("linux"):
        return None
    try:
        trim = ctypes.CDLL(None).malloc_trim
    except (OSError, AttributeError):
        return None
    trim.argtypes = [ctypes.c_size_t]
    trim.restype = ctypes.c_int
    return trim


_TRIM = _malloc_trim()
_LOCK = threading.Lock()
_pending = False


def release_freed_memory() -> None:
    """Collect unreachable objects (a closed tab's cycles) and return the freed heap to the
    operating system (glibc only)."""
    gc.collect()
    if _TRIM is not None:
        _TRIM(0)


def _release() -> None:
    global _pending
    with _LOCK:
        _pending = False  # a tab closing from now on asks for a collection of its own
    release_freed_memory()


def release_soon() -> None:
    """:func:`release_freed_memory` :data:`RELEASE_DELAY_S` from now, in a thread of its own (a
    full collection takes tens of milliseconds), unless one is already due."""
    global _pending
    with _LOCK:
        if _pending:
            return
        _pending = True
    timer = threading.Timer(RELEASE_DELAY_S, _release)
    timer.daemon = True
    timer.start()
