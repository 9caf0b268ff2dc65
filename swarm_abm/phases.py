"""The paper's three density phases, read off a density curve Xi(rho).

The paper (Sect. 4.1) calls *low density* the densities where the swarm barely tracks
the target at all, *high density* those where it tracks it almost always, and the
*transition* the sharp rise in between. We draw the lines at fixed levels of Xi:

- low: Xi < ``XI_LOW`` = 0.1;
- transition: ``XI_LOW`` <= Xi < ``XI_HIGH``;
- high: Xi >= ``XI_HIGH`` = 0.95.

The boundaries of a curve are the densities where Xi first reaches each level
(interpolated linearly in log rho between the two densities around the crossing).

From a sweep's tidy table, [`curve_boundaries`][] gives the boundaries of every curve,
[`optimal_k`][] the best connectivity k* per density with the Theta there (Theta*), and
[`crossover_region`][] the densities where k* swings from the largest k to the smallest,
[`k_star_segments`][] the runs of equal k* along the densities.

One place each for the rules the rest reads: [`in_transition`][] (the transition phase),
[`argmax_k`][] (k* = argmax_k Xi, a tie to the smallest k), [`within`][] (a shortfall
within a bar), [`cell_edges`][] (a map's cells along log rho), [`runs_by_point`][] (a
table's runs grouped by the point they ran) and [`adapts_k`][] (which runs adapt k).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import pandas as pd

from .metrics import RUN_METRICS
from .params import STRATEGY, Params
from .sweep import FIELDS

XI_LOW = 0.1
XI_HIGH = 0.95
PHASES = ("low", "transition", "high")


def phase_of_xi(xi: float) -> str:
    """The phase a tracking performance Xi belongs to: ``low``, ``transition`` or ``high``."""
    if xi < XI_LOW:
        return "low"
    return "transition" if xi < XI_HIGH else "high"


def crossing(rho, xi, level: float) -> float:
    """The lowest density at which the curve Xi(rho) reaches ``level`` (NaN if never).

    The curve need not be sorted; it is sorted by rho first. Between the last point below
    the level and the first at or above it, rho is interpolated linearly in log rho.
    """
    rho = np.asarray(rho, dtype=float)
    xi = np.asarray(xi, dtype=float)
    order = np.argsort(rho)
    rho, xi = rho[order], xi[order]
    above = np.flatnonzero(xi >= level)
    if above.size == 0:
        return math.nan
    j = int(above[0])
    if j == 0:
        return float(rho[0])
    x0, x1 = math.log(rho[j - 1]), math.log(rho[j])
    fraction = (level - xi[j - 1]) / (xi[j] - xi[j - 1])
    return float(math.exp(x0 + fraction * (x1 - x0)))


def in_transition(xi):
    """Whether each Xi is in the transition phase (``XI_LOW`` <= Xi < ``XI_HIGH``).

    Args:
        xi: a value, an array or a Series of Xi (a mask of the same shape comes back).
    """
    return (xi >= XI_LOW) & (xi < XI_HIGH)


def within(gap, bar):
    """Whether a shortfall or a difference is within a bar: at most it (elementwise)."""
    return gap <= bar


def argmax_k(xi, axis: int = -1):
    """Where Xi is highest along k: the paper's k* = argmax_k Xi (Sect. 4.2).

    Args:
        xi: mean Xi at each k, the k in rising order along ``axis``.
        axis: the axis of k.

    Returns:
        The position of the highest Xi along ``axis``; a tie goes to the smallest k.
    """
    return np.argmax(np.asarray(xi), axis=axis)


def cell_edges(log_rho) -> np.ndarray:
    """The edges of a map's cells along log rho, one cell per density (in rising order).

    Each edge lies halfway between two densities; the outer ones as far beyond the first
    and last density as the nearest edge lies inside.
    """
    log_rho = np.asarray(log_rho, dtype=float)
    middles = (log_rho[1:] + log_rho[:-1]) / 2
    return np.concatenate([[2 * log_rho[0] - middles[0]], middles, [2 * log_rho[-1] - middles[-1]]])


def phase_boundaries(rho, xi) -> tuple[float, float]:
    """The densities where the curve enters the transition phase and the high phase."""
    return crossing(rho, xi, XI_LOW), crossing(rho, xi, XI_HIGH)


# -- from a sweep's tidy table (one row per run) ---------------------------------------------


def _point(values: Iterable[Any]) -> tuple:
    # A missing value (no failure) is NaN in a table and None in Params: None in both keys.
    return tuple(None if isinstance(v, float) and math.isnan(v) else v for v in values)


def runs_by_point(table: pd.DataFrame) -> dict[tuple, pd.DataFrame]:
    """A sweep's runs grouped by the point they ran, each under [`point_key`][] of its point."""
    groups = table.groupby(list(FIELDS), sort=False, dropna=False)
    return {_point(key): rows for key, rows in groups}


def point_key(p: Params) -> tuple:
    """The key of [`runs_by_point`][] under which the runs of ``p`` are."""
    return _point(dataclasses.asdict(p).values())


