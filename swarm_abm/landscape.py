"""The k-rho landscape: Xi and Theta over (rho, k), its ridge k*(rho) and the law behind it.

The paper shows slices of Xi(rho, k): k swept at a few densities (Figs. 4c, 7, 8), rho swept
at a few k (Fig. 4a). The ``landscape`` figure of [`swarm_abm.paper.FIGURES`][] runs the
whole map for N = 20, 30, 40, 50; this module reads it (one place for every number the
report, the claims and the dashboard give about it):

- [`points`][]: the map, one row per N, k and density (replicate means and standard
  errors), the columns of ``docs/landscape/landscape.csv``;
- [`ridge`][]: per density, the best connectivity k* with Xi* and Theta* there (the
  paper's Sect. 4.2), each with a seed-bootstrap interval;
- [`fixed_k_loss`][]: what a swarm loses at each density by keeping the one k that is
  best on average over its transition, instead of following the ridge;
- [`law_search`][]: does k* collapse for every N onto one power law of rho, rho N, or
  does k*/N? Each candidate is fitted on every N at once and against one fit per N.
"""

from __future__ import annotations

import functools
import importlib.resources
import itertools
import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .params import STRATEGY
from .phases import XI_HIGH, XI_LOW

COLUMNS = ("N", "k", "L", "rho", "xi", "theta", "n", "xi_sem", "theta_sem")
"""The columns of the map's table (``docs/landscape/landscape.csv``)."""
BOOTSTRAP = 1000
"""Bootstrap resamples of the seeds behind each interval."""
INTERVAL = (2.5, 97.5)
"""The percentiles of an interval: a 95% interval."""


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
    for (n, L, k), rows in runs.groupby(["N", "L", "k"], sort=True):
        out.setdefault((n, L), []).append((k, rows[["xi", "theta"]].to_numpy(float)))
    return out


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
        ``theta_star``, each with ``_low`` and ``_high``; ``n_k`` (the k compared),
        ``k_min``, ``k_max`` (the lowest and highest k run there) and ``edge``: k* is the
        lowest or highest k run there but not 1 or N - 1, so the true optimum may lie
        beyond the k that were run.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for (n, L), by_k in _replicates(runs).items():
        ks = np.array([k for k, _ in by_k])
        means = np.array([values.mean(axis=0) for _, values in by_k])  # (k, 2)
        best = int(np.argmax(means[:, 0]))
        # Each round: every k's replicates drawn again, their means, the argmax over k.
        draws = np.empty((resamples, len(ks), 2))
        for j, (_, values) in enumerate(by_k):
            picks = rng.integers(0, len(values), size=(resamples, len(values)))
            draws[:, j, :] = values[picks].mean(axis=1)
        winners = np.argmax(draws[:, :, 0], axis=1)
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
        row |= {"n_k": len(ks), "k_min": int(ks.min()), "k_max": int(ks.max())}
        row["edge"] = bool(k_star in (ks.min(), ks.max()) and k_star not in (1, n - 1))
        rows.append(row)
    return pd.DataFrame(rows).sort_values(["N", "rho"], ignore_index=True)


def in_transition(ridge_: pd.DataFrame) -> pd.Series:
    """Which densities of the ridge are in the transition (XI_LOW <= Xi* < XI_HIGH)."""
    return (ridge_["xi_star"] >= XI_LOW) & (ridge_["xi_star"] < XI_HIGH)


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
        k = int(xi.mean().idxmax())
        star = part.set_index("L")["xi_star"].reindex(xi.index)
        loss = pd.Series((star - xi[k]).to_numpy(), index=n / xi.index.to_numpy() ** 2)
        out[int(n)] = FixedK(int(n), k, loss.sort_index(), float(xi[k].mean()), float(star.mean()))
    return out


def adapts(runs: pd.DataFrame) -> pd.Series:
    """Which runs are of a strategy that adapts k (its record's ``adapts_k``)."""
    return runs["strategy"].map(lambda name: STRATEGY[name].adapts_k).astype(bool)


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
        return bool((self.shortfall <= BAR.get(self.N, 0.03)).all())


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
"""The map shipped in ``swarm_abm/data``: docs/landscape's (``kfamily``, N = 20..50), one row
per N, k and width with the replicates' mean Xi and Theta."""
RIDGE_COLUMNS = ("N", "L", "rho", "k_star", "xi_star", "theta_star")
"""The columns of [`shipped_ridge`][]."""


@functools.cache
def shipped_ridge() -> pd.DataFrame:
    """The ridge of the map shipped with the package: k*, Xi* and Theta* per N and density.

    [`ridge`][] of the shipped map's points. They are the replicate means of
    docs/landscape's runs, so k*, Xi* and Theta* are those of
    ``docs/landscape/landscape_ridge.csv``; the intervals are not shipped (a point's
    replicates are not). Empty (with [`RIDGE_COLUMNS`][]) if the package lacks the map.
    """
    path = importlib.resources.files("swarm_abm") / "data" / SHIPPED_MAP
    try:
        with path.open() as handle:
            shipped = pd.read_csv(handle)
    except FileNotFoundError:
        return pd.DataFrame(columns=list(RIDGE_COLUMNS))
    return ridge(shipped, resamples=1)[list(RIDGE_COLUMNS)]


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
LAW = ("k*/N", "rho N")
"""The form of the law the map found (docs/landscape.md, 2026-12-17: k*/N = 0.557 (rho N)^-0.529
on N = 20, 30, 50): what the claim checks."""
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


def k_sweeps(runs: pd.DataFrame, at_least: int = 8) -> pd.DataFrame:
    """The runs at the (N, L) where at least ``at_least`` k were run.

    These are the densities whose best k can be read; a density curve's handful of k
    cannot place it.
    """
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
    data = law_points(ridge_)
    fitted = [n for n, part in data.groupby("N") if len(part) >= 3]
    data = data[data["N"].isin(fitted)]
    sizes = fitted
    if len(fitted) < 2:
        raise ValueError(f"law_search: {len(fitted)} swarm sizes with 3 densities, need 2")
    laws = []
    for (y_name, y_of), (x_name, x_of) in itertools.product(LAW_Y.items(), LAW_X.items()):
        x = np.log(x_of(data["rho"].to_numpy(float), data["N"].to_numpy(float)))
        y = np.log(y_of(data["k_star"].to_numpy(float), data["N"].to_numpy(float)))
        a, b, residual = _fit(x, y)
        of_n = data["N"].to_numpy()
        per_n = np.concatenate([_fit(x[of_n == n], y[of_n == n])[2] for n in fitted])
        offsets = {int(n): float(residual[of_n == n].mean()) for n in sizes}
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
