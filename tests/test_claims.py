"""The claim checks on tables whose answer is known: each verdict can go either way."""

import dataclasses
import math

import numpy as np
import pandas as pd

from swarm_abm import claims
from swarm_abm.paper import PAPER_WIDTHS
from swarm_abm.params import Params


def table_of(points):
    """A sweep's tidy table from (Params, xi, theta) triples, one run each."""
    rows = []
    for p, xi, theta in points:
        rows.append(
            dataclasses.asdict(p)
            | {"replicate": 0, "seed": 0, "xi": xi, "theta": theta, "rho": p.rho}
            | {"rho_local": 2 * p.rho, "delta_rho": p.rho, "steps": 1, "engine": "fast"}
        )
    return pd.DataFrame(rows)


def logistic(rho, centre, top=1.0):
    return top / (1 + math.exp(-(math.log10(rho) - centre) / 0.15))


def density_curves(xi_of, theta_of=lambda xi: 1 - xi, ns=(20, 30, 40, 50), ks=(10, 15, 25)):
    return [
        (p, xi_of(p), theta_of(xi_of(p)))
        for n in ns
        for k in ks
        if k <= n - 1
        for p in [Params(N=n, k=k, L=L) for L in PAPER_WIDTHS[::4]]
    ]


def test_three_phases_hold_when_every_curve_spans_0_to_1_and_fail_when_it_stops_short():
    full = table_of(density_curves(lambda p: logistic(p.rho, -1.5)))
    short = table_of(density_curves(lambda p: logistic(p.rho, -1.5, top=0.9)))
    assert claims.three_phases(full).verdict == claims.HOLDS
    assert claims.three_phases(short).verdict == claims.FAILS


def test_transition_start_depends_on_N_only_when_the_curves_shift_with_N():
    same = table_of(density_curves(lambda p: logistic(p.rho, -1.5)))
    shifted = table_of(density_curves(lambda p: logistic(p.rho, -1.5 + (p.N - 20) / 30)))
    assert claims.transition_start_vs_N(same).verdict == claims.HOLDS
    assert claims.transition_start_vs_N(shifted).verdict == claims.FAILS


def test_theta_must_fall_as_xi_rises_within_the_transition():
    ks = (5, 15, 20, 35)
    falling = table_of(density_curves(lambda p: logistic(p.rho, -1.5), ns=(50,), ks=ks))
    rising = table_of(
        density_curves(lambda p: logistic(p.rho, -1.5), lambda xi: xi, ns=(50,), ks=ks)
    )
    assert claims.theta_falls_as_xi_rises(falling).verdict == claims.HOLDS
    assert claims.theta_falls_as_xi_rises(rising).verdict == claims.FAILS


def test_baseline_factor_is_the_ratio_of_the_densities_of_full_tracking():
    def world(decades):
        points = density_curves(lambda p: logistic(p.rho, -2.0), ns=(50,), ks=(10,))
        base = [
            (dataclasses.replace(p, strategy="baseline"), logistic(p.rho, -2.0 + decades), 0.5)
            for p, _, _ in points
        ]
        return table_of(points + base)

    far, near = claims.baseline_vs_adaptive(world(1.0)), claims.baseline_vs_adaptive(world(0.2))
    factor = float(far.ours.rsplit("a factor ", 1)[1].rstrip("."))
    assert far.verdict == claims.HOLDS and 9 < factor < 11  # one decade, interpolated
    assert near.verdict == claims.FAILS


def test_an_optimum_inside_the_k_range_that_grows_with_N():
    def world(peaked):
        points = []
        for n in (20, 30, 40, 50):
            for k in range(1, n):
                p = Params(N=n, k=k, L=math.sqrt(n / 0.0444))
                best = 0.3 * n  # k* and Xi* grow with N
                xi = (0.5 + n / 200 - ((k - best) / n) ** 2) if peaked else k / n
                points.append((p, xi, 0.5))
        return table_of(points)

    assert claims.optimum_per_size(world(peaked=True)).verdict == claims.HOLDS
    assert claims.optimum_per_size(world(peaked=False)).verdict != claims.HOLDS


def test_a_table_without_the_runs_gives_no_data_and_no_report_section():
    empty = table_of([(Params(N=10, k=3, L=5.0), 0.5, 0.5)])
    checked = claims.check_all(empty, published=False)
    assert len(checked) == len(claims.CHECKS) >= 19
    assert {c.verdict for c in checked} == {claims.NO_DATA}
    lines = claims.report_lines(checked[:2])
    assert lines[0].startswith("## The paper's claims, checked")
    assert sum(line.startswith("| ") for line in lines) == 2 + 1  # header + two rows


