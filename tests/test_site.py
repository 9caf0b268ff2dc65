"""The documentation site as built: every symbol of its sources kept, no raw LaTeX, offline,
no dead link, search results of a heading's length, figures and formulas that read.

One ``mkdocs build --strict`` into a tmp folder for the text checks and the crawl of every
link; ``mkdocs serve`` (what ``make docs-serve`` runs) for the browser's, with every request
that leaves this machine aborted and listed.
"""

from __future__ import annotations

import contextlib
import html.parser
import os
import re
import signal
import subprocess
import sys
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from swarm_abm.dashboard.harness import chromium, free_port, is_local, wait_for_server

pytestmark = pytest.mark.slow  # a site build (about 30 s) and a browser

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
MKDOCS = str(Path(sys.executable).with_name("mkdocs"))
TIMEOUT_MS = 60_000
ENV = {**os.environ, "NO_MKDOCS_2_WARNING": "1"}

STARRED = re.compile(r"(?<![\w\\])(?:k|Xi|Theta)\^?\*")
"""An optimum's symbol in a source (``k*``, or ``k^*`` in the paper's LaTeX quotes, which the
site prints as k*); ``\\Theta^*`` prints as Θ*, so it is not counted."""
RAW_TEX = re.compile(r"\\[A-Za-z]+\{|\\(?:rho|Xi|Theta|Delta|lesssim|gtrsim)\b|\$[^$\n]*[\\^{]")
"""LaTeX left raw in a page's text: a command, a ``\\ref{...}``, a ``$...$`` with markup."""


class _Text(html.parser.HTMLParser):
    """The text of a page's article, without its code and scripts."""

    def __init__(self, skipped: frozenset[str]) -> None:
        super().__init__()
        self.skipped = skipped
        self.depth, self.skip, self.parts = 0, 0, []

    def handle_starttag(self, tag, attrs):
        if tag == "article":
            self.depth += 1
        elif self.depth and tag in self.skipped:
            self.skip += 1

    def handle_endtag(self, tag):
        if tag == "article":
            self.depth -= 1
        elif self.depth and tag in self.skipped:
            self.skip -= 1

    def handle_data(self, data):
        if self.depth and not self.skip:
            self.parts.append(data)


def article_text(page: Path, code: bool = False) -> str:
    """The text of a built page's article (with its code spans and blocks if ``code``)."""
    parser = _Text(frozenset({"script", "style"} | (set() if code else {"code", "pre"})))
    parser.feed(page.read_text())
    return "".join(parser.parts)


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The site, built as ``make docs`` builds it (strict), into a tmp folder."""
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run(
        [MKDOCS, "build", "--strict", "--site-dir", str(out)],
        cwd=ROOT, capture_output=True, text=True, env=ENV, timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-3000:]
    return out


def sources() -> list[Path]:
    """The Markdown pages of the site (the API pages are docstrings; the reports are in)."""
    return sorted(p for p in DOCS.rglob("*.md") if p.relative_to(DOCS).parts[0] != "api")


def test_every_optimum_symbol_of_the_sources_is_in_the_built_pages(site):
    total = 0
    for source in sources():
        page = site / source.relative_to(DOCS).with_suffix(".html")
        expected = len(STARRED.findall(source.read_text()))
        found = len(STARRED.findall(article_text(page, code=True)))
        assert found == expected, (
            f"{source.relative_to(ROOT)}: {expected} k*/Xi*/Theta*, {found} shown"
        )
        total += expected
    assert total > 100  # the landscape page and the reports are full of them


def test_the_emphasis_that_swallowed_the_stars_is_gone(site):
    # What the site showed before: "k*/N = 0.555 ... where k*" as k<em>/N ... where k</em>.
    for page in site.rglob("*.html"):
        assert not re.search(r"(?:k|Xi|Theta|_k)<em>", page.read_text()), page.name


def test_no_raw_latex_shows_on_any_page(site):
    pages = sorted(site.rglob("*.html"))
    assert len(pages) > 20
    for page in pages:
        text = article_text(page)
        raw = RAW_TEX.search(text)
        assert raw is None, f"{page.relative_to(site)}: {text[raw.start() - 40 : raw.end() + 40]!r}"


def test_the_papers_quotes_read_as_the_paper_prints_them(site):
    text = article_text(site / "paper" / "report.html")
    for printed in ("(ρ ≲ 10⁻³)", "(ρ ≳ 10⁻¹)", "density difference, Δρ,", "Fig.\u00a01)"):
        assert printed in text, printed
    assert "changes in k* from one swarm density" in text


def test_the_hook_refuses_latex_it_cannot_write_as_text(caplog):
    sys.path.insert(0, str(DOCS))
    import hooks
    import markdown

    md = markdown.Markdown(extensions=["tables", hooks.PaperSymbols()])
    assert md.convert(r"k*/N and Xi* where k* (Fig.~\ref{fig:score-size})") == (
        "<p>k*/N and Xi* where k* (Fig.\u00a01)</p>"
    )
    assert md.convert("**k* falls** and *heard*; 1T_k*_50agents*") == (
        "<p><strong>k* falls</strong> and <em>heard</em>; 1T_k*_50agents*</p>"
    )
    with caplog.at_level("WARNING", logger="mkdocs.hooks.raw_roles"):
        md.convert(r"a quote with $\alpha$ and \ref{fig:nowhere}")
    assert "\\alpha" in caplog.text and "fig:nowhere" in caplog.text


class _Links(html.parser.HTMLParser):
    """A page's links and images (``href``, ``src``) and its anchors (``id``, ``name``)."""

    def __init__(self) -> None:
        super().__init__()
        self.links, self.anchors = [], set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.anchors.update(attrs[key] for key in ("id", "name") if attrs.get(key))
        self.links.extend((tag, attrs[key]) for key in ("href", "src") if attrs.get(key))


