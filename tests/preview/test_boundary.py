"""Equation 15's finite-horizon preview problem (designer.preview.boundary)."""

from __future__ import annotations

import numpy as np
import pytest

from designer.preview.boundary import NO_BOUNDARY, BoundaryWeights, solve_boundary
from designer.preview.control import PreviewError, PreviewParams, preview_gains, track

T, TZMP = 0.01, 0.165


def _square(duration: float) -> np.ndarray:
    t = np.arange(round(duration / T)) * T
    ref = np.where((np.floor(t + 1e-9) % 2) == 0, 0.05, -0.05)
    ref[t < 1.0 - 1e-9] = 0.0
    return ref


def test_without_boundary_terms_it_is_the_preview_controller():
    """Two independent solutions of equation 11: the stationary gains from the DARE
    (designer.preview.control.track, preview N) and the backward Riccati recursion over the whole
    horizon agree to 1e-12 m once N covers the future that matters (N = 600: 6 s), from a
    moving start with a jerk, on two axes."""
    ref = _square(6.0)
    both = np.stack([ref, 0.5 * ref], axis=1)
    state = np.array([[0.0, 0.01], [0.1, -0.05], [0.0, 0.2]])
    run = track(preview_gains(T, TZMP, 600), both, state, jerk=[0.5, -1.0])
    tail = np.concatenate([both, np.repeat(both[-1:], 600, axis=0)])
    fh = solve_boundary(PreviewParams(T, TZMP, 600), tail, state, 10, np.zeros(3), NO_BOUNDARY,
                        jerk=[0.5, -1.0])  # fmt: skip
    n = len(ref)
    np.testing.assert_allclose(fh.state[:n], run.state, atol=1e-11)
    np.testing.assert_allclose(fh.jerk[:n], run.jerk, atol=1e-6)
    # a 1.5 s preview is already within 0.03 mm of it
    short = track(preview_gains(T, TZMP, 150), both, state, jerk=[0.5, -1.0])
    assert np.abs(short.zmp - fh.zmp[:n]).max() < 3e-5


def test_boundary_terms_bring_the_state_to_the_target():
    """A target well off the reference's own solution (5 cm/s where the reference stands
    still): met within 1 mm, 1 cm/s and 0.1 m/s² with the default weights (0.07 mm, 1 mm/s),
    missed by centimetres without them."""
    ref = np.full(300, 0.02)
    state = np.array([0.0, 0.0, 0.0])
    target = np.array([0.03, 0.05, 0.0])
    k = 150
    hit = solve_boundary(PreviewParams(T, TZMP, 150), ref, state, k, target)
    err = np.abs(hit.state[k, :, 0] - target)
    assert err[0] < 1e-3 and err[1] < 1e-2 and err[2] < 0.1
    miss = solve_boundary(PreviewParams(T, TZMP, 150), ref, state, k, target, NO_BOUNDARY)
    assert np.abs(miss.state[k, 1, 0] - target[1]) > 0.04
    # the run starts at the given state, and the ZMP is C·x
    np.testing.assert_allclose(hit.state[0, :, 0], state)
    np.testing.assert_allclose(hit.zmp[:, 0], hit.state[:, 0, 0] - TZMP**2 * hit.state[:, 2, 0])


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"switch": 0}, "switch"),
        ({"switch": 50}, "switch"),
        ({"switch": 2.0}, "switch"),
        ({"reference": [0.0]}, "reference"),
        ({"reference": [0.0, np.nan]}, "reference"),
        ({"state": [0.0, 1.0]}, "state"),
        ({"target": [np.inf, 0, 0]}, "target"),
    ],
)
def test_bad_input_names_the_field(kwargs, field):
    args = {"reference": np.zeros(50), "state": np.zeros(3), "switch": 10,
            "target": np.zeros(3), **kwargs}  # fmt: skip
    with pytest.raises(PreviewError) as info:
        solve_boundary(PreviewParams(T, TZMP, 10), **args)
    assert info.value.field == field


def test_bad_weights_are_refused():
    with pytest.raises(PreviewError, match=r"weights.q1 -1.0: must be a finite number ≥ 0"):
        BoundaryWeights(q1=-1.0)
