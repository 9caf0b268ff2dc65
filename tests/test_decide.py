"""Decisions beyond the noise: paired seeds, paired differences, seeds added where undecided."""

from __future__ import annotations

import dataclasses
import math
import shlex
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import script
from scipy import stats

from swarm_abm import Params, decide, paper, sweep
from swarm_abm.params import LAW_FEEDBACK_K_DEFAULTS, PARAMETERS

ROOT = Path(__file__).resolve().parent.parent
BASE = Params.preset("kfamily", N=50, L=40.0, k=20)
CONTENDERS = (
    BASE,
    BASE.replace(k=7),
    BASE.replace(strategy="adaptive_k", k=10),
    BASE.replace(strategy="law_k", k=10),
    BASE.replace(strategy="adaptive_k", k=10, theta_target=0.7),
)


def test_every_contender_at_one_environment_and_replicate_gets_one_seed():
    seeds = {decide.paired_seed(p, 3) for p in CONTENDERS}
    assert len(seeds) == 1
    seed = seeds.pop()
    others = {
        decide.paired_seed(BASE, 4),
        decide.paired_seed(BASE.replace(L=41.0), 3),
        decide.paired_seed(BASE.replace(N=40), 3),
        decide.paired_seed(BASE.replace(v_target=0.3), 3),
        decide.paired_seed(BASE, 3, base_seed=7),
    }
    assert seed not in others and len(others) == 5
    # fresh for the map: no seed a sweep drew for any contender (base seed 0)
    assert seed not in {sweep.run_seed(p, r, 0) for p in CONTENDERS for r in range(10)}


def test_paired_contenders_start_alike_and_share_the_targets_first_steps():
    small = Params.preset("kfamily", N=10, L=12.0, k=3)
    rule = small.replace(strategy="adaptive_k", k=5)
    seed = decide.paired_seed(small, 0)
    same = decide.shared_start(seed, small, rule, steps=50)
    assert same["start"] and same["same_path_steps"] >= 1
    assert decide.shared_start(seed, small, small, steps=50) == {
        "start": True,
        "same_path_steps": 50,
    }
    # the check can fail: another arena starts elsewhere
    unpaired = decide.shared_start(seed, small, small.replace(L=12.5), steps=5)
    assert not unpaired["start"]


def test_a_paired_difference_has_students_interval():
    rng = np.random.default_rng(1)
    a, b = rng.normal(0.5, 0.05, 12), rng.normal(0.48, 0.05, 12)
    d = decide.Difference.of(a, b)
    diff = a - b
    assert d.n == 12
    assert d.mean == pytest.approx(diff.mean())
    assert d.sem == pytest.approx(stats.sem(diff))
    low, high = stats.t.interval(0.95, 11, loc=diff.mean(), scale=stats.sem(diff))
    assert (d.low, d.high) == (pytest.approx(low), pytest.approx(high))
    alone = decide.Difference.of([0.3])
    assert math.isnan(alone.sem) and alone.verdict(0.02) == "undecided"
    with pytest.raises(ValueError, match="lengths"):
        decide.Difference.of([1, 2], [1])
    with pytest.raises(ValueError, match="none"):
        decide.Difference.of([])


@pytest.mark.parametrize(
    ("mean", "sem", "n", "verdict", "wanted", "reason"),
    [
        (0.00, 0.005, 8, "below", 8, "decided"),  # well within a bar of 0.02
        (0.06, 0.005, 8, "above", 8, "decided"),  # clearly misses it
        (0.02, 0.010, 8, "undecided", 16, "running"),  # straddles: the next stage
        (0.02, 0.010, 32, "undecided", 64, "running"),
        (0.02, 0.004, 64, "undecided", 64, "cap"),  # its error is at the cap: stop
        (0.02, 0.010, 128, "undecided", 128, "ceiling"),  # the last stage
        (0.00, 0.001, 3, "below", 8, "running"),  # fewer than the first stage
    ],
)
def test_seeds_are_added_only_where_the_interval_straddles_the_bar(
    mean, sem, n, verdict, wanted, reason
):
    d = decide.Difference.from_moments(mean, sem, n)
    assert d.verdict(0.02) == verdict
    assert decide.seeds_wanted(d, 0.02) == wanted
    assert decide.stop_reason(d, 0.02) == reason


def test_an_average_over_densities_adds_their_variances():
    parts = [decide.Difference.from_moments(m, 0.01, 8) for m in (0.01, 0.03, -0.01)]
    mean = decide.mean_of(parts)
    assert mean.mean == pytest.approx(0.01)
    assert mean.sem == pytest.approx(math.sqrt(3) * 0.01 / 3)
    with pytest.raises(ValueError):
        decide.mean_of([])


