"""batch/law.py: the law refitted on every size mapped, judged on the sizes it left out."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import script

from swarm_abm import decide, landscape, sweep

ROOT = Path(__file__).resolve().parents[1]


def _script():
    return script("batch/law.py", "law_script")


def test_the_near_optimal_band_is_every_k_within_0_01_its_interval_or_the_ridges_band():
    law = _script()

    def runs(xi_of_k):
        rows = [(k, xi) for k, xis in xi_of_k.items() for xi in xis]
        return pd.DataFrame(
            {"N": 50, "L": 40.0, "k": [k for k, _ in rows], "xi": [x for _, x in rows]}
        ).assign(theta=0.5)

    steady = runs({5: [0.40] * 3, 10: [0.495] * 3, 15: [0.50] * 3, 20: [0.489] * 3, 25: [0.3] * 3})
    ridge = pd.DataFrame({"N": [50], "L": [40.0], "k_band_low": [15], "k_band_high": [15]})
    assert law.bands(steady, ridge)[["near_low", "near_high"]].values.tolist() == [[10, 15]]
    wide = ridge.assign(k_band_low=5, k_band_high=25)  # the standard error reaches further
    assert law.bands(steady, wide)[["near_low", "near_high"]].values.tolist() == [[5, 25]]
    # k = 20's seeds scatter: rounds that draw its 0.53 twice put it in the band.
    noisy = runs({5: [0.40] * 3, 10: [0.495] * 3, 15: [0.50] * 3, 20: [0.46, 0.47, 0.53]})
    assert law.bands(noisy, ridge)[["near_low", "near_high"]].values.tolist() == [[10, 20]]


def test_a_miss_is_read_off_the_held_out_error_and_the_bar_allows_one_of_each():
    law = _script()
    index = pd.MultiIndex.from_tuples([(50, 0.01), (50, 0.02), (50, 0.04)], names=["N", "rho"])
    banded = pd.DataFrame(
        {
            "N": [50] * 3,
            "rho": [0.01, 0.02, 0.04],
            "k_star": [30, 20, 10],
            "near_low": [25, 18, 9],
            "near_high": [35, 22, 11],
            "xi_star": [0.3, 0.5, 0.8],
            "edge": [False] * 3,
            # k*'s own interval: 20's reaches the law's interval (23..39), 10's not (11..13)
            "k_star_low": [28.0, 17.0, 9.0],
            "k_star_high": [33.0, 23.0, 10.0],
        }
    )
    # held-out errors log k* - log(law's k): the law says 30, 30 and 10
    held_out = pd.Series(np.log([30 / 30, 20 / 30, 10 / 10]), index=index)
    covered = pd.Series([True, False, False], index=index)
    interval = pd.DataFrame({"low": [23.0, 23.0, 11.0], "high": [39.0, 39.0, 13.0]}, index=index)

    class Fake:
        form = landscape.FORMS[0]

    judged = Fake()
    judged.held_out, judged.covered, judged.interval = held_out, covered, interval
    table = law.misses([judged], banded)
    assert table["law_k"].tolist() == pytest.approx([30, 30, 10])
    assert table["band_miss"].tolist() == [False, True, False]
    assert table["interval_miss"].tolist() == [False, True, True]
    assert table["interval_decided"].tolist() == [False, False, True]
    assert table[["law_low", "law_high"]].iloc[2].tolist() == [11.0, 13.0]
    (verdict,) = law.verdicts(table).itertuples()
    assert (verdict.band, verdict.interval, verdict.decided, verdict.densities) == (1, 2, 1, 3)
    assert not verdict.clears  # two interval misses: one more than the bar allows
    # k* = 20 at 17..23 meets the law's 23..39 at 23 exactly: undecided, not a miss
    edge = banded.assign(k_star_high=[33.0, 22.9, 10.0])
    assert law.misses([judged], edge)["interval_decided"].tolist() == [False, True, True]
    lines = law._interval_lines(table)
    assert "| 50 | 0.02 | 20 (17..23) | 30.0 (23.0..39.0) | undecided |" in lines
    assert "| 50 | 0.04 | 10 (9..10) | 10.0 (11.0..13.0) | misses |" in lines
    assert lines[-1].startswith("Decided misses a size: at most 1 (N = 50)")
    none = law._interval_lines(table.assign(interval_miss=False))
    assert none[-1].startswith("None:")


def test_a_size_without_a_map_is_one_line_and_status_2(capsys):
    with pytest.raises(SystemExit) as stop:
        _script().main(["--sizes", "20", "33"])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--sizes: no map of N = 33" in err


def test_the_unseen_size_is_fitted_only_when_named():
    law = _script()
    assert 300 in law.MAPPED and 300 not in law.SIZES
    assert set(law.SIZES) | {300} == set(law.MAPPED)
    assert law.parse(["--sizes", "300"]).sizes == [300]


@pytest.mark.slow
def test_on_three_mapped_sizes_it_writes_the_law_in_the_shipped_format(tmp_path, capsys):
    assert _script().main(["--sizes", "20", "30", "40", "--out", str(tmp_path)]) == 0
    fit = landscape.law_of_record(json.loads((tmp_path / "law.json").read_text()))
    assert fit.sizes == (20, 30, 40)
    table = pd.read_csv(tmp_path / "misses.csv")
    assert set(table["N"]) == {20, 30, 40}
    assert table.groupby("form").size().nunique() == 1  # every form judged at each density
    assert len(set(table["form"])) == len(landscape.FORMS)
    report = (tmp_path / "report.md").read_text()
    assert "N = 20: 756 of 756" in report and (tmp_path / "collapse.png").stat().st_size > 0


def test_the_xi_lost_at_the_law_s_k_is_read_between_the_k_run_against_xi_star_held_out():
    law = _script()
    index = pd.MultiIndex.from_tuples([(50, 0.02)], names=["N", "rho"])
    banded = pd.DataFrame(
        {
            "N": [50],
            "L": [50**0.5 / 0.02**0.5],
            "rho": [0.02],
            "k_star": [20],
            "near_low": [18],
            "near_high": [22],
            "xi_star": [0.52],
            "xi_star_unbiased": [0.50],
            "edge": [False],
            "k_star_low": [18.0],
            "k_star_high": [22.0],
        }
    )
    # k run 10, 20, 30 at that width, and 20 at another width that must not be read
    L = banded["L"].iloc[0]
    points = pd.DataFrame(
        {"N": 50, "L": [L, L, L, 30.0], "k": [30, 10, 20, 20], "xi": [0.30, 0.40, 0.52, 0.9]}
    )

    class Fake:
        form = landscape.FORMS[0]

    judged = Fake()
    # the law says 25.2: rounded to 25, halfway between k = 20 (0.52) and k = 30 (0.30)
    judged.held_out = pd.Series(np.log([20 / 25.2]), index=index)
    judged.covered = pd.Series([True], index=index)
    judged.interval = pd.DataFrame({"low": [20.0], "high": [31.0]}, index=index)
    (row,) = law.misses([judged], banded, points).itertuples()
    assert row.xi_at_law_k == pytest.approx(0.41)
    assert row.xi_lost == pytest.approx(0.50 - 0.41)  # against Xi* held out, not the map's 0.52
    assert "xi_lost" not in law.misses([judged], banded).columns


def _paired_table(law, env, law_k, loss, scatter, seeds=8):
    """Stored runs of k* and the law's k on ``seeds`` paired seeds: the law's Xi ``loss`` lower,
    each seed's pair apart by a scatter of ``scatter`` (common to a seed: the pairing)."""
    both = law.contenders(env, law_k)
    rng = np.random.default_rng(1)
    shared, own = rng.normal(0.4, 0.05, seeds), rng.normal(0, scatter, seeds)
    rows = [
        (decide.paired_run(both[decide.RIDGE], r, law.STEPS).key, shared[r]) for r in range(seeds)
    ]
    rows += [
        (decide.paired_run(both[law.LAW_K], r, law.STEPS).key, shared[r] - loss + own[r])
        for r in range(seeds)
    ]
    return pd.DataFrame(rows, columns=["key", "xi"])


