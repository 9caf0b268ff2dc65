"""The k-rho landscape: Xi and Theta over (rho, k), its ridge k*(rho) and the law behind it.

The paper shows slices of Xi(rho, k): k swept at a few densities (Figs. 4c, 7, 8), rho swept
at a few k (Fig. 4a). The ``landscape`` figure of [`swarm_abm.paper.FIGURES`][] runs the
whole map for N = 20, 30, 40, 50; this module reads it (one place for every number the
report, the claims and the dashboard give about it):

- [`points`][]: the map, one row per N, k and density (replicate means and standard
  errors), the columns of ``docs/landscape/landscape.csv``;
- [`ridge`][]: per density, the best connectivity k* with Xi* and Theta* there (the
  paper's Sect. 4.2), each with a seed-bootstrap interval, and Xi* measured on seeds that did
  not choose k* ([`held_out_best`][]);
- [`fixed_k_loss`][]: what a swarm loses at each density by keeping the one k that is
  best on average over its transition, instead of following the ridge;
- [`law_search`][]: does k* collapse for every N onto one power law of rho, rho N, or
  does k*/N? Each candidate is fitted on every N at once and against one fit per N;
- [`judge_forms`][] and [`adopt`][]: the forms of [`FORMS`][] (the power law, and the
  ridge's own shape: a plateau, then a fall past some rho N) fitted on three N and asked for
  the fourth; the simplest that predicts the held-out N best is the law, with a 95 %
  prediction interval ([`LawFit.interval`][]);
- [`ridge_gaps`][]: the runs that would place the ridge where it is poorly placed;
- [`analyse`][]: all of it once, into one [`Analysis`][] the figures and the report read;
- [`best_k`][]: the best k for any swarm, from the law shipped in ``swarm_abm/data``.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.resources
import itertools
import json
import math
import os
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
from scipy import stats

from . import phases

COLUMNS = ("N", "k", "L", "rho", "xi", "theta", "n", "xi_sem", "theta_sem")
"""The columns of the map's table (``docs/landscape/landscape.csv``)."""
BOOTSTRAP = 1000
"""Bootstrap resamples of the seeds behind each interval."""
INTERVAL = (2.5, 97.5)
"""The percentiles of an interval: a 95% interval."""
NEAR_XI = 0.01
"""A k whose mean Xi is within this of Xi* is near-optimal ([`near_band`][])."""


def points(runs: pd.DataFrame) -> pd.DataFrame:
    """The map: one row per N, k and width, with the replicates' means and standard errors.

    Args:
        runs: a sweep's tidy table of the landscape's runs (one strategy and preset).

    Returns:
        The columns [`COLUMNS`][], sorted by N, rho and k (``n`` is the replicates; a
        standard error of a single replicate is NaN).
    """
    groups = runs.groupby(["N", "k", "L"], sort=False)
    out = groups[["rho", "xi", "theta"]].mean()
    out["n"] = groups.size()
    out["xi_sem"] = groups["xi"].sem()
    out["theta_sem"] = groups["theta"].sem()
    out = out.reset_index()[list(COLUMNS)]
    return out.sort_values(["N", "rho", "k"], ignore_index=True)


def _replicates(runs: pd.DataFrame) -> dict[tuple[int, float], list[tuple[int, np.ndarray]]]:
    """Per (N, L): each k's replicate values of (Xi, Theta), an array of shape (n, 2)."""
    out: dict[tuple[int, float], list[tuple[int, np.ndarray]]] = {}
    values = runs[["xi", "theta"]].to_numpy(float)
    # One grouping pass, its row positions: slicing an array is far cheaper than a group's frame.
    groups = runs.groupby(["N", "L", "k"], sort=True).indices
    for (n, L, k), rows in sorted(groups.items()):
        out.setdefault((n, L), []).append((k, values[rows]))
    return out


def _seeds(runs: pd.DataFrame) -> dict[tuple[int, float], np.ndarray]:
    """Per (N, L): Xi of each run as (seeds, k), k in rising order as in [`_replicates`][].

    Empty without the runs' ``replicate`` numbers (the seeds' axis).
    """
    if "replicate" not in runs.columns or runs["replicate"].isna().any():
        return {}
    # One pivot of every point; each point keeps the k it ran (the others are all NaN there).
    xi = runs.pivot_table(index=["N", "L", "replicate"], columns="k", values="xi", aggfunc="mean")
    xi = xi.sort_index(axis=1)
    return {
        (n, L): part.dropna(axis=1, how="all").to_numpy(float)
        for (n, L), part in xi.groupby(level=["N", "L"], sort=True)
    }


