"""The Plots tab's COM/ZMP plots (server.editor.panels.plots) on a real viser server, no
browser: a stationary kick draws the multibody ZMP that Check judges once it is validated;
the other kick types do not."""

from __future__ import annotations

import threading
from typing import Any, cast

import numpy as np
import pytest
import viser

from designer.robot.servo_line import joint_speed_limits
from designer.validate.report import validate_kick
from designer.validate.trajectory_checks import joint_speeds
from server.editor.compared import Compared
from server.editor.panels.plots import COMPARED_COLOR, Plots
from server.editor.session import EditorSession
from server.store import KickStore


class Host:
    """What the panel uses of an editor tab (its part of :class:`server.editor.contract.TabApi`):
    a real viser server's GUI, the session, no simulation shown and no kick compared."""

    def __init__(self, server: viser.ViserServer, session: EditorSession) -> None:
        self.client = server
        self.session = session
        self.lock = threading.RLock()
        self.sim_outcome = None
        self.compared: Any = None

    def sim_visible(self) -> bool:
        return False

    def guard(self, fn: Any) -> Any:
        return fn


def _labels(handle: Any) -> list[str]:
    return [s["label"] for s in handle.series]


def test_a_stationary_kick_plots_the_multibody_zmp_check_judged(
    viser_server: viser.ViserServer, kick_store: KickStore
) -> None:
    session = EditorSession.open(kick_store, "darwin_op", "front_right")
    plots = Plots(cast(Any, Host(viser_server, session)))
    session.set_field(3, "duration", 0.2)  # a fresh edit: not validated yet
    plots.update()
    for axis, handle in (("x", plots.h.x), ("y", plots.h.y)):
        labels = _labels(handle)
        assert labels[2:4] == [f"COM {axis}", f"ZMP {axis}"]
        assert f"multibody ZMP {axis}" in labels
    k = _labels(plots.h.x).index("multibody ZMP x")
    cart = np.asarray(plots.h.x.data[3])
    np.testing.assert_array_equal(np.asarray(plots.h.x.data[k]), cart)  # until validated
    report = session.preview(validate=True).report
    assert report is not None and report.zmp is not None
    plots.validated()  # what Check calls once it has validated
    for a, handle in enumerate((plots.h.x, plots.h.y)):
        np.testing.assert_allclose(np.asarray(handle.data[k]), report.zmp[:, a], atol=1e-12)
    # the strike's swing leg: the two models part by millimetres or more
    assert np.abs(np.asarray(plots.h.x.data[k]) - cart).max() > 1e-3


def test_walk_and_preview_kicks_plot_no_multibody_zmp(
    viser_server: viser.ViserServer, kick_store: KickStore
) -> None:
    for name in ("walk_front_right", "preview_front_right"):
        session = EditorSession.open(kick_store, "darwin_op", name)
        plots = Plots(cast(Any, Host(viser_server, session)))
        session.preview(validate=True)
        plots.update()
        assert "multibody ZMP x" not in _labels(plots.h.x), name


def test_a_kick_compared_is_plotted_in_its_colour_at_the_plots_times(
    viser_server: viser.ViserServer, kick_store: KickStore
) -> None:
    """*Compare with* (issue 23, item 5): the compared kick's COM, ZMP and kick-leg joints, at
    the edited kick's times (its last sample held after its end)."""
    session = EditorSession.open(kick_store, "darwin_op", "front_right")
    session.set_field(0, "duration", 1.0)  # longer than the compared kick
    host = Host(viser_server, session)
    other = EditorSession.open(kick_store, "darwin_op", "side_right").preview(validate=False)
    host.compared = Compared(
        "side_right", other.kick, other.traj, validate_kick(other.kick, session.robot)
    )
    plots = Plots(cast(Any, host))
    plots.update()
    labels = _labels(plots.h.x)
    k = labels.index("compared COM x")
    assert plots.h.x.series[k]["stroke"] == COMPARED_COLOR
    t = np.asarray(plots.h.x.data[0])
    drawn = np.asarray(plots.h.x.data[k])
    c = other.traj
    inside = t <= c.t[-1]
    np.testing.assert_allclose(drawn[inside], np.interp(t[inside], c.t, c.com[:, 0]), atol=1e-9)
    assert (drawn[~inside] == c.com[-1, 0]).all() and (~inside).any()
    joints = _labels(plots.h.joints)
    assert "compared r_knee" in joints and len(plots.h.joints.data) == len(joints)
    assert len(plots.h.ranges.data) == len(_labels(plots.h.ranges))


