"""The claim checks on small hand-made tables whose answer is known.

Every check of :data:`swarm_abm.claims.CHECKS` has a table on which it holds, one on which it
is partly true and one on which it fails (:data:`WORLDS`), and each asserts the exact verdict;
a check added without its three tables fails :func:`test_every_claim_has_a_table_for_each_verdict`.
"""

import dataclasses
import math
import re
import types

import numpy as np
import pandas as pd
import pytest

from swarm_abm import analysis, claims, landscape, phases, report
from swarm_abm import table as tables
from swarm_abm.paper import FIGURES, PAPER_WIDTHS
from swarm_abm.params import Params

WIDTHS = PAPER_WIDTHS[::4]
"""32 of the paper's widths: rho from 2.5e-4 to 3.2 for N = 50."""


def table(points, xi, theta=lambda p: 0.5, rho_local=lambda p: 2 * p.rho):
    """A sweep's tidy table: one run per Params, its metrics functions of the Params."""
    rows = []
    for p in points:
        local = rho_local(p)
        rows.append(
            dataclasses.asdict(p)
            | {"replicate": 0, "seed": 0, "xi": xi(p), "theta": theta(p), "rho": p.rho}
            | {"rho_local": local, "delta_rho": local - p.rho, "steps": 1, "engine": "fast"}
        )
    return pd.DataFrame(rows)


def density(ns=(20, 30, 40, 50), ks=(10, 15, 25), strategies=("adaptive",), n_locals=(6,)):
    """Density curves: every N, k (k <= N - 1), strategy and n_local along :data:`WIDTHS`."""
    return [
        Params(N=n, k=k, L=L, strategy=s, n_local=m)
        for n in ns
        for k in ks
        if k <= n - 1
        for s in strategies
        for m in n_locals
        for L in WIDTHS
    ]


def along_k(rho, ns=(20, 30, 40, 50), ks=None):
    """k sweeps at density ``rho``: k = 1..N-1 (or ``ks``) for each N."""
    return [
        Params(N=n, k=k, L=math.sqrt(n / rho))
        for n in ns
        for k in (ks if ks is not None else range(1, n))
        if k <= n - 1
    ]


def logistic(rho, centre, width=0.15, top=1.0):
    """A sigmoid in log10 rho: half of ``top`` at rho = 10^centre."""
    return top / (1 + math.exp(-(math.log10(rho) - centre) / width))


def xi_of(p):
    """The plain density curve: Xi reaches 0.1 at rho ~ 0.015 and 0.95 at 0.1."""
    return logistic(p.rho, -1.5)


# -- one world per claim and verdict ---------------------------------------------------------

N50_K4 = {"ns": (50,), "ks": (5, 15, 20, 35)}  # Figs. 2, 3
N50_K5 = {"ns": (50,), "ks": (5, 10, 20, 30, 40)}  # Fig. 4a, b


def _three_phases(top_of):
    return table(density(), lambda p: logistic(p.rho, -1.5, top=top_of(p)))


def _transition_start(shift_of):
    return table(density(), lambda p: logistic(p.rho, -1.5 + shift_of(p)))


def _clustering(clusters):
    """Xi of every k; rho_L / rho rises with Xi for the k that ``clusters``, else flat."""
    return table(
        density(**N50_K4),
        xi_of,
        rho_local=lambda p: p.rho * (1 + 4 * xi_of(p) * clusters(p.k)),
    )


def _theta_falls(falls):
    """Theta = 1 - Xi for the k that ``falls``, Theta = Xi for the others."""
    return table(density(**N50_K4), xi_of, lambda p: 1 - xi_of(p) if falls(p.k) else xi_of(p))


def _by_width(width_of):
    """A sigmoid per k, all centred at rho = 0.01, of a width that depends on k."""
    return table(density(**N50_K5), lambda p: logistic(p.rho, -2, width=width_of(p.k)))


def _theta_extremes(theta_35, theta_5):
    return table(
        density(**N50_K4),
        xi_of,
        lambda p: theta_35(p) if p.k == 35 else theta_5(p) if p.k == 5 else 0.5,
    )


def _low_k_explores(up_to):
    """Theta falls with k at the densities below ``up_to``, rises with k above."""
    return table(density(**N50_K5), xi_of, lambda p: 1 - p.k / 50 if p.rho < up_to else p.k / 50)


def _crossover_partly():
    """k = 5 and 10 cross where neither tracks (rho ~ 1e-3); k = 20 crosses both at Xi ~ 0.5."""

    def xi(p):
        wiggle = (0.03 if p.rho < 1e-3 else -0.03 if p.rho < 2e-3 else 0.0) if p.k == 10 else 0.0
        return 0.05 + 0.95 * logistic(p.rho, -2, width=0.3 if p.k == 20 else 0.1) + wiggle

    return table(density(ns=(50,), ks=(5, 10, 20)), xi)


def _fig4c(best_of, theta_star_of):
    """Xi peaked along k at ``best_of(rho)``, Theta* there; Theta 0.5 elsewhere."""
    points = [
        Params(N=50, k=k, L=math.sqrt(50 / rho))
        for rho in (0.08, 0.056, 0.041)
        for k in range(2, 41)
    ]
    return table(
        points,
        lambda p: 0.9 - abs(p.k - best_of(round(p.rho, 3))) / 100,
        lambda p: theta_star_of(round(p.rho, 3)) if p.k == best_of(round(p.rho, 3)) else 0.5,
    )


def _explore_by_N(theta_of_N):
    return table(density(ks=(25,)), xi_of, lambda p: theta_of_N[p.N])


def _theta_k_over_N(theta):
    return table(along_k(0.0444), lambda p: 0.5, theta)


def _optimum_plateau():
    """Xi rises to a plateau at k0 (falling with N) and stays: no interior optimum, and
    smaller swarms have the higher best Xi and the higher k*."""
    k0 = {20: 15, 30: 12, 40: 10, 50: 8}
    return table(along_k(0.0444), lambda p: (0.9 - p.N / 200) * min(p.k, k0[p.N]) / k0[p.N])


def _peaked(best, loss, n_scale=lambda n: 1.0):
    """Xi peaked at k* = ``best(N)``, falling beyond it by ``loss(N, k)``; Xi* grows with N."""

    def xi(p):
        rise = p.k / best(p.N) if p.k <= best(p.N) else 1.0
        return (0.5 + p.N / 200) * rise - (loss(p.N, p.k) * n_scale(p.N) if p.k > best(p.N) else 0)

    return table(along_k(0.0444), xi)


def _below_k_star(rising_of):
    """Xi = k / 100 up to k* = 10 + N / 5 for the N that ``rising_of``, else a zigzag."""

    def xi(p):
        best = 10 + p.N // 5
        if p.k > best:
            return best / 100 - (p.k - best) / 200
        if p.k == best or rising_of(p.N):
            return p.k / 100
        return 0.05 + 0.02 * (p.k % 2)

    return table(along_k(0.0444), xi)


def _low_density_k(rises):
    """At rho = 0.02, Xi rises with k for the N that ``rises``, falls with k for the others."""
    return table(along_k(0.02), lambda p: p.k / 100 if rises(p.N) else 1 - p.k / 100)


def _baseline(decades, baseline_floor=0.0):
    """Adaptive reaches full tracking ``decades`` below the baseline (in log10 rho)."""
    adaptive = density(ns=(50,), ks=(10,))
    baseline = density(ns=(50,), ks=(10,), strategies=("baseline",))

    def xi(p):
        if p.strategy == "adaptive":
            return logistic(p.rho, -2.0)
        return max(baseline_floor, logistic(p.rho, -2.0 + decades))

    return table(adaptive + baseline, xi)


def _local_by_n(excess_of):
    """rho_L / rho = 1 + excess_of[n_local] at every density."""
    return table(
        density(ns=(50,), ks=(20,), n_locals=(3, 4, 6, 10, 16)),
        xi_of,
        rho_local=lambda p: p.rho * (1 + excess_of[p.n_local]),
    )


def _larger_near_high(sign_of_k):
    """Larger N shifted to lower density (tracks better) where ``sign_of_k`` is +1."""
    return table(density(), lambda p: logistic(p.rho, -1.5 - sign_of_k(p.k) * (p.N - 20) / 300))


HOLDS, PARTLY, FAILS = claims.HOLDS, claims.PARTLY, claims.FAILS


def _map(k_star, theta_star=lambda rho, n: 0.6, xi_star=lambda rho: 0.2 + 5 * rho):
    """The k-rho map's claims: k sweeps (k = 1..N-1) at 6 transition densities of N = 20..40.

    Xi* is ``xi_star`` (0.25 .. 0.5 by default) and Theta* ``theta_star`` at k*.
    """
    points, peak = [], {}
    for n in (20, 30, 40):
        for rho in np.geomspace(0.01, 0.06, 6):
            for p in [Params(N=n, k=k, L=math.sqrt(n / rho)) for k in range(1, n)]:
                points.append(p)
                peak[p] = (k_star(rho, n), theta_star(rho, n))
    return table(
        points,
        lambda p: xi_star(p.rho) - 0.002 * (p.k - peak[p][0]) ** 2,
        lambda p: peak[p][1] + 0.01 * (peak[p][0] - p.k),
    )


def _xi_wide(rho):
    return 0.1 + 14 * rho  # Xi* 0.24 .. 0.94: the whole transition


def _theta_flat_above(rho, n):
    """Theta* falling over the lower transition (by 0.26) and flat at Xi* >= 0.5."""
    return 0.6 + max(0.0, 0.5 - _xi_wide(rho))


def _theta_falling(rho, n):
    return 0.9 - 0.5 * _xi_wide(rho)  # 0.78 .. 0.43: falls everywhere


def _falling(rho, n):
    return round(0.3 * n / (rho * n) ** 0.5)  # on the law's form: k*/N = 0.3 (rho N)^-0.5


def _scatter(rho):
    """A factor exp(+-0.1), alternating along the map's 6 densities (a ridge's own noise)."""
    i = round(math.log(rho / 0.01) / math.log(6) * 5)
    return math.exp(0.1 * (-1) ** i)


def LAW_HOLDS(rho, n):
    return round(_scatter(rho) * 0.3 * n / (rho * n) ** 0.5)


def LAW_PARTLY(rho, n):
    return round(_scatter(rho) * {20: 0.3, 30: 0.3, 40: 0.36}[n] * n / (rho * n) ** 0.5)


def LAW_FAILS(rho, n):
    return round(_scatter(rho) * {20: 0.15, 30: 0.45, 40: 0.15}[n] * n / (rho * n) ** 0.5)


WORLDS_MAP = {
    "theta_star_constant_across_the_map": {
        HOLDS: lambda: _map(_falling),
        PARTLY: lambda: _map(_falling, lambda rho, n: 0.9 - 8 * rho if n == 40 else 0.6),
        FAILS: lambda: _map(_falling, lambda rho, n: 0.9 - 8 * rho),
    },
    "k_star_falls_across_the_map": {
        HOLDS: lambda: _map(_falling),
        PARTLY: lambda: _map(
            lambda rho, n: round(1 + 5 * rho * n) if n == 40 else _falling(rho, n)
        ),
        FAILS: lambda: _map(lambda rho, n: round(1 + 5 * rho * n)),
    },
    "theta_star_constant_where_it_can_hold": {
        HOLDS: lambda: _map(_falling, _theta_flat_above, _xi_wide),
        PARTLY: lambda: _map(
            _falling,
            lambda rho, n: _theta_falling(rho, n) if n == 40 else _theta_flat_above(rho, n),
            _xi_wide,
        ),
        FAILS: lambda: _map(_falling, _theta_falling, _xi_wide),
    },
    "k_star_law": {
        HOLDS: lambda: _map(LAW_HOLDS),
        # k*/N = c_N (rho N)^-0.5 (times the scatter): c_N = 0.3, 0.3, 0.36 puts N = 40 a
        # little off (each N predicted within twice the bar, not all within it); with 0.15,
        # 0.45, 0.15 no N is predicted by the fit on the other two.
        PARTLY: lambda: _map(LAW_PARTLY),
        FAILS: lambda: _map(LAW_FAILS),
    },
}
"""The landscape's four claims (a block of their own, swarm_abm/landscape.py's map)."""