def point_means(runs: pd.DataFrame, by: Sequence[str]) -> pd.DataFrame:
    """The metrics averaged over the replicates of each point, with their count ``n``.

    Args:
        runs: a sweep's tidy table (columns of [`swarm_abm.sweep.COLUMNS`][]).
        by: the columns that name a point, e.g. ``("N", "k", "rho")``.
    """
    groups = runs.groupby(list(by), sort=True)
    means = groups[list(RUN_METRICS)].mean()
    means["n"] = groups.size()
    return means.reset_index()


def best_k_rows(frame: pd.DataFrame, by: Sequence[str], column: str = "xi") -> pd.DataFrame:
    """Per group of ``by``, the row of the k where ``column`` is highest ([`argmax_k`][]).

    Args:
        frame: one row per k (column ``k``) of each group.
        by: the columns that name a group; the rows come back in their order.
        column: the value maximised over k.
    """
    ordered = frame.sort_values([*by, "k"], kind="stable")
    groups = ordered.groupby(list(by), sort=True)[column]
    return ordered.loc[[part.index[argmax_k(part.to_numpy())] for _, part in groups]]


def optimal_k(runs: pd.DataFrame, by: Sequence[str] = ("N", "rho")) -> pd.DataFrame:
    """Per density, the connectivity k* that maximises Xi and the Theta there (Theta*).

    The paper's Sect. 4.2: Xi(k*, rho) = max_k Xi(rho), Theta* = Theta(k*, rho). Xi and
    Theta are averaged over replicates first; a tie goes to the smallest k.

    Args:
        runs: a sweep's tidy table with several k per density.
        by: the columns that name a density (add any other parameter that varies).

    Returns:
        One row per density: the ``by`` columns, ``k_star``, ``xi_star``, ``theta_star`` and
        ``n_k`` (how many k were compared).
    """
    means = point_means(runs, [*by, "k"])
    best = best_k_rows(means, by, "xi")
    out = best[[*by, "k", "xi", "theta"]].rename(
        columns={"k": "k_star", "xi": "xi_star", "theta": "theta_star"}
    )
    out["n_k"] = means.groupby(list(by), sort=True).size().to_numpy()
    return out.reset_index(drop=True)


def crossover_region(runs: pd.DataFrame, by: Sequence[str] = ("N",)) -> tuple[float, float]:
    """The densities of the crossover in k (paper Fig. 4a, shaded grey).

    Below it the largest k tracks best, above it the smallest. We take the transition-phase
    densities (``XI_LOW`` <= max_k Xi < ``XI_HIGH``) and return the lowest one where k* is
    not the largest k and the highest one where k* is not the smallest: (NaN, NaN) if no
    density of the transition has such a k*.

    Args:
        runs: a sweep's tidy table: density curves Xi(rho) for several k.
        by: the other columns that name a curve family (every row must share them).
    """
    optima = optimal_k(runs, (*by, "rho"))
    ks = runs["k"]
    transition = optima[in_transition(optima["xi_star"])]
    low = transition.loc[transition["k_star"] < ks.max(), "rho"]
    high = transition.loc[transition["k_star"] > ks.min(), "rho"]
    if low.empty or high.empty:
        return math.nan, math.nan
    return float(low.min()), float(high.max())


def curve_boundaries(
    runs: pd.DataFrame, by: Sequence[str] = ("N", "k", "strategy")
) -> pd.DataFrame:
    """The phase boundaries (see [`phase_boundaries`][]) of every density curve.

    Args:
        runs: a sweep's tidy table of density curves (several L per curve).
        by: the columns that name a curve.

    Returns:
        One row per curve: the ``by`` columns, ``rho_transition`` (Xi reaches ``XI_LOW``)
        and ``rho_high`` (Xi reaches ``XI_HIGH``); NaN where the curve never does.
    """
    means = point_means(runs, [*by, "rho"])
    rows = []
    for key, curve in means.groupby(list(by), sort=True):
        low, high = phase_boundaries(curve["rho"], curve["xi"])
        rows.append({**dict(zip(by, key, strict=True)), "rho_transition": low, "rho_high": high})
    return pd.DataFrame(rows, columns=[*by, "rho_transition", "rho_high"])


def k_star_segments(optima: pd.DataFrame) -> pd.DataFrame:
    """k* along the densities, as runs of equal k* (consecutive densities sharing it).

    Args:
        optima: [`optimal_k`][] of density curves (columns rho, k_star, xi_star, theta_star).

    Returns:
        One row per run, in order of rho: ``rho_from``, ``rho_to`` (its first and last
        density), ``k_star``, and ``xi_star``, ``theta_star`` averaged over the run.
    """
    optima = optima.sort_values("rho")
    segment = (optima["k_star"] != optima["k_star"].shift()).cumsum()
    rows = [
        {
            "rho_from": part["rho"].iloc[0],
            "rho_to": part["rho"].iloc[-1],
            "k_star": part["k_star"].iloc[0],
            "xi_star": part["xi_star"].mean(),
            "theta_star": part["theta_star"].mean(),
        }
        for _, part in optima.groupby(segment)
    ]
    return pd.DataFrame(rows, columns=["rho_from", "rho_to", "k_star", "xi_star", "theta_star"])


# -- which runs adapt k -----------------------------------------------------------------------


def adapts_k(points: pd.DataFrame) -> pd.Series:
    """Which rows are of a strategy that adapts k (its record's ``adapts_k``)."""
    return points["strategy"].map(lambda name: STRATEGY[name].adapts_k).astype(bool)
