"""The stationary kick controller, without a simulator: playback, feedback signs, no MuJoCo."""

from __future__ import annotations

import ast
import subprocess
import sys

import numpy as np
import pytest

from designer.controllers.compensation import holding_torques
from designer.controllers.sensitivity import support_labels
from designer.controllers.stationary import StationaryKickController, prepare
from designer.feedback.stabilizer import Channel
from designer.feedback.tilt import TiltEstimator
from designer.kick.io import load_kick
from designer.robot.platform import GainSpec, load_robot

from ..conftest import ROOT
from ..test_architecture import import_graph

KICK = ROOT / "kicks" / "darwin_op" / "front_right.json"
G = 9.81


class _S:
    def __init__(self, gyro=(0.0, 0.0, 0.0), accel=(0.0, 0.0, G)) -> None:
        self.gyro = np.array(gyro, dtype=float)
        self.accel = np.array(accel, dtype=float)


def _level(pitch: float) -> _S:
    """Accelerometer at rest with the IMU pitched by ``pitch`` rad."""
    return _S(accel=(-G * np.sin(pitch), 0.0, G * np.cos(pitch)))


@pytest.fixture(scope="module")
def setup():
    robot = load_robot("darwin_op")
    kick = load_kick(KICK)
    return robot, kick, prepare(robot, kick), prepare(robot, kick, compensate=False)


def _reached(graph: dict[str, set[str]], start: str) -> set[str]:
    """The modules that importing the package ``start`` and its modules loads, at any depth."""
    todo = [m for m in graph if m == start or m.startswith(start + ".")]
    seen: set[str] = set()
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo.extend(graph[m])
    return seen


def _imports_mujoco(module: str) -> bool:
    """``module``'s source imports MuJoCo (anywhere in it)."""
    path = ROOT.joinpath(*module.split(".")).with_suffix(".py")
    if not path.exists():
        path = ROOT.joinpath(*module.split("."), "__init__.py")
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        names = [a.name for a in node.names] if isinstance(node, ast.Import) else []
        if isinstance(node, ast.ImportFrom) and not node.level:
            names = [node.module or ""]
        if any(n.split(".")[0] == "mujoco" for n in names):
            return True
    return False


MODEL_LOADERS = {
    "designer.frames",
    "designer.robot.ik",
    "designer.robot.platform",
    "designer.validate.trajectory_checks",
}
"""The modules a controller reaches that use MuJoCo, as a library only: the robot model parsed
from ``model.xml``, its kinematics, a rotation conversion, a trajectory's collision check."""


def test_no_mujoco_inside_the_controllers() -> None:
    """Transitively (:func:`tests.test_architecture.import_graph`, function-local imports too):
    nothing the controllers import, at any depth, is the simulator (``designer.sim``), none of
    their own modules imports MuJoCo, and MuJoCo is reached only through the robot model's."""
    reached = _reached(import_graph(ROOT, "designer"), "designer.controllers")
    assert {"designer.controllers.stationary", "designer.walk.controller"} <= reached
    assert sorted(m for m in reached if m.startswith("designer.sim")) == []
    mujoco_users = {m for m in reached if _imports_mujoco(m)}
    assert sorted(m for m in mujoco_users if m.startswith("designer.controllers")) == []
    assert mujoco_users <= MODEL_LOADERS, sorted(mujoco_users - MODEL_LOADERS)


