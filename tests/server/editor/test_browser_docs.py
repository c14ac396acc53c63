"""``/docs`` works offline: Chromium renders Swagger UI's operations with every non-loopback
request aborted (its assets come from the server, not a CDN), with and without a token."""

from __future__ import annotations

import shutil
import socket
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import pytest
import uvicorn

from server.http.api import create_app
from server.web_bench import BROWSER_ARGS, CHROMIUM

from ...conftest import KICKS

pytestmark = pytest.mark.skipif(
    not CHROMIUM.exists(), reason="Debian's chromium is not installed at /usr/bin/chromium"
)
playwright_api = pytest.importorskip("playwright.sync_api")
TOKEN = "docs-token-123"


@pytest.fixture(scope="module")
def api(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    root: Path = tmp_path_factory.mktemp("docs")
    shutil.copytree(KICKS, root / "kicks")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    app = create_app(root / "kicks", token=TOKEN)
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_level="warning"))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started and time.monotonic() < deadline:
        time.sleep(0.05)
    yield f"http://127.0.0.1:{port}"
    server.should_exit = True
    thread.join(10)


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    with playwright_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=BROWSER_ARGS)
        yield b
        b.close()


def test_docs_render_with_the_network_blocked(api: str, browser: Any) -> None:
    context = browser.new_context()
    blocked: list[str] = []

    def only_loopback(route: Any) -> None:
        host = urlsplit(route.request.url).hostname
        if host in ("127.0.0.1", "localhost", "::1"):
            route.continue_()
        else:
            blocked.append(route.request.url)
            route.abort("internetdisconnected")

    context.route("**/*", only_loopback)
    page = context.new_page()
    try:
        # the landing page with the token sets the cookie; /docs and its assets then load
        assert page.goto(f"{api}/?token={TOKEN}").status == 200
        assert page.goto(f"{api}/docs").status == 200
        page.wait_for_selector(".opblock-summary-path", timeout=30_000)
        paths = page.locator(".opblock-summary-path").all_inner_texts()
        assert any("/api/kicks/{robot}/{name}" in p.replace("\u200b", "") for p in paths), paths
        assert page.locator(".opblock-tag").count() >= 4  # robots, kicks, compute, pages
        assert blocked == [], blocked
    finally:
        context.close()


def test_docs_need_the_token(api: str, browser: Any) -> None:
    context = browser.new_context()
    page = context.new_page()
    try:
        response = page.goto(f"{api}/docs")
        assert response.status == 401
        assert "token" in page.content()
    finally:
        context.close()
