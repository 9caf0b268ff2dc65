r"""MkDocs hooks of the site: the paper's symbols read as written, and nothing raw is left.

Every page of the site, hand-written or written by code (the reports ``docs/*/report.md``
that ``swarm_abm.figures`` and ``swarm_abm.claims`` write), goes through one Markdown
extension, [`PaperSymbols`][], added here, so a redrawn report reads right without an edit:

- ``k*``, ``Xi*`` and ``Theta*`` (the optimal k and its Xi and Theta) keep their star:
  Markdown would otherwise read two of them as the ends of an emphasis.
- The paper's quotes keep its LaTeX; the extension writes each ``$...$`` as text
  (``${\rho \lesssim 10^{-3}}$`` reads "ρ ≲ 10⁻³") and each ``Fig.~\ref{fig:...}`` as the
  figure's number. A LaTeX command or label it does not know is a warning, so
  ``mkdocs build --strict`` fails on it rather than showing raw LaTeX.

And checks on what was built: a docstring's Sphinx role (:func:`x`) left on a page fails
the build (the API pages are rendered from Markdown docstrings by mkdocstrings, where a role
is raw text; ``scripts/markdown_refs.py`` rewrites a file's roles), and so does a script or
stylesheet fetched from another site: the site is browsed offline. The notebook plugin's
MathJax loader (which fetches MathJax from a CDN) is dropped: the tutorial has no formula.
"""

from __future__ import annotations

import logging
import re
import xml.etree.ElementTree as etree

from markdown import Extension
from markdown.inlinepatterns import InlineProcessor
from markdown.util import AtomicString
from mkdocs.plugins import event_priority

log = logging.getLogger("mkdocs.hooks.raw_roles")

RAW_ROLE = re.compile(r":(?:py:)?(?:func|class|meth|mod|data|attr|exc|obj):(?:`|<code>)")
HEADING = re.compile(r'<h\d id="(swarm_abm[\w.]*)"')

STARRED = r"(?:(?<=\*\*)|(?<![\w*]))(?:k|Xi|Theta)\*(?!\*)|(?<=\w)\*(?=\w)"
"""An optimum's symbol (``k*``, ``Xi*``, ``Theta*``), or a star inside a word (a file
pattern, ``1T_k*_50agents*``): not an end of an emphasis. Bold around a symbol (``**k*
falls**``) stays bold; a single star before it would be an emphasis of its own (``*k*``),
left alone."""

TEX = {
    "rho": "ρ",
    "Xi": "Ξ",
    "Theta": "Θ",
    "Delta": "Δ",
    "lesssim": "≲",
    "gtrsim": "≳",
    "leq": "≤",
    "geq": "≥",
    "approx": "≈",
    "sim": "~",
    "times": "×",
}
"""The LaTeX commands of the paper's quotes, as text."""

SUPERSCRIPT = str.maketrans("0123456789-+", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻⁺")

PAPER_FIGURES = {"fig:score-size": "1", "fig:loc-dens_diff": "2", "fig:explore-dens": "4"}
"""The paper's figure labels (its LaTeX source's ``\\label``) and the numbers they print as:
each is the figure of the claim whose quote refers to it (``swarm_abm.claims``: Fig. 1, Figs.
1 and 2, Fig. 4b)."""


def tex_text(tex: str) -> str:
    r"""LaTeX math of the paper's quotes as text: ``{\rho \lesssim 10^{-3}}`` -> "ρ ≲ 10⁻³".

    Raises:
        ValueError: naming a command not in [`TEX`][].
    """

    def command(match: re.Match) -> str:
        name = match.group(1)
        if name not in TEX:
            raise ValueError(f"the LaTeX command \\{name} in ${tex}$ has no text in docs/hooks.py")
        return TEX[name]

    text = re.sub(r"\\([A-Za-z]+) ?", command, tex)
    text = re.sub(
        r"\^\{?([-+]?\d+)\}?", lambda m: m.group(1).translate(SUPERSCRIPT), text
    )  # 10^{-3}
    text = text.replace("^*", "*").replace("~", "\u00a0")
    text = re.sub(r"\s*([=<>≲≳≤≥≈])\s*", r" \1 ", text)  # spaced as the paper prints them
    return re.sub(r"\s+", " ", text.replace("{", "").replace("}", "")).strip()


class _Starred(InlineProcessor):
    def handleMatch(self, m, data):
        return AtomicString(m.group(0)), m.start(0), m.end(0)


class _Math(InlineProcessor):
    def handleMatch(self, m, data):
        try:
            text = tex_text(m.group(1))
        except ValueError as error:
            log.warning(str(error))
            return None, None, None
        element = etree.Element("span", {"class": "tex"})
        element.text = AtomicString(text)
        return element, m.start(0), m.end(0)


class _Reference(InlineProcessor):
    def handleMatch(self, m, data):
        label = m.group(2)
        if label not in PAPER_FIGURES:
            log.warning(f"the paper's label \\ref{{{label}}} has no figure in docs/hooks.py")
            return None, None, None
        figure = (m.group(1) or "").replace("~", "\u00a0")  # LaTeX's unbreakable space
        return AtomicString(f"{figure}{PAPER_FIGURES[label]}"), m.start(0), m.end(0)


class PaperSymbols(Extension):
    """The paper's symbols and LaTeX as text (this module's docstring says which)."""

    def extendMarkdown(self, md):
        """Register the three inline patterns: above emphasis (60), below code spans (190)."""
        md.inlinePatterns.register(_Starred(STARRED, md), "paper_starred", 75)
        math = r"(?<![\\$\w])\$(?=\S)([^$\n]*?\S)\$(?![\w$])"
        md.inlinePatterns.register(_Math(math, md), "paper_math", 76)
        reference = r"(Figs?\.~)?\\ref\{([^}\s]+)\}"
        md.inlinePatterns.register(_Reference(reference, md), "paper_reference", 77)


@event_priority(100)  # before mkdocstrings copies the extensions for the API pages
def on_config(config):
    """Add [`PaperSymbols`][] to every page's Markdown."""
    config.markdown_extensions.append(PaperSymbols())
    return config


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


MATHJAX = re.compile(r"<script data-mkdocs-jupyter-mathjax=.*?</script>\n?", re.DOTALL)


REMOTE = re.compile(r"<(?:script|link)\b[^>]*\b(?:src|href)=\"(?:https?:)?//[^\"]*\"[^>]*>")
"""A script or stylesheet from another site (a link to one, ``<a href>``, is fine)."""


@event_priority(-100)  # after mkdocs-jupyter has added its MathJax loader
def on_post_page(output: str, page, config) -> str:
    """Drop the notebook plugin's MathJax loader; warn of any script fetched from elsewhere."""
    output = MATHJAX.sub("", output)
    for match in REMOTE.finditer(output):
        tag = match.group(0)
        if "<link" in tag and not re.search(r"rel=\"(?:stylesheet|preload|modulepreload)\"", tag):
            continue  # rel=canonical and the like fetch nothing
        log.warning(f"{page.file.src_uri}: fetched from another site: {tag}")
    return output
