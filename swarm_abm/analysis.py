"""Each figure's numbers, computed once from a sweep's table: what is drawn and reported.

[`analyse`][] turns a figure of [`swarm_abm.paper.FIGURES`][] and the sweep's tidy table into
one result: [`Curves`][] for a figure of curves (its points, each panel's phase boundaries,
crossover and optima, the published curves drawn beside ours),
[`Landscape`][] for a k-rho map ([`swarm_abm.landscape.analyse`][] and the adapting
strategies against its ridge), [`Drops`][] for the density drops
([`swarm_abm.drops`][]). [`swarm_abm.figures`][] draws a result and
[`swarm_abm.report`][] writes it; neither computes. Nothing here needs matplotlib.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from . import drops, landscape, phases, published
from . import table as tables
from .metrics import RUN_METRICS
from .paper import FIGURES, LANDSCAPE_ADAPTING, LEGACY_PUBLISHED, Figure, Panel
from .params import Params, preset_name

TOLERANCE = {"xi": 0.03, "theta": 0.04}
"""The bar for a reproduced curve: mean absolute difference at most this."""

LABELS = {
    "rho": r"swarm density $\rho$",
    "xi": r"tracking performance $\Xi$",
    "theta": r"exploration ratio $\Theta$",
    "delta_rho": r"density difference $\Delta\rho$",
    "rho_local": r"local density $\rho_L$",
    "k": "connectivity $k$",
    "k_over_N": "$k/N$",
}
"""What a panel plots along each axis: its name, then its symbol (matplotlib's mathtext)."""

COMPARED_COLUMNS = ("N", "k", "strategy", "rho", "metric", "value")
"""The columns of a file of curves to compare ours with (``--compare FILE``)."""

SHIPPED_CURVES = "published"
"""``--compare published``: the four N = 50 curves first compared with
([`swarm_abm.paper.LEGACY_PUBLISHED`][], read from [`swarm_abm.published.DATA`][])."""

DROP_TITLES = {
    "loss": "(a) N = 40 loses half its trackers",
    "widening": "(b) the arena of N = 50 widens by sqrt 2",
}
"""Each density drop's panel title, in the figure and the report."""


def load_compared(path: str | Path) -> pd.DataFrame:
    """Curves to compare ours with: a tidy CSV with columns N, k, strategy, rho, metric, value.

    Args:
        path: a file, or [`SHIPPED_CURVES`][] (``published``).

    Raises:
        ValueError: if the file cannot be read or lacks a column.
    """
    shipped = str(path) == SHIPPED_CURVES
    try:
        if shipped:
            frame = published.load()
            frame = frame[frame["file"].isin(LEGACY_PUBLISHED)]
        else:
            frame = pd.read_csv(path)
    except (OSError, ValueError) as error:
        raise ValueError(f"compare: cannot read {path}: {error}") from error
    missing = [c for c in COMPARED_COLUMNS if c not in frame.columns]
    if missing:
        raise ValueError(f"compare: {path} lacks the columns {', '.join(missing)}")
    # Files naming the same curve are averaged: swarm_abm/data/README.md says they differ a little.
    frame = frame.groupby(["N", "k", "strategy", "metric", "rho"], as_index=False)["value"].mean()
    # A figure that has its own published files draws those instead of the shipped set; a
    # file the user names is drawn in every figure.
    frame.attrs["shipped"] = shipped
    return frame


@dataclass(frozen=True)
class Result:
    """What every figure's result has: the figure and the scale it was analysed at.

    Attributes:
        name: the figure's key in [`swarm_abm.paper.FIGURES`][].
        figure: the figure.
        base: the parameters the figure does not set.
        quick: whether the sweep was the reduced one.
        steps: T of the sweep as asked (None: the scale's).
    """

    name: str
    figure: Figure
    base: Params
    quick: bool
    steps: int | None

    @property
    def title(self) -> str:
        """The figure's title with the preset of its runs."""
        return f"{self.figure.title} (preset {preset_name(self.base)})"

    @property
    def comparisons(self) -> pd.DataFrame:
        """One row per curve and metric compared with ``--compare``'s curves (none here)."""
        return pd.DataFrame()


@dataclass(frozen=True)
class CurvesPanel:
    """One panel of a figure of curves: its points and the numbers of its marks.

    Attributes:
        index: its place in the figure (0 is panel a).
        panel: the catalogue's panel.
        points: one row per point of each curve that has runs ([`panel_points`][]).
        published: per curve, the authors' curve of the same N, k or rho, strategy and
            n_local (columns ``x``, ``y``), drawn dashed.
        compared: per curve, the curve of ``--compare`` of the panel's metric (columns
            ``x``, the density, and ``y``), drawn dashed.
        boundaries: along rho, each curve's phase boundaries
            ([`swarm_abm.phases.curve_boundaries`][]).
        crossover: the crossover region in rho ([`swarm_abm.phases.crossover_region`][]).
        k_star: k* along the densities ([`swarm_abm.phases.k_star_segments`][]).
        optimum_by: what the optima are per (``N`` along k, else ``curve``).
        optima: k*, Xi*, Theta* per ``optimum_by`` ([`swarm_abm.phases.optimal_k`][]).
    """

    index: int
    panel: Panel
    points: pd.DataFrame
    published: dict[str, pd.DataFrame]
    compared: dict[str, pd.DataFrame]
    boundaries: pd.DataFrame | None = None
    crossover: tuple[float, float] | None = None
    k_star: pd.DataFrame | None = None
    optimum_by: str = "curve"
    optima: pd.DataFrame | None = None

    @property
    def letter(self) -> str:
        """The panel's letter: ``(a)``, ``(b)``, ``(c)``."""
        return f"({'abc'[self.index]})"

    @property
    def tag(self) -> str:
        """How the report names the panel, e.g. ``(a) tracking performance vs rho``."""
        return f"{self.letter} {LABELS[self.panel.y].split('$')[0].strip()} vs {self.panel.x}"

    @property
    def curves(self) -> list[str]:
        """Its curves' names, in the catalogue's order."""
        return list(dict.fromkeys(self.points["curve"]))

    def curve(self, name: str) -> pd.DataFrame:
        """One curve's points, along x."""
        return self.points[self.points["curve"] == name].sort_values("x")


@dataclass(frozen=True)
class Curves(Result):
    """A figure of curves: each panel's points and marks, and the curves compared.

    Attributes:
        panels: one [`CurvesPanel`][] per panel.
        compared_rows: one row per curve and metric compared with ``--compare``'s curves.
    """

    panels: tuple[CurvesPanel, ...] = ()
    compared_rows: tuple[dict[str, Any], ...] = ()

    @property
    def points(self) -> pd.DataFrame:
        """Every panel's points: the figure's CSV."""
        return pd.concat([p.points for p in self.panels], ignore_index=True)

    @property
    def comparisons(self) -> pd.DataFrame:
        """One row per curve and metric compared with ``--compare``'s curves."""
        return pd.DataFrame(list(self.compared_rows))


@dataclass(frozen=True)
class Landscape(Result):
    """A k-rho map: its analysis and the strategies that adapt k against its ridge.

    Attributes:
        runs: the map's runs (the preset's strategy; none: nothing to analyse).
        found: [`swarm_abm.landscape.analyse`][] of them and of the strategies that adapt
            k (None without runs).
        fitted: the ridge's densities a law is fitted on
            ([`swarm_abm.landscape.law_points`][]).
    """

    runs: pd.DataFrame = dataclasses.field(default_factory=pd.DataFrame)
    found: landscape.Analysis | None = None
    fitted: pd.DataFrame = dataclasses.field(default_factory=pd.DataFrame)

    @property
    def points(self) -> pd.DataFrame:
        """The map (the figure's CSV)."""
        if self.found is None:
            return pd.DataFrame(columns=landscape.COLUMNS)
        return self.found.points

    @property
    def ridge_in_transition(self) -> pd.DataFrame:
        """The ridge at the transition densities (where the adapting strategies are judged)."""
        ridge = self.found.ridge
        return ridge[landscape.in_transition(ridge)]


@dataclass(frozen=True)
class Drops(Result):
    """The density drops: each drop against the map's ridge, and the recovery.

    Attributes:
        runs: the study's runs ([`swarm_abm.drops.study_runs`][]).
        against: per drop, density and strategy, Xi after the drop against the ridge's Xi*
            ([`swarm_abm.drops.against_ridge`][]).
        strategies: the strategies compared, in the order drawn.
        summary: per drop and strategy ([`swarm_abm.drops.summary`][]).
        recoveries: the running Xi around the drop ([`swarm_abm.drops.recovery`][]).
    """

    runs: pd.DataFrame = dataclasses.field(default_factory=pd.DataFrame)
    against: pd.DataFrame = dataclasses.field(default_factory=pd.DataFrame)
    strategies: tuple[str, ...] = ()
    summary: pd.DataFrame = dataclasses.field(default_factory=pd.DataFrame)
    recoveries: tuple[drops.Recovery, ...] = ()

    @property
    def points(self) -> pd.DataFrame:
        """The table of the drops (the figure's CSV)."""
        return self.against

    @property
    def present(self) -> list[str]:
        """The strategies that have runs, in the order drawn."""
        return [s for s in self.strategies if s in set(self.against["compared"])]


def analyse(
    name: str,
    table: pd.DataFrame,
    compared: pd.DataFrame | None = None,
    quick: bool = False,
    base: Params | None = None,
    steps: int | None = None,
) -> Result:
    """Figure ``name``'s numbers from a sweep's table, once.

    Args:
        name: a key of [`swarm_abm.paper.FIGURES`][].
        table: the sweep's tidy table (rows of runs this figure does not use are ignored).
        compared: curves to compare ours with (see [`load_compared`][]).
        quick: the figure's reduced grid (as the sweep was run).
        base: the parameters the figure does not set (default: the figure's preset).
        steps: T of the sweep (default: the scale's), which places a failure.

    Returns:
        [`Landscape`][] for a figure whose panels mark ``landscape``, [`Drops`][] for one
        that marks ``drops``, else [`Curves`][].
    """
    figure = FIGURES[name]
    base = base or Params.preset(figure.preset)
    marks = {mark for panel in figure.panels for mark in panel.marks}
    if "landscape" in marks:
        return _landscape(name, figure, table, quick, base, steps)
    if "drops" in marks:
        return _drops(name, figure, table, quick, base, steps)
    return _curves(name, figure, table, compared, quick, base, steps)


# -- a figure of curves --------------------------------------------------------------------


def _published_setup(p: Params) -> bool:
    """Whether published curves can be of ``p``: one of the presets but N, k, L, strategy."""
    return preset_name(p, own=("N", "k", "L", "strategy")) != "custom"


def panel_points(
    name: str,
    index: int,
    panel: Panel,
    table: pd.DataFrame,
    quick: bool,
    base: Params | None,
    steps: int | None = None,
) -> pd.DataFrame:
    """The points a panel plots: one row per point of each curve that has runs."""
    by_point = phases.runs_by_point(table)
    rows = []
    metrics = list(RUN_METRICS)
    for label, points in panel.curve_points(quick, base, steps):
        curve = tables.curve_name(label)
        for p in points:
            runs = by_point.get(phases.point_key(p))
            if runs is None:
                continue
            means = runs[metrics].mean()
            x = {"rho": p.rho, "k": p.k, "k_over_N": p.k / p.N}.get(panel.x)
            rows.append(
                {
                    "figure": name,
                    "panel": index,
                    "curve": curve,
                    **{f: getattr(p, f) for f in ("N", "k", "L", "strategy", "n_local", "memory")},
                    "rho": p.rho,
                    "published_setup": _published_setup(p),
                    **{m: means[m] for m in metrics},
                    "x_name": panel.x,
                    "x": means["theta"] if x is None else x,
                    "y_name": panel.y,
                    "y": means[panel.y],
                    "y_sem": runs[panel.y].sem() if len(runs) > 1 else math.nan,
                    "n": len(runs),
                }
            )
    return pd.DataFrame(rows)


def labelled_panel(name: str, index: int, runs: pd.DataFrame) -> CurvesPanel:
    """A panel's curves read by label from any table of runs, with the figure's marks.

    The published files are not on our grid of points: each curve of the panel is the one
    [`swarm_abm.table.curve`][] reads for its label (along k: at the density nearest the
    label's, over the panel's k), and its marks are computed as the figure's are.

    Args:
        name: a key of [`swarm_abm.paper.FIGURES`][].
        index: the panel's place in the figure.
        runs: a table of runs (the published files as runs, [`swarm_abm.table.published_runs`][]).
    """
    panel = FIGURES[name].panels[index]
    frames = []
    for label, (own, _) in zip(tables.grid(name, index), panel.curve_points(), strict=True):
        try:
            c = tables.curve(runs, **label)
        except tables.MissingRuns:
            continue
        if "k" in panel.along:
            c = c[c["k"].isin(panel.along["k"])]
        c = c.assign(curve=tables.curve_name(own), **{f: v for f, v in label.items() if f not in c})
        x = c["k"] / label["N"] if panel.x == "k_over_N" else c[panel.x]
        frames.append(c.assign(x=x, y=c[panel.y]))
    points = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    found = CurvesPanel(index, panel, points, {}, {})
    return _marks(found) if frames else found


def _compared_curve(
    compared: pd.DataFrame | None, curve: pd.DataFrame, metric: str
) -> pd.DataFrame | None:
    """The curve of ``compared`` (rho, ``metric``) of one of our density curves, if it has it."""
    if compared is None or curve.empty or not curve["published_setup"].all():
        return None
    first = curve.iloc[0]
    ref = compared[
        (compared["N"] == first["N"])
        & (compared["k"] == first["k"])
        & (compared["strategy"] == first["strategy"])
        & (compared["metric"] == metric)
    ].sort_values("rho")
    return ref.rename(columns={"value": metric})[["rho", metric]] if not ref.empty else None


def _published_curve(panel: Panel, curve: pd.DataFrame, theirs: pd.DataFrame):
    """The published curve of one of ours (same N, k or rho, strategy, n_local): x and y."""
    if theirs.empty or panel.y not in theirs:
        return None
    first = curve.iloc[0]
    which = {"N": int(first["N"]), "strategy": first["strategy"], "n_local": int(first["n_local"])}
    which |= {"k": int(first["k"])} if panel.x == "rho" else {"rho": first["rho"]}
    try:
        ref = tables.curve(theirs, **which).dropna(subset=[panel.y])
    except tables.MissingRuns:  # the authors published no curve of this N, k: none drawn
        return None
    x = ref["k"] / which["N"] if panel.x == "k_over_N" else ref.get(panel.x)
    if x is None or ref.empty:
        return None
    return pd.DataFrame({"x": x, "y": ref[panel.y]})


def _curves(name, figure, table, compared, quick, base, steps) -> Curves:
    theirs = tables.published_runs([name])
    if figure.published and compared is not None and compared.attrs.get("shipped"):
        compared = None  # the figure's own files are drawn instead
    panels, rows = [], []
    for index, panel in enumerate(figure.panels):
        points = panel_points(name, index, panel, table, quick, base, steps)
        if points.empty:
            panels.append(CurvesPanel(index, panel, points, {}, {}))
            continue
        theirs_by, compared_by = {}, {}
        for curve_name in dict.fromkeys(points["curve"]):
            curve = points[points["curve"] == curve_name].sort_values("x")
            ref = _published_curve(panel, curve, theirs)
            if ref is not None:
                theirs_by[curve_name] = ref
            if panel.x != "rho":
                continue
            for metric in sorted({panel.y, *TOLERANCE}):
                ref = _compared_curve(compared, curve, metric)
                if ref is None:
                    continue
                difference = published.compare_curve(curve, ref, "rho", (metric,))
                rows.append(
                    {"figure": name, "curve": f"N={curve['N'].iloc[0]}, k={curve['k'].iloc[0]}"}
                    | {"strategy": curve["strategy"].iloc[0], "metric": metric}
                    | {"mad": difference[f"{metric}_mad"]}
                    | {"points": difference[f"{metric}_points"]}
                    | {"tolerance": TOLERANCE.get(metric, math.nan)}
                )
                if metric == panel.y:
                    compared_by[curve_name] = ref.rename(columns={"rho": "x", metric: "y"})
        panels.append(_marks(CurvesPanel(index, panel, points, theirs_by, compared_by)))
    return Curves(name, figure, base, quick, steps, tuple(panels), tuple(rows))


def _marks(found: CurvesPanel) -> CurvesPanel:
    """The numbers of a panel's marks: phases, crossover, optimum."""
    panel, points = found.panel, found.points
    numbers: dict[str, Any] = {}
    if panel.x == "rho":
        # Every point carries its mean Xi, so a Theta panel is shaded by the same phases.
        numbers["boundaries"] = phases.curve_boundaries(points, ["curve"])
    if "crossover" in panel.marks:
        numbers["crossover"] = phases.crossover_region(points, ["N"])
        numbers["k_star"] = phases.k_star_segments(phases.optimal_k(points, ["N", "rho"]))
    if "optimum" in panel.marks:
        by = "N" if panel.x == "k" else "curve"
        numbers["optimum_by"] = by
        # A published k sweep may lack Xi at some k (its Theta file has them).
        numbers["optima"] = phases.optimal_k(points.dropna(subset=["xi"]), [by])
    return dataclasses.replace(found, **numbers)


# -- the k-rho landscape -------------------------------------------------------------------


def landscape_runs(
    name: str, table: pd.DataFrame, quick: bool, base: Params, steps: int | None = None
) -> pd.DataFrame:
    """The runs of a landscape figure's grid in ``table`` (its N, k, L under ``base``)."""
    wanted = {
        (p.N, p.k, p.L, p.strategy)
        for panel in FIGURES[name].panels
        for _, curve in panel.curve_points(quick, base, steps)
        for p in curve
    }
    runs = tables.runs_of(table, base)
    keys = zip(runs["N"], runs["k"], runs["L"], runs["strategy"], strict=True)
    # A mask, not a list: an empty list would select no column.
    return runs[np.array([key in wanted for key in keys], dtype=bool)]


def _landscape(name, figure, table, quick, base, steps) -> Landscape:
    everything = landscape_runs(name, table, quick, base, steps)
    runs = everything[everything["strategy"] == base.strategy]
    if runs.empty:
        return Landscape(name, figure, base, quick, steps, runs)
    found = landscape.analyse(runs, adapting=everything[phases.adapts_k(everything)])
    fitted = landscape.law_points(found.ridge)
    return Landscape(name, figure, base, quick, steps, runs, found, fitted)


# -- the density drops ---------------------------------------------------------------------


def _drops(name, figure, table, quick, base, steps) -> Drops:
    runs = drops.study_runs(table, name, quick, base, steps)
    if runs.empty:
        return Drops(name, figure, base, quick, steps, runs)
    against = drops.against_ridge(runs)
    strategies = [*drops.FIXED, *LANDSCAPE_ADAPTING]
    strategies += sorted(set(against["compared"]) - set(strategies))
    present = [s for s in strategies if s in set(against["compared"])]
    return Drops(
        name,
        figure,
        base,
        quick,
        steps,
        runs,
        against,
        tuple(strategies),
        drops.summary(against, present),
        tuple(drops.recovery(runs)),
    )
