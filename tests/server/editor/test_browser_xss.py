"""In Chromium: no kick file, upload or link runs code in the editor's origin (issue 19).

A kick whose labels, description, history action and file name hold ``<svg><script>``,
``<img src=…>``, ``<iframe srcdoc=…>`` and markdown-image payloads opens, is uploaded and is
refused on upload with its text shown as text: no payload script runs (``window.__pwned``
stays unset), nothing reaches the local beacon server the payloads name, and the page requests
nothing but its own origin. The page's Content-Security-Policy (a nonce on each script) blocks a
script that does get into the page, and connections and frames elsewhere: the editor opened with
``?websocket=`` connects only to its own server, and no other origin can frame it.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any
from urllib.parse import parse_qs, quote, urlsplit

import pytest

from designer.kick.io import Kick, dump_kick, load_kick
from server.editor.markdown import text

from ...conftest import KICKS, wait_for
from .test_browser import PAGE_WAIT_MS, browser, designer, open_editor, open_path, page

__all__ = ["browser", "designer", "page"]  # the fixtures, shared with test_browser.py


class Beacon(ThreadingHTTPServer):
    """A local HTTP server on another port (another origin) recording every request; serves
    ``/frame?src=URL``, a page framing ``URL``."""

    def __init__(self) -> None:
        super().__init__(("127.0.0.1", 0), _BeaconHandler)
        self.hits: list[str] = []

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.server_address[1]}"


class _BeaconHandler(BaseHTTPRequestHandler):
    server: Beacon

    def do_GET(self) -> None:
        parts = urlsplit(self.path)
        if parts.path == "/frame":
            src = parse_qs(parts.query)["src"][0]
            body = f'<!doctype html><iframe id="f" src="{src}"></iframe>'.encode()
            self.send_response(200)
            self.send_header("Content-Type", "text/html")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
            return
        self.server.hits.append(self.path)
        self.send_response(204)
        self.end_headers()

    def log_message(self, *args: Any) -> None:
        pass


@pytest.fixture(scope="module")
def beacon() -> Iterator[Beacon]:
    server = Beacon()
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server
    server.shutdown()
    server.server_close()


def payloads(beacon: Beacon) -> list[str]:
    """Markup that runs a script, loads from the beacon or frames a script, if rendered."""
    b = beacon.url
    return [
        "<svg><script>window.__pwned=1;fetch('" + b + "/svg')</script></svg>",
        f"<img src={b}/img onerror=window.__pwned=2>",
        f'<iframe srcdoc="<script>parent.__pwned=3</script><img src={b}/frame-img>"></iframe>',
        f"![x]({b}/md.png)<style>@import '{b}/css';</style>",
    ]


def short_payloads(beacon: Beacon) -> list[str]:
    """:func:`payloads` short enough to be quoted whole in a refusal (80 characters)."""
    b = beacon.url
    return [
        "<svg><script>window.__pwned=1</script></svg>",
        f"<img src={b}/img onerror=window.__pwned=2>",
        '<iframe srcdoc="<script>parent.__pwned=3</script>"></iframe>',
        f"![x]({b}/md.png)",
    ]


VIOLATIONS = """
window.__violations = [];
document.addEventListener("securitypolicyviolation", e => window.__violations.push(
  {directive: e.violatedDirective, blocked: e.blockedURI}));
"""
"""Recorded in the page from its start: what its Content-Security-Policy blocked."""

KNOWN_EVAL = "eval"
"""The one thing viser's client asks for that the policy refuses: its Gaussian-splat sorter
(an Emscripten/embind module) compiles functions with ``Function(...)`` at load; the editor
draws no splats."""


def watch(page: Any, designer: Any) -> list[str]:
    """Record every request of ``page`` to anything but the editor's own origin, ``data:`` or
    ``blob:`` (the list returned fills as the page runs) and the CSP's violations."""
    own = designer.editor_url.split("/", 3)[:3]
    origin = "/".join(own)
    outside: list[str] = []

    def seen(request: Any) -> None:
        url = request.url
        if not (url.startswith((origin + "/", "data:", "blob:")) or url == origin):
            outside.append(url)

    page.on("request", seen)
    page.add_init_script(VIOLATIONS)
    return outside


