"""server.editor.markdown: text from elsewhere shown literally in the editor's markdown, and every
markdown block of the editor fed only through it."""

from __future__ import annotations

import ast
import html
import string
from pathlib import Path

import pytest
from markdown_it import MarkdownIt

from server.editor import markdown as markdown_module
from server.editor.markdown import EMPTY, Markdown, code, join, md, text

from ...conftest import ROOT

PAYLOADS = [
    "<svg><script>window.__pwned=1</script></svg>",
    "<img src=http://127.0.0.1:9/beacon onerror=alert(1)>",
    '<iframe srcdoc="<script>parent.__pwned=1</script>"></iframe>',
    "![x](http://127.0.0.1:9/beacon.png) [link](javascript:alert(1)) <http://127.0.0.1:9/>",
    "&lt;script&gt; &#60;b&#62; **bold** _it_ `code` ~~del~~ | a | b |",
    "# heading\n- item\n1. one\n> quote\n    indented\n---\n<style>*{}</style>",
    "{alert(1)} \\ trailing backslash \\",
]


def render(markdown: str) -> str:
    """CommonMark + GFM tables and strikethrough, raw HTML allowed (as viser renders it)."""
    return (
        MarkdownIt("commonmark", {"html": True}).enable(["table", "strikethrough"]).render(markdown)
    )


def visible(markup: str) -> str:
    """The text a browser shows of ``html`` made by :func:`render` from escaped text: with no
    tag but the paragraph's, the text is the entities decoded."""
    body = markup.strip()
    assert body.startswith("<p>") and body.endswith("</p>"), body
    inner = body[3:-4]
    assert "<" not in inner, f"markup in {inner!r}"
    return html.unescape(inner)


@pytest.mark.parametrize("payload", PAYLOADS)
def test_text_renders_as_the_literal_text(payload: str) -> None:
    shown = visible(render(text(payload)))
    assert shown == " ".join(payload.split())  # whitespace runs, line breaks too: one space


def test_every_ascii_punctuation_character_is_shown_as_itself() -> None:
    assert visible(render(text(string.punctuation))) == string.punctuation
    assert (
        visible(
            render(md("**{}**", string.punctuation))
            .replace("<strong>", "")
            .replace("</strong>", "")
        )
        == string.punctuation
    )


def test_md_escapes_its_arguments_not_its_template_numbers_or_markdown() -> None:
    got = md("**{}** at {:.2f} s, {} {}", "<b>x</b>", 1.5, 3, Markdown("*mine*"))
    assert got == "**\\<b\\>x\\<\\/b\\>** at 1.50 s, 3 *mine*"
    assert isinstance(got, Markdown)
    assert md("{!r}", "a_b") == "\\'a\\_b\\'"  # conversions and specs apply before escaping
    assert md("{:.3}", "<abc>") == "\\<ab"
    assert md("{}", True) == "True"
    assert text(Markdown("**kept**")) == "**kept**"
    assert join(" · ", [md("{}", "a*"), Markdown("**b**")]) == "a\\* · **b**"
    assert EMPTY == "" and isinstance(EMPTY, Markdown)


@pytest.mark.parametrize(
    "value", ["elements[2].right_foot.x", "a`b", "``x``", "<svg><script>1</script></svg>", " `"]
)
def test_code_spans_show_the_literal_text(value: str) -> None:
    out = render(code(value)).strip()
    assert out.startswith("<p><code>") and out.endswith("</code></p>"), out
    inner = out[len("<p><code>") : -len("</code></p>")]
    assert "<" not in inner
    assert html.unescape(inner) == value


def test_code_of_blank_text_is_plain_text() -> None:
    assert code("") == "" and code("  ") == " "


def _md_templates() -> list[str]:
    """Every string-literal template the server passes to :func:`md`."""
    out = []
    for path in sorted((ROOT / "server").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id == "md"
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)
            ):
                out.append(node.args[0].value)
    return out


def test_md_formats_as_string_formatter_does() -> None:
    """The parsed-template path of md (positional fields) gives string.Formatter's own text for
    each of the server's templates and for templates it leaves to the formatter."""
    templates = _md_templates()
    assert len(templates) > 30
    slow = markdown_module._FORMATTER.vformat
    values: list[object] = [*PAYLOADS, 1.25, -3, 7, True, Markdown("**m**"), None]
    for template in templates:
        fields = sum(1 for _, name, _, _ in string.Formatter().parse(template) if name is not None)
        for k in range(len(values)):
            args = [values[(k + j) % len(values)] for j in range(fields)]
            try:
                want = slow(template, args, {})
            except (ValueError, TypeError):  # a number spec on text: both refuse it
                with pytest.raises((ValueError, TypeError)):
                    md(template, *args)
                continue
            assert md(template, *args) == want, template
    others: list[tuple[str, tuple[object, ...]]] = [
        ("{0} {0} {1:>5}", ("a*", 2.5)),
        ("{!r} {:.3}", ("a_b", "<abc>")),  # conversions: the formatter's path
        ("{{literal}} {}", ("x",)),
        ("{a} {b}", ()),
    ]
    for template, extra in others:
        kwargs = {"a": "<i>", "b": 3} if "{a}" in template else {}
        assert md(template, *extra, **kwargs) == slow(template, extra, kwargs)


def _calls(tree: ast.AST) -> list[tuple[int, str]]:
    """(line, what) of every markdown block made or set directly: ``x.add_markdown(...)``,
    ``x.content = ...``."""
    found = []
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr in ("add_markdown", "add_html")
        ):
            found.append((node.lineno, f"{node.func.attr}(...)"))
        targets: list[ast.expr] = []
        if isinstance(node, ast.Assign):
            targets = node.targets
        elif isinstance(node, ast.AugAssign | ast.AnnAssign):
            targets = [node.target]
        for t in targets:
            if isinstance(t, ast.Attribute) and t.attr == "content":
                found.append((t.lineno, ".content = ..."))
    return found


def test_the_editor_sets_markdown_only_through_its_helpers() -> None:
    """Every markdown (and HTML) block of the editor is made and set in
    server/editor/common.py, whose helpers take :class:`Markdown` (mypy checks the callers): a
    new ``gui.add_markdown(f"...{label}")`` elsewhere fails here."""
    editor = ROOT / "server" / "editor"
    allowed = {editor / "common.py"}
    direct = {
        f"{path.relative_to(ROOT)}:{line}: {what}"
        for path in sorted(editor.rglob("*.py"))
        if path not in allowed
        for line, what in _calls(ast.parse(Path(path).read_text()))
    }
    # the one HTML block: the rendered video, markup the server made (no text from elsewhere)
    direct = {d for d in direct if not d.endswith("add_html(...)") or "simulate.py" not in d}
    assert direct == set()
