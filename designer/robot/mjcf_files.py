"""The files an MJCF model reads, checked before MuJoCo or pinocchio opens any of them.

A platform's model may pull in other files: ``<include file=...>``, an asset's ``file`` (and a
cube texture's ``fileright`` ... ``fileback``: every attribute whose name begins ``file``) on
``mesh``, ``hfield``, ``texture``, ``skin``, ``flexcomp`` or a ``<model>`` asset, under the
``<compiler>``'s ``meshdir``, ``texturedir`` and ``assetdir``. The model loaders open them as
named, so a FIFO blocks them for good and an absolute path or a ``..`` reads any file the user
can read. :func:`check_model_files` walks the model as MuJoCo does (includes expanded) and
requires every file it could open to be a regular file inside the platform folder once links are
resolved (:func:`designer.files.regular_file_inside`: ``stat`` only, so nothing blocks), each
XML file within :data:`MAX_MODEL_BYTES`.

Where MuJoCo may look in more than one place (an include or asset named in an included file is
looked for beside the main model, then beside the including file; an asset under any folder a
``<compiler>`` names, or without one), every place where something exists must pass. Files are
judged just before loading: one swapped for a FIFO in between is not caught.
"""

from __future__ import annotations

import os
import posixpath
import xml.etree.ElementTree as ET
from pathlib import Path

from ..errors import PlatformError
from ..files import FileAccessError, read_regular, regular_file_inside

MAX_MODEL_BYTES = 16 * 1024 * 1024
"""Size limit of each MJCF file (the model and what it includes), bytes."""
MAX_INCLUDE_DEPTH = 16
"""How deeply includes (and ``<model>`` assets) may nest."""
MAX_MODEL_FILES = 256
"""How many MJCF files one model may read in all (each file is read once, as MuJoCo allows)."""
MESH_TAGS = frozenset({"mesh", "hfield", "skin", "flexcomp"})
"""Elements whose files lie under the compiler's ``meshdir``."""
SOURCE_TAGS = frozenset({"include", "model"})
"""Elements naming another MJCF file (relative to the model's folder, no compiler folder)."""


def _rule(shown: str, what: str, reason: str) -> PlatformError:
    return PlatformError(
        f"{shown}: {what} {reason}: every file a model names must be a regular file inside the "
        "platform folder, named by a relative path"
    )


def _relative_dir(value: str, attribute: str, shown: str) -> str:
    """A compiler folder attribute, refused when absolute."""
    if posixpath.isabs(value) or os.path.isabs(value):
        raise _rule(shown, f"<compiler {attribute}={value!r:.120}>", "is an absolute path")
    return value