def test_pairing_gain_is_what_the_shared_seed_explains():
    rng = np.random.default_rng(2)
    seed_effect = rng.normal(0, 0.1, 4000)
    a = seed_effect + rng.normal(0, 0.01, 4000)
    b = seed_effect + rng.normal(0, 0.01, 4000)
    assert decide.pairing_gain(a, b) > 0.95
    independent = decide.pairing_gain(rng.normal(0, 0.1, 4000), rng.normal(0, 0.1, 4000))
    assert abs(independent) < 0.1


def test_the_unbiased_ridge_reads_fresh_runs_at_k_star_only():
    ridge = pd.DataFrame({"N": [50, 50], "L": [30.0, 40.0], "k_star": [12, 20]})
    fresh = pd.DataFrame(
        {
            "N": [50, 50, 50, 50],
            "L": [30.0, 30.0, 30.0, 40.0],
            "k": [12, 12, 13, 7],
            "xi": [0.4, 0.6, 0.9, 0.1],
        }
    )
    out = decide.unbiased_ridge(ridge, fresh)
    assert out["xi_star_unbiased"].iloc[0] == pytest.approx(0.5)
    assert out["xi_star_unbiased_sem"].iloc[0] == pytest.approx(0.1)
    assert out["xi_star_unbiased_n"].tolist() == [2, 0]
    assert math.isnan(out["xi_star_unbiased"].iloc[1])


def test_on_a_known_landscape_the_fresh_estimate_is_unbiased_and_the_maximum_is_not():
    check = decide.synthetic_check(trials=20_000, seed=3)
    assert check.naive_bias > 0.015  # the winner's curse: max of 15 noisy means
    assert abs(check.unbiased_bias) < max(3 * check.unbiased_bias_sem, 1e-3)
    assert 0.93 <= check.coverage <= 0.97  # 95 % nominal; binomial sd 0.0015
    assert check.selection_loss >= 0
    # The map's seeds held out one at a time: k* chosen on one seed fewer reads a little low,
    # never high; its 3-fold interval is rough (it covers less than 95 %).
    assert -0.004 < check.held_out_bias < check.held_out_bias_sem
    assert 0.8 <= check.held_out_coverage <= 0.95


ADAPTIVE = decide.at_defaults(["adaptive_k"])


def _stored(env: decide.Environment, xi: dict[str, list[float]], steps: int) -> pd.DataFrame:
    rows = []
    for name, params in env.contenders(ADAPTIVE).items():
        for r, value in enumerate(xi[name]):
            rows.append({"key": decide.paired_run(params, r, steps).key, "xi": value})
    return pd.DataFrame(rows)


def test_a_rule_is_judged_on_the_seeds_it_shares_with_the_ridge():
    env = decide.Environment(N=50, L=40.0, rho=50 / 1600, k_star=20, fixed_k=12, bar=0.02)
    rng = np.random.default_rng(4)
    noise = rng.normal(0, 0.05, 8)  # the seed's effect, shared by every contender
    close = {
        decide.RIDGE: list(0.60 + noise),
        decide.FIXED: list(0.55 + noise + rng.normal(0, 0.002, 8)),
        "adaptive_k": list(0.60 + noise + rng.normal(0, 0.002, 8)),
    }
    (judged,) = decide.judge(_stored(env, close, 1000), env, ADAPTIVE, 1000)
    assert judged.shortfall.n == 8 and judged.verdict == "within"
    assert judged.over_fixed.mean == pytest.approx(0.05, abs=0.01)
    assert judged.gain > 0.9 and judged.wanted == 8
    assert judged.ridge.mean == pytest.approx(np.mean(close[decide.RIDGE]))
    straddling = close | {"adaptive_k": list(0.58 + noise + rng.normal(0, 0.03, 8))}
    (judged,) = decide.judge(_stored(env, straddling, 1000), env, ADAPTIVE, 1000)
    assert judged.verdict == "undecided" and judged.wanted == 16
    runs = decide.wanted_runs([judged], ADAPTIVE, 1000)
    assert len(runs) == 3 * 16  # every contender on the same 16 seeds
    assert {r.seed for r in runs} == {
        decide.paired_seed(env.contenders({})[decide.RIDGE], r) for r in range(16)
    }
    # a second rule, decided on 8 seeds, is not run on the 16 the first one wants
    two = ADAPTIVE | {"law_k": {"strategy": "law_k"}}
    decided = dataclasses.replace(judged, rule="law_k", wanted=8)
    runs = decide.wanted_runs([judged, decided], two, 1000)
    by = {name: p for name, p in env.contenders(two).items()}
    count = {name: sum(r.params == p for r in runs) for name, p in by.items()}
    assert count == {decide.RIDGE: 16, decide.FIXED: 16, "adaptive_k": 16, "law_k": 8}
    assert len({r.key for r in runs}) == len(runs) == 56
    (none,) = decide.judge(pd.DataFrame(columns=["key", "xi"]), env, ADAPTIVE, 1000)
    assert none.shortfall.n == 0 and none.wanted == decide.STAGES[0]


