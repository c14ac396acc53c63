"""One editing session (one browser tab): its own copy of a kick, undo/redo, selection, preview.

Pure logic with no web code, so it is tested without a browser. Every edit builds a new
:class:`~designer.kick.io.Kick` through the core's own checks (:func:`kick_from_dict`), so a value
that breaks the file format's rules (its type, range or units) is refused with the core's message
naming the field, the value and the rule, and nothing changes. A well-formed value that the robot
cannot play (an unreachable pose, a joint limit, a joint too fast, the COM off its support) is
accepted, as it is in an uploaded file: the kick passes through an invalid state, and its
validation errors are shown (Check panel, the element's fields marked) until an edit fixes them.
Save writes an invalid kick too, as ``PUT /api/kicks/...`` does, and says how many validation
errors it has; what plays a kick (Simulate, export) refuses it while it is invalid. The preview
(:class:`Preview`) is the core's :func:`~designer.motion.trajectory.generate` and
:func:`~designer.validate.report.validate_kick`, the same calls the HTTP API makes; saving goes
through the same :class:`~server.store.KickStore` and revision check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from designer.errors import KickDesignerError, KickFileError, Problem, WorkLimitError
from designer.kick.io import (
    BODIES,
    FORMAT_V3,
    FORMAT_V4,
    SAVED_DIGITS,
    V3_AND_LATER,
    V3_PROFILES,
    Element,
    Kick,
    kick_from_dict,
    parse_kick,
)
from designer.kick.mirror import mirror_element, mirror_kick
from designer.kick.model import POSE_FIELDS, Pose
from designer.kick.via import MIN_VIA_GAP, ViaPose
from designer.motion.trajectory import Trajectory, generate
from designer.robot.mirror_joints import mirror_joints
from designer.robot.platform import Robot, load_robot
from designer.tools.retarget import Retargeted, retarget
from designer.validate.report import Report, validate_kick
from designer.validate.support_polygon import element_support_polygons, support_polygon

from ..store import ConflictError, KickStore, NotFoundError, StoreError, check_name
from ..walk_preview import WalkKickPreview, walk_kick_preview

UNDO_LIMIT = 100


class EditError(KickDesignerError):
    """An edit refused: ``problems`` are the core's messages; the kick is unchanged."""

    def __init__(self, message: str, problems: list[Problem] | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.problems = problems or []


@dataclass(frozen=True)
class Preview:
    """The generated trajectory of the session's kick and (once computed) its validation."""

    kick: Kick
    traj: Trajectory
    report: Report | None = None
    walk: WalkKickPreview | None = None
    """A walk-kick file's play from standing (:mod:`server.walk_preview`): ``traj`` is
    its ``traj``, its "elements" the steps played."""


@dataclass
class Origin:
    """Where the session's kick came from in the store: robot, name and revision read."""

    robot: str
    name: str
    revision: str | None


@dataclass
class EditorSession:
    """The state of one tab. ``kick`` is the working copy; ``origin`` the stored version."""

    robot: Robot
    kick: Kick
    origin: Origin | None = None
    robots_dir: str | None = None
    selected: int = 0
    saved_kick: Kick | None = None
    _undo: list[tuple[Kick, Robot, int]] = field(default_factory=list)
    _redo: list[tuple[Kick, Robot, int]] = field(default_factory=list)
    _coalesce: Any = None
    _preview: Preview | None = None

    # ------------------------------------------------------------------ construction

    @classmethod
    def open(
        cls, store: KickStore, robot_id: str, name: str, robots_dir: str | None = None
    ) -> EditorSession:
        """A session on the stored kick ``robot_id/name``."""
        stored = store.get(robot_id, name)
        robot = load_robot(robot_id, robots_dir)
        session = cls(
            robot=robot,
            kick=stored.kick,
            origin=Origin(robot_id, name, stored.revision),
            robots_dir=robots_dir,
            saved_kick=stored.kick,
        )
        session._preview = preview_of(stored.kick, robot, "cannot open")
        return session

    @classmethod
    def blank(
        cls, robot: Robot, name: str = "new_kick", robots_dir: str | None = None
    ) -> EditorSession:
        """A session on a new kick holding the robot's stance (not yet in the store: no changes
        to lose until it is edited)."""
        kick = blank_kick(robot, name)
        return cls(robot=robot, kick=kick, robots_dir=robots_dir, saved_kick=kick)

    # ------------------------------------------------------------------ state

    @property
    def dirty(self) -> bool:
        """True when the working copy differs from the version last loaded or saved."""
        return self.kick != self.saved_kick

    @property
    def can_undo(self) -> bool:
        return bool(self._undo)

    def in_effect(self, kick: Kick) -> bool:
        """True when ``kick`` (an earlier working copy) is the working copy or one that undo
        goes back through: what made it is still part of the kick (an undone step is not)."""
        return kick is self.kick or any(k is kick for k, _, _ in self._undo)

    @property
    def can_redo(self) -> bool:
        return bool(self._redo)

    def preview(self, validate: bool = True) -> Preview:
        """The trajectory (and report) of the current kick, computed once per kick. The report
        leaves the joint-speed errors' least durations unsearched (``validate_kick(search=False)``,
        :attr:`designer.validate.report.Report.unsearched`): :meth:`searched` completes it."""
        p = self._preview
        if p is None or p.kick is not self.kick:
            p = preview_of(self.kick, self.robot, "cannot preview")
        if validate and p.report is None:
            p = replace(p, report=validate_kick(p.kick, self.robot, p.traj, search=False))
        self._preview = p
        return p

    def searched(self, kick: Kick, report: Report) -> bool:
        """Keep ``report``, ``kick``'s full validation (searched in the background, for the
        ``kick`` of an earlier :meth:`preview`), when ``kick`` is still the working copy and
        its preview the one validated; True when kept."""
        p = self._preview
        if p is None or p.kick is not kick or kick is not self.kick or p.report is None:
            return False
        self._preview = replace(p, report=report)
        return True

    # ------------------------------------------------------------------ edits

    def _replace(
        self,
        kick: Kick,
        coalesce: Any = None,
        robot: Robot | None = None,
        traj: Trajectory | None = None,
    ) -> None:
        """Make ``kick`` the working copy (an undo step), its trajectory generated first: work
        beyond :mod:`designer.limits` is refused (:class:`EditError`) and nothing changes."""
        if kick == self.kick and robot is None:
            return
        preview = (
            Preview(kick, traj)
            if traj is not None
            else preview_of(kick, robot or self.robot, "refused")
        )
        if coalesce is None or coalesce != self._coalesce or not self._undo:
            self._undo.append((self.kick, self.robot, self.selected))
            del self._undo[:-UNDO_LIMIT]
        self._coalesce = coalesce
        self._redo.clear()
        self.kick = kick
        if robot is not None:
            self.robot = robot
        self.selected = max(0, min(self.selected, len(kick.elements) - 1))
        self._preview = preview

    def end_gesture(self) -> None:
        """Close a coalesced gesture (a gizmo drag): the next edit is a new undo step."""
        self._coalesce = None

    def _rebuild(self, doc: dict[str, Any]) -> Kick:
        try:
            return kick_from_dict(doc)
        except KickFileError as exc:
            first = exc.problems[0]
            raise EditError(first.format(), exc.problems) from None

    def set_field(self, element: int, path: str, value: Any, coalesce: Any = None) -> None:
        """Set ``path`` (``duration``, ``support``, ``profile``, ``label``, ``<body>.<field>``,
        metres and degrees, or ``joint_targets.<joint>``, degrees, for one of
        :attr:`designer.robot.platform.Robot.free_joints`) of element ``element``."""
        self._check_index(element)
        doc = self.kick.model_dump(mode="python")
        target = doc["elements"][element]
        parts = path.split(".")
        if len(parts) == 2 and parts[0] in BODIES and parts[1] in POSE_FIELDS:
            target[parts[0]][parts[1]] = _number(value, f"elements[{element}].{path}")
        elif len(parts) == 1 and parts[0] in ("duration",):
            target["duration"] = _number(value, f"elements[{element}].duration")
        elif len(parts) == 1 and parts[0] in ("support", "profile", "label"):
            target[parts[0]] = value
            if parts[0] == "profile" and value in V3_PROFILES and doc["format"] not in V3_AND_LATER:
                doc["format"] = FORMAT_V3  # a format 3 profile
        elif len(parts) == 2 and parts[0] == "joint_targets" and parts[1] in self.robot.free_joints:
            degrees = _number(value, f"elements[{element}].{path}")
            if parts[1] not in target["joint_targets"] and degrees == self.stance_degrees(parts[1]):
                return  # the stance angle the field shows, retyped: no change
            target["joint_targets"] = {**target["joint_targets"], parts[1]: degrees}
            doc["format"] = FORMAT_V4  # joint targets are format 4's
        else:
            raise EditError(f"elements[{element}].{path}: not an editable field")
        self._replace(self._rebuild(doc), coalesce)

    def stance_degrees(self, joint: str) -> float:
        """A joint's stance angle, degrees, to the kick file's precision (what an *Arms and
        head* field shows for an element that names no target for it)."""
        robot = self.robot
        return round(math.degrees(robot.q_stance[robot.joint_names.index(joint)]), SAVED_DIGITS)

    def set_walk_field(self, path: str, value: Any, coalesce: Any = None) -> None:
        """Set ``walk.<path>`` of a walk-kick file's step sequence (``support_step.period``,
        ``kick_step.swing.height``, ``alignment.yaw``...; m, s, deg as the format says), checked
        by the format's own rules (the field, the value and the rule named when refused). The
        robot's checks (reach, joint limits, stance limits along the sequence) are the
        validation's, as ``kick-designer validate`` runs them: an edit may pass through an
        invalid state, shown in Check."""
        if self.kick.walk is None:
            raise EditError(
                f"walk.{path}: {self.kick.name} has no step sequence (only walk-kick files of "
                "format kick-designer.kick/2 do)"
            )
        doc = self.kick.model_dump(mode="python")
        node: Any = doc["walk"]
        parts = path.split(".")
        for part in parts[:-1]:
            node = node.get(part) if isinstance(node, dict) else None
        leaf = parts[-1]
        if not isinstance(node, dict) or leaf not in node or isinstance(node[leaf], dict):
            raise EditError(f"walk.{path}: not an editable field of the step sequence")
        if isinstance(node[leaf], float):
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise EditError(f"walk.{path}: {value!r} is not a number") from None
            node[leaf] = number
        else:
            node[leaf] = value
        self._replace(self._rebuild(doc), coalesce)

    def set_kick_field(self, path: str, value: Any) -> None:
        """Set a top-level field: ``type``, ``kick_foot``, ``description``."""
        if path not in ("type", "kick_foot", "description"):
            raise EditError(f"{path}: not an editable field")
        doc = self.kick.model_dump(mode="python")
        doc[path] = value
        self._replace(self._rebuild(doc))

    def set_pose(
        self, element: int, body: str, pose: tuple[float, ...], coalesce: Any = None
    ) -> None:
        """Set a whole 6D pose (m, degrees) of an element (an unreachable one is accepted and
        reported by validation, as a typed value is)."""
        self._check_index(element)
        if body not in BODIES:
            raise EditError(f"{body!r} is not one of {', '.join(BODIES)}")
        doc = self.kick.model_dump(mode="python")
        doc["elements"][element][body] = _pose_doc(element, body, pose)
        self._replace(self._rebuild(doc), coalesce)

    # ------------------------------------------------------------------ via poses (format 4)

    def add_via(self, element: int, body: str, t: float, pose: tuple[float, ...]) -> int:
        """Give element ``element`` a via pose of ``body`` (m, degrees) at fraction ``t`` of its
        duration; the kick becomes format 4. Returns the new via pose's index (the element's via
        poses are kept in time order); the format's via rules refuse it by name."""
        self._check_index(element)
        doc = self.kick.model_dump(mode="python")
        vias = doc["elements"][element]["via"]
        new = {"t": round(float(t), 4), "body": body, "pose": _pose_doc(element, "via", pose)}
        index = sum(v["t"] <= new["t"] for v in vias)
        vias.insert(index, new)
        doc["format"] = FORMAT_V4
        self._replace(self._rebuild(doc))
        return index

    def set_via(
        self, element: int, index: int, pose: tuple[float, ...], coalesce: Any = None
    ) -> None:
        """Move via pose ``index`` of element ``element`` to ``pose`` (m, degrees)."""
        doc = self._via_doc(element, index)
        path = f"via[{index}].pose"
        doc["elements"][element]["via"][index]["pose"] = _pose_doc(element, path, pose)
        self._replace(self._rebuild(doc), coalesce)

    def delete_via(self, element: int, index: int) -> None:
        """Remove via pose ``index`` of element ``element`` (the kick stays format 4)."""
        doc = self._via_doc(element, index)
        del doc["elements"][element]["via"][index]
        self._replace(self._rebuild(doc))

    def _via_doc(self, element: int, index: int) -> dict[str, Any]:
        self._check_index(element)
        count = len(self.kick.elements[element].via)
        if not 0 <= index < count:
            raise EditError(
                f"elements[{element}].via[{index}] does not exist (the element has {count} via "
                "poses)"
            )
        return self.kick.model_dump(mode="python")

    def set_kick(self, kick: Kick) -> None:
        """Make ``kick`` (a tuned candidate of this kick: the same robot and name) the working
        copy as one undo step, unsaved."""
        if kick.robot != self.robot.id or kick.name != self.kick.name:
            raise EditError(
                f"{kick.robot}/{kick.name}: not a candidate of {self.robot.id}/{self.kick.name}"
            )
        self._replace(kick)

    def _check_index(self, i: int) -> None:
        if not 0 <= i < len(self.kick.elements):
            raise EditError(f"element {i} does not exist (the kick has {len(self.kick.elements)})")

    def _with_elements(self, elements: list[Element], selected: int) -> None:
        """Replace the element list, validated as a whole kick (the format's element limit
        included), and select element ``selected``."""
        doc = self.kick.model_dump(mode="python")
        doc["elements"] = [e.model_dump(mode="python") for e in elements]
        self._replace(self._rebuild(doc))
        self.selected = max(0, min(selected, len(self.kick.elements) - 1))

    def select(self, i: int) -> None:
        self._check_index(i)
        self.selected = i

    def add_element(self) -> None:
        """Append a copy of the last element holding its end pose for 0.5 s (double support)."""
        last = self.kick.elements[-1]
        new = last.model_copy(
            update={"label": "hold", "duration": 0.5, "profile": "smooth", "via": []}
        )
        els = list(self.kick.elements)
        self._with_elements([*els, new], len(els))

    def insert_element(self, i: int) -> None:
        """Insert before element ``i`` an element holding the pose reached before it."""
        self._check_index(i)
        els = list(self.kick.elements)
        if i == 0:
            poses = {b: self.robot.stance_pose(b) for b in BODIES}
        else:
            poses = {b: els[i - 1].pose(b) for b in BODIES}
        support = els[i].support if els[i].support != "double" else "double"
        new = Element(
            label="new",
            support=support,
            duration=0.3,
            left_foot=poses["left_foot"],
            torso=poses["torso"],
            right_foot=poses["right_foot"],
        )
        self._with_elements([*els[:i], new, *els[i:]], i)

    def duplicate_element(self, i: int) -> None:
        self._check_index(i)
        els = list(self.kick.elements)
        self._with_elements([*els[: i + 1], els[i], *els[i + 1 :]], i + 1)

    def delete_element(self, i: int) -> None:
        self._check_index(i)
        els = list(self.kick.elements)
        if len(els) == 1:
            raise EditError("a kick needs at least one element: nothing deleted")
        self._with_elements(els[:i] + els[i + 1 :], min(i, len(els) - 2))

    def move_element(self, i: int, delta: int) -> None:
        self._check_index(i)
        j = i + delta
        if not 0 <= j < len(self.kick.elements):
            raise EditError(f"element {i} cannot move {'up' if delta < 0 else 'down'}")
        els = list(self.kick.elements)
        els[i], els[j] = els[j], els[i]
        self._with_elements(els, j)

    def paste_poses(self, i: int, poses: dict[str, Pose]) -> None:
        """Give element ``i`` the target poses ``poses`` (body → pose: a copied element's)."""
        self._check_index(i)
        els = list(self.kick.elements)
        els[i] = els[i].model_copy(update={f"{b}": p for b, p in poses.items() if b in BODIES})
        self._with_elements(els, i)

    def mirror_element(self, i: int) -> None:
        """Mirror element ``i`` alone in the sagittal plane (its feet swap, reflected; its
        support swaps sides): :func:`designer.kick.mirror.mirror_element`."""
        self._check_index(i)
        els = list(self.kick.elements)
        els[i] = mirror_element(els[i], mirror_joints(self.robot))
        self._with_elements(els, i)

    def split_element(self, i: int, t: float, poses: dict[str, Pose]) -> None:
        """Split element ``i`` at ``t`` s after its start into two: the first ending at
        ``poses`` (the bodies' poses at that time) after ``t``, the second the rest of its
        duration ending at the element's own poses; both keep its support and profile, and each
        the via poses within it (their times rescaled; one within 1 % of the split is left
        out)."""
        self._check_index(i)
        e = self.kick.elements[i]
        if not 0.0 < t < e.duration:
            raise EditError(
                f"elements[{i}]: split at {t:.3f} s is not inside the element (0 to "
                f"{e.duration:g} s): move the timeline into it"
            )
        head = round(t, 4)
        f = head / e.duration
        first = e.model_copy(update={"duration": head, "via": _rescaled(e.via, 0.0, f), **poses})
        second = e.model_copy(
            update={"duration": round(e.duration - head, 4), "via": _rescaled(e.via, f, 1.0)}
        )
        els = list(self.kick.elements)
        self._with_elements([*els[:i], first, second, *els[i + 1 :]], i)

    def mirror(self) -> None:
        """Mirror left/right in place (the name swaps left/right; Save as to keep both)."""
        self._replace(mirror_kick(self.kick, joints=mirror_joints(self.robot)))

    def retarget(self, robot_id: str, scale_time: bool = False) -> Retargeted:
        """Copy the kick to another platform: scaled, fitted within its limits and validated
        there (:func:`designer.tools.retarget.retarget`); what fitting changed is in
        ``adjustments``, what it could not fix in ``unresolved`` (and the Check panel)."""
        check_name(robot_id, "robot")
        dst = load_robot(robot_id, self.robots_dir)
        result = retarget(self.kick, self.robot, dst, scale_time=scale_time)
        self._replace(result.kick, robot=dst)
        self.origin = None
        self.saved_kick = None
        self._report()
        return result

    def undo(self) -> bool:
        if not self._undo:
            return False
        kick, robot, sel = self._undo.pop()
        self._redo.append((self.kick, self.robot, self.selected))
        self._swap(kick, robot, sel)
        return True

    def redo(self) -> bool:
        if not self._redo:
            return False
        kick, robot, sel = self._redo.pop()
        self._undo.append((self.kick, self.robot, self.selected))
        self._swap(kick, robot, sel)
        return True

    def _swap(self, kick: Kick, robot: Robot, sel: int) -> None:
        self.kick, self.robot = kick, robot
        self.selected = max(0, min(sel, len(kick.elements) - 1))
        self._coalesce = None

    def load_bytes(self, data: bytes) -> Report:
        """Replace the working copy with an uploaded kick file, validated first.

        A file that is not a valid kick file, or names another robot than one installed, is
        refused with the core's problems and nothing changes. The upload is an undoable edit.
        """
        try:
            kick = parse_kick(data, "upload")
        except KickFileError as exc:
            raise EditError(f"upload refused: {exc.problems[0].format()}", exc.problems) from None
        try:
            robot = load_robot(kick.robot, self.robots_dir)
        except KickDesignerError as exc:
            raise EditError(f"upload refused: robot: {exc}", [Problem("robot", str(exc))]) from None
        preview = preview_of(kick, robot, "upload refused")
        changed = robot.id != self.robot.id
        self._replace(kick, robot=robot if changed else None, traj=preview.traj)
        self._preview = preview
        self.origin = None
        self.saved_kick = None
        return self._report()

    def _report(self) -> Report:
        report = self.preview().report
        assert report is not None
        return report

    # ------------------------------------------------------------------ store

    def save(
        self,
        store: KickStore,
        name: str | None = None,
        replace: str | None = None,
        action: str = "save",
    ) -> str:
        """Save to the store; returns the new revision. ``action`` is the author's action the
        store records for the new revision (its history lists it).

        Save (``name`` None) writes the working copy under its own name: over the version this
        session read, with that revision as ``If-Match`` (a newer version saved meanwhile, by
        another tab or the API, is a :class:`ConflictError`); any other existing file of that
        name is refused (:class:`ConflictError` with its ``current`` revision). Save as
        (``name``) writes a copy under ``name``: an existing file of that name is refused the
        same way unless ``replace`` is its current revision (the user confirmed overwriting the
        version they were shown). Refused, nothing is written and the working copy is kept.
        """
        kick = self.kick
        if name is not None:
            check_name(name, "name")
            if name != kick.name:
                kick = kick.model_copy(update={"name": name})
        stored = store.read(kick.robot, kick.name)
        own = self.origin is not None and (self.origin.robot, self.origin.name) == (
            kick.robot,
            kick.name,
        )
        if_match: str | None = None
        if name is None and own:
            assert self.origin is not None
            if_match = self.origin.revision
        elif stored is not None:
            if replace is None:
                raise ConflictError(
                    f"{kick.robot}/{kick.name} already exists (revision {stored[1]}): "
                    f"nothing was written",
                    stored[1],
                )
            if_match = replace
        rev, _ = store.put(kick, if_match, action)
        if kick is not self.kick:
            self._replace(kick)
        self.origin = Origin(kick.robot, kick.name, rev)
        self.saved_kick = self.kick
        return rev

    def revert(self, store: KickStore) -> None:
        """Back to the stored version (an undoable edit)."""
        if self.origin is None:
            raise EditError("this kick was never saved: nothing to revert to")
        try:
            stored = store.get(self.origin.robot, self.origin.name)
        except NotFoundError:
            raise EditError(f"{self.origin.robot}/{self.origin.name} is no longer stored") from None
        self._replace(stored.kick)
        self.origin = Origin(stored.robot, stored.name, stored.revision)
        self.saved_kick = stored.kick

    def restore(self, store: KickStore, entry: str) -> None:
        """Load a history entry of the stored kick into the working copy (Save to keep it)."""
        if self.origin is None:
            raise EditError("this kick has no history in the store")
        data = store.history.read(self.origin.robot, self.origin.name, entry)
        try:
            kick = parse_kick(data, entry)
        except KickFileError as exc:
            raise EditError(f"history entry {entry} is unreadable", exc.problems) from None
        self._replace(kick.model_copy(update={"name": self.kick.name}))


def _number(value: Any, path: str) -> float:
    """``value`` as a float, or :class:`EditError` naming ``path``, the value and the rule (the
    format's range checks follow in :func:`kick_from_dict`)."""
    if isinstance(value, bool):
        raise EditError(f"{path}: {value!r} is not a number")
    try:
        return float(value)
    except (TypeError, ValueError):
        raise EditError(f"{path}: {short_repr(value)} is not a number") from None


def _pose_doc(element: int, body: str, pose: tuple[float, ...]) -> dict[str, float]:
    """A pose's fields (m, degrees) from its six values, each a number, or :class:`EditError`
    naming ``elements[element].body``."""
    if len(pose) != len(POSE_FIELDS):
        raise EditError(
            f"elements[{element}].{body}: {len(pose)} values, a pose has "
            f"{len(POSE_FIELDS)} ({', '.join(POSE_FIELDS)})"
        )
    return {
        k: _number(v, f"elements[{element}].{body}.{k}")
        for k, v in zip(POSE_FIELDS, pose, strict=True)
    }


def _rescaled(vias: list[ViaPose], start: float, end: float) -> list[ViaPose]:
    """The via poses between fractions ``start`` and ``end`` of an element, as fractions of that
    part (one within :data:`MIN_VIA_GAP` of its ends left out)."""
    out = []
    for v in vias:
        t = round((v.t - start) / (end - start), 4)
        if MIN_VIA_GAP <= t <= 1.0 - MIN_VIA_GAP:
            out.append(v.model_copy(update={"t": t}))
    return out


def short_repr(value: Any) -> str:
    """``repr(value)``, at most 80 characters."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def preview_of(kick: Kick, robot: Robot, refused: str) -> Preview:
    """The preview of ``kick``: its generated trajectory, or for a walk-kick file (format 2) its
    play from standing (:func:`server.walk_preview.walk_kick_preview`); what cannot be
    previewed is an :class:`EditError` (``refused: <reason>``)."""
    if not kick.is_walk_kick:
        return Preview(kick, _generate(kick, robot, refused))
    try:
        walk = walk_kick_preview(kick, robot)
    except KickDesignerError as exc:
        raise EditError(f"{refused}: walk: {exc}", [Problem("walk", str(exc))]) from None
    return Preview(kick, walk.traj, walk=walk)


def _generate(kick: Kick, robot: Robot, refused: str) -> Trajectory:
    """The kick's trajectory, or :class:`EditError` (``refused: <rule>``) when it exceeds the
    work bounds of :mod:`designer.limits`."""
    try:
        return generate(kick, robot)
    except WorkLimitError as exc:
        raise EditError(f"{refused}: {exc.field}: {exc.message}", exc.problems) from None


def blank_kick(robot: Robot, name: str = "new_kick") -> Kick:
    """A one-element kick holding the robot's stance for 0.5 s."""
    check_name(name, "name")
    stand = Element(
        label="stand",
        support="double",
        duration=0.5,
        left_foot=robot.stance_pose("left_foot"),
        torso=robot.stance_pose("torso"),
        right_foot=robot.stance_pose("right_foot"),
    )
    return Kick(
        format="kick-designer.kick/1",
        name=name,
        robot=robot.id,
        type="stationary",
        kick_foot="right",
        description="",
        elements=[stand],
    )


def support_bounds(
    kick: Kick, robot: Robot, traj: Trajectory, walk: WalkKickPreview | None = None
) -> np.ndarray:
    """Per-sample bounds (n, 4: x min, x max, y min, y max) of the support polygon, m (a
    walk-kick's, ``walk``, from the support of each of its samples)."""
    out = np.empty((len(traj.t), 4))
    if walk is not None:
        for k in range(len(traj.t)):
            poly = support_polygon(robot, walk.support_at(k), traj.left_foot[k], traj.right_foot[k])
            out[k] = [poly[:, 0].min(), poly[:, 0].max(), poly[:, 1].min(), poly[:, 1].max()]
        return out
    for sel, poly in element_support_polygons(kick, robot, traj):
        out[sel] = [poly[:, 0].min(), poly[:, 0].max(), poly[:, 1].min(), poly[:, 1].max()]
    return out


__all__ = [
    "ConflictError",
    "EditError",
    "EditorSession",
    "Origin",
    "Preview",
    "StoreError",
    "blank_kick",
    "support_bounds",
]
