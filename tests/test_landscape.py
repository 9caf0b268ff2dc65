"""The k-rho landscape: its grid, its analysis (on hand-made tables) and its drawing."""

import dataclasses
import itertools
import math
import re
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from swarm_abm import analysis, claims, figures, landscape, paper, phases, report
from swarm_abm.params import Params
from swarm_abm.sweep import expand, make_runs, run_chunk

ROOT = Path(__file__).resolve().parents[1]


def runs_table(rows):
    """A tidy table from (N, L, k, xi, theta) tuples, one run each."""
    frame = pd.DataFrame(rows, columns=["N", "L", "k", "xi", "theta"])
    frame["rho"] = frame["N"] / frame["L"] ** 2
    return frame


# -- the grid ----------------------------------------------------------------------------------


def test_each_size_has_25_log_spaced_densities_across_its_transition_and_a_few_either_side():
    for n in paper.LANDSCAPE_SIZES:
        rho = np.array(paper.landscape_densities(n))
        low, high = paper.LANDSCAPE_TRANSITION[n]
        inside = (rho >= low * (1 - 1e-9)) & (rho <= high * (1 + 1e-9))
        assert inside.sum() == 25
        assert (rho < low).sum() == paper.LANDSCAPE_BELOW and (rho > high).sum() >= 2
        assert np.allclose(np.diff(np.log(rho)), np.log(rho[1] / rho[0]))


def test_every_k_near_the_expected_ridge_is_run_and_none_above_n_minus_1():
    n = 50
    rho = paper.landscape_densities(n)[10]
    ks = paper.landscape_k(n, rho)
    guess = paper.ridge_guess(n, rho)
    near = [k for k in range(1, n) if abs(k - guess) <= 3]
    assert set(near) <= set(ks) and set(paper.LANDSCAPE_BASE_K[n]) <= set(ks)
    assert max(ks) <= n - 1
    outside = paper.landscape_densities(n)[0]  # below the transition: the coarse set only
    assert paper.landscape_k(n, outside) == sorted(paper.LANDSCAPE_BASE_K[n])


def test_the_landscape_is_a_catalogue_figure_of_the_grid_and_not_run_by_default():
    runs = paper.figure_runs(["landscape"])
    expected = sum(
        len(paper.landscape_k(n, rho))
        for n in paper.LANDSCAPE_SIZES
        for rho in paper.landscape_densities(n)
    )
    adapting = sum(len(paper.landscape_transition(n)) for n in paper.LANDSCAPE_SIZES)
    assert len(runs) == 3 * (expected + adapting * len(paper.LANDSCAPE_ADAPTING))
    assert {r.steps for r in runs} == {paper.PAPER_STEPS}
    for strategy in ("adaptive_k", "law_k"):
        assert sum(r.params.strategy == strategy for r in runs) == 3 * adapting == 300
    assert {r.params.N for r in runs} == set(paper.LANDSCAPE_SIZES)
    assert "landscape" in paper.FIGURES and "landscape" not in paper.DEFAULT_FIGURES


def _spans_every_k(n, densities, ratio):
    """At every density, N = n's map runs k = 1 and N - 1, no two neighbours further apart
    than ``ratio`` (or 4)."""
    for rho in densities:
        ks = paper.size_k(n, rho)
        assert ks[0] == 1 and ks[-1] == n - 1, rho
        assert all(b <= max(ratio * a, a + 4) for a, b in itertools.pairwise(ks)), rho


def test_the_unfitted_sizes_are_mapped_round_the_laws_k_and_not_run_by_default():
    runs = paper.figure_runs(["landscape_unfitted"])
    assert {r.params.N for r in runs} == set(paper.UNFITTED_SIZES) == {100, 150}
    densities = paper.size_densities(100)
    assert len(densities) == 8 and densities[0] == 0.005 and densities[-1] == 0.065
    ks = paper.size_k(100, 0.02)
    guess = 100 * 0.555 * (0.02 * 100) ** -0.527
    assert {1, 99} <= set(ks) and any(abs(k - guess) < 1 for k in ks)
    assert max(ks) <= 99 and len(ks) == len(set(ks))
    # N = 150 is mapped over all of 1..N-1 (at least 6 densities), not round the guess alone:
    # no two neighbouring k run there are more than 36 % (or 4) apart.
    wide = paper.size_densities(150)
    assert len(wide) == 9 >= 6
    _spans_every_k(150, wide, 1.36)
    adapting = [r for r in runs if r.params.strategy != "adaptive"]
    assert {r.params.strategy for r in adapting} == set(paper.LANDSCAPE_ADAPTING)
    assert len(adapting) == 3 * (8 + 9) * len(paper.LANDSCAPE_ADAPTING)
    assert "landscape_unfitted" not in paper.DEFAULT_FIGURES


def test_the_fit_sizes_are_one_of_the_landscapes_and_one_mapped_on_its_own():
    # The fit needs a ridge at each fit size: N = 30 is the landscape's, N = 70 its own map's,
    # which spans 1..N-1 at every density (no two neighbouring k more than 40 % or 4 apart)
    # and is not run by default.
    assert set(paper.FIT_SIZES) & set(paper.UNFITTED_SIZES) == set()
    assert [n for n in paper.FIT_SIZES if n in paper.LANDSCAPE_SIZES] == [30]
    runs = paper.figure_runs(["landscape_fit"])
    assert {r.params.N for r in runs} == {70}
    densities = paper.size_densities(70)
    assert len(densities) == 8 and densities[0] == 0.005 and densities[-1] == 0.07
    _spans_every_k(70, densities, 1.4)
    adapting = [r for r in runs if r.params.strategy != "adaptive"]
    assert len(adapting) == 3 * 8 * len(paper.LANDSCAPE_ADAPTING)
    assert {r.params.k for r in adapting} == {paper.ADAPTING_START_K}
    assert "landscape_fit" not in paper.DEFAULT_FIGURES
    # The unfitted sizes' runs are those they were (their keys are stored).
    assert len(paper.figure_runs(["landscape_unfitted"])) == 1101


def test_the_held_out_size_is_mapped_over_all_of_k_apart_from_every_other_map():
    # N = 200: no other map has it, it spans 1..N-1 at every one of its 7 densities (no two
    # neighbouring k more than 36 % or 4 apart) and is not run by default.
    mapped = {
        n for figure, sizes in paper.MAPS.items() if figure != "landscape_heldout" for n in sizes
    }
    assert paper.HELDOUT_SIZES == (200,) and not set(paper.HELDOUT_SIZES) & mapped
    runs = paper.figure_runs(["landscape_heldout"])
    assert {r.params.N for r in runs} == {200}
    densities = paper.size_densities(200)
    assert len(densities) == 7 >= 6 and (densities[0], densities[-1]) == (0.003, 0.055)
    _spans_every_k(200, densities, 1.36)
    adapting = [r for r in runs if r.params.strategy != "adaptive"]
    assert len(adapting) == 3 * 7 * len(paper.LANDSCAPE_ADAPTING)
    assert "landscape_heldout" not in paper.DEFAULT_FIGURES


def test_the_unseen_size_is_larger_than_every_other_map_and_spans_all_of_k():
    # N = 300: mapped for the rule after law_feedback_k, so no other map may hold it.
    mapped = {
        n for figure, sizes in paper.MAPS.items() if figure != "landscape_unseen" for n in sizes
    }
    assert paper.UNSEEN_SIZES == (300,) and min(paper.UNSEEN_SIZES) > max(mapped)
    runs = paper.figure_runs(["landscape_unseen"])
    assert {r.params.N for r in runs} == {300}
    densities = paper.size_densities(300)
    assert len(densities) == 7 and (densities[0], densities[-1]) == (0.0025, 0.05)
    _spans_every_k(300, densities, 1.36)
    adapting = [r for r in runs if r.params.strategy != "adaptive"]
    assert len(adapting) == 3 * 7 * len(paper.LANDSCAPE_ADAPTING)
    assert "landscape_unseen" not in paper.DEFAULT_FIGURES


# -- the analysis ------------------------------------------------------------------------------


def test_points_has_the_documented_columns_means_and_standard_errors():
    table = runs_table([(50, 10.0, 5, 0.2, 0.9), (50, 10.0, 5, 0.4, 0.7), (50, 10.0, 9, 0.5, 0.6)])
    points = landscape.points(table)
    assert tuple(points.columns) == landscape.COLUMNS
    first = points.iloc[0]
    assert (first["k"], first["n"], first["xi"]) == (5, 2, pytest.approx(0.3))
    assert first["xi_sem"] == pytest.approx(0.1) and first["rho"] == pytest.approx(0.5)
    assert math.isnan(points.iloc[1]["xi_sem"])
    backwards = landscape.points(runs_table([(50, 10.0, 9, 0.5, 0.6), (20, 10.0, 5, 0.2, 0.9)]))
    assert backwards["N"].tolist() == [20, 50] and backwards.index.equals(pd.RangeIndex(2))


