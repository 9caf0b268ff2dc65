"""The reports: written without matplotlib, from one result per figure; a toy figure added.

The toy figure is added from outside the package, as docs/contributing.md's "Adding a
figure" says: one entry in the catalogue, and the sweep runs, draws and reports it.
"""

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest
from conftest import script

from swarm_abm import analysis, figures, paper, phases, report, sweep

ROOT = Path(__file__).resolve().parents[1]


def test_the_report_module_imports_without_matplotlib():
    code = "import sys, swarm_abm.report; print('matplotlib' in sys.modules)"
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=ROOT
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip() == "False"


@pytest.fixture
def toy():
    """A toy figure of the catalogue: one density curve of N = 10, its phases shaded."""
    name = "toy"
    paper.FIGURES[name] = paper.Figure(
        "A toy: Xi against density, N = 10",
        (
            paper.Panel(
                "rho",
                "xi",
                {"N": 10, "k": 3},
                {"strategy": ("adaptive",)},
                {"L": (3.0, 5.0, 8.0, 14.0)},
                ("phases",),
            ),
        ),
        paper.REFERENCE_PRESET,
    )
    yield name
    del paper.FIGURES[name]


def _phase_sweep():
    return script("batch/phase_sweep.py", "phase_sweep")


def test_a_toy_figure_added_to_the_catalogue_is_run_drawn_and_reported(toy, tmp_path):
    out = tmp_path / "toy"
    argv = ["--figure", toy, "--steps", "200", "--seeds", "2", "--out", str(out)]
    assert _phase_sweep().main([*argv, "--processes", "1", "--no-progress"]) == 0
    for suffix in ("png", "svg", "csv"):
        assert (out / f"{toy}.{suffix}").stat().st_size > 0
    text = (out / "report.md").read_text()
    assert text.startswith("# A toy: Xi against density, N = 10: report\n")
    assert "## toy: A toy: Xi against density, N = 10" in text
    points = pd.read_csv(out / f"{toy}.csv")
    assert sorted(points["L"]) == [3.0, 5.0, 8.0, 14.0] and (points["n"] == 2).all()
    # The report's phase boundaries are the result's, which are phases' of the points.
    boundaries = phases.curve_boundaries(points, ["curve"])
    row = next(line for line in text.splitlines() if line.startswith("| strategy=adaptive |"))
    cells = [cell.strip() for cell in row.strip("|").split("|")]
    values = boundaries.iloc[0][["rho_transition", "rho_high"]]
    assert cells[1:] == [f"{value:.4g}" for value in values]


def test_a_result_is_drawn_and_reported_from_the_same_numbers(toy, tmp_path):
    runs = paper.figure_runs([toy], steps=200, seeds=1)
    table = pd.DataFrame(sweep.run_chunk(runs))
    result = analysis.analyse(toy, table, steps=200)
    (found,) = result.panels
    assert found.optima is None and found.crossover is None  # only its own marks
    assert len(found.boundaries) == 1
    assert figures.draw(result, tmp_path) == [tmp_path / "toy.png", tmp_path / "toy.svg"]
    assert report.write_tables(result, tmp_path) == [tmp_path / "toy.csv"]
    lines = report.figure_lines(result)
    assert lines[0].startswith("Phase boundaries, (a) tracking performance vs rho")


def test_a_figure_without_runs_says_so_and_draws_nothing_of_its_own(tmp_path):
    empty = pd.DataFrame(columns=list(sweep.COLUMNS))
    for name, says in (
        ("landscape", "No runs of the landscape are stored."),
        ("drops", "No runs of the drops study are stored."),
    ):
        result = analysis.analyse(name, empty)
        assert report.figure_lines(result) == [says, ""]
        assert figures.draw(result, tmp_path) == []
        assert report.write_tables(result, tmp_path) == []
    assert not list(tmp_path.iterdir())
