"""The paper's findings, each checked against a sweep's table: the claim, our numbers, a verdict.

Each check reads the runs of the paper's figures (:data:`swarm_abm.paper.FIGURES`) from a
sweep's tidy table and returns a :class:`Claim`: what the paper says (in our words, with its
figure), what our runs give, and ``holds``, ``partly`` or ``does not hold``. The bars that
turn a number into a verdict are stated in each claim's text, so a reader can disagree
with a bar and still use the numbers. A claim whose runs are missing says so (``no data``).

:func:`check_all` runs every check; :func:`report_lines` makes the report's Markdown table.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np
import pandas as pd
from scipy import stats

from . import phases
from .metrics import RUN_METRICS
from .params import Params
from .sweep import FIELDS

HOLDS, PARTLY, FAILS, NO_DATA = "holds", "partly", "does not hold", "no data"
NS = (20, 30, 40, 50)


def _ns(k: int) -> list[int]:
    """The swarm sizes a connectivity k exists for (k <= N - 1)."""
    return [n for n in NS if k <= n - 1]


class Claim(NamedTuple):
    """One finding of the paper and what our runs say of it."""

    figure: str
    claim: str
    ours: str
    verdict: str


class MissingRuns(LookupError):
    """The table lacks the runs a check needs."""


# -- reading the table -----------------------------------------------------------------------

_CURVE_FIELDS = ("N", "k", "L", "strategy", "n_local")


def runs_of(table: pd.DataFrame, base: Params) -> pd.DataFrame:
    """The runs whose parameters are ``base`` but for N, k, L, strategy and n_local."""
    keep = pd.Series(True, index=table.index)
    for name in FIELDS:
        if name not in _CURVE_FIELDS:
            value = getattr(base, name)
            keep &= table[name].isna() if value is None else table[name] == value
    return table[keep]


def curve(
    runs: pd.DataFrame, N: int, k: int | None = None, strategy: str = "adaptive", **fixed
) -> pd.DataFrame:
    """Replicate means along density (``k`` given) or along k (``rho`` given), sorted.

    Raises:
        MissingRuns: if there are no such runs.
    """
    rows = runs[(runs["N"] == N) & (runs["strategy"] == strategy)]
    if k is not None:
        rows = rows[rows["k"] == k]
    n_local = fixed.pop("n_local", Params().n_local)
    rows = rows[rows["n_local"] == n_local]
    if "rho" in fixed:
        rows = rows[np.isclose(rows["rho"], fixed.pop("rho"), rtol=1e-6)]
    if rows.empty:
        raise MissingRuns(f"N={N}, k={k}, {strategy}")
    by = "L" if k is not None else "k"
    means = rows.groupby(by)[[*RUN_METRICS, "rho"]].mean().reset_index()
    return means.sort_values("rho" if by == "L" else "k", ignore_index=True)


def _transition(points: pd.DataFrame) -> pd.DataFrame:
    return points[(points["xi"] >= phases.XI_LOW) & (points["xi"] < phases.XI_HIGH)]


def _verdict(fraction: float) -> str:
    """All of the cases hold: holds; some: partly; none: does not hold."""
    if fraction >= 1.0:
        return HOLDS
    return PARTLY if fraction > 0.0 else FAILS


def _both(first: bool, second: bool) -> str:
    return _verdict((first + second) / 2)


def _g(value: float) -> str:
    return "nan" if not math.isfinite(value) else f"{value:.3g}"


# -- the checks, in the order of the paper ---------------------------------------------------


def three_phases(runs: pd.DataFrame) -> Claim:
    """Three phases for every N: Xi < 0.1 at the lowest densities, >= 0.95 at the highest."""
    parts, ok = [], []
    for n in NS:
        for k in (10, 15, 25):
            if k > n - 1:
                continue
            c = curve(runs, n, k)
            low, high = c["xi"].iloc[0], c["xi"].iloc[-1]
            ok.append(low < phases.XI_LOW and high >= phases.XI_HIGH)
            parts.append(f"N={n}, k={k}: {low:.3f} / {high:.3f}")
    return Claim(
        "Fig. 1",
        f"Three phases for each of N = 20, 30, 40, 50: Xi < {phases.XI_LOW} at the lowest "
        f"densities and Xi >= {phases.XI_HIGH} at the highest (k = 10, 15, 25).",
        f"Xi at the lowest / highest density: {'; '.join(parts)}.",
        _verdict(float(np.mean(ok))),
    )


def transition_start_vs_N(runs: pd.DataFrame) -> Claim:
    """The density where the transition starts hardly depends on N (within a factor 1.5)."""
    parts, spreads = [], []
    for k in (10, 15, 25):
        starts = [phases.crossing(*_rho_xi(curve(runs, n, k)), phases.XI_LOW) for n in _ns(k)]
        spread = max(starts) / min(starts)
        spreads.append(spread)
        parts.append(
            f"k={k}: " + ", ".join(f"{_g(s)}" for s in starts) + f" (max/min {spread:.2f})"
        )
    return Claim(
        "Fig. 1",
        "The density where the transition starts (Xi reaches 0.1) hardly depends on N: "
        "for N = 20..50 it stays within a factor 1.5 (partly: within 2).",
        f"rho at Xi = 0.1 for N = 20, 30, 40, 50 (k = 25: N >= 30): {'; '.join(parts)}.",
        HOLDS if max(spreads) <= 1.5 else PARTLY if min(spreads) <= 2.0 else FAILS,
    )


def _rho_xi(points: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    return points["rho"].to_numpy(), points["xi"].to_numpy()


def clustering_onset(runs: pd.DataFrame) -> Claim:
    """The start of the transition coincides with a rise of Delta rho (within a factor 2)."""
    parts, ok = [], []
    for k in (5, 15, 20, 35):
        c = curve(runs, 50, k)
        start = phases.crossing(*_rho_xi(c), phases.XI_LOW)
        # Delta rho grows with rho even without clustering (rho_L ~ rho); its rise above that
        # is rho_L / rho leaving its low-density level (the mean of the 5 lowest densities).
        ratio = (c["rho_local"] / c["rho"]).to_numpy()
        baseline = ratio[:5].mean()
        rise = phases.crossing(c["rho"].to_numpy(), ratio / baseline, 1.5)
        ok.append(math.isfinite(rise) and 0.5 <= rise / start <= 2.0)
        parts.append(f"k={k}: transition {_g(start)}, clustering {_g(rise)}")
    return Claim(
        "Figs. 1, 2",
        "The transition starts where the trackers start to cluster: the density where Xi "
        "reaches 0.1 and the one where rho_L / rho first exceeds 1.5 times its low-density "
        "level (Delta rho rising faster than rho) lie within a factor 2 (N = 50).",
        f"{'; '.join(parts)}.",
        _verdict(float(np.mean(ok))),
    )


def theta_falls_as_xi_rises(runs: pd.DataFrame) -> Claim:
    """Within the transition, Theta falls as Xi rises (Spearman correlation below -0.8)."""
    parts, ok = [], []
    for k in (5, 15, 20, 35):
        t = _transition(curve(runs, 50, k))
        r = stats.spearmanr(t["xi"], t["theta"]).statistic if len(t) > 2 else math.nan
        ok.append(r < -0.8)
        parts.append(f"k={k}: {_g(r)} ({len(t)} densities)")
    return Claim(
        "Fig. 3",
        "Within the transition phase the exploration ratio Theta falls as Xi rises "
        "(N = 50): the rank correlation of Theta with Xi there is below -0.8.",
        f"Spearman rank correlation of Theta and Xi over the transition: {'; '.join(parts)}.",
        _verdict(float(np.mean(ok))),
    )


def curves_cross(runs: pd.DataFrame) -> Claim:
    """Higher k starts the transition earlier; lower k reaches full tracking earlier."""
    ks = (5, 10, 20, 30, 40)
    bounds = [phases.phase_boundaries(*_rho_xi(curve(runs, 50, k))) for k in ks]
    starts, fulls = zip(*bounds, strict=True)
    r_start = stats.spearmanr(ks, starts).statistic
    r_full = stats.spearmanr(ks, fulls).statistic
    return Claim(
        "Fig. 4a",
        "Higher k starts the transition at a lower density, lower k reaches full tracking "
        "(Xi = 0.95) at a lower density, so the curves cross (N = 50; each trend a rank "
        "correlation with k beyond 0.8 in size).",
        f"k = {', '.join(map(str, ks))}: transition starts at rho = "
        f"{', '.join(_g(s) for s in starts)} (Spearman with k {_g(r_start)}); Xi = 0.95 at "
        f"rho = {', '.join(_g(f) for f in fulls)} (Spearman {_g(r_full)}).",
        _both(r_start < -0.8, r_full > 0.8),
    )


def theta_extremes(runs: pd.DataFrame) -> Claim:
    """At k = 35 Theta nears 0 across the transition; at k = 5 it stays high as Xi does."""
    t35 = _transition(curve(runs, 50, 35))
    c5 = curve(runs, 50, 5)
    band = c5[(c5["rho"] >= 0.08) & (c5["rho"] <= 1.0)]
    high = band[band["xi"] >= 0.8]
    low_theta = t35["theta"].min() if len(t35) else math.nan
    ok35 = low_theta < 0.1
    ok5 = len(high) > 0 and high["theta"].min() >= 0.3
    return Claim(
        "Fig. 3",
        "At k = 35 Theta falls close to zero across the transition (below 0.1 by its end); "
        "at k = 5 the swarm keeps exploring while it tracks well: Theta >= 0.3 wherever "
        "Xi >= 0.8 for 0.08 <= rho <= 1 (N = 50).",
        f"k=35: lowest Theta in the transition {_g(low_theta)}; k=5, 0.08 <= rho <= 1: "
        f"{len(high)} of {len(band)} densities with Xi >= 0.8, Theta there "
        f"{_g(high['theta'].min())}..{_g(high['theta'].max())}.",
        _both(ok35, ok5),
    )


def _optima(runs: pd.DataFrame, rho: float) -> dict[int, pd.Series]:
    out = {}
    for n in NS:
        c = curve(runs, n, rho=rho)
        best = c.loc[c["xi"].idxmax()]
        out[n] = pd.Series({"k_star": int(best["k"]), "xi_star": best["xi"], "curve": c})
    return out


def optimum_per_size(runs: pd.DataFrame) -> Claim:
    """At rho = 0.0444 each N has a k*; smaller swarms: lower best Xi and lower k*."""
    optima = _optima(runs, 0.0444)
    interior = []
    for n, o in optima.items():
        c = o["curve"]
        # An optimum: the best k is inside the range and Xi at k = N - 1 is clearly lower.
        interior.append(o["k_star"] < n - 1 and o["xi_star"] - c["xi"].iloc[-1] > 0.02)
    xs = [optima[n]["xi_star"] for n in NS]
    ks = [optima[n]["k_star"] for n in NS]
    ordered = bool(np.all(np.diff(xs) > 0)) + bool(np.all(np.diff(ks) >= 0))
    return Claim(
        "Fig. 7",
        "At rho = 0.0444 every N = 20..50 has an optimal k* inside 1..N-1 (Xi at k = N - 1 "
        "lower by more than 0.02), and smaller swarms have both a lower best Xi and a "
        "lower k*.",
        "; ".join(
            f"N={n}: k* = {optima[n]['k_star']}, Xi* = {optima[n]['xi_star']:.3f}" for n in NS
        )
        + f"; interior optimum for {sum(interior)} of {len(NS)}.",
        _verdict((sum(interior) / len(NS) + ordered / 2) / 2),
    )


def losses_scale_with_k_over_N(runs: pd.DataFrame) -> Claim:
    """Beyond k*, the loss Xi* - Xi of every N falls on one curve of k/N (spread <= 0.05)."""
    optima = _optima(runs, 0.0444)
    spread = {}
    for axis in ("k_over_N", "k"):
        losses = {}
        for n, o in optima.items():
            c = o["curve"][o["curve"]["k"] >= o["k_star"]]
            x = c["k"] / n if axis == "k_over_N" else c["k"].astype(float)
            losses[n] = (x.to_numpy(), (o["xi_star"] - c["xi"]).to_numpy())
        lo = max(x.min() for x, _ in losses.values())
        hi = min(x.max() for x, _ in losses.values())
        grid = np.linspace(lo, hi, 20) if hi > lo else np.array([])
        on_grid = np.array([np.interp(grid, x, y) for x, y in losses.values()])
        spread[axis] = (
            float(np.mean(on_grid.max(axis=0) - on_grid.min(axis=0))) if grid.size else math.nan
        )
    return Claim(
        "Fig. 7",
        "Beyond k* (rho = 0.0444), the loss of tracking Xi* - Xi looks alike for every N when "
        "plotted against k/N: across N = 20..50 it differs by at most 0.05 on average over the "
        "k/N they share, and by less than when plotted against k.",
        f"mean spread of the loss across N: against k/N {_g(spread['k_over_N'])}, against k "
        f"{_g(spread['k'])}.",
        _both(spread["k_over_N"] <= 0.05, spread["k_over_N"] < spread["k"]),
    )


def no_optimum_at_low_density(runs: pd.DataFrame) -> Claim:
    """At rho = 0.02, Xi of N = 20 and 30 keeps rising with k (best k within 2 of N - 1)."""
    optima = _optima(runs, 0.02)
    parts, ok = [], []
    for n in (20, 30):
        c = optima[n]["curve"]
        r = stats.spearmanr(c["k"], c["xi"]).statistic
        ok.append(optima[n]["k_star"] >= n - 3 and r > 0.8)
        parts.append(f"N={n}: best k = {optima[n]['k_star']} of {n - 1}, Spearman(k, Xi) {_g(r)}")
    return Claim(
        "Fig. 8",
        "At rho = 0.02, Xi of N = 20 and N = 30 keeps rising with k, with no optimum: the "
        "best k is within 2 of N - 1 and Xi rises with k (rank correlation above 0.8).",
        f"{'; '.join(parts)}.",
        _verdict(float(np.mean(ok))),
    )


def baseline_vs_adaptive(runs: pd.DataFrame) -> Claim:
    """The baseline is as poor at low density; adaptive reaches Xi = 0.95 ~10x lower in rho."""
    adaptive = curve(runs, 50, 10)
    baseline = curve(runs, 50, 10, strategy="baseline")
    low = (adaptive["xi"].iloc[:5].mean(), baseline["xi"].iloc[:5].mean())
    full = (
        phases.crossing(*_rho_xi(adaptive), phases.XI_HIGH),
        phases.crossing(*_rho_xi(baseline), phases.XI_HIGH),
    )
    ratio = full[1] / full[0] if math.isfinite(full[1]) else math.inf
    return Claim(
        "Fig. 9",
        "The baseline (memoryless, constant repulsion, k = 10) is as poor as the adaptive "
        "strategy at low density (both Xi < 0.1), and the adaptive strategy reaches full "
        "tracking at a density almost ten times lower (a factor of at least 5; partly: 2).",
        f"mean Xi at the 5 lowest densities: adaptive {low[0]:.3f}, baseline {low[1]:.3f}; "
        f"Xi = 0.95 at rho = {_g(full[0])} (adaptive), {_g(full[1])} (baseline): "
        f"a factor {_g(ratio)}.",
        HOLDS
        if max(low) < phases.XI_LOW and ratio >= 5
        else PARTLY
        if max(low) < phases.XI_LOW and ratio >= 2
        else FAILS,
    )


def larger_swarms_near_high_phase(runs: pd.DataFrame) -> Claim:
    """Near the high-density phase, larger swarms track better than smaller ones."""
    parts, ok = [], []
    for k in (10, 15, 25):
        # Equal widths give each N its own densities: compare on one grid of log rho.
        curves = {n: curve(runs, n, k) for n in _ns(k)}
        lo = max(c["rho"].min() for c in curves.values())
        hi = min(c["rho"].max() for c in curves.values())
        grid = np.geomspace(lo, hi, 80)
        xi = pd.DataFrame(
            {n: np.interp(np.log(grid), np.log(c["rho"]), c["xi"]) for n, c in curves.items()}
        )
        # Densities in the upper transition of the mean curve: 0.7 <= Xi < 0.95.
        xi = xi[(xi.mean(axis=1) >= 0.7) & (xi.mean(axis=1) < phases.XI_HIGH)]
        if xi.empty:
            parts.append(f"k={k}: no densities")
            ok.append(False)
            continue
        r = np.mean([stats.spearmanr(list(xi), row).statistic for row in xi.to_numpy()])
        ok.append(r > 0.5)
        means = ", ".join(f"{n}: {xi[n].mean():.3f}" for n in xi)
        parts.append(f"k={k}: mean Xi by N {means}; mean Spearman(N, Xi) {_g(r)}")
    return Claim(
        "Fig. 1",
        "Near the high-density phase (densities where the mean Xi over N is 0.7..0.95) "
        "larger swarms track better: Xi rises with N (mean rank correlation above 0.5).",
        f"{'; '.join(parts)}.",
        _verdict(float(np.mean(ok))),
    )


CHECKS: tuple[Callable[[pd.DataFrame], Claim], ...] = (
    three_phases,
    transition_start_vs_N,
    clustering_onset,
    theta_falls_as_xi_rises,
    curves_cross,
    theta_extremes,
    optimum_per_size,
    losses_scale_with_k_over_N,
    no_optimum_at_low_density,
    baseline_vs_adaptive,
    larger_swarms_near_high_phase,
)
"""Every check, in the order of the paper."""


def check_all(table: pd.DataFrame, base: Params | None = None) -> list[Claim]:
    """Every claim of :data:`CHECKS` against the runs of ``table`` with ``base``'s settings."""
    runs = runs_of(table, base or Params())
    claims = []
    for check in CHECKS:
        try:
            claims.append(check(runs))
        except MissingRuns as missing:
            summary = (check.__doc__ or check.__name__).splitlines()[0]
            claims.append(Claim("-", summary, f"runs missing: {missing}", NO_DATA))
    return claims


def report_lines(claims: Sequence[Claim]) -> list[str]:
    """The report's section: one row per claim, then the count of each verdict."""
    lines = [
        "## The paper's claims, checked",
        "",
        "Computed from this sweep's runs (at its scale: see the settings above) by "
        "`swarm_abm.claims` each time the report is written. Each claim states the bar that "
        "decides its verdict; where our runs disagree with the paper, the verdict says so.",
        "",
        "| # | figure | claim | our runs | verdict |",
        "|---|---|---|---|---|",
    ]
    for number, c in enumerate(claims, 1):
        lines.append(f"| {number} | {c.figure} | {c.claim} | {c.ours} | **{c.verdict}** |")
    counts = pd.Series([c.verdict for c in claims]).value_counts()
    lines += ["", "Verdicts: " + ", ".join(f"{v}: {n}" for v, n in counts.items()), ""]
    return lines
