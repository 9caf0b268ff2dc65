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

The extension also keeps a formula's terms whole: ``max(1, rho N / 0.733)^-0.733`` is one
``<span class="formula">`` (the whole ``k*/N = ...``), which docs/assets/site.css does not
let wrap in a table's cell.

What a page is given after Markdown: the tutorial notebook's links to other pages
(``model.md``) point to their pages, as MkDocs does for a Markdown page's (a link to no page
is a warning); a figure that is a row of panels (a PNG at least twice as wide as tall) is a
``wide-figure``, which the stylesheet shows at the window's width, and a link to itself,
full-size. The API pages show no value of a constant longer than a line ([`ShortValues`][],
a griffe extension that mkdocs.yml gives mkdocstrings): ``paper.FIGURES``' repr was a
heading, and so a search result, thousands of characters long.

And checks on what was built: a docstring's Sphinx role (:func:`x`) left on a page fails
the build (the API pages are rendered from Markdown docstrings by mkdocstrings, where a role
is raw text; ``scripts/markdown_refs.py`` rewrites a file's roles), and so does a script or
stylesheet fetched from another site: the site is browsed offline. The notebook plugin's
MathJax loader (which fetches MathJax from a CDN) is dropped: the tutorial has no formula.
"""

from __future__ import annotations

import logging
import posixpath
import re
import struct
import xml.etree.ElementTree as etree

import griffe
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


_TERM = (
    r"(?:max)?\((?:[\d.]+|rho|N|[,/+* -])+\)(?:\^[-+]?[\d.]+)?|(?:rho|N)\^[-+]?[\d.]+|[\d.]+|rho|N"
)
FORMULA = rf"(?<![\w*])k\*(?:/N)? = (?:{_TERM})(?: (?:{_TERM}))*"
"""A law of k* as the reports print it: ``k*/N = 0.759 max(1, rho N / 0.733)^-0.733``."""


class _Formula(InlineProcessor):
    def handleMatch(self, m, data):
        element = etree.Element("span", {"class": "formula"})
        element.text = AtomicString(m.group(0))
        return element, m.start(0), m.end(0)


class PaperSymbols(Extension):
    """The paper's symbols and LaTeX as text (this module's docstring says which)."""

    def extendMarkdown(self, md):
        """Register the inline patterns: above emphasis (60), below code spans (190)."""
        md.inlinePatterns.register(_Formula(FORMULA, md), "paper_formula", 78)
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
    """Warn of every Sphinx role left on a page; the notebook's links, the wide figures."""
    for match in RAW_ROLE.finditer(html):
        module = _module(html, match.start())
        context = re.sub(r"<[^>]+>", "", html[match.start() : match.start() + 80])
        where = module or "the page"
        log.warning(f"{page.file.src_uri}: a raw Sphinx role in {where}: {context!r}")
    if page.file.src_uri.endswith(".ipynb"):
        html = NOTEBOOK_LINK.sub(lambda m: _page_link(m, page, files), html)
    return FIGURE.sub(lambda m: _figure(m, page, files), html)


NOTEBOOK_LINK = re.compile(r'(<a\b[^>]*\bhref=")(?![a-z]+:|/|#)([^"#]+\.md)((?:#[^"]*)?")')
"""A link of the notebook to another page by its Markdown file (``model.md#metrics``)."""


def _page_link(match: re.Match, page, files) -> str:
    """The link to the page built from the Markdown file linked to (a warning if none is)."""
    path = posixpath.normpath(posixpath.join(posixpath.dirname(page.file.src_uri), match[2]))
    target = files.get_file_from_path(path)
    if target is None:
        log.warning(f"{page.file.src_uri}: a link to {match[2]}, which is no page of the site")
        return match[0]
    return f"{match[1]}{target.url_relative_to(page.file)}{match[3]}"


FIGURE = re.compile(r'<p>(<img\b[^>]*\bsrc="([^":]+\.png)"[^>]*>)</p>')
"""A figure: an image alone in its paragraph, from a file of the site."""
WIDE = 2.0
"""A figure at least this many times as wide as tall is a row of panels: a ``wide-figure``."""


def _figure(match: re.Match, page, files) -> str:
    """A row of panels as a ``wide-figure`` that links to itself; any other as it is."""
    path = posixpath.normpath(posixpath.join(posixpath.dirname(page.file.src_uri), match[2]))
    image = files.get_file_from_path(path)
    if image is None:
        return match[0]
    with open(image.abs_src_path, "rb") as png:
        width, height = struct.unpack(">II", png.read(24)[16:24])  # the IHDR chunk
    if width < WIDE * height:
        return match[0]
    return f'<p class="wide-figure"><a href="{match[2]}">{match[1]}</a></p>'


class ShortValues(griffe.Extension):
    """No value of a module's constant longer than [`LONGEST_VALUE`][] on the API pages.

    Its docstring says what it holds; the heading reads ``NAME = ...``, short, as a search
    result's title too.
    """

    def on_attribute_instance(self, *, attr: griffe.Attribute, **kwargs) -> None:
        """Replace a module attribute's long value with ``...``."""
        if attr.parent is not None and attr.parent.is_module and attr.value is not None:
            if len(str(attr.value)) > LONGEST_VALUE:
                attr.value = "..."


LONGEST_VALUE = 120
"""The longest value of a constant an API page shows (about a line and a half)."""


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
