"""The centroidal momentum vectorised over the samples against pinocchio's, one sample at a time."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from designer.errors import PlatformError
from designer.motion.centroidal import body_tree, build_body_tree, interval_momentum
from designer.motion.legs_model import legs_model
from designer.robot.platform import Robot


def _motion(model: pin.Model, turning: bool) -> tuple[np.ndarray, np.ndarray]:
    """Times (n,) s and configurations (n, nq) of a smooth motion of every joint (±0.5 rad) and
    of the base (±5 cm; turning about all three axes by up to 0.5 rad when ``turning``)."""
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 1.0, 101)
    amplitude, frequency = rng.uniform(-0.5, 0.5, model.nv), rng.uniform(0.5, 2.0, model.nv)
    amplitude[:3] *= 0.1
    if not turning:
        amplitude[3:6] = 0.0
    u = amplitude * np.sin(2 * np.pi * frequency * t[:, None])
    q0 = pin.neutral(model)
    return t, np.array([pin.integrate(model, q0, ui) for ui in u])


def _pinocchio(model: pin.Model, t: np.ndarray, Q: np.ndarray) -> np.ndarray:
    data = model.createData()
    return np.array(
        [
            pin.computeCentroidalMomentum(
                model, data, pin.interpolate(model, a, b, 0.5), pin.difference(model, a, b) / h
            ).vector
            for a, b, h in zip(Q[:-1], Q[1:], np.diff(t), strict=True)
        ]
    )


@pytest.mark.parametrize("turning", [False, True], ids=["base_upright", "base_turning"])
def test_a_random_humanoids_momentum_is_pinocchios(turning: bool) -> None:
    """pinocchio's random humanoid (every joint placement rotated: the general rotation path):
    the same momentum at every midpoint, to rounding with the base's orientation fixed, and
    within 1e-4 of its scale with the base turning at up to 3 rad/s (the base's interval motion:
    the chord and the geodesic here, pinocchio's screw)."""
    model = pin.buildSampleModelHumanoidRandom(True)
    t, Q = _motion(model, turning)
    ours = interval_momentum(build_body_tree("sample", model), t, Q)
    theirs = _pinocchio(model, t, Q)
    scale = np.abs(theirs).max(axis=0)
    assert scale.min() > 1e-3  # every component moves
    assert (np.abs(ours - theirs).max(axis=0) / scale).max() < (1e-4 if turning else 1e-10)


@pytest.mark.parametrize("legs", [False, True], ids=["full_model", "legs_model"])
def test_every_robots_momentum_is_pinocchios(robot: Robot, legs: bool) -> None:
    """Every platform's model and its legs-only model (NAO's hip joints on unaligned axes),
    the base upright: pinocchio's momentum at every midpoint to rounding."""
    model = legs_model(robot).model if legs else robot.pin_model
    t, Q = _motion(model, turning=False)
    theirs = _pinocchio(model, t, Q)
    ours = interval_momentum(body_tree(robot, legs), t, Q)
    assert np.abs(ours - theirs).max() < 1e-10 * np.abs(theirs).max()


def test_a_prismatic_joint_is_refused() -> None:
    model = pin.Model()
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root")
    model.addJoint(root, pin.JointModelPX(), pin.SE3.Identity(), "slide")
    with pytest.raises(PlatformError, match="joint slide is a JointModelPX"):
        build_body_tree("slider", model)
