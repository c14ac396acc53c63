"""The editor's camera views: the framing view and the presets (stance frame, m; unit
directions point from the look-at point to the camera).

The framing view looks at the robot from the front right and above; the presets look from the
front (+x), from the kick foot's side, from above, or follow the kick foot keeping the framing
view's direction. The simulated robot stands beside the preview along the framing view's
screen-right direction on the ground (:func:`beside`), so that from the framing view and from
every preset the two robots are side by side on the screen, neither in front of the other.
"""

from __future__ import annotations

from typing import Literal, get_args

import numpy as np

from designer.frames import FloatArray

Preset = Literal["front right", "front", "side", "top", "follow kick foot"]
PRESETS: tuple[Preset, ...] = get_args(Preset)
"""The *Camera* picker's choices; the first is the framing view (what *Reset view* gives)."""

FRAME_DIRECTION = np.array([0.55, -0.75, 0.35]) / np.linalg.norm([0.55, -0.75, 0.35])
"""The framing view's direction: from the front right (the robot's −y side) and above."""

TOP_TILT = 0.02
"""The top view's tilt toward +x (its direction's x over z): straight down, the camera's
up direction (+z) would be undefined."""


def preset_direction(preset: Preset, kick_foot: str) -> FloatArray:
    """The unit direction (look-at point → camera) of ``preset``; *side* looks from the kick
    foot's side (−y for the right foot), *follow kick foot* keeps the framing view's."""
    match preset:
        case "front":
            d = np.array([1.0, 0.0, 0.15])
        case "side":
            d = np.array([0.0, -1.0 if kick_foot == "right" else 1.0, 0.15])
        case "top":
            d = np.array([TOP_TILT, 0.0, 1.0])
        case _:
            d = FRAME_DIRECTION.copy()
    return np.asarray(d / np.linalg.norm(d), dtype=float)


def screen_right(direction: FloatArray) -> FloatArray:
    """The horizontal unit vector pointing right on the screen of a camera looking along
    ``-direction`` with +z up."""
    forward = -np.asarray(direction, dtype=float)
    right = np.array([forward[1], -forward[0], 0.0])
    return np.asarray(right / np.linalg.norm(right), dtype=float)


def beside(distance: float) -> FloatArray:
    """Where the simulated robot stands relative to the preview (m): ``distance`` along the
    framing view's screen-right direction, on the ground."""
    return np.asarray(distance * screen_right(FRAME_DIRECTION), dtype=float)