def test_the_shipped_map_and_ridge_are_empty_or_unheld_where_the_package_lacks_their_files(
    tmp_path, monkeypatch
):
    def cleared():
        landscape.shipped_map.cache_clear()
        landscape.shipped_ridge.cache_clear()

    shipped = landscape.shipped_map()
    monkeypatch.setattr(landscape, "_data", lambda: tmp_path)
    cleared()
    try:
        assert landscape.shipped_map().empty
        assert tuple(landscape.shipped_map().columns) == landscape.COLUMNS
        assert landscape.shipped_ridge().empty
        shipped.to_csv(tmp_path / landscape.SHIPPED_MAP, index=False)  # the map, no ridge
        cleared()
        ridge = landscape.shipped_ridge()
        assert len(ridge) > 0 and (ridge["xi_star_unbiased_n"] == 0).all()
        assert ridge["xi_star_unbiased"].isna().all()
    finally:
        monkeypatch.undo()
        cleared()


def test_the_ridge_and_the_near_band_are_tidy_tables_in_rising_n_and_rho():
    # two widths of N = 50 and one of N = 20, stored in another order than the tables' own
    rows = [
        (n, width, k, xi, 0.5)
        for n, width in ((50, 10.0), (20, 12.0), (50, 20.0))
        for k, xi in ((3, 0.2), (5, 0.6))
        for _ in range(2)
    ]
    for table in (
        landscape.ridge(runs_table(rows), resamples=10),
        landscape.near_band(runs_table(rows), resamples=10),
    ):
        assert table["N"].tolist() == [20, 50, 50]
        assert table["rho"].tolist() == sorted(table["rho"][:1]) + sorted(table["rho"][1:])
        assert table.index.equals(pd.RangeIndex(3))  # row i is .loc[i]: a default index


def test_the_ridge_s_interval_of_xi_star_is_the_bootstrap_s_95_percent():
    # One k, 40 replicates: the bootstrap mean is close to Normal, its 2.5th and 97.5th
    # percentiles 1.96 of its standard deviations from the mean (not 1.81: a 93 % interval).
    values = np.linspace(0.1, 0.9, 40)
    row = landscape.ridge(runs_table([(50, 10.0, 5, v, 0.5) for v in values]), 20_000).iloc[0]
    spread = values.std() / math.sqrt(values.size)
    low, high = (
        (row["xi_star_low"] - values.mean()) / spread,
        (row["xi_star_high"] - values.mean()) / spread,
    )
    assert low == pytest.approx(-1.96, abs=0.07) and high == pytest.approx(1.96, abs=0.07)


def test_ridge_takes_the_best_k_and_a_clear_winner_has_a_point_interval():
    rows = [(50, 10.0, k, xi, 0.5) for k, xi in ((3, 0.2), (5, 0.6), (7, 0.3)) for _ in range(3)]
    ridge = landscape.ridge(runs_table(rows), resamples=200)
    row = ridge.iloc[0]
    assert row["k_star"] == 5 and row["xi_star"] == pytest.approx(0.6)
    assert (row["k_star_low"], row["k_star_high"]) == (5, 5)
    assert not row["edge"]


def test_ridge_intervals_span_two_k_the_seeds_cannot_tell_apart():
    rows = [(50, 10.0, 5, xi, 0.5) for xi in (0.50, 0.60, 0.55)]
    rows += [(50, 10.0, 6, xi, 0.4) for xi in (0.52, 0.58, 0.56)]
    rows += [(50, 10.0, 2, 0.1, 0.9)] * 3
    row = landscape.ridge(runs_table(rows), resamples=500).iloc[0]
    assert (row["k_star_low"], row["k_star_high"]) == (5, 6)
    assert row["theta_star_low"] == pytest.approx(0.4) and row["theta_star_high"] == 0.5


def test_the_bootstrap_draws_every_replicate_alike_an_outlier_first_or_last():
    # One k, ten seeds, one of them 1 and the others 0: a round's mean is Binomial(10, 0.1)
    # / 10, whose 95 % interval is 0..0.3 wherever the outlier is in the table.
    def interval(xis):
        row = landscape.ridge(runs_table([(50, 10.0, 5, xi, 0.5) for xi in xis])).iloc[0]
        return row["xi_star_low"], row["xi_star_high"]

    first, last = interval([1.0] + [0.0] * 9), interval([0.0] * 9 + [1.0])
    assert first == pytest.approx((0.0, 0.3)) and last == pytest.approx((0.0, 0.3))


def test_the_band_reaches_one_standard_error_of_the_mean_below_xi_star():
    # k* = 5: mean 0.55, SD 0.05 over 3 seeds, SE 0.029; k = 8's 0.51 lies 0.04 below
    rows = [(50, 10.0, 5, xi, 0.5) for xi in (0.50, 0.60, 0.55)]
    rows += [(50, 10.0, 8, 0.51, 0.5)] * 3
    row = landscape.ridge(runs_table(rows), resamples=10).iloc[0]
    assert (row["k_band_low"], row["k_band_high"], row["k_band_count"]) == (5, 5, 1)
    rows[-3:] = [(50, 10.0, 8, 0.53, 0.5)] * 3  # 0.02 below: inside
    row = landscape.ridge(runs_table(rows), resamples=10).iloc[0]
    assert (row["k_band_low"], row["k_band_high"], row["k_band_count"]) == (5, 8, 2)


def test_one_replicate_has_no_standard_error_so_the_band_is_k_star_alone():
    rows = [(50, 10.0, k, xi, 0.5) for k, xi in ((3, 0.2), (5, 0.6), (7, 0.59))]
    row = landscape.ridge(runs_table(rows), resamples=10).iloc[0]
    assert (row["k_band_low"], row["k_band_high"], row["k_band_count"]) == (5, 5, 1)


def test_held_out_xi_star_chooses_k_on_the_other_seeds_and_reads_the_held_out_one():
    # seeds x k; seed 0 lacks k = 2, so its fold (k* = 2 on seeds 1 and 2) gives no value.
    xi = np.array([[0.1, 0.3, np.nan], [0.2, 0.1, 0.5], [0.3, np.nan, 0.4]])
    mean, sem, n = landscape.held_out_best(xi)
    assert (float(mean), float(sem), int(n)) == pytest.approx((0.45, 0.05, 2))
    # The best mean is k = 2's 0.4, but its 0.9 is one seed's luck: without seed 0, k* = 2
    # reads 0.1; without seed 1, k* = 1 reads 0.1; without seed 2, k* = 2 reads 0.2.
    xi = np.array([[0.2, 0.4, 0.1], [0.3, 0.1, 0.9], [0.3, 0.4, 0.2]])
    mean, sem, n = landscape.held_out_best(np.stack([xi, xi[:, ::-1]]))  # two landscapes
    assert mean.tolist() == pytest.approx([0.4 / 3, 0.4 / 3])
    assert n.tolist() == [3, 3]
    assert sem[0] == pytest.approx(np.std([0.1, 0.1, 0.2], ddof=1) / 3**0.5)
    assert landscape.held_out_best(xi[:1]) == pytest.approx((np.nan, np.nan, 0), nan_ok=True)
    # A k with none of the other seeds is never chosen, even where every other k reads 0.
    zeros = np.array([[0.5, 0.0], [np.nan, 0.0], [np.nan, 0.0]])
    # Two seeds: each fold chooses k* on the one other seed (k = 0, then k = 1), reads 0.1.
    assert landscape.held_out_best(np.array([[0.1, 0.3], [0.2, 0.1]])) == pytest.approx(
        (0.1, 0.0, 2)
    )
    assert landscape.held_out_best(zeros) == pytest.approx((0.0, np.nan, 1), nan_ok=True)


def test_the_ridge_carries_xi_star_on_held_out_seeds_from_the_replicate_numbers():
    rows = [(50, 10.0, 5, xi, 0.5) for xi in (0.50, 0.60, 0.55)]
    rows += [(50, 10.0, 6, xi, 0.4) for xi in (0.72, 0.40, 0.56)]
    table = runs_table(rows).assign(replicate=[0, 1, 2, 0, 1, 2])
    row = landscape.ridge(table, resamples=10).iloc[0]
    assert row["xi_star"] == pytest.approx(0.56)  # k = 6's mean, above k = 5's 0.55
    # Folds: without seed 0, k* = 5 (0.575 > 0.48) reads 0.50; without 1, k* = 6 (0.64)
    # reads 0.40; without 2, k* = 6 (0.56 > 0.55) reads 0.56.
    assert row["xi_star_unbiased"] == pytest.approx((0.50 + 0.40 + 0.56) / 3)
    assert row["xi_star_unbiased_n"] == 3
    assert row["xi_star_unbiased_sem"] == pytest.approx(np.std([0.5, 0.4, 0.56], ddof=1) / 3**0.5)
    bare = landscape.ridge(runs_table(rows), resamples=10).iloc[0]  # no replicate numbers
    assert math.isnan(bare["xi_star_unbiased"]) and bare["xi_star_unbiased_n"] == 0


