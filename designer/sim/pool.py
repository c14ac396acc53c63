"""One process pool for the whole program: randomised trials and tuning share it.

The pool is created on first use with one worker per core and kept until the program exits
(:func:`shutdown`, registered with :mod:`atexit`), so each worker imports MuJoCo and pinocchio
and loads a platform once, not once per request. A process that runs only its main thread when
the pool starts (a command-line run) forks its workers: they start with the libraries, the
robot, its scene and the kick's plan already loaded (about 1 s of imports saved per pool, the
whole of its start-up). Once any other thread runs (a server, a progress bar's monitor), workers
start with ``forkserver`` where the platform has it, else ``spawn``: never ``fork``, which copies
a multi-threaded process's locks in whatever state its other threads hold them. The forkserver
preloads :mod:`designer.sim.trials`, so a new worker starts with the libraries already
imported.

Where a batch of runs goes is chosen in one place, :func:`executor`: an :class:`Executor` maps a
picklable function over items, in order, on the local pool (:class:`LocalExecutor`, the
default) or on a Ray cluster (:class:`RayExecutor`, ``--ray ADDRESS``, the ``cluster`` extra).
Every run is a pure function of its item, so both give the same numbers.
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
import threading
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.context import BaseContext
from typing import Any, Protocol, TypeVar, cast

from ..errors import CancelledError, KickDesignerError, OptionError, TrialWorkerError

A = TypeVar("A")
R = TypeVar("R")

PRELOAD = ["designer.sim.trials"]
"""Modules the forkserver imports once for every worker it starts."""

_POOL: ProcessPoolExecutor | None = None
_LOCK = threading.Lock()


def start_method() -> str:
    """``fork`` while this process runs its main thread alone (and the platform forks); else
    ``forkserver`` where available, else ``spawn`` (never ``fork`` with other threads)."""
    methods = multiprocessing.get_all_start_methods()
    if threading.active_count() == 1 and "fork" in methods:
        return "fork"
    return "forkserver" if "forkserver" in methods else "spawn"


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


CANCEL_POLL_S = 0.1
"""How often a wait for runs checks the cancel event (s)."""

Progress = Callable[[int], Any]


class Executor(Protocol):
    """Runs ``func`` over ``items``, results in the items' order."""

    @property
    def name(self) -> str:
        """``"pool"`` or ``"ray ADDRESS"``: where the runs go (for reports)."""
        ...

    def map(
        self,
        func: Callable[[A], R],
        items: Sequence[A],
        *,
        jobs: int | None = None,
        progress: Progress | None = None,
        cancel: threading.Event | None = None,
        what: str = "runs",
    ) -> list[R]:
        """``[func(x) for x in items]`` with at most ``jobs`` running at a time (default: all
        workers); ``progress(1)`` as each finishes. Once ``cancel`` is set no further item
        starts and :class:`designer.errors.CancelledError` ("cancelled after k of n
        ``what``") is raised; a worker that dies raises
        :class:`designer.errors.TrialWorkerError`."""
        ...


H = TypeVar("H")


def _windowed(
    todo: Sequence[A],
    jobs: int,
    *,
    submit: Callable[[A], H],
    finished: Callable[[list[H]], Iterable[H]],
    result: Callable[[H], R],
    drop: Callable[[H], Any],
    progress: Progress | None,
    cancel: threading.Event | None,
    what: str,
) -> list[R]:
    """The results of ``todo`` in order, with at most ``jobs`` items in flight: ``submit(item)``
    starts one and gives its handle, ``finished(handles)`` waits at most
    :data:`CANCEL_POLL_S` (s) and gives those done, ``result(handle)`` its value (re-raising
    what the run raised) and ``drop(handle)`` cancels one still in flight (every one left when
    this returns or raises). ``progress(1)`` as each finishes; once ``cancel`` is set,
    :class:`designer.errors.CancelledError` ("cancelled after k of n ``what``")."""
    results: list[R | None] = [None] * len(todo)
    running: dict[H, int] = {}
    nxt = done = 0
    try:
        while nxt < len(todo) or running:
            if cancel is not None and cancel.is_set():
                raise CancelledError(f"cancelled after {done} of {len(todo)} {what}")
            while nxt < len(todo) and len(running) < jobs:
                running[submit(todo[nxt])] = nxt
                nxt += 1
            for handle in finished(list(running)):
                results[running.pop(handle)] = result(handle)
                done += 1
                if progress:
                    progress(1)
    finally:
        for handle in running:
            drop(handle)
    return cast(list[R], results)  # every slot is filled


def check_jobs(jobs: int | None) -> int | None:
    """``jobs`` if it is unset (None: every worker) or a whole number of at least 1 (not a
    bool); else :class:`designer.errors.OptionError` naming ``jobs``."""
    whole = isinstance(jobs, int) and not isinstance(jobs, bool)
    if jobs is not None and not (whole and jobs >= 1):
        raise OptionError("jobs", f"jobs {jobs!r}: must be a whole number of at least 1")
    return jobs


