"""Kicks with via poses for the tests (format 4): a shipped kick with one via pose added."""

from __future__ import annotations

import json
from typing import Any

from designer.kick.io import FORMAT_V4, Kick, dump_kick, kick_from_dict


def with_via(kick: Kick, element: int, body: str, t: float, **change: float) -> Kick:
    """``kick`` as format 4 with a via pose for ``body`` at fraction ``t`` of element
    ``element``: the element's target pose of that body changed by ``change`` (m, degrees),
    checked as a loaded file is (:func:`kick_from_dict`)."""
    return kick_from_dict(via_doc(kick, element, body, t, **change))


def via_doc(kick: Kick, element: int, body: str, t: float, **change: float) -> dict[str, Any]:
    """The JSON document of :func:`with_via` (the via appended to the element's)."""
    doc = json.loads(dump_kick(kick))
    doc["format"] = FORMAT_V4
    e = doc["elements"][element]
    pose = {k: v + change.get(k, 0.0) for k, v in e[body].items()}
    e.setdefault("via", []).append({"t": t, "body": body, "pose": pose})
    return doc