def test_a_best_k_at_the_top_of_the_k_run_but_below_n_minus_1_is_an_edge():
    rows = [(50, 10.0, k, xi, 0.5) for k, xi in ((3, 0.2), (5, 0.6))]
    assert landscape.ridge(runs_table(rows), resamples=10).iloc[0]["edge"]
    rows = [(50, 10.0, k, xi, 0.5) for k, xi in ((3, 0.2), (49, 0.6))]
    assert not landscape.ridge(runs_table(rows), resamples=10).iloc[0]["edge"]
    rows = [(50, 10.0, k, xi, 0.5) for k, xi in ((1, 0.6), (3, 0.2))]  # k = 1: no k below
    assert not landscape.ridge(runs_table(rows), resamples=10).iloc[0]["edge"]


def test_the_best_single_fixed_k_and_what_it_loses_against_the_ridge():
    # Two transition densities: k = 5 best at the first, k = 9 at the second; k = 9 is the
    # better single k on average (0.45 against 0.4); a third density is in the high phase.
    # k = 7 is run at the first only: no candidate, and the second density still counts.
    rows = [
        (50, 10.0, 5, 0.5, 0.5),
        (50, 10.0, 7, 0.45, 0.5),
        (50, 10.0, 9, 0.4, 0.5),
        (50, 20.0, 5, 0.3, 0.5),
        (50, 20.0, 9, 0.5, 0.5),
        (50, 5.0, 5, 0.99, 0.5),
        (50, 5.0, 9, 0.98, 0.5),
    ]
    table = runs_table(rows)
    fixed = landscape.fixed_k_loss(landscape.points(table), landscape.ridge(table, 10))[50]
    assert fixed.k == 9 and fixed.mean_xi == pytest.approx(0.45)
    assert fixed.loss.to_dict() == pytest.approx({50 / 400: 0.0, 50 / 100: 0.1})
    # N = 30 ran no k at both its transition densities: no fixed k, and N = 50 still has one
    table = runs_table([*rows, (30, 10.0, 5, 0.5, 0.5), (30, 20.0, 9, 0.4, 0.5)])
    assert set(landscape.fixed_k_loss(landscape.points(table), landscape.ridge(table, 10))) == {50}


