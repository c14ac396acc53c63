"""Bounded, thread-safe caches of what is derived from a robot platform, and read-only arrays.

Solvers, scenes, settled stances and prepared plans are costly to build and depend only on the
robot (and a few inputs). They are kept in :class:`RobotCache` instances keyed by
:attr:`designer.robot.platform.Robot.key`, the robot's identity (platform id, folder, the state of
its files, and a serial number no other :class:`~designer.robot.platform.Robot` object ever gets),
never by ``id()``, which a new object may reuse once the old one is freed. Each cache holds a few
entries per robot for a few robots, least recently used first out; one lock guards it, and a value
being built for a key is built once while other threads asking for that key wait for it.

What is cached is shared between threads (editor tabs, API requests): its arrays are made
read-only with :func:`freeze`, as pink and mink do, so that a caller that wants to change one
must copy it. Scratch space that a computation writes (MuJoCo's ``MjData``, pinocchio's data) is
never shared: :func:`thread_scratch` keeps one per thread.
"""

from __future__ import annotations

import dataclasses
import threading
from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import TYPE_CHECKING, Any, Generic, TypeVar

import numpy as np

if TYPE_CHECKING:
    from .robot.platform import Robot

V = TypeVar("V")
T = TypeVar("T")

_MISSING: Any = object()


class RobotCache(Generic[V]):
    """An LRU cache of values derived from robots: at most ``per_robot`` values (by sub-key)
    for each of at most ``robots`` robots (by :attr:`~designer.robot.platform.Robot.key`).

    ``name`` says what is cached (for ``repr``). Thread-safe; :meth:`get` builds a missing value
    once, outside the lock, while other threads asking for the same key wait for it.
    """

    def __init__(self, name: str, per_robot: int = 1, robots: int = 8) -> None:
        self.name = name
        self.per_robot = max(1, per_robot)
        self.robots = max(1, robots)
        self._lock = threading.Lock()
        self._entries: OrderedDict[Hashable, OrderedDict[Hashable, V]] = OrderedDict()
        self._pending: dict[tuple[Hashable, Hashable], threading.Event] = {}

    def __repr__(self) -> str:
        return f"RobotCache({self.name!r}, {len(self)} entries)"

    def __len__(self) -> int:
        with self._lock:
            return sum(len(inner) for inner in self._entries.values())

    def clear(self) -> None:
        """Forget every entry (values being built are still stored when done)."""
        with self._lock:
            self._entries.clear()

    def values(self) -> list[V]:
        """Every cached value, least recently used first (a snapshot)."""
        with self._lock:
            return [v for inner in self._entries.values() for v in inner.values()]

    def peek(self, robot: Robot, sub: Hashable = None) -> V | None:
        """The cached value, or None; does not build and does not count as a use."""
        with self._lock:
            inner = self._entries.get(robot.key)
            return None if inner is None else inner.get(sub)

    def get(self, robot: Robot, build: Callable[[], V], sub: Hashable = None) -> V:
        """The value for ``robot`` and ``sub``, built by ``build()`` when missing."""
        rkey = robot.key
        while True:
            with self._lock:
                value = self._lookup(rkey, sub)
                if value is not _MISSING:
                    return value
                pending = self._pending.get((rkey, sub))
                if pending is None:
                    pending = self._pending[(rkey, sub)] = threading.Event()
                    break
            pending.wait()  # another thread builds it: take its value (or build if it failed)
        try:
            value = build()
            with self._lock:
                self._store(rkey, sub, value)
            return value
        finally:
            with self._lock:
                del self._pending[(rkey, sub)]
            pending.set()

    def _lookup(self, rkey: Hashable, sub: Hashable) -> Any:
        inner = self._entries.get(rkey)
        if inner is None or sub not in inner:
            return _MISSING
        self._entries.move_to_end(rkey)
        inner.move_to_end(sub)
        return inner[sub]

    def _store(self, rkey: Hashable, sub: Hashable, value: V) -> None:
        inner = self._entries.setdefault(rkey, OrderedDict())
        self._entries.move_to_end(rkey)
        inner[sub] = value
        inner.move_to_end(sub)
        while len(inner) > self.per_robot:
            inner.popitem(last=False)
        while len(self._entries) > self.robots:
            self._entries.popitem(last=False)


_THREAD = threading.local()


def thread_scratch(namespace: str, key: Hashable, build: Callable[[], V], keep: int) -> V:
    """This thread's scratch object for ``key`` in ``namespace`` (``build()`` the first time;
    the thread keeps the ``keep`` most recently used of the namespace): data a computation
    writes, reused by the thread's next computation instead of allocated again."""
    caches: dict[str, OrderedDict[Hashable, Any]] | None = getattr(_THREAD, "scratch", None)
    if caches is None:
        caches = _THREAD.scratch = {}
    cache = caches.setdefault(namespace, OrderedDict())
    value = cache.get(key, _MISSING)
    if value is _MISSING:
        value = cache[key] = build()
        while len(cache) > keep:
            cache.popitem(last=False)
    else:
        cache.move_to_end(key)
    return value


def readonly(array: np.ndarray) -> np.ndarray:
    """``array`` made read-only in place (returned for chaining)."""
    array.setflags(write=False)
    return array


def freeze(value: T) -> T:
    """Make every numpy array reachable from ``value`` read-only, in place: arrays, and those
    held by dataclasses, dicts, lists and tuples (recursively). Returns ``value``."""
    _freeze(value, set())
    return value


def _freeze(value: Any, seen: set[int]) -> None:
    if value is None or isinstance(value, str | float | int):
        return
    if id(value) in seen:
        return
    seen.add(id(value))
    if isinstance(value, np.ndarray):
        value.setflags(write=False)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            _freeze(getattr(value, f.name), seen)
    elif isinstance(value, dict):
        for item in value.values():
            _freeze(item, seen)
    elif isinstance(value, list | tuple):
        for item in value:
            _freeze(item, seen)
