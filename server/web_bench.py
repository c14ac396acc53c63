"""Web figures for ``kick-designer bench``: edit-to-preview latency and validation throughput.

* ``edit_to_preview_*_ms``: a real editor tab (headless Chromium connected to viser) on a
  6-element kick, once the page has drawn its GUI; after 20 warm-up edits, 200 duration edits
  through :meth:`EditorTab.edit_field`, back to back (the tab's lock held): the time
  from the field's change to the regenerated trajectory, joint plots, robot, markers, table and
  fields being sent (flushed), before validation runs. ``edit_with_validation_*_ms`` adds the
  validation panel's update and the COM/ZMP plots, sent once with the multibody ZMP it judged.
  Measured with the tab in plain lighting, then again in full lighting (``*_full_lighting``:
  this machine's software WebGL draws on the server's cores).
  ``edit_spaced_*_ms``: the same in plain lighting with a 100 ms pause before each edit, as
  typed. ``*_over_preview``: a figure with the validation over the same statistic of the same
  edits without it (the baseline measured in the same run). ``edit_with_validation_cpu_*_ms``:
  the serving thread's CPU time for the same edits (other processes' load, the browser's
  drawing and viser's sending thread do not count in it).
* ``gc_pause_max_ms``: the longest garbage-collector pause during those edits (the start's
  objects frozen, as ``serve`` does: :func:`server.app.freeze_startup_objects`).
* ``validate_rps``: ``POST /api/validate`` requests per second with 8 concurrent clients on
  loopback (front_right, 1.5 s of load after a warm-up), the clients in a separate process.
"""

from __future__ import annotations

import gc
import multiprocessing
import shutil
import tempfile
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from pathlib import Path
from statistics import median
from typing import Any

import numpy as np

from .app import DEFAULT_KICKS, freeze_startup_objects, start

CHROMIUM = Path("/usr/bin/chromium")
EDITS = 200
WARMUP_EDITS = 20
CLIENTS = 8
LOAD_S = 1.5
TYPED_INTERVAL_S = 0.1
"""The pause before each edit of the ``edit_spaced_*`` figures (s): ten keystrokes a second. On
this VM the server's own work takes 1.5-2 times as long after such a pause as back to back, with
or without a browser attached (measured; the likely cause, not measured: the process's caches and
the core's clock go cold while it sleeps)."""
LIGHTING_SETTLE_S = 12.0
"""How long (s) the page draws in a new lighting before edits are measured: software WebGL
takes about 10 s to prepare the environment map."""
BROWSER_ARGS = [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--use-gl=angle",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]


def _percentile(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values), q))


