import math

import pandas as pd
import pytest

from swarm_abm import phases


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
