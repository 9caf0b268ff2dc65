"""batch/fit_adaptive_k.py: candidates scored against the ridge, a search that resumes."""

import sqlite3
import subprocess
import sys
from pathlib import Path

import optuna
import pandas as pd
import pytest

from swarm_abm import Params

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "batch" / "fit_adaptive_k.py"
sys.path.insert(0, str(ROOT / "batch"))

import fit_adaptive_k  # noqa: E402


def test_a_candidates_score_is_its_mean_plus_its_worst_shortfall_from_the_ridge():
    fitting = pd.DataFrame({"L": [20.0, 30.0, 40.0], "xi_star": [0.9, 0.5, 0.2]})
    rows = pd.DataFrame({"L": [20.0, 20.0, 30.0, 40.0], "xi": [0.85, 0.87, 0.52, 0.1]})
    result = fit_adaptive_k.score(rows, fitting)
    shortfall = [0.9 - 0.86, 0.5 - 0.52, 0.2 - 0.1]
    assert result["xi"] == pytest.approx((0.86 + 0.52 + 0.1) / 3)
    assert result["mean_shortfall"] == pytest.approx(sum(shortfall) / 3)
    assert result["worst_shortfall"] == pytest.approx(0.1)
    assert result["score"] == pytest.approx(sum(shortfall) / 3 + 0.1)
    with pytest.raises(ValueError, match="missing"):
        fit_adaptive_k.score(rows[rows["L"] != 40.0], fitting)


def test_every_candidate_runs_on_the_same_seeds_and_the_fitting_set_is_half_the_transition():
    fitting = fit_adaptive_k.fitting_set(fit_adaptive_k.MAP)
    assert len(fitting) == 11 and (fitting["N"] == 50).all()
    assert fitting["xi_star"].between(0.1, 0.95).all()
    one = fit_adaptive_k.candidate("law_k", {"law_scale": 0.3})
    two = fit_adaptive_k.candidate("law_k", {"law_scale": 0.9})
    runs = [fit_adaptive_k.search_runs(p, fitting, 100, 2) for p in (one, two)]
    assert [r.seed for r in runs[0]] == [r.seed for r in runs[1]]
    assert len({r.seed for r in runs[0]}) == 22
    assert {r.key for r in runs[0]}.isdisjoint(r.key for r in runs[1])


def _search(out, trials):
    return subprocess.run(
        [
            sys.executable,
            str(SCRIPT),
            *("--strategy", "law_k", "--trials", str(trials), "--batch", "2"),
            *("--steps", "40", "--finalists", "1", "--final-steps", "50", "--final-seeds", "1"),
            *("--out", str(out), "--processes", "1", "--no-progress"),
        ],
        capture_output=True,
        text=True,
    )


def _runs_of_length(out, steps):
    with sqlite3.connect(out / "runs.sqlite") as db:
        rows = [r for (r,) in db.execute("SELECT row FROM runs")]
    return sum(f'"steps": {steps},' in r for r in rows)


@pytest.mark.slow
def test_a_search_started_again_resumes_and_reruns_no_stored_run(tmp_path):
    first = _search(tmp_path, 2)
    assert first.returncode == 0, first.stderr
    assert _runs_of_length(tmp_path, 40) == 2 * 11
    report = (tmp_path / "report.md").read_text()
    assert "| law_k | 2 | 22 |" in report
    d = Params()
    defaults = f"law_scale = {d.law_scale:.4g}, law_exponent = {d.law_exponent:.4g}"
    assert f"{defaults}, law_window = {d.law_window}" in report  # trial 0: the defaults
    again = _search(tmp_path, 3)
    assert again.returncode == 0, again.stderr
    assert _runs_of_length(tmp_path, 40) == 3 * 11  # one new candidate's runs only
    study = optuna.load_study(study_name="law_k", storage=f"sqlite:///{tmp_path / 'study.sqlite'}")
    assert sum(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials) == 3
    finalists = pd.read_csv(tmp_path / "finalists.csv")
    # the best candidate, and the defaults the search started from if they are not it
    assert len(finalists) in (1, 2) and _runs_of_length(tmp_path, 50) == 11 * len(finalists)
    assert finalists["score"].is_monotonic_increasing


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--trials", "0"], "--trials: got 0, expected an integer >= 1"),
        (["--map", "no/such.sqlite"], "--map: no store at no/such.sqlite"),
        (["--strategy", "adaptive"], "invalid choice: 'adaptive'"),
    ],
)
def test_a_bad_option_is_one_line_and_exit_2(tmp_path, args, message):
    result = subprocess.run(
        [sys.executable, str(SCRIPT), "--out", str(tmp_path / "out"), *args],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert message in result.stderr and "Traceback" not in result.stderr
    assert not (tmp_path / "out").exists()
