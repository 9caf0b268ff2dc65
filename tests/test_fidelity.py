"""batch/fidelity.py: its points come from the catalogue, its bad input is one line."""

import subprocess
import sys
from pathlib import Path

import pytest

from swarm_abm import Params, paper

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "batch"))
import fidelity  # noqa: E402


def test_the_k_sweeps_are_the_catalogues_fig7_curves_and_files():
    full = fidelity.points(Params(), full=True)
    fig7 = [p for _, curve in paper.FIGURES["fig7"].panels[0].curve_points() for p in curve]
    assert fig7 == full[: len(fig7)]
    assert sorted(fidelity.k_sweep_series()) == [20, 30, 40, 50]
    assert list(fidelity.density_series()) == [5, 15, 20, 35, 10]


@pytest.mark.parametrize(
    ("setting", "message"),
    [
        ("rho=0.1", "'rho' is not a parameter; expected one of N, L"),
        ("memory=x", "got 'x' for memory, expected an integer >= 0"),
        ("k=0", "k: got 0, expected an integer in 1..N-1"),
        ("memory", "expected NAME=VALUE"),
    ],
)
def test_a_bad_setting_is_one_line_and_exit_2(setting, message, tmp_path):
    result = subprocess.run(
        [sys.executable, "batch/fidelity.py", "--set", setting, "--store", str(tmp_path / "s")],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and message in result.stderr, result.stderr
    assert not (tmp_path / "s").exists()
