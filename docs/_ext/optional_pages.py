"""Sphinx extension: toctree entries of the index for pages another part of the project
writes (docs/design.md, docs/decisions.md) join the site when their files exist; until then
the entry is left out of the toctree (with an info line in the build log) rather than
failing the warnings-as-errors build."""

from __future__ import annotations

from pathlib import Path

from sphinx.util import logging

OPTIONAL = ("design", "decisions")

log = logging.getLogger(__name__)


def drop_missing(app, docname, source):
    if docname != "index":
        return
    text = source[0]
    for name in OPTIONAL:
        if not (Path(app.srcdir) / f"{name}.md").exists() and f"\n{name}\n" in text:
            log.info(f"optional page {name}.md not present: left out of the toctree")
            text = text.replace(f"\n{name}\n", "\n")
    source[0] = text


def setup(app):
    app.connect("source-read", drop_missing)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
