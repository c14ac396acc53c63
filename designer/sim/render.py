"""Off-screen pictures of a simulated kick: MP4 or GIF with MuJoCo's renderer.

Headless machines need an off-screen OpenGL: Debian's ``libosmesa6`` (software, works
everywhere) with ``MUJOCO_GL=osmesa``, or ``MUJOCO_GL=egl`` with a GPU driver. When
``MUJOCO_GL`` is unset and there is no display, OSMesa is used. Video files need the ``video``
extra (imageio, imageio-ffmpeg).
"""

from __future__ import annotations

import math
import os
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import mujoco
import numpy as np

from ..errors import CancelledError, KickDesignerError
from .record import Recording
from .world import Scene

DEFAULT_SIZE = (640, 480)
DEFAULT_FPS = 30


class RenderError(KickDesignerError):
    """Rendering is not possible here (no OpenGL, no video writer, bad output name)."""


def _ensure_gl() -> None:
    """Pick OSMesa when no backend was chosen and there is no display."""
    if (
        os.environ.get("MUJOCO_GL")
        or os.environ.get("DISPLAY")
        or os.environ.get("WAYLAND_DISPLAY")
    ):
        return
    from mujoco.rendering.classic import gl_context

    try:
        from mujoco.osmesa import GLContext
    except Exception as exc:
        raise RenderError(
            f"no off-screen OpenGL: install Debian's libosmesa6 (apt-get install libosmesa6)"
            f" or set MUJOCO_GL=egl ({exc})"
        ) from None
    gl_context.GLContext = GLContext


def frame_times(t: np.ndarray, fps: float) -> np.ndarray:
    """Indices into the recording's ticks ``t`` (s) nearest to each video frame at ``fps``."""
    n = math.floor(t[-1] * fps) + 1
    want = np.arange(n) / fps
    return np.clip(np.searchsorted(t, want), 0, len(t) - 1)


def frames(
    scene: Scene,
    recording: Recording,
    size: tuple[int, int] = DEFAULT_SIZE,
    fps: float = DEFAULT_FPS,
) -> Iterator[np.ndarray]:
    """RGB frames (h, w, 3) uint8 of ``recording``, a camera following robot and ball."""
    _ensure_gl()
    model = scene.model
    data = mujoco.MjData(model)
    width, height = size
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    try:
        renderer = mujoco.Renderer(model, height=height, width=width)
    except Exception as exc:
        raise RenderError(f"cannot open an off-screen OpenGL context: {exc}") from None
    a = recording.arrays
    scale = scene.robot.leg_length / 0.22
    camera = mujoco.MjvCamera()
    camera.azimuth = -125.0
    camera.elevation = -20.0
    camera.distance = 1.1 * scale
    try:
        for i in frame_times(a["t"], fps):
            data.qpos[:] = a["qpos"][i]
            mujoco.mj_forward(model, data)
            ball_x = float(a["ball"][i, 0])
            camera.lookat[:] = (0.5 * min(ball_x, 4.0), 0.0, 0.12 * scale)
            camera.distance = (1.1 + 0.35 * max(0.0, ball_x)) * scale
            renderer.update_scene(data, camera=camera)
            yield renderer.render().copy()
    finally:
        renderer.close()


def write_video(
    path: str | os.PathLike[str],
    scene: Scene,
    recording: Recording,
    size: tuple[int, int] = DEFAULT_SIZE,
    fps: float = DEFAULT_FPS,
    progress: Callable[[int], object] | None = None,
    cancel: threading.Event | None = None,
) -> int:
    """Write ``recording`` to ``path`` (.mp4 or .gif); returns the number of frames.
    ``progress(1)`` is called after each frame; once ``cancel`` is set no further frame is
    drawn and :class:`designer.errors.CancelledError` is raised (the file left unfinished)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise RenderError(f"{path}: the output must end in .mp4 or .gif")
    try:
        import imageio.v2 as imageio
    except ImportError:
        raise RenderError(
            "writing video needs the 'video' extra: pip install imageio imageio-ffmpeg"
        ) from None
    if suffix == ".gif":
        writer = imageio.get_writer(path, mode="I", duration=1.0 / fps, loop=0)
    else:
        try:
            writer = imageio.get_writer(
                path, fps=fps, codec="libx264", quality=7, macro_block_size=8
            )
        except (ImportError, ValueError, RuntimeError) as exc:
            raise RenderError(f"no MP4 writer: install imageio-ffmpeg ({exc})") from None
    count = 0
    try:
        for frame in frames(scene, recording, size, fps):
            if cancel is not None and cancel.is_set():
                raise CancelledError(f"video cancelled after {count} frame(s)")
            writer.append_data(frame)
            count += 1
            if progress is not None:
                progress(1)
    finally:
        writer.close()
    return count
