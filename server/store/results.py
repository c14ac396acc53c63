"""The last simulated figures of each kick, under ``.results/<robot>/<name>.json`` with the
revision they belong to: a cache, best effort, never the kick itself."""

from __future__ import annotations

import contextlib
import json
import os
import time
from typing import Any

from designer.errors import KickFileError
from designer.files import FileAccessError, atomic_write_at, read_regular
from designer.kick.io import MAX_FILE_BYTES, parse_json

from .failures import StoreError
from .folder import RESULTS_DIR, StoreFolder, check_name


class ResultCache:
    """The figures last simulated for each kick of ``folder``."""

    def __init__(self, folder: StoreFolder) -> None:
        self.folder = folder

    def save(self, robot: str, name: str, revision: str, result: dict[str, Any]) -> None:
        """Remember the simulated figures of revision ``revision`` of a kick."""
        check_name(robot, "robot")
        check_name(name, "name")
        doc = {"revision": revision, "saved": time.time(), "result": result}
        data = (json.dumps(doc, indent=2, allow_nan=False) + "\n").encode()
        shown = f"{RESULTS_DIR}/{robot}/{name}.json"
        with (
            self.folder.writing(f"saving {shown}"),
            self.folder.open((RESULTS_DIR, robot), create=True) as fd,
        ):
            assert fd is not None
            atomic_write_at(fd, f"{name}.json", data, shown)

    def last(self, robot: str, name: str) -> dict[str, Any] | None:
        """``{"revision", "saved", "result"}`` of the last simulation, or None (also when the
        file is unreadable or not what this store writes)."""
        check_name(robot, "robot")
        check_name(name, "name")
        try:
            with self.folder.open((RESULTS_DIR, robot), create=False) as fd:
                if fd is None:
                    return None
                data = read_regular(
                    f"{name}.json", limit=MAX_FILE_BYTES, dir_fd=fd, follow_symlinks=False
                ).data
            doc = parse_json(data)
            json.dumps(doc, allow_nan=False)  # only what this store writes: plain JSON
        except (StoreError, KickFileError, FileAccessError, OSError, TypeError, ValueError):
            return None
        return dict(doc) if isinstance(doc, dict) else None

    def forget(self, robot: str, name: str) -> None:
        """Drop the figures of a deleted kick (nothing when there are none)."""
        with self.folder.open((RESULTS_DIR, robot), create=False) as fd:
            if fd is not None:
                with contextlib.suppress(FileNotFoundError):
                    os.unlink(f"{name}.json", dir_fd=fd)
