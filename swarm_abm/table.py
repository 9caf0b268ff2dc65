"""A sweep's table read by label: a curve's replicate means, a figure's curves and their names.

The layer under both the figures' analysis ([`swarm_abm.analysis`][]) and the claims
([`swarm_abm.claims`][]): each asks for a curve by its label (N, k, n_local, strategy, rho),
as the catalogue ([`swarm_abm.paper.FIGURES`][]) names it, and reads the published files as
runs the same way ([`published_runs`][]).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd

from . import published as pub
from .metrics import RUN_METRICS
from .paper import FIGURES
from .params import Params
from .sweep import FIELDS

RHO_RTOL = 0.03
"""A curve at a density rho is the one nearest rho within 3% (the published k sweeps are
at L = 21.2, 26, 30, 33.5: rho = 0.0444 .. 0.0446)."""


class MissingRuns(LookupError):
    """The table lacks the runs a check needs."""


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

    Along k, the runs are those at the density nearest ``rho`` (within [`RHO_RTOL`][]).

    Raises:
        MissingRuns: if there are no such runs.
    """
    rows = runs[(runs["N"] == N) & (runs["strategy"] == strategy)]
    if k is not None:
        rows = rows[rows["k"] == k]
    n_local = fixed.pop("n_local", Params().n_local)
    rows = rows[rows["n_local"] == n_local]
    if "rho" in fixed:
        rho = fixed.pop("rho")
        near = rows[np.isclose(rows["rho"], rho, rtol=RHO_RTOL)]
        if not near.empty:
            nearest = near["rho"].iloc[int(np.argmin(np.abs(near["rho"] - rho)))]
            near = near[np.isclose(near["rho"], nearest, rtol=1e-9)]
        rows = near
    if rows.empty:
        raise MissingRuns(f"N={N}, k={k}, {strategy}")
    by = "L" if k is not None else "k"
    means = rows.groupby(by)[[*RUN_METRICS, "rho"]].mean().reset_index()
    return means.sort_values("rho" if by == "L" else "k", ignore_index=True)


def grid(figure: str, panel: int = 0) -> list[dict[str, Any]]:
    """The curves of a catalogued panel, as their parameters (fixed ones first).

    Those of [`curve_points`][swarm_abm.paper.Panel.curve_points] (so none with k > N - 1), in the
    catalogue's order.
    """
    return [dict(label) for label in _grid(figure, panel)]


@functools.cache
def _grid(figure: str, panel: int) -> tuple[dict[str, Any], ...]:
    # Cached: building a panel's Params takes a tenth of a second, and each claim asks.
    p = FIGURES[figure].panels[panel]
    return tuple({**p.fixed, **label} for label, _ in p.curve_points())


def values(figure: str, name: str, panel: int | None = None) -> list[Any]:
    """The values a parameter takes over a panel's curves (every panel's: ``panel`` None)."""
    panels = range(len(FIGURES[figure].panels)) if panel is None else (panel,)
    labels = [label for i in panels for label in grid(figure, i)]
    return list(dict.fromkeys(label[name] for label in labels if name in label))


def labelled(figure: str, **where: Any) -> list[dict[str, Any]]:
    """The curves of a figure's panels whose labels have the values ``where``, each once."""
    out: list[dict[str, Any]] = []
    for panel in range(len(FIGURES[figure].panels)):
        for label in grid(figure, panel):
            if label not in out and all(label.get(k) == v for k, v in where.items()):
                out.append(label)
    return out


def listed(figure: str, name: str, panel: int | None = None) -> str:
    """A parameter's values in a claim's words: "20..50" for the sizes, else "5, 15, 20"."""
    found = values(figure, name, panel)
    if name == "N" and len(found) > 2:
        return f"{min(found)}..{max(found)}"
    return ", ".join(f"{v:g}" for v in (sorted(found) if name == "rho" else found))


def present(
    runs: pd.DataFrame, labels: Sequence[dict[str, Any]], at_least: int = 1
) -> list[tuple[dict[str, Any], pd.DataFrame]]:
    """The curves of ``labels`` that ``runs`` has, each with its label.

    Raises:
        MissingRuns: if fewer than ``at_least`` of them are there.
    """
    out = []
    for label in labels:
        try:
            out.append((label, curve(runs, **label)))
        except MissingRuns:
            continue
    if len(out) < at_least:
        raise MissingRuns(f"{len(out)} of the {len(labels)} curves present (need {at_least})")
    return out


def curve_name(label: Mapping[str, Any]) -> str:
    """A curve's name in a figure's points: its label, e.g. ``N=20, k=10``."""
    return ", ".join(f"{k}={v}" for k, v in label.items())


@functools.cache
def _curve_names(figure: str, panel: int) -> tuple[str, ...]:
    # In the order of grid(): the names of curve_points' labels (without the panel's fixed).
    return tuple(curve_name(label) for label, _ in FIGURES[figure].panels[panel].curve_points())


def published_runs(figures: Sequence[str], base: Params | None = None) -> pd.DataFrame:
    """The published files the figures plot (the catalogue's ``published``), as runs."""
    files = [f for name in figures for f in FIGURES[name].published]
    if not files:
        return pd.DataFrame(columns=[*FIELDS, *RUN_METRICS, "rho"])
    return pub.as_runs(files, base)
