import dataclasses
import math

import pandas as pd
import pytest

from swarm_abm import phases
from swarm_abm.params import Params


def runs_table(points):
    """A tidy table from (N, rho, k, xi, theta) tuples, one run each."""
    frame = pd.DataFrame(points, columns=["N", "rho", "k", "xi", "theta"])
    frame["rho_local"] = frame["rho"]
    frame["delta_rho"] = 0.0
    frame["strategy"] = "adaptive"
    return frame


def test_phase_of_xi_uses_the_documented_thresholds():
    assert phases.phase_of_xi(0.05) == "low"
    assert phases.phase_of_xi(phases.XI_LOW) == "transition"
    assert phases.phase_of_xi(phases.XI_HIGH) == "high"


def test_the_transition_is_the_phase_of_xi_from_xi_low_up_to_xi_high():
    xi = pd.Series([0.05, phases.XI_LOW, 0.5, phases.XI_HIGH])
    assert phases.in_transition(xi).tolist() == [False, True, True, False]
    assert [phases.phase_of_xi(x) == "transition" for x in xi] == phases.in_transition(xi).tolist()


def test_k_star_is_the_argmax_over_k_a_tie_going_to_the_smallest_k():
    assert phases.argmax_k([0.2, 0.5, 0.5, 0.1]) == 1
    assert phases.argmax_k([[0.1, 0.3], [0.4, 0.4]]).tolist() == [1, 0]
    # optimal_k reads it whatever order the runs come in: k = 10 and 20 tie, 10 is k*.
    table = runs_table([(50, 0.01, k, xi, 0.5) for k, xi in ((20, 0.6), (10, 0.6), (5, 0.2))])
    assert phases.optimal_k(table)["k_star"].tolist() == [10]


def test_a_maps_cells_along_log_rho_meet_halfway_and_end_as_far_out():
    assert phases.cell_edges([0.0, 1.0, 3.0]).tolist() == pytest.approx([-0.5, 0.5, 2.0, 4.0])


def test_crossing_interpolates_in_log_rho():
    rho = [0.001, 0.01, 0.1]
    assert phases.crossing(rho, [0.0, 0.0, 0.2], 0.1) == pytest.approx(math.sqrt(0.001))
    assert math.isnan(phases.crossing(rho, [0.0, 0.0, 0.05], 0.1))


def test_optimal_k_averages_replicates_and_takes_the_best_k_per_density():
    table = runs_table(
        [
            (50, 0.01, 5, 0.2, 0.9),
            (50, 0.01, 5, 0.4, 0.7),  # mean 0.3
            (50, 0.01, 10, 0.5, 0.6),
            (50, 0.1, 5, 0.9, 0.5),
            (50, 0.1, 10, 0.8, 0.3),
        ]
    )
    optima = phases.optimal_k(table)
    assert optima["rho"].tolist() == [0.01, 0.1]
    assert optima["k_star"].tolist() == [10, 5]
    assert optima["xi_star"].tolist() == pytest.approx([0.5, 0.9])
    assert optima["theta_star"].tolist() == pytest.approx([0.6, 0.5])
    assert optima["n_k"].tolist() == [2, 2]


def test_optimal_k_breaks_ties_towards_the_smallest_k():
    table = runs_table([(50, 0.01, 20, 0.5, 0.2), (50, 0.01, 5, 0.5, 0.8)])
    assert phases.optimal_k(table)["k_star"].tolist() == [5]


def test_crossover_region_spans_the_densities_where_the_best_k_swings():
    points = []
    # Largest k best at 0.01, a middle k at 0.02 and 0.03, the smallest best at 0.05 and 0.1;
    # at 0.001 nothing tracks and at 1.0 everything does: both lie outside the transition.
    best = {0.001: None, 0.01: 40, 0.02: 20, 0.03: 20, 0.05: 5, 0.1: 5, 1.0: None}
    level = {0.001: 0.01, 0.01: 0.3, 0.02: 0.5, 0.03: 0.6, 0.05: 0.7, 0.1: 0.9, 1.0: 1.0}
    for rho, k_best in best.items():
        for k in (5, 20, 40):
            xi = level[rho] - (0 if k == k_best or k_best is None else 0.05)
            points.append((50, rho, k, xi, 0.5))
    low, high = phases.crossover_region(runs_table(points))
    assert (low, high) == (0.02, 0.03)


def test_curve_boundaries_gives_each_curve_its_crossings():
    table = runs_table(
        [(50, r, k, xi, 0.5) for k in (5, 10) for r, xi in [(0.01, 0.0), (0.1, 0.5), (1.0, 1.0)]]
    )
    table.loc[table["k"] == 10, "xi"] = [0.2, 0.96, 1.0]
    bounds = phases.curve_boundaries(table)
    assert bounds["k"].tolist() == [5, 10]
    assert bounds["rho_transition"].iloc[1] == 0.01
    assert bounds["rho_high"].iloc[1] < bounds["rho_high"].iloc[0]


