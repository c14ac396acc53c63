"""What every editor tab shares: the store, the robots folder, the compute slots, the tabs."""

from __future__ import annotations

import threading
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
    lock: threading.Lock = field(default_factory=threading.Lock)
    tabs: dict[int, EditorTab] = field(default_factory=dict)
    jobs: JobLimiter = field(default_factory=JobLimiter)
    """The compute slots, shared with the HTTP API when both run in one process."""
    full_lighting: bool = True
    """Whether a new tab draws shadows and environment light (its *Full lighting* toggle's
    first value; off for browsers drawing WebGL in software)."""