WORLDS = {
    **WORLDS_MAP,
    "three_phases": {
        HOLDS: lambda: _three_phases(lambda p: 1.0),
        PARTLY: lambda: _three_phases(lambda p: 0.9 if p.N == 50 else 1.0),
        FAILS: lambda: _three_phases(lambda p: 0.9),
    },
    "transition_start_vs_N": {
        HOLDS: lambda: _transition_start(lambda p: 0.0),
        # Only the k = 10 curves shift with N (a factor 10 from N = 20 to 50).
        PARTLY: lambda: _transition_start(lambda p: (p.N - 20) / 30 if p.k == 10 else 0.0),
        FAILS: lambda: _transition_start(lambda p: (p.N - 20) / 30),
    },
    "clustering_onset": {
        HOLDS: lambda: _clustering(lambda k: 1.0),
        PARTLY: lambda: _clustering(lambda k: 1.0 if k == 5 else 0.0),
        FAILS: lambda: _clustering(lambda k: 0.0),
    },
    "theta_falls_as_xi_rises": {
        HOLDS: lambda: _theta_falls(lambda k: True),
        PARTLY: lambda: _theta_falls(lambda k: k == 5),
        FAILS: lambda: _theta_falls(lambda k: False),
    },
    "curves_cross": {
        # Wider with k: higher k starts earlier and reaches 0.95 later.
        HOLDS: lambda: _by_width(lambda k: 0.1 + k / 200),
        # Each k shifted to lower density: higher k starts earlier and is full earlier.
        PARTLY: lambda: table(density(**N50_K5), lambda p: logistic(p.rho, -2 - p.k / 100)),
        FAILS: lambda: _by_width(lambda k: 0.3 - k / 200),
    },
    "theta_extremes": {
        HOLDS: lambda: _theta_extremes(lambda p: 1 - xi_of(p), lambda p: 0.5),
        PARTLY: lambda: _theta_extremes(lambda p: 1 - xi_of(p), lambda p: 1 - xi_of(p)),
        FAILS: lambda: _theta_extremes(lambda p: 0.5, lambda p: 1 - xi_of(p)),
    },
    "low_k_explores_more": {
        HOLDS: lambda: _low_k_explores(math.inf),
        PARTLY: lambda: _low_k_explores(1.0),  # about 4 in 5 of the tracking densities
        FAILS: lambda: _low_k_explores(0.0),
    },
    "crossover_in_transition": {
        HOLDS: lambda: _by_width(lambda k: 0.1 + k / 200),
        PARTLY: _crossover_partly,
        # Higher k ahead everywhere: no pair crosses.
        FAILS: lambda: table(density(**N50_K5), lambda p: logistic(p.rho, -2 - p.k / 100)),
    },
    "theta_star_constant": {
        HOLDS: lambda: _fig4c(lambda rho: 10, lambda rho: 0.6),
        PARTLY: lambda: _fig4c(
            lambda rho: 10, lambda rho: {0.08: 0.5, 0.056: 0.6, 0.041: 0.7}[rho]
        ),
        FAILS: lambda: _fig4c(lambda rho: 10, lambda rho: 10 * rho),
    },
    "k_star_falls_with_rho": {
        HOLDS: lambda: _fig4c(lambda rho: {0.08: 10, 0.056: 15, 0.041: 20}[rho], lambda rho: 0.6),
        PARTLY: lambda: _fig4c(lambda rho: {0.08: 15, 0.056: 10, 0.041: 20}[rho], lambda rho: 0.6),
        FAILS: lambda: _fig4c(lambda rho: {0.08: 20, 0.056: 15, 0.041: 10}[rho], lambda rho: 0.6),
    },
    "larger_swarms_explore_more": {
        HOLDS: lambda: _explore_by_N({30: 0.5, 40: 0.6, 50: 0.7}),
        PARTLY: lambda: _explore_by_N({30: 0.5, 40: 0.7, 50: 0.6}),  # Spearman 0.5
        FAILS: lambda: _explore_by_N({30: 0.7, 40: 0.6, 50: 0.5}),
    },
    "theta_scales_with_k_over_N": {
        HOLDS: lambda: _theta_k_over_N(lambda p: 1 - p.k / p.N),
        # A function of k/N but N = 50's 0.1 higher: closer against k/N than k, not within 0.05.
        PARTLY: lambda: _theta_k_over_N(lambda p: 1 - p.k / p.N + 0.1 * (p.N == 50)),
        FAILS: lambda: _theta_k_over_N(lambda p: max(0.0, 1 - p.k / 20)),
    },
    "optimum_per_size": {
        HOLDS: lambda: _peaked(lambda n: int(0.3 * n), lambda n, k: (k - 0.3 * n) / 100),
        # Xi rising to k = N - 1: ordered by N, but no interior optimum.
        PARTLY: lambda: table(along_k(0.0444), lambda p: p.k / p.N),
        FAILS: _optimum_plateau,
    },
    "losses_scale_with_k_over_N": {
        HOLDS: lambda: _peaked(lambda n: int(0.3 * n), lambda n, k: (k / n - 0.3) ** 2),
        PARTLY: lambda: _peaked(
            lambda n: int(0.3 * n), lambda n, k: (k / n - 0.3) ** 2, lambda n: n / 20
        ),
        FAILS: lambda: _peaked(lambda n: 6, lambda n, k: ((k - 6) / 10) ** 2),
    },
    "below_k_star_scales_with_k": {
        HOLDS: lambda: _below_k_star(lambda n: True),
        # Xi = k / (2N) below k* = N / 2: rises, but a function of k/N.
        PARTLY: lambda: _peaked(lambda n: n // 2, lambda n, k: (k - n // 2) / 100),
        FAILS: lambda: _below_k_star(lambda n: n == 20),
    },
    "no_optimum_at_low_density": {
        HOLDS: lambda: _low_density_k(lambda n: True),
        PARTLY: lambda: _low_density_k(lambda n: n == 20),
        FAILS: lambda: _low_density_k(lambda n: False),
    },
    "xi_rises_with_k_at_low_density": {
        HOLDS: lambda: _low_density_k(lambda n: True),
        PARTLY: lambda: _low_density_k(lambda n: n == 20),
        FAILS: lambda: _low_density_k(lambda n: False),
    },
    "baseline_vs_adaptive": {
        HOLDS: lambda: _baseline(1.0),
        PARTLY: lambda: _baseline(0.5),  # a factor 3.2
        FAILS: lambda: _baseline(0.2),
    },
    "adaptive_outstrips_baseline": {
        HOLDS: lambda: _baseline(1.0),
        PARTLY: lambda: _baseline(0.05),  # never below it, never ahead by 0.2
        FAILS: lambda: _baseline(-0.5),
    },
    "fewer_neighbours_diverge_more": {
        HOLDS: lambda: _local_by_n({3: 3.0, 4: 2.5, 6: 2.0, 10: 1.5, 16: 1.2}),
        PARTLY: lambda: _local_by_n({3: 2.0, 4: 3.0, 6: 2.5, 10: 1.2, 16: 1.5}),  # Spearman -0.6
        FAILS: lambda: _local_by_n({3: 1.2, 4: 1.5, 6: 2.0, 10: 2.5, 16: 3.0}),
    },
    "larger_swarms_near_high_phase": {
        HOLDS: lambda: _larger_near_high(lambda k: 1),
        PARTLY: lambda: _larger_near_high(lambda k: 1 if k == 10 else -1),
        FAILS: lambda: _larger_near_high(lambda k: -1),
    },
}
"""For each check (by name), a table for each verdict: the check must give exactly that."""

CHECKS = {check.__name__: check for check in claims.CHECKS}


def test_every_claim_has_a_table_for_each_verdict():
    assert set(WORLDS) == set(CHECKS)
    for name, worlds in WORLDS.items():
        assert set(worlds) == {HOLDS, PARTLY, FAILS}, name


@pytest.mark.parametrize(
    ("name", "verdict"), [(name, verdict) for name in WORLDS for verdict in WORLDS[name]]
)
def test_each_claim_gives_exactly_the_verdict_of_its_table(name, verdict):
    claim = CHECKS[name](WORLDS[name][verdict]())
    assert claim.verdict == verdict, claim.ours


# -- the numbers each claim reports ----------------------------------------------------------


def test_baseline_factor_is_the_ratio_of_the_densities_of_full_tracking():
    finding = claims.baseline_vs_adaptive(_baseline(1.0))
    factor = finding.value("strategies", claims.BASELINE_FACTOR.quantity)
    assert 9 < factor < 11  # one decade, interpolated


def test_baseline_that_tracks_at_low_density_fails_however_late_it_is_full():
    assert claims.baseline_vs_adaptive(_baseline(1.0, baseline_floor=0.2)).verdict == FAILS


def test_three_phases_fail_when_a_curve_tracks_at_the_papers_low_boundary():
    early = table(density(), lambda p: logistic(p.rho, -3.5))  # Xi ~0.5 at rho = 3e-4
    late = table(density(), lambda p: logistic(p.rho, -0.3))  # short of 0.95 at 0.32
    assert claims.three_phases(early).verdict == FAILS
    assert claims.three_phases(late).verdict == FAILS


def test_theta_must_fall_by_enough_not_only_monotonically():
    flat = table(density(**N50_K4), xi_of, lambda p: 1 - 0.05 * xi_of(p))
    assert claims.theta_falls_as_xi_rises(flat).verdict == FAILS


def test_a_missing_density_of_a_k_sweep_is_named_with_its_density():
    world = _fig4c(lambda rho: 10, lambda rho: 0.6)
    claim = claims.theta_star_constant(world[world["rho"].round(3) != 0.056])
    assert claim.ours.endswith("; not in the data: N=50 rho=0.056."), claim.ours


def test_theta_star_is_read_at_k_star():
    claim = claims.theta_star_constant(_fig4c(lambda rho: 12, lambda rho: 0.625))
    (densities,) = claim.numbers.values()
    assert [densities[f"k* at rho={rho}"].value for rho in (0.08, 0.056, 0.041)] == [12] * 3
    thetas = [densities[f"Theta* at rho={rho}"].value for rho in (0.08, 0.056, 0.041)]
    assert thetas == pytest.approx([0.625] * 3)


# -- reading the table and the report --------------------------------------------------------


def test_a_table_without_the_runs_gives_no_data_and_no_report_section():
    empty = table([Params(N=10, k=3, L=5.0)], lambda p: 0.5)
    checked = claims.check_all(empty, published=False)
    assert len(checked) == len(claims.CHECKS) >= 21
    assert {c.verdict for c in checked} == {claims.NO_DATA}
    assert {c.published_verdict for c in checked} == {claims.NO_DATA}
    assert checked[0].claim == claims.three_phases.__doc__.splitlines()[0]
    assert checked[0].ours.startswith("runs missing: 0 of the 11 curves present (need 1)")
    assert checked[0].published == "-"
    lines = report.claims_table(checked[:2])
    assert lines[0].startswith("## The paper's claims, checked")
    assert sum(line.startswith("| ") for line in lines) == 1 + 2  # the header, two rows
    assert lines[-2] == "\nVerdicts, published data: no data: 2"


def test_a_missing_curve_is_named_in_the_claim():
    points = [p for p in density(**N50_K4) if p.k != 20]
    claim = claims.theta_falls_as_xi_rises(table(points, xi_of, lambda p: 1 - xi_of(p)))
    assert claim.verdict == HOLDS
    assert claim.ours.endswith("; not in the data: N=50 k=20.")


def test_the_report_counts_each_verdict_and_escapes_bars_in_quotes():
    row = claims.Row("Fig. 1", "c", "a | b", "o", HOLDS, "p", PARTLY)
    lines = report.claims_table([row, row._replace(verdict=FAILS)])
    assert '| 1 | Fig. 1 | c | "a \\| b" | o | **holds** | p | **partly** |' in lines
    assert "Verdicts, ours: holds: 1, does not hold: 1" in lines[-3]


def test_runs_with_other_settings_are_left_out():
    points = density()
    other = [dataclasses.replace(p, memory=5) for p in points[:10]]
    other += [dataclasses.replace(p, failure_step=100) for p in points[:10]]
    runs = table(points + other, xi_of)
    kept = tables.runs_of(runs, Params())
    assert len(kept) == len(points)
    assert (kept["memory"] == Params().memory).all()


def test_a_curve_along_k_takes_the_runs_nearest_its_density():
    runs = table(along_k(0.0444, ns=(50,)) + along_k(0.0450, ns=(50,)), lambda p: p.rho)
    curve = tables.curve(runs, 50, rho=0.0445)
    assert np.allclose(curve["xi"], 50 / round(math.sqrt(50 / 0.0444), 12) ** 2)
    assert list(curve["k"]) == list(range(1, 50))
    higher = tables.curve(runs, 50, rho=0.0449)  # the nearest is the higher density now
    assert np.allclose(higher["xi"], 50 / math.sqrt(50 / 0.0450) ** 2)
    with pytest.raises(tables.MissingRuns):
        tables.curve(runs, 50, rho=0.05)


def test_a_curve_is_the_mean_of_its_replicates_sorted_by_density():
    points = density(ns=(50,), ks=(10,))
    runs = pd.concat([table(points, lambda p: 0.2), table(points[::-1], lambda p: 0.6)])
    curve = tables.curve(runs, 50, 10)
    assert np.allclose(curve["xi"], 0.4)
    assert curve["rho"].is_monotonic_increasing


def test_every_claim_is_evaluated_on_the_shipped_published_files():
    rows = claims.check_all(table([Params(N=10, k=3, L=5.0)], lambda p: 0.5))
    decided = [r for r in rows if r.published_verdict != claims.NO_DATA]
    assert len(decided) >= 12  # the N = 50 density files, the k sweeps, Fig. 4c, Fig. A1
    # A bar that fails on the paper's own data is a wrong bar.
    assert all(r.published_verdict != FAILS for r in rows)
    figures = {r.figure for r in decided}
    assert {"Fig. 3", "Fig. 4c", "Fig. 7", "Fig. A1"} <= figures
    # Where our runs are missing the row takes the claim's full text from the published side.
    fig3 = next(r for r in rows if r.quote == claims.theta_falls_as_xi_rises.quote)
    assert fig3.verdict == claims.NO_DATA and fig3.published_verdict == HOLDS
    assert fig3.claim.startswith("Within the transition phase Theta falls as Xi rises")
    assert fig3.published.startswith("Spearman(Xi, Theta)")


def test_claims_read_their_grid_from_the_figure_catalogue():
    assert tables.values("fig3", "k") == [5, 15, 20, 35]
    assert tables.values("fig7", "N") == [20, 30, 40, 50]
    assert [c["rho"] for c in tables.grid("fig4", 2)] == [0.080, 0.056, 0.041]
    assert tables.grid("fig1", 2) == [{"k": 25, "N": n} for n in (30, 40, 50)]


def test_each_claim_is_labelled_with_its_figure_and_panel():
    labels = {check.__name__: check.label for check in claims.CHECKS}
    assert labels["three_phases"] == "Fig. 1"
    assert labels["clustering_onset"] == "Figs. 1, 2"
    assert labels["curves_cross"] == "Fig. 4a"
    assert labels["low_k_explores_more"] == "Fig. 4b"
    assert labels["theta_star_constant"] == "Fig. 4c"
    assert labels["fewer_neighbours_diverge_more"] == "Fig. A1"
    rows = claims.check_all(table([Params(N=10, k=3, L=5.0)], lambda p: 0.5), published=False)
    assert [r.figure for r in rows] == list(labels.values())


# -- every published curve against ours ------------------------------------------------------

K_SWEEP_SERIES = [
    "20agents_ne21r2_v15",
    "30agents_ne26_v15",
    "40agents_ne30_v15",
    "50agents_ne33r5_v15",
]


def test_published_curves_compared_with_themselves_differ_by_nothing():
    from swarm_abm import published
    from swarm_abm.paper import FIGURES

    files = FIGURES["fig7"].published + tuple(f for f in FIGURES["fig4"].published if "_nm_" in f)
    ours = published.as_runs(files, Params.preset("kfamily"))
    compared = claims.curve_comparisons(ours.drop(columns=["series", "sweep"])).set_index("series")
    assert len(compared) == 19 and compared.index.is_unique
    assert "50agents_ne_k20_v15_e10_r3" not in compared.index  # rho_L only: a diagnostic
    sweeps = compared.loc[K_SWEEP_SERIES]
    assert (sweeps[["xi_mad", "theta_mad", "xi_mad_transition"]] == 0).all().all()
    assert sweeps["points"].tolist() == [19, 29, 39, 49]
    assert sweeps["figures"].unique().tolist() == ["fig6, fig7"]
    assert sweeps["preset"].unique().tolist() == ["kfamily"]
    assert sweeps["curve"].iloc[0] == "N=20 strategy=adaptive n_local=6 rho=0.0445"
    for name in ("k_star", "xi_star", "theta_star"):
        assert sweeps[f"{name}_ours"].tolist() == sweeps[f"{name}_published"].tolist()
    assert sweeps["k_star_ours"].tolist() == [10, 15, 16, 19]
    # The reference preset's curves have no runs of ours here: NaN, their optimum still given.
    assert compared.loc["1T_k10_50agents_v15", ["xi_mad", "points"]].isna().all()
    assert compared.loc["1T_k10_50agents_v15", "figures"] == "fig1, fig5, fig9, published"
    # Fig. 4c's k sweeps are ours at the catalogue's density nearest each file's.
    k_nm = compared.loc[["50agents_ne25_v15_nm", "50agents_ne30_v15_nm", "50agents_ne35_v15_nm"]]
    assert (k_nm["xi_mad"] == 0).all() and k_nm["k_star_ours"].tolist() == [10, 15, 20]
    fig7_only = published.as_runs(FIGURES["fig7"].published, Params.preset("kfamily"))
    without = claims.curve_comparisons(fig7_only.drop(columns=["series", "sweep"]))
    assert without.set_index("series").loc["50agents_ne25_v15_nm", ["k_star_ours"]].isna().all()
    # In the catalogue's order: Fig. 2's k = 5, 15, 20, 35 after Fig. 1's three.
    assert list(compared.index[3:7]) == [f"50agents_ne_k{k}_v15" for k in (5, 15, 20, 35)]


def test_only_the_claims_and_series_of_the_figures_asked_for_are_checked():
    from swarm_abm import published
    from swarm_abm.paper import FIGURES

    empty = table([Params(N=10, k=3, L=5.0)], lambda p: 0.5)
    map_quotes = [c.quote for c in claims.CHECKS if c.__name__ in WORLDS_MAP]
    for name in ("landscape", "landscape_unfitted"):
        rows = claims.check_all(empty, published=False, figures=[name])
        assert [r.quote for r in rows] == map_quotes
    fig9 = claims.check_all(empty, published=False, figures=["fig9"])
    assert [r.figure for r in fig9] == ["Fig. 9", "Fig. 9"]
    ours = published.as_runs(FIGURES["fig7"].published, Params.preset("kfamily"))
    ours = ours.drop(columns=["series", "sweep"])
    assert claims.curve_comparisons(ours, figures=["fig7"])["series"].tolist() == K_SWEEP_SERIES
    assert claims.curve_comparisons(ours, figures=["landscape"]).empty


def test_check_all_reads_each_figures_preset_unless_told_a_base():
    runs = WORLDS["three_phases"][HOLDS]()  # kfamily runs; Fig. 1 is of the reference preset
    assert claims.check_all(runs, published=False)[0].verdict == claims.NO_DATA
    assert claims.check_all(runs, base=Params(), published=False)[0].verdict == HOLDS


# -- at the bars -----------------------------------------------------------------------------

RHOS = (1e-3, 3e-3, 1e-2, 3e-2, 0.1, 0.3)


def curves_table(xi_by_k, rhos=RHOS, theta=lambda p: 0.5):
    """N = 50 density curves given point by point: k -> Xi at each of ``rhos``."""
    points = [Params(N=50, k=k, L=math.sqrt(50 / rho)) for k in xi_by_k for rho in rhos]
    xi = {
        (k, round(50 / math.sqrt(50 / rho) ** 2, 12)): v
        for k in xi_by_k
        for rho, v in zip(rhos, xi_by_k[k], strict=True)
    }
    return table(points, lambda p: xi[(p.k, round(p.rho, 12))], theta)


def test_two_curves_are_enough_for_a_crossover_and_its_ends_are_read_per_density():
    # k = 20 leads at 3e-3 (Xi 0.06 there: below the transition), k = 5 from 1e-2 on.
    crossing = curves_table(
        {5: [0.0, 0.02, 0.3, 0.6, 0.9, 1.0], 20: [0.0, 0.06, 0.2, 0.5, 0.8, 1.0]}
    )
    claim = claims.crossover_in_transition(crossing)
    assert claim.verdict == FAILS, claim.ours  # the one crossing starts outside the transition
    inside = curves_table({5: [0.0, 0.02, 0.3, 0.6, 0.9, 1.0], 20: [0.0, 0.1, 0.2, 0.5, 0.8, 1.0]})
    assert claims.crossover_in_transition(inside).verdict == HOLDS  # Xi = 0.1 is inside


def test_theta_must_fall_with_xi_not_merely_end_lower():
    # Across the transition Theta ends 0.5 below where it starts but zigzags on the way.
    zigzag = [1.0, 0.2, 0.9, 0.3, 0.8, 0.5]

    def theta(p):
        xi = xi_of(p)
        return zigzag[min(int((xi - 0.1) / 0.85 * 6), 5)] if 0.1 <= xi < 0.95 else 0.5

    claim = claims.theta_falls_as_xi_rises(table(density(**N50_K4), xi_of, theta))
    k5 = claim.numbers["k=5"]
    assert k5["Spearman(Xi, Theta)"].value == pytest.approx(-0.058, abs=1e-3)  # -0.8 < r < 0.8
    assert k5["fall of Theta"].value == pytest.approx(0.5) and k5["densities"].value == 6
    assert claim.verdict == FAILS, claim.ours


def test_the_best_k_within_two_of_n_minus_1_is_no_optimum():
    # The best k is N - 3 (within 2 of N - 1) and Xi rises with k to there.
    world = table(along_k(0.02), lambda p: min(p.k, p.N - 3) / 100 - (p.k > p.N - 3) * 0.001)
    claim = claims.no_optimum_at_low_density(world)
    assert claim.verdict == HOLDS, claim.ours


def test_a_bar_is_stated_once_and_the_sentence_and_the_verdict_follow_it(monkeypatch):
    world = WORLDS["transition_start_vs_N"][HOLDS]()  # every factor 1.0
    assert claims.transition_start_vs_N(world).verdict == HOLDS
    monkeypatch.setattr(claims, "START_SPREAD", claims.START_SPREAD._replace(holds=0.5, partly=0.9))
    finding = claims.transition_start_vs_N(world)
    assert "within a factor 0.5 (partly: within 0.9)" in finding.claim
    assert finding.bars == (claims.START_SPREAD,) and finding.verdict == FAILS
    world = WORLDS["adaptive_outstrips_baseline"][HOLDS]()
    monkeypatch.setattr(claims, "AHEAD", claims.AHEAD._replace(holds=2.0))
    finding = claims.adaptive_outstrips_baseline(world)
    stated = "never below it by more than 0.02, above it by more than 2.0 somewhere"
    assert stated in finding.claim and finding.verdict == PARTLY, finding.claim


def test_a_factor_between_2_and_5_is_partly():
    claim = claims.baseline_vs_adaptive(_baseline(0.4))  # a factor 2.5
    assert claim.verdict == PARTLY, claim.ours


def _low_xi(finding):
    """The mean Xi at the lowest densities of Fig. 9's check, by strategy."""
    return {
        strategy: finding.value("strategies", bar.quantity)
        for strategy, bar in claims.POOR_AT_LOW_DENSITY.items()
    }


def test_as_poor_at_low_density_means_the_five_lowest_densities():
    sixth = sorted({p.rho for p in density(ns=(50,), ks=(10,))})[5]
    world = _baseline(1.0)
    world.loc[(world["rho"] == sixth) & (world["strategy"] == "adaptive"), "xi"] = 0.6
    claim = claims.baseline_vs_adaptive(world)
    assert claim.verdict == HOLDS, claim.ours
    assert _low_xi(claim) == pytest.approx({"adaptive": 0.0, "baseline": 0.0}, abs=5e-4)


def test_curves_that_meet_without_the_lower_k_overtaking_do_not_cross():
    meet = curves_table({5: [0.0, 0.02, 0.3, 0.6, 0.9, 1.0], 20: [0.0, 0.1, 0.4, 0.6, 0.9, 1.0]})
    claim = claims.crossover_in_transition(meet)
    assert claim.verdict == FAILS and claim.value("pairs", "pairs that cross") == 0


def test_a_weak_fall_of_theta_with_k_is_not_enough():
    weak = {5: 0.5, 10: 0.7, 20: 0.4, 30: 0.6, 40: 0.3}  # Spearman(k, Theta) = -0.5
    claim = claims.low_k_explores_more(table(density(**N50_K5), xi_of, lambda p: weak[p.k]))
    assert claim.verdict == FAILS, claim.ours
    assert claim.value("densities", "median Spearman(k, Theta)") == pytest.approx(-0.5)
    assert ": below -0.8 at 0 of " in claim.ours, claim.ours


def test_the_baseline_is_named_for_its_own_low_density_xi():
    claim = claims.baseline_vs_adaptive(_baseline(1.0, baseline_floor=0.05))
    assert claim.verdict == HOLDS, claim.ours
    assert _low_xi(claim) == pytest.approx({"adaptive": 0.0, "baseline": 0.05}, abs=5e-4)
    # Each strategy named with its own density of full tracking: the baseline's a decade up.
    full = re.search(r"at rho = (\S+) \(adaptive\), (\S+) \(baseline\)", claim.ours)
    adaptive, baseline = map(float, full.groups())
    factor = claim.value("strategies", claims.BASELINE_FACTOR.quantity)
    assert adaptive < baseline and baseline / adaptive == pytest.approx(factor, rel=0.01)


def test_three_neighbour_counts_are_enough_for_fig_a1_and_two_are_not():
    world = table(
        density(ns=(50,), ks=(20,), n_locals=(3, 6, 16)),
        xi_of,
        rho_local=lambda p: p.rho * (1 + 10 / p.n_local),
    )
    claim = claims.fewer_neighbours_diverge_more(world)
    assert claim.verdict == HOLDS, claim.ours
    assert {case for case in claim.numbers if case.startswith("n_local=")} == {
        "n_local=3",
        "n_local=6",
        "n_local=16",
    }
    two = claims.evaluate(claims.fewer_neighbours_diverge_more, world[world["n_local"] != 6])
    assert two.verdict == claims.NO_DATA and "(need 3)" in two.ours, two.ours


def test_larger_swarms_near_the_high_phase_reads_all_three_panels():
    claim = claims.larger_swarms_near_high_phase(_larger_near_high(lambda k: -1 if k == 25 else 1))
    assert claim.verdict == PARTLY, claim.ours


def test_adaptive_ahead_by_exactly_0_2_is_not_ahead_by_more():
    points = [
        Params(N=50, k=10, L=math.sqrt(50 / rho), strategy=s)
        for s in ("adaptive", "baseline")
        for rho in (1e-3, 1e-2, 0.1)
    ]
    behind = {("baseline", 1e-2): 0.3}  # 0.5 - 0.3 is 0.2 exactly
    world = table(points, lambda p: behind.get((p.strategy, round(p.rho, 12)), 0.5))
    claim = claims.adaptive_outstrips_baseline(world)
    assert claim.value("ahead", claims.AHEAD.quantity) == pytest.approx(0.2)
    assert claim.verdict == PARTLY, claim.ours


def test_two_swarm_sizes_are_enough_for_the_start_of_the_transition_and_one_is_not():
    points = [p for p in density() if not (p.k == 25 and p.N == 30)]
    claim = claims.transition_start_vs_N(table(points, xi_of))
    assert claim.verdict == HOLDS, claim.ours
    one = claims.evaluate(claims.transition_start_vs_N, table(density(ns=(50,)), xi_of))
    assert one.verdict == claims.NO_DATA and "(need 2)" in one.ours, one.ours


def test_theta_star_needs_two_densities():
    world = _fig4c(lambda rho: 10, lambda rho: 0.6)
    with pytest.raises(tables.MissingRuns):
        claims.theta_star_constant(world[np.isclose(world["rho"], 0.08)])


def test_larger_swarms_explore_more_names_its_k():
    claim = claims.larger_swarms_explore_more(_explore_by_N({30: 0.5, 40: 0.6, 50: 0.7}))
    assert "k = 25" in claim.claim


def test_three_phases_names_each_curve_by_k_and_n():
    claim = claims.three_phases(WORLDS["three_phases"][HOLDS]())
    assert {"k=10, N=20", "k=25, N=50"} <= set(claim.numbers)
    assert claim.value("k=10, N=20", claims.HIGH_PHASE.quantity) == pytest.approx(1.0, abs=1e-3)


def test_a_transition_start_within_a_factor_2_but_not_1_5_is_partly():
    shift = math.log10(1.8) / 30  # a factor 1.8 from N = 20 to N = 50, in every panel
    claim = claims.transition_start_vs_N(_transition_start(lambda p: (p.N - 20) * shift))
    assert claim.verdict == PARTLY, claim.ours
    for k in (10, 15, 25):
        spread = claim.value(f"k={k}", claims.START_SPREAD.quantity)
        assert spread == pytest.approx(1.8 if k != 25 else 1.8 ** (2 / 3), rel=0.02)


def _starts_apart(factor):
    """Fig. 1's curves, each panel's transition starting ``factor`` higher at N = 50 than at
    its smallest N (Fig. 1c has no N = 20), in log rho linear in N."""

    def shift(p):
        smallest = 30 if p.k == 25 else 20
        return math.log10(factor) * (p.N - smallest) / (50 - smallest)

    return _transition_start(shift)


def test_transition_starts_a_factor_1_9_apart_are_partly_and_2_1_apart_fail():
    inside = claims.transition_start_vs_N(_starts_apart(1.9))
    assert inside.verdict == PARTLY, inside.ours
    spreads = [case[claims.START_SPREAD.quantity].value for case in inside.numbers.values()]
    assert all(1.5 < spread < 2 for spread in spreads), spreads
    outside = claims.transition_start_vs_N(_starts_apart(2.1))
    assert outside.verdict == FAILS, outside.ours


def test_a_factor_just_above_5_holds_and_just_below_is_partly():
    above, below = (claims.baseline_vs_adaptive(_baseline(math.log10(f))) for f in (5.5, 4.5))
    assert above.verdict == HOLDS, above.ours
    assert 4 < below.value("strategies", claims.BASELINE_FACTOR.quantity) < 5
    assert below.verdict == PARTLY, below.ours


def test_a_law_within_its_error_with_under_90_percent_of_an_n_s_k_star_covered_is_partly():
    # k*/N = 0.34 (rho N)^-0.5 rounded to integers: every held-out N is predicted within the
    # error's bar, but some of N = 20's six k* lie just outside their intervals.
    claim = claims.k_star_law(_map(lambda rho, n: round(0.34 * n / (rho * n) ** 0.5)))
    error, share = claim.bars
    assert all(error.grade(case[error.quantity].value) == HOLDS for case in claim.numbers.values())
    assert claim.value("N=20", share.quantity) < 0.9
    assert claim.verdict == PARTLY, claim.ours
    assert "at least 90% of that N's k* inside their 95% prediction intervals" in claim.claim


def test_an_optimum_is_judged_against_xi_at_the_last_k_n_minus_1():
    # Beyond k* Xi stays within 0.01 of Xi* up to k = N - 2 and is 0.1 lower at N - 1 only.
    def xi(p):
        best, top = int(0.3 * p.N), 0.5 + p.N / 200
        if p.k <= best:
            return top * p.k / best
        return top - (0.01 if p.k < p.N - 1 else 0.1)

    claim = claims.optimum_per_size(table(along_k(0.0444), xi))
    assert claim.value("N=50", claims.PEAKED.quantity) == pytest.approx(0.1)
    assert claim.verdict == HOLDS, claim.ours


def test_the_fifth_lowest_density_counts_at_low_density():
    fifth = sorted({p.rho for p in density(ns=(50,), ks=(10,))})[4]
    world = _baseline(1.0)
    world.loc[(world["rho"] == fifth) & (world["strategy"] == "adaptive"), "xi"] = 0.6
    claim = claims.baseline_vs_adaptive(world)
    assert claim.verdict == FAILS, claim.ours
    assert _low_xi(claim)["adaptive"] == pytest.approx(0.12, abs=1e-3)


def test_fig_a1_reports_the_mean_log_ratio_of_rho_l_to_rho():
    claim = claims.fewer_neighbours_diverge_more(WORLDS["fewer_neighbours_diverge_more"][HOLDS]())
    # log10(1 + excess): log10(4), log10(3.5), log10(3), log10(2.5), log10(2.2)
    excess = {3: 3.0, 4: 2.5, 6: 2.0, 10: 1.5, 16: 1.2}
    for n, e in excess.items():
        ratio = claim.numbers[f"n_local={n}"]["mean log10(rho_L / rho)"]
        assert ratio.value == pytest.approx(math.log10(1 + e)) and ratio.sem < 1e-9


def test_equal_k_star_of_two_sizes_still_counts_as_ordered():
    best = {20: 6, 30: 9, 40: 9, 50: 15}
    world = _peaked(lambda n: best[n], lambda n, k: (k - best[n]) / 100)
    claim = claims.optimum_per_size(world)
    assert claim.verdict == HOLDS, claim.ours


def test_a_theta_star_range_of_exactly_0_15_holds():
    thetas = {0.08: 0.01, 0.056: 0.16, 0.041: 0.16}  # 0.16 - 0.01 is 0.15 exactly
    claim = claims.theta_star_constant(_fig4c(lambda rho: 10, thetas.get))
    assert claim.verdict == HOLDS, claim.ours
    assert claim.value("densities", "range of Theta*") == pytest.approx(0.15)


def test_a_crossover_at_xi_0_95_is_past_the_transition():
    at_095 = curves_table({5: [0.0, 0.0, 0.3, 0.95, 1.0, 1.0], 20: [0.0, 0.0, 0.4, 0.9, 1.0, 1.0]})
    claim = claims.crossover_in_transition(at_095)
    assert claim.verdict == FAILS, claim.ours
    crossings = claim.numbers["pairs"]
    assert crossings["pairs that cross"].value == 1
    assert crossings["crossings inside the transition"].value == 0


def test_no_optimum_names_the_best_k_of_n_minus_1():
    claim = claims.no_optimum_at_low_density(WORLDS["no_optimum_at_low_density"][HOLDS]())
    assert claim.value("N=20", "N - 1 - best k") == claim.value("N=30", "N - 1 - best k") == 0
    assert "N=20: best k = 19 of 19, " in claim.ours, claim.ours


def test_low_k_keeps_exploring_only_where_it_tracks_well():
    # k = 5 tracks later (Xi < 0.8 at part of 0.08..1) and explores little only there.
    def xi(p):
        return logistic(p.rho, -0.9) if p.k == 5 else xi_of(p)

    def theta(p):
        if p.k == 35:
            return 1 - xi_of(p)
        return 0.1 if p.k == 5 and xi(p) < 0.8 else 0.5

    claim = claims.theta_extremes(table(density(**N50_K4), xi, theta))
    assert claim.verdict == HOLDS, claim.ours


def test_a_panel_without_densities_near_the_high_phase_does_not_stop_the_others():
    def xi(p):
        return 0.5 if p.k == 10 else logistic(p.rho, -1.5 - (p.N - 20) / 300)

    claim = claims.larger_swarms_near_high_phase(table(density(), xi))
    assert claim.verdict == PARTLY, claim.ours
    assert math.isnan(claim.value("k=10", claims.TRACKS_WITH_N.quantity))


def test_a_baseline_that_never_tracks_fully_is_an_infinite_factor_behind():
    adaptive = density(ns=(50,), ks=(10,))
    baseline = density(ns=(50,), ks=(10,), strategies=("baseline",))
    world = table(
        adaptive + baseline,
        lambda p: logistic(p.rho, -2.0, top=1.0 if p.strategy == "adaptive" else 0.9),
    )
    claim = claims.baseline_vs_adaptive(world)
    assert claim.verdict == HOLDS, claim.ours
    assert claim.value("strategies", claims.BASELINE_FACTOR.quantity) == math.inf


def test_theta_falling_with_n_somewhat_fails_fig_5():
    claim = claims.larger_swarms_explore_more(_explore_by_N({30: 0.6, 40: 0.7, 50: 0.5}))
    assert claim.verdict == FAILS, claim.ours
    assert claim.value("k=25", "mean Spearman(N, Theta)") == pytest.approx(-0.5)


def test_the_baselines_fifth_lowest_density_counts_too():
    fifth = sorted({p.rho for p in density(ns=(50,), ks=(10,))})[4]
    world = _baseline(1.0)
    world.loc[(world["rho"] == fifth) & (world["strategy"] == "baseline"), "xi"] = 0.6
    claim = claims.baseline_vs_adaptive(world)
    assert claim.verdict == FAILS, claim.ours
    assert _low_xi(claim)["baseline"] == pytest.approx(0.12, abs=1e-3)


# -- nothing to judge reads "no data" ------------------------------------------------------------


def test_a_grade_with_no_case_is_no_data_not_does_not_hold():
    bar = claims.Bar("x", ">", 0)
    assert claims.judge({}, [bar]) == claims.NO_DATA
    assert claims.judge({"a": {"y": claims.Number(1.0)}}, [bar]) == claims.NO_DATA
    assert claims.judge({"a": {"x": claims.Number(-1.0)}}, [bar]) == FAILS
    one_of_two = {"a": {"x": claims.Number(1.0)}, "b": {"x": claims.Number(-1.0)}}
    assert claims.judge(one_of_two, [bar]) == PARTLY


def _each_k_on_its_own_densities(runs):
    """Each k's curve keeps only its own share of the densities: no density has every k."""
    ks = sorted(runs["k"].unique())
    widths = sorted(runs["L"].unique())
    own = {k: set(widths[i :: len(ks)]) for i, k in enumerate(ks)}
    return runs[[L in own[k] for k, L in zip(runs["k"], runs["L"], strict=True)]]


@pytest.mark.parametrize(
    ("name", "world"),
    [("low_k_explores_more", HOLDS), ("crossover_in_transition", HOLDS)],
)
def test_curves_that_share_no_density_are_no_data_for_the_claims_across_k(name, world):
    runs = _each_k_on_its_own_densities(WORLDS[name][world]())
    assert claims.evaluate(CHECKS[name], runs).verdict == claims.NO_DATA


def test_theta_against_k_over_n_needs_two_swarm_sizes():
    one = table(along_k(0.0444, ns=(50,)), lambda p: 0.5, lambda p: 1 - p.k / p.N)
    claim = claims.evaluate(claims.theta_scales_with_k_over_N, one)
    assert claim.verdict == claims.NO_DATA and "(need 2)" in claim.ours, claim.ours


def test_no_loss_beyond_a_k_star_at_n_minus_1_does_not_hold():
    # Xi rises up to k = N - 1 for every N: k* is N - 1, no k beyond it to lose Xi by.
    claim = claims.losses_scale_with_k_over_N(WORLDS["optimum_per_size"][PARTLY]())
    assert claim.verdict == FAILS, claim.ours
    assert "against k/N nan" in claim.ours


def test_clustering_curves_that_start_inside_the_transition_are_not_judged_no_data():
    runs = WORLDS["clustering_onset"][HOLDS]()
    inside = runs[runs["xi"] >= 0.1]  # no density below the transition: no low-density level
    claim = claims.evaluate(claims.clustering_onset, inside)
    assert claim.verdict == claims.NO_DATA and "not judged" in claim.ours


def test_a_clustering_curve_not_judged_leaves_the_others_judged():
    runs = WORLDS["clustering_onset"][HOLDS]()
    first = runs[(runs["k"] != 5) | (runs["xi"] >= 0.1)]  # k = 5 (the first) starts inside
    claim = claims.clustering_onset(first)
    assert set(claim.numbers) == {"k=15", "k=20", "k=35"} and "k=5: not judged" in claim.ours
    assert claim.verdict == HOLDS, claim.ours


# -- where Theta* is constant ----------------------------------------------------------------


def test_theta_star_plateau_states_from_which_xi_star_it_stays_within_the_bar():
    xi = np.linspace(0.15, 0.9, 16)
    theta = np.where(xi < 0.5, 0.6 + (0.5 - xi), 0.6)  # falls by 0.35, then flat
    start, upper, lower = claims.theta_star_plateau(
        pd.DataFrame({"xi_star": xi, "theta_star": theta})
    )
    assert upper == pytest.approx(0.0, abs=1e-12) and lower > 0.3
    first = xi[np.argmax(0.6 + np.maximum(0.5 - xi, 0) <= 0.6 + claims.THETA_STAR_WITHIN)]
    assert start == pytest.approx(first)  # the first Xi* with 0.5 - Xi* <= 0.1: 0.4
    assert 0.39 <= start <= 0.45
    steep = 1.2 - 1.2 * xi  # any three densities span more than 0.1
    falling = claims.theta_star_plateau(pd.DataFrame({"xi_star": xi, "theta_star": steep}))
    assert math.isnan(falling[0]) and falling[1] > claims.THETA_STAR_WITHIN


def test_theta_star_s_plateau_may_be_its_last_three_densities_not_its_last_two():
    xi = [0.2, 0.3, 0.4, 0.6, 0.8, 0.9]
    last_three = pd.DataFrame({"xi_star": xi, "theta_star": [0.95, 0.85, 0.75, 0.6, 0.62, 0.6]})
    assert claims.theta_star_plateau(last_three)[0] == pytest.approx(0.6)
    last_two = pd.DataFrame({"xi_star": xi, "theta_star": [1.2, 1.05, 0.9, 0.75, 0.6, 0.6]})
    assert math.isnan(claims.theta_star_plateau(last_two)[0])


def test_a_check_judges_the_optima_its_figure_computed_the_same_as_from_its_runs():
    best = {20: 8, 30: 10, 40: 12, 50: 14}

    def xi(p):  # peaked at k* = best[N], Xi* rising with N
        k_star = best[p.N]
        return (0.5 + p.N / 200) * min(p.k / k_star, 1.0) - 0.01 * max(p.k - k_star, 0)

    sweeps = FIGURES["fig7"].panels[0].curve_points(False, Params())
    world = table([p for _, points in sweeps for p in points], xi)  # the figure's own grid
    drawn = analysis.analyse("fig7", world, base=Params())
    alone = claims.optimum_per_size(world)
    read = claims.optimum_per_size(claims.Data(world, {"fig7": drawn}))
    assert read.verdict == alone.verdict == HOLDS
    for case, quantities in alone.numbers.items():
        assert {q: n.value for q, n in read.numbers[case].items()} == pytest.approx(
            {q: n.value for q, n in quantities.items()}
        )
    # The figure's optima moved to k = N - 1: the check judges them, it does not find its own.
    panel = drawn.panels[0]
    moved = dataclasses.replace(panel, optima=panel.optima.assign(k_star=panel.optima["N"] - 1))
    edited = dataclasses.replace(drawn, panels=(moved, *drawn.panels[1:]))
    finding = claims.optimum_per_size(claims.Data(world, {"fig7": edited}))
    assert [finding.value(f"N={n}", claims.INSIDE.quantity) for n in best] == [0] * 4
    assert finding.verdict == PARTLY  # no N has an optimum inside; k* still rises with N


# -- the details of the claims' words and numbers --------------------------------------------


def _fig7_peaked():
    """Runs on Fig. 7's own grid, Xi peaked at k* = 0.3 N and lower at k = N - 1, and the
    figure's analysis of them."""
    sweeps = FIGURES["fig7"].panels[0].curve_points(False, Params())
    world = table(
        [p for _, points in sweeps for p in points],
        lambda p: 0.5 + p.N / 200 - abs(p.k - 0.3 * p.N) / 100,
    )
    return world, analysis.analyse("fig7", world, base=Params())


def test_a_check_reads_a_figure_s_curves_along_their_axis_whatever_their_order():
    world, drawn = _fig7_peaked()
    panel = drawn.panels[0]
    shuffled = dataclasses.replace(panel, points=panel.points.sample(frac=1, random_state=0))
    mixed = dataclasses.replace(drawn, panels=(shuffled, *drawn.panels[1:]))
    read = claims.optimum_per_size(claims.Data(world, {"fig7": mixed}))
    alone = claims.optimum_per_size(world)  # Xi at k = N - 1 is the last k's, in any order
    for case, quantities in alone.numbers.items():
        assert {q: n.value for q, n in read.numbers[case].items()} == pytest.approx(
            {q: n.value for q, n in quantities.items()}
        )


def test_the_map_s_claims_judge_the_k_star_the_map_found_not_their_own():
    runs = _map(_falling)
    found = landscape.analyse(landscape.k_sweeps(runs), resamples=1)
    assert claims.k_star_falls_across_the_map(runs).verdict == HOLDS
    rising = dataclasses.replace(found, ridge=found.ridge.assign(k_star=found.ridge["rho"] * 100))
    figure = types.SimpleNamespace(found=rising)  # a landscape figure's result, as analyse's
    claim = claims.k_star_falls_across_the_map(claims.Data(runs, {"landscape": figure}))
    assert claim.verdict == FAILS, claim.ours


def test_a_mean_leaves_out_nan_unless_told_not_to():
    assert claims.Number.mean([1.0, math.nan, 3.0]) == (2.0, pytest.approx(1.0))
    assert math.isnan(claims.Number.mean([1.0, math.nan, 3.0], skip_nan=False).value)


def test_a_claim_lists_densities_ascending_and_the_map_s_claims_name_the_map_first():
    assert claims.values("fig4", "rho", 2) == [0.08, 0.056, 0.041]  # the curves' order
    assert claims.listed("fig4", "rho", 2) == "0.041, 0.056, 0.08"
    labels = {check.__name__: check.label for check in claims.CHECKS}
    assert labels["k_star_law"] == "Figs. landscape, 4, 7"  # not landscape_unfitted


def test_low_k_explores_more_states_its_bar_as_a_negative_rank_correlation():
    claim = claims.low_k_explores_more(WORLDS["low_k_explores_more"][HOLDS]())
    assert f"below {-claims.RANK} at " in claim.claim and claims.RANK > 0


def test_a_k_star_that_stays_level_for_one_step_never_rises():
    claim = claims.k_star_falls_with_rho(
        _fig4c(lambda rho: {0.08: 10, 0.056: 10, 0.041: 20}[rho], lambda rho: 0.6)
    )
    assert claim.value("densities", claims.K_STAR_NEVER_RISES.quantity) == 0
    assert claim.value("densities", claims.K_STAR_FALLS.quantity) == 1  # nor a fall
    assert claim.verdict == HOLDS, claim.ours


def test_a_k_star_that_falls_only_weakly_across_the_map_is_partly_falling():
    assert claims.K_STAR_WITH_RHO.grade(-0.5) == PARTLY
    assert claims.K_STAR_WITH_RHO.grade(0.1) == FAILS


def test_a_k_star_at_n_minus_1_is_not_inside_and_one_size_has_no_optimum_to_compare():
    claim = claims.optimum_per_size(WORLDS["optimum_per_size"][PARTLY]())
    assert {claim.value(f"N={n}", claims.INSIDE.quantity) for n in (20, 30, 40, 50)} == {0}
    one = table(along_k(0.0444, ns=(50,)), lambda p: p.k / p.N)
    with pytest.raises(claims.MissingRuns):
        claims.optimum_per_size(one)


def test_the_law_s_text_gives_the_power_law_s_held_out_error():
    world = WORLDS["k_star_law"][HOLDS]()
    claim = claims.k_star_law(world)
    data = landscape.law_points(
        pd.concat(claims._map_ridge(claims.Data.of(world), at_least=1).values())
    )
    power = next(f for f in landscape.FORMS if f.name == "power")
    rms = landscape.judge(power, data).rms()
    assert f"the power law k*/N = a (rho N)^b held out: RMS {rms:.3f} against" in claim.ours


def test_a_rank_correlation_needs_three_points_and_the_transition_ends_below_0_95():
    assert math.isnan(claims._spearman([1.0, 2.0], [1.0, 2.0]))  # two points always rank +-1
    assert claims._spearman([1.0, 2.0, 3.0], [3.0, 2.0, 1.0]) == pytest.approx(-1.0)
    points = pd.DataFrame({"xi": [0.05, 0.1, 0.5, 0.95]})
    assert claims._transition(points)["xi"].tolist() == [0.1, 0.5]  # as phases.in_transition


def test_the_high_phase_is_judged_half_a_decade_above_the_paper_s_boundary():
    assert math.log10(claims.HIGH_PHASE_RHO) == pytest.approx(-1 + 0.5)  # the paper's 10^-1
    assert math.log10(claims.LOW_PHASE_RHO) == pytest.approx(-3)


def test_a_crossover_is_read_above_the_higher_k_s_last_lead_not_before_it():
    # k = 5 ahead at 1e-3, k = 20 at 1e-2 and 3e-2, k = 5 again at 0.1: the crossover is
    # 0.03..0.1, not back to 1e-3.
    twice = curves_table(
        {5: [0.05, 0.02, 0.2, 0.4, 0.9, 1.0], 20: [0.0, 0.02, 0.3, 0.5, 0.85, 1.0]}
    )
    claim = claims.crossover_in_transition(twice)
    assert "5/20: rho 0.03..0.1)" in claim.ours, claim.ours


def test_three_densities_that_every_k_ran_are_enough_to_look_for_a_crossover():
    three = curves_table({5: [0.02, 0.3, 0.9], 20: [0.1, 0.2, 0.8]}, rhos=(3e-3, 1e-2, 3e-2))
    claim = claims.crossover_in_transition(three)
    assert claim.value("pairs", "pairs that cross") == 1, claim.ours
    two = curves_table({5: [0.02, 0.3], 20: [0.1, 0.2]}, rhos=(3e-3, 1e-2))
    with pytest.raises(claims.MissingRuns, match=r"\(need 3\)"):
        claims.crossover_in_transition(two)


def test_xi_spanning_exactly_0_to_1_along_k_still_rises_with_k():
    world = table(along_k(0.02), lambda p: (p.k - 1) / (p.N - 2))  # 0 at k = 1, 1 at N - 1
    claim = claims.xi_rises_with_k_at_low_density(world)
    assert claim.verdict == HOLDS, claim.ours


def test_theta_s_fall_is_measured_across_a_transition_of_two_densities():
    # Every k in the transition at rho = 1e-2 and 3e-2 only, Theta 0.8 and then 0.3 there.
    theta = {0.01: 0.8, 0.03: 0.3}
    two = curves_table(
        {k: [0.0, 0.02, 0.3, 0.6, 0.95, 1.0] for k in (5, 15, 20, 35)},
        theta=lambda p: theta.get(round(p.rho, 6), 0.5),
    )
    claim = claims.theta_falls_as_xi_rises(two)
    assert claim.value("k=5", claims.THETA_FALLS.quantity) == pytest.approx(0.5)
    assert "k=5: nan, fall 0.5 (2 densities)" in claim.ours  # two points: no rank correlation


def test_theta_s_fall_is_from_the_transition_s_first_density_to_its_last():
    runs = WORLDS["theta_falls_as_xi_rises"][HOLDS]()
    claim = claims.theta_falls_as_xi_rises(runs)
    for label in claims.grid("fig3"):
        t = claims._transition(claims.curve(runs, **label))
        drop = claim.value(f"k={label['k']}", claims.THETA_FALLS.quantity)
        assert len(t) > 2 and drop == pytest.approx(t["theta"].iloc[0] - t["theta"].iloc[-1])


def test_the_claims_texts_name_the_ends_they_read():
    extremes = claims.theta_extremes(WORLDS["theta_extremes"][HOLDS]())
    assert f"for {claims.HIGH_END[0]} <= " in extremes.claim
    assert "Xi >= 0.8 for 0.08 <= rho <= 1 (N = 50)" in extremes.claim, extremes.claim
    assert "k=5, 0.08 <= rho <= 1: " in extremes.ours, extremes.ours
    falls = claims.k_star_falls_across_the_map(WORLDS["k_star_falls_across_the_map"][HOLDS]())
    # k* at the map's lowest density first, to k* at its highest
    first, last = _falling(0.01, 20), _falling(0.06, 20)
    assert f"N=20: Spearman(rho, k*) -1, k* {first} at rho 0.01 to {last} at 0.06;" in falls.ours


def test_the_bars_of_clustering_and_of_a_best_k_at_the_end_are_the_claims_numbers():
    # clustering within a factor 2 of the transition's start, either way
    assert claims.CLUSTER_AFTER.grade(0.5) == HOLDS and claims.CLUSTER_AFTER.grade(0.4) == FAILS
    assert claims.CLUSTER_BEFORE.grade(2.0) == HOLDS and claims.CLUSTER_BEFORE.grade(2.1) == FAILS
    # a best k within 2 of N - 1 is at the end
    assert claims.BEST_AT_THE_END.grade(2) == HOLDS and claims.BEST_AT_THE_END.grade(3) == FAILS


def test_the_map_s_claims_need_an_n_with_three_transition_densities_and_two_k():
    runs = _map(_falling)
    lowest = np.sort(runs["rho"].round(9).unique())
    assert set(claims._map_ridge(claims.Data.of(runs[runs["rho"].round(9).isin(lowest[:3])]))) == {
        20,
        30,
        40,
    }
    with pytest.raises(claims.MissingRuns):
        claims._map_ridge(claims.Data.of(runs[runs["rho"].round(9).isin(lowest[:2])]))
    one_k = curves_table({5: [0.02, 0.3, 0.6, 0.9, 1.0, 1.0]})
    with pytest.raises(claims.MissingRuns):
        claims.crossover_in_transition(one_k)


def test_a_density_with_as_many_k_as_a_k_sweep_needs_is_on_the_map():
    runs = _map(_falling)
    eight = runs[runs["k"].isin(range(2, 2 * landscape.K_SWEEP + 1, 2))]  # k = 2, 4, .., 16
    assert (eight.groupby(["N", "L"])["k"].nunique() == landscape.K_SWEEP).all()
    assert set(claims._map_ridge(claims.Data.of(eight))) == {20, 30, 40}
    with pytest.raises(claims.MissingRuns):
        claims._map_ridge(claims.Data.of(eight[eight["k"] != 16]))


def test_theta_star_s_ranges_split_at_xi_star_0_5_and_need_two_densities_each():
    ridge = pd.DataFrame({"xi_star": [0.2, 0.3, 0.5, 0.6, 0.8], "theta_star": [0.6] * 5})
    ridge.loc[2, "theta_star"] = 0.9  # Xi* = 0.5 exactly: of the upper range
    _, upper, lower = claims.theta_star_plateau(ridge)
    assert upper == pytest.approx(0.3) and lower == pytest.approx(0.0)
    one = pd.DataFrame({"xi_star": [0.2, 0.3, 0.6], "theta_star": [0.6, 0.7, 0.6]})
    assert math.isnan(claims.theta_star_plateau(one)[1])  # one density above: no range
    one = pd.DataFrame({"xi_star": [0.3, 0.6, 0.8], "theta_star": [0.6, 0.7, 0.6]})
    assert math.isnan(claims.theta_star_plateau(one)[2])  # one density below: no range
    two = pd.DataFrame({"xi_star": [0.2, 0.3, 0.6, 0.8], "theta_star": [0.6, 0.7, 0.6, 0.7]})
    assert claims.theta_star_plateau(two)[1] == pytest.approx(0.1)


def test_two_densities_of_fig_4c_are_enough_and_two_k_of_fig_4a_are_not():
    world = WORLDS["theta_star_constant"][HOLDS]()
    two = world[~np.isclose(world["rho"], 0.041)]
    assert claims.theta_star_constant(two).verdict == HOLDS
    with pytest.raises(claims.MissingRuns):  # curves_cross ranks k: it needs three
        claims.curves_cross(curves_table({5: [0.0, 0.1, 0.5, 0.9, 1.0, 1.0]} | {10: [0.0] * 6}))
    assert claims.LOW_K_EXPLORES.quantity.endswith(f"< {-claims.RANK}")


def test_a_rank_correlation_of_theta_with_k_needs_three_k_of_fig_4b():
    world = WORLDS["low_k_explores_more"][HOLDS]()
    three = claims.low_k_explores_more(world[world["k"].isin((5, 10, 20))])
    assert three.verdict == HOLDS, three.ours
    two = claims.evaluate(claims.low_k_explores_more, world[world["k"].isin((5, 10))])
    assert two.verdict == claims.NO_DATA and "(need 3)" in two.ours, two.ours


def test_a_k_star_that_rises_by_one_k_rises():
    # From the lowest density up: k* 20, 10, 11, a fall and then a rise by one.
    claim = claims.k_star_falls_with_rho(
        _fig4c(lambda rho: {0.08: 11, 0.056: 10, 0.041: 20}[rho], lambda rho: 0.6)
    )
    assert claim.value("densities", claims.K_STAR_NEVER_RISES.quantity) == 1
    assert claim.verdict == PARTLY, claim.ours
    assert "as rho rises through 0.041, 0.056, 0.08 it never rises" in claim.claim


def test_the_10_90_percent_range_of_theta_star_takes_half_of_one_outlying_density():
    # N = 20 alone, its Theta* 0.29 lower at the lowest of its six densities, level at the
    # others: the 10th percentile lies halfway between the two lowest, a range of 0.145 (<= 0.15).
    # Likewise the 90th, halfway between the two highest, with Theta* 0.29 higher at the last.
    for outlier in (lambda rho: -0.29 * (rho < 0.011), lambda rho: 0.29 * (rho > 0.059)):
        runs = _map(_falling, lambda rho, n, outlier=outlier: 0.6 + outlier(rho))
        claim = claims.theta_star_constant_across_the_map(runs[runs["N"] == 20])
        range_ = claim.value("N=20", claims.THETA_STAR_PERCENTILES.quantity)
        assert range_ == pytest.approx(0.145) and claim.verdict == HOLDS, claim.ours
        assert "6 densities, Theta* " in claim.ours and ", 10-90% range 0.145." in claim.ours


def test_a_finding_is_never_changed_once_made():
    finding = claims.Finding("a claim", "our numbers")
    with pytest.raises(dataclasses.FrozenInstanceError):
        finding.ours = "other numbers"


def test_k_5_at_xi_0_8_exactly_tracks_well():
    # k = 5's Xi capped at 0.8: 0.8 exactly throughout the band 0.08..1, Theta 0.5 there.
    def xi(p):
        return min(xi_of(p), claims.TRACKS_WELL) if p.k == 5 else xi_of(p)

    world = table(density(**N50_K4), xi, lambda p: 1 - xi_of(p) if p.k == 35 else 0.5)
    claim = claims.theta_extremes(world)
    assert claim.verdict == HOLDS, claim.ours
    assert "9 of 9 densities with Xi >= 0.8, Theta there 0.5..0.5" in claim.ours, claim.ours


def test_losses_that_share_one_k_beyond_k_star_have_no_range_to_compare():
    # N = 20's k* is N - 1 = 19 (no loss beyond it), where the other sizes' losses have begun:
    # the curves share k = 19 (k/N = 0.95) alone, a point, not a range.
    world = _peaked(lambda n: 19 if n == 20 else int(0.3 * n), lambda n, k: (k / n - 0.3) ** 2)
    claim = claims.losses_scale_with_k_over_N(world)
    assert "against k/N nan, against k nan" in claim.ours, claim.ours
    assert set(claim.numbers) == {"against k/N"} and claim.verdict == FAILS


def test_half_the_pairs_of_k_must_cross_and_one_crossing_inside_is_partly():
    # k = 5 and 20 cross inside the transition: k = 20 ahead at 3e-3 (Xi 0.1), k = 5 from 1e-2.
    low, high = [0.0, 0.02, 0.3, 0.6, 0.9, 1.0], [0.0, 0.1, 0.2, 0.5, 0.8, 1.0]
    # k = 10 ahead of k = 5 only at 3e-3 (Xi 0.06: below the transition), never behind 20.
    two = claims.crossover_in_transition(
        curves_table({5: low, 10: [0.0, 0.06, 0.2, 0.5, 0.8, 1.0], 20: high})
    )
    assert two.value("pairs", "pairs that cross") == 2
    assert two.value("pairs", "crossings inside the transition") == 1
    assert two.verdict == PARTLY, two.ours  # 2 of 3 pairs cross, 1 of the 2 inside
    # k = 10 never behind either (ahead from 3e-3 to 0.1): one pair of three crosses.
    one = claims.crossover_in_transition(
        curves_table({5: low, 10: [0.0, 0.2, 0.35, 0.65, 0.95, 1.0], 20: high})
    )
    assert one.value("pairs", "pairs that cross") == 1
    assert one.value("pairs", "crossings inside the transition") == 1
    assert one.verdict == FAILS, one.ours


def test_theta_star_within_exactly_0_1_is_a_plateau():
    # From Xi* = 0.3 on Theta* spans 0.2 - 0.1, which is 0.1 exactly.
    ridge = pd.DataFrame(
        {"xi_star": [0.2, 0.3, 0.4, 0.6, 0.8], "theta_star": [0.5, 0.2, 0.1, 0.2, 0.1]}
    )
    assert claims.theta_star_plateau(ridge)[0] == pytest.approx(0.3)


def test_a_density_where_the_best_k_has_xi_0_1_exactly_tracks():
    # Every k at Xi 0.1 at rho = 3e-3, where Theta rises with k; it falls with k elsewhere.
    def theta(p):
        return p.k / 50 if round(p.rho, 6) == 3e-3 else 1 - p.k / 50

    ks = (5, 10, 20, 30, 40)
    world = curves_table({k: [0.0, 0.1, 0.5, 0.9, 1.0, 1.0] for k in ks}, theta=theta)
    claim = claims.low_k_explores_more(world)
    assert "below -0.8 at 4 of 5 densities" in claim.ours, claim.ours
    assert claim.verdict == PARTLY  # 80 %: short of 90 %


def test_a_transition_of_one_density_has_no_fall_of_theta():
    one = curves_table({k: [0.0, 0.02, 0.5, 0.96, 1.0, 1.0] for k in (5, 15, 20, 35)})
    claim = claims.theta_falls_as_xi_rises(one)
    assert math.isnan(claim.value("k=5", claims.THETA_FALLS.quantity))
    assert "k=5: nan, fall nan (1 densities)" in claim.ours, claim.ours


def _fig1_on_one_grid(xi):
    """Fig. 1's curves, every N at the same 31 densities (1e-3 to 1), Xi ``xi(p)``: on the
    claims' shared grid of log rho, a row then lies between the same two densities of each N."""
    rhos = np.geomspace(1e-3, 1, 31)
    points = [
        Params(N=n, k=k, L=math.sqrt(n / rho))
        for n in (20, 30, 40, 50)
        for k in claims.values("fig1", "k")
        if k <= n - 1
        for rho in rhos
    ]
    return table(points, xi)


def test_a_density_near_the_high_phase_where_every_n_tracks_alike_is_not_left_out():
    # Every N at the same densities, Xi rising with N, but at k = 10 all at 0.8 exactly for
    # rho 0.035 .. 0.071: there Spearman(N, Xi) is undefined, and so is k = 10's mean.

    def xi(p):
        if p.k == 10 and 10**-1.45 < p.rho < 10**-1.15:
            return 0.8
        return logistic(p.rho, -1.5) + (p.N - 20) / 1000

    claim = claims.larger_swarms_near_high_phase(_fig1_on_one_grid(xi))
    assert math.isnan(claim.value("k=10", claims.TRACKS_WITH_N.quantity)), claim.ours
    assert claim.value("k=15", claims.TRACKS_WITH_N.quantity) == pytest.approx(1.0)
    assert claim.verdict == PARTLY, claim.ours


def test_a_rank_correlation_of_values_spanning_exactly_1_is_defined():
    assert claims._spearman([0.0, 0.5, 1.0], [0.1, 0.2, 0.3]) == pytest.approx(1.0)


def test_one_curve_of_fig_2_is_enough_to_judge_clustering():
    world = WORLDS["clustering_onset"][HOLDS]()
    claim = claims.evaluate(claims.clustering_onset, world[world["k"] == 5])
    assert claim.verdict == HOLDS, claim.ours
    assert claim.ours.endswith("; not in the data: N=50 k=15, N=50 k=20, N=50 k=35."), claim.ours


def test_a_map_without_transition_densities_says_so_for_the_law():
    below = _map(_falling, xi_star=lambda rho: 0.05)  # Xi* below the transition everywhere
    claim = claims.evaluate(claims.k_star_law, below)
    assert claim.verdict == claims.NO_DATA
    assert claim.ours == "runs missing: no N with 1 transition densities that have a k sweep"


def test_a_weak_trend_of_the_transition_s_start_with_k_is_none():
    # In log10 rho: starts ranked 3, 5, 4, 1, 2 by k (Spearman -0.6), full tracking later
    # with every k (+1).
    start = {5: -2.2, 10: -2.0, 20: -2.1, 30: -2.4, 40: -2.3}
    full = {5: -1.5, 10: -1.4, 20: -1.3, 30: -1.2, 40: -1.1}

    def xi(p):  # a sigmoid at 0.1 at rho = 10^start and 0.95 at 10^full
        width = (full[p.k] - start[p.k]) / math.log(9 * 19)
        return logistic(p.rho, start[p.k] + width * math.log(9), width=width)

    claim = claims.curves_cross(table(density(**N50_K5), xi))
    assert claim.value("start", claims.EARLIER_START.quantity) == pytest.approx(-0.6)
    assert claim.verdict == PARTLY, claim.ours


def test_fig_4c_with_all_its_densities_names_them_and_none_missing():
    claim = claims.theta_star_constant(WORLDS["theta_star_constant"][HOLDS]())
    assert "across rho = 0.041, 0.056, 0.08 (N = 50)" in claim.claim, claim.claim
    assert claim.ours.endswith("; range 0.000."), claim.ours


def test_larger_swarms_explore_more_needs_three_sizes_of_fig_5():
    # Two sizes always rank +-1: no rank correlation, so no data rather than "does not hold".
    world = _explore_by_N({30: 0.5, 40: 0.6, 50: 0.7})
    claim = claims.evaluate(claims.larger_swarms_explore_more, world[world["N"] != 30])
    assert claim.verdict == claims.NO_DATA and "(need 3)" in claim.ours, claim.ours


def test_a_mean_xi_over_n_of_exactly_0_7_is_near_the_high_phase():
    # Every N at the same densities; at k = 10 every N flat from rho 0.32 on, at 0.7 - 1/8,
    # 0.7, 0.7 and 0.7 + 1/8 (their mean 0.7 exactly), at 0 below; the other k hold.
    edge = {20: -0.125, 30: 0.0, 40: 0.0, 50: 0.125}

    def xi(p):
        if p.k == 10:
            return claims.UPPER_TRANSITION + edge[p.N] if p.rho > 0.3 else 0.0
        return logistic(p.rho, -1.5) + (p.N - 20) / 1000

    claim = claims.larger_swarms_near_high_phase(_fig1_on_one_grid(xi))
    assert claim.value("k=10", claims.TRACKS_WITH_N.quantity) > claims.TRACKS_WITH_N.holds
    assert claim.verdict == HOLDS, claim.ours


def test_check_all_reads_a_figure_s_result_only_of_the_same_settings():
    world, drawn = _fig7_peaked()
    panel = drawn.panels[0]  # its optima moved to k = N - 1: no optimum inside
    moved = dataclasses.replace(panel, optima=panel.optima.assign(k_star=panel.optima["N"] - 1))
    edited = dataclasses.replace(drawn, panels=(moved, *drawn.panels[1:]))
    other = dataclasses.replace(edited, base=Params.preset("reference"))

    def optimum_row(result):
        rows = claims.check_all(world, published=False, figures=["fig7"], results={"fig7": result})
        return next(row for row in rows if row.quote == claims.optimum_per_size.quote)

    assert Params.preset(FIGURES["fig7"].preset) == Params()  # the runs' settings
    assert optimum_row(edited).verdict == PARTLY  # the figure's optima, read
    assert optimum_row(other).verdict == HOLDS  # another preset's: the check's own


def test_xi_below_0_7_is_not_near_the_high_phase():
    # Every N at the same densities: larger N track better where Xi >= 0.55, worse below.
    def xi(p):
        base = logistic(p.rho, -1.5)
        sign = 1 if base >= 0.55 else -1
        return base + sign * base * (1 - base) * (p.N - 20) / 100

    claim = claims.larger_swarms_near_high_phase(_fig1_on_one_grid(xi))
    assert claim.verdict == HOLDS, claim.ours
    assert "(densities where the mean Xi over N is 0.7..0.95)" in claim.claim


def test_a_curve_of_fig_2_with_no_density_beyond_its_lowest_5_is_not_judged():
    # The figure's panel, k = 5 cut to its 5 lowest densities, with its start above them all.
    runs = WORLDS["clustering_onset"][HOLDS]()
    panel = claims.Data.of(runs).panel("fig2", 1)
    points, bounds = panel.points, panel.boundaries
    lowest = points[points["curve"] == "k=5"].nsmallest(claims.LOW_LEVEL, "rho")
    cut = pd.concat([points[points["curve"] != "k=5"], lowest], ignore_index=True)
    above = bounds.assign(
        rho_transition=np.where(bounds["curve"] == "k=5", 1.0, bounds["rho_transition"])
    )
    edited = dataclasses.replace(panel, points=cut, boundaries=above)
    figure = types.SimpleNamespace(panels=(edited, edited))  # a figure's result, as analyse's
    claim = claims.clustering_onset(claims.Data(runs, {"fig2": figure}))
    assert set(claim.numbers) == {"k=15", "k=20", "k=35"} and "k=5: not judged" in claim.ours
    assert claim.verdict == HOLDS, claim.ours


def test_no_optimum_at_low_density_needs_only_the_two_sizes_it_names():
    world = WORLDS["no_optimum_at_low_density"][HOLDS]()
    claim = claims.no_optimum_at_low_density(world[world["N"].isin(claims.NO_OPTIMUM_SIZES)])
    assert set(claim.numbers) == {"N=20", "N=30"} and claim.verdict == HOLDS, claim.ours


def test_a_k_star_that_falls_by_one_k_falls():
    # From the lowest density up: k* 11, 10, 10, a fall by one and then level.
    claim = claims.k_star_falls_with_rho(
        _fig4c(lambda rho: {0.08: 10, 0.056: 10, 0.041: 11}[rho], lambda rho: 0.6)
    )
    assert claim.value("densities", claims.K_STAR_FALLS.quantity) == 1
    assert claim.verdict == HOLDS, claim.ours


def test_a_lead_of_exactly_0_02_either_way_is_none():
    # k = 20 ahead by 0.03 at 1e-3, then behind k = 5 by 0.04 - 0.02, which is 0.02 exactly.
    level = [0.3, 0.6, 0.9, 1.0]
    behind = curves_table({5: [0.0, 0.04, *level], 20: [0.03, 0.02, *level]})
    # k = 20 ahead by 0.04 - 0.02 at 1e-3, then behind k = 5 by 0.2.
    ahead = curves_table({5: [0.02, 0.3, *level], 20: [0.04, 0.1, *level]})
    for world in (behind, ahead):
        claim = claims.crossover_in_transition(world)
        assert claim.value("pairs", "pairs that cross") == 0
        assert "(5/20: no crossing)" in claim.ours, claim.ours


def test_a_held_out_error_beyond_twice_the_bar_is_not_even_partly():
    # k*/N = c_N (rho N)^-0.5 (times the scatter) with c_N = 0.25, 0.36, 0.25: N = 30's
    # held-out error is between twice and three times the bar, the others within twice.
    c = {20: 0.25, 30: 0.36, 40: 0.25}
    claim = claims.k_star_law(
        _map(lambda rho, n: round(_scatter(rho) * c[n] * n / (rho * n) ** 0.5))
    )
    error = claim.bars[0]
    assert 2 * error.holds < claim.value("N=30", error.quantity) <= 3 * error.holds
    assert claim.value("N=20", error.quantity) <= 2 * error.holds
    assert claim.verdict == FAILS, claim.ours


def test_the_optimum_s_text_counts_the_sizes_with_an_interior_optimum():
    holds = claims.optimum_per_size(WORLDS["optimum_per_size"][HOLDS]())
    assert holds.ours.endswith("; interior optimum for 4 of 4."), holds.ours
    at_the_end = claims.optimum_per_size(WORLDS["optimum_per_size"][PARTLY]())  # k* = N - 1
    assert at_the_end.ours.endswith("; interior optimum for 0 of 4."), at_the_end.ours


def test_a_k_star_lower_by_one_at_a_larger_size_is_not_ordered():
    best = {20: 6, 30: 9, 40: 8, 50: 15}
    world = _peaked(lambda n: best[n], lambda n, k: (k - best[n]) / 100)
    claim = claims.optimum_per_size(world)
    assert claim.value("k_star", claims.K_STAR_RISES.quantity) == -1
    assert claim.verdict == PARTLY, claim.ours


def test_a_curve_tracking_at_rho_1e_3_exactly_is_not_in_the_low_phase():
    # N = 40's curves also run at L = 200, a density of 40 / 200^2 = 1e-3 exactly, at Xi 0.5.
    at = [Params(N=40, k=k, L=200.0) for k in (10, 15, 25)]
    assert {p.rho for p in at} == {claims.LOW_PHASE_RHO}
    world = table(density() + at, lambda p: 0.5 if p.L == 200.0 else logistic(p.rho, -1.5))
    claim = claims.three_phases(world)
    assert claim.value("k=10, N=40", claims.LOW_PHASE.quantity) == 0.5
    assert claim.verdict == PARTLY, claim.ours


def test_rho_l_rising_to_twice_its_level_clusters_and_to_1_4_times_does_not():
    # rho_L / rho = 1 + 4 Xi (as in the worlds above), capped at ``top`` times its level.
    def capped(top):
        return table(
            density(**N50_K4), xi_of, rho_local=lambda p: p.rho * min(1 + 4 * xi_of(p), top)
        )

    assert claims.clustering_onset(capped(2.0)).verdict == HOLDS
    assert claims.clustering_onset(capped(1.4)).verdict == FAILS


def test_xi_rising_with_k_at_a_rank_correlation_of_0_8_is_not_counted_as_rising():
    # Below k* = 19 of every N: N = 20's Xi in an order of rank correlation 0.8 with k (19
    # points), the others' rising; beyond 19 Xi falls.
    order = [1, 2, 3, 4, 5, 6, 7, 8, 14, 18, 16, 12, 13, 9, 15, 11, 17, 10, 19]

    def xi(p):
        if p.k > 19:
            return 0.19 - (p.k - 19) / 200
        return order[p.k - 1] / 100 if p.N == 20 else p.k / 100

    claim = claims.below_k_star_scales_with_k(table(along_k(0.0444), xi))
    assert claim.value("rises", claims.RISES_WITH_K.quantity) == pytest.approx(0.8)
    assert "k <= 19: Xi rises with k for 3 of 4;" in claim.ours, claim.ours


def test_the_band_s_lowest_density_0_08_is_in_it():
    # k = 5 tracks well at rho = 0.08 (L = 25) and 0.3, but explores little at 0.08; k = 35
    # explores little (0.2) everywhere.
    xi = {5: [0.0, 0.2, 0.5, 0.8, 0.95], 35: [0.0, 0.3, 0.6, 0.9, 1.0]}
    world = curves_table(
        xi | {15: xi[35], 20: xi[35]},
        rhos=(1e-3, 1e-2, 3e-2, 0.08, 0.3),
        theta=lambda p: 0.2 if p.k != 5 else 0.1 if p.L == 25.0 else 0.5,
    )
    claim = claims.theta_extremes(world)
    assert "2 of 2 densities with Xi >= 0.8, Theta there 0.1..0.5" in claim.ours, claim.ours
    assert claim.verdict == PARTLY


def test_larger_swarms_near_the_high_phase_needs_three_sizes_in_each_panel():
    # Fig. 1c (k = 25) with N = 40 and 50 only: two sizes always rank +-1, no rank correlation.
    world = _larger_near_high(lambda k: 1)
    two = world[(world["k"] != 25) | (world["N"] != 30)]
    claim = claims.evaluate(claims.larger_swarms_near_high_phase, two)
    assert claim.verdict == claims.NO_DATA and "(need 3)" in claim.ours, claim.ours


def test_a_k_star_at_n_minus_2_is_inside():
    world = _peaked(lambda n: n - 2, lambda n, k: (k - n + 2) / 10)  # Xi at N - 1 lower by 0.1
    claim = claims.optimum_per_size(world)
    assert claim.value("N=20", claims.INSIDE.quantity) == 1
    assert claim.verdict == HOLDS, claim.ours


def test_three_k_of_fig_4a_are_enough_to_rank():
    world = WORLDS["curves_cross"][HOLDS]()
    claim = claims.curves_cross(world[world["k"].isin((5, 10, 20))])
    assert claim.verdict == HOLDS, claim.ours


def test_a_curve_short_of_full_tracking_at_rho_10_to_the_minus_0_5_exactly_fails_there():
    # N = 30's curves also run at a width where 30 / L^2 is 10^-0.5 exactly, at Xi 0.9.
    at = [Params(N=30, k=k, L=9.740037464252968) for k in (10, 15, 25)]
    assert {p.rho for p in at} == {claims.HIGH_PHASE_RHO}
    world = table(density() + at, lambda p: 0.9 if p in at else logistic(p.rho, -1.5))
    claim = claims.three_phases(world)
    assert claim.value("k=10, N=30", claims.HIGH_PHASE.quantity) == 0.9
    assert claim.verdict == PARTLY, claim.ours


def test_the_law_with_one_transition_density_per_n_is_tried():
    # Xi* in the transition (0.5) at the lowest density of the map only: too few to fit.
    one = _map(_falling, xi_star=lambda rho: 0.5 if rho < 0.011 else 0.05)
    assert {len(part) for part in claims._map_ridge(claims.Data.of(one), at_least=1).values()} == {
        1
    }
    claim = claims.evaluate(claims.k_star_law, one)
    assert claim.ours.startswith("runs missing: no law: "), claim.ours  # the law's own reason


def test_theta_star_s_text_says_from_which_xi_star_it_stays_within_the_bar():
    claim = claims.theta_star_constant_where_it_can_hold(
        WORLDS["theta_star_constant_where_it_can_hold"][HOLDS]()
    )
    assert re.search(
        r"N=20: range 0\.000 at Xi\* >= 0\.5, .+ below; within 0\.1 from Xi\* = 0\.\d\d on",
        claim.ours,
    ), claim.ours


def test_a_density_of_exactly_1e_3_is_in_the_low_phase_of_fig_a1():
    # Fig. A1's curves above 1e-3 only, and at a width where 50 / L^2 is 1e-3 exactly.
    at = [Params(N=50, k=20, L=223.60679774997897, n_local=m) for m in (3, 4, 6, 10, 16)]
    assert {p.rho for p in at} == {claims.LOW_PHASE_RHO}
    excess = {3: 3.0, 4: 2.5, 6: 2.0, 10: 1.5, 16: 1.2}
    above = [p for p in density(ns=(50,), ks=(20,), n_locals=tuple(excess)) if p.rho > 1e-3]
    world = table(above + at, xi_of, rho_local=lambda p: p.rho * (1 + excess[p.n_local]))
    claim = claims.fewer_neighbours_diverge_more(world)
    assert claim.verdict == HOLDS, claim.ours


def test_a_mean_xi_over_n_of_exactly_0_95_is_past_the_high_phase_s_approach():
    # Every N at the same densities, Xi rising with N below 0.95; at k = 10 every N flat from
    # rho 0.32 on, at 0.95 + 1/32, 0.95, 0.95 and 0.95 - 1/32 (their mean 0.95 exactly),
    # falling with N there.
    edge = {20: 1 / 32, 30: 0.0, 40: 0.0, 50: -1 / 32}

    def xi(p):
        if p.k == 10 and p.rho > 0.3:
            return phases.XI_HIGH + edge[p.N]
        return logistic(p.rho, -1.5) + (p.N - 20) / 1000

    claim = claims.larger_swarms_near_high_phase(_fig1_on_one_grid(xi))
    assert claim.value("k=10", claims.TRACKS_WITH_N.quantity) == pytest.approx(1.0)
    assert claim.verdict == HOLDS, claim.ours


def test_an_n_with_one_density_in_the_upper_transition_leaves_the_others_judged():
    runs = WORLDS["theta_star_constant_where_it_can_hold"][HOLDS]()
    top = np.sort(runs["rho"].round(9).unique())[-2:]  # N = 20 without its two highest
    cut = runs[(runs["N"] != 20) | ~runs["rho"].round(9).isin(top)]
    claim = claims.theta_star_constant_where_it_can_hold(cut)
    assert "N=20: fewer than 2 densities with Xi* >= 0.5" in claim.ours, claim.ours
    assert set(claim.numbers) == {"N=30", "N=40"} and claim.verdict == HOLDS
