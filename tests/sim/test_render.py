"""``render``'s camera (designer/sim/render.py) with MuJoCo's own off-screen renderer, as the
command renders (OSMesa when there is no display): the ball stays in the picture."""

from __future__ import annotations

import numpy as np
import pytest

from designer.kick.io import load_kick
from designer.robot.platform import load_robot
from designer.sim.render import RenderError, _ensure_gl, cameras
from designer.sim.run import SimOptions, simulate
from designer.sim.world import scene_for

from ..conftest import KICKS

SIZE = (320, 240)
"""Width, height (px) of the test's renders."""

EDGE = 0.04
"""The ball's centre lies at least this share of the picture inside its edges."""


def gl_or_skip() -> None:
    try:
        _ensure_gl()
    except RenderError as exc:
        pytest.skip(str(exc))


def image_point(camera: object, aspect: float, point: np.ndarray) -> tuple[float, float] | None:
    """Where ``point`` (m, world) falls in the picture drawn from MuJoCo's OpenGL camera
    ``camera`` (mjvGLCamera: the two eyes averaged, as the mono renderer draws): (u, v) from
    the top left corner, 0…1 inside, or None behind the camera. A frustum of zero width is
    widened to the viewport's ``aspect`` (width / height), as ``mjr_render`` does."""
    pos = np.asarray(camera.pos)  # type: ignore[attr-defined]
    forward = np.asarray(camera.forward)  # type: ignore[attr-defined]
    up = np.asarray(camera.up)  # type: ignore[attr-defined]
    right = np.cross(forward, up)
    v = np.asarray(point, dtype=float) - pos
    depth = float(v @ forward)
    if depth <= 0:
        return None
    near = camera.frustum_near  # type: ignore[attr-defined]
    bottom, top = camera.frustum_bottom, camera.frustum_top  # type: ignore[attr-defined]
    half = camera.frustum_width or 0.5 * aspect * (top - bottom)  # type: ignore[attr-defined]
    centre = camera.frustum_center  # type: ignore[attr-defined]
    x, y = float(v @ right) * near / depth, float(v @ up) * near / depth
    return (x - (centre - half)) / (2 * half), (top - y) / (top - bottom)


@pytest.mark.parametrize(
    "robot_id,name",
    [("darwin_op", "front_right"), ("op3", "front_right"), ("darwin_op", "side_right")],
)
def test_the_render_camera_keeps_the_ball_in_every_frame(robot_id: str, name: str) -> None:
    import mujoco

    gl_or_skip()
    kick = load_kick(KICKS / robot_id / f"{name}.json")
    robot = load_robot(robot_id)
    recording = simulate(kick, robot, SimOptions(record=True)).recording
    assert recording is not None
    scene = scene_for(robot)
    model = scene.model
    data = mujoco.MjData(model)
    width, height = SIZE
    renderer = mujoco.Renderer(model, height=height, width=width)
    seg = mujoco.Renderer(model, height=height, width=width)
    seg.enable_segmentation_rendering()
    a = recording.arrays
    ball = a["ball"]
    assert np.linalg.norm(ball[-1, :2] - ball[0, :2]) > 0.3  # the ball goes somewhere
    seen: list[tuple[float, float]] = []
    try:
        frames = list(cameras(scene, recording))
        assert len(frames) == int(a["t"][-1] * 30) + 1
        for n, (i, camera) in enumerate(frames):
            data.qpos[:] = a["qpos"][i]
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=camera)
            eye = mujoco.mjv_averageCamera(renderer.scene.camera[0], renderer.scene.camera[1])
            uv = image_point(eye, width / height, ball[i])
            t = float(a["t"][i])
            assert uv is not None, f"t = {t:.2f} s: the ball is behind the camera"
            assert EDGE < uv[0] < 1 - EDGE and EDGE < uv[1] < 1 - EDGE, f"t = {t:.2f} s: {uv}"
            seen.append(uv)
            if n % 30 == 0 or n == len(frames) - 1:  # the projection is the picture's
                seg.update_scene(data, camera=camera)
                ids = seg.render()[..., 0]
                ys, xs = np.nonzero(ids == scene.index.ball_geom)
                assert len(xs), f"t = {t:.2f} s: no ball pixel drawn"
                assert (xs.mean() + 0.5) / width == pytest.approx(uv[0], abs=0.02)
                assert (ys.mean() + 0.5) / height == pytest.approx(uv[1], abs=0.02)
    finally:
        renderer.close()
        seg.close()