def test_an_edit_validated_next_sends_its_com_zmp_plots_once(
    viser_server: viser.ViserServer, kick_store: KickStore
) -> None:
    """An edit the tab validates next (``refresh(validation_follows=True)``) redraws the joint
    plots only; validation draws the COM/ZMP plots, with the multibody ZMP, once: a second
    ``validated`` of the same report sends nothing."""
    session = EditorSession.open(kick_store, "darwin_op", "front_right")
    plots = Plots(cast(Any, Host(viser_server, session)))
    plots.update()
    before_x, before_joints = plots.h.x.data, plots.h.joints.data
    session.set_field(3, "duration", 0.2)
    plots.update(com=False)
    assert plots.h.x.data is before_x  # the COM/ZMP plots not sent with the preview
    assert plots.h.joints.data is not before_joints
    report = session.preview(validate=True).report
    assert report is not None and report.zmp is not None
    plots.validated()
    drawn = plots.h.x.data
    assert drawn is not before_x
    k = _labels(plots.h.x).index("multibody ZMP x")
    np.testing.assert_allclose(np.asarray(drawn[k]), report.zmp[:, 0], atol=1e-12)
    assert len(drawn[0]) == len(session.preview(validate=False).traj.t)
    plots.validated()
    assert plots.h.x.data is drawn  # already carries this report's ZMP


def test_the_joint_picker_shows_every_joint_its_range_and_its_speed(
    viser_server: viser.ViserServer, kick_store: KickStore
) -> None:
    """*Joints* (issue 23, item 2): the kick leg by default; the support leg, the arms and head
    or one joint (its angle with its limit lines, degrees) on demand; the speed plot is the
    speed Check judges as a share of the servo's no-load speed, with the 100 % line."""
    session = EditorSession.open(kick_store, "darwin_op", "front_right")
    robot = session.robot
    plots = Plots(cast(Any, Host(viser_server, session)))
    plots.update()
    leg = list(robot.spec.legs.right)
    assert _labels(plots.h.joints)[2:] == leg
    assert _labels(plots.h.speeds)[2:] == [*leg, "no-load speed"]
    traj = session.preview(validate=False).traj
    knee = robot.joint_names.index("r_knee")
    expected = 100 * joint_speeds(robot, traj)[:, knee] / joint_speed_limits(robot)[knee]
    np.testing.assert_allclose(np.asarray(plots.h.speeds.data[2 + 3]), expected, atol=1e-9)
    assert expected.max() > 10.0  # the kick leg moves
    plots.pick("arms and head")
    assert _labels(plots.h.joints)[2:] == list(robot.free_joints)
    plots.pick("support leg")
    assert _labels(plots.h.ranges)[2:] == [*robot.spec.legs.left, "lower limit", "upper limit"]
    session.set_field(1, "joint_targets.l_el", -90.0)
    plots.pick("l_el")
    assert _labels(plots.h.joints)[2:] == ["l_el", "lower limit", "upper limit"]
    data = [np.asarray(d) for d in plots.h.joints.data]
    assert data[2].min() == pytest.approx(-90.0, abs=0.5)  # the target reached
    assert (data[3] == -160.0).all() and (data[4] == 0.0).all()  # its limits, degrees
    assert np.asarray(plots.h.speeds.data[2]).max() > 10.0  # the arm moves
