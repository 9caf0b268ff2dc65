"""The documentation site as built: every symbol of its sources kept, no raw LaTeX, offline.

One ``mkdocs build --strict`` into a tmp folder for the text checks; ``mkdocs serve`` (what
``make docs-serve`` runs) for the browser's, with every request that leaves this machine
aborted and listed.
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
    pages = [str(p.relative_to(site)) for p in sorted(site.rglob("*.html")) if p.name != "404.html"]
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    try:
        tab = context.new_page()
        tab.set_default_timeout(TIMEOUT_MS)
        blocked, failed, errors = [], [], []

        def route(request_route):
            if is_local(request_route.request.url):
                request_route.continue_()
            else:
                blocked.append(request_route.request.url)
                request_route.abort()

        tab.route("**/*", route)
        tab.on("requestfailed", lambda request: failed.append(request.url))
        tab.on("response", lambda r: failed.append(r.url) if r.status >= 400 else None)
        tab.on("pageerror", lambda error: errors.append(str(error)))
        for page in pages:
            tab.goto(served + page, wait_until="networkidle")  # nothing cut off in flight
        assert len(pages) > 20
        assert (blocked, failed, errors) == ([], [], [])
        tab.goto(served + "index.html")
        tab.keyboard.press("/")  # Material's key for the search box
        tab.locator("input.md-search__input").press_sequentially("exploration ratio")
        tab.wait_for_selector(".md-search-result__item")
        assert tab.locator(".md-search-result__item").count() > 0
        assert (blocked, failed, errors) == ([], [], [])
    finally:
        context.close()


def test_the_reports_wide_tables_scroll_sideways_with_their_scroll_bar_on_screen(served, browser):
    context = browser.new_context(viewport={"width": 1280, "height": 800})
    try:
        tab = context.new_page()
        tab.set_default_timeout(TIMEOUT_MS)
        tab.goto(served + "paper/report.html", wait_until="networkidle")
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
    finally:
        context.close()
