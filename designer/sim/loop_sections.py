"""Where a simulation loop's time goes: wall time per named section of its code, for
``kick-designer bench --only simulation``.

:class:`Sections` wraps named functions (attributes of classes or modules) with timers while it
is active and restores them after; a section's time excludes the time of the sections called
from it (``mujoco.mj_step`` inside the per-step loop counts as MuJoCo, not as the loop). The
timers add about a microsecond a call, so the shares are of the timed run, not of a plain one.

Units: s.
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable, Sequence
from functools import wraps
from types import TracebackType
from typing import Any

Hook = tuple[object, str, str]
"""(owner, attribute, section): the function ``owner.attribute`` is timed as ``section``."""


class Sections:
    """Self time per section of the functions ``hooks`` name, while active (:attr:`seconds`)."""

    def __init__(
        self, hooks: Sequence[Hook], clock: Callable[[], float] = time.perf_counter
    ) -> None:
        self.hooks = tuple(hooks)
        self.clock = clock
        self.seconds: dict[str, float] = defaultdict(float)
        self._saved: list[tuple[object, str, Any]] = []
        self._inner = [0.0]  # time of the sections called from the running one, a stack

    def _timed(self, fn: Callable[..., Any], section: str) -> Callable[..., Any]:
        seconds, inner, clock = self.seconds, self._inner, self.clock

        @wraps(fn)
        def timed(*args: Any, **kwargs: Any) -> Any:
            inner.append(0.0)
            t0 = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                spent = clock() - t0
                seconds[section] += spent - inner.pop()
                inner[-1] += spent

        return timed

    def __enter__(self) -> Sections:
        for owner, name, section in self.hooks:
            fn = getattr(owner, name)
            self._saved.append((owner, name, owner.__dict__.get(name, fn)))
            setattr(owner, name, self._timed(fn, section))
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        for owner, name, fn in reversed(self._saved):
            setattr(owner, name, fn)
        self._saved.clear()
