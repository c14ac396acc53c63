"""Markdown that shows text literally: the one way text from elsewhere enters the editor's markdown.

viser renders a markdown block with raw HTML enabled (react-markdown with rehype-raw): an
``<svg><script>``, an ``<img src=…>`` or an ``<iframe srcdoc=…>`` in a block's text would become
live elements in the editor's page, and ``![…](…)`` an image request. So every value that is not
the designer's own literal markdown (a kick's labels, description and name, an uploaded file's
name, an error message quoting input, a validation problem, a history entry, a robot's body or
joint name) enters markdown through :func:`md` (a template of the designer's own with escaped
arguments), :func:`text` or :func:`code`, which return :class:`Markdown`; the editor's markdown
blocks accept only :class:`Markdown` (:func:`server.editor.common.set_markdown`).

The rule (CommonMark: "any ASCII punctuation character may be backslash-escaped" and is then that
character, never markup): every ASCII punctuation character of the text is backslash-escaped and
each run of whitespace (line breaks too) becomes one space, so no HTML tag, entity, link, image,
emphasis, list, table cell or block can start in it.
"""

from __future__ import annotations

import numbers
import re
import string
from collections.abc import Iterable
from functools import lru_cache
from typing import Any

_ESCAPES = str.maketrans({c: "\\" + c for c in string.punctuation})
_SPACE = re.compile(r"\s+")
_TICKS = re.compile(r"`+")


class Markdown(str):
    """Markdown to show as markdown: a literal the designer wrote, or what :func:`md`,
    :func:`text`, :func:`code` and :func:`join` built. Wrapping any other text in
    ``Markdown(...)`` skips the escaping: only literals are wrapped by hand."""

    __slots__ = ()


EMPTY = Markdown("")


def one_line(value: object) -> str:
    """``str(value)`` with each run of whitespace (line breaks, tabs) as one space."""
    return _SPACE.sub(" ", str(value))


def text(value: object) -> Markdown:
    """``str(value)`` as markdown that shows it literally (the module's rule); a
    :class:`Markdown` value is returned as it is."""
    if isinstance(value, Markdown):
        return value
    return Markdown(one_line(value).translate(_ESCAPES))


def code(value: object) -> Markdown:
    """``str(value)`` as an inline code span showing it literally (a code span's text is never
    markup; the fence is longer than any run of backticks in it). Not for table cells: a
    ``|`` in a code span still ends a GFM table cell."""
    s = one_line(value)
    if not s.strip():
        return text(s)
    fence = "`" * (1 + max((len(m) for m in _TICKS.findall(s)), default=0))
    pad = " " if s[0] in "` " or s[-1] in "` " else ""
    return Markdown(f"{fence}{pad}{s}{pad}{fence}")


class _Formatter(string.Formatter):
    def format_field(self, value: Any, format_spec: str) -> str:
        kind = type(value)
        if kind is Markdown and not format_spec:
            return str(value)
        formatted = format(value, format_spec)
        if kind is float or kind is int:  # the common numbers, without the ABC's check
            return formatted
        if isinstance(value, Markdown) and not format_spec:
            return value
        if isinstance(value, numbers.Number) and not isinstance(value, bool):
            return formatted  # digits, sign, point, exponent, inf, nan: never markup
        return text(formatted)


_FORMATTER = _Formatter()


Field = tuple[str, int | None, str]
"""A parsed template's piece: the literal text before a field, the field's positional index
(None: the literal ends the template), its format spec."""

TEMPLATES_KEPT = 256
"""Parsed :func:`md` templates kept (the designer's own: a few dozen)."""


@lru_cache(maxsize=TEMPLATES_KEPT)
def _parsed(template: str) -> tuple[Field, ...] | None:
    """``template`` as (literal, positional index, format spec) pieces when each field is a
    plain positional one (``{}``, ``{0}``, with a spec free of nested fields, no conversion);
    None otherwise (:func:`md` then formats it with :class:`string.Formatter`)."""
    pieces: list[Field] = []
    auto = 0
    numbered = False
    for literal, name, spec, conversion in _FORMATTER.parse(template):
        if name is None:
            pieces.append((literal, None, ""))
            continue
        if conversion or "{" in (spec or ""):
            return None
        if name == "":
            index, auto = auto, auto + 1
        elif name.isdigit():
            index, numbered = int(name), True
        else:
            return None
        pieces.append((literal, index, spec or ""))
    if numbered and auto:
        return None  # mixed numbering: string.Formatter's error
    return tuple(pieces)


def md(template: str, /, *args: Any, **kwargs: Any) -> Markdown:
    """``template.format(*args, **kwargs)`` where ``template`` is the designer's own markdown
    and every argument is escaped (:func:`text`, after its format spec and conversion are
    applied) but numbers and :class:`Markdown` values."""
    pieces = None if kwargs else _parsed(template)
    if pieces is None:
        return Markdown(_FORMATTER.vformat(template, args, kwargs))
    field = _FORMATTER.format_field
    out = []
    for literal, index, spec in pieces:
        out.append(literal)
        if index is not None:
            out.append(field(args[index], spec))
    return Markdown("".join(out))


def join(separator: str, parts: Iterable[Markdown]) -> Markdown:
    """``parts`` joined by ``separator`` (the designer's own markdown)."""
    return Markdown(separator.join(parts))
