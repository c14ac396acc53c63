"""Sole clearance: the separating-axis gap between two soles and the shift that restores it."""

from __future__ import annotations

import numpy as np
import pytest

from designer import load_robot
from designer.walk.clearance import clearing_shift, placed, separations

SQUARE = np.array([[-0.05, -0.05], [0.05, -0.05], [0.05, 0.05], [-0.05, 0.05]])


def test_gap_of_parallel_squares_is_their_distance():
    moving = placed(SQUARE, (0.0, 0.13, 0.0))
    assert separations(SQUARE, moving)[0].max() == pytest.approx(0.03)
    overlapping = placed(SQUARE, (0.0, 0.08, 0.0))
    assert separations(SQUARE, overlapping)[0].max() == pytest.approx(-0.02)


def test_placed_turns_about_the_sole_origin():
    corner = placed(np.array([[0.1, 0.0]]), (1.0, 2.0, np.pi / 2))
    np.testing.assert_allclose(corner, [[1.0, 2.1]], atol=1e-12)


def test_shift_restores_the_clearance_of_a_yawed_sole():
    moving = placed(SQUARE, (0.0, 0.10, np.radians(30.0)))
    assert separations(SQUARE, moving)[0].max() < 0.0  # its corner reaches into the other
    t = clearing_shift(SQUARE, moving, (0.0, 1.0), 0.01)
    assert t > 0.0
    moved = moving + np.array([0.0, t])
    assert separations(SQUARE, moved)[0].max() == pytest.approx(0.01)
    # any less and it is nearer than asked
    assert separations(SQUARE, moved - np.array([0.0, 1e-4]))[0].max() < 0.01


def test_no_shift_when_already_clear():
    assert clearing_shift(SQUARE, placed(SQUARE, (0.0, 0.2, 0.3)), (0.0, 1.0), 0.01) == 0.0


def test_op3_turning_soles_would_overlap_at_the_stance_limits_alone():
    # the reason for the clearance: op3's leading sole 30 deg yawed at the least separation
    op3 = load_robot("op3")
    right = op3.foot_polygon("right")
    left = placed(op3.foot_polygon("left"), (0.0, op3.spec.walk.stance_limit_y_m[0], 0.52))
    assert separations(right, left)[0].max() < 0.0
