"""batch/fit_adaptive_k.py: rules learned on two sizes at once, seeds in stages, resumable."""

import math
import sqlite3
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import optuna
import pandas as pd
import pytest

from swarm_abm import Params, paper, sweep

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "batch" / "fit_adaptive_k.py"
sys.path.insert(0, str(ROOT / "batch"))

import fit_adaptive_k  # noqa: E402


def test_a_candidates_score_is_its_mean_plus_its_worst_shortfall_from_the_ridge():
    fitting = pd.DataFrame({"N": [30, 30, 70], "L": [20.0, 30.0, 40.0], "xi_star": [0.9, 0.5, 0.2]})
    rows = pd.DataFrame(
        {
            "N": [30, 30, 30, 30, 70, 70],
            "L": [20.0, 20.0, 30.0, 30.0, 40.0, 40.0],
            "xi": [0.85, 0.87, 0.52, 0.50, 0.1, 0.2],
            "replicate": [0, 1, 0, 1, 0, 1],
        }
    )
    result = fit_adaptive_k.score(rows, fitting)
    shortfall = [0.9 - 0.86, 0.5 - 0.51, 0.2 - 0.15]
    assert result["xi"] == pytest.approx((0.86 + 0.51 + 0.15) / 3)
    assert result["mean_shortfall"] == pytest.approx(sum(shortfall) / 3)
    assert result["worst_shortfall"] == pytest.approx(0.05)
    assert result["score"] == pytest.approx(sum(shortfall) / 3 + 0.05)
    # the standard error of the mean shortfall over the two replicates' own means
    by_replicate = [(0.05 - 0.02 + 0.1) / 3, (0.03 + 0.0 + 0.0) / 3]
    assert result["mean_shortfall_sem"] == pytest.approx(abs(by_replicate[0] - by_replicate[1]) / 2)
    with pytest.raises(ValueError, match="missing"):
        fit_adaptive_k.score(rows[rows["N"] != 70], fitting)


def test_the_fitting_set_spreads_over_each_fit_sizes_transition():
    fitting = fit_adaptive_k.fitting_set((30, 20))
    assert set(fitting["N"]) == {30, 20}
    for _, part in fitting.groupby("N"):
        assert len(part) == fit_adaptive_k.DENSITIES_PER_SIZE
        assert part["xi_star"].between(0.1, 0.95).all()
        assert part["rho"].is_monotonic_increasing and part["rho"].is_unique
    # its ends are the ends of the transition
    maps = fit_adaptive_k.decide.map_runs(ROOT / "docs", (30,))
    ridge = fit_adaptive_k.landscape.ridge(maps, resamples=1)
    inside = ridge[fit_adaptive_k.landscape.in_transition(ridge)]
    mine = fitting[fitting["N"] == 30]
    assert (
        mine["rho"].iloc[0] == inside["rho"].min() and mine["rho"].iloc[-1] == inside["rho"].max()
    )


def test_every_candidate_runs_on_the_same_seeds_and_a_rule_holds_its_fixed_constants():
    fitting = fit_adaptive_k.fitting_set((20,))
    rule = fit_adaptive_k.RULES["fraction_of_N"]
    assert rule.strategy == "law_feedback_k" and rule.first()["law_scale"] == 0.3
    one, two = ({"law_scale": s, "law_gain": 1.0} for s in (0.2, 0.4))
    runs = [fit_adaptive_k.search_runs(rule, c, fitting, 2) for c in (one, two)]
    assert [r.seed for r in runs[0]] == [r.seed for r in runs[1]]
    assert len({r.seed for r in runs[0]}) == 2 * len(fitting)
    assert {r.key for r in runs[0]}.isdisjoint(r.key for r in runs[1])
    assert {r.params.law_exponent for r in runs[0]} == {0.0}
    assert {r.params.k for r in runs[0]} == {paper.ADAPTING_START_K}
    # the first stage's seeds are the later stages' first replicates
    more = fit_adaptive_k.search_runs(rule, one, fitting, 4)
    assert {r.key for r in runs[0]} < {r.key for r in more}