ENV = decide.Environment(N=50, L=40.0, rho=50 / 1600, k_star=20, fixed_k=15, bar=0.01)


def test_the_law_s_k_meets_k_star_on_its_seeds_and_a_miss_is_decided_against_0_01():
    law = _script()
    both = law.contenders(ENV, 30)
    assert (both[decide.RIDGE].k, both[law.LAW_K].k) == (20, 30)
    assert both[decide.RIDGE] == ENV.contenders({})[decide.RIDGE]  # batch/decide.py's run
    same = [decide.paired_seed(p, r) for p in both.values() for r in range(3)]
    assert same[:3] == same[3:]
    stages = (8, 16, 32)
    far = law.paired(_paired_table(law, ENV, 30, 0.05, 0.005), ENV, 30, stages)
    assert (far["verdict"], far["reason"], far["shortfall"].n) == ("misses", "decided", 8)
    assert far["shortfall"].mean == pytest.approx(0.05, abs=0.01)
    near = law.paired(_paired_table(law, ENV, 30, 0.0, 0.002), ENV, 30, stages)
    assert near["verdict"] == "within"
    straddles = law.paired(_paired_table(law, ENV, 30, 0.01, 0.03), ENV, 30, stages)
    assert straddles["shortfall"].sem > decide.SEM_CAP  # not at the cap: more seeds
    assert (straddles["verdict"], straddles["wanted"]) == ("undecided", 16)
    none = law.paired(pd.DataFrame(columns=["key", "xi"]), ENV, 30, stages)
    assert (none["reason"], none["wanted"]) == ("running", 8)