def test_the_controllers_load_no_simulator() -> None:
    """At run time, in a fresh interpreter: importing every controller loads no module of
    ``designer.sim``."""
    names = sorted(
        m for m in import_graph(ROOT, "designer") if m.startswith("designer.controllers.")
    )
    code = (
        "import importlib, sys\n"
        f"for m in {names!r}: importlib.import_module(m)\n"
        "print(sorted(m for m in sys.modules if m.startswith('designer.sim')))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    assert out.stdout.strip() == "[]"


def test_open_loop_plays_the_trajectory_then_holds(setup) -> None:
    robot, _, _, plain = setup
    c = StationaryKickController(robot, stabilize=False)
    c.reset(plain)
    n = len(plain.trajectory.t)
    out = np.array([c.step(_level(plain.plan_pitch[0])) for _ in range(n + 3)])
    assert np.allclose(out[:n], plain.trajectory.q)
    assert np.allclose(out[n:], plain.trajectory.q[-1])
    assert c.done and c.duration == pytest.approx(plain.trajectory.t[-1])


def test_sag_compensation_pushes_the_support_knee_straighter(setup) -> None:
    robot, kick, plan, plain = setup
    supports = support_labels(kick, plan.trajectory)
    k = supports.index("left")  # first single-support sample
    knee = robot.leg_index["left"][3]
    assert plan.targets[k, knee] < plain.trajectory.q[k, knee] - np.radians(2)
    # the holding torques carry the robot's weight: the knee works against gravity
    tau = holding_torques(robot, plan.trajectory, supports)
    assert tau[k, knee] < -0.5


def _first_tick(spec: GainSpec | None, signal: float) -> float:
    """A channel's output (rad) on its first tick at ``signal`` (rad/s), from rest."""
    assert spec is not None
    x = min(max(abs(spec.gain * signal) - spec.deadband, 0.0), np.radians(spec.max_deg))
    return spec.alpha * x


def test_gyro_feedback_signs_and_switch(setup) -> None:
    robot, _, plan, _ = setup
    k_single = int(np.flatnonzero(plan.mode == 1)[0])  # left support
    ankle = robot.leg_index["left"][4]
    ankle_roll = robot.leg_index["left"][5]
    kick_ankle = robot.leg_index["right"][4]

    def targets(stabilize: bool, gyro) -> np.ndarray:
        c = StationaryKickController(robot, stabilize=stabilize)
        c.reset(plan)
        for _ in range(k_single):
            c.step(_level(plan.plan_pitch[0]))
        return c.step(_S(gyro=gyro, accel=_level(plan.plan_pitch[k_single]).accel))

    quiet = targets(True, (0.0, 0.0, 0.0))
    assert np.allclose(quiet, plan.targets[k_single], atol=1e-3)
    forward = targets(True, (0.0, 1.0, 0.0))  # pitching forward at 1 rad/s
    # support ankle pushes the body back (darwin_op: 0.6 x 0.0312 rad at 1 rad/s)
    st = robot.spec.stabilizer
    assert forward[ankle] - quiet[ankle] == pytest.approx(_first_tick(st.ankle, 1.0), rel=0.05)
    assert forward[kick_ankle] == pytest.approx(quiet[kick_ankle], abs=1e-3)
    right = targets(True, (1.0, 0.0, 0.0))  # rolling right
    assert right[ankle_roll] - quiet[ankle_roll] == pytest.approx(
        _first_tick(st.ankle_roll, 1.0), rel=0.05
    )
    off = targets(False, (1.0, 1.0, 0.0))
    assert np.allclose(off, plan.targets[k_single])


def test_swing_leg_abducts_only_toward_the_support_foots_outer_edge(setup) -> None:
    """The swing channel (darwin_op: 0.8 rad per rad/s of θ̇ + ω·θ_err less 0.48 rad, alpha 0.9,
    so 0.29 rad at 1 rad/s): on the left
    foot, rolling left (ω_x < 0, over the outer edge) swings the right leg out (its hip roll
    more negative); rolling right, toward the swing leg, leaves it alone; the support leg's
    hip roll takes no part in it."""
    robot, _, plan, _ = setup
    k_single = int(np.flatnonzero(plan.mode == 1)[0])  # left support
    swing_hip = robot.leg_index["right"][1]

    def targets(gyro) -> np.ndarray:
        c = StationaryKickController(robot)
        c.reset(plan)
        for _ in range(k_single):
            c.step(_level(plan.plan_pitch[0]))
        return c.step(_S(gyro=gyro, accel=_level(plan.plan_pitch[k_single]).accel))

    quiet = targets((0.0, 0.0, 0.0))
    left = targets((-1.0, 0.0, 0.0))
    # at least the gyro's part, 0.9 * (0.8 - 0.48) rad (the tilt error adds ω·θ_err to it)
    outward = _first_tick(robot.spec.stabilizer.swing_hip_roll, 1.0)
    assert outward > 0.2
    assert left[swing_hip] < quiet[swing_hip] - 0.95 * outward
    right = targets((1.0, 0.0, 0.0))
    assert right[swing_hip] == pytest.approx(quiet[swing_hip], abs=1e-6)
    double = StationaryKickController(robot)
    double.reset(plan)
    out = double.step(_S(gyro=(-1.0, 0.0, 0.0), accel=_level(plan.plan_pitch[0]).accel))
    # in double support both hips take the support legs' hip roll channel only
    d_right = out[swing_hip] - plan.targets[0, swing_hip]
    d_left = out[robot.leg_index["left"][1]] - plan.targets[0, robot.leg_index["left"][1]]
    assert plan.mode[0] == 0 and d_right == pytest.approx(d_left) and abs(d_right) < 0.1


def test_channel_gain_deadband_limit_and_filter() -> None:
    ch = Channel(GainSpec(alpha=0.5, gain=2.0, deadband=0.1, max_deg=40.0))
    assert ch.update(0.01) == 0.0  # inside the deadband
    ch.reset()
    assert ch.update(0.3) == pytest.approx(0.5 * (0.6 - 0.1))
    ch.reset()
    for _ in range(50):
        ch.update(100.0)
    assert ch.value == pytest.approx(np.radians(40.0))


def test_tilt_estimator_follows_gravity_and_gyro() -> None:
    est = TiltEstimator(0.01, 0.5)
    pitch = np.radians(12.0)
    for _ in range(5):
        est.update(np.zeros(3), _level(pitch).accel)
    assert est.pitch == pytest.approx(pitch, abs=1e-6)
    est.update(np.array([0.0, 1.0, 0.0]), _level(pitch).accel)  # gyro leads before gravity
    assert est.pitch > pitch + 0.005


def test_controller_step_is_cheap_enough_to_run_anywhere(setup) -> None:
    robot, _, plan, _ = setup
    c = StationaryKickController(robot)
    c.reset(plan)
    out = c.step(_S(gyro=(0.1, -0.2, 0.0)))
    assert out.shape == (len(robot.joint_names),) and np.all(np.isfinite(out))
