"""One process pool for the whole program: randomised trials and tuning share it.

The pool is created on first use with one worker per core and kept until the program exits
(:func:`shutdown`, registered with :mod:`atexit`), so each worker imports MuJoCo and pinocchio
and loads a platform once, not once per request. Workers start with ``forkserver`` where the
platform has it, else ``spawn``: never ``fork``, which copies a multi-threaded server's locks in
whatever state its other threads hold them. The forkserver preloads :mod:`designer.sim.trials`,
so a new worker starts with the libraries already imported.
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
import threading
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from multiprocessing.context import BaseContext
from typing import TypeVar, cast

A = TypeVar("A")
R = TypeVar("R")

PRELOAD = ["designer.sim.trials"]
"""Modules the forkserver imports once for every worker it starts."""

_POOL: ProcessPoolExecutor | None = None
_LOCK = threading.Lock()


def start_method() -> str:
    """``forkserver`` where available, else ``spawn`` (never ``fork``)."""
    return "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"


def context() -> BaseContext:
    """The multiprocessing context of the pool's workers (see :func:`start_method`)."""
    ctx = multiprocessing.get_context(start_method())
    if ctx.get_start_method() == "forkserver":
        ctx.set_forkserver_preload(PRELOAD)
    return ctx


def workers() -> int:
    """Worker processes in the pool: one per core."""
    return os.cpu_count() or 1


def shared_pool() -> ProcessPoolExecutor:
    """The program's process pool, created on first use (thread-safe)."""
    global _POOL
    with _LOCK:
        if _POOL is None:
            _POOL = ProcessPoolExecutor(max_workers=workers(), mp_context=context())
        return _POOL


def discard(pool: ProcessPoolExecutor) -> None:
    """Forget ``pool`` if it is still the shared one (a worker died: the next use starts a new
    pool) and shut it down without waiting."""
    global _POOL
    with _LOCK:
        if _POOL is pool:
            _POOL = None
    pool.shutdown(wait=False, cancel_futures=True)


def shutdown() -> None:
    """Stop the shared pool's workers (queued work is dropped); a later use starts a new pool."""
    global _POOL
    with _LOCK:
        pool, _POOL = _POOL, None
    if pool is not None:
        pool.shutdown(wait=True, cancel_futures=True)


class PoolMap:
    """``map(func, items)`` on the shared pool with at most ``jobs`` items submitted at a time,
    results in order: the ``workers`` argument of :func:`scipy.optimize.differential_evolution`
    (``func`` and the items must pickle)."""

    def __init__(self, jobs: int) -> None:
        self.jobs = max(1, jobs)

    def __call__(self, func: Callable[[A], R], items: Iterable[A]) -> list[R]:
        executor = shared_pool()
        todo = list(items)
        out: list[R | None] = [None] * len(todo)
        running: dict[Future[R], int] = {}
        nxt = 0
        try:
            while nxt < len(todo) or running:
                while nxt < len(todo) and len(running) < self.jobs:
                    running[executor.submit(func, todo[nxt])] = nxt
                    nxt += 1
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for fut in finished:
                    out[running.pop(fut)] = fut.result()
        finally:
            for fut in running:
                fut.cancel()
        return cast(list[R], out)  # every slot is filled


atexit.register(shutdown)
