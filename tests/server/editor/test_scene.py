"""The tab's robot view (server.editor.scene) on a real viser server, no browser: the robot's
meshes are sent to mjviser only when a robot moved, and scene nodes are set where they differ."""

from __future__ import annotations

from typing import Any

import numpy as np
import viser

from designer.kick.io import load_kick
from designer.motion.trajectory import generate
from designer.robot.platform import Robot
from server.editor.scene import RobotView, place

from ...conftest import ROOT


def _view(server: viser.ViserServer, robot: Robot) -> tuple[RobotView, list[int]]:
    """A view of ``robot`` and the number of scene updates mjviser has been asked for (its
    ``update_from_arrays`` counted on the way through)."""
    view = RobotView(server, robot, lambda *_: None)
    assert view.mj is not None
    calls = [0]
    update = view.mj.update_from_arrays

    def counted(*args: Any, **kwargs: Any) -> None:
        calls[0] += 1
        update(*args, **kwargs)

    view.mj.update_from_arrays = counted  # type: ignore[method-assign]
    return view, calls


def test_the_robot_is_sent_again_only_when_it_moved(
    viser_server: viser.ViserServer, darwin: Robot
) -> None:
    kick = load_kick(ROOT / "kicks" / "darwin_op" / "front_right.json")
    traj = generate(kick, darwin)
    view, calls = _view(viser_server, darwin)
    view.show_qpos(view.qpos_at(traj, 0))
    assert calls[0] == 1
    view.show_qpos(view.qpos_at(traj, 0))  # the same pose: nothing to send
    assert calls[0] == 1
    strike = int(np.argmax(np.linalg.norm(traj.q - traj.q[0], axis=1)))
    view.show_qpos(view.qpos_at(traj, strike))
    assert calls[0] == 2
    view.show_sim(view.qpos_at(traj, 0), None)  # the simulated robot appears beside it
    view.show_qpos(view.qpos_at(traj, strike))
    assert calls[0] == 3


def test_place_sets_what_differs(viser_server: viser.ViserServer) -> None:
    node = viser_server.scene.add_icosphere("/m", radius=0.01, position=(0.0, 0.0, 0.0))
    place(node, (0.1, 0.2, 0.3))
    np.testing.assert_array_equal(node.position, [0.1, 0.2, 0.3])
    wxyz = np.array([np.cos(0.25), 0.0, 0.0, np.sin(0.25)])
    place(node, (0.1, 0.2, 0.3), wxyz)
    np.testing.assert_array_equal(node.position, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(node.wxyz, wxyz)
