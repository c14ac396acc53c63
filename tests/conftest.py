"""Shared fixtures: the shipped platforms and kicks (small real models, loaded once)."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from designer.kickfile import Kick, load_kick
from designer.platform import Robot, list_robots, load_robot

ROOT = Path(__file__).resolve().parent.parent
KICKS = ROOT / "kicks"
ROBOT_IDS = list_robots()


def wait_for(
    predicate: Callable[[], Any],
    what: str,
    timeout: float = 60.0,
    state: Callable[[], str] | None = None,
) -> Any:
    """Poll until ``predicate()`` is truthy (no timing assertion: the limit only ends a hang on
    a loaded machine); on timeout the error says ``state()``, what was seen instead."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    seen = f" ({state()})" if state is not None else ""
    raise AssertionError(f"timed out waiting for {what}{seen}")


@pytest.fixture(scope="session")
def darwin() -> Robot:
    return load_robot("darwin_op")


@pytest.fixture(scope="session")
def front_right() -> Kick:
    return load_kick(KICKS / "darwin_op" / "front_right.json")


@pytest.fixture(params=ROBOT_IDS)
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)