def test_the_plateau_rule_runs_under_the_plateau_ceiling_and_names_it_in_its_constants():
    fitting = fit_adaptive_k.fitting_set((20,))
    rule = fit_adaptive_k.RULES["plateau"]
    runs = fit_adaptive_k.search_runs(rule, {"k_cap": 0.5}, fitting, 1)
    assert {(r.params.k_ceiling, r.params.k_cap) for r in runs} == {("plateau", 0.5)}
    assert {r.params.k_highest for r in runs} == {0.5 * 1.657 * 20**0.7842}
    text = fit_adaptive_k._constants(rule.constants({"k_cap": 0.5}))
    assert text == "k_ceiling = plateau, k_cap = 0.5"


def test_the_count_rule_is_the_adopted_rule_with_a_count_and_a_floor_and_nothing_else():
    fitting = fit_adaptive_k.fitting_set((20,))
    rule = fit_adaptive_k.RULES["count"]
    assert rule.first() == {"count_cap": 38.0, "count_exponent": 1.5, "k_floor": 10.0}
    learned = {"count_cap": 30.0, "count_exponent": 2.0, "k_floor": 4.0}
    for run in fit_adaptive_k.search_runs(rule, learned, fitting, 1):
        p = run.params
        assert (p.count_cap, p.count_exponent, p.k_floor) == (30.0, 2.0, 4.0)
        adopted = Params.preset(
            paper.KFAMILY_PRESET, strategy="law_feedback_k", k=10, N=20, L=run.params.L
        )
        assert p.replace(count_cap=None, count_exponent=1.0, k_floor=1.0) == adopted


def test_the_searchs_candidates_run_from_the_fields_defaults_as_its_stored_runs_did():
    # law_feedback_k's own defaults (the adopted rule) came out of this search: its rules
    # still start from the fields' defaults, so each rule's trial 0 is found in its store.
    fitting = fit_adaptive_k.fitting_set(paper.FIT_SIZES)
    stored = sweep.Store(ROOT / "docs" / "adaptive_k" / "across" / "runs.sqlite").keys()
    for name in ("bounded", "law_prior"):
        rule = fit_adaptive_k.RULES[name]
        runs = fit_adaptive_k.search_runs(rule, rule.first(), fitting, 1)
        assert {r.params.k_ceiling for r in runs} == {"fraction"}, name
        assert {r.key for r in runs} <= stored, name


def _search(out, trials, monkeypatch):
    monkeypatch.setattr(fit_adaptive_k, "STEPS", 3000)  # a short T: the mechanics, not the science
    argv = [
        *("--rule", "law_k", "--sizes", "20", "--trials", str(trials), "--batch", "4"),
        *("--most-seeds", "2", "--finalists", "1", "--final-seeds", "2"),
        *("--out", str(out), "--processes", "1", "--no-progress"),
    ]
    # Optuna steps just inside a range's end of 0 (law_exponent's), a subnormal number that
    # the suite's strict numerics would raise on: that underflow is Optuna's, not ours.
    with np.errstate(under="ignore"):
        assert fit_adaptive_k.main(argv) == 0


def _runs(out):
    with sqlite3.connect(out / "runs.sqlite") as db:
        return db.execute("SELECT count(*) FROM runs").fetchone()[0]


