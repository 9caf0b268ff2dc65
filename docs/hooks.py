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

PENDING: frozenset[str] = frozenset(
    {
        "swarm_abm.agents",
        "swarm_abm.algorithms",
        "swarm_abm.claims",
        "swarm_abm.kernel",
        "swarm_abm.metrics",
        "swarm_abm.neighbours",
    }
)
"""Modules whose docstrings are being rewritten on other branches (the model's new
neighbour search, the claims' new structure): their roles are rewritten there, and each
leaves this set when it is. Every other module's page fails on a role."""


def _module(html: str, position: int) -> str:
    """The module whose documentation is at ``position`` of a page (the last heading's)."""
    headings = [m for m in HEADING.finditer(html, 0, position)]
    return headings[-1].group(1) if headings else ""


def _pending(name: str) -> bool:
    return any(name == m or name.startswith(m + ".") for m in PENDING)


def on_page_content(html: str, page, config, files) -> str:
    """Warn of every Sphinx role left on a page (outside the modules still pending)."""
    for match in RAW_ROLE.finditer(html):
        module = _module(html, match.start())
        if not _pending(module):
            context = re.sub(r"<[^>]+>", "", html[match.start() : match.start() + 80])
            log.warning(
                f"{page.file.src_uri}: a raw Sphinx role in {module or 'the page'}: {context!r}"
            )
    return html