def _script():
    return script("batch/decide.py", "decide_script")


@pytest.mark.parametrize(
    ("argv", "says"),
    [
        (["--most-seeds", "3"], "--most-seeds: got 3"),
        (["--sizes", "1"], "--sizes: got [1]"),
        (["--processes", "0"], "--processes: got 0"),
        (["--sizez", "50"], "(did you mean --sizes?)"),
        (["--rules-from", "no/such.csv"], "--rules-from: cannot read no/such.csv"),
        (["--only", "law_k", "bounded"], "--only: no rule 'bounded'; rules: 'adaptive_k'"),
    ],
)
def test_bad_input_gets_one_line_and_status_2(argv, says, tmp_path, capsys):
    with pytest.raises(SystemExit) as stop:
        _script().main([*argv, "--out", str(tmp_path)])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and says in err
    assert err.startswith("decide: error:")
    assert not any(tmp_path.iterdir())  # nothing written


def test_only_keeps_the_rules_named_in_their_order():
    args = _script().parse(["--only", "law_k", "adaptive_k"])
    assert list(args.rules) == ["adaptive_k", "law_k"]
    assert list(_script().parse(["--only", "law_k"]).rules) == ["law_k"]


def test_rules_come_from_several_files_and_a_name_twice_is_one_line_and_status_2(tmp_path, capsys):
    rule = {"strategy": "law_feedback_k", "defaults": False, "score": 0.1, "law_gain": 0.9}
    for name, extra in (("one", {}), ("two", {"k_ceiling": "plateau"})):
        pd.DataFrame([{"rule": name, **rule, **extra}]).to_csv(tmp_path / f"{name}.csv")
    args = _script().parse(["--rules-from", str(tmp_path / "one.csv"), str(tmp_path / "two.csv")])
    assert args.rules["two (learned)"]["k_ceiling"] == "plateau"
    assert {"one (learned)", "adaptive_k", "law_k"} < set(args.rules)
    with pytest.raises(SystemExit) as stop:
        _script().parse(["--rules-from", str(tmp_path / "one.csv"), str(tmp_path / "one.csv")])
    err = capsys.readouterr().err
    assert stop.value.code == 2 and err.count("\n") == 1 and "names 'one (learned)' again" in err


def test_a_learned_rule_is_its_best_finalist_and_the_defaults_keep_their_runs():
    finalists = pd.DataFrame(
        {
            "rule": ["law_prior", "law_prior", "adaptive_k", "law_k", "law_k"],
            "strategy": ["law_feedback_k", "law_feedback_k", "adaptive_k", "law_k", "law_k"],
            "defaults": [False, False, False, True, False],
            "score": [0.08, 0.05, 0.04, 0.03, 0.06],
            "law_gain": [0.5, 0.9, float("nan"), float("nan"), float("nan")],
            "k_ceiling": [float("nan"), "plateau", float("nan"), float("nan"), float("nan")],
            "k_gain": [float("nan"), float("nan"), 90.0, float("nan"), float("nan")],
            "law_scale": [float("nan")] * 3 + [0.823, 0.7],
            "k_window": [float("nan"), float("nan"), 1899.0, float("nan"), float("nan")],
            "search_score": [0.1] * 5,  # not a parameter: left out
        }
    )
    # law_k's best finalist is its defaults: nothing learned, not judged as learned
    rules = _script().learned_rules(finalists)
    assert rules == {
        "law_prior (learned)": {
            "strategy": "law_feedback_k",
            # what the search ran from: the fields' defaults, not law_feedback_k's own
            **{name: PARAMETERS[name].default for name in LAW_FEEDBACK_K_DEFAULTS},
            "law_gain": 0.9,
            "k_ceiling": "plateau",  # a text constant, as read from the CSV
        },
        "adaptive_k (learned)": {"strategy": "adaptive_k", "k_gain": 90.0, "k_window": 1899},
    }
    assert isinstance(rules["adaptive_k (learned)"]["k_window"], int)  # a CSV's 1899.0
    with pytest.raises(ValueError, match="k_window"):
        _script().learned_rules(finalists.assign(k_window=1899.5))
    env = decide.Environment(N=50, L=40.0, rho=50 / 1600, k_star=20, fixed_k=12, bar=0.02)
    learned = env.contenders(rules)["law_prior (learned)"]
    assert learned.strategy == "law_feedback_k" and learned.law_gain == 0.9
    assert learned.k == paper.ADAPTING_START_K
    # A rule at its defaults is the run it was when the rules were strategy names: the
    # stored paired runs of N = 50 are found again.
    store = sweep.Store(ROOT / "docs" / "decide" / "runs.sqlite")
    defaults = env.contenders(_script().RULES)
    assert defaults["law_k"] == Params.preset(paper.KFAMILY_PRESET, N=50, L=40.0).replace(
        strategy="law_k", k=paper.ADAPTING_START_K
    )
    row = store.table().query("N == 50 and strategy == 'adaptive_k'").iloc[0]
    again = decide.Environment(50, float(row["L"]), 50 / row["L"] ** 2, 20, 12, 0.02)
    run = decide.paired_run(
        again.contenders(ADAPTIVE)["adaptive_k"], int(row["replicate"]), 100_000
    )
    assert run.key in store.keys()
    # law_feedback_k at its defaults is the adopted rule whose runs judged it
    adopted = decide.paired_run(again.contenders(_script().RULES)["law_feedback_k"], 0, 100_000)
    assert adopted.key in store.keys()


