"""The legs-only pinocchio model and each thread's pinocchio data."""

from __future__ import annotations

import threading

import numpy as np

from designer.motion.legs_model import legs_configurations, legs_model, thread_data
from designer.robot.platform import Robot


def test_scratch_data_is_kept_per_thread_and_robot(darwin: Robot) -> None:
    """The pinocchio data behind center_of_mass and multibody_zmp is made once per robot in
    each thread, never shared between threads."""
    model = darwin.pin_model
    here = thread_data(darwin, model, "full")
    assert thread_data(darwin, model, "full") is here
    other: list[object] = []
    worker = threading.Thread(target=lambda: other.append(thread_data(darwin, model, "full")))
    worker.start()
    worker.join()
    assert other[0] is not here


def test_legs_configurations_take_the_leg_columns(robot: Robot) -> None:
    """A configuration of the full model on the legs model: the free flyer and the leg joints'
    angles, in the legs model's order; None once a locked joint leaves its stance angle."""
    legs = legs_model(robot)
    rng = np.random.default_rng(3)
    q = np.repeat(robot.q_stance[None], 4, axis=0)
    cols = np.concatenate([robot.leg_index["left"], robot.leg_index["right"]])
    q[:, cols] = rng.uniform(robot.lower[cols], robot.upper[cols], size=(4, len(cols)))
    base = np.tile([0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 1.0], (4, 1))
    Q = robot.pin_configuration(base, q)
    got = legs_configurations(robot, Q)
    assert got is not None
    np.testing.assert_array_equal(got[:, :7], base)
    np.testing.assert_array_equal(got[:, 7:], q[:, legs.joints])
    q[2, legs.others[-1]] += 1e-9
    assert legs_configurations(robot, robot.pin_configuration(base, q)) is None