def test_the_paired_stage_runs_the_seeds_wanted_once_and_started_again_runs_nothing(
    tmp_path, monkeypatch
):
    law = _script()
    small = decide.Environment(N=12, L=12.0, rho=12 / 144, k_star=5, fixed_k=4, bar=0.01)
    monkeypatch.setattr(law, "STEPS", 200)  # the mechanics, not the science
    monkeypatch.setattr(law, "DECIDED", tmp_path / "none.sqlite")
    monkeypatch.setattr(law, "environments", lambda maps, table: [(small, 7)])
    args = law.parse(["--paired", "--most-seeds", "8", "--out", str(tmp_path), "--no-progress"])
    args.processes = 1
    decided = law.decide_paired(None, None, args)
    assert tuple(decided.columns) == law.PAIRED_COLUMNS
    assert decided[["N", "k_star", "law_k", "seeds"]].values.tolist() == [[12, 5, 7, 8]]
    stored = sweep.Store(tmp_path / "runs.sqlite").table()
    assert sorted(stored["k"].value_counts().items()) == [(5, 8), (7, 8)]
    again = law.decide_paired(None, None, args)
    assert len(sweep.Store(tmp_path / "runs.sqlite").table()) == 16
    pd.testing.assert_frame_equal(decided, again)


def test_a_bad_paired_option_is_one_line_and_status_2(capsys):
    for argv, message in (
        (["--most-seeds", "4"], "--most-seeds: got 4, expected >= 8"),
        (["--processes", "0"], "--processes: got 0, expected an integer >= 1"),
    ):
        with pytest.raises(SystemExit) as stop:
            _script().parse(argv)
        assert stop.value.code == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and message in err


def test_only_band_misses_are_decided_each_against_0_01_at_the_law_s_rounded_k(monkeypatch):
    law = _script()
    other = decide.Environment(N=50, L=30.0, rho=50 / 900, k_star=12, fixed_k=15, bar=0.02)
    at_bar = dataclasses.replace(ENV, bar=0.02)  # batch/decide.py's bar for N = 50
    monkeypatch.setattr(law.decide, "environments", lambda maps, sizes: [at_bar, other])
    table = pd.DataFrame(
        {
            "N": [50, 50],
            "rho": [50 / 1600, 50 / 900],
            "law_k": [26.6, 14.2],
            "band_miss": [True, False],
        }
    )
    assert law.environments(None, table) == [(dataclasses.replace(ENV, bar=0.01), 27)]