def held_out_best(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Xi* without the winner's curse: k* chosen on some seeds, its Xi read on another.

    The largest of several noisy means is biased upwards (the winner's curse: on the map, by
    up to about a point's standard error). Cross-fitting removes it with no new run: in fold
    s, k* is the argmax of the means of every seed but s (a tie to the smallest k, as in
    [`ridge`][]) and the fold's value is seed s's Xi at that k*. The estimate is the folds'
    mean, its standard error their spread over the square root of their count. It estimates
    the Xi of a k* chosen on one seed fewer than the map has: a little below the Xi of the
    map's own k*, never above it on average (the bias and the interval's coverage are
    measured on a known landscape: [`swarm_abm.decide.synthetic_check`][]).

    Args:
        xi: Xi of each run, shape ``(..., seeds, k)``; NaN where a k lacks that seed. The
            leading axes are independent landscapes (one density of the map, or many trials).

    Returns:
        The estimate, its standard error (NaN from fewer than two folds) and the folds that
        gave a value (a fold whose k* lacks seed s gives none), each of the leading shape.
    """
    xi = np.asarray(xi, float)
    folds = []
    for s in range(xi.shape[-2]):
        others = np.delete(xi, s, axis=-2)
        counts = np.sum(~np.isnan(others), axis=-2)
        means = np.where(counts > 0, np.nansum(others, axis=-2) / np.maximum(counts, 1), -np.inf)
        chosen = phases.argmax_k(means)[..., None]
        value = np.take_along_axis(xi[..., s, :], chosen, axis=-1)[..., 0]
        folds.append(np.where(np.any(counts > 0, axis=-1), value, np.nan))  # no other seed
    held = np.stack(folds, axis=-1)
    n = np.sum(~np.isnan(held), axis=-1)
    with warnings.catch_warnings():  # a landscape without a fold's value: NaN, said by n
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(held, axis=-1)
        sem = np.asarray(stats.sem(held, axis=-1, nan_policy="omit"), float)
    return mean, np.where(n > 1, sem, np.nan), n


def _resampled_means(
    by_k: list[tuple[int, np.ndarray]], rng: np.random.Generator, resamples: int
) -> np.ndarray:
    """Bootstrap rounds of one point's mean (Xi, Theta) per k: shape (resamples, k, 2).

    In each round every k's replicates are drawn again with replacement.
    """
    draws = np.empty((resamples, len(by_k), 2))
    for j, (_, values) in enumerate(by_k):
        picks = rng.integers(0, len(values), size=(resamples, len(values)))
        draws[:, j, :] = values[picks].mean(axis=1)
    return draws


def ridge(runs: pd.DataFrame, resamples: int = BOOTSTRAP, seed: int = 0) -> pd.DataFrame:
    """Per N and density, k* = argmax_k Xi, Xi* and Theta* there, with bootstrap intervals.

    k*, Xi* and Theta* are those of the replicate means (a tie goes to the smallest k, as in
    [`swarm_abm.phases.optimal_k`][]). Their intervals resample the seeds: in each of
    ``resamples`` rounds every point's replicates are drawn again with replacement and the
    argmax over k taken anew; an interval is the [`INTERVAL`][] percentiles of the rounds.

    Args:
        runs: a sweep's tidy table of the landscape's runs.
        resamples: bootstrap rounds.
        seed: the bootstrap's random seed (the same table gives the same intervals).

    Returns:
        One row per N and density, sorted: ``N``, ``L``, ``rho``, ``k_star``, ``xi_star``,
        ``theta_star``, each with ``_low`` and ``_high``; ``k_band_low``, ``k_band_high``
        and ``k_band_count``: the band of near-optimal k (the lowest, highest and number of
        the k run whose mean Xi is within one standard error of Xi*, the standard error of
        the replicates at k*); ``n_k`` (the k compared),
        ``k_min``, ``k_max`` (the lowest and highest k run there) and ``edge``: k* is the
        lowest or highest k run there but not 1 or N - 1, so the true optimum may lie
        beyond the k that were run. ``xi_star_unbiased``, ``xi_star_unbiased_sem`` and
        ``xi_star_unbiased_n``: Xi* on held-out seeds ([`held_out_best`][]), from the runs'
        ``replicate`` numbers (NaN and 0 without them, as in a table of means).
    """
    rng = np.random.default_rng(seed)
    rows = []
    seeds = _seeds(runs)
    for (n, L), by_k in _replicates(runs).items():
        ks = np.array([k for k, _ in by_k])
        means = np.array([values.mean(axis=0) for _, values in by_k])  # (k, 2)
        best = int(phases.argmax_k(means[:, 0]))
        # Each round: every k's replicates drawn again, their means, the argmax over k.
        draws = _resampled_means(by_k, rng, resamples)
        winners = phases.argmax_k(draws[:, :, 0])
        k_draws = ks[winners]
        xi_draws = draws[np.arange(resamples), winners, 0]
        theta_draws = draws[np.arange(resamples), winners, 1]
        row = {"N": n, "L": L, "rho": n / L**2, "k_star": int(ks[best])}
        row |= {"xi_star": means[best, 0], "theta_star": means[best, 1]}
        for name, sample in (
            ("k_star", k_draws),
            ("xi_star", xi_draws),
            ("theta_star", theta_draws),
        ):
            low, high = np.percentile(sample, INTERVAL)
            row |= {f"{name}_low": float(low), f"{name}_high": float(high)}
        k_star = int(ks[best])
        # The band of near-optimal k: every k whose mean Xi is within one standard error
        # (of the replicates at k*) of Xi*.
        best_xi = by_k[best][1][:, 0]
        sem = best_xi.std(ddof=1) / math.sqrt(len(best_xi)) if len(best_xi) > 1 else 0.0
        band = ks[means[:, 0] >= means[best, 0] - sem]
        row |= {"k_band_low": int(band.min()), "k_band_high": int(band.max())}
        row |= {"k_band_count": len(band)}
        row |= {"n_k": len(ks), "k_min": int(ks.min()), "k_max": int(ks.max())}
        row["edge"] = bool(k_star in (ks.min(), ks.max()) and k_star not in (1, n - 1))
        unbiased = held_out_best(seeds[n, L]) if (n, L) in seeds else (np.nan, np.nan, 0)
        row["xi_star_unbiased"], row["xi_star_unbiased_sem"] = map(float, unbiased[:2])
        row["xi_star_unbiased_n"] = int(unbiased[2])
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["N", "rho"], ignore_index=True)


def near_band(
    runs: pd.DataFrame, near: float = NEAR_XI, resamples: int = BOOTSTRAP, seed: int = 0
) -> pd.DataFrame:
    """Per N and density, the band of near-optimal k and its bootstrap interval.

    The band is every k run whose mean Xi is within ``near`` of the best mean there (Xi*).
    Its interval resamples the seeds as [`ridge`][] does: in each of ``resamples`` rounds
    every point's replicates are drawn again with replacement and the band taken anew; the
    interval runs from the [`INTERVAL`][] low percentile of the rounds' lowest k to the high
    percentile of their highest (each a k that was run). With 3 seeds a point, the means'
    own band is as noisy as the k* it surrounds: the interval is how far it may reach.

    Args:
        runs: a sweep's tidy table of the landscape's runs.
        near: how close to Xi* a mean must be.
        resamples: bootstrap rounds.
        seed: the bootstrap's random seed (the same table gives the same interval).

    Returns:
        One row per N and density, sorted: ``N``, ``L``, ``rho``, ``near_low`` and
        ``near_high`` (the band of the means), ``near_low_low`` and ``near_high_high`` (its
        interval's ends).
    """
    rng = np.random.default_rng(seed)
    rows = []
    for (n, L), by_k in _replicates(runs).items():
        ks = np.array([k for k, _ in by_k])  # rising
        means = np.array([values[:, 0].mean() for _, values in by_k])
        draws = _resampled_means(by_k, rng, resamples)[:, :, 0]
        inside = draws >= draws.max(axis=1, keepdims=True) - near
        lowest = ks[np.argmax(inside, axis=1)]
        highest = ks[len(ks) - 1 - np.argmax(inside[:, ::-1], axis=1)]
        band = ks[means >= means.max() - near]
        rows.append(
            {
                "N": n,
                "L": L,
                "rho": n / L**2,
                "near_low": int(band.min()),
                "near_high": int(band.max()),
                "near_low_low": int(np.percentile(lowest, INTERVAL[0], method="lower")),
                "near_high_high": int(np.percentile(highest, INTERVAL[1], method="higher")),
            }
        )
    return pd.DataFrame(rows).sort_values(["N", "rho"], ignore_index=True)


def in_transition(ridge_: pd.DataFrame) -> pd.Series:
    """Which densities of the ridge are in the transition ([`swarm_abm.phases.in_transition`][])."""
    return phases.in_transition(ridge_["xi_star"])


@dataclass(frozen=True)
class FixedK:
    """The best single fixed k of one N against the ridge, over the N's transition.

    Attributes:
        N: the swarm size.
        k: the fixed k with the highest mean Xi over the transition densities, among the k
            run at every one of them.
        loss: per density of the transition (index rho), Xi* - Xi(k): what keeping k loses.
        mean_xi: its mean Xi over the transition.
        ridge_mean_xi: the ridge's mean Xi* there.
    """

    N: int
    k: int
    loss: pd.Series
    mean_xi: float
    ridge_mean_xi: float


def fixed_k_loss(table: pd.DataFrame, ridge_: pd.DataFrame) -> dict[int, FixedK]:
    """Per N, the best single fixed k over the transition and its loss against the ridge.

    Args:
        table: [`points`][] of the map.
        ridge_: [`ridge`][] of the same runs.

    Returns:
        N -> [`FixedK`][] (only N with transition densities and a k run at all of them).
    """
    out = {}
    for n, part in ridge_[in_transition(ridge_)].groupby("N"):
        on = table[(table["N"] == n) & table["L"].isin(part["L"])]
        xi = on.pivot_table(index="L", columns="k", values="xi").dropna(axis=1)
        if xi.empty:
            continue
        k = int(xi.columns[phases.argmax_k(xi.mean().to_numpy())])
        star = part.set_index("L")["xi_star"].reindex(xi.index)
        loss = pd.Series((star - xi[k]).to_numpy(), index=n / xi.index.to_numpy() ** 2)
        out[int(n)] = FixedK(int(n), k, loss.sort_index(), float(xi[k].mean()), float(star.mean()))
    return out


BAR = {50: 0.02, 40: 0.03, 30: 0.03, 20: 0.03}
"""The most a strategy that adapts k may fall short of the ridge at any density of the
transition: 0.02 for N = 50 (where adaptive_k is fitted), 0.03 for the others."""


@dataclass(frozen=True)
class AgainstRidge:
    """A strategy that adapts k against the ridge (the envelope over every k of the map).

    Attributes:
        N: the swarm size.
        strategy: its name.
        xi: its mean Xi at each transition density it ran at (index rho).
        shortfall: Xi* - its Xi there (> 0: it is lower than the best k).
        fixed: the best single fixed k of this N ([`fixed_k_loss`][]), or None.
        fixed_xi: that k's Xi at the same densities.
    """

    N: int
    strategy: str
    xi: pd.Series
    shortfall: pd.Series
    fixed: FixedK | None
    fixed_xi: pd.Series

    @property
    def within_bar(self) -> bool:
        """Whether it is within [`BAR`][] of the ridge at every density."""
        return bool(phases.within(self.shortfall, BAR.get(self.N, 0.03)).all())


def against_ridge(
    runs: pd.DataFrame, table: pd.DataFrame, ridge_: pd.DataFrame
) -> list[AgainstRidge]:
    """Each adapting strategy of ``runs`` against the ridge, per N, at transition densities.

    Args:
        runs: the runs of the adapting strategies (any k: they start at it).
        table: [`points`][] of the map (the fixed-k runs).
        ridge_: [`ridge`][] of the map.
    """
    fixed = fixed_k_loss(table, ridge_)
    inside = ridge_[in_transition(ridge_)]
    out = []
    for (n, name), part in runs.groupby(["N", "strategy"]):
        star = inside[inside["N"] == n].set_index("L")["xi_star"]
        xi = part.groupby("L")["xi"].mean()
        widths = xi.index.intersection(star.index)
        if widths.empty:
            continue
        rho = n / widths.to_numpy() ** 2
        best = fixed.get(int(n))
        on = table[(table["N"] == n) & (table["k"] == (best.k if best else -1))]
        fixed_xi = on.set_index("L")["xi"].reindex(widths)
        out.append(
            AgainstRidge(
                int(n),
                name,
                pd.Series(xi[widths].to_numpy(), index=rho).sort_index(),
                pd.Series((star[widths] - xi[widths]).to_numpy(), index=rho).sort_index(),
                best,
                pd.Series(fixed_xi.to_numpy(), index=rho).sort_index(),
            )
        )
    return out


SHIPPED_MAP = "landscape.csv"
"""The map shipped in ``swarm_abm/data``: docs/landscape's (``kfamily``, N = 20..50), as the
``landscape`` figure writes it ([`points`][]: per N, k and width the replicates' mean Xi and
Theta, their standard errors and count)."""
SHIPPED_RIDGE = "landscape_ridge.csv"
"""The ridge shipped in ``swarm_abm/data``: docs/landscape's ridge table as the figure writes it
([`ridge`][] of its runs), for its Xi* held out, which the map's means cannot give."""
HELD_OUT = ("xi_star_unbiased", "xi_star_unbiased_sem", "xi_star_unbiased_n")
"""The ridge's columns of Xi* on held-out seeds ([`held_out_best`][])."""
RIDGE_COLUMNS = ("N", "L", "rho", "k_star", "xi_star", "theta_star", *HELD_OUT)
"""The columns of [`shipped_ridge`][]."""


def _data() -> Any:
    return importlib.resources.files("swarm_abm") / "data"


@functools.cache
def shipped_map() -> pd.DataFrame:
    """The map shipped with the package ([`SHIPPED_MAP`][]), read once; the only reader.

    Empty (with the columns [`COLUMNS`][]) if the package lacks it.
    """
    try:
        with (_data() / SHIPPED_MAP).open() as handle:
            return pd.read_csv(handle)
    except FileNotFoundError:
        return pd.DataFrame(columns=list(COLUMNS))


@functools.cache
def shipped_ridge() -> pd.DataFrame:
    """The ridge of the map shipped with the package: k*, Xi* and Theta* per N and density.

    [`ridge`][] of [`shipped_map`][]. Its points are the replicate means of docs/landscape's
    runs, so k*, Xi* and Theta* are those of ``docs/landscape/landscape_ridge.csv``; the
    intervals are not shipped (a point's replicates are not). Xi* held out ([`HELD_OUT`][])
    is read from the shipped ridge ([`SHIPPED_RIDGE`][]) where it has the point (NaN and 0
    elsewhere). Empty (with [`RIDGE_COLUMNS`][]) if the package lacks the map.
    """
    shipped = shipped_map()
    if shipped.empty:
        return pd.DataFrame(columns=list(RIDGE_COLUMNS))
    out = ridge(shipped, resamples=1).drop(columns=list(HELD_OUT))
    try:
        with (_data() / SHIPPED_RIDGE).open() as handle:
            held = pd.read_csv(handle, usecols=["N", "L", *HELD_OUT])
    except FileNotFoundError:
        held = pd.DataFrame(columns=["N", "L", *HELD_OUT])
    out = out.merge(held.astype({"N": int, "L": float}), on=["N", "L"], how="left")
    out["xi_star_unbiased_n"] = out["xi_star_unbiased_n"].fillna(0).astype(int)
    return out[list(RIDGE_COLUMNS)]


def ship(folder: str | os.PathLike, into: str | os.PathLike | None = None) -> list[Path]:
    """Copy the map, ridge and law the ``landscape`` figure wrote into ``folder`` into the package.

    Args:
        folder: where the figure was drawn (its ``landscape.csv``, the map with its standard
            errors, ``landscape_ridge.csv``, its ridge, and ``landscape_law.json``, the law
            adopted).
        into: where they go (default: the package's ``swarm_abm/data``).

    Returns:
        The files written.

    Raises:
        FileNotFoundError: if the folder lacks any of them (then none is copied).
    """
    into = Path(into) if into is not None else Path(str(_data()))
    written = []
    shipped = (SHIPPED_MAP, SHIPPED_RIDGE, SHIPPED_LAW)
    for name in shipped:
        source = Path(folder) / name
        if not source.is_file():
            raise FileNotFoundError(f"{source}: not written (it needs --figure landscape)")
    for name in shipped:
        shutil.copyfile(Path(folder) / name, into / name)
        written.append(into / name)
    return written


def k_star_at(ridge_: pd.DataFrame, n: int, rho: float) -> tuple[int, str]:
    """k* of N = n at density rho, read off the ridge, and how it was read.

    The ridge's own k* where it has the density (to 1e-9); between two of its densities,
    k* interpolated linearly in log rho and rounded half up; beyond its densities, the k*
    of the nearest end (k* changes slowly there: the map's ends are outside the transition).

    Returns:
        k* and ``"map"``, ``"interpolated"`` or ``"nearest end"``.

    Raises:
        ValueError: if the ridge has no density of N = n.
    """
    part = ridge_[ridge_["N"] == n].sort_values("rho")
    if part.empty:
        raise ValueError(f"N: got {n}, which the map has no ridge of")
    rhos, ks = part["rho"].to_numpy(float), part["k_star"].to_numpy(float)
    same = np.isclose(rhos, rho, rtol=1e-9, atol=0)
    if same.any():
        return int(ks[same][0]), "map"
    if not rhos[0] < rho < rhos[-1]:
        return int(ks[0] if rho < rhos[0] else ks[-1]), "nearest end"
    return math.floor(np.interp(math.log(rho), np.log(rhos), ks) + 0.5), "interpolated"


# -- the law ---------------------------------------------------------------------------------

LAW_X = {"rho": lambda rho, n: rho, "rho N": lambda rho, n: rho * n}
"""The variables k* is fitted against. The coverage N pi r^2 / L^2 is pi r^2 rho, a constant
times rho, so it collapses the N exactly as rho does and is not a separate candidate."""
LAW_Y = {"k*": lambda k, n: k, "k*/N": lambda k, n: k / n}
"""What is fitted: k* itself or the fraction k*/N."""
COLLAPSE = 1.25
"""A candidate collapses the four N if its one fit for all of them has a residual (RMS in
log) at most this times that of one fit per N, and no N's mean residual exceeds the
pooled RMS (no swarm size lies systematically off the common curve)."""
EXACT = 1e-9
"""Residuals (RMS in log) below this are rounding, not scatter: a law that fits every N to
within it collapses them, whatever the last bits of the two fits say."""


@dataclass(frozen=True)
class Law:
    """One candidate law log y = a + b log x, fitted on every N at once.

    Attributes:
        y, x: the names of what is fitted ([`LAW_Y`][], [`LAW_X`][]).
        a, b: the fit's intercept and slope (natural logs): y = exp(a) x^b.
        rms: the RMS residual (in log y) of the one fit.
        rms_per_n: the RMS residual of one fit per N (each its own a and b).
        offsets: per N, the mean residual of the one fit.
        count: the densities fitted.
    """

    y: str
    x: str
    a: float
    b: float
    rms: float
    rms_per_n: float
    offsets: dict[int, float]
    count: int

    @property
    def collapses(self) -> bool:
        """Whether it meets [`COLLAPSE`][] (to within [`EXACT`][])."""
        return bool(
            self.rms <= COLLAPSE * self.rms_per_n + EXACT
            and max(abs(v) for v in self.offsets.values()) <= self.rms + EXACT
        )

    def predict(self, rho: float, n: int) -> float:
        """k* this law gives at density rho for N trackers."""
        value = math.exp(self.a) * LAW_X[self.x](rho, n) ** self.b
        return value * n if self.y == "k*/N" else value

    def formula(self) -> str:
        """The law as text, e.g. ``k*/N = 0.12 (rho N)^-0.50``."""
        return f"{self.y} = {math.exp(self.a):.3g} ({self.x})^{self.b:+.3f}"


K_SWEEP = 8
"""The fewest k run at a density that make it a k sweep, whose best k can be read (a density
curve's handful of k cannot place it)."""


def k_sweeps(runs: pd.DataFrame, at_least: int = K_SWEEP) -> pd.DataFrame:
    """The runs at the (N, L) where at least ``at_least`` k were run (the ridge's ``n_k``)."""
    counts = runs.groupby(["N", "L"])["k"].transform("nunique")
    return runs[counts >= at_least]


def law_points(ridge_: pd.DataFrame) -> pd.DataFrame:
    """The ridge's densities a law is fitted on: in the transition, k* placed.

    Left out: k* at an edge of the k run there ([`ridge`][]'s ``edge``) or at N - 1 (Xi
    still rising with k: no optimum inside 1..N-1).
    """
    keep = in_transition(ridge_) & ~ridge_["edge"] & (ridge_["k_star"] < ridge_["N"] - 1)
    return ridge_[keep]


def _fit(x: np.ndarray, y: np.ndarray) -> tuple[float, float, np.ndarray]:
    b, a = np.polyfit(x, y, 1)
    return float(a), float(b), y - (a + b * x)


def law_search(ridge_: pd.DataFrame) -> list[Law]:
    """Every candidate of [`LAW_Y`][] x [`LAW_X`][], best (lowest pooled RMS) first.

    Fitted on the N with at least three densities where k* is placed ([`law_points`][]).

    Raises:
        ValueError: if fewer than two N have three such densities (the published k sweeps
            of Fig. 7 have one density per N: they cannot tell one law from one per N).
    """
    fitted = law_sizes(ridge_)
    data = law_points(ridge_)
    data = data[data["N"].isin(fitted)]
    if len(fitted) < 2:
        raise ValueError(f"law_search: {len(fitted)} swarm sizes with 3 densities, need 2")
    laws = []
    for (y_name, y_of), (x_name, x_of) in itertools.product(LAW_Y.items(), LAW_X.items()):
        x = np.log(x_of(data["rho"].to_numpy(float), data["N"].to_numpy(float)))
        y = np.log(y_of(data["k_star"].to_numpy(float), data["N"].to_numpy(float)))
        a, b, residual = _fit(x, y)
        of_n = data["N"].to_numpy()
        per_n = np.concatenate([_fit(x[of_n == n], y[of_n == n])[2] for n in fitted])
        offsets = {int(n): float(residual[of_n == n].mean()) for n in fitted}
        laws.append(
            Law(
                y_name,
                x_name,
                a,
                b,
                float(np.sqrt(np.mean(residual**2))),
                float(np.sqrt(np.mean(per_n**2))),
                offsets,
                len(data),
            )
        )
    return sorted(laws, key=lambda law: law.rms)


def free_law(ridge_: pd.DataFrame) -> tuple[float, float, float, float]:
    """The law fitted freely: log k* = a + b log rho + c log N, on [`law_points`][].

    c = 0 is the law in rho, c = 1 the law of k*/N in rho, c = b that in rho N: where the
    fitted c lies says which way of taking N out comes nearest, whatever the candidates.

    Returns:
        a, b, c and the RMS residual (in log k*).

    Raises:
        ValueError: with fewer than two N or four densities.
    """
    data = law_points(ridge_)
    if data["N"].nunique() < 2 or len(data) < 4:
        raise ValueError("free_law: need two N and four densities")
    design = np.column_stack(
        [np.ones(len(data)), np.log(data["rho"].to_numpy(float)), np.log(data["N"].to_numpy(float))]
    )
    y = np.log(data["k_star"].to_numpy(float))
    coefficients, *_ = np.linalg.lstsq(design, y, rcond=None)
    residual = y - design @ coefficients
    a, b, c = (float(v) for v in coefficients)
    return a, b, c, float(np.sqrt(np.mean(residual**2)))


# -- the law's form, judged by what it predicts ------------------------------------------------
# A law fitted on every N describes them; whether it predicts a swarm it was not fitted on is
# what a user needs. Each form below is fitted on three N and asked for the fourth (leave one N
# out); the simplest form within one standard error of the best held-out error is adopted.

FALL_GRID = 141
"""Breaks tried for a form with a plateau and a fall (log-spaced between the 5th and 95th
percentile of the fitted rho N); the fit keeps the one of least squares."""
LEVEL = 0.95
"""The probability of a prediction interval."""
RHO_N_RANGES = (0.8, 1.5, 2.5)
"""The edges of the ranges of rho N the residuals are reported over."""


@dataclass(frozen=True)
class Form:
    """A candidate form of the law: log k* linear in its terms (given a break rho N = x0).

    Attributes:
        name: its short name.
        text: the form as a formula.
        terms: the columns of its design: ``1``, ``log rho N``, ``log rho``, ``log N`` and
            ``fall`` (max(0, log(rho N^p / x0)): nothing below the break, a power above it).
        per_n: fitted as k*/N (log N is moved to the left side), else as k* itself.
        break_power: p, the power of N in the break's variable rho N^p: 1 (the break at one
            rho N for every N) unless the sizes say otherwise.
    """

    name: str
    text: str
    terms: tuple[str, ...]
    per_n: bool
    break_power: float = 1.0

    @property
    def falls(self) -> bool:
        """Whether it has a break x0 (fitted too)."""
        return "fall" in self.terms

    @property
    def parameters(self) -> int:
        """Its number of fitted constants (the break counts as one)."""
        return len(self.terms) + int(self.falls)

    def log_break(self, rho: np.ndarray, n: np.ndarray) -> np.ndarray:
        """log(rho N^p): the variable whose value x0 is the break."""
        return np.log(rho) + self.break_power * np.log(n)

    def design(self, rho: np.ndarray, n: np.ndarray, log_x0: float = math.nan) -> np.ndarray:
        """Its design matrix at densities rho of swarm sizes n (one row each)."""
        log_x = np.log(rho * n)
        columns = {
            "1": np.ones_like(log_x),
            "log rho N": log_x,
            "log rho": np.log(rho),
            "log N": np.log(n),
            "fall": np.maximum(self.log_break(rho, n) - log_x0, 0.0),
        }
        return np.column_stack([columns[term] for term in self.terms])

    def offset(self, n: np.ndarray) -> np.ndarray:
        """What is added to the design's prediction to give log k* (log N for k*/N)."""
        return np.log(n) if self.per_n else np.zeros_like(np.asarray(n, float))


FORMS = (
    Form("power", "k*/N = A (rho N)^b", ("1", "log rho N"), True),
    Form("free power", "k* = A rho^b N^c", ("1", "log rho", "log N"), False),
    Form("plateau and fall", "k*/N = A max(1, rho N / x0)^b", ("1", "fall"), True),
    Form(
        "two slopes", "k*/N = A (rho N)^b1 max(1, rho N / x0)^b2", ("1", "log rho N", "fall"), True
    ),
    Form(
        "plateau and fall, N free",
        "k* = A N^c max(1, rho N / x0)^b",
        ("1", "log N", "fall"),
        False,
    ),
    Form(
        "late fall",
        "k* = A N^c max(1, rho N^(1/3) / x0)^b",
        ("1", "log N", "fall"),
        False,
        1 / 3,
    ),
)
"""The forms compared, simplest first: today's power law of k*/N in rho N (the map's first
finding), the free power of rho and N, and the ridge's shape (k*/N flat, then falling past a
rho N) with one or two slopes or its own power of N; and that shape with its break at one
rho N^(1/3) instead of one rho N ("late fall": a large swarm's k* stays on its plateau to
a higher rho N, as the map of N = 150 shows; the power 1/3 is the one N = 20..150 fit best,
0.31, rounded)."""


@dataclass(frozen=True)
class LawFit:
    """One form fitted on some N: its constants and what a prediction interval needs.

    Attributes:
        form: the [`Form`][].
        coefficients: one per term of the form (natural logs).
        log_x0: the break's log rho N^p (NaN for a form without one).
        covariance: of (coefficients, log_x0): s^2 (J^T J)^-1, J the fit's Jacobian.
        s: the residual standard deviation (in log k*, on dof degrees of freedom).
        dof: the densities fitted minus the constants.
        sizes: the N it was fitted on.
        rho_n: the lowest and highest rho N fitted.
        residuals: log k* - the fit at each density fitted (index: N and rho).
    """

    form: Form
    coefficients: tuple[float, ...]
    log_x0: float
    covariance: np.ndarray
    s: float
    dof: int
    sizes: tuple[int, ...]
    rho_n: tuple[float, float]
    residuals: pd.Series

    @property
    def rms(self) -> float:
        """The RMS residual (in log k*) on the densities fitted."""
        return float(np.sqrt(np.mean(self.residuals.to_numpy() ** 2)))

    def log_k(self, rho, n) -> tuple[np.ndarray, np.ndarray]:
        """The predicted log k* at (rho, n) and its prediction standard deviation.

        The standard deviation is sqrt(s^2 + g^T C g): the ridge's scatter about the law and
        the fit's uncertainty (g the gradient of the prediction in the constants, C their
        covariance).
        """
        rho, n = np.atleast_1d(np.asarray(rho, float)), np.atleast_1d(np.asarray(n, float))
        rho, n = np.broadcast_arrays(rho, n)
        gradient = self._jacobian(rho, n)
        mean = self.form.design(rho, n, self.log_x0) @ np.array(self.coefficients)
        spread = np.einsum("ij,jk,ik->i", gradient, self.covariance, gradient)
        return mean + self.form.offset(n), np.sqrt(self.s**2 + spread)

    def interval(self, rho, n, level: float = LEVEL) -> tuple[np.ndarray, ...]:
        """k* predicted at (rho, n) with its ``level`` prediction interval: (k, low, high)."""
        mean, sd = self.log_k(rho, n)
        t = stats.t.ppf(0.5 + level / 2, self.dof)
        return np.exp(mean), np.exp(mean - t * sd), np.exp(mean + t * sd)

    def _jacobian(self, rho: np.ndarray, n: np.ndarray) -> np.ndarray:
        design = self.form.design(rho, n, self.log_x0)
        if not self.form.falls:
            return design
        slope = self.coefficients[self.form.terms.index("fall")]
        past = (self.form.log_break(rho, n) > self.log_x0).astype(float)
        return np.column_stack([design, -slope * past])

    def formula(self) -> str:
        """The fitted law as text, e.g. ``k*/N = 0.759 max(1, rho N / 0.733)^-0.733``."""
        c = dict(zip(self.form.terms, self.coefficients, strict=True))
        left = "k*/N" if self.form.per_n else "k*"
        parts = [f"{math.exp(c['1']):.3g}"]
        if "log rho" in c:
            parts.append(f"rho^{c['log rho']:+.3f}")
        if "log N" in c:
            parts.append(f"N^{c['log N']:+.3f}")
        if "log rho N" in c:
            parts.append(f"(rho N)^{c['log rho N']:+.3f}")
        if self.form.falls:
            x = "rho N" if self.form.break_power == 1 else f"rho N^{self.form.break_power:.3g}"
            parts.append(f"max(1, {x} / {math.exp(self.log_x0):.3g})^{c['fall']:+.3f}")
        return f"{left} = " + " ".join(parts)


def _least_squares(
    form: Form, rho: np.ndarray, n: np.ndarray, k_star: np.ndarray, log_x0: float
) -> tuple[np.ndarray, float]:
    design = form.design(rho, n, log_x0)
    y = np.log(k_star) - form.offset(n)
    coefficients, *_ = np.linalg.lstsq(design, y, rcond=None)
    return coefficients, float(np.sum((y - design @ coefficients) ** 2))


def fit_form(form: Form, data: pd.DataFrame) -> LawFit:
    """Fit ``form`` on densities of the ridge (columns N, rho, k_star) by least squares in log.

    A form with a break tries [`FALL_GRID`][] breaks and keeps the best; the covariance of
    its constants is that of the linearised fit, the break included.

    Raises:
        ValueError: with no more densities than constants.
    """
    if len(data) <= form.parameters:
        raise ValueError(f"fit_form: {len(data)} densities for {form.parameters} constants")
    rho, n = data["rho"].to_numpy(float), data["N"].to_numpy(float)
    k_star = data["k_star"].to_numpy(float)
    log_x = np.log(rho * n)
    log_x0 = math.nan
    if form.falls:
        at = form.log_break(rho, n)
        grid = np.linspace(*np.percentile(at, (5, 95)), FALL_GRID)
        log_x0 = float(min(grid, key=lambda x0: _least_squares(form, rho, n, k_star, x0)[1]))
    coefficients, sse = _least_squares(form, rho, n, k_star, log_x0)
    dof = len(data) - form.parameters
    s = math.sqrt(sse / dof)
    draft = LawFit(
        form,
        tuple(map(float, coefficients)),
        log_x0,
        np.zeros((1, 1)),
        s,
        dof,
        (),
        (0, 0),
        pd.Series(dtype=float),
    )
    jacobian = draft._jacobian(rho, n)
    covariance = s**2 * np.linalg.pinv(jacobian.T @ jacobian)
    fitted = form.design(rho, n, log_x0) @ coefficients + form.offset(n)
    residuals = pd.Series(
        np.log(k_star) - fitted,
        index=pd.MultiIndex.from_arrays([data["N"].to_numpy(int), rho], names=["N", "rho"]),
    )
    return dataclasses.replace(
        draft,
        covariance=covariance,
        sizes=tuple(sorted(int(v) for v in data["N"].unique())),
        rho_n=(float(np.exp(log_x.min())), float(np.exp(log_x.max()))),
        residuals=residuals,
    )


@dataclass(frozen=True)
class Judged:
    """A form fitted on every N, and judged on each N by the fit on the others.

    Attributes:
        fit: the form fitted on every N ([`LawFit`][]).
        held_out: per density, log k* minus the prediction of the fit on the other N
            (index: N and rho).
        covered: per density, whether k* lies in that fit's [`LEVEL`][] prediction interval.
        own: per density, the residual of the form fitted on that N alone (NaN for an N with
            no more densities than constants): the scatter no law in this form can take out.
        interval: per density, that fit's prediction interval of k* (columns ``low`` and
            ``high``; index: N and rho).
    """

    fit: LawFit
    held_out: pd.Series
    covered: pd.Series
    own: pd.Series
    interval: pd.DataFrame | None = None

    @property
    def form(self) -> Form:
        """The form judged."""
        return self.fit.form

    def rms(self, n: int | None = None) -> float:
        """The held-out RMS error in log k* (of N = n, or of every N)."""
        e = self._of(self.held_out, n)
        return float(np.sqrt(np.mean(e**2)))

    def median(self, n: int | None = None) -> float:
        """The held-out median absolute error in log k* (of N = n, or of every N)."""
        return float(np.median(np.abs(self._of(self.held_out, n))))

    def coverage(self, n: int | None = None) -> float:
        """The share of held-out k* inside their prediction interval."""
        return float(np.mean(self._of(self.covered, n)))

    @property
    def rms_own(self) -> float:
        """The RMS residual of the form fitted on each N alone (over the N it can be fitted on)."""
        return float(np.sqrt(np.nanmean(self.own.to_numpy(dtype=float) ** 2)))

    @property
    def mse(self) -> tuple[float, float]:
        """The held-out mean squared error and its standard error (over the densities)."""
        squares = self.held_out.to_numpy() ** 2
        return float(squares.mean()), float(squares.std(ddof=1) / math.sqrt(len(squares)))

    def offsets(self) -> dict[int, float]:
        """Per N, the mean residual of the fit on every N."""
        residuals = self.fit.residuals
        return {int(n): float(v) for n, v in residuals.groupby(level="N").mean().items()}

    def by_range(self) -> dict[str, float]:
        """Per range of rho N ([`RHO_N_RANGES`][]), the mean residual of the fit on every N."""
        residuals = self.fit.residuals
        x = residuals.index.get_level_values("N") * residuals.index.get_level_values("rho")
        edges = (0.0, *RHO_N_RANGES, math.inf)
        out = {}
        for low, high in itertools.pairwise(edges):
            inside = (x >= low) & (x < high)
            name = f"{low:g}..{high:g}" if math.isfinite(high) else f">= {low:g}"
            out[name] = float(residuals[inside].mean()) if inside.any() else math.nan
        return out

    @staticmethod
    def _of(series: pd.Series, n: int | None) -> np.ndarray:
        values = series if n is None else series[series.index.get_level_values("N") == n]
        return values.to_numpy(dtype=float)


def judge(form: Form, data: pd.DataFrame) -> Judged:
    """``form`` fitted on every N of ``data`` and on every three of them to predict the fourth.

    Args:
        form: a [`Form`][].
        data: the ridge's densities where k* is placed ([`law_points`][]).

    Raises:
        ValueError: with fewer than three N (a held-out N needs two to fit on).
    """
    sizes = sorted(data["N"].unique())
    if len(sizes) < 3:
        raise ValueError(f"judge: {len(sizes)} swarm sizes, need 3 to leave one out")
    errors, covered, own, bounds = [], [], [], []
    for n in sizes:
        mine = data[data["N"] == n]
        if len(mine) > form.parameters:
            own.append(fit_form(form, mine).residuals)
        fit = fit_form(form, data[data["N"] != n])
        test = data[data["N"] == n]
        rho, size = test["rho"].to_numpy(float), test["N"].to_numpy(float)
        mean, _ = fit.log_k(rho, size)
        _, low, high = fit.interval(rho, size)
        k = test["k_star"].to_numpy(float)
        index = pd.MultiIndex.from_arrays([size.astype(int), rho], names=["N", "rho"])
        errors.append(pd.Series(np.log(k) - mean, index=index))
        covered.append(pd.Series((k >= low) & (k <= high), index=index))
        bounds.append(pd.DataFrame({"low": low, "high": high}, index=index))
    own_ = pd.concat(own) if own else pd.Series(math.nan, index=errors[0].index[:1])
    return Judged(
        fit_form(form, data), pd.concat(errors), pd.concat(covered), own_, pd.concat(bounds)
    )


def judge_forms(ridge_: pd.DataFrame, forms: tuple[Form, ...] = FORMS) -> list[Judged]:
    """Every form of ``forms`` judged on the ridge's [`law_points`][], in their order."""
    data = law_points(ridge_)
    return [judge(form, data) for form in forms]


def adopt(judged: list[Judged]) -> Judged:
    """The law adopted: the simplest form that predicts the held-out N about as well as the best.

    The one-standard-error rule: of the forms whose held-out mean squared error is within one
    standard error of the lowest, the one with the fewest constants (then the lower error).
    """
    best = min(judged, key=lambda j: j.mse[0])
    bar = best.mse[0] + best.mse[1]
    near = [j for j in judged if j.mse[0] <= bar]
    return min(near, key=lambda j: (j.form.parameters, j.mse[0]))


# -- where the ridge is poorly placed (issue: more runs) ---------------------------------------

NEAR = 2
"""The k within this of k* that a placed ridge has run at every transition density."""
SEEDS = 3
"""Replicates a point of the map has (and a point added to it needs)."""
WIDE = 1 / 3
"""A bootstrap interval of k* wider than this times N needs more seeds."""
RUN_SECONDS = 613 * 2 / 717
"""CPU seconds of one map run at T = 100,000, as measured: the map's last resume ran 717
runs in 613 s of wall time on 2 cores (docs/landscape.md, 2026-12-17)."""


def at_point(points_: pd.DataFrame, n: int, width: float) -> pd.DataFrame:
    """The map's rows of one point (N, L), k in rising order (L matched to 12 digits)."""
    on = points_[(points_["N"] == n) & np.isclose(points_["L"], width, rtol=1e-12)]
    return on.sort_values("k")


def ridge_gaps(points_: pd.DataFrame, ridge_: pd.DataFrame) -> pd.DataFrame:
    """The runs that would place the ridge at every transition density.

    Two kinds: ``near`` (a k within [`NEAR`][] of k*, in 1..N-1, with fewer than [`SEEDS`][]
    replicates) and ``seeds`` (where the bootstrap interval of k* is wider than [`WIDE`][]
    times N: [`SEEDS`][] more replicates of every k of the band of near-optimal k).

    Returns:
        One row per point: ``N``, ``L``, ``rho``, ``k``, ``why`` and ``runs`` (replicates
        to add).
    """
    rows = []
    for _, r in ridge_[in_transition(ridge_)].iterrows():
        n, width = int(r["N"]), r["L"]
        on = at_point(points_, n, width)
        have = dict(zip(on["k"].astype(int), on["n"].astype(int), strict=True))
        near = range(max(1, int(r["k_star"]) - NEAR), min(n - 1, int(r["k_star"]) + NEAR) + 1)
        for k in near:
            if have.get(k, 0) < SEEDS:
                rows.append((n, width, r["rho"], k, "near", SEEDS - have.get(k, 0)))
        if r["k_star_high"] - r["k_star_low"] > WIDE * n:
            for k in sorted(have):
                if r["k_band_low"] <= k <= r["k_band_high"]:
                    rows.append((n, width, r["rho"], k, "seeds", SEEDS))
    return pd.DataFrame(rows, columns=["N", "L", "rho", "k", "why", "runs"])


# -- the analysis, once ------------------------------------------------------------------------


@dataclass(frozen=True)
class Analysis:
    """Every number of the landscape, computed once: what the figures, report and claims read.

    Attributes:
        points: the map ([`points`][swarm_abm.landscape.points]).
        ridge: its ridge ([`ridge`][swarm_abm.landscape.ridge]).
        losses: the best single fixed k per N
            ([`fixed_k_loss`][swarm_abm.landscape.fixed_k_loss]).
        against: each strategy that adapts k against the ridge
            ([`against_ridge`][swarm_abm.landscape.against_ridge]; empty without their runs).
        laws: the power-law candidates ([`law_search`][swarm_abm.landscape.law_search];
            empty with fewer than 2 of [`law_sizes`][swarm_abm.landscape.law_sizes]).
        free: the free law ([`free_law`][swarm_abm.landscape.free_law]), or None (as ``laws``).
        judged: every form of [`FORMS`][swarm_abm.landscape.FORMS] judged by leave one N
            out on [`law_sizes`][swarm_abm.landscape.law_sizes] (empty with fewer than 3).
        law: the form adopted ([`adopt`][swarm_abm.landscape.adopt]), or None.
        no_law: why there is no law (e.g. ``no law: 2 N with 3 densities where k* is placed,
            fewer than 3``), or "" where there is one.
        gaps: the runs that would place the ridge
            ([`ridge_gaps`][swarm_abm.landscape.ridge_gaps]).
    """

    points: pd.DataFrame
    ridge: pd.DataFrame
    losses: dict[int, FixedK]
    against: list[AgainstRidge]
    laws: list[Law]
    free: tuple[float, float, float, float] | None
    judged: list[Judged]
    law: Judged | None
    no_law: str
    gaps: pd.DataFrame


LAW_DENSITIES = 3
"""The fewest densities where k* is placed that let an N into a law's fit."""


def law_sizes(ridge_: pd.DataFrame) -> list[int]:
    """The N a law is fitted on: those with [`LAW_DENSITIES`][] of [`law_points`][]."""
    counts = law_points(ridge_).groupby("N").size()
    return [int(n) for n, count in counts.items() if count >= LAW_DENSITIES]


def analyse(
    runs: pd.DataFrame, resamples: int = BOOTSTRAP, adapting: pd.DataFrame | None = None
) -> Analysis:
    """The whole analysis of the map's runs (one strategy and preset), once.

    Args:
        runs: the map's runs.
        resamples: bootstrap rounds of the ridge's intervals.
        adapting: runs of strategies that adapt k, compared with the ridge (none: no
            comparison).
    """
    table = points(runs)
    ridge_ = ridge(runs, resamples)
    sizes = law_sizes(ridge_)
    # A law search compares one fit with one per N (2 N); a form is judged on a held-out N
    # fitted on the others (3 N).
    searched = len(sizes) >= 2
    fitted = ridge_[ridge_["N"].isin(sizes)]
    judged = judge_forms(fitted) if len(sizes) >= 3 else []
    placed = f"{len(sizes)} N with {LAW_DENSITIES} densities where k* is placed"
    no_law = "" if judged else f"no law: {placed}, fewer than 3"
    return Analysis(
        table,
        ridge_,
        fixed_k_loss(table, ridge_),
        against_ridge(adapting, table, ridge_) if adapting is not None else [],
        law_search(ridge_) if searched else [],
        free_law(ridge_) if searched else None,
        judged,
        adopt(judged) if judged else None,
        no_law,
        ridge_gaps(table, ridge_),
    )


# -- the law shipped: the best k for any swarm -------------------------------------------------

SHIPPED_LAW = "landscape_law.json"
"""The adopted law's constants in ``swarm_abm/data``, with their provenance (written by
``batch/phase_sweep.py --figure landscape --ship-law``)."""


def law_record(fit: LawFit, provenance: dict[str, Any]) -> dict[str, Any]:
    """A fitted law as plain data (JSON): its form, constants and what an interval needs."""
    return {
        "provenance": provenance,
        "form": fit.form.name,
        "formula": fit.formula(),
        "terms": list(fit.form.terms),
        "coefficients": list(fit.coefficients),
        "log_x0": None if math.isnan(fit.log_x0) else fit.log_x0,
        "covariance": fit.covariance.tolist(),
        "s": fit.s,
        "dof": fit.dof,
        "level": LEVEL,
        "sizes": list(fit.sizes),
        "rho_n": list(fit.rho_n),
    }


def law_of_record(record: dict[str, Any]) -> LawFit:
    """The [`LawFit`][] of a [`law_record`][] (its residuals are not kept)."""
    form = next(f for f in FORMS if f.name == record["form"])
    if list(form.terms) != record["terms"]:
        raise ValueError(f"{SHIPPED_LAW}: the terms of {form.name} have changed")
    return LawFit(
        form,
        tuple(float(c) for c in record["coefficients"]),
        math.nan if record["log_x0"] is None else float(record["log_x0"]),
        np.array(record["covariance"], dtype=float),
        float(record["s"]),
        int(record["dof"]),
        tuple(int(n) for n in record["sizes"]),
        (float(record["rho_n"][0]), float(record["rho_n"][1])),
        pd.Series(dtype=float),
    )


@functools.cache
def shipped_law() -> tuple[LawFit, dict[str, Any]]:
    """The law shipped with the package and its provenance (``swarm_abm/data``)."""
    record = json.loads((_data() / SHIPPED_LAW).read_text())
    return law_of_record(record), record["provenance"]


class BestK(NamedTuple):
    """The best k the law predicts for a swarm.

    Attributes:
        k: the predicted k*, an integer in 1..N-1.
        low, high: its 95 % prediction interval (the ridge's scatter about the law and the
            fit's uncertainty), rounded outwards and clipped to 1..N-1.
        inside: whether (N, rho) lies in the range the law was fitted on (N and rho N
            between the lowest and highest fitted); outside, the law is extrapolated.
        N: the swarm size asked for.
        rho: its density N / L^2.
    """

    k: int
    low: int
    high: int
    inside: bool
    N: int
    rho: float


def best_k(N: int, L: float | None = None, *, rho: float | None = None) -> BestK:
    """The best connectivity k* for N trackers in an L x L arena (or at density rho).

    From the law shipped in ``swarm_abm/data`` ([`SHIPPED_LAW`][]: fitted on the k-rho map
    of docs/landscape, the ``kfamily`` preset, T = 100,000); it needs no runs.

    Args:
        N: the swarm size (at least 2).
        L: the arena's width (> 0); or give ``rho``.
        rho: the density N / L^2 (> 0), instead of L.

    Raises:
        ValueError: for N < 2, a width or density that is not positive, or both or neither
            of L and rho.
    """
    if isinstance(N, bool) or int(N) != N or N < 2:
        raise ValueError(f"N: got {N}, expected an integer >= 2")
    N = int(N)
    if (L is None) == (rho is None):
        raise ValueError("give one of L and rho")
    if L is not None:
        if not (math.isfinite(L) and L > 0):
            raise ValueError(f"L: got {L}, expected a width > 0")
        rho = N / L**2
    if not (math.isfinite(rho) and rho > 0):
        raise ValueError(f"rho: got {rho}, expected a density > 0")
    fit, _ = shipped_law()
    k, low, high = (float(v[0]) for v in fit.interval(rho, N))
    inside = fit.sizes[0] <= N <= fit.sizes[-1] and fit.rho_n[0] <= rho * N <= fit.rho_n[1]

    def clip(value: float) -> int:
        return int(min(max(value, 1), N - 1))

    return BestK(clip(round(k)), clip(math.floor(low)), clip(math.ceil(high)), inside, N, rho)
