"""server.guard.viser_guard's page: viser's page served with a new script nonce each response and
its Content-Security-Policy, security headers on every response, and page addresses naming another
server redirected; plain HTTP against the real designer (the browser's side:
tests/server/editor/test_browser_xss.py)."""

from __future__ import annotations

import gzip
import http.client
import re
import shutil
from collections.abc import Iterator
from typing import Any

import pytest

from server.app import Designer, start
from server.editor.tab import PAGE_SCRIPT
from server.guard.viser_guard import (
    VISER_PAGE,
    GuardError,
    PageTemplate,
    page_csp,
    without_server_params,
)

from ...conftest import KICKS


@pytest.fixture(scope="module")
def designer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Designer]:
    root = tmp_path_factory.mktemp("page")
    shutil.copytree(KICKS, root / "kicks")
    d = start(host="127.0.0.1", port=0, viser_port=0, kicks_dir=root / "kicks")
    yield d
    d.stop()


def get(d: Designer, path: str, gzipped: bool = False) -> tuple[int, dict[str, str], bytes]:
    conn = http.client.HTTPConnection("127.0.0.1", int(d.viser_server.get_port()), timeout=30)
    conn.request("GET", path, headers={"Accept-Encoding": "gzip"} if gzipped else {})
    r = conn.getresponse()
    body = r.read()
    headers = {k.lower(): v for k, v in r.getheaders()}
    conn.close()
    if headers.get("content-encoding") == "gzip":
        body = gzip.decompress(body)
    return r.status, headers, body


def nonce_of(csp: str) -> str:
    m = re.search(r"script-src 'nonce-([A-Za-z0-9_-]+)'", csp)
    assert m is not None, csp
    return m.group(1)


@pytest.mark.parametrize("gzipped", [False, True])
def test_each_page_has_its_own_nonce_on_every_script(designer: Designer, gzipped: bool) -> None:
    seen = set()
    for path in ("/", "/kick/darwin_op/front_right"):
        status, headers, body = get(designer, path, gzipped)
        assert status == 200
        assert headers["x-frame-options"] == "DENY"
        assert headers["cache-control"] == "no-store"
        csp = headers["content-security-policy"]
        nonce = nonce_of(csp)
        assert csp == page_csp(nonce)
        assert "frame-ancestors 'none'" in csp and "connect-src 'self' " in csp
        assert "'unsafe-inline'" not in csp.split("script-src")[1].split(";")[0]
        tags = re.findall(rb"<script[^>]*>", body)
        assert len(tags) == PAGE_SCRIPT.count("<script>") + 1  # the designer's and viser's
        assert all(f'nonce="{nonce}"'.encode() in t for t in tags)
        assert f'e.type="module";e.nonce="{nonce}";'.encode() in body  # the client's script
        seen.add(nonce)
    assert len(seen) == 2


def test_other_responses_run_nothing_and_refuse_framing(designer: Designer) -> None:
    status, headers, _ = get(designer, "/nothing-here.js")
    assert status == 404
    assert headers["content-security-policy"].startswith("default-src 'none'")
    assert headers["x-frame-options"] == "DENY" and headers["x-content-type-options"] == "nosniff"


@pytest.mark.parametrize(
    ("path", "where"),
    [
        ("/?websocket=ws://127.0.0.1:9/", "/"),
        (
            "/kick/darwin_op/front_right?websocket=ws%3A%2F%2F[::1]:9&a=1",
            "/kick/darwin_op/front_right?a=1",
        ),
        ("/?token=t&playbackPath=http://127.0.0.1:9/r.viser", "/?token=t"),
        ("//elsewhere.example/?websocket=ws://x", "/"),
    ],
)
def test_a_page_address_naming_another_server_is_redirected_without_it(
    designer: Designer, path: str, where: str
) -> None:
    assert without_server_params(path) == where
    status, headers, _ = get(designer, path)
    assert status == 302 and headers["location"] == where


def test_a_plain_address_is_not_redirected() -> None:
    assert without_server_params("/kick/darwin_op/front_right?token=t") is None


def test_the_gzipped_page_is_the_page() -> None:
    page = PageTemplate.build(VISER_PAGE.read_bytes(), PAGE_SCRIPT)
    assert gzip.decompress(page.render_gzip("n0nce_-")) == page.render("n0nce_-")
    assert page.render("N").count(b'nonce="N"') == PAGE_SCRIPT.count("<script>") + 2


@pytest.mark.parametrize(
    ("change", "named"),
    [
        (lambda p: p.replace(b'e.type="module";', b'e.type = "module";'), 'e.type="module";'),
        (lambda p: p.replace(b"<head>", b"<head><script>1</script>"), "<script"),
        (lambda p: p.replace(b"<head>", b"<HEAD>"), "<head>"),
    ],
)
def test_a_page_of_another_shape_is_refused(change: Any, named: str) -> None:
    with pytest.raises(GuardError, match=re.escape(named)):
        PageTemplate.build(change(VISER_PAGE.read_bytes()))


def test_a_head_script_with_attributes_is_refused() -> None:
    with pytest.raises(GuardError, match="attributes"):
        PageTemplate.build(VISER_PAGE.read_bytes(), '<script src="x.js"></script>')


def test_the_editor_does_not_start_on_a_page_of_another_shape(
    tmp_path: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A viser whose page the guard cannot give nonces: no editor (not one without the policy)."""
    import server.guard.viser_guard as guard_module

    changed = tmp_path / "index.html"
    changed.write_bytes(VISER_PAGE.read_bytes().replace(b'e.type="module";', b"e.type='module';"))
    monkeypatch.setattr(guard_module, "VISER_PAGE", changed)
    with pytest.raises(GuardError, match="not started"):
        guard_module.start_viser("127.0.0.1", 0, guard_module.Guard())
