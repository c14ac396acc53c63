"""Mirroring a kick in the robot's sagittal plane: a right kick becomes a left one."""

from __future__ import annotations

import re

from .io import Element, Kick
from .model import Pose

_SWAP = {"left": "right", "right": "left", "double": "double"}
_WORDS = re.compile(r"\b(left|right|Left|Right|LEFT|RIGHT)\b")
_WORD_SWAP = {"left": "right", "right": "left", "Left": "Right", "Right": "Left"}
_WORD_SWAP |= {"LEFT": "RIGHT", "RIGHT": "LEFT"}


def mirror_pose(pose: Pose) -> Pose:
    """Reflect a pose in the x-z plane: y, roll and yaw change sign."""
    return pose.model_copy(update={"y": -pose.y, "roll": -pose.roll, "yaw": -pose.yaw})


def mirror_text(text: str) -> str:
    """Swap the words left and right (an involution: applying it twice gives ``text`` back)."""
    return _WORDS.sub(lambda m: _WORD_SWAP[m.group(0)], text)


_SIDE_PREFIX = re.compile(r"^(l|r|L|R)(_)")


def mirror_joint(name: str, degrees: float) -> tuple[str, float]:
    """A joint offset's mirror image: the other leg's joint (``l_``/``r_`` prefixes, the words
    left and right swapped), its angle negated for a roll or yaw joint (about x or z)."""
    other = _SIDE_PREFIX.sub(
        lambda m: {"l": "r", "r": "l", "L": "R", "R": "L"}[m.group(1)] + m.group(2), name
    )
    other = _mirror_name(mirror_text(other))
    lower = name.lower()
    return other, -degrees if ("roll" in lower or "yaw" in lower) else degrees


def _mirror_name(name: str) -> str:
    return re.sub(r"(left|right)", lambda m: _SWAP[m.group(0)], name)


def mirror_element(e: Element) -> Element:
    """The mirror image of one element: the feet swap (each reflected), the torso is reflected,
    the support swaps sides, the label swaps the words left and right, the joint offsets go to
    the other leg's joints (:func:`mirror_joint`)."""
    return e.model_copy(
        update={
            "label": mirror_text(e.label),
            "support": _SWAP[e.support],
            "left_foot": mirror_pose(e.right_foot),
            "right_foot": mirror_pose(e.left_foot),
            "torso": mirror_pose(e.torso),
            "joint_offsets": dict(mirror_joint(k, v) for k, v in e.joint_offsets.items()),
        }
    )


def mirror_kick(kick: Kick, name: str | None = None) -> Kick:
    """The mirror image of ``kick``; left and right swap everywhere. Mirroring twice is identity.

    The name swaps ``left``/``right`` (``front_right`` → ``front_left``) unless ``name`` is given;
    labels and the description swap the words left and right.
    """
    elements = [mirror_element(e) for e in kick.elements]
    return kick.model_copy(
        update={
            "name": name or _mirror_name(kick.name),
            "kick_foot": _SWAP[kick.kick_foot],
            "description": mirror_text(kick.description),
            "elements": elements,
        }
    )