def test_the_drops_are_judged_on_the_figures_runs_where_the_ridge_after_is_in_transition():
    envs = decide.drop_environments(100_000)
    figure = paper.FIGURES["drops"]
    runs = {
        p
        for panel in figure.panels
        for _, points in panel.curve_points(False, Params.preset(figure.preset), 100_000)
        for p in points
    }
    for drop in paper.DROPS:
        points = [p for p in paper.drop_points(drop) if paper.in_transition(p.xi_star)]
        mine = [e for e in envs if e.drop == drop]
        assert 0 < len(points) < len(paper.drop_points(drop))  # some are outside
        assert [(e.rho, e.k_star, e.fixed_k) for e in mine] == [
            (p.rho_after, p.k_after, p.k_before) for p in points
        ]
        for env in mine:
            contenders = env.contenders(ADAPTIVE)
            # the ridge's k* after the drop and the k* before it are the figure's own runs
            assert contenders[decide.RIDGE] in runs and contenders[decide.FIXED] in runs
            assert contenders[decide.RIDGE].drop_step == 50_000
            assert env.bar == 0.02 and env.metric == "xi_after"
    assert {e.drop for e in envs} == set(paper.DROPS)
    assert decide.Environment(50, 40.0, 50 / 1600, 20, 12, 0.02).metric == "xi"


def test_after_a_drop_a_rule_is_judged_on_xi_after_the_drop():
    env = decide.Environment(40, 40.0, 20 / 1600, 19, 26, 0.02, "loss", (("failure_step", 500),))
    rng = np.random.default_rng(5)
    noise = rng.normal(0, 0.05, 8)
    rows = []
    for name, params in env.contenders(ADAPTIVE).items():
        after = {decide.RIDGE: 0.30, decide.FIXED: 0.20, "adaptive_k": 0.30}[name]
        for r in range(8):
            rows.append(
                {
                    "key": decide.paired_run(params, r, 1000).key,
                    "xi": 0.9 if name == "adaptive_k" else 0.5,  # before and after: not read
                    "xi_after": after + noise[r] + rng.normal(0, 0.002),
                }
            )
    (judged,) = decide.judge(pd.DataFrame(rows), env, ADAPTIVE, 1000)
    assert judged.verdict == "within" and judged.shortfall.n == 8
    assert judged.over_fixed.mean == pytest.approx(0.10, abs=0.01)
    assert judged.ridge.mean == pytest.approx(0.30 + noise.mean(), abs=0.002)


