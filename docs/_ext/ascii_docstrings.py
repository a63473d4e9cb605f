"""Sphinx extension: softlube's docstrings as written, rendered without reST surprises.

softlube's docstrings state their equations in ASCII in the paper's symbols (``h*``, ``|c|``,
``x^2``, ``p_cav``), which reStructuredText would read as markup: ``*`` opens emphasis,
``|c|`` is a substitution reference, a word ending in ``_`` is a hyperlink reference. Before
numpydoc parses a docstring, this extension escapes those characters outside inline
literals (backticks, roles) and outside literal and doctest blocks, so the text renders as
it reads in the source and the build stays free of warnings. A paragraph that is still not
valid reST in a module docstring (a hand-aligned table whose continuation lines are indented,
which reST reads as an unexpected block quote) is rendered as a literal block, as written.
"""

from __future__ import annotations

import re

_LITERAL = re.compile(r"(``.+?``|`[^`]*`)")
_REF_END = re.compile(r"(?<=\w)_(?=\s|$|[,.;:)\]\\])")


def _escape_text(text: str) -> str:
    """Escape ``*``, ``|`` and reference-ending ``_`` in ``text`` outside backtick spans."""
    parts = _LITERAL.split(text)
    for i in range(0, len(parts), 2):  # even indices: outside the backticks
        s = parts[i].replace("\\", "\\\\").replace("*", r"\*").replace("|", r"\|")
        parts[i] = _REF_END.sub(r"\\_", s)
    return "".join(parts)


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def escape_lines(lines: list[str]) -> list[str]:
    """The docstring's lines with the prose escaped (literal and doctest blocks untouched)."""
    out, literal_at, doctest = [], None, False
    for line in lines:
        stripped = line.strip()
        if not stripped:
            doctest = False
            out.append(line)
            continue
        if literal_at is not None and _indent(line) > literal_at:
            out.append(line)
            continue
        literal_at = None
        if stripped.startswith(">>>") or doctest:
            doctest = True
            out.append(line)
            continue
        if stripped.startswith(".. "):  # a directive or comment: leave it alone
            out.append(line)
            continue
        out.append(line[: _indent(line)] + _escape_text(stripped))
        if stripped.endswith("::"):
            literal_at = _indent(line)
    return out


def _paragraphs(lines):
    block = []
    for line in lines:
        if line.strip():
            block.append(line)
        else:
            if block:
                yield block
            block = []
            yield None
    if block:
        yield block


def _is_indented_continuation(block: list[str]) -> bool:
    """A hand-aligned entry list: a first line followed by deeper-indented lines that do not
    form a numpydoc field or a definition list (reST: "Unexpected indentation")."""
    if len(block) < 3:
        return False
    base = _indent(block[0])
    deeper = [ln for ln in block[1:] if _indent(ln) > base]
    flat = [ln for ln in block[1:] if _indent(ln) == base]
    # a definition list has one term line then deeper lines; several flat lines each
    # followed by deeper ones, or a flat line after deeper ones, is an aligned table
    return bool(deeper) and bool(flat) and not block[0].rstrip().endswith("::")


def protect_tables(lines: list[str]) -> list[str]:
    """Hand-aligned tables (see :func:`_is_indented_continuation`) as literal blocks."""
    out: list[str] = []
    for block in _paragraphs(lines):
        if block is None:
            out.append("")
        elif _is_indented_continuation(block) and not any(
            ln.strip().startswith((">>>", ".. ", "-", "=")) for ln in block
        ):
            base = _indent(block[0])
            out += [" " * base + "::", ""] + ["    " + ln for ln in block]
        else:
            out += block
    return out


def process_docstring(app, what, name, obj, options, lines):
    # module docstrings hold the hand-aligned tables; numpydoc sections elsewhere look alike
    new = protect_tables(list(lines)) if what == "module" else list(lines)
    lines[:] = escape_lines(new)


def setup(app):
    # priority < 500: before numpydoc turns the sections into reST
    app.connect("autodoc-process-docstring", process_docstring, priority=100)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