def test_runs_with_other_settings_are_left_out():
    points = density_curves(lambda p: logistic(p.rho, -1.5))
    other = [(dataclasses.replace(p, memory=5), 0.0, 1.0) for p, _, _ in points]
    table = table_of(points + other)
    assert len(claims.runs_of(table, Params())) == len(points)
    assert np.isfinite(table["xi"]).all()


def test_three_phases_fail_when_a_curve_tracks_at_the_papers_low_boundary():
    early = table_of(density_curves(lambda p: logistic(p.rho, -3.5)))  # Xi ~0.5 at rho = 3e-4
    late = table_of(density_curves(lambda p: logistic(p.rho, -0.3)))  # short of 0.95 at 0.32
    assert claims.three_phases(early).verdict == claims.FAILS
    assert claims.three_phases(late).verdict == claims.FAILS


def test_theta_must_fall_by_enough_not_only_monotonically():
    ks = (5, 15, 20, 35)
    xi = lambda p: logistic(p.rho, -1.5)  # noqa: E731
    flat = table_of(density_curves(xi, lambda x: 1 - 0.05 * x, ns=(50,), ks=ks))
    assert claims.theta_falls_as_xi_rises(flat).verdict == claims.FAILS


def k_sweep(xi_of, theta_of=lambda n, k: 1 - k / n, rho=0.0444):
    return table_of(
        [
            (p, xi_of(n, k), theta_of(n, k))
            for n in (20, 30, 40, 50)
            for k in range(1, n)
            for p in [Params(N=n, k=k, L=math.sqrt(n / rho))]
        ]
    )


def test_theta_scaling_with_k_over_N_passes_for_a_function_of_k_over_N_only():
    of_ratio = k_sweep(lambda n, k: 0.5, lambda n, k: 1 - k / n)
    of_k = k_sweep(lambda n, k: 0.5, lambda n, k: max(0.0, 1 - k / 20))
    assert claims.theta_scales_with_k_over_N(of_ratio).verdict == claims.HOLDS
    assert claims.theta_scales_with_k_over_N(of_k).verdict != claims.HOLDS


def test_fig8_xi_must_rise_with_k_for_every_N():
    rising = k_sweep(lambda n, k: k / 100, rho=0.02)
    falling = k_sweep(lambda n, k: 1 - k / 100, rho=0.02)
    assert claims.xi_rises_with_k_at_low_density(rising).verdict == claims.HOLDS
    assert claims.xi_rises_with_k_at_low_density(falling).verdict == claims.FAILS


def test_theta_star_constant_only_when_the_optima_explore_alike():
    def world(theta_star_of):
        points = []
        for rho, best in ((0.08, 10), (0.056, 15), (0.041, 20)):
            for k in range(2, 41):
                p = Params(N=50, k=k, L=math.sqrt(50 / rho))
                theta = theta_star_of(rho) if k == best else 0.5
                points.append((p, 0.9 - abs(k - best) / 100, theta))
        return table_of(points)

    assert claims.theta_star_constant(world(lambda rho: 0.6)).verdict == claims.HOLDS
    assert claims.theta_star_constant(world(lambda rho: 10 * rho)).verdict == claims.FAILS
    assert claims.k_star_falls_with_rho(world(lambda rho: 0.6)).verdict == claims.HOLDS


def test_every_claim_is_evaluated_on_the_shipped_published_files():
    rows = claims.check_all(table_of([(Params(N=10, k=3, L=5.0), 0.5, 0.5)]))
    decided = [r for r in rows if r.published_verdict != claims.NO_DATA]
    assert len(decided) >= 12  # the N = 50 density files, the k sweeps, Fig. 4c, Fig. A1
    # A bar that fails on the paper's own data is a wrong bar.
    assert all(r.published_verdict != claims.FAILS for r in rows)
    figures = {r.figure for r in decided}
    assert {"Fig. 3", "Fig. 4c", "Fig. 7", "Fig. A1"} <= figures


def test_claims_read_their_grid_from_the_figure_catalogue():
    assert claims.values("fig3", "k") == [5, 15, 20, 35]
    assert claims.values("fig7", "N") == [20, 30, 40, 50]
    assert [c["rho"] for c in claims.grid("fig4", 2)] == [0.080, 0.056, 0.041]