def assert_inert(page: Any, beacon: Beacon, outside: list[str]) -> None:
    """No payload ran: no script set ``__pwned``, nothing reached the beacon or left the
    page's origin, and the policy had nothing of the payloads' to block."""
    assert page.evaluate("window.__pwned") is None
    assert page.evaluate("Array.from(document.querySelectorAll('iframe')).length") == 0
    assert beacon.hits == []
    assert outside == []
    blocked = page.evaluate("window.__violations")
    assert [v for v in blocked if v["blocked"] != KNOWN_EVAL] == []


def payload_kick(beacon: Beacon, name: str) -> Kick:
    """darwin_op's front_right named ``name``, every element's label a payload, and its
    description all of them."""
    base = load_kick(KICKS / "darwin_op" / "front_right.json")
    marks = payloads(beacon)
    elements = [
        e.model_copy(update={"label": marks[i % len(marks)]}) for i, e in enumerate(base.elements)
    ]
    return base.model_copy(
        update={"name": name, "elements": elements, "description": " ".join(marks)}
    )


def shown(page: Any, words: str) -> None:
    """``words`` appear in the page as text."""
    page.get_by_text(words).first.wait_for(timeout=PAGE_WAIT_MS)


def test_a_kick_holding_markup_opens_with_its_text_shown_as_text(
    designer: Any, page: Any, beacon: Beacon
) -> None:
    """Stored with an earlier version whose history action is markup too: the element's label
    (the timeline's line), the History entry and its Restore preview (the description, the
    labels) all show the characters, and nothing runs."""
    store = designer.context.store
    marks = payloads(beacon)
    plain = load_kick(KICKS / "darwin_op" / "front_right.json").model_copy(update={"name": "xss"})
    first, _ = store.put(plain, None, marks[1])
    store.put(payload_kick(beacon, "xss"), first, "save")
    on_disk = (designer.kicks_dir / "darwin_op" / "xss.json").read_bytes()
    outside = watch(page, designer)
    tab = open_path(designer, page, "/kick/darwin_op/xss")
    shown(page, "darwin_op / xss")
    for i, mark in enumerate(marks):
        with tab.lock:
            tab.select(i)

        def in_line(line: str = text(mark)) -> bool:
            return line in tab.player.h.now.content

        wait_for(in_line, f"element {i}'s line")
        page.locator("p", has_text=mark).first.wait_for(timeout=PAGE_WAIT_MS)
    page.get_by_role("tab", name="File").click()
    page.get_by_text("History", exact=True).first.click()
    shown(page, "would change")
    preview = tab.files.h.history_diff.content
    assert text(marks[1]) in preview  # the action, in the entry's label
    page.locator(
        "p", has_text=f"Restore {tab.files.h.history.value.split(' · ')[0]}"
    ).first.wait_for(timeout=PAGE_WAIT_MS)
    shown(page, marks[0][:39])  # the description, cut to 39 characters and "…"
    assert_inert(page, beacon, outside)
    assert (designer.kicks_dir / "darwin_op" / "xss.json").read_bytes() == on_disk


def upload(page: Any, name: str, data: bytes) -> None:
    page.get_by_role("tab", name="File").click()
    with page.expect_file_chooser() as chooser:
        page.get_by_role("button", name="Upload kick (JSON)").click()
    chooser.value.set_files({"name": name, "mimeType": "application/json", "buffer": data})


def test_an_uploaded_kick_holding_markup_shows_it_as_text(
    designer: Any, page: Any, beacon: Beacon
) -> None:
    outside = watch(page, designer)
    tab = open_editor(designer, page)
    kick = payload_kick(beacon, "xss_upload")
    file_name = "<svg><script>window.__pwned=4</script></svg>.json"
    upload(page, file_name, dump_kick(kick).encode())
    wait_for(lambda: tab.session.kick == kick, "the upload opened")
    shown(page, f"uploaded {file_name}")
    page.get_by_role("tab", name="Edit").click()
    for i, mark in enumerate(payloads(beacon)):
        with tab.lock:
            tab.select(i)
        page.locator("p", has_text=mark).first.wait_for(timeout=PAGE_WAIT_MS)
    assert_inert(page, beacon, outside)