class LocalExecutor:
    """The shared process pool of this machine (:func:`shared_pool`); ``jobs=1`` runs the items
    in this process."""

    name = "pool"

    def map(
        self,
        func: Callable[[A], R],
        items: Sequence[A],
        *,
        jobs: int | None = None,
        progress: Progress | None = None,
        cancel: threading.Event | None = None,
        what: str = "runs",
    ) -> list[R]:
        todo = list(items)
        jobs = max(1, min(check_jobs(jobs) or workers(), len(todo) or 1))
        if jobs == 1:
            out: list[R] = []
            for item in todo:
                if cancel is not None and cancel.is_set():
                    raise CancelledError(f"cancelled after {len(out)} of {len(todo)} {what}")
                out.append(func(item))
                if progress:
                    progress(1)
            return out
        executor = shared_pool()

        def finished(running: list[Future[R]]) -> Iterable[Future[R]]:
            return wait(running, timeout=CANCEL_POLL_S, return_when=FIRST_COMPLETED)[0]

        try:
            return _windowed(
                todo,
                jobs,
                submit=lambda item: executor.submit(func, item),
                finished=finished,
                result=lambda fut: fut.result(),
                drop=lambda fut: fut.cancel(),
                progress=progress,
                cancel=cancel,
                what=what,
            )
        except BrokenProcessPool as exc:
            discard(executor)
            raise TrialWorkerError(f"a trial worker died: {exc}") from None


def _apply(func: Callable[[A], R], item: A) -> R:
    return func(item)


RAY_LOCAL = "local"
"""``--ray local``: start a Ray instance on this machine (one CPU per core, no dashboard)."""


class RayExecutor:
    """Runs on a Ray cluster: ``address`` as :func:`ray.init` takes it (``"auto"``,
    ``"ray://HOST:10001"``, ``"HOST:6379"``) or :data:`RAY_LOCAL`. Every node needs the same
    kick-designer code and robot folders at the same paths as this machine (an installed
    package, a shared file system or one image). Ray is connected on first use and stays
    connected until the program exits."""

    def __init__(self, address: str) -> None:
        self.address = address
        self.name = f"ray {address}"

    def _ray(self) -> Any:
        try:
            import ray
        except ImportError:
            raise OptionError(
                "ray",
                f"--ray {self.address}: Ray is not installed (pip install -e '.[cluster]')",
            ) from None
        if not ray.is_initialized():
            kw: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
            if self.address == RAY_LOCAL:
                kw["num_cpus"] = workers()
            else:
                kw["address"] = self.address
            try:
                ray.init(**kw)
            except Exception as exc:  # ray raises ConnectionError, ValueError, RuntimeError...
                raise OptionError(
                    "ray", f"--ray {self.address}: cannot connect to Ray: {exc}"
                ) from None
        return ray

    def map(
        self,
        func: Callable[[A], R],
        items: Sequence[A],
        *,
        jobs: int | None = None,
        progress: Progress | None = None,
        cancel: threading.Event | None = None,
        what: str = "runs",
    ) -> list[R]:
        check_jobs(jobs)
        ray = self._ray()
        todo = list(items)
        if jobs is None:
            jobs = max(1, int(ray.cluster_resources().get("CPU", 1)))
        remote = ray.remote(_apply)
        func_ref = ray.put(func)
        try:
            return _windowed(
                todo,
                jobs,
                submit=lambda item: remote.remote(func_ref, item),
                finished=lambda refs: ray.wait(refs, num_returns=1, timeout=CANCEL_POLL_S)[0],
                result=ray.get,
                drop=ray.cancel,
                progress=progress,
                cancel=cancel,
                what=what,
            )
        except KickDesignerError:
            raise  # raised on purpose inside the run (Ray re-raises it as its own class)
        except ray.exceptions.RayError as exc:
            raise TrialWorkerError(f"a Ray worker failed: {exc}") from None


def executor(ray_address: str | None = None) -> Executor:
    """Where runs go: the local pool, or the Ray cluster at ``ray_address`` (see
    :class:`RayExecutor`). The one place the commands choose it."""
    return LocalExecutor() if not ray_address else RayExecutor(ray_address)


class ExecutorMap:
    """``map(func, items)`` on ``executor`` with at most ``jobs`` at a time, results in order:
    the ``workers`` argument of :func:`scipy.optimize.differential_evolution`."""

    def __init__(self, executor: Executor, jobs: int | None) -> None:
        self.executor = executor
        self.jobs = jobs

    def __call__(self, func: Callable[[A], R], items: Iterable[A]) -> list[R]:
        return self.executor.map(func, list(items), jobs=self.jobs, what="candidates")


atexit.register(shutdown)