class _Walk:
    """One model's check: the platform folder, the files already read, the XML expanded."""

    def __init__(self, folder: Path, display_prefix: str) -> None:
        self.folder = folder
        self.prefix = display_prefix
        self.read: set[str] = set()  # XML files read (relative paths), each once

    def shown(self, relative: str) -> str:
        return f"{self.prefix}/{posixpath.normpath(relative)}" if self.prefix else relative

    def file(self, relative: str, what: str, where: str) -> Path | None:
        """The real path of ``relative`` (inside the folder); None if nothing is there; a
        :class:`PlatformError` naming ``where`` (the file that names it) and ``what``."""
        try:
            return regular_file_inside(self.folder, relative, self.shown(relative))
        except FileAccessError as exc:
            if exc.missing:
                return None
            raise _rule(where, what, f"({exc.display}) {exc.reason}") from None

    def candidates(
        self, base_dirs: list[str], subdir: str, name: str, what: str, where: str
    ) -> list[str]:
        """Check ``name`` under ``subdir`` in each of ``base_dirs`` (relative to the folder); the
        relative paths that exist, in MuJoCo's order."""
        if not name or posixpath.isabs(name) or os.path.isabs(name):
            raise _rule(where, what, "is an absolute path" if name else "is empty")
        found: list[str] = []
        for base in dict.fromkeys(base_dirs):
            rel = posixpath.normpath(posixpath.join(base, subdir, name))
            if self.file(rel, what, where) is not None:
                found.append(rel)
        return found

    def read_tree(self, relative: str, where: str, what: str) -> ET.Element:
        shown = self.shown(relative)
        if relative in self.read:  # as MuJoCo: "already included"
            raise PlatformError(f"{where}: {what}: {shown} is read twice (each file once)")
        if len(self.read) >= MAX_MODEL_FILES:
            raise PlatformError(f"{where}: {what}: more than {MAX_MODEL_FILES} MJCF files")
        self.read.add(relative)
        try:
            data = read_regular(
                regular_file_inside(self.folder, relative, shown),
                limit=MAX_MODEL_BYTES,
                display=shown,
            ).data
        except FileAccessError as exc:
            if where == shown:  # the model itself
                raise PlatformError(
                    f"{exc}: the model must be a regular file inside the platform folder"
                ) from None
            raise _rule(where, what, f"({exc.display}) {exc.reason}") from None
        try:
            return ET.fromstring(data)
        except ET.ParseError as exc:
            raise PlatformError(f"{shown}: not well-formed XML: {exc}") from None

    def model(self, relative: str, where: str, what: str, depth: int) -> None:
        """Check the MJCF file ``relative`` (a main model or a ``<model>`` asset) and all it
        names."""
        main_dir = posixpath.dirname(relative)
        root = self.read_tree(relative, where, what)
        elements: list[tuple[ET.Element, str, str]] = []  # element, file naming it, its folder
        self.expand(root, relative, main_dir, elements, depth)
        mesh_dirs, texture_dirs, strip = self.compiler(elements)
        for el, source, source_dir in elements:
            for attr, value in el.attrib.items():
                if not attr.startswith("file"):
                    continue
                what = f"<{el.tag} {attr}={value!r:.120}>"
                where_el = self.shown(source)
                if posixpath.isabs(value) or os.path.isabs(value):
                    raise _rule(where_el, what, "is an absolute path")
                if el.tag in SOURCE_TAGS:
                    subdirs, names = [""], [value]
                else:
                    subdirs = {
                        "texture": texture_dirs,
                        **dict.fromkeys(MESH_TAGS, mesh_dirs),
                    }.get(el.tag, [*mesh_dirs, *texture_dirs])
                    names = [value, posixpath.basename(value)] if strip else [value]
                found: list[str] = []
                for sub in dict.fromkeys(subdirs):
                    for name in dict.fromkeys(names):
                        found += self.candidates([main_dir, source_dir], sub, name, what, where_el)
                if el.tag == "model" and found:
                    if depth >= MAX_INCLUDE_DEPTH:
                        raise PlatformError(f"{where_el}: {what}: models nest too deeply")
                    self.model(found[0], where_el, what, depth + 1)

    def compiler(
        self, elements: list[tuple[ET.Element, str, str]]
    ) -> tuple[list[str], list[str], bool]:
        """The folders MuJoCo may take mesh and texture files from (every ``meshdir`` or
        ``assetdir``, resp. ``texturedir`` or ``assetdir``, any ``<compiler>`` sets, and the
        model's own folder: checking all of them spares following which setting wins), and
        whether any ``<compiler strippath="true">`` may drop the files' folders."""
        mesh_dirs, texture_dirs, strip = [""], [""], False
        for el, source, _ in elements:
            if el.tag != "compiler":
                continue
            for attr, into in (
                ("meshdir", [mesh_dirs]),
                ("texturedir", [texture_dirs]),
                ("assetdir", [mesh_dirs, texture_dirs]),
            ):
                value = el.get(attr)
                if value is not None:
                    checked = _relative_dir(value, attr, self.shown(source))
                    for dirs in into:
                        dirs.append(checked)
            strip = strip or el.get("strippath") == "true"
        return mesh_dirs, texture_dirs, strip

    def expand(
        self,
        el: ET.Element,
        source: str,
        main_dir: str,
        out: list[tuple[ET.Element, str, str]],
        depth: int,
    ) -> None:
        """Every element of the tree at ``el`` in document order, includes replaced by what
        they include, each with the file (relative path) it is written in and that file's
        folder."""
        source_dir = posixpath.dirname(source)
        for child in el.iter():
            if child.tag != "include":
                out.append((child, source, source_dir))
                continue
            value = child.get("file", "")
            what = f"<include file={value!r:.120}>"
            where = self.shown(source)
            found = self.candidates([main_dir, source_dir], "", value, what, where)
            if not found:
                raise _rule(where, what, "names no file")
            if depth >= MAX_INCLUDE_DEPTH:
                raise PlatformError(f"{where}: {what}: includes nest too deeply")
            tree = self.read_tree(found[0], where, what)
            self.expand(tree, found[0], main_dir, out, depth + 1)


def check_model_files(folder: Path, model: str, display_prefix: str = "") -> Path:
    """The real path of the MJCF file ``model`` (relative to the platform folder ``folder``),
    after checking it and every file it names as the module docstring says;
    :class:`PlatformError` naming the file that names the bad one, the element and attribute,
    the value and the rule. ``display_prefix`` begins every file name in messages (the
    platform's id: ``op3/model.xml``)."""
    walk = _Walk(folder, display_prefix)
    shown = walk.shown(model)
    walk.model(model, shown, "model", 0)
    return regular_file_inside(folder, model, shown)
