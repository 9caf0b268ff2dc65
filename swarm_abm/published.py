"""The authors' published curves, read as a sweep's table and compared with ours.

Which file is which curve, and the differences curve by curve.

The data set the paper's authors published with it ships as ``swarm_abm/data/published.csv``
(its README says where it comes from). A *series* is one configuration of their code: the
files that differ only by the metric word (``_score``: Xi, ``_engagement``: Theta,
``_density``: rho_L), e.g. ``50agents_ne_k5_v15_score_e10.csv`` and
``50agents_ne_k5_v15_engagement_e10.csv`` are the series ``50agents_ne_k5_v15_e10``.

[`as_runs`][] turns files into rows shaped like a sweep's runs, so that
[`swarm_abm.claims`][] evaluates the paper's claims on the published data with the code it
uses on ours; [`compare_curve`][] gives the differences of one of our curves from a
published one (over all points and over the transition), [`optimum`][] the best k.
[`DATA`][] is the file and [`load`][] its one reader.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import re
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import pandas as pd

from . import phases
from .metrics import RUN_METRICS
from .params import Params

DATA = Path(__file__).parent / "data" / "published.csv"
"""Every published file the project has: 51 of the authors' files, one row per point."""

METRIC_WORDS = {"score": "xi", "engagement": "theta", "density": "rho_local"}
"""The word in an authors' file name and the metric it holds."""

K_SWEEPS = ("k", "k_nm")
"""The ``sweep`` values of files swept over k at one width (the rest sweep the density)."""


@functools.cache
def load(path: str | Path = DATA) -> pd.DataFrame:
    """The published points and each file's ``series``.

    Columns file, sweep, N, k, strategy, L, rho, metric, value, series. NaN values (two
    trackers on one point at L < 5) are dropped.
    """
    frame = pd.read_csv(path).dropna(subset=["value"])
    frame["series"] = frame["file"].map(series_of)
    return frame


def series_of(file: str) -> str:
    """The series of a file: its name without the metric word and ``.csv``."""
    return re.sub(r"_(score|engagement|density)(?=_|\.csv$)", "", file).removesuffix(".csv")


def n_local_of(sweep: str, default: int) -> int:
    """The number of neighbours rho_L was computed from: N of ``density_e10_localnN``."""
    match = re.search(r"localn(\d+)$", sweep)
    return int(match.group(1)) if match else default


def as_runs(files: Iterable[str], base: Params | None = None, data: pd.DataFrame | None = None):
    """The published points of ``files`` as rows of a sweep's table.

    One row per series and point (its Xi, Theta and rho_L from the series' files, NaN where a
    series has no file of a metric), with every parameter column of ``base`` (default: ``Params()``,
    the ``kfamily`` preset) but N, k, L, n_local and strategy, which come from the files. A figure
    that lists two series of the same curve gets the first one listed.

    Args:
        files: the authors' file names.
        base: the parameters the files do not name.
        data: the published points (default: [`load`][]).
    """
    base = base or Params()
    data = load() if data is None else data
    files = list(dict.fromkeys(files))
    unknown = sorted(set(files) - set(data["file"]))
    if unknown:
        raise ValueError(f"published: no such file {', '.join(unknown)}")
    chosen = data[data["file"].isin(files)].copy()
    chosen["order"] = chosen["file"].map({f: i for i, f in enumerate(files)})
    chosen["n_local"] = [n_local_of(s, base.n_local) for s in chosen["sweep"]]
    point = ["N", "k", "strategy", "n_local", "L"]
    # The first listed series of a point wins (several files can name one curve).
    first = chosen.groupby([*point, "metric"])["order"].transform("min")
    chosen = chosen[chosen["order"] == first]
    wide = chosen.pivot_table(
        index=[*point, "series", "sweep"], columns="metric", values="value", aggfunc="mean"
    ).reset_index()
    rows = []
    params = dataclasses.asdict(base)
    for row in wide.itertuples(index=False):
        values = row._asdict()
        rho = values["N"] / values["L"] ** 2
        rho_local = values.get("rho_local", math.nan)
        rows.append(
            params
            | {name: values[name] for name in point}
            | {"N": int(values["N"]), "k": int(values["k"]), "n_local": int(values["n_local"])}
            | {"rho": rho, "xi": values.get("xi", math.nan)}
            | {"theta": values.get("theta", math.nan), "rho_local": rho_local}
            | {"delta_rho": rho_local - rho, "replicate": 0, "series": values["series"]}
            | {"sweep": values["sweep"]}
        )
    return pd.DataFrame(rows)


