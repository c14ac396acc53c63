"""The README's editor screenshot: ``python -m server.screenshot [OUT.png] [--kick ROBOT/NAME]``.

Starts a designer on a private copy of the kick library, opens the kick in headless Chromium
(Debian's ``chromium``, software WebGL) at 1600 × 900, selects an element so that its gizmos
show (the timeline moves to that element's end) and saves the page as a 256-colour PNG
(default ``static/editor.png``, which the README shows); ``--onion`` turns the onion skin on,
``--compare NAME`` compares the kick with another of the robot.
"""

from __future__ import annotations

import argparse
import io
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

from .app import DEFAULT_KICKS, start
from .editor.camera import PRESETS
from .editor.common import pick
from .web_bench import BROWSER_ARGS, CHROMIUM, LIGHTING_SETTLE_S

DEFAULT_OUT = Path(__file__).resolve().parent.parent / "static" / "editor.png"
WIDTH, HEIGHT = 1600, 900
PAGE_WAIT_S = 120.0
SETTLE_S = LIGHTING_SETTLE_S
"""Time for the page to draw the scene after the last update (s): the editor opens in full
lighting, whose environment map software WebGL takes about 10 s to prepare."""


def take(
    out: Path,
    robot: str,
    kick: str,
    element: int,
    gizmos: bool = True,
    onion: bool = False,
    compare: str | None = None,
    camera: str | None = None,
) -> None:
    """Save the editor showing ``robot``/``kick`` with ``element`` selected to ``out`` (its
    gizmos hidden unless ``gizmos``; the onion skin on with ``onion``, and ``compare`` — a kick
    of the robot — compared with; ``camera`` one of the View folder's presets)."""
    from playwright.sync_api import sync_playwright

    tmp = Path(tempfile.mkdtemp(prefix="kick-shot-"))
    try:
        shutil.copytree(DEFAULT_KICKS, tmp / "kicks")
        designer = start(
            port=0, viser_port=0, kicks_dir=tmp / "kicks", open_robot=robot, open_kick=kick
        )
        try:
            with sync_playwright() as p:
                browser = p.chromium.launch(
                    executable_path=str(CHROMIUM), headless=True, args=BROWSER_ARGS
                )
                try:
                    page = browser.new_page(viewport={"width": WIDTH, "height": HEIGHT})
                    page.goto(designer.editor_url)
                    ctx = designer.context
                    deadline = time.monotonic() + PAGE_WAIT_S
                    while not ctx.tabs and time.monotonic() < deadline:
                        time.sleep(0.1)
                    if not ctx.tabs:
                        raise SystemExit("the editor tab never connected")
                    page.get_by_text(f"{robot} / {kick}").first.wait_for(timeout=PAGE_WAIT_S * 1000)
                    tab = next(iter(ctx.tabs.values()))
                    _pose(tab, element, gizmos, onion, compare)
                    if camera is not None:
                        with tab.lock:
                            tab.view_options.look(pick(camera, PRESETS))
                    # viser's "software WebGL" notice is about this headless browser, not the
                    # editor: close it
                    notices = page.locator(".mantine-Notification-closeButton")
                    for i in range(notices.count()):
                        notices.nth(i).click()
                    time.sleep(SETTLE_S)
                    out.parent.mkdir(parents=True, exist_ok=True)
                    _save_small(page.screenshot(), out)
                finally:
                    browser.close()
        finally:
            designer.stop()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _pose(tab: Any, element: int, gizmos: bool, onion: bool, compare: str | None) -> None:
    """Select ``element`` in ``tab`` (an :class:`server.editor.tab.EditorTab`), the onion skin
    on with ``onion``, ``compare`` compared with, the gizmos hidden unless ``gizmos``."""
    with tab.lock:
        tab.select(min(element, len(tab.session.kick.elements) - 1))
        if onion or compare:
            tab.view_options.show_onion(onion)
            if compare:
                tab.view_options.compare(compare)
            tab.refresh()
        if not gizmos:
            tab.view.hide_gizmos()


def _save_small(png: bytes, out: Path) -> None:
    """Write the screenshot ``png`` to ``out`` in 256 colours (Pillow, which viser's mjviser
    and matplotlib install): half the bytes, for the repository."""
    from PIL import Image

    image = Image.open(io.BytesIO(png)).convert("RGB")
    image.quantize(colors=256, method=Image.Quantize.MEDIANCUT).save(out, optimize=True)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python -m server.screenshot", description=__doc__)
    parser.add_argument("out", nargs="?", type=Path, default=DEFAULT_OUT, help="PNG to write")
    parser.add_argument("--kick", default="darwin_op/front_right", help="ROBOT/NAME to open")
    parser.add_argument("--element", type=int, default=2, help="element to select (from 0)")
    parser.add_argument(
        "--no-gizmos", dest="gizmos", action="store_false", help="hide the element's gizmos"
    )
    parser.add_argument("--onion", action="store_true", help="the onion skin on")
    parser.add_argument("--compare", help="a kick of the robot to compare with")
    parser.add_argument("--camera", choices=PRESETS, help="the camera's view")
    args = parser.parse_args(argv)
    robot, _, name = args.kick.partition("/")
    if not name:
        parser.error(f"--kick {args.kick!r}: give ROBOT/NAME, e.g. darwin_op/front_right")
    take(args.out, robot, name, args.element, args.gizmos, args.onion, args.compare, args.camera)
    print(args.out)


if __name__ == "__main__":
    main()
