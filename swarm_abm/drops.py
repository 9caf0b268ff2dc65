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
- [`recovery`][]: how many steps after the drop the swarm takes to settle, from the
  figure's runs at a few densities that the sweep also ran read in windows
  ([`swarm_abm.paper.Panel.windowed_points`][]).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from . import paper, phases
from .params import Params
from .runs import window_ends
from .sweep import WINDOWS_COLUMN

TOLERANCE = 0.02
"""The bar: Xi after the drop within this of the ridge's Xi*, and the recovery's tolerance."""
SMOOTH = 5
"""The running Xi of the recovery is over this many windows (5,000 steps at T = 100,000)."""
FIXED = ("k* before", "k* after")
"""How the two fixed-k runs of a density are compared (a run may be both, if the k agree)."""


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
        strategy's name) and ``xi_star``, the ridge's Xi* after the drop. A run read in
        windows has them too, beside the same run read whole.
    """
    figure = paper.FIGURES[name]
    base = base or Params.preset(figure.preset)
    by_point = phases.runs_by_point(table)
    out = []
    for panel in figure.panels:
        points = {p.L: p for p in paper.drop_points(panel.drop)}
        for _, curve in panel.curve_points(quick, base, steps):
            for params in curve:
                rows = by_point.get(phases.point_key(params))
                point = points.get(params.L)
                if rows is None or point is None:
                    continue
                if params.strategy == base.strategy:
                    ks = (point.k_before, point.k_after)
                    compared = [c for c, k in zip(FIXED, ks, strict=True) if k == params.k]
                else:
                    compared = [params.strategy]
                described = dataclasses.asdict(point) | {
                    "rho_before": point.rho,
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
        runs: [`study_runs`][] (its runs read in windows are left out: each is also read
            whole).

    Returns:
        One row per drop, ``rho_after`` and ``compared``: the point's columns, ``k_run``,
        the replicates' mean ``xi_before``, ``xi_after``, ``theta_after``, their count
        ``n``, and ``shortfall`` = Xi* - xi_after (> 0: below the ridge); the ridge's Xi* on
        held-out seeds, ``xi_star_unbiased`` and ``xi_star_unbiased_sem``, beside Xi*.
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
        "xi_star_unbiased",
        "xi_star_unbiased_sem",
        "k_run",
    ]
    groups = runs[runs[WINDOWS_COLUMN].isna()].groupby(keys, sort=True)
    out = groups[[c for c in point if c in runs]].first()  # a ridge without Xi* held out
    out[["xi_before", "xi_after", "theta_after"]] = groups[
        ["xi_before", "xi_after", "theta_after"]
    ].mean()
    out["n"] = groups.size()
    out["shortfall"] = out["xi_star"] - out["xi_after"]
    return out.reset_index()


@dataclass(frozen=True)
class Recovery:
    """How one compared strategy settles after the drop, at one density (replicates' mean).

    Attributes:
        drop, rho_after, compared: which runs.
        ends: the end step of each window of the runs.
        xi: Xi in each window, the replicates' mean.
        running: the running Xi ([`running`][swarm_abm.drops.running]), one value per
            window from the ``SMOOTH``-th on (ending there).
        drop_step: the step after which the density drops.
        level: the final level: mean Xi over the last half of the steps after the drop.
        steps: steps after the drop from which the running Xi (over [`SMOOTH`][] windows
            starting there) stays within [`TOLERANCE`][] of the level, to T; None if it
            never does (the running Xi over the last windows is off the level).
        noise: the standard deviation of that running Xi over the last half: how far it
            wanders once settled (a recovery time is resolved only where this is well
            below the tolerance).
        seeds: the replicates read in windows.
        same_as_stored: whether each one's Xi after the drop equals that of the same run
            read whole.
    """

    drop: str
    rho_after: float
    compared: str
    ends: np.ndarray
    xi: np.ndarray
    running: np.ndarray
    drop_step: int
    level: float
    steps: int | None
    noise: float
    seeds: int
    same_as_stored: bool


def running(xi: np.ndarray) -> np.ndarray:
    """The running Xi of a windowed series: the mean of each [`SMOOTH`][] windows in a row.

    Its value j is the mean of windows j .. j + SMOOTH - 1 (none for fewer windows).
    """
    if len(xi) < SMOOTH:
        return np.empty(0)
    return np.lib.stride_tricks.sliding_window_view(xi, SMOOTH).mean(axis=-1)


def recovery_of(
    ends: np.ndarray, xi: np.ndarray, drop_step: int
) -> tuple[float, int | None, float]:
    """The final level, the steps to recover and the noise of one windowed series.

    The windows from the first that starts at or after ``drop_step``; the level is their
    last half's mean; the running Xi at window j is the mean of windows j .. j + SMOOTH - 1;
    ([`running`][]); recovery is the first such j from which every running Xi to the end is within
    [`TOLERANCE`][] of the level, counted in steps from the drop to the start of window j.
    """
    starts = np.concatenate([[0], ends[:-1]])
    first = int(np.searchsorted(starts, drop_step))
    after, after_starts = xi[first:], starts[first:]
    level = float(after[len(after) // 2 :].mean())
    smooth = running(after)
    count = len(smooth)
    if count < 1:
        return level, None, math.nan
    off = np.flatnonzero(np.abs(smooth - level) > TOLERANCE)
    j = 0 if off.size == 0 else int(off[-1]) + 1
    steps = int(after_starts[j] - drop_step) if j < count else None
    return level, steps, float(smooth[count // 2 :].std())


def recovery(runs: pd.DataFrame) -> list[Recovery]:
    """The recovery of every drop, density and compared strategy the sweep read in windows.

    Args:
        runs: [`study_runs`][]; its runs read in windows (at a few densities per drop,
            [`swarm_abm.paper.Panel.windowed_points`][]) are averaged over replicates.
    """
    # A run's seed names it (a hash of its parameters and replicate): its twin read whole.
    whole = runs[runs[WINDOWS_COLUMN].isna()]
    read_whole = dict(zip(whole["seed"], whole["xi_after"], strict=True))
    windowed = runs[runs[WINDOWS_COLUMN].notna()]
    out = []
    for (drop, rho, compared), part in windowed.groupby(
        ["drop", "rho_after", "compared"], sort=True
    ):
        xi = np.mean(part[WINDOWS_COLUMN].tolist(), axis=0)
        ends = window_ends(int(part["steps"].iloc[0]), len(xi))
        drop_step = int(part["drop_step"].iloc[0])
        level, steps, noise = recovery_of(ends, xi, drop_step)
        same = all(
            read_whole.get(seed) == mine
            for seed, mine in zip(part["seed"], part["xi_after"], strict=True)
        )
        out.append(
            Recovery(drop, float(rho), compared, ends, xi, running(xi), drop_step, level,
                     steps, noise, len(part), same)
        )  # fmt: skip
    return out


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
                "within": int(phases.within(part["shortfall"], TOLERANCE).sum()),
            }
        )
    order = {name: i for i, name in enumerate(strategies)}
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    return out.sort_values(
        ["drop", "compared"], key=lambda c: c.map(order) if c.name == "compared" else c
    ).reset_index(drop=True)
