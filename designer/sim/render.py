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


FOLLOW_SPAN_LEGS = 8.0
"""The camera keeps robot and ball in view while they are at most this many leg lengths apart;
beyond, it follows the ball (and the robot leaves the picture)."""

VIEW_MARGIN = 0.7
"""The share of the vertical half field of view that the followed points may fill."""

CAMERA_AZIMUTH_DEG = -125.0
CAMERA_ELEVATION_DEG = -20.0


def follow_camera(
    robot_xy: np.ndarray, ball: np.ndarray, leg_length: float, fovy_deg: float
) -> tuple[np.ndarray, float]:
    """The free camera's look-at point (m, world frame) and distance (m) that keep the ball
    (centre ``ball``, m) in view with the robot (its torso's ground point ``robot_xy``, m), or,
    once they are more than :data:`FOLLOW_SPAN_LEGS` leg lengths apart, the ball and the point
    that far back towards the robot. The two points sit within :data:`VIEW_MARGIN` of the half
    field of view (``fovy_deg``, MuJoCo's ``vis.global.fovy``) seen from any azimuth, and never
    closer than the robot's framing at the start (1.1 × ``leg_length`` / 0.22 m)."""
    scale = leg_length / 0.22
    b = np.asarray(ball, dtype=float)[:2]
    back = np.asarray(robot_xy, dtype=float)[:2] - b
    span = FOLLOW_SPAN_LEGS * leg_length
    gap = float(np.linalg.norm(back))
    if gap > span:
        back *= span / gap
    centre = b + back / 2
    half = float(np.linalg.norm(back)) / 2
    # a point ``half`` from the look-at point is seen at most asin(half / distance) off-axis
    reach = half / math.sin(VIEW_MARGIN * math.radians(fovy_deg) / 2)
    distance = max(1.1 * scale, reach)
    return np.array([centre[0], centre[1], 0.12 * scale]), distance


def cameras(
    scene: Scene, recording: Recording, fps: float = DEFAULT_FPS
) -> Iterator[tuple[int, mujoco.MjvCamera]]:
    """For each video frame at ``fps``: the recording's tick index and the free camera that
    films it (:func:`follow_camera`: robot and ball, then the ball)."""
    a = recording.arrays
    robot = scene.robot
    fovy = float(scene.model.vis.global_.fovy)
    for i in frame_times(a["t"], fps):
        camera = mujoco.MjvCamera()
        camera.azimuth = CAMERA_AZIMUTH_DEG
        camera.elevation = CAMERA_ELEVATION_DEG
        robot_xy = a["qpos"][i, :2]  # the robot's free joint (its root body) comes first
        lookat, distance = follow_camera(robot_xy, a["ball"][i], robot.leg_length, fovy)
        camera.lookat[:] = lookat
        camera.distance = distance
        yield int(i), camera


def frames(
    scene: Scene,
    recording: Recording,
    size: tuple[int, int] = DEFAULT_SIZE,
    fps: float = DEFAULT_FPS,
) -> Iterator[np.ndarray]:
    """RGB frames (h, w, 3) uint8 of ``recording``, the camera following robot and ball
    (:func:`cameras`)."""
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
    try:
        for i, camera in cameras(scene, recording, fps):
            data.qpos[:] = a["qpos"][i]
            mujoco.mj_forward(model, data)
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