@pytest.mark.slow
def test_a_search_prunes_by_stages_and_started_again_reruns_no_stored_run(tmp_path, monkeypatch):
    _search(tmp_path, 4, monkeypatch)
    study = optuna.load_study(study_name="law_k", storage=f"sqlite:///{tmp_path / 'study.sqlite'}")
    states = [t.state for t in study.trials]
    pruned = [t for t in study.trials if t.state == optuna.trial.TrialState.PRUNED]
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    assert len(states) == 4 and pruned and complete  # successive halving dropped some
    assert all(set(t.intermediate_values) == {1} for t in pruned)
    assert all(set(t.intermediate_values) == {1, 2} for t in complete)
    # the defaults are trial 0, the yardstick, judged on fresh seeds whether pruned or not
    assert study.trials[0].params == fit_adaptive_k.RULES["law_k"].first()
    finals = pd.read_csv(tmp_path / "finalists.csv")
    assert finals["defaults"].any() and finals["score"].is_monotonic_increasing
    densities = fit_adaptive_k.DENSITIES_PER_SIZE
    searched = densities * (4 + 2 * len(complete) - len(complete))  # 1 seed each, +1 if kept
    assert _runs(tmp_path) == searched + densities * 2 * len(finals)
    report = (tmp_path / "report.md").read_text()
    assert "| law_k | law_k: the law of k* at the tracker's own rho_L | 4 (" in report
    assert "(defaults)" in report
    before = _runs(tmp_path)
    _search(tmp_path, 5, monkeypatch)
    study = optuna.load_study(study_name="law_k", storage=f"sqlite:///{tmp_path / 'study.sqlite'}")
    assert len(study.trials) == 5
    new = study.trials[4]
    kept = 2 if new.state == optuna.trial.TrialState.COMPLETE else 1
    added = densities * kept
    finals_again = pd.read_csv(tmp_path / "finalists.csv")
    added += densities * 2 * len(set(finals_again["trial"]) - set(finals["trial"]))
    assert _runs(tmp_path) == before + added  # the new candidate's runs and new finalists' only


@pytest.mark.slow
def test_a_candidate_asked_before_a_stop_is_told_on_resuming_and_reports_no_stage_twice(
    tmp_path, monkeypatch
):
    _search(tmp_path, 2, monkeypatch)
    storage = f"sqlite:///{tmp_path / 'study.sqlite'}"
    study = optuna.load_study(study_name="law_k", storage=storage)
    first = study.trials[0]  # the defaults: every run of their first stage is stored
    study.enqueue_trial(first.params)
    stale = study.ask()
    for name, space in fit_adaptive_k.RULES["law_k"].space.items():
        space.suggest(stale, name)
    stale.report(first.intermediate_values[1], 1)  # then the stop, before it was told
    with warnings.catch_warnings():
        # Optuna warns (and ignores the value) when a stage is reported a second time.
        warnings.filterwarnings("error", message="The reported value is ignored")
        _search(tmp_path, 2, monkeypatch)
    again = optuna.load_study(study_name="law_k", storage=storage).trials[stale.number]
    assert again.state in (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)
    assert again.intermediate_values[1] == first.intermediate_values[1]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--trials", "0"], "--trials: got 0, expected an integer >= 1"),
        (["--most-seeds", "3"], "--most-seeds: got 3, expected one of (1, 2, 4, 8)"),
        (["--sizes", "1"], "--sizes: got 1, expected swarm sizes >= 2"),
        (["--sizes", "12"], "no transition of N = 12 in a map"),
        (["--rule", "adaptive"], "invalid choice: 'adaptive'"),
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


def test_the_proxies_rank_every_finalist_together_with_an_interval():
    script = fit_adaptive_k
    # 12 finalists: a bootstrap round drawing one finalist 12 times (a constant, whose
    # Spearman is NaN) is too rare to meet, whatever scipy's resampling.
    rising = np.arange(1, 13) / 10
    finals = pd.DataFrame(
        {"first_stage_score": rising, "search_score": rising[::-1], "score": rising / 10}
    )
    r, low, high = script.pooled_agreement(finals, "first_stage_score")
    assert (r, low, high) == pytest.approx((1.0, 1.0, 1.0))
    r, low, high = script.pooled_agreement(finals, "search_score")
    assert (r, low, high) == pytest.approx((-1.0, -1.0, -1.0))
    shuffled = finals.assign(first_stage_score=rising[[0, 3, 1, 5, 2, 4, 6, 9, 7, 11, 8, 10]])
    r, low, high = script.pooled_agreement(shuffled, "first_stage_score")
    assert 0 < r < 1 and low < r < high  # a partial agreement has a spread
    assert all(math.isnan(v) for v in script.pooled_agreement(finals[:2], "search_score"))