def test_no_page_has_a_dead_internal_link_or_image(site):
    """Every link and image of every page (the notebook's too) is a file of the site, and
    every anchor of a link to a page is on that page."""
    pages = {}
    for path in sorted(site.rglob("*.html")):
        parser = _Links()
        parser.feed(path.read_text())
        pages[path] = parser
    dead, checked = [], 0
    for path, parser in pages.items():
        for tag, link in parser.links:
            url = urlsplit(link)
            if url.scheme or url.netloc:
                continue  # another site's (a link to one is fine; nothing is fetched: below)
            checked += 1
            # 404.html links from the site's root: it is served at any depth.
            base = site if url.path.startswith("/") else path.parent
            target = (base / unquote(url.path).lstrip("/")).resolve() if url.path else path
            if target.is_dir():
                target = target / "index.html"
            if not target.is_file():
                dead.append(f"{path.relative_to(site)}: <{tag}> {link}")
            elif url.fragment and target in pages:
                if unquote(url.fragment) not in pages[target].anchors:
                    dead.append(f"{path.relative_to(site)}: <{tag}> {link} (no such anchor)")
    assert checked > 1000 and site / "tutorial.html" in pages
    assert dead == [], "\n".join(dead)


def test_no_line_of_a_source_turned_into_a_quote(site):
    # A line that starts with ">= 3.12" is a Markdown quote reading "= 3.12".
    for page in site.rglob("*.html"):
        for quote in re.findall(r"<blockquote>\s*(?:<p>)?(.{0,40})", page.read_text()):
            assert not re.match(r"[=\d]", quote), f"{page.relative_to(site)}: {quote!r}"
    assert "Mesa 3.5 needs 3.12 or later" in article_text(site / "index.html").replace("\n", " ")


def test_search_results_are_titled_by_headings_not_by_reprs(site):
    """The search index's titles are headings: no constant's repr of thousands of
    characters (``paper.FIGURES``' was the first result for "best-k")."""
    import json

    index = json.loads((site / "search" / "search_index.json").read_text())
    titles = {doc["location"]: re.sub(r"<[^>]+>", "", doc["title"]) for doc in index["docs"]}
    assert len(titles) > 300 and "api/sweeps.html#swarm_abm.paper.FIGURES" in titles
    long = {where: len(title) for where, title in titles.items() if len(title) > 200}
    assert long == {}


@contextlib.contextmanager
def docs_served():
    """``mkdocs serve`` (``make docs-serve``) on a free loopback port; yields its URL."""
    port = free_port()
    process = subprocess.Popen(
        [MKDOCS, "serve", "--dev-addr", f"127.0.0.1:{port}", "--no-livereload"],
        cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True,
    )  # fmt: skip
    try:
        url = f"http://127.0.0.1:{port}/"
        wait_for_server(url, process, timeout=600)
        yield url
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=30)


@pytest.fixture(scope="module")
def served():
    with docs_served() as url:
        yield url


@pytest.fixture(scope="module")
def browser():
    with chromium() as launched:
        yield launched


