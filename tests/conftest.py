"""Shared fixtures: the shipped platforms and kicks (small real models, loaded once)."""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

from designer.kick.io import Kick, load_kick
from designer.robot.platform import Robot, list_robots, load_robot

if TYPE_CHECKING:
    import viser

    from server.store import KickStore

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


def spy_calls(monkeypatch: pytest.MonkeyPatch, fn: Callable[..., Any]) -> list[tuple[Any, ...]]:
    """The calls of ``fn`` (still called, with its own result) from every loaded module of
    ``designer`` and ``server`` that imported it: how often a real computation ran."""
    calls: list[tuple[Any, ...]] = []

    def spy(*args: Any, **kwargs: Any) -> Any:
        calls.append(args)
        return fn(*args, **kwargs)

    for module in list(sys.modules.values()):
        name = getattr(module, "__name__", "")
        if name.startswith(("designer", "server")) and getattr(module, fn.__name__, None) is fn:
            monkeypatch.setattr(module, fn.__name__, spy)
    return calls


@pytest.fixture(scope="session")
def darwin() -> Robot:
    return load_robot("darwin_op")


@pytest.fixture(scope="session")
def front_right() -> Kick:
    return load_kick(KICKS / "darwin_op" / "front_right.json")


@pytest.fixture(params=ROBOT_IDS)
def robot(request: pytest.FixtureRequest) -> Robot:
    return load_robot(request.param)


@pytest.fixture
def kick_store(tmp_path: Path) -> KickStore:
    """A kick store on a copy of the shipped kicks (``tmp_path / "kicks"``), free to edit."""
    from server.store import KickStore

    shutil.copytree(KICKS, tmp_path / "kicks")
    return KickStore(tmp_path / "kicks")


@pytest.fixture
def viser_server() -> Iterator[viser.ViserServer]:
    """A real viser server on a free local port (127.0.0.1, no browser), stopped after the
    test: what an editor panel's GUI is built on."""
    import viser

    server = viser.ViserServer(host="127.0.0.1", port=0, verbose=False)
    try:
        yield server
    finally:
        server.stop()


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Every test that drives Chromium (it uses the ``browser`` fixture of
    ``tests/server/editor/test_browser.py``) is ``slow``: ``pytest -m "not slow"`` is the fast
    core."""
    for item in items:
        if "browser" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.slow)
