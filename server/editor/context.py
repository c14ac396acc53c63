"""What every editor tab shares: the store, the robots folder, the compute slots, the tabs."""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..jobs import JobLimiter
from ..store import KickStore

if TYPE_CHECKING:
    from .tab import EditorTab


@dataclass
class EditorContext:
    """What every tab shares: the store, the robots folder, the default kick to open."""

    store: KickStore
    robots_dir: str | None = None
    default_robot: str = "darwin_op"
    default_kick: str = "front_right"
    pending: list[tuple[float, str, str]] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)
    tabs: dict[int, EditorTab] = field(default_factory=dict)
    jobs: JobLimiter = field(default_factory=JobLimiter)
    """The compute slots, shared with the HTTP API when both run in one process."""

    def request_open(self, robot: str, name: str) -> None:
        """Open ``robot/name`` in the next tab that connects (the landing page's links)."""
        with self.lock:
            self.pending.append((time.monotonic(), robot, name))

    def take_pending(self) -> tuple[str, str] | None:
        with self.lock:
            fresh = [p for p in self.pending if time.monotonic() - p[0] < 60.0]
            self.pending.clear()
        return (fresh[-1][1], fresh[-1][2]) if fresh else None