def optimum(points: pd.DataFrame) -> tuple[int, float, float]:
    """k*, Xi* and Theta* of one curve along k: [`swarm_abm.phases.optimal_k`][] of it.

    The k of the highest Xi (a tie: the smallest k), its Xi and the Theta there (the
    paper's Sect. 4.2).
    """
    curve = points.dropna(subset=["xi"]).assign(curve=0)
    for metric in RUN_METRICS:  # optimal_k averages them all
        if metric not in curve:
            curve[metric] = math.nan
    best = phases.optimal_k(curve, ["curve"]).iloc[0]
    return int(best["k_star"]), float(best["xi_star"]), float(best["theta_star"])


def compare_curve(
    ours: pd.DataFrame,
    published: pd.DataFrame,
    along: str,
    metrics: tuple[str, ...] = ("xi", "theta"),
) -> dict[str, float]:
    """How far one of our curves lies from a published one: the one comparison of curves.

    Args:
        ours: our curve (replicate means): columns ``along`` and the metrics.
        published: the published curve: the same columns (NaN where a file is missing).
        along: ``rho`` (a density curve: the published curve is interpolated linearly in log
            rho at our densities inside its range) or ``k`` (the k both have).
        metrics: the metrics compared.

    Returns:
        For each metric M: ``M_mad``, the mean absolute difference over the points both
        curves have, ``M_points`` their count, and ``M_mad_transition``, the mean over the
        points where the published Xi is in the transition (``phases.XI_LOW`` <= Xi <
        ``phases.XI_HIGH``); ``points`` and ``transition_points``: the points where the
        published curve has Xi, and those of them in the transition. NaN where there is
        nothing.
    """
    out: dict[str, float] = {}
    ours = ours.sort_values(along)
    published = published.sort_values(along)
    x = ours[along].to_numpy(dtype=float)
    values = {}
    for metric in {"xi", *metrics}:
        ref = published.dropna(subset=[metric]) if metric in published else published.iloc[:0]
        values[metric] = _on(x, ref[along].to_numpy(dtype=float), ref[metric].to_numpy(), along)
    transition = phases.in_transition(values["xi"])
    for metric in metrics:
        mine = ours[metric].to_numpy(dtype=float) if metric in ours else np.full(len(x), np.nan)
        difference = np.abs(mine - values[metric])
        out[f"{metric}_mad"] = _mean(difference)
        out[f"{metric}_points"] = int(np.isfinite(difference).sum())
        out[f"{metric}_mad_transition"] = _mean(difference[transition])
    out["points"] = int(np.isfinite(values["xi"]).sum())
    out["transition_points"] = int(transition.sum())
    return out


def _on(x: np.ndarray, ref_x: np.ndarray, ref_y: np.ndarray, along: str) -> np.ndarray:
    """The published values at our points ``x`` (NaN outside the published ones)."""
    out = np.full(len(x), np.nan)
    if len(ref_x) == 0:
        return out
    if along == "k":
        by_k = dict(zip(ref_x, ref_y, strict=True))
        return np.array([by_k.get(v, np.nan) for v in x])
    log_x, log_ref = np.log(x), np.log(ref_x)
    inside = (log_x >= log_ref.min() - 1e-9) & (log_x <= log_ref.max() + 1e-9)
    out[inside] = np.interp(log_x[inside], log_ref, ref_y)
    return out


def _mean(values: np.ndarray) -> float:
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else math.nan
