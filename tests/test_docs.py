"""The README and the documentation pages: their commands work as written from the clone."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
# The pages whose commands a newcomer copies (docs/paper etc. are generated reports).
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def blocks(path: Path, language: str) -> list[str]:
    return [code for lang, code in FENCE.findall(path.read_text()) if lang == language]


def shell_lines(path: Path) -> list[str]:
    text = "\n".join(blocks(path, "bash")).replace("\\\n", " ")
    return [line.split("#")[0].strip() for line in text.splitlines() if line.split("#")[0].strip()]


def test_readme_is_short():
    assert len(README.read_text()) <= 12_000


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_shell_commands_use_the_projects_python(page):
    for line in shell_lines(page):
        assert not re.search(r"(^|[\s=])python3?\s", line), f"{page.name}: bare python in {line!r}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.name)
def test_scripts_and_make_targets_named_exist(page):
    targets = set(re.findall(r"^([\w-]+):", (ROOT / "Makefile").read_text(), re.MULTILINE))
    for line in shell_lines(page):
        for script in re.findall(r"\b(batch/\w+\.py|app\.py)", line):
            assert (ROOT / script).is_file(), f"{page.name}: {script} does not exist"
        if line.startswith("make "):
            assert line.split()[1] in targets, f"{page.name}: no make target in {line!r}"


@pytest.mark.parametrize("number", range(len(blocks(README, "python"))))
def test_readme_python_block_runs_and_prints_what_it_says(number, capsys):
    code = blocks(README, "python")[number]
    exec(compile(code, f"README.md python block {number}", "exec"), {"__name__": "__main__"})
    printed = capsys.readouterr().out
    assert printed.strip(), "the block prints nothing"
    assert "nan" not in printed.lower()
    # A comment showing a printed dict ("# {'xi': ..., ...}") names keys the output must have.
    for shown in re.findall(r"^# (\{.*\})$", code, re.MULTILINE):
        for key in re.findall(r"'(\w+)':", shown):
            assert f"'{key}': " in printed, f"README block {number} does not print {key!r}"


@pytest.mark.slow
def test_readme_grid_sweep_runs_as_written(tmp_path):
    line = next(x for x in shell_lines(README) if "phase_sweep.py grid" in x)
    args = line.split()[1:]
    args[args.index("--out") + 1] = str(tmp_path / "grid.csv")
    done = subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "grid.csv").is_file()


def test_citation_names_the_paper_and_the_licence_file_exists():
    citation = (ROOT / "CITATION.cff").read_text()
    assert "2301.10692" in citation
    for author in ("Kwa", "Philippot", "Bouffanais"):
        assert author in citation
    assert "MIT License" in (ROOT / "LICENSE").read_text()


def test_a_sphinx_role_left_in_a_docstring_fails_the_docs_build(caplog):
    sys.path.insert(0, str(ROOT / "docs"))
    import hooks

    page = type("Page", (), {"file": type("File", (), {"src_uri": "api/x.md"})()})()
    html = '<h2 id="swarm_abm.runs">runs</h2><p>see :func:<code>simulate</code></p>'
    with caplog.at_level("WARNING", logger="mkdocs.hooks.raw_roles"):
        hooks.on_page_content(html, page, None, None)
        assert "a raw Sphinx role in swarm_abm.runs" in caplog.text
        caplog.clear()
        hooks.on_page_content(html.replace(":func:", ""), page, None, None)
        assert caplog.text == ""


@pytest.mark.slow
def test_the_cluster_commands_of_the_sweeps_page_run_as_written(tmp_path):
    """docs/sweeps.md's cluster block, with HOST this machine (and a free port, a tmp out)."""
    import signal
    import socket
    import time

    from swarm_abm.dashboard.harness import free_port

    (block,) = [b for b in blocks(ROOT / "docs" / "sweeps.md", "bash") if "dask scheduler" in b]
    port = str(free_port())
    lines = [
        line.split("#")[0].strip()
        .replace("HOST", "127.0.0.1")
        .replace("8786", port)
        .replace("runs/cluster.csv", str(tmp_path / "cluster.csv"))
        for line in block.replace("\\\n", " ").splitlines()
    ]  # fmt: skip
    background = [line.removesuffix("&").split() for line in lines if line.endswith("&")]
    (sweep_line,) = [line.split() for line in lines if line and not line.endswith("&")]
    assert [b[1] for b in background] == ["scheduler", "worker"]
    started = []
    try:
        for argv in background:
            started.append(
                subprocess.Popen(
                    argv, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                    start_new_session=True,
                )
            )  # fmt: skip
            if argv[1] == "scheduler":  # the worker needs it up
                deadline = time.monotonic() + 120
                while True:
                    try:
                        socket.create_connection(("127.0.0.1", int(port)), timeout=1).close()
                        break
                    except OSError:
                        assert time.monotonic() < deadline, "the scheduler did not start"
                        time.sleep(0.5)
        done = subprocess.run(sweep_line, cwd=ROOT, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        assert "6 runs: 6 run now" in done.stdout
        assert len(pd.read_csv(tmp_path / "cluster.csv")) == 6
    finally:
        for process in started:
            os.killpg(process.pid, signal.SIGTERM)
            process.wait(timeout=60)


PAPER_REPORT = ROOT / "docs" / "paper" / "report.md"
VERDICT_WORDS = {"hold": "holds", "partly": "partly", "no data": "no data"}


def report_verdicts(line_start: str) -> dict[str, int]:
    """A report's verdict counts ("Verdicts, ours: holds: 17, partly: 6, no data: 1")."""
    (line,) = [x for x in PAPER_REPORT.read_text().splitlines() if x.startswith(line_start)]
    return {
        word.strip(): int(n) for word, n in re.findall(r"([a-z ]+): (\d+)", line.split(":", 1)[1])
    }


def stated_verdicts(text: str) -> dict[str, int]:
    """Verdict counts as the README and the pages write them ("17 hold, 6 partly, 1 no data")."""
    found = re.findall(r"(\d+) (hold|partly|no data)", text)
    return {VERDICT_WORDS[word]: int(n) for n, word in found}


def test_the_claims_counts_in_the_readme_and_the_docs_are_the_reports():
    ours, published = report_verdicts("Verdicts, ours"), report_verdicts("Verdicts, published")
    claims = len(re.findall(r"^\| \d+ \| Figs?\.", PAPER_REPORT.read_text(), re.MULTILINE))
    assert claims == sum(ours.values()) == sum(published.values()) > 20
    readme = next(x for x in README.read_text().splitlines() if "`swarm_abm.claims`," in x)
    reproducing = (ROOT / "docs" / "reproducing.md").read_text().replace("\n", " ")
    page = re.search(
        r"published data \((\d+) claims; ours: ([^:]*); published: ([^)]*)\)", reproducing
    )
    assert f"{claims} claims" in readme and page is not None and int(page.group(1)) == claims
    readme_ours, readme_published = readme.split("| ours: ")[1].split("; the published data: ")
    assert stated_verdicts(readme_ours) == ours
    assert stated_verdicts(readme_published) == published
    assert stated_verdicts(page.group(2)) == ours and stated_verdicts(page.group(3)) == published


def report_runs(folder: str) -> int:
    text = (ROOT / "docs" / folder / "report.md").read_text()
    return int(re.search(r"^- runs: (\d+)", text, re.MULTILINE).group(1))


def test_the_run_counts_in_the_readme_are_the_reports():
    readme = README.read_text()
    paper_row = next(x for x in readme.splitlines() if x.startswith("| the whole paper at full"))
    assert f"{report_runs('paper'):,} runs" in paper_row
    densities = re.search(r"^- densities per curve: (\d+)", PAPER_REPORT.read_text(), re.MULTILINE)
    assert f"{densities.group(1)} densities" in paper_row
    landscape_row = next(x for x in readme.splitlines() if x.startswith("| the k-rho landscape"))
    assert f"{report_runs('landscape'):,} runs" in landscape_row


def test_the_suite_count_is_stated_once_and_is_the_suites(tmp_path):
    """docs/development.md's count of the tests and of the `-m "not slow"` selection."""
    text = (ROOT / "docs" / "development.md").read_text().replace("\n", " ")
    stated = re.findall(r"(\d+) of the (\d+) tests", text)
    assert len(stated) == 1, stated
    assert not re.search(r"(\d+) tests passed", text)  # no second count of the same selection
    selected, total = map(int, stated[0])

    def collected(*marks: str) -> int:
        done = subprocess.run(
            [sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider",
             *marks, str(ROOT / "tests")],
            cwd=tmp_path, capture_output=True, text=True, timeout=600,
        )  # fmt: skip
        match = re.search(r"(\d+)(?:/(\d+))? tests? (?:collected|selected)", done.stdout)
        assert match is not None, done.stdout[-2000:] + done.stderr[-2000:]
        return int(match.group(1))

    assert (collected("-m", "not slow"), collected()) == (selected, total)


def test_a_count_of_tests_is_development_mds_checked_one_or_a_past_one():
    """A count of the suite goes stale: docs/development.md's is checked against the suite
    (above); any other says it is a past one ("then")."""
    for page in PAGES:
        text = page.read_text().replace("\n", " ")
        for match in re.finditer(r"\b(\d[\d,]*) (of the \d+ )?tests\b", text):
            if page.name == "development.md" and match.group(2):
                continue  # the count checked against the suite
            around = text[max(0, match.start() - 40) : match.end() + 40]
            assert re.search(r"\bthen\b", around), f"{page.name}: an unchecked count: {around!r}"


def test_the_landscapes_run_count_is_the_catalogues_and_the_reports():
    from swarm_abm import paper

    runs = len(paper.figure_runs(["landscape"]))
    assert runs == report_runs("landscape")
    # paper.py's docstring of DEFAULT_FIGURES, the landscape page's catalogue of its runs
    source = (ROOT / "swarm_abm" / "paper.py").read_text().replace("\n", " ")
    stated = re.findall(r"The landscape \(([\d,]+) runs at full scale", source)
    page = (ROOT / "docs" / "landscape.md").read_text().replace("\n", " ")
    stated += re.findall(r"\(([\d,]+) runs at full scale\)", page)
    stated += re.findall(r"That is ([\d,]+) runs", page)
    assert len(stated) == 3 and {int(n.replace(",", "")) for n in stated} == {runs}, stated


def test_the_dashboard_page_gives_the_pages_numbers_as_the_page_has_them():
    from swarm_abm.dashboard.page import NARROW_PX, SHEET_VH
    from swarm_abm.dashboard.settings import INPUTS

    text = (ROOT / "docs" / "dashboard.md").read_text().replace("\n", " ")
    assert re.findall(r"a phone, below (\d+) px", text) == [str(NARROW_PX)]
    assert re.findall(r"a sheet over the bottom (\d+) % of the screen", text) == [str(SHEET_VH)]
    inputs = {spec.name: spec for spec in INPUTS}
    stated = re.search(r"N \((\d+)\.\.(\d+)\) and L \((\d+)\.\.(\d+)\), both on a log scale", text)
    assert stated is not None
    ranges = [f"{inputs[name].low:g}..{inputs[name].high:g}" for name in ("N", "L")]
    assert [f"{stated[1]}..{stated[2]}", f"{stated[3]}..{stated[4]}"] == ranges
    (step,) = {inputs[name].step for name in ("N", "L")}
    assert f"(one step is {100 * (10**step - 1):.1f} %;" in text


SOURCES = [
    README,
    *sorted((ROOT / "docs").rglob("*.md")),
    *sorted((ROOT / "docs").glob("*.ipynb")),
    *sorted(ROOT.glob("*.py")),
    *sorted(ROOT.glob("*/**/*.py")),
]


def test_no_page_docstring_or_test_names_an_issue_number():
    # The repository speaks of itself: an issue tracker's numbers mean nothing in a clone.
    named = re.compile(r"\b(?:issue|pull request)s?\s+#?\d+", re.IGNORECASE)
    for path in SOURCES:
        if {".venv", "site"} & set(path.relative_to(ROOT).parts[:1]):
            continue
        for number, line in enumerate(path.read_text().splitlines(), 1):
            found = named.search(line)
            assert found is None, f"{path.relative_to(ROOT)}:{number}: {line.strip()!r}"