def _chromium_ready() -> bool:
    """Whether the browser figures can be taken: playwright installed and Debian's Chromium at
    :data:`CHROMIUM`."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return False
    return CHROMIUM.exists()


@contextmanager
def _gc_pauses() -> Iterator[list[float]]:
    """The garbage collector's pauses (s) while the block runs."""
    pauses: list[float] = []
    started = [0.0]

    def watch(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            started[0] = time.perf_counter()
        else:
            pauses.append(time.perf_counter() - started[0])

    gc.callbacks.append(watch)
    try:
        yield pauses
    finally:
        gc.callbacks.remove(watch)


@contextmanager
def _editor_tab(designer: object) -> Iterator[Any]:
    """The editor tab (:class:`server.editor.EditorTab`) that a new headless Chromium page
    opened on ``designer``'s editor connects (waited for up to 60 s); the browser is closed on
    leaving."""
    from playwright.sync_api import sync_playwright

    ctx = designer.context  # type: ignore[attr-defined]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=BROWSER_ARGS)
        try:
            page = browser.new_page()
            before = set(ctx.tabs)
            page.goto(designer.editor_url)  # type: ignore[attr-defined]
            deadline = time.monotonic() + 60
            while not set(ctx.tabs) - before and time.monotonic() < deadline:
                time.sleep(0.05)
            tab = ctx.tabs[next(iter(set(ctx.tabs) - before))]
            # the page has drawn its GUI (the header names the open kick): edits are measured
            # against an editor in use, not against the page's load
            header = f"{tab.session.robot.id} / {tab.session.kick.name}"
            page.get_by_text(header).first.wait_for(timeout=60000)
            yield tab
        finally:
            browser.close()


COMPARED_KICK = "front_left"
"""The kick the measured tab compares its kick with (*Compare with*), the onion skin on."""


def _edit_latency(designer: object) -> dict[str, float]:
    """Field edits in an editor tab with a browser attached, the onion skin and a kick compared
    shown (:data:`COMPARED_KICK`), in plain lighting (the figures
    without suffix: software WebGL then takes less of the machine's cores, 0.4 of a core idle
    against 1.2) and again in full lighting (``_full_lighting``: this machine's software WebGL
    drawing shadows and the environment map on the cores the server runs on)."""
    if not _chromium_ready():
        return {}
    out: dict[str, float] = {}
    with _editor_tab(designer) as tab:
        with tab.lock:
            while len(tab.session.kick.elements) > 6:
                tab.session.delete_element(len(tab.session.kick.elements) - 2)
            tab.session.select(0)
            # the onion skin's ghosts and a kick compared (ghost, COM and ZMP, plots, table) on
            tab.view_options.show_onion(True)
            tab.view_options.compare(COMPARED_KICK)
            tab.refresh()
        for full, suffix in ((False, ""), (True, "_full_lighting")):
            with tab.lock:
                tab.view.set_lighting(full)
            time.sleep(LIGHTING_SETTLE_S)  # the page's first frames in the new lighting
            out |= {k + suffix: v for k, v in _edits(tab).items()}
            if not full:  # as typed: a pause before each edit
                spaced = _edits(tab, TYPED_INTERVAL_S)
                out |= {
                    k.replace("edit_", "edit_spaced_"): v for k, v in spaced.items() if "edit" in k
                }
    return out


def _edits(tab: Any, interval: float = 0.0) -> dict[str, float]:
    """:data:`EDITS` duration edits of ``tab`` after :data:`WARMUP_EDITS`: back to back, the
    tab's lock held throughout, or with ``interval`` s of pause before each (the lock given
    back meanwhile). Milliseconds."""
    with tab.lock:
        for i in range(WARMUP_EDITS):  # caches, the page's first draws of the plots
            tab.edit_field("duration", 0.6 + 0.001 * i)
    preview, total, cpu = [], [], []
    with _gc_pauses() as pauses, tab.lock:
        for i in range(EDITS):
            if interval > 0:
                tab.lock.release()
                try:
                    time.sleep(interval)
                finally:
                    tab.lock.acquire()
            t0, c0 = time.perf_counter(), time.thread_time()
            preview.append(tab.edit_field("duration", 0.55 + 0.001 * (i % 50)))
            total.append(time.perf_counter() - t0)
            cpu.append(time.thread_time() - c0)
    ms = 1000.0
    out = {
        "gc_pause_max_ms": max(pauses, default=0.0) * ms,
        "edit_to_preview_median_ms": median(preview) * ms,
        "edit_to_preview_p95_ms": _percentile(preview, 95) * ms,
        "edit_with_validation_median_ms": median(total) * ms,
        "edit_with_validation_p95_ms": _percentile(total, 95) * ms,
        "edit_with_validation_cpu_median_ms": median(cpu) * ms,
        "edit_with_validation_cpu_p95_ms": _percentile(cpu, 95) * ms,
    }
    # each over the same edits' path without the validation (the baseline of this run)
    for stat in ("median", "p95"):
        out[f"edit_with_validation_{stat}_over_preview"] = (
            out[f"edit_with_validation_{stat}_ms"] / out[f"edit_to_preview_{stat}_ms"]
        )
    out["gc_pause_max_over_preview_median"] = (
        out["gc_pause_max_ms"] / out["edit_to_preview_median_ms"]
    )
    return out


def _validate_figures(url: str, body: bytes) -> dict[str, float]:
    """``POST /api/validate`` of ``body`` from :data:`CLIENTS` concurrent clients, and its
    baseline in the same run: one client's requests/s (``validate_rps_one_client``) and the
    ratio of the two (``validate_rps_over_one_client``: how the server's compute slots scale)."""
    one = _validate_throughput(url, body, 1)["validate_rps"]
    out = _validate_throughput(url, body, CLIENTS)
    out["validate_rps_one_client"] = one
    out["validate_rps_over_one_client"] = out["validate_rps"] / one if one > 0 else float("nan")
    return out


def _validate_throughput(url: str, body: bytes, clients: int) -> dict[str, float]:
    """Requests/s answered 200 by ``POST /api/validate`` of ``body`` from ``clients``
    concurrent clients over :data:`LOAD_S` s, with the errors and the 503s (busy)."""
    import httpx

    counts = [0] * clients
    errors = [0] * clients
    busy = [0] * clients  # 503: beyond the server's compute slots (one per core), by design
    stop = threading.Event()
    go = threading.Barrier(clients + 1)

    def worker(i: int) -> None:
        headers = {"Content-Type": "application/json"}
        with httpx.Client(base_url=url, timeout=30, headers=headers) as c:
            c.post("/api/validate", content=body)  # warm-up, connection open
            go.wait()
            while not stop.is_set():
                r = c.post("/api/validate", content=body)
                if r.status_code == 200:
                    counts[i] += 1
                elif r.status_code == 503:
                    busy[i] += 1
                else:
                    errors[i] += 1

    threads = [threading.Thread(target=worker, args=(i,), daemon=True) for i in range(clients)]
    for t in threads:
        t.start()
    go.wait()
    t0 = time.perf_counter()
    time.sleep(LOAD_S)
    stop.set()
    for t in threads:
        t.join()
    elapsed = time.perf_counter() - t0
    return {
        "validate_rps": sum(counts) / elapsed,
        "validate_clients": float(clients),
        "validate_errors": float(sum(errors)),
        "validate_busy_503": float(sum(busy)),
    }


LIVE_S = 10.0
"""Wall-clock seconds the live walk is measured for, with a Chromium tab attached."""


def _live_speed(designer: object) -> dict[str, float]:
    """The Live tab with a Chromium tab attached: simulated over wall-clock seconds while the
    robot walks forward for ``LIVE_S`` (1 when it keeps up with real time), the stepping's
    headroom, and one aligned library walk-kick (darwin_op ``walk_front_right``, the ball 0.5 m
    ahead and 0.1 m left): its alignment time, start time (aligned → ball met) and distance."""
    if not _chromium_ready():
        return {}
    with _editor_tab(designer) as tab:
        live = tab.live
        with tab.lock:
            live.start()
            live.h.vx.value = 0.1
            with live.lock:
                live.sim.set_command(0.1, 0.0, 0.0)
        t0 = time.monotonic()
        sim0, wall0 = live.sim_seconds, live.wall_seconds
        time.sleep(LIVE_S)
        speed = (live.sim_seconds - sim0) / max(live.wall_seconds - wall0, 1e-9)
        headroom = live.headroom
        with tab.lock:
            live.reset()
            live.place_ball((0.5, 0.1))
            live.kick("walk_front_right")
        deadline = time.monotonic() + 120
        outcome = None
        while time.monotonic() < deadline:
            outcome = live.sim.kick_outcome
            if outcome is not None and outcome.done:
                break
            time.sleep(0.1)
        with tab.lock:
            live.pause()
        out = {
            "live_speed_x": speed,
            "live_headroom_x": headroom,
            "live_s": time.monotonic() - t0,
        }
        if outcome is not None and outcome.done and not outcome.failed:
            out["live_kick_distance_m"] = outcome.distance_m
            out["live_kick_align_s"] = float(outcome.align_time_s or float("nan"))
            out["live_kick_start_s"] = float(outcome.start_time_s or float("nan"))
        return out


def bench_web() -> dict[str, float]:
    """Run both measurements on a private copy of the kick library; figures by name."""
    tmp = Path(tempfile.mkdtemp(prefix="kick-bench-"))
    try:
        shutil.copytree(DEFAULT_KICKS, tmp / "kicks")
        # plain lighting first, as `serve --plain-lighting` opens tabs; full lighting after
        designer = start(port=0, viser_port=0, kicks_dir=tmp / "kicks", full_lighting=False)
        freeze_startup_objects()  # as `serve` does
        try:
            out = _edit_latency(designer)
            out |= _live_speed(designer)
            body = (tmp / "kicks" / "darwin_op" / "front_right.json").read_bytes()
            # the 8 clients run in another process, so they do not share the server's GIL
            ctx = multiprocessing.get_context("spawn")
            with ProcessPoolExecutor(max_workers=1, mp_context=ctx) as pool:
                out |= pool.submit(_validate_figures, designer.url, body).result()
        finally:
            designer.stop()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out


if __name__ == "__main__":
    for key, value in bench_web().items():
        print(f"{key}: {value:.2f}")
