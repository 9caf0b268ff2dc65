"""MkDocs hooks of the site: a docstring's Sphinx role (:func:`x`) fails the build.

The API pages are rendered from Markdown docstrings (mkdocstrings), where a role is raw
text. ``mkdocs build --strict`` turns the warning below into a failure; the roles of a
file are rewritten by ``scripts/markdown_refs.py``.
"""

from __future__ import annotations

import logging
import re

log = logging.getLogger("mkdocs.hooks.raw_roles")

RAW_ROLE = re.compile(r":(?:py:)?(?:func|class|meth|mod|data|attr|exc|obj):(?:`|<code>)")
HEADING = re.compile(r'<h\d id="(swarm_abm[\w.]*)"')


def _module(html: str, position: int) -> str:
    """The module whose documentation is at ``position`` of a page (the last heading's)."""
    headings = [m for m in HEADING.finditer(html, 0, position)]
    return headings[-1].group(1) if headings else ""


def on_page_content(html: str, page, config, files) -> str:
    """Warn of every Sphinx role left on a page."""
    for match in RAW_ROLE.finditer(html):
        module = _module(html, match.start())
        context = re.sub(r"<[^>]+>", "", html[match.start() : match.start() + 80])
        where = module or "the page"
        log.warning(f"{page.file.src_uri}: a raw Sphinx role in {where}: {context!r}")
    return html
