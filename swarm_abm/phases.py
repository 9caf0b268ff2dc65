"""The paper's three density phases, read off a density curve Xi(rho).

The paper (Sect. 4.1) calls *low density* the densities where the swarm barely tracks
the target at all, *high density* those where it tracks it almost always, and the
*transition* the sharp rise in between. We draw the lines at fixed levels of Xi:

- low: Xi < ``XI_LOW`` = 0.1;
- transition: ``XI_LOW`` <= Xi < ``XI_HIGH``;
- high: Xi >= ``XI_HIGH`` = 0.95.

The boundaries of a curve are the densities where Xi first reaches each level
(interpolated linearly in log rho between the two densities around the crossing).

From a sweep's tidy table, :func:`curve_boundaries` gives the boundaries of every curve,
:func:`optimal_k` the best connectivity k* per density with the Theta there (Theta*), and
:func:`crossover_region` the densities where k* swings from the largest k to the smallest.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from .metrics import RUN_METRICS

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


def phase_boundaries(rho, xi) -> tuple[float, float]:
    """The densities where the curve enters the transition phase and the high phase."""
    return crossing(rho, xi, XI_LOW), crossing(rho, xi, XI_HIGH)


# -- from a sweep's tidy table (one row per run) ---------------------------------------------


def point_means(runs: pd.DataFrame, by: Sequence[str]) -> pd.DataFrame:
    """The metrics averaged over the replicates of each point, with their count ``n``.

    Args:
        runs: a sweep's tidy table (columns of :data:`swarm_abm.sweep.COLUMNS`).
        by: the columns that name a point, e.g. ``("N", "k", "rho")``.
    """
    groups = runs.groupby(list(by), sort=True)
    means = groups[list(RUN_METRICS)].mean()
    means["n"] = groups.size()
    return means.reset_index()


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
    means = point_means(runs, [*by, "k"]).sort_values([*by, "k"], kind="stable")
    best = means.loc[means.groupby(list(by), sort=True)["xi"].idxmax()]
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
    transition = optima[(optima["xi_star"] >= XI_LOW) & (optima["xi_star"] < XI_HIGH)]
    low = transition.loc[transition["k_star"] < ks.max(), "rho"]
    high = transition.loc[transition["k_star"] > ks.min(), "rho"]
    if low.empty or high.empty:
        return math.nan, math.nan
    return float(low.min()), float(high.max())


def curve_boundaries(
    runs: pd.DataFrame, by: Sequence[str] = ("N", "k", "strategy")
) -> pd.DataFrame:
    """The phase boundaries (see :func:`phase_boundaries`) of every density curve.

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
