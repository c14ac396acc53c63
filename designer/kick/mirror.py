"""Mirroring a kick in the robot's sagittal plane: a right kick becomes a left one."""

from __future__ import annotations

import re
from collections.abc import Mapping

from .io import Element, Kick
from .model import Pose
from .via import ViaPose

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


_SIDE_PREFIX = re.compile(r"^(l|r|L|R)(_|(?=[A-Z][a-z]))")

JointMirror = Mapping[str, tuple[str, float]]
"""Joint name → (the joint of its mirror image, the sign its angle takes): a robot's, from its
model's axes (:func:`designer.robot.mirror_joints.mirror_joints`)."""


def mirror_joint_name(name: str) -> str:
    """The other side's joint name: ``l_``/``r_`` and ``L``/``R`` (before a capital: NAO's
    ``LShoulderRoll``) prefixes and the words left and right swapped."""
    other = _SIDE_PREFIX.sub(
        lambda m: {"l": "r", "r": "l", "L": "R", "R": "L"}[m.group(1)] + m.group(2), name
    )
    return _mirror_name(mirror_text(other))


def mirror_joint(name: str, degrees: float, joints: JointMirror | None = None) -> tuple[str, float]:
    """A joint angle's mirror image: by the robot's ``joints`` when it names the joint, else by
    name: the other side's joint (:func:`mirror_joint_name`), its angle negated for a roll, yaw
    or pan joint (about x or z)."""
    if joints is not None and name in joints:
        other, sign = joints[name]
        return other, sign * degrees
    lower = name.lower()
    negate = any(w in lower for w in ("roll", "yaw", "pan"))
    return mirror_joint_name(name), -degrees if negate else degrees


def _mirror_name(name: str) -> str:
    return re.sub(r"(left|right)", lambda m: _SWAP[m.group(0)], name)


_BODY_SWAP = {"left_foot": "right_foot", "right_foot": "left_foot", "torso": "torso"}


def mirror_via(via: ViaPose) -> ViaPose:
    """A via pose's mirror image: the other foot's (the torso's stays the torso's), reflected."""
    return via.model_copy(update={"body": _BODY_SWAP[via.body], "pose": mirror_pose(via.pose)})


def mirror_element(e: Element, joints: JointMirror | None = None) -> Element:
    """The mirror image of one element: the feet swap (each reflected), the torso is reflected,
    the support swaps sides, the label swaps the words left and right, the joint offsets and
    targets go to the other side's joints with their signs (:func:`mirror_joint`, by the
    robot's ``joints`` when given), the via poses to the other foot (:func:`mirror_via`)."""
    return e.model_copy(
        update={
            "label": mirror_text(e.label),
            "support": _SWAP[e.support],
            "left_foot": mirror_pose(e.right_foot),
            "right_foot": mirror_pose(e.left_foot),
            "torso": mirror_pose(e.torso),
            "joint_offsets": dict(mirror_joint(k, v, joints) for k, v in e.joint_offsets.items()),
            "joint_targets": dict(mirror_joint(k, v, joints) for k, v in e.joint_targets.items()),
            "via": [mirror_via(v) for v in e.via],
        }
    )


def mirror_kick(kick: Kick, name: str | None = None, joints: JointMirror | None = None) -> Kick:
    """The mirror image of ``kick``; left and right swap everywhere. Mirroring twice is identity.
    Joint angles mirror by the robot's ``joints`` when given (else by their names).

    The name swaps ``left``/``right`` (``front_right`` → ``front_left``) unless ``name`` is given;
    labels and the description swap the words left and right.
    """
    elements = [mirror_element(e, joints) for e in kick.elements]
    return kick.model_copy(
        update={
            "name": name or _mirror_name(kick.name),
            "kick_foot": _SWAP[kick.kick_foot],
            "description": mirror_text(kick.description),
            "elements": elements,
        }
    )