def _ridge_of(law, scatter=0.0):
    """A ridge whose k* follows ``law(rho, n)`` for N = 20 .. 50 (Xi* 0.5).

    ``scatter``: each k* off the law by this factor in log, up and down in turn at each
    N's densities (a scatter of no N's own, whose per-N fits gain nothing by it).
    """
    rows = []
    for n in (20, 30, 40, 50):
        for i, rho in enumerate(np.geomspace(0.01, 0.08, 8)):
            k_star = law(rho, n) * math.exp(scatter * (-1) ** (i + n // 10))
            rows.append({"N": n, "rho": rho, "k_star": k_star, "xi_star": 0.5, "edge": False})
    return pd.DataFrame(rows)


@pytest.mark.parametrize("scatter", [0.0, 0.05], ids=["exact", "scattered"])
def test_a_law_that_holds_for_every_n_is_found_and_one_that_needs_n_is_not(scatter):
    # k*/N = 0.02 rho^-0.5: only the candidates with k*/N collapse it. Exact, both fits'
    # residuals are rounding and must not decide; scattered, they are the scatter.
    laws = landscape.law_search(_ridge_of(lambda rho, n: 0.02 * n * rho**-0.5, scatter))
    by_name = {(law.y, law.x): law for law in laws}
    assert by_name["k*/N", "rho"].collapses
    assert by_name["k*/N", "rho"].b == pytest.approx(-0.5, abs=0.05)
    assert not by_name["k*", "rho"].collapses
    assert laws[0].predict(0.04, 30) == pytest.approx(0.02 * 30 * 0.04**-0.5, rel=0.05)


def test_a_law_in_rho_n_is_found_in_rho_n():
    laws = landscape.law_search(_ridge_of(lambda rho, n: 0.02 * n * (rho * n) ** -0.5))
    by_name = {(law.y, law.x): law for law in laws}
    assert by_name["k*/N", "rho N"].collapses
    assert by_name["k*/N", "rho N"].b == pytest.approx(-0.5, abs=1e-6)


def test_a_law_collapses_a_scatter_up_to_its_bar_and_not_past_it():
    fitted = dict(y="k*/N", x="rho", a=0.0, b=-0.5, offsets={20: 0.0, 50: 0.0}, count=8)
    assert landscape.Law(rms=0.125, rms_per_n=0.1, **fitted).collapses
    at_bar = landscape.COLLAPSE * 0.1 + landscape.EXACT  # exactly at the bar: collapses
    assert landscape.Law(rms=at_bar, rms_per_n=0.1, **fitted).collapses
    offset = fitted | {"offsets": {20: 0.12 + landscape.EXACT, 50: 0.0}}  # an offset at rms
    assert landscape.Law(rms=0.12, rms_per_n=0.1, **offset).collapses
    assert not landscape.Law(rms=0.126, rms_per_n=0.1, **fitted).collapses
    off = fitted | {"offsets": {20: 0.13, 50: 0.0}}
    assert not landscape.Law(rms=0.12, rms_per_n=0.1, **off).collapses


def test_no_law_collapses_swarm_sizes_that_lie_off_each_other_in_every_form():
    # k* = c_N rho^-0.5 with c_N out of line with N (none of N^0, N^1, N^b takes it out).
    scale = {20: 3.0, 30: 1.0, 40: 4.0, 50: 1.5}
    laws = landscape.law_search(_ridge_of(lambda rho, n: scale[n] * rho**-0.5))
    assert not any(law.collapses for law in laws)


def test_a_k_sweep_is_a_density_with_at_least_8_k_run():
    rows = [(50, 10.0, k, 0.5, 0.5) for k in range(1, 9)]  # 8 k: a sweep
    rows += [(50, 20.0, k, 0.5, 0.5) for k in range(1, 8)]  # 7 k: a density curve's
    sweeps = landscape.k_sweeps(runs_table(rows))
    assert sweeps["L"].unique().tolist() == [10.0] and len(sweeps) == 8


def test_law_search_fits_every_n_with_three_placed_densities_and_no_n_with_two():
    ridge = _ridge_of(lambda rho, n: 0.02 * n * rho**-0.5)
    ridge = ridge.groupby("N").head(3)
    ridge = ridge[~((ridge["N"] == 20) & (ridge["rho"] == ridge["rho"].max()))]  # two of N = 20
    laws = landscape.law_search(ridge)
    assert {law.count for law in laws} == {9} and set(laws[0].offsets) == {30, 40, 50}


def test_law_search_leaves_out_densities_where_k_star_is_not_placed():
    ridge = _ridge_of(lambda rho, n: 0.02 * n * rho**-0.5)
    ridge.loc[0, "k_star"] = 19  # N = 20 at k = N - 1: still rising, no optimum
    ridge.loc[1, "edge"] = True
    assert len(landscape.law_points(ridge)) == len(ridge) - 2


# -- the drawing -------------------------------------------------------------------------------


def test_draw_writes_the_map_with_its_columns_and_the_report_lines(tmp_path):
    base = Params.preset("kfamily")
    grid = {n: paper.landscape_densities(n)[10:14] for n in (20, 30)}
    points = [
        p for n, rho in grid.items() for p in expand({"N": n, "rho": rho, "k": [2, 6, 12]}, base)
    ]
    rows = run_chunk(make_runs(points, 2, 300))
    table = pd.DataFrame(rows)
    # The map's runs are found by the figure's own grid: rebuild it to these points.
    name = "landscape_test"
    panels = tuple(
        paper.Panel(
            "k",
            "xi",
            {"N": n},
            ({"rho": tuple(paper.landscape_densities(n)[10:14]), "k": (2, 6, 12)},),
            {},
            ("landscape",),
        )
        for n in (20, 30)
    )
    paper.FIGURES[name] = paper.Figure("test", panels)
    try:
        result = analysis.analyse(name, table, steps=300)
    finally:
        del paper.FIGURES[name]
    figures.draw(result, tmp_path)
    report.write_tables(result, tmp_path)
    written = pd.read_csv(tmp_path / f"{name}.csv")
    assert tuple(written.columns) == landscape.COLUMNS and len(written) == 2 * 4 * 3
    assert (written["n"] == 2).all()
    for stem in (name, f"{name}_ridge", f"{name}_loss"):
        assert (tmp_path / f"{stem}.png").exists()
    lines = report.figure_lines(result)
    assert any(line.startswith("| N | rho | k* | near-optimal band") for line in lines)


# -- the claims on the map (both ways) ---------------------------------------------------------


def _map_runs(k_star, theta_star=lambda rho, n: 0.6):
    """k sweeps (k = 1..N-1) at 6 transition densities of N = 20, 30, 40: Xi peaks at k_star."""
    rows = []
    for n in (20, 30, 40):
        for rho in np.geomspace(0.01, 0.06, 6):
            best = k_star(rho, n)
            xi_star = 0.2 + 5 * rho  # 0.25 .. 0.5: the transition
            for k in range(1, n):
                xi = xi_star - 0.002 * (k - best) ** 2
                theta = theta_star(rho, n) + 0.01 * (best - k)
                rows.append((n, math.sqrt(n / rho), k, xi, theta))
    table = runs_table(rows)
    table["strategy"] = "adaptive"
    return table


def _verdict(check, runs):
    return claims.evaluate(check, runs).verdict


def test_theta_star_constant_holds_for_a_flat_ridge_and_fails_for_a_falling_one():
    def k_star(rho, n):
        return round(0.02 * n / rho**0.5)

    flat = _map_runs(k_star)
    assert _verdict(claims.theta_star_constant_across_the_map, flat) == claims.HOLDS
    falling = _map_runs(k_star, theta_star=lambda rho, n: 0.9 - 8 * rho)  # 0.82 .. 0.42
    assert _verdict(claims.theta_star_constant_across_the_map, falling) == claims.FAILS


def test_k_star_falls_holds_when_it_falls_and_fails_when_it_rises():
    falls = _map_runs(lambda rho, n: round(0.02 * n / rho**0.5))
    assert _verdict(claims.k_star_falls_across_the_map, falls) == claims.HOLDS
    rises = _map_runs(lambda rho, n: round(1 + 200 * rho * n / 40))
    assert _verdict(claims.k_star_falls_across_the_map, rises) == claims.FAILS


def test_the_law_holds_on_a_scattered_law_of_rho_n_and_fails_when_each_n_is_out_of_line():
    # A ridge has noise: k* on k*/N = 0.3 (rho N)^-0.5 times exp(+-0.1) along the densities
    # (on rounding alone the held-out errors would be rounding, which must not decide).
    densities = list(np.geomspace(0.01, 0.06, 6))

    def scattered(rho, n, scale=lambda n: 0.3):
        i = min(range(6), key=lambda j: abs(densities[j] - rho))
        return round(math.exp(0.1 * (-1) ** i) * scale(n) * n / (rho * n) ** 0.5)

    on_law = _map_runs(scattered)
    assert _verdict(claims.k_star_law, on_law) == claims.HOLDS
    out_of_line = _map_runs(lambda rho, n: scattered(rho, n, {20: 0.15, 30: 0.45, 40: 0.15}.get))
    assert _verdict(claims.k_star_law, out_of_line) == claims.FAILS


def test_the_map_claims_have_no_data_without_k_sweeps():
    runs = _map_runs(lambda rho, n: 5)
    density_curves = runs[runs["k"].isin((5, 10, 15))]  # three k per density: no sweep
    for check in (claims.theta_star_constant_across_the_map, claims.k_star_law):
        assert _verdict(check, density_curves) == claims.NO_DATA


def test_an_adapting_strategy_against_the_ridge_and_the_best_single_fixed_k():
    rows = [
        (50, 10.0, 5, 0.5, 0.5),
        (50, 10.0, 9, 0.4, 0.5),
        (50, 20.0, 5, 0.3, 0.5),
        (50, 20.0, 9, 0.5, 0.5),
    ]
    table = runs_table(rows)
    table["strategy"] = "adaptive"
    adapting = runs_table([(50, 10.0, 10, 0.49, 0.5), (50, 20.0, 10, 0.45, 0.5)])
    off_map = runs_table([(40, 10.0, 10, 0.3, 0.5)])  # no map of N = 40: passed over
    adapting = pd.concat([off_map, adapting], ignore_index=True)
    adapting["strategy"] = "adaptive_k"
    assert phases.adapts_k(adapting).all() and not phases.adapts_k(table).any()
    ridge = landscape.ridge(table, 10)
    (c,) = landscape.against_ridge(adapting, landscape.points(table), ridge)
    assert (c.N, c.strategy, c.fixed.k) == (50, "adaptive_k", 9)
    assert c.shortfall.to_dict() == pytest.approx({50 / 400: 0.05, 50 / 100: 0.01})
    assert not c.within_bar  # 0.05 short at rho = 0.125: more than N = 50's 0.02
    assert c.fixed_xi.mean() == pytest.approx(0.45) and c.xi.mean() == pytest.approx(0.47)


def test_without_a_k_run_at_every_transition_density_no_fixed_k_is_compared():
    # k = 1 at one width only, k = 5 at the other: no single fixed k ran at both.
    table = runs_table([(50, 10.0, 1, 0.5, 0.5), (50, 20.0, 5, 0.3, 0.5), (50, 20.0, 9, 0.4, 0.5)])
    table["strategy"] = "adaptive"
    adapting = runs_table([(50, 10.0, 10, 0.45, 0.5), (50, 20.0, 10, 0.35, 0.5)])
    adapting["strategy"] = "adaptive_k"
    ridge = landscape.ridge(table, 10)
    (c,) = landscape.against_ridge(adapting, landscape.points(table), ridge)
    assert c.fixed is None and c.fixed_xi.isna().all() and len(c.fixed_xi) == 2


def test_the_analysis_holds_the_adapting_strategies_against_its_own_ridge():
    table = _map_runs(lambda rho, n: 8)
    adapting = table[table["k"] == 8].assign(strategy="adaptive_k", xi=0.3)
    found = landscape.analyse(table, resamples=10, adapting=adapting)
    alone = landscape.against_ridge(adapting, found.points, found.ridge)
    assert [(c.N, c.strategy) for c in found.against] == [(c.N, c.strategy) for c in alone]
    for c, d in zip(found.against, alone, strict=True):
        pd.testing.assert_series_equal(c.shortfall, d.shortfall)
    assert landscape.analyse(table, resamples=10).against == []


def test_a_map_too_small_for_a_law_says_so_and_a_check_of_the_law_reads_it():
    two = _map_runs(lambda rho, n: round(0.02 * n / rho**0.5))
    two = two[two["N"] < 40]  # 2 N: a law search, but no held-out N to judge a form on
    found = landscape.analyse(two, resamples=10)
    assert found.judged == [] and found.law is None and found.laws
    assert found.no_law == "no law: 2 N with 3 densities where k* is placed, fewer than 3"
    drawn = {"landscape": types.SimpleNamespace(found=found)}  # the figure's result
    missing = claims.evaluate(claims.k_star_law, claims.Data(two, drawn))
    assert missing.verdict == claims.NO_DATA and found.no_law in missing.ours
    three = landscape.analyse(_map_runs(lambda rho, n: round(0.02 * n / rho**0.5)), 10)
    assert three.no_law == "" and three.law is not None
    one = landscape.analyse(two[two["N"] == 20], resamples=10)  # 1 N: not even a search
    assert one.laws == [] and one.free is None and one.law is None


def test_an_adapting_strategy_may_fall_short_by_0_02_at_n_50_and_0_03_at_the_others():
    def within(n, short):
        at = pd.Series([short], index=[0.05])
        return landscape.AgainstRidge(n, "adaptive_k", at, at, None, at).within_bar

    assert all(within(n, 0.015) for n in landscape.BAR)
    assert [n for n in landscape.BAR if within(n, 0.025)] == [40, 30, 20]
    assert not any(within(n, 0.035) for n in landscape.BAR)
    assert 100 not in landscape.BAR and within(100, 0.025) and not within(100, 0.035)  # 0.03


# -- the dashboard's panel ---------------------------------------------------------------------


@pytest.fixture
def shipped(monkeypatch):
    """A shipped landscape of N = 20 only: Xi = k / 19 at two densities."""
    from swarm_abm.dashboard import curves, drawing

    rows = [(20, k, rho, k / 19, 0.5) for rho in (0.01, 0.05) for k in (1, 5, 10, 19)]
    frame = pd.DataFrame(rows, columns=["N", "k", "rho", "xi", "theta"])
    # The dashboard reads the shipped map through the package's one reader.
    monkeypatch.setattr(landscape, "shipped_map", lambda: frame)
    for cached in (curves.shipped_landscape, drawing.landscape_svg):
        cached.cache_clear()
    yield drawing
    for cached in (curves.shipped_landscape, drawing.landscape_svg):
        cached.cache_clear()


def test_the_panel_draws_the_shipped_map_with_its_ridge_and_the_live_point(shipped):
    svg = shipped.landscape_svg(20)
    assert svg.startswith('<svg id="landscape"') and svg.count('class="cell"') == 8
    assert 'class="ridge"' in svg
    assert 'id="landscape-live"' in shipped.landscape_marker_svg(20, 0.02, 7.5)


def test_the_panel_draws_the_law_s_predicted_ridge_and_band_for_an_n_without_a_map(shipped):
    svg = shipped.landscape_svg(37)
    assert svg.startswith('<svg id="landscape" class="plot predicted"')
    assert 'class="ridge predicted"' in svg and 'class="band"' in svg
    assert "PREDICTED" in svg and "maps run for N = 20" in svg and 'class="cell"' not in svg
    fit, _ = landscape.shipped_law()
    lo, hi = shipped.landscape_axes(37)  # the rho N the law was fitted on
    assert (10**lo * 37, 10**hi * 37) == pytest.approx(fit.rho_n)
    assert 'id="landscape-live"' in shipped.landscape_marker_svg(37, 0.02, 5)


def test_the_live_point_says_when_it_lies_outside_the_drawn_range(shipped):
    inside = shipped.landscape_marker_svg(20, 0.02, 7.5)
    assert "outside" not in inside
    right = shipped.landscape_marker_svg(20, 0.5, 7.5)  # the map ends at rho = 0.05
    assert 'class="outside"' in right and "rho = 0.5: outside the drawn range (right)" in right
    left = shipped.landscape_marker_svg(20, 0.001, 7.5)
    assert "(left)" in left
    x = [float(re.search(r'cx="([\d.]+)"', m).group(1)) for m in (left, inside, right)]
    assert x[0] < x[1] < x[2]  # on the edges, either side of a point inside


def test_the_panel_axes_have_several_readable_rho_ticks_on_a_map_of_a_decade(shipped):
    ticks = shipped.log_ticks(math.log10(0.007), math.log10(0.075))
    assert ticks == pytest.approx([0.01, 0.02, 0.05])
    assert len(shipped.log_ticks(-4, 0)) == 5  # four decades: powers of ten only
    svg = shipped.landscape_svg(20)  # rho 0.01 .. 0.05
    labels = re.findall(r'text-anchor="middle">([\d.e-]+)</text>', svg)
    assert labels[:3] == ["0.01", "0.02", "0.05"]


def test_a_laws_offset_of_an_n_is_the_mean_residual_of_that_n():
    # N = 20's k* all e^0.3 above the law that the others follow exactly
    ridge = _ridge_of(lambda rho, n: 0.02 * n * rho**-0.5 * math.exp(0.3 * (n == 20)))
    (law,) = [w for w in landscape.law_search(ridge) if (w.y, w.x) == ("k*/N", "rho")]
    assert law.offsets[20] == pytest.approx(0.3 * 3 / 4)  # the fit takes up a quarter of it
    assert [law.offsets[n] for n in (30, 40, 50)] == pytest.approx([-0.3 / 4] * 3)


def test_the_free_law_finds_the_power_of_n():
    a, b, c, rms = landscape.free_law(_ridge_of(lambda rho, n: 0.02 * n**0.7 * rho**-0.4))
    assert (b, c, rms) == pytest.approx((-0.4, 0.7, 0.0), abs=1e-9)
    assert math.exp(a) == pytest.approx(0.02)
    three = pd.DataFrame(
        {"N": [20, 30, 30], "rho": [0.01, 0.01, 0.02], "k_star": [5, 6, 4], "edge": False}
    ).assign(xi_star=0.5)
    with pytest.raises(ValueError, match="need two N and four densities"):
        landscape.free_law(three)
    one = _ridge_of(lambda rho, n: 0.02 * n**0.7 * rho**-0.4).query("N == 30")
    with pytest.raises(ValueError, match="need two N and four densities"):
        landscape.free_law(one)  # eight densities, one N: no power of N to find
    four = _ridge_of(lambda rho, n: 0.02 * n**0.7 * rho**-0.4).query("N in (20, 30)")
    _, b, c, _ = landscape.free_law(four.groupby("N").head(2))  # two N, four densities: enough
    assert (b, c) == pytest.approx((-0.4, 0.7), abs=1e-9)


def test_a_law_needs_two_sizes_and_leaving_one_out_needs_three():
    one = _ridge_of(lambda rho, n: 0.02 * n * rho**-0.5).query("N == 30")
    with pytest.raises(ValueError, match="1 swarm sizes with 3 densities, need 2"):
        landscape.law_search(one)
    two = _bent_ridge().query("N in (20, 30)")
    with pytest.raises(ValueError, match="judge: 2 swarm sizes, need 3"):
        landscape.judge(_form("power"), two)


# -- the law that predicts a held-out N ----------------------------------------------------------


def _bent_ridge(scatter=0.0, slope=-0.8, x0=1.0, level=0.7):
    """k*/N = level max(1, rho N / x0)^slope at 10 densities of each N, scattered alternately."""
    rows = []
    for n in (20, 30, 40, 50):
        for i, x in enumerate(np.geomspace(0.3, 3.5, 10)):
            k_star = (
                n * level * max(1.0, x / x0) ** slope * math.exp(scatter * (-1) ** (i + n // 10))
            )
            rows.append({"N": n, "rho": x / n, "k_star": k_star, "xi_star": 0.5, "edge": False})
    return pd.DataFrame(rows)


def _form(name):
    return next(form for form in landscape.FORMS if form.name == name)


def test_a_form_is_not_fitted_on_no_more_densities_than_its_constants():
    two = _bent_ridge().iloc[:2]
    with pytest.raises(ValueError, match="fit_form: 2 densities for 2 constants"):
        landscape.fit_form(_form("power"), two)
    assert landscape.fit_form(_form("power"), _bent_ridge().iloc[:3]).dof == 1


def test_a_plateau_and_fall_is_fitted_with_its_break_its_level_and_its_slope():
    fit = landscape.fit_form(_form("plateau and fall"), _bent_ridge())
    level, slope = fit.coefficients
    assert math.exp(level) == pytest.approx(0.7, rel=0.02)
    assert slope == pytest.approx(-0.8, abs=0.03)
    assert math.exp(fit.log_x0) == pytest.approx(1.0, rel=0.05)  # the grid's resolution
    assert fit.rms < 0.01 and fit.dof == 40 - 3
    assert "max(1, rho N / " in fit.formula()  # its break at one rho N, not rho N^1


def test_a_late_fall_breaks_at_one_rho_n_to_the_third_and_is_adopted_where_the_sizes_say_so():
    # k* = 2 N^0.75 max(1, rho N^(1/3) / 0.07)^-0.9: the break moves to a higher rho N as N
    # grows (rho N = 0.07 N^(2/3): 0.52 at N = 20, 1.97 at N = 150), which no form with its
    # break at one rho N can follow.
    rows = []
    for n in (20, 30, 40, 50, 70, 100, 150):
        for i, rho in enumerate(np.geomspace(0.2, 5.0, 10) * 0.07 / n ** (1 / 3)):
            k_star = 2 * n**0.75 * max(1.0, rho * n ** (1 / 3) / 0.07) ** -0.9
            k_star *= math.exp(0.05 * (-1) ** (i + n // 10))
            rows.append({"N": n, "rho": rho, "k_star": k_star, "xi_star": 0.5, "edge": False})
    data = pd.DataFrame(rows)
    fit = landscape.fit_form(_form("late fall"), data)
    level, power, slope = fit.coefficients
    assert (math.exp(level), power, slope) == pytest.approx((2, 0.75, -0.9), rel=0.1)
    assert math.exp(fit.log_x0) == pytest.approx(0.07, rel=0.1)
    assert "rho N^0.333 / 0.07" in fit.formula()
    judged = landscape.judge_forms(data)
    assert landscape.adopt(judged).form.name == "late fall"
    plateau = next(j for j in judged if j.form.name == "plateau and fall")
    assert plateau.rms() > 2 * landscape.adopt(judged).rms()


def test_the_forms_in_k_star_over_n_and_in_k_star_recover_their_constants():
    # two slopes: k*/N = 0.5 (rho N)^-0.3 max(1, rho N)^-0.8 (a fraction of N)
    two = _bent_ridge(x0=1.0).assign(
        k_star=lambda d: (
            d["N"] * 0.5 * (d["rho"] * d["N"]) ** -0.3 * np.maximum(1.0, d["rho"] * d["N"]) ** -0.8
        )
    )
    fit = landscape.fit_form(_form("two slopes"), two)
    assert fit.rms < 0.02 and fit.coefficients[1:] == pytest.approx((-0.3, -0.8), abs=0.05)
    # N free: k* = 0.4 N^0.8 max(1, rho N)^-0.8 (k* itself, its power of N fitted)
    free = _bent_ridge(x0=1.0).assign(
        k_star=lambda d: 0.4 * d["N"] ** 0.8 * np.maximum(1.0, d["rho"] * d["N"]) ** -0.8
    )
    fit = landscape.fit_form(_form("plateau and fall, N free"), free)
    assert fit.rms < 0.02 and fit.coefficients[1:] == pytest.approx((0.8, -0.8), abs=0.05)
    assert math.exp(fit.coefficients[0]) == pytest.approx(0.4, rel=0.05)


def test_a_size_with_no_more_densities_than_constants_is_judged_but_not_fitted_alone():
    data = _bent_ridge(scatter=0.05)
    few = pd.concat([data[data["N"] != 20], data[data["N"] == 20].iloc[:2]])  # power: 2
    judged = landscape.judge(_form("power"), few)
    assert 20 not in judged.own.index.get_level_values("N") and len(judged.own) == 30
    assert len(judged.held_out) == 32  # N = 20's two densities are still predicted


def test_held_out_errors_are_those_of_the_fit_on_the_other_sizes():
    data = _bent_ridge(scatter=0.1)
    judged = landscape.judge(_form("power"), data)
    others = landscape.fit_form(_form("power"), data[data["N"] != 30])
    mine = data[data["N"] == 30]
    predicted, _ = others.log_k(mine["rho"], mine["N"])
    expected = np.log(mine["k_star"].to_numpy()) - predicted
    assert judged.held_out[judged.held_out.index.get_level_values("N") == 30].to_numpy() == (
        pytest.approx(expected)
    )
    assert judged.rms(30) == pytest.approx(np.sqrt(np.mean(expected**2)))
    # its prediction interval too (not the fit on every size's)
    _, low, high = others.interval(mine["rho"], mine["N"])
    at = judged.interval.loc[30]
    assert at["low"].to_numpy() == pytest.approx(low) and at["high"].to_numpy() == (
        pytest.approx(high)
    )
    k = mine["k_star"].to_numpy()
    assert judged.covered.loc[30].to_numpy().tolist() == ((k >= low) & (k <= high)).tolist()


def test_the_ridge_that_bends_adopts_the_plateau_and_one_that_does_not_the_power_law():
    bent = landscape.judge_forms(_bent_ridge(scatter=0.05))
    assert landscape.adopt(bent).form.name == "plateau and fall"
    power = next(j for j in bent if j.form.name == "power")
    assert power.rms() > 2 * landscape.adopt(bent).rms()  # the power law misses the bend
    straight = landscape.judge_forms(_bent_ridge(scatter=0.05, x0=0.01))  # no plateau in range
    assert landscape.adopt(straight).form.name == "power"  # the simplest predicts as well


def test_of_the_simplest_forms_near_the_best_adopt_takes_the_lower_held_out_error():
    def judged(name, squares):
        fit = types.SimpleNamespace(form=_form(name))
        return landscape.Judged(fit, pd.Series(np.sqrt(squares)), None, None)

    # Both of 3 constants; free power: error 0.01 +- 0.01; plateau and fall: 0.012 +- 0.
    free, plateau = judged("free power", [0.0, 0.02]), judged("plateau and fall", [0.012] * 2)
    assert free.mse == pytest.approx((0.01, 0.01)) and plateau.mse[1] == pytest.approx(0.0)
    assert landscape.adopt([free, plateau]) is free
    assert landscape.adopt([plateau, free]) is free
    assert landscape.adopt([plateau]) is plateau  # its error is its own bar: near itself
    # The bar is one SE above the lowest error, not above the form with the smallest SE:
    # power (2 constants, 0.02 +- 0) lies beyond free power's 0.01 + 0.005.
    free, power = judged("free power", [0.005, 0.015]), judged("power", [0.02] * 2)
    assert free.mse == pytest.approx((0.01, 0.005))
    assert landscape.adopt([free, power]) is free


def test_a_law_s_record_is_strict_json_with_its_break_or_none():
    import json

    power = landscape.fit_form(_form("power"), _bent_ridge(scatter=0.05))
    bent = landscape.fit_form(_form("plateau and fall"), _bent_ridge(scatter=0.05))
    record = landscape.law_record(power, {"by": "test"})
    assert record["log_x0"] is None  # no break: null, not NaN (which JSON has not)
    json.dumps(record, allow_nan=False)
    assert landscape.law_record(bent, {})["log_x0"] == bent.log_x0


def test_a_law_s_formula_gives_k_star_over_n_or_k_star_as_its_form_is_fitted():
    ridge = _ridge_of(lambda rho, n: 0.02 * n**0.7 * rho**-0.4)
    power = landscape.fit_form(_form("power"), ridge).formula()
    free = landscape.fit_form(_form("free power"), ridge).formula()
    assert power.startswith("k*/N = ") and "(rho N)^" in power
    assert free.startswith("k* = ") and "rho^-0.400 N^+0.700" in free


def test_the_prediction_interval_holds_the_scatter_and_the_fit_s_uncertainty():
    fit = landscape.fit_form(_form("plateau and fall"), _bent_ridge(scatter=0.1))
    assert fit.s == pytest.approx(0.1, rel=0.15)
    k, low, high = fit.interval([0.03], [40])
    t = stats_t(0.975, fit.dof)
    half = math.log(high[0] / k[0])
    assert half > t * fit.s  # the scatter, and more: the fit's own uncertainty
    assert half == pytest.approx(math.log(k[0] / low[0]))
    far_k, _, far_high = fit.interval([0.2], [100])  # rho N = 20: far past the data
    assert math.log(far_high[0] / far_k[0]) > half


def stats_t(q, dof):
    from scipy import stats

    return float(stats.t.ppf(q, dof))


def test_an_interval_from_three_sizes_covers_the_fourth_on_a_law_with_scatter():
    judged = landscape.judge(_form("plateau and fall"), _bent_ridge(scatter=0.1))
    assert judged.coverage() >= 0.9


def test_the_band_of_near_optimal_k_holds_every_k_within_a_standard_error_of_xi_star():
    # k = 5: 0.60 +- 0.01 (s.e.), k = 7: 0.595 (within), k = 3: 0.5 (not).
    rows = [(50, 10.0, 5, xi, 0.5) for xi in (0.59, 0.60, 0.61 + 0.0)]
    rows += [(50, 10.0, 7, 0.595, 0.5)] * 3 + [(50, 10.0, 3, 0.5, 0.5)] * 3
    row = landscape.ridge(runs_table(rows), resamples=50).iloc[0]
    assert (row["k_band_low"], row["k_band_high"], row["k_band_count"]) == (5, 7, 2)
    # Two replicates have a standard error too: 0.01 for 0.59 and 0.61.
    two = [(50, 10.0, 5, xi, 0.5) for xi in (0.59, 0.61)] + [(50, 10.0, 7, 0.595, 0.5)] * 2
    row = landscape.ridge(runs_table(two), resamples=50).iloc[0]
    assert (row["k_band_low"], row["k_band_high"]) == (5, 7)


def test_the_near_band_is_every_k_within_0_01_and_its_interval_what_the_seeds_allow():
    # k = 5 and 7 are equal on every seed: both in the band, and in every round. k = 9 is
    # 0.015 below on average but one of its seeds is 0.61: rounds that draw that seed twice
    # or more put 9 in the band, so the interval reaches it. k = 3 is far below on every seed.
    rows = [(50, 10.0, k, xi, 0.5) for k in (5, 7) for xi in (0.59, 0.60, 0.61)]
    rows += [(50, 10.0, 9, xi, 0.5) for xi in (0.57, 0.575, 0.61)]
    rows += [(50, 10.0, 3, 0.3, 0.5)] * 3
    row = landscape.near_band(runs_table(rows), resamples=2000).iloc[0]
    assert (row["near_low"], row["near_high"]) == (5, 7)
    assert (row["near_low_low"], row["near_high_high"]) == (5, 9)
    assert row["rho"] == pytest.approx(0.5)
    # With every seed of k = 9 at least 0.02 below the others', no round lets it in.
    steady = [r for r in rows if r[2] != 9] + [(50, 10.0, 9, xi, 0.5) for xi in (0.55, 0.56, 0.57)]
    row = landscape.near_band(runs_table(steady), resamples=2000).iloc[0]
    assert (row["near_low_low"], row["near_high_high"]) == (5, 7)


def test_ridge_gaps_are_the_k_near_k_star_not_run_and_more_seeds_where_k_star_is_unplaced():
    ridge = pd.DataFrame(
        [
            {
                "N": 20,
                "L": 20.0,
                "rho": 0.05,
                "k_star": 10,
                "xi_star": 0.5,
                "k_star_low": 9,
                "k_star_high": 11,
                "k_band_low": 10,
                "k_band_high": 10,
            },
            {
                "N": 30,
                "L": 25.0,
                "rho": 0.048,
                "k_star": 28,
                "xi_star": 0.4,
                "k_star_low": 16,  # 13 k wide: more than N / 3, unplaced
                "k_star_high": 29,
                "k_band_low": 20,
                "k_band_high": 29,
            },
            {
                "N": 30,
                "L": 99.0,
                "rho": 0.003,
                "k_star": 28,
                "xi_star": 0.05,
                "k_star_low": 1,
                "k_star_high": 29,
                "k_band_low": 1,
                "k_band_high": 29,
            },  # low phase: not asked
            {
                "N": 30,
                "L": 26.0,
                "rho": 0.044,
                "k_star": 15,
                "xi_star": 0.4,
                "k_star_low": 10,  # exactly N / 3 wide: placed
                "k_star_high": 20,
                "k_band_low": 14,
                "k_band_high": 16,
            },
            {
                "N": 20,
                "L": 15.0,
                "rho": 0.089,
                "k_star": 18,
                "xi_star": 0.5,
                "k_star_low": 17,
                "k_star_high": 19,
                "k_band_low": 18,
                "k_band_high": 19,
            },
            {
                "N": 20,
                "L": 14.0,
                "rho": 0.102,
                "k_star": 2,
                "xi_star": 0.8,
                "k_star_low": 1,  # 6 k wide: less than N / 3, placed
                "k_star_high": 7,
                "k_band_low": 1,
                "k_band_high": 3,
            },
        ]
    )
    table = pd.DataFrame(
        [(20, 20.0, k, 3) for k in (9, 10, 12)]
        + [(20, 20.0, 11, 2)]  # one seed short of SEEDS = 3
        + [(30, 25.0, k, 3) for k in (18, 20, 26, 28, 29)]
        + [(20, 14.0, 2, 3)]
        + [(30, 26.0, k, 3) for k in range(13, 18)]
        + [(20, 15.0, k, 3) for k in (16, 17, 18)],  # 19 = N - 1 not run
        columns=["N", "L", "k", "n"],
    )
    gaps = landscape.ridge_gaps(table, ridge)
    near = gaps[gaps["why"] == "near"]
    assert near[near["L"] == 14.0]["k"].tolist() == [1, 3, 4]  # k* = 2: from k = 1 to k* + 2
    assert near[near["L"] == 15.0]["k"].tolist() == [19]  # k* = 18: up to N - 1
    near = near[~near["L"].isin([14.0, 15.0])]
    assert near[near["N"] == 20]["k"].tolist() == [8, 11]  # within 2 of k* = 10
    assert near[near["N"] == 20]["runs"].tolist() == [3, 1]  # 11 needs one seed more
    assert near[near["N"] == 30]["k"].tolist() == [27]  # 26..29 run but 27 (30 is N)
    seeds = gaps[gaps["why"] == "seeds"]
    assert seeds["k"].tolist() == [20, 26, 28, 29] and (seeds["runs"] == landscape.SEEDS).all()
    # A width computed another way (sqrt(N / rho)) is the same point to 12 digits.
    width = 20.0 * (1 + 1e-14)
    assert landscape.at_point(table, 20, width)["k"].tolist() == [9, 10, 11, 12]
    assert landscape.at_point(table, 20, 20.0 * (1 + 1e-9)).empty


def test_every_n_of_the_map_has_its_bar_and_an_analysis_is_never_changed():
    assert set(landscape.BAR) == set(paper.LANDSCAPE_SIZES)
    analysis = landscape.Analysis(*[None] * len(dataclasses.fields(landscape.Analysis)))
    with pytest.raises(dataclasses.FrozenInstanceError):
        analysis.law = None  # computed once, then only read
    fit, _ = landscape.shipped_law()
    with pytest.raises(dataclasses.FrozenInstanceError):
        fit.sizes = (50,)  # nor is a law fitted
    with pytest.raises(dataclasses.FrozenInstanceError):
        landscape.Judged(fit, None, None, None).fit = None  # nor a form's judgement
    at = pd.Series([0.01], index=[0.05])
    against = landscape.AgainstRidge(50, "adaptive_k", at, at, None, at)
    with pytest.raises(dataclasses.FrozenInstanceError):
        against.N = 40  # nor a rule's comparison with the ridge
    law = landscape.law_search(_ridge_of(lambda rho, n: 0.02 * n * rho**-0.5))[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        law.b = 0.0  # nor a candidate law
    with pytest.raises(dataclasses.FrozenInstanceError):
        landscape.FORMS[0].per_n = False  # nor a form of the law
    fixed = landscape.FixedK(50, 10, at, 0.3, 0.31)
    with pytest.raises(dataclasses.FrozenInstanceError):
        fixed.k = 11  # nor the best fixed k


def test_a_residual_at_the_low_end_of_a_range_of_rho_n_is_in_that_range():
    index = pd.MultiIndex.from_tuples([(20, 0.04), (20, 0.075), (20, 0.125)], names=["N", "rho"])
    fit = types.SimpleNamespace(residuals=pd.Series([0.1, 0.2, 0.3], index=index))
    judged = landscape.Judged(fit, None, None, None)  # rho N = 0.8, 1.5 and 2.5 exactly
    assert judged.by_range() == {
        "0..0.8": pytest.approx(math.nan, nan_ok=True),
        "0.8..1.5": pytest.approx(0.1),
        "1.5..2.5": pytest.approx(0.2),
        ">= 2.5": pytest.approx(0.3),
    }


def test_a_map_runs_cpu_seconds_and_its_resamples_are_those_the_landscapes_pages_state():
    page = (ROOT / "docs" / "landscape.md").read_text().replace("\n", " ")
    runs, seconds = map(int, re.search(r"last resume ran (\d+) runs in (\d+) s", page).groups())
    assert landscape.RUN_SECONDS == pytest.approx(seconds * 2 / runs)  # on 2 cores
    report = (ROOT / "docs" / "landscape" / "report.md").read_text()
    assert f"({landscape.BOOTSTRAP} resamples of each point's seeds)" in report


# -- the best k for any swarm ------------------------------------------------------------------


def test_best_k_is_the_shipped_law_s_prediction_rounded_and_its_interval_rounded_outwards():
    fit, _ = landscape.shipped_law()
    k, low, high = (float(v[0]) for v in fit.interval(37 / 40**2, 37))
    best = landscape.best_k(37, 40)
    assert (best.k, best.low, best.high) == (round(k), math.floor(low), math.ceil(high))
    assert best.low <= best.k <= best.high and best.inside
    assert landscape.best_k(37, rho=37 / 40**2) == best
    assert landscape.best_k(N=37, L=40) == best  # by name, as the docs call it
    with pytest.raises(TypeError):
        landscape.best_k(37, None, 37 / 40**2)  # rho only by name: never taken for L


def test_the_plateau_ceiling_s_defaults_are_the_shipped_law_s_k_at_low_density():
    # law_feedback_k's "plateau" ceiling is A N^c, the shipped law below its break (to the
    # digits Params gives): a law shipped anew should move these defaults with it.
    fit, _ = landscape.shipped_law()
    defaults = Params()
    for n in (20, 50, 150):
        tiny = 1e-6 / n  # far below the break at any N
        law = float(fit.interval(tiny, n)[0][0])
        assert defaults.plateau_scale * n**defaults.plateau_exponent == pytest.approx(law, rel=2e-3)


def test_best_k_answers_outside_the_fitted_range_and_says_so_and_clips_to_1_to_n_minus_1():
    far = landscape.best_k(100, rho=0.045)
    assert not far.inside and 1 <= far.low <= far.k <= far.high <= 99
    for width in (1.0, 3.0):  # k* about 0.44 (below 1) and 1.52 (k*/N 0.76, above N - 1)
        tiny = landscape.best_k(2, width)
        assert (tiny.k, tiny.low, tiny.high) == (1, 1, 1) and not tiny.inside
    dense = landscape.best_k(10, 1.0)  # k* about 0.10, its interval below 1: all clipped to 1
    assert (dense.k, dense.low, dense.high) == (1, 1, 1)
    assert not landscape.best_k(30, rho=1.0).inside  # rho N = 30: the high phase
    fit, _ = landscape.shipped_law()
    for n in (fit.sizes[0], fit.sizes[-1]):  # the fitted sizes' ends are inside
        assert landscape.best_k(n, rho=1.0 / n).inside
    for end in fit.rho_n:  # and so are the fitted rho N's, where rho N is exactly the end
        exact = [n for n in fit.sizes if (end / n) * n == end]
        assert exact and landscape.best_k(exact[0], rho=end / exact[0]).inside


@pytest.mark.parametrize(
    "call",
    [
        lambda: landscape.best_k(1, 10.0),
        lambda: landscape.best_k(30.5, 10.0),
        lambda: landscape.best_k(30, 0.0),
        lambda: landscape.best_k(30, -3.0),
        lambda: landscape.best_k(30, 10.0, rho=0.3),
        lambda: landscape.best_k(30),
        lambda: landscape.best_k(30, rho=float("nan")),
    ],
    ids=["N<2", "N not whole", "L=0", "L<0", "both", "neither", "rho nan"],
)
def test_best_k_refuses_a_bad_swarm(call):
    with pytest.raises(ValueError):
        call()


@pytest.mark.parametrize("rho", [0.0, -0.5])
def test_best_k_refuses_a_density_that_is_not_positive(rho):
    with pytest.raises(ValueError, match=f"rho: got {rho}, expected a density > 0"):
        landscape.best_k(30, rho=rho)


def test_the_shipped_law_is_what_the_analysis_computes_from_the_shipped_ridge():
    from pathlib import Path

    from swarm_abm.params import MODEL_VERSION

    ridge = pd.read_csv(Path(__file__).parent.parent / "docs/landscape/landscape_ridge.csv")
    computed = landscape.adopt(landscape.judge_forms(ridge)).fit
    shipped, provenance = landscape.shipped_law()
    assert shipped.form == computed.form
    assert shipped.coefficients == pytest.approx(computed.coefficients, rel=1e-6)
    assert shipped.log_x0 == pytest.approx(computed.log_x0, rel=1e-6)
    assert shipped.covariance == pytest.approx(computed.covariance, rel=1e-6, abs=1e-12)
    assert (shipped.s, shipped.dof) == (pytest.approx(computed.s, rel=1e-6), computed.dof)
    assert shipped.sizes == computed.sizes
    assert shipped.rho_n == pytest.approx(computed.rho_n, rel=1e-6)
    assert provenance["model version"] == MODEL_VERSION
    assert {"made by", "date", "runs", "fitted on"} <= set(provenance)


def test_the_shipped_map_is_the_one_the_landscape_figure_wrote_with_its_errors():
    from pathlib import Path

    drawn = pd.read_csv(Path(__file__).parent.parent / "docs/landscape/landscape.csv")
    shipped = landscape.shipped_map()
    assert list(shipped.columns) == list(landscape.COLUMNS)  # xi_sem, theta_sem among them
    pd.testing.assert_frame_equal(shipped, drawn)


def test_shipping_copies_the_map_ridge_and_law_a_landscape_figure_wrote(tmp_path):
    drawn, package = tmp_path / "drawn", tmp_path / "package"
    drawn.mkdir()
    package.mkdir()
    (drawn / landscape.SHIPPED_MAP).write_text("N,k\n20,1\n")
    with pytest.raises(FileNotFoundError, match=r"landscape_ridge\.csv: not written"):
        landscape.ship(drawn, package)
    assert not any(package.iterdir())  # none is copied without the others
    (drawn / landscape.SHIPPED_RIDGE).write_text("N,L\n20,5.0\n")
    with pytest.raises(FileNotFoundError, match=r"landscape_law\.json: not written"):
        landscape.ship(drawn, package)
    assert not any(package.iterdir())
    (drawn / landscape.SHIPPED_LAW).write_text("{}")
    written = landscape.ship(drawn, package)
    names = [landscape.SHIPPED_MAP, landscape.SHIPPED_RIDGE, landscape.SHIPPED_LAW]
    assert sorted(p.name for p in written) == sorted(names)
    assert (package / landscape.SHIPPED_MAP).read_text() == "N,k\n20,1\n"


def test_the_best_k_command_prints_one_line(capsys):
    from swarm_abm.__main__ import main

    assert main(["best-k", "--N", "37", "--L", "40"]) == 0
    out = capsys.readouterr().out
    best = landscape.best_k(37, 40)
    assert out.count("\n") == 1
    assert f"best k = {best.k} (95% interval {best.low}..{best.high})" in out and "inside" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["--N", "1", "--L", "4"],
        ["--N", "30", "--L", "0"],
        ["--N", "30", "--L", "3", "--rho", "0.1"],
        ["--N", "30"],
        ["--L", "30"],
        ["--N", "thirty", "--L", "3"],
    ],
    ids=["N<2", "L=0", "both", "neither", "no N", "N not a number"],
)
def test_the_best_k_command_refuses_bad_input_in_one_line_with_status_2(argv, capsys):
    from swarm_abm.__main__ import main

    with pytest.raises(SystemExit) as exit_:
        main(["best-k", *argv])
    err = capsys.readouterr().err
    assert exit_.value.code == 2
    assert err.count("\n") == 1 and err.startswith("python -m swarm_abm best-k: error: ")


# -- figures that read -------------------------------------------------------------------------


def _label_boxes(fig, axis):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)  # the renderer's own bounding boxes of the labels
    canvas.draw()
    renderer = canvas.get_renderer()
    low, high = sorted(axis.get_view_interval())
    along = 0 if axis.axis_name == "x" else 1
    return [
        label.get_window_extent(renderer)
        for label in axis.get_ticklabels(which="both")
        if label.get_visible()
        and label.get_text()
        and low * (1 - 1e-9) <= label.get_position()[along] <= high * (1 + 1e-9)
    ]


def _overlapping(boxes):
    return [(a, b) for a, b in itertools.combinations(boxes, 2) if a.overlaps(b)]


@pytest.mark.parametrize(
    "limits", [(0.007, 0.08), (0.01, 0.1), (2e-4, 3.0), (0.3, 3.5), (0.022, 0.09)], ids=str
)
def test_log_axes_tick_labels_do_not_overlap(limits):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.2, 3.0))
    ax.plot(limits, limits)
    ax.set_xscale("log")
    ax.set_yscale("log")
    figures.readable_log_axes(fig)
    try:
        for axis in (ax.xaxis, ax.yaxis):
            boxes = _label_boxes(fig, axis)
            assert len(boxes) >= 2, "a log axis needs at least two labelled ticks"
            assert not _overlapping(boxes)
    finally:
        plt.close(fig)


def test_matplotlib_s_own_log_labels_overlap_on_the_map_s_range_so_the_check_can_fail():
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(4.2, 3.0))
    ax.plot((0.007, 0.08), (1, 2))
    ax.set_xscale("log")  # matplotlib's own labels: 2x10^-3 ... 6x10^-2
    try:
        assert _overlapping(_label_boxes(fig, ax.xaxis))
    finally:
        plt.close(fig)


def test_the_ridge_figure_s_log_axes_do_not_overlap_where_matplotlib_s_own_did(tmp_path):
    import matplotlib.pyplot as plt

    rows = [
        {
            "N": 50,
            "rho": rho,
            **{
                f"{c}{e}": v
                for c, v in (("k_star", 20), ("xi_star", 0.5), ("theta_star", 0.6))
                for e in ("", "_low", "_high")
            },
            "k_band_low": 18,
            "k_band_high": 22,
        }
        for rho in np.geomspace(0.02, 0.07, 8)  # within a decade: matplotlib labels 3x10^-2 ...
    ]
    seen = []
    real_save = figures._save
    figures._save = lambda fig, stem: (seen.append(fig), real_save(fig, stem))
    try:
        figures._ridge_panels(pd.DataFrame(rows), [50], {50: "k"}, "test", tmp_path / "ridge")
        fig = seen[0]
        for ax in fig.axes:
            boxes = _label_boxes(fig, ax.xaxis)
            assert len(boxes) >= 2 and not _overlapping(boxes)
    finally:
        figures._save = real_save
        plt.close("all")


@pytest.mark.parametrize(("count", "shape"), [(1, (1, 1)), (3, (2, 2)), (4, (2, 2)), (5, (3, 2))])
def test_a_figure_of_one_panel_per_n_is_a_grid_two_panels_wide(count, shape):
    import matplotlib.pyplot as plt

    fig, axes = figures.panel_grid(count, 4.0, 3.0)
    try:
        assert len(axes) == count and all(ax.get_visible() for ax in axes)
        rows, columns = shape
        assert len(fig.axes) == rows * columns
        assert sum(ax.get_visible() for ax in fig.axes) == count  # the rest hidden
        assert tuple(fig.get_size_inches()) == pytest.approx((4.0 * columns, 3.0 * rows))
    finally:
        plt.close(fig)
