"""Chromium: the OP3 and the DARwIn-OP drawn with their meshes, the *Collision shapes* toggle
showing their primitives.

Uses the real mesh sets when found (``KICK_DESIGNER_MESHES`` or ``shared/meshes``), else small
sets of cubes made here (the files are not shipped): the drawing and the toggle are the same code
either way."""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from typing import Any

import pytest

from designer.robot.platform import load_robot
from server.editor.meshes import (
    ENV_VAR,
    MANIFEST,
    MESH_GROUP,
    PRIMITIVE_GROUP,
    find_mesh_set,
    read_primitive_bodies,
)
from server.editor.player import COLLISION_LABEL

from ...conftest import KICKS, wait_for
from .test_browser import PAGE_WAIT_MS, browser, open_path, page  # noqa: F401  (fixtures)
from .test_browser import pytestmark as pytestmark
from .test_meshes import WITH_MESHES, write_small_set


@pytest.fixture(scope="module")
def designer(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    from server.app import start

    root = tmp_path_factory.mktemp("browser_meshes")
    shutil.copytree(KICKS, root / "kicks")
    old = os.environ.get(ENV_VAR)
    missing = [r for r in WITH_MESHES if find_mesh_set(load_robot(r)) is None]
    for robot_id in missing:
        write_small_set(robot_id, root / "meshes")
    if missing:
        os.environ[ENV_VAR] = os.pathsep.join([str(root / "meshes"), *([old] if old else [])])
    d = start(host="127.0.0.1", port=0, viser_port=0, kicks_dir=root / "kicks", full_lighting=False)
    yield d
    d.stop()
    if old is None:
        os.environ.pop(ENV_VAR, None)
    else:
        os.environ[ENV_VAR] = old


def drawn_bodies(view: Any) -> set[str]:
    """Names of the bodies the mesh group's nodes are drawn on."""
    return {
        view.model.body(b).name
        for mg in view.mj._mesh_groups
        if mg.group_id == MESH_GROUP
        for b in mg.body_ids
    }


def shown_groups(view: Any) -> dict[int, bool]:
    """Per geom group drawn on moving bodies: whether any of its batched nodes is visible."""
    out: dict[int, bool] = {}
    for mg in view.mj._mesh_groups:
        out[mg.group_id] = out.get(mg.group_id, False) or bool(mg.handle.visible)
    return out


def posed_on_bodies(view: Any, group: int) -> bool:
    """Whether every visible node of ``group`` sits on its bodies' current poses (env 0: the
    preview robot; env 1 the simulated one, beside it or parked)."""
    import numpy as np

    with view.mj._update_lock:
        xpos = view.mj._last_body_xpos
        for mg in view.mj._mesh_groups:
            if mg.group_id != group or not mg.handle.visible:
                continue
            want = xpos[:, mg.body_ids, :].reshape(-1, 3)
            if not np.allclose(np.asarray(mg.handle.batched_positions), want, atol=1e-9):
                return False
    return True


def test_op3_meshes_and_the_collision_toggle(designer: Any, page: Any) -> None:  # noqa: F811
    tab = open_path(designer, page, "/kick/op3/front_right")
    page.get_by_text("op3 / front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    view = tab.view
    assert view.has_meshes
    # one batched node per distinct mesh, every manifest body carrying one; meshes shown
    meshes = find_mesh_set(tab.session.robot)
    assert meshes is not None
    mesh_nodes = [mg for mg in view.mj._mesh_groups if mg.group_id == MESH_GROUP]
    assert drawn_bodies(view) == {p.body for p in meshes.parts}
    assert shown_groups(view) == {MESH_GROUP: True, PRIMITIVE_GROUP: False}
    box = page.get_by_label(COLLISION_LABEL, exact=True)
    assert box.is_enabled() and not box.is_checked()
    # the toggle: the primitives (collision shapes) instead of the meshes, and back
    assert posed_on_bodies(view, MESH_GROUP)
    box.click()
    wait_for(lambda: shown_groups(view) == {MESH_GROUP: False, PRIMITIVE_GROUP: True}, "shapes")
    # the shapes shown sit on the robot's bodies (hidden nodes are not moved while hidden)
    with tab.lock:
        assert posed_on_bodies(view, PRIMITIVE_GROUP)
    # the meshes were sent once: the toggle only hides nodes, it makes none
    assert [mg.handle for mg in view.mj._mesh_groups if mg.group_id == MESH_GROUP] == [
        mg.handle for mg in mesh_nodes
    ]
    with tab.lock:
        tab.show_time(1.0)  # the robot moves while the meshes are hidden
    box.click()
    wait_for(lambda: shown_groups(view) == {MESH_GROUP: True, PRIMITIVE_GROUP: False}, "meshes")
    with tab.lock:
        assert posed_on_bodies(view, MESH_GROUP)
    # the DARwIn-OP: its meshes, and its lower arms (no mesh in its set) by their own shapes
    with tab.lock:
        tab.files.open_kick("darwin_op", "front_right")
    page.get_by_text("darwin_op / front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    wait_for(lambda: tab.view.has_meshes, "darwin_op's meshes")
    view = tab.view
    meshes = find_mesh_set(tab.session.robot)
    assert meshes is not None
    kept = set(read_primitive_bodies(tab.session.robot.folder / MANIFEST))
    assert kept and drawn_bodies(view) == {p.body for p in meshes.parts} | kept
    assert shown_groups(view) == {MESH_GROUP: True, PRIMITIVE_GROUP: False}
    assert posed_on_bodies(view, MESH_GROUP)
    wait_for(lambda: box.is_enabled() and not box.is_checked(), "the toggle enabled")
    # a robot without meshes (NAO: none may be shared): its primitives, the toggle greyed out
    with tab.lock:
        tab.files.open_kick("nao", "front_right")
    page.get_by_text("nao / front_right").first.wait_for(timeout=PAGE_WAIT_MS)
    view = tab.view
    assert not view.has_meshes
    assert shown_groups(view)[PRIMITIVE_GROUP]
    wait_for(lambda: box.is_disabled() and box.is_checked(), "the toggle greyed out")