def test_served_site_asks_nothing_of_another_machine_and_search_finds_pages(site, served, browser):
    """No request leaves this machine, on any page; the search box finds pages.

    A request is listed as it is made (the route), not by how it ends: on a loaded machine a
    navigation may cut off the last page's search worker mid-load, which is no fault of the
    site. A missing file is the crawl's to find (test_no_page_has_a_dead_internal_link...).
    """
    pages = [str(p.relative_to(site)) for p in sorted(site.rglob("*.html")) if p.name != "404.html"]
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    try:
        tab = context.new_page()
        tab.set_default_timeout(TIMEOUT_MS)
        blocked, errors = [], []

        def route(request_route):
            if is_local(request_route.request.url):
                request_route.continue_()
            else:
                blocked.append(request_route.request.url)
                request_route.abort()

        tab.route("**/*", route)
        tab.on("pageerror", lambda error: errors.append(str(error)))
        for page in pages:
            tab.goto(served + page, wait_until="networkidle")  # every request made
        assert len(pages) > 20
        assert (blocked, errors) == ([], [])
        tab.goto(served + "index.html")
        tab.keyboard.press("/")  # Material's key for the search box
        tab.locator("input.md-search__input").press_sequentially("exploration ratio")
        found = tab.locator(".md-search-result__item a").first
        found.wait_for()  # the worker has built the index and answered
        assert found.get_attribute("href").split("#")[0].endswith(".html")
        assert (blocked, errors) == ([], [])
    finally:
        context.close()


@contextlib.contextmanager
def opened(browser, url: str, width: int = 1280, wait_until: str = "load"):
    """A tab at ``url`` in a browser context of its own (800 px tall), closed after."""
    context = browser.new_context(viewport={"width": width, "height": 800})
    try:
        tab = context.new_page()
        tab.set_default_timeout(TIMEOUT_MS)
        tab.goto(url, wait_until=wait_until)
        yield tab
    finally:
        context.close()


@pytest.mark.parametrize("width", [1280, 1024, 390])
def test_the_landscapes_panels_read_at_the_pages_width(served, browser, width):
    """The landscape's map, one panel per N, is a grid two panels wide (figures.panel_grid):
    each panel is shown at least as wide as when the four were a row across the whole
    window (they were a row shrunk to the text column's 690 px at 1280), inside the window."""
    from swarm_abm.figures import GRID_COLUMNS

    with opened(browser, served + "landscape.html", width=width) as tab:  # the figure loaded
        shown = tab.evaluate(
            """() => {
                const img = document.querySelector('article img[src$="landscape/landscape.png"]');
                const box = img.getBoundingClientRect();
                return {left: box.left, right: box.right, width: box.width,
                        window: document.documentElement.clientWidth};
            }"""
        )
        margins = 60  # 1rem each side, and a scroll bar
        row_of_four = (shown["window"] - margins) / 4
        assert shown["width"] / GRID_COLUMNS >= row_of_four, shown
        assert shown["left"] >= 0 and shown["right"] <= shown["window"], shown


def test_the_laws_formulas_do_not_wrap_mid_term(served, browser):
    with opened(browser, served + "landscape/report.html") as tab:
        lines = tab.evaluate(
            """() => [...document.querySelectorAll('article td')]
                .filter(td => /^k\\*(\\/N)? = .*\\)\\^/.test(td.textContent.trim()))
                .map(td => {
                    const range = document.createRange();
                    range.selectNodeContents(td);
                    const tops = new Set([...range.getClientRects()].map(r => Math.round(r.top)));
                    return [td.textContent.trim(), tops.size];
                })"""
        )
        assert len(lines) >= 8, lines  # the law table's and the forms' formulas
        assert [text for text, count in lines if count != 1] == []


def test_the_reports_wide_tables_scroll_sideways_with_their_scroll_bar_on_screen(served, browser):
    with opened(browser, served + "paper/report.html", wait_until="networkidle") as tab:
        tables = tab.evaluate(
            """() => [...document.querySelectorAll('article table')].map(t => {
                // the box that scrolls it: the nearest that is narrower than its content
                // and does not let it overflow (the article itself if none)
                const scrolls = b => getComputedStyle(b).overflowX !== 'visible'
                    && b.scrollWidth > b.clientWidth;
                let box = t;
                while (box.tagName !== 'ARTICLE' && !scrolls(box)) box = box.parentElement;
                const r = box.getBoundingClientRect();
                return {scroll: box.scrollWidth, width: box.clientWidth,
                        overflow: getComputedStyle(box).overflowX, box: box.className,
                        right: r.right, height: r.height, table: t.scrollWidth,
                        page: document.querySelector('.md-content').getBoundingClientRect().right};
            })"""
        )
        wide = [t for t in tables if t["table"] > t["page"]]
        assert wide, "no table wider than the page at 1280 px: the check would check nothing"
        for table in wide:
            assert table["box"] != "md-content__inner md-typeset", table  # not the page's
            assert table["overflow"] in ("auto", "scroll"), table  # scrolls, not cut
            assert table["scroll"] > table["width"], table
            assert table["right"] <= table["page"] + 1, table  # not past the page's edge
            assert table["height"] <= 800, table  # its sideways scroll bar within one screen
