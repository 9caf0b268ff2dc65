"""The density-drops study: a swarm whose density halves mid-run, against the map's ridge.

The paper warns that behaviour tuned at one density "has the potential to yield dismal
performance should the circumstances suddenly change", "should the density suddenly drop due
to the loss of units or an expansion of the domain area". The ``drops`` figure of
[`swarm_abm.paper.FIGURES`][] halves rho both ways at T / 2 ([`swarm_abm.paper.DROPS`][]) at
densities where the k-rho map has the density after the drop
([`swarm_abm.paper.drop_points`][]), and this module gives its numbers:

- [`study_runs`][]: the figure's runs in a sweep's table, each with its density's point and
  what it is compared as (the fixed k* before the drop, the fixed k* after it, or an
  adapting strategy);
- [`against_ridge`][]: per density and compared strategy, Xi after the drop (over the
  second half of the run) and its shortfall from the ridge's Xi* at the density after it;
- [`recovery`][]: how many steps after the drop the swarm takes to settle, from a few runs
  of the sweep run again and read in windows ([`window_series`][]).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import landscape, paper
from .metrics import COVERED
from .model import SwarmModel
from .params import PARAMETERS, Params
from .runs import run_all
from .sweep import FIELDS

TOLERANCE = 0.02
"""The bar: Xi after the drop within this of the ridge's Xi*, and the recovery's tolerance."""
WINDOWS = 100
"""A re-run is read in this many equal windows of T (1,000 steps each at T = 100,000)."""
SMOOTH = 5
"""The running Xi of the recovery is over this many windows (5,000 steps at T = 100,000)."""
RECOVERY_DENSITIES = 3
"""Densities per drop whose runs are run again for the recovery (spread over the transition)."""
FIXED = ("k* before", "k* after")
"""How the two fixed-k runs of a density are compared (a run may be both, if the k agree)."""


def _point(values) -> tuple:
    return tuple(None if isinstance(v, float) and math.isnan(v) else v for v in values)


def study_runs(
    table: pd.DataFrame,
    name: str = "drops",
    quick: bool = False,
    base: Params | None = None,
    steps: int | None = None,
) -> pd.DataFrame:
    """The runs of the drops figure ``name`` in a sweep's table, with their densities' points.

    Args:
        table: a sweep's tidy table (rows of other runs are ignored).
        name: the figure (its panels' grid, under ``base``, finds the runs).
        quick: the figure's reduced grid (as the sweep was run).
        base: the parameters the figure does not set (default: its preset).
        steps: T of the sweep (default: the scale's), which places the drop.

    Returns:
        The table's rows of the figure's runs, one per run and way it is compared, with
        the columns of [`swarm_abm.paper.DropPoint`][] (``k``, ``N`` and ``L`` as ``k_run``,
        ``N_before``, ``L_before``), ``compared`` (``k* before``, ``k* after`` or the
        strategy's name) and ``xi_star``, the ridge's Xi* after the drop.
    """
    figure = paper.FIGURES[name]
    base = base or Params.preset(figure.preset)
    ridge = landscape.shipped_ridge()
    by_point = {
        _point(key): rows for key, rows in table.groupby(list(FIELDS), sort=False, dropna=False)
    }
    out = []
    for panel in figure.panels:
        drop = "loss" if panel.fail_at is not None else "widening"
        points = {p.L: p for p in paper.drop_points(drop)}
        for _, curve in panel.curve_points(quick, base, steps):
            for params in curve:
                rows = by_point.get(_point(dataclasses.asdict(params).values()))
                point = points.get(params.L)
                if rows is None or point is None:
                    continue
                if params.strategy == base.strategy:
                    ks = (point.k_before, point.k_after)
                    compared = [c for c, k in zip(FIXED, ks, strict=True) if k == params.k]
                else:
                    compared = [params.strategy]
                star = ridge[(ridge["N"] == point.N_after)]
                star = star[np.isclose(star["L"], point.L_after, rtol=1e-9, atol=0)]
                described = dataclasses.asdict(point) | {
                    "rho_before": point.rho,
                    "xi_star": float(star["xi_star"].iloc[0]) if len(star) else math.nan,
                    "drop_step": params.drop_step,
                }
                described["N_before"], described["L_before"] = (
                    described.pop("N"),
                    described.pop("L"),
                )
                for c in compared:
                    out.append(rows.assign(**described, compared=c, k_run=params.k))
    if not out:
        return pd.DataFrame()
    return pd.concat(out, ignore_index=True)


def against_ridge(runs: pd.DataFrame) -> pd.DataFrame:
    """Per drop, density and compared strategy: Xi after the drop against the ridge's Xi*.

    Args:
        runs: [`study_runs`][].

    Returns:
        One row per drop, ``rho_after`` and ``compared``: the point's columns, ``k_run``,
        the replicates' mean ``xi_before``, ``xi_after``, ``theta_after``, their count
        ``n``, and ``shortfall`` = Xi* - xi_after (> 0: below the ridge).
    """
    keys = ["drop", "rho_after", "compared"]
    point = [
        "rho_before",
        "N_before",
        "L_before",
        "N_after",
        "L_after",
        "k_before",
        "k_before_read",
        "k_after",
        "xi_star",
        "k_run",
    ]
    groups = runs.groupby(keys, sort=True)
    out = groups[point].first()
    out[["xi_before", "xi_after", "theta_after"]] = groups[
        ["xi_before", "xi_after", "theta_after"]
    ].mean()
    out["n"] = groups.size()
    out["shortfall"] = out["xi_star"] - out["xi_after"]
    return out.reset_index()


def window_series(
    params: Params, steps: int, seed: int, windows: int = WINDOWS, engine: str = "fast"
) -> tuple[np.ndarray, np.ndarray, dict]:
    """One run, read in ``windows`` windows: the step each window ends at and its Xi.

    The run is the one [`swarm_abm.runs.simulate`][] makes of these arguments (a run
    advanced in pieces is the same run), so its summary is the stored row's.

    Returns:
        The end step of each window, Xi over each window (its mean coverage) and the run's
        summary.
    """
    model = SwarmModel(params, seed=seed, engine=engine, steps=steps)
    ends = np.linspace(0, steps, windows + 1).round().astype(int)[1:]
    xi = np.empty(windows)
    for i, end in enumerate(ends):
        start, covered = model.t, model.totals[COVERED]
        model.advance(end - start)
        xi[i] = (model.totals[COVERED] - covered) / (end - start)
    return ends, xi, model.summary()


@dataclass(frozen=True)
class Recovery:
    """How one compared strategy settles after the drop, at one density (replicates' mean).

    Attributes:
        drop, rho_after, compared: which runs.
        ends: the end step of each window of the runs.
        xi: Xi in each window, the replicates' mean.
        drop_step: the step after which the density drops.
        level: the final level: mean Xi over the last half of the steps after the drop.
        steps: steps after the drop from which the running Xi (over [`SMOOTH`][] windows
            starting there) stays within [`TOLERANCE`][] of the level, to T; None if it
            never does (the running Xi over the last windows is off the level).
        noise: the standard deviation of that running Xi over the last half: how far it
            wanders once settled (a recovery time is resolved only where this is well
            below the tolerance).
        seeds: the replicates run again.
        same_as_stored: whether each re-run's Xi after the drop equals its stored row's.
    """

    drop: str
    rho_after: float
    compared: str
    ends: np.ndarray
    xi: np.ndarray
    drop_step: int
    level: float
    steps: int | None
    noise: float
    seeds: int
    same_as_stored: bool


def recovery_of(
    ends: np.ndarray, xi: np.ndarray, drop_step: int
) -> tuple[float, int | None, float]:
    """The final level, the steps to recover and the noise of one windowed series.

    The windows from the first that starts at or after ``drop_step``; the level is their
    last half's mean; the running Xi at window j is the mean of windows j .. j + SMOOTH - 1;
    recovery is the first such j from which every running Xi to the end is within
    [`TOLERANCE`][] of the level, counted in steps from the drop to the start of window j.
    """
    starts = np.concatenate([[0], ends[:-1]])
    first = int(np.searchsorted(starts, drop_step))
    after, after_starts = xi[first:], starts[first:]
    level = float(after[len(after) // 2 :].mean())
    count = len(after) - SMOOTH + 1
    if count < 1:
        return level, None, math.nan
    running = np.array([after[j : j + SMOOTH].mean() for j in range(count)])
    off = np.flatnonzero(np.abs(running - level) > TOLERANCE)
    j = 0 if off.size == 0 else int(off[-1]) + 1
    steps = int(after_starts[j] - drop_step) if j < count else None
    return level, steps, float(running[count // 2 :].std())


def _rerun(params: Params, steps: int, seed: int) -> tuple[np.ndarray, np.ndarray, dict]:
    return window_series(params, steps, seed)


def recovery(
    runs: pd.DataFrame, densities: int = RECOVERY_DENSITIES, processes: int | None = None
) -> list[Recovery]:
    """Run again, in windows, the runs of a few densities of each drop, and their recovery.

    At ``densities`` of each drop's densities (spread evenly, both ends of those whose
    ridge is in the transition kept), every compared strategy's replicates are run again
    ([`window_series`][]: the same runs, on the fast engine), their windows averaged.

    Args:
        runs: [`study_runs`][].
        densities: densities per drop.
        processes: worker processes (default: every core).
    """
    chosen = []
    for drop, part in runs.groupby("drop", sort=False):
        inside = part[(part["xi_star"] >= 0.1) & (part["xi_star"] < 0.95)]
        rhos = sorted((inside if len(inside) else part)["rho_after"].unique())
        chosen += [(drop, rho) for rho in paper.spaced(rhos, densities)]
    picked = runs[
        [(d, r) in set(chosen) for d, r in zip(runs["drop"], runs["rho_after"], strict=True)]
    ]
    jobs, owners = [], []
    for row in picked.drop_duplicates("key").to_dict("records"):
        jobs.append((_params_of(row), int(row["steps"]), int(row["seed"])))
        owners.append(row["key"])
    results = dict(zip(owners, (None,) * len(owners), strict=True))
    for i, result in run_all(_rerun, jobs, processes):
        results[owners[i]] = result
    out = []
    for (drop, rho, compared), part in picked.groupby(["drop", "rho_after", "compared"], sort=True):
        series = [results[key] for key in part["key"]]
        ends = series[0][0]
        xi = np.mean([s[1] for s in series], axis=0)
        drop_step = int(part["drop_step"].iloc[0])
        level, steps, noise = recovery_of(ends, xi, drop_step)
        same = all(
            s[2]["xi_after"] == stored for s, stored in zip(series, part["xi_after"], strict=True)
        )
        out.append(
            Recovery(drop, float(rho), compared, ends, xi, drop_step, level, steps, noise,
                     len(series), same)
        )  # fmt: skip
    return out


def _params_of(row: dict) -> Params:
    """A stored row's Params: its fields, a missing optional one None, whole numbers int."""
    values = {}
    for name in FIELDS:
        value = row[name]
        spec = PARAMETERS[name]
        if spec.optional and (value is None or (isinstance(value, float) and math.isnan(value))):
            value = None
        elif spec.kind is int:
            value = int(value)
        elif spec.kind is float:
            value = float(value)
        values[name] = value
    return Params(**values)


def summary(compared: pd.DataFrame, strategies: Sequence[str]) -> pd.DataFrame:
    """Per drop and compared strategy: mean and worst shortfall, densities within the bar.

    Args:
        compared: [`against_ridge`][].
        strategies: the compared strategies, in the order to list them.
    """
    rows = []
    for (drop, name), part in compared.groupby(["drop", "compared"], sort=False):
        worst = part.loc[part["shortfall"].idxmax()]
        rows.append(
            {
                "drop": drop,
                "compared": name,
                "densities": len(part),
                "xi_after": part["xi_after"].mean(),
                "xi_star": part["xi_star"].mean(),
                "shortfall": part["shortfall"].mean(),
                "worst": worst["shortfall"],
                "worst_at": worst["rho_after"],
                "within": int((part["shortfall"] <= TOLERANCE).sum()),
            }
        )
    order = {name: i for i, name in enumerate(strategies)}
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    return out.sort_values(
        ["drop", "compared"], key=lambda c: c.map(order) if c.name == "compared" else c
    ).reset_index(drop=True)