def test_the_stages_run_each_wanted_run_once_and_stop_when_nothing_new_is_wanted(tmp_path):
    small = Params.preset("kfamily", N=8, L=10.0, k=3)
    store = sweep.Store(tmp_path / "runs.sqlite")
    asked = []

    def wanted(table: pd.DataFrame) -> list[sweep.Run]:
        asked.append(len(table))
        seeds = 2 if len(table) == 0 else 3  # a second stage once the first is stored
        runs = [
            decide.paired_run(small.replace(k=k), r, 50) for k in (3, 3, 4) for r in range(seeds)
        ]
        return runs  # k = 3 twice: the same runs, run once

    assert decide.run_stages(store, wanted, processes=1, progress=False, name="t") == 6
    assert asked == [0, 4, 6] and len(store.table()) == 6
    assert decide.run_stages(store, wanted, processes=1, progress=False) == 0
    also = store.table()
    other = sweep.Store(tmp_path / "other.sqlite")
    assert decide.run_stages(other, wanted, processes=1, progress=False, also=also) == 0
    assert len(other.table()) == 0  # what the other store holds is not run again
    # a run both stores hold (each study ran it before the other had it) counts once
    other.add(also.iloc[:2].to_dict("records"))
    both = decide.stored(other, also)
    assert len(both) == 6 and both["key"].is_unique


def test_the_drops_study_resumes_and_writes_its_verdicts_per_drop(tmp_path, monkeypatch, capsys):
    script = _script()
    env = decide.Environment(12, 12.0, 6 / 144, 5, 4, 0.02, "loss", (("failure_step", 100),))
    monkeypatch.setattr(script, "STEPS", 200)  # the mechanics, not the science
    monkeypatch.setattr(decide, "drop_environments", lambda steps: [env])
    argv = ["--drops", "--most-seeds", "8", "--processes", "1", "--out", str(tmp_path)]
    assert script.main([*argv, "--no-progress"]) == 0
    table = pd.read_csv(tmp_path / "comparisons.csv")
    assert table[["drop", "N", "seeds"]].values.tolist() == [["loss", 12, 8]] * 3  # 3 rules
    stored = sweep.Store(tmp_path / "runs.sqlite").table()
    assert len(stored) == 5 * 8 and stored["xi_after"].notna().all()
    assert not (tmp_path / "ridge.csv").exists()
    assert (tmp_path / "shortfalls.png").stat().st_size > 0
    report = (tmp_path / "report.md").read_text()
    assert "after both density drops" in report and "| loss | 1 |" in report
    assert "over k* before" in report
    capsys.readouterr()
    assert script.main([*argv, "--no-progress"]) == 0
    assert "paired runs for" not in capsys.readouterr().out  # resumed: nothing run
    assert "run by this command: 0" in (tmp_path / "report.md").read_text()
    # the report's command is the one run (main's argv, not the process's: pytest's here)
    assert script.main([*argv, "--no-progress", "--only", "law_k", "adaptive_k"]) == 0
    command = "- command: python batch/decide.py " + shlex.join([*argv, "--no-progress"])
    assert command + " --only law_k adaptive_k\n" in (tmp_path / "report.md").read_text()


def test_a_size_part_run_says_over_how_many_of_its_densities_its_means_are():
    row = {
        "N": 150,
        "rho": 0.01,
        "seeds": 8,
        "shortfall": 0.01,
        "shortfall_sem": 0.004,
        "shortfall_low": 0.002,
        "shortfall_high": 0.018,
        "over_fixed": 0.02,
        "over_fixed_sem": 0.004,
        "verdict": "within",
        "stopped": "decided",
        "pairing_gain": 0.1,
    }
    part = pd.DataFrame([row, row | {"rho": 0.02}, row | {"rho": 0.03, "seeds": 0}])
    lines = _script()._rule_section(part, "bounded (learned)")
    assert any(line.startswith("| 150 | 2 of 3 | 2 | 0 | 0 |") for line in lines)
    lines = _script()._rule_section(part[:2], "bounded (learned)")
    assert any(line.startswith("| 150 | 2 | 2 | 0 | 0 |") for line in lines)


def test_the_runs_used_count_the_shared_contenders_once_and_each_rule_on_its_own_seeds():
    table = pd.DataFrame(
        {
            "N": [50] * 4,
            "L": [40.0, 40.0, 30.0, 30.0],
            "rule": ["adaptive_k", "law_k"] * 2,
            "seeds": [16, 8, 8, 8],
            "k_star": [20, 20, 12, 12],
            "fixed_k": [12, 12, 12, 12],  # at L = 30 the fixed k is k* itself: one contender
        }
    )
    rules = decide.at_defaults(["adaptive_k", "law_k"])
    text = "\n".join(_script()._allocation(table, rules))
    # L = 40: k* and the fixed k on 16 seeds, the rules on 16 and 8; L = 30: 8 + 8 + 8
    assert "80 paired runs over 2 densities" in text
    assert "the 16 seeds the most demanding one got would take 112" in text  # 16 x (4 + 3)
    assert _script()._allocation(table.iloc[:0], rules) == []