def test_a_refused_upload_quoting_markup_shows_it_as_text(
    designer: Any, page: Any, beacon: Beacon
) -> None:
    """The refusal quotes the value it refuses (a support that is markup): the header's line
    and the notification show it as text."""
    outside = watch(page, designer)
    tab = open_editor(designer, page)
    before = tab.session.kick
    for mark in short_payloads(beacon):
        doc = json.loads(dump_kick(payload_kick(beacon, "xss_refused")))
        doc["elements"][0]["support"] = mark
        upload(page, "refused.json", json.dumps(doc).encode())

        def refused(quoted: str = mark) -> bool:
            return quoted in tab.last_message

        wait_for(refused, "the refusal")
        assert tab.last_message.startswith("upload refused: elements[0].support")
        page.locator("strong", has_text=mark).first.wait_for(timeout=PAGE_WAIT_MS)
        assert tab.session.kick == before
    assert_inert(page, beacon, outside)


def test_the_page_runs_only_its_own_scripts(designer: Any, page: Any, beacon: Beacon) -> None:
    """Each response's nonce is on its scripts; a script put into the page without it (as a
    markdown block's ``<svg><script>`` was) does not run, nor does an image load elsewhere."""
    outside = watch(page, designer)
    response = page.goto(designer.editor_url)
    csp = response.headers["content-security-policy"]
    assert response.headers["x-frame-options"] == "DENY"
    nonce = csp.split("'nonce-", 1)[1].split("'", 1)[0]
    assert "'strict-dynamic'" not in csp and "'unsafe-eval'" not in csp
    wait_for(lambda: designer.context.tabs, "a tab")
    shown(page, "darwin_op / front_right")
    scripts = page.evaluate("Array.from(document.scripts).map(s => s.nonce)")
    assert len(scripts) >= 6 and set(scripts) == {nonce}  # the loader's module script too
    page.evaluate(
        """b => {
          const s = document.createElementNS("http://www.w3.org/2000/svg", "script");
          s.textContent = "window.__pwned = 5";
          document.body.appendChild(s);
          const i = document.createElement("img");
          i.src = b + "/injected.png";
          document.body.appendChild(i);
        }""",
        beacon.url,
    )
    wait_for(lambda: len(page.evaluate("window.__violations")) >= 2, "the policy's two refusals")
    assert page.evaluate("window.__pwned") is None
    directives = {v["directive"] for v in page.evaluate("window.__violations")}
    assert {"script-src-elem", "img-src"} <= directives
    assert beacon.hits == []
    assert set(outside) <= {f"{beacon.url}/injected.png"}  # asked for at most, and blocked


def test_the_editor_connects_only_to_its_own_server(
    designer: Any, page: Any, beacon: Beacon
) -> None:
    """``?websocket=`` (and ``?playbackPath=``) naming the beacon: the page is redirected to
    itself without them and connects to its own server; a script's own connection elsewhere
    is refused by ``connect-src``."""
    other = beacon.url.replace("http://", "ws://")
    outside = watch(page, designer)
    before = set(designer.context.tabs)
    query = f"?websocket={quote(other)}&playbackPath={quote(beacon.url + '/r.viser')}"
    page.goto(designer.editor_url + query)
    assert "websocket" not in page.url and "playbackPath" not in page.url
    new = wait_for(lambda: set(designer.context.tabs) - before, "the tab on its own server")
    tab = designer.context.tabs[next(iter(new))]
    shown(page, f"{tab.session.robot.id} / {tab.session.kick.name}")
    got = page.evaluate(
        """u => new Promise(done => {
          try {
            const s = new WebSocket(u);
            s.onopen = () => done("open");
            s.onerror = () => done("refused");
          } catch (e) { done("refused"); }
        })""",
        other,
    )
    assert got == "refused"
    assert any(v["directive"] == "connect-src" for v in page.evaluate("window.__violations"))
    assert beacon.hits == []
    assert all(url.startswith(other) for url in outside)  # asked for at most, and blocked


@pytest.mark.parametrize("which", ["editor", "api"])
def test_no_other_origin_can_frame_the_editor_or_its_api(
    designer: Any, page: Any, beacon: Beacon, which: str
) -> None:
    target = designer.editor_url if which == "editor" else designer.url
    tabs = len(designer.context.tabs)
    page.goto(f"{beacon.url}/frame?src={quote(target)}")
    frame = page.frames[1]
    wait_for(
        lambda: frame.url.startswith("chrome-error://"),
        "the framed page to be refused",
        state=lambda: frame.url,
    )
    assert len(designer.context.tabs) == tabs  # the framed editor never ran