def test_k_star_segments_joins_consecutive_densities_of_equal_k_star():
    optima = pd.DataFrame(
        {
            "rho": [0.3, 0.1, 0.2, 0.4, 0.5],  # unsorted: sorted by rho first
            "k_star": [5, 10, 10, 5, 10],
            "xi_star": [0.6, 0.2, 0.4, 0.8, 0.9],
            "theta_star": [0.3, 0.1, 0.3, 0.5, 0.6],
        }
    )
    segments = phases.k_star_segments(optima)
    assert segments["rho_from"].tolist() == [0.1, 0.3, 0.5]
    assert segments["rho_to"].tolist() == [0.2, 0.4, 0.5]
    assert segments["k_star"].tolist() == [10, 5, 10]  # k* = 10 again: a new segment
    assert segments["xi_star"].tolist() == pytest.approx([0.3, 0.7, 0.9])
    assert segments["theta_star"].tolist() == pytest.approx([0.2, 0.4, 0.6])
    assert phases.k_star_segments(optima.iloc[:0]).empty


def test_adapts_k_reads_the_strategy_table():
    points = pd.DataFrame({"strategy": ["adaptive", "baseline", "adaptive_k"]})
    assert phases.adapts_k(points).tolist() == [False, False, True]


def test_crossing_counts_a_point_exactly_at_the_level_as_reached():
    rho = [0.001, 0.01, 0.1, 1.0]
    # Xi touches 0.1 at rho = 0.01 and stays there: the level is reached at 0.01, not 0.1.
    assert phases.crossing(rho, [0.0, 0.1, 0.1, 0.5], 0.1) == pytest.approx(0.01)
    assert math.isnan(phases.crossing(rho, [0.0, 0.05, 0.05, 0.05], 0.1))
    assert phases.crossing(rho, [0.0, 0.1, 0.0, 0.0], 0.1) == pytest.approx(0.01)
    assert phases.crossing(rho[::-1], [0.5, 0.1, 0.1, 0.0], 0.1) == pytest.approx(0.01)


def test_point_means_are_means_of_the_replicates_not_medians():
    table = runs_table([(50, 0.01, 5, 0.1, 0.9), (50, 0.01, 5, 0.2, 0.8), (50, 0.01, 5, 0.9, 0.1)])
    means = phases.point_means(table, ["N", "rho", "k"])
    assert means["xi"].tolist() == pytest.approx([0.4])
    assert means["theta"].tolist() == pytest.approx([0.6])
    assert means["n"].tolist() == [3]


def test_a_best_xi_of_exactly_xi_high_is_past_the_crossover():
    # k = 20 is best at 0.05 too, but with Xi* = 0.95 that density is in the high phase.
    best = {0.01: (40, 0.5), 0.02: (20, 0.7), 0.05: (20, phases.XI_HIGH), 0.1: (5, 0.99)}
    points = [
        (50, rho, k, xi if k == k_best else xi - 0.05, 0.5)
        for rho, (k_best, xi) in best.items()
        for k in (5, 20, 40)
    ]
    assert phases.crossover_region(runs_table(points)) == (0.02, 0.02)


def test_optimal_k_gives_exactly_its_documented_columns():
    table = runs_table([(50, 0.01, 5, 0.2, 0.9), (50, 0.01, 10, 0.5, 0.6)])
    optima = phases.optimal_k(table)
    assert list(optima.columns) == ["N", "rho", "k_star", "xi_star", "theta_star", "n_k"]
    assert optima.index.tolist() == [0]


def test_a_best_xi_of_exactly_xi_low_is_in_the_transition():
    best = {0.01: (20, phases.XI_LOW), 0.02: (20, 0.5), 0.05: (5, 0.8)}
    points = [
        (50, rho, k, xi if k == k_best else xi - 0.05, 0.5)
        for rho, (k_best, xi) in best.items()
        for k in (5, 20, 40)
    ]
    assert phases.crossover_region(runs_table(points)) == (0.01, 0.02)


def test_no_crossover_when_only_one_end_of_it_is_found():
    # k* is never the largest k, nor anything but the smallest: the low end only.
    points = [(50, rho, k, 0.5 - k / 100, 0.5) for rho in (0.01, 0.02) for k in (5, 20, 40)]
    low, high = phases.crossover_region(runs_table(points))
    assert math.isnan(low) and math.isnan(high)


def test_point_means_come_sorted_by_the_point():
    table = runs_table([(50, 0.1, 5, 0.9, 0.1), (20, 0.01, 5, 0.2, 0.8), (50, 0.01, 5, 0.4, 0.6)])
    means = phases.point_means(table, ["N", "rho"])
    assert list(zip(means["N"], means["rho"], strict=True)) == [(20, 0.01), (50, 0.01), (50, 0.1)]


def test_a_tables_runs_are_found_under_their_points_key_a_missing_value_as_none():
    once, other = Params(N=10, k=3, L=5.0), Params(N=10, k=4, L=5.0)
    rows = [
        dataclasses.asdict(p) | {"xi": xi} for p, xi in ((once, 0.5), (other, 0.1), (once, 0.7))
    ]
    table = pd.DataFrame(rows)
    # A store gives a parameter no run set (no failure) as NaN, where Params has None.
    unset = [name for name in table if table[name].isna().all()]
    table[unset] = table[unset].astype(float)
    assert unset and table[unset].isna().all().all()
    by_point = phases.runs_by_point(table)
    assert by_point[phases.point_key(once)]["xi"].tolist() == [0.5, 0.7]
    assert by_point[phases.point_key(other)]["xi"].tolist() == [0.1]
