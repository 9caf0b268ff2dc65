"""The paper's figures from a sweep's tidy table, and a Markdown reproduction report.

Each figure of [`swarm_abm.paper.FIGURES`][] is written as PNG and SVG with a tidy CSV of
the points it plots (replicate means, their standard error and count), with the authors'
files that the paper plots in it (the catalogue's ``published``) drawn dashed beside ours.
Every number of the report (per-curve differences, k*, the claims' verdicts, adaptive_k's
envelope) is computed in [`swarm_abm.claims`][] and [`swarm_abm.published`][]; this module
draws and writes. Another tidy CSV of curves (``--compare FILE``) can be compared as well.
"""

from __future__ import annotations

import dataclasses
import datetime
import json
import math
import textwrap
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")  # files only: never needs a display

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from . import claims, drops, landscape, phases, published
from .claims import NO_DATA
from .metrics import FAILURE_METRICS, RUN_METRICS
from .paper import (
    ADAPTING_START_K,
    FIGURES,
    LANDSCAPE_ADAPTING,
    LEGACY_PUBLISHED,
    QUICK,
    RECOVERY_DENSITIES,
    Panel,
)
from .params import MODEL_VERSION, Params, preset_name
from .sweep import FIELDS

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
    "rho_after": r"density after the failure $\rho'$",
    "xi_after": r"tracking performance after the failure $\Xi'$",
}


def _tick_label(value: float, _position=None) -> str:
    """A log axis's tick as plain text: 0.02, 5, 300; 1e-04 below a thousandth."""
    if value <= 0:
        return ""
    return f"{value:g}" if 1e-3 <= value < 1e5 else f"{value:.0e}"


def readable_log_axes(fig) -> None:
    """Give every log axis of ``fig`` tick labels that do not overlap.

    Labelled ticks at 1, 2 and 5 times a power of ten over at most a decade and a half, 1
    and 3 over up to three decades, powers of ten beyond; plain numbers (0.02, not
    2x10^-2); minor ticks unlabelled. Called on the figure once its data are drawn (the
    limits decide the ticks).
    """
    for ax in fig.axes:
        for axis, scale, limits in (
            (ax.xaxis, ax.get_xscale(), ax.get_xlim()),
            (ax.yaxis, ax.get_yscale(), ax.get_ylim()),
        ):
            if scale != "log" or not all(v > 0 for v in limits):
                continue
            decades = abs(math.log10(limits[1] / limits[0]))
            subs = (1.0, 2.0, 5.0) if decades <= 1.5 else (1.0, 3.0) if decades <= 3 else (1.0,)
            axis.set_major_locator(matplotlib.ticker.LogLocator(10, subs=subs, numticks=15))
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(_tick_label))
            axis.set_minor_locator(matplotlib.ticker.LogLocator(10, subs="auto", numticks=15))
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


COMPARED_COLUMNS = ("N", "k", "strategy", "rho", "metric", "value")
"""The columns of a file of curves to compare ours with (``--compare FILE``)."""

LAW_COMMAND = (
    "python batch/phase_sweep.py --figure landscape --out docs/landscape --draw-only --ship-law"
)
"""The command that writes the law shipped in ``swarm_abm/data`` (its provenance)."""

SHIPPED_CURVES = "published"
"""``--compare published``: the four N = 50 curves first compared with
([`swarm_abm.paper.LEGACY_PUBLISHED`][], read from [`swarm_abm.published.DATA`][])."""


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
    groups = table.groupby(list(FIELDS), sort=False, dropna=False)
    by_point = {_point(key): rows for key, rows in groups}
    rows = []
    metrics = [*RUN_METRICS, *(FAILURE_METRICS if panel.fail_at is not None else ())]
    for label, points in panel.curve_points(quick, base, steps):
        curve = ", ".join(f"{k}={v}" for k, v in label.items())
        for p in points:
            runs = by_point.get(_point(dataclasses.asdict(p).values()))
            if runs is None:
                continue
            means = runs[metrics].mean()
            x = {"rho": p.rho, "k": p.k, "k_over_N": p.k / p.N, "rho_after": p.rho_after}
            x = x.get(panel.x)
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


def _point(values: Iterable[Any]) -> tuple:
    """A point's parameter values as a dict key: a missing value (no failure) as None."""
    return tuple(None if isinstance(v, float) and math.isnan(v) else v for v in values)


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


def draw(
    name: str,
    table: pd.DataFrame,
    out: str | Path,
    compared: pd.DataFrame | None = None,
    quick: bool = False,
    base: Params | None = None,
    steps: int | None = None,
) -> dict[str, Any]:
    """Draw figure ``name`` from a sweep's table; write ``out/NAME.png``, ``.svg``, ``.csv``.

    Args:
        name: a key of [`swarm_abm.paper.FIGURES`][].
        table: the sweep's tidy table (rows of runs this figure does not use are ignored).
        out: the output folder.
        compared: curves to compare ours with (see [`load_compared`][]), drawn dashed.
        quick: the figure's reduced grid (as the sweep was run).
        base: the parameters the figure does not set (default: the figure's preset).
        steps: T of the sweep (default: the scale's), which places a failure.

    Returns:
        ``points`` (the CSV's table), ``analysis`` (Markdown lines for the report) and
        ``comparisons`` (one row per curve and metric compared with ``compared``).
    """
    figure = FIGURES[name]
    base = base or Params.preset(figure.preset)
    if any("landscape" in panel.marks for panel in figure.panels):
        return draw_landscape(name, table, out, quick, base, steps)
    if any("drops" in panel.marks for panel in figure.panels):
        return draw_drops(name, table, out, quick, base, steps)
    theirs = claims.published_runs([name])
    if figure.published and compared is not None and compared.attrs.get("shipped"):
        compared = None  # the figure's own files are drawn instead
    out = Path(out)
    n = len(figure.panels)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 3.8), squeeze=False)
    all_points, analysis, comparisons = [], [], []
    for index, (panel, ax) in enumerate(zip(figure.panels, axes[0], strict=True)):
        points = panel_points(name, index, panel, table, quick, base, steps)
        all_points.append(points)
        tag = f"({'abc'[index]}) {LABELS[panel.y].split('$')[0].strip()} vs {panel.x}"
        if points.empty:
            ax.set_title(f"({'abc'[index]}) no runs")
            continue
        curves = list(dict.fromkeys(points["curve"]))
        colours = list(plt.cm.viridis(np.linspace(0.0, 0.85, len(curves))))
        if {"envelope", "failure"} & set(panel.marks):  # the strategy under test stands out
            adapting = set(points.loc[phases.adapts_k(points), "curve"])
            colours = [
                "tab:red" if name in adapting else colour
                for colour, name in zip(colours, curves, strict=True)
            ]
        labelled_published = False
        for colour, curve_name in zip(colours, curves, strict=True):
            curve = points[points["curve"] == curve_name].sort_values("x")
            ax.plot(curve["x"], curve["y"], "o-", ms=2.5, lw=1.2, color=colour, label=curve_name)
            if curve["y_sem"].notna().any():
                ax.fill_between(
                    curve["x"],
                    curve["y"] - curve["y_sem"],
                    curve["y"] + curve["y_sem"],
                    color=colour,
                    alpha=0.2,
                    lw=0,
                )
            labelled_published |= _draw_published(
                ax, panel, curve, theirs, colour, not labelled_published
            )
            if panel.x != "rho":
                continue
            for metric in sorted({panel.y, *TOLERANCE}):
                ref = _compared_curve(compared, curve, metric)
                if ref is None:
                    continue
                difference = published.compare_curve(curve, ref, "rho", (metric,))
                comparisons.append(
                    {"figure": name, "curve": f"N={curve['N'].iloc[0]}, k={curve['k'].iloc[0]}"}
                    | {"strategy": curve["strategy"].iloc[0], "metric": metric}
                    | {"mad": difference[f"{metric}_mad"]}
                    | {"points": difference[f"{metric}_points"]}
                    | {"tolerance": TOLERANCE.get(metric, math.nan)}
                )
                if metric == panel.y:
                    ax.plot(
                        ref["rho"],
                        ref[metric],
                        "--",
                        lw=1.0,
                        color=colour,
                        label=None if labelled_published else "published (dashed)",
                    )
                    labelled_published = True
        analysis += _marks(ax, panel, points, table, tag)
        if panel.x in ("rho", "rho_after"):
            ax.set_xscale("log")
        if panel.y == "rho_local":
            ax.set_yscale("log")
        ax.set_xlabel(LABELS.get(panel.x, LABELS["theta"]))
        ax.set_ylabel(LABELS[panel.y])
        ax.set_title(f"({'abc'[index]}) " + ", ".join(f"{k}={v}" for k, v in panel.fixed.items()))
        ax.legend(fontsize=7)
    lines = [f"{figure.title} (preset {preset_name(base)})"]
    if quick:  # a reduced figure says so on the image, not only in the report
        lines.append(
            f"REDUCED SWEEP (--quick): T = {steps or QUICK['steps']:,}, {QUICK['seeds']} seed, "
            f"{QUICK['widths']} densities; not the paper's scale"
        )
    width = 62 * n  # characters that fit over n panels at this size
    fig.suptitle("\n".join(textwrap.fill(line, width) for line in lines), fontsize=9)
    readable_log_axes(fig)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    for suffix in ("png", "svg"):
        fig.savefig(out / f"{name}.{suffix}", dpi=130)
    plt.close(fig)
    points = pd.concat(all_points, ignore_index=True)
    points.to_csv(out / f"{name}.csv", index=False)
    return {"points": points, "analysis": analysis, "comparisons": pd.DataFrame(comparisons)}


def _draw_published(ax, panel: Panel, curve: pd.DataFrame, theirs, colour, label: bool) -> bool:
    """Draw dashed the published curve of one of ours (same N, k or rho, strategy, n_local)."""
    if theirs.empty or panel.y not in theirs:
        return False
    first = curve.iloc[0]
    which = {"N": int(first["N"]), "strategy": first["strategy"], "n_local": int(first["n_local"])}
    which |= {"k": int(first["k"])} if panel.x in ("rho", "rho_after") else {"rho": first["rho"]}
    try:
        ref = claims.curve(theirs, **which).dropna(subset=[panel.y])
    except claims.MissingRuns:
        return False
    if panel.x == "k_over_N":
        x = ref["k"] / which["N"]
    else:
        x = ref.get(panel.x)
    if x is None or ref.empty:
        return False
    ax.plot(x, ref[panel.y], "--", lw=1.0, color=colour, label="published" if label else None)
    return True


def _marks(ax, panel: Panel, points: pd.DataFrame, table: pd.DataFrame, tag: str) -> list[str]:
    """Draw a panel's marks (phases, crossover, optimum, diagonal); Markdown lines about them."""
    lines = []
    if panel.x == "rho":
        # Every point carries its mean Xi, so a Theta panel is shaded by the same phases.
        bounds = phases.curve_boundaries(points, ["curve"])
        if panel.y == "xi":
            lines += [
                f"Phase boundaries, {tag} (Xi = {phases.XI_LOW} and Xi = {phases.XI_HIGH}):",
                "",
                "| curve | rho, start of transition | rho, start of high phase |",
                "|---|---|---|",
            ]
            lines += [
                f"| {b.curve} | {b.rho_transition:.4g} | {b.rho_high:.4g} |"
                for b in bounds.itertuples()
            ]
            lines.append("")
        if "phases" in panel.marks:
            low, high = bounds["rho_transition"].min(), bounds["rho_high"].max()
            left, right = points["x"].min(), points["x"].max()
            if math.isfinite(low):
                ax.axvspan(left, low, color="tab:red", alpha=0.08, lw=0, label="low phase")
            if math.isfinite(high):
                ax.axvspan(high, right, color="tab:green", alpha=0.08, lw=0, label="high phase")
    if "crossover" in panel.marks:
        lo, hi = phases.crossover_region(points, ["N"])
        lines.append(f"Crossover region, {tag}: rho = {lo:.4g} .. {hi:.4g}")
        lines.append("")
        if math.isfinite(lo):
            ax.axvspan(lo, hi, color="grey", alpha=0.25, lw=0, label="crossover")
        lines += _k_star_lines(phases.k_star_segments(phases.optimal_k(points, ["N", "rho"])))
    if "optimum" in panel.marks:
        by = ["N"] if panel.x == "k" else ["curve"]
        optima = phases.optimal_k(points, by)
        lines.append(f"Optimal connectivity, {tag}:")
        lines.append("")
        lines.append(f"| {by[0]} | k* | Xi* | Theta* |")
        lines.append("|---|---|---|---|")
        for row in optima.itertuples():
            lines.append(
                f"| {getattr(row, by[0])} | {row.k_star} | {row.xi_star:.3f} | "
                f"{row.theta_star:.3f} |"
            )
            star = points[(points[by[0]] == getattr(row, by[0])) & (points["k"] == row.k_star)]
            if panel.x == "theta":
                ax.axvline(row.theta_star, ls=":", color="k", lw=0.8)
            else:
                ax.plot(star["x"], star["y"], "*", ms=10, color="k")
        lines.append("")
    if "diagonal" in panel.marks:
        rho = np.sort(points["rho"].unique())
        ax.plot(rho, rho, "k--", lw=0.8, label=r"$\rho$")
    if "envelope" in panel.marks:
        lines += _envelope(ax, points, tag)
    if "failure" in panel.marks:
        lines += _failure(ax, points, tag)
    return lines


def _failure(ax, points: pd.DataFrame, tag: str) -> list[str]:
    """Draw the fixed k best before and after a failure ([`phases.failure_recovery`][])."""
    recovery = phases.failure_recovery(points)
    before, after = recovery.before, recovery.after
    ax.plot(before.index, before["y"], "k--", lw=1.2, label="k best before the failure")
    ax.plot(after.index, after["y"], "k:", lw=1.6, label="k best after it")
    return _failure_lines(recovery, points["N"].iloc[0], tag)


def _failure_lines(recovery: phases.Recovery, n: int, tag: str) -> list[str]:
    """Markdown lines on a recovery from a failure."""
    before, after, adaptive, inside = (
        recovery.before,
        recovery.after,
        recovery.adaptive,
        recovery.inside,
    )
    if inside.empty:
        return [f"Failure, {tag}, N = {n}: no transition-phase densities after the failure.", ""]
    gap_after, gap_before = recovery.gap_after, recovery.gap_before
    lines = [
        f"Failure, {tag}: N = {n} loses half its trackers at T / 2; Xi over the second half, at "
        f"the {len(inside)} densities after the failure where the best fixed k is in its "
        f"transition phase (Xi {phases.XI_LOW}..{phases.XI_HIGH}), rho' = "
        f"{inside.min():.4g}..{inside.max():.4g}.",
        "",
        "A fixed k above the N' - 1 trackers that remain runs as N' - 1 after the failure.",
        "",
        "| rho' after | k best before | its Xi' | k best after | its Xi' | adaptive_k Xi' |",
        "|---|---|---|---|---|---|",
    ]
    for x in inside:
        lines.append(
            f"| {x:.4g} | {int(before.loc[x, 'k'])} | {before.loc[x, 'y']:.3f} | "
            f"{int(after.loc[x, 'k'])} | {after.loc[x, 'y']:.3f} | {adaptive[x]:.3f} |"
        )
    lines += [
        "",
        f"- mean Xi' over these densities: adaptive_k {adaptive[inside].mean():.3f}, the k best "
        f"before {before.loc[inside, 'y'].mean():.3f}, the k best after "
        f"{after.loc[inside, 'y'].mean():.3f}",
        f"- adaptive_k's shortfall from the k best after: mean {gap_after.mean():+.3f}, worst "
        f"{gap_after.max():+.3f} (at rho' = {gap_after.idxmax():.4g}); from the k best before: "
        f"mean {gap_before.mean():+.3f} (> 0: adaptive_k is lower)",
        f"- adaptive_k recovers the best fixed k's performance at the new density without being "
        f"told it (mean shortfall at most {recovery.RECOVERED}): "
        f"{'yes' if recovery.recovers else 'no'}",
        "",
    ]
    return lines


def _envelope(ax, points: pd.DataFrame, tag: str) -> list[str]:
    """Draw the best fixed-k curve ([`phases.adaptive_envelope`][]); Markdown lines."""
    envelope = phases.adaptive_envelope(points)
    ax.plot(
        envelope.envelope.index, envelope.envelope.to_numpy(), "k:", lw=1.6, label="best fixed k"
    )
    return _envelope_lines(envelope, points["N"].iloc[0], tag)


def _envelope_lines(envelope: phases.Envelope, n: int, tag: str) -> list[str]:
    """Markdown lines comparing adaptive_k with the best fixed k."""
    if not envelope.compared:
        return [f"adaptive_k, {tag}, N = {n}: no transition-phase densities with both curves.", ""]
    transition, shortfall = envelope.transition, envelope.shortfall
    span = f"rho = {transition.min():.4g}..{transition.max():.4g}"
    return [
        f"adaptive_k against fixed k, {tag}, N = {n}: transition phase of the envelope "
        f"(Xi {phases.XI_LOW}..{phases.XI_HIGH}), {span} ({len(transition)} densities).",
        "",
        f"- shortfall from the best fixed k: mean {shortfall.mean():+.3f}, worst "
        f"{shortfall.max():+.3f} (at rho = {shortfall.idxmax():.4g}); > 0: adaptive_k is lower",
        f"- densities where it is lower by more than 0.02: {envelope.lower_by_more_than(0.02)}, "
        f"by more than 0.04: {envelope.lower_by_more_than(0.04)} (of {len(transition)}); the "
        f"standard error of a point (median over these densities): adaptive_k "
        f"{envelope.median_sem:.3f}",
        f"- mean Xi over the transition: adaptive_k {envelope.adaptive_mean:.3f}; fixed "
        + ", ".join(f"k={k}: {v:.3f}" for k, v in envelope.fixed_means.items()),
        f"- adaptive_k beats every single fixed k on average: {envelope.beats_every_fixed_k}",
        "",
    ]


def _k_star_lines(segments: pd.DataFrame) -> list[str]:
    """k* along the densities ([`phases.k_star_segments`][]): Markdown lines."""
    lines = ["Optimal k* per density (runs of equal k*):", ""]
    lines += ["| rho from | rho to | k* | Xi* | Theta* (mean) |", "|---|---|---|---|---|"]
    lines += [
        f"| {s.rho_from:.4g} | {s.rho_to:.4g} | {s.k_star} | {s.xi_star:.3f} | {s.theta_star:.3f} |"
        for s in segments.itertuples()
    ]
    return [*lines, ""]


def _compared_label(path: str | None) -> str:
    if str(path) == SHIPPED_CURVES:
        return f"the authors' published curves (`--compare {path}`: swarm_abm/data)"
    return str(path)


def write_report(
    out: str | Path,
    results: Mapping[str, Mapping[str, Any]],
    settings: Mapping[str, Any],
    compared_path: str | None = None,
    checked: Sequence[claims.Row] = (),
    compared: pd.DataFrame | None = None,
) -> Path:
    """Write ``out/report.md``: settings, reproduction table, claims, then each figure.

    Args:
        out: the output folder (where the figures are).
        results: figure name -> what [`draw`][] returned.
        settings: what the sweep ran (T, seeds, densities, ...), listed at the top.
        compared_path: the file of curves compared with ours (``--compare``), if any.
        checked: the paper's claims checked on the sweep and on the published data
            ([`claims.check_all`][]); left out when none of them has data.
        compared: every published curve against ours ([`claims.curve_comparisons`][]).

    Returns:
        The report's path.
    """
    # A report of one figure carries its title; of several, the paper's reproduction.
    names = list(results)
    title = FIGURES[names[0]].title if len(names) == 1 else "Phase diagrams: reproduction"
    lines = [f"# {title}: report", ""]
    lines += [f"- {key}: {value}" for key, value in settings.items()]
    lines.append("")
    comparisons = [r["comparisons"] for r in results.values() if not r["comparisons"].empty]
    if comparisons:
        table = pd.concat(comparisons).drop_duplicates(["curve", "strategy", "metric"])
        lines += [
            f"## Reproduction: mean absolute difference from {_compared_label(compared_path)}",
            "",
            "| curve | strategy | metric | mean abs. difference | densities | bar | within |",
            "|---|---|---|---|---|---|---|",
        ]
        for row in table.sort_values(["metric", "curve"]).itertuples():
            bar, within = "-", "-"  # rho_local has no bar
            if math.isfinite(row.tolerance):
                bar, within = f"{row.tolerance:g}", "yes" if row.mad <= row.tolerance else "no"
            lines.append(
                f"| {row.curve} | {row.strategy} | {row.metric} | {row.mad:.4f} | {row.points} "
                f"| {bar} | {within} |"
            )
        lines += ["", "rho_local is a diagnostic, not a target (see swarm_abm/data/README.md).", ""]
    if compared is not None and not compared.empty:
        lines += _comparison_lines(compared)
    if any(NO_DATA not in (c.verdict, c.published_verdict) for c in checked):
        lines += claims.report_lines(checked)
    for name, result in results.items():
        figure = FIGURES[name]
        lines += [f"## {name}: {figure.title}", "", f"![{name}]({name}.png)", ""]
        lines += [f"Preset: `{figure.preset}`. Published (dashed): "]
        files = ", ".join(f"`{f}`" for f in figure.published) or "none shipped"
        lines[-1] += f"{files}" + (f" ({figure.source})." if figure.source else ".")
        lines.append("")
        lines += [f"Points: [{name}.csv]({name}.csv)", "", *result["analysis"]]
    path = Path(out) / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def _comparison_lines(compared: pd.DataFrame) -> list[str]:
    """The report's table of every published curve against ours (numbers from claims)."""

    def f(value: float, digits: int = 3) -> str:
        return (
            "-"
            if not isinstance(value, float | int) or not math.isfinite(value)
            else (f"{value:.{digits}f}" if digits else f"{value:g}")
        )

    lines = [
        "## Every published curve against ours",
        "",
        "Each series of the authors' files that the catalogue names (swarm_abm/data/published.csv)"
        " against our curve of the same N and k (a k sweep: N and rho) under the preset of the "
        "figure that plots it: mean absolute difference in Xi and in Theta over every point "
        "and over the transition (published Xi 0.1..0.95); for the k sweeps, k*, Xi* and "
        "Theta*, ours / published. Computed by `swarm_abm.claims.curve_comparisons`.",
        "",
        "| series | family | figures | preset | curve | Xi MAD | Xi MAD, transition | "
        "Theta MAD | Theta MAD, transition | points (transition) | k* | Xi* | Theta* |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in compared.to_dict("records"):
        star = ["-", "-", "-"]
        if math.isfinite(r.get("k_star_published", math.nan)):
            star = [
                f"{f(r['k_star_ours'], 0)} / {f(r['k_star_published'], 0)}",
                f"{f(r['xi_star_ours'])} / {f(r['xi_star_published'])}",
                f"{f(r['theta_star_ours'])} / {f(r['theta_star_published'])}",
            ]
        counts = "no runs"
        if math.isfinite(r.get("points", math.nan)):
            counts = f"{int(r['points'])} ({int(r['transition_points'])})"
        lines.append(
            f"| `{r['series']}` | {r['sweep']} | {r['figures']} | {r['preset']} | {r['curve']} | "
            f"{f(r.get('xi_mad', math.nan))} | {f(r.get('xi_mad_transition', math.nan))} | "
            f"{f(r.get('theta_mad', math.nan))} | {f(r.get('theta_mad_transition', math.nan))} | "
            f"{counts} | {' | '.join(star)} |"
        )
    return [*lines, ""]


# -- the k-rho landscape ---------------------------------------------------------------------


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
    runs = claims.runs_of(table, base)
    keep = [
        key in wanted for key in zip(runs["N"], runs["k"], runs["L"], runs["strategy"], strict=True)
    ]
    return runs[keep]


def draw_landscape(
    name: str,
    table: pd.DataFrame,
    out: str | Path,
    quick: bool = False,
    base: Params | None = None,
    steps: int | None = None,
) -> dict[str, Any]:
    """Draw the k-rho landscape; write its table, ridge and figures into ``out``.

    Writes ``NAME.csv`` ([`swarm_abm.landscape.points`][]: the columns of
    [`swarm_abm.landscape.COLUMNS`][]), ``NAME_ridge.csv`` ([`ridge`][swarm_abm.landscape.ridge]),
    and as PNG and SVG: ``NAME`` (heatmaps of Xi over log rho and k per N with the ridge),
    ``NAME_ridge`` (k*, Xi*, Theta* against rho with their intervals), ``NAME_loss`` (the
    best single fixed k against the ridge) and ``NAME_law`` (k*/N against rho N with the
    adopted law, its 95 % prediction band and the power law; each form's held-out errors);
    and ``NAME_law.json``, the adopted law's constants with their provenance
    ([`swarm_abm.landscape.law_record`][]: what ``--ship-law`` copies into the package).
    Every number comes from one [`swarm_abm.landscape.analyse`][].

    Returns:
        As [`draw`][]: ``points`` (the map), ``analysis`` and ``comparisons`` (empty).
    """
    base = base or Params.preset(FIGURES[name].preset)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    everything = landscape_runs(name, table, quick, base, steps)
    adapting = everything[landscape.adapts(everything)]
    runs = everything[everything["strategy"] == base.strategy]
    empty = {"points": pd.DataFrame(columns=landscape.COLUMNS), "comparisons": pd.DataFrame()}
    if runs.empty:
        return empty | {"analysis": ["No runs of the landscape are stored.", ""]}
    found = landscape.analyse(runs)  # every number below comes from here
    points, ridge = found.points, found.ridge
    points.to_csv(out / f"{name}.csv", index=False)
    ridge.to_csv(out / f"{name}_ridge.csv", index=False)
    if found.law is not None:
        provenance = {
            "made by": LAW_COMMAND,
            "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d"),
            "model version": MODEL_VERSION,
            "preset": preset_name(base),
            "runs": f"{len(runs)} map runs of {out / 'runs.sqlite'}",
            "fitted on": f"{len(found.law.fit.residuals)} transition densities of "
            f"{out / f'{name}_ridge.csv'} where k* is placed (swarm_abm.landscape.law_points)",
            "adopted": f"{found.law.form.name}: the simplest form that predicts a held-out N "
            "best (swarm_abm.landscape.adopt)",
        }
        record = landscape.law_record(found.law.fit, provenance)
        (out / f"{name}_law.json").write_text(json.dumps(record, indent=1) + "\n")
    title = f"{FIGURES[name].title} (preset {preset_name(base)})"
    if quick:
        title += f"; REDUCED SWEEP (--quick): T = {steps or QUICK['steps']:,}, 1 seed"
    sizes = sorted(points["N"].unique())
    colours = dict(zip(sizes, plt.cm.viridis(np.linspace(0.0, 0.85, len(sizes))), strict=True))
    _heatmaps(points, ridge, sizes, title, out / name)
    _ridge_panels(ridge, sizes, colours, title, out / f"{name}_ridge")
    _loss_panel(found.losses, colours, title, out / f"{name}_loss")
    if found.judged:
        _law_panel(found, colours, title, out / f"{name}_law")
    compared = landscape.against_ridge(adapting, points, ridge)
    if compared:
        _adapting_panels(ridge, compared, title, out / f"{name}_adaptive")
    lines = _landscape_lines(name, found)
    lines += _adapting_lines(name, compared)
    return {"points": points, "analysis": lines, "comparisons": pd.DataFrame()}


def _save(fig, stem: Path) -> None:
    readable_log_axes(fig)
    fig.tight_layout()
    for suffix in ("png", "svg"):
        fig.savefig(stem.with_suffix(f".{suffix}"), dpi=130)
    plt.close(fig)


GRID_COLUMNS = 2
"""Panels a row in a figure of one panel per N: four in a row are too small at a page's width."""


def panel_grid(count: int, width: float, height: float, **options: Any):
    """A figure of ``count`` panels, [`GRID_COLUMNS`][] a row; the axes in reading order.

    Panels past ``count`` in the last row are hidden.
    """
    columns = min(count, GRID_COLUMNS)
    rows = math.ceil(count / columns)
    fig, grid = plt.subplots(
        rows, columns, figsize=(width * columns, height * rows), squeeze=False, **options
    )
    axes = list(grid.ravel())
    for ax in axes[count:]:
        ax.set_visible(False)
    return fig, axes[:count]


def _heatmaps(points: pd.DataFrame, ridge: pd.DataFrame, sizes, title: str, stem: Path) -> None:
    """Xi over (log rho, k) per N; between the k that were run Xi is interpolated along k."""
    fig, axes = panel_grid(len(sizes), 4.6, 3.8, layout="constrained")
    for ax, n in zip(axes, sizes, strict=True):
        part = points[points["N"] == n]
        ks = np.arange(1, n)
        by_width = sorted(part.groupby("L"), key=lambda item: -item[0])  # rho rising
        rho = np.array([width["rho"].iloc[0] for _, width in by_width])
        grid = np.array(
            [np.interp(ks, w.sort_values("k")["k"], w.sort_values("k")["xi"]) for _, w in by_width]
        )
        log_rho = np.log10(rho)
        middles = (log_rho[1:] + log_rho[:-1]) / 2
        edges = np.concatenate(
            [[2 * log_rho[0] - middles[0]], middles, [2 * log_rho[-1] - middles[-1]]]
        )
        mesh = ax.pcolormesh(10**edges, np.arange(0.5, n), grid.T, vmin=0, vmax=1, cmap="viridis")
        star = ridge[ridge["N"] == n]
        ax.errorbar(
            star["rho"],
            star["k_star"],
            yerr=[star["k_star"] - star["k_star_low"], star["k_star_high"] - star["k_star"]],
            fmt="o",
            ms=3,
            color="white",
            mec="k",
            mew=0.5,
            ecolor="white",
            elinewidth=0.8,
            label="ridge k* (95% interval)",
        )
        ax.set_xscale("log")
        ax.set_xlabel(LABELS["rho"])
        ax.set_ylabel(LABELS["k"])
        ax.set_title(f"N = {n}")
        ax.legend(fontsize=7, loc="lower left")
    fig.colorbar(mesh, ax=axes, label=LABELS["xi"], shrink=0.8)
    fig.suptitle(textwrap.fill(title, 62 * min(len(sizes), GRID_COLUMNS)), fontsize=9)
    readable_log_axes(fig)
    for suffix in ("png", "svg"):
        fig.savefig(stem.with_suffix(f".{suffix}"), dpi=130)
    plt.close(fig)


def _ridge_panels(ridge: pd.DataFrame, sizes, colours, title: str, stem: Path) -> None:
    """k*, Xi* and Theta* against rho for each N, each with its bootstrap interval."""
    fig, axes = plt.subplots(1, 3, figsize=(13.8, 3.8))
    names = (("k_star", "$k^*$"), ("xi_star", r"$\Xi^*$"), ("theta_star", r"$\Theta^*$"))
    for ax, (column, label) in zip(axes, names, strict=True):
        for n in sizes:
            part = ridge[ridge["N"] == n]
            ax.errorbar(
                part["rho"],
                part[column],
                yerr=[part[column] - part[f"{column}_low"], part[f"{column}_high"] - part[column]],
                fmt="o-",
                ms=2.5,
                lw=1.0,
                capsize=1.5,
                color=colours[n],
                label=f"N = {n}",
            )
            if column == "k_star":  # the band of near-optimal k (within a standard error)
                ax.fill_between(
                    part["rho"],
                    part["k_band_low"],
                    part["k_band_high"],
                    color=colours[n],
                    alpha=0.12,
                    lw=0,
                )
        ax.set_xscale("log")
        ax.set_xlabel(LABELS["rho"])
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    axes[0].set_title(
        "best k per density (95% seed-bootstrap interval; shaded: k within a s.e.)", fontsize=9
    )
    fig.suptitle(textwrap.fill(title, 186), fontsize=9)
    _save(fig, stem)


def _loss_panel(losses: dict, colours, title: str, stem: Path) -> None:
    """Xi* - Xi(k) of each N's best single fixed k, at every density of its transition."""
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    for n, fixed in sorted(losses.items()):
        ax.plot(
            fixed.loss.index,
            fixed.loss,
            "o-",
            ms=2.5,
            color=colours[n],
            label=f"N = {n}, k = {fixed.k}",
        )
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xscale("log")
    ax.set_xlabel(LABELS["rho"])
    ax.set_ylabel(r"$\Xi^* - \Xi(k_{\mathrm{fixed}})$")
    ax.set_title("What the best single fixed k loses against the ridge", fontsize=9)
    ax.legend(fontsize=7)
    fig.suptitle(textwrap.fill(title, 80), fontsize=8)
    _save(fig, stem)


def _law_panel(found: landscape.Analysis, colours, title: str, stem: Path) -> None:
    """k*/N against rho N for each N with the adopted law and its band; held-out errors."""
    data = landscape.law_points(found.ridge)
    fit = found.law.fit
    power = next(j for j in found.judged if j.form.name == "power").fit
    fig, (ax, held) = plt.subplots(1, 2, figsize=(11.2, 3.9))
    for n, part in data.groupby("N"):
        x = (part["rho"] * n).to_numpy(float)
        ax.plot(x, part["k_star"] / n, "o", ms=3, color=colours[n], label=f"N = {n}")
    x = np.geomspace(*fit.rho_n, 80)
    # A law of k*/N in rho N is one curve for every N; one with its own power of N, one each.
    for n in fit.sizes[-1:] if fit.form.per_n else fit.sizes:
        k, low, high = fit.interval(x / n, np.full_like(x, n))
        colour = "k" if fit.form.per_n else colours[n]
        first = n == (fit.sizes[-1] if fit.form.per_n else fit.sizes[0])
        label = f"adopted: {fit.formula()}" if first else None
        ax.plot(x, k / n, "-", color=colour, lw=1.3, label=label)
        ax.fill_between(x, low / n, high / n, color=colour, alpha=0.08, lw=0)
    k, _, _ = power.interval(x / fit.sizes[-1], np.full_like(x, fit.sizes[-1]))
    ax.plot(x, k / fit.sizes[-1], "k--", lw=0.9, label=f"power law: {power.formula()}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\rho N$")
    ax.set_ylabel("$k^*/N$")
    ax.set_title(f"The law adopted, with its {landscape.LEVEL:.0%} prediction band", fontsize=9)
    ax.legend(fontsize=6.5)
    names = [j.form.name for j in found.judged]
    sizes = sorted(data["N"].unique())
    width = 0.8 / len(sizes)
    for i, n in enumerate(sizes):
        held.bar(
            np.arange(len(names)) + (i - (len(sizes) - 1) / 2) * width,
            [j.rms(n) for j in found.judged],
            width,
            color=colours[n],
            label=f"N = {n} held out",
        )
    held.plot(np.arange(len(names)), [j.rms() for j in found.judged], "kD", ms=4, label="all")
    held.set_xticks(np.arange(len(names)), [textwrap.fill(n, 12) for n in names], fontsize=7)
    held.set_ylabel("held-out RMS error in log $k^*$")
    held.set_title("Leave one N out: fitted on the other N, asked for this one", fontsize=9)
    held.set_ylim(0, 1.4 * max(j.rms(n) for j in found.judged for n in sizes))
    held.legend(fontsize=6.5, ncol=3, loc="upper center")
    fig.suptitle(textwrap.fill(title, 160), fontsize=8)
    _save(fig, stem)


def _interval(row, column: str, digits: int) -> str:
    value, low, high = row[column], row[f"{column}_low"], row[f"{column}_high"]
    return f"{value:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def _landscape_lines(name: str, found: landscape.Analysis) -> list[str]:
    """The report's text on the landscape: counts, the ridge, the loss, the law search."""
    points, ridge, losses, laws = found.points, found.ridge, found.losses, found.laws
    inside = landscape.in_transition(ridge)
    lines = [
        f"Figures: [{name}_ridge.png]({name}_ridge.png), [{name}_loss.png]({name}_loss.png)"
        + (f", [{name}_law.png]({name}_law.png)" if laws else "")
        + f"; the ridge's table: [{name}_ridge.csv]({name}_ridge.csv).",
        "",
        f"![ridge]({name}_ridge.png)",
        "",
        "| N | densities | in the transition (Xi* 0.1..0.95) | k run per density | "
        "replicates per point | k* at an edge of the k run |",
        "|---|---|---|---|---|---|",
    ]
    for n, part in ridge.groupby("N"):
        on = points[points["N"] == n]
        lines.append(
            f"| {n} | {len(part)} | {int(inside[part.index].sum())} | "
            f"{part['n_k'].min()}..{part['n_k'].max()} | {on['n'].min()}..{on['n'].max()} | "
            f"{int(part['edge'].sum())} |"
        )
    lines += [
        "",
        "The ridge, per N and density of the transition: k*, Xi* and Theta* with their 95% "
        f"seed-bootstrap intervals ({landscape.BOOTSTRAP} resamples of each point's seeds). "
        "Xi* is the highest of several noisy means, so it is biased upwards by up to about a "
        f"point's standard error (median over the map: {points['xi_sem'].median():.3f}).",
        "",
        "The band of near-optimal k: every k run whose mean Xi is within one standard error "
        "(of the replicates at k*) of Xi*; where it holds more than one k, k* is a band rather "
        "than a point.",
        "",
        "| N | rho | k* | near-optimal band (k run in it) | Xi* | Theta* |",
        "|---|---|---|---|---|---|",
    ]
    for _, row in ridge[inside].iterrows():
        k = f"{row['k_star']} [{row['k_star_low']:.0f}, {row['k_star_high']:.0f}]"
        band = f"{row['k_band_low']}..{row['k_band_high']} ({row['k_band_count']})"
        lines.append(
            f"| {row['N']} | {row['rho']:.4g} | {k}{' (edge)' if row['edge'] else ''} | {band} | "
            f"{_interval(row, 'xi_star', 3)} | {_interval(row, 'theta_star', 3)} |"
        )
    lines += ["", *_band_lines(ridge[inside], found.gaps)]
    lines += ["", f"![loss]({name}_loss.png)", ""]
    if losses:
        lines += [
            "What a swarm loses by not adapting: the best single fixed k (the highest mean Xi "
            "over the N's transition among the k run at every density of it) against the ridge:",
            "",
            "| N | best fixed k | its mean Xi | ridge's mean Xi* | loss: mean | worst (at rho) |",
            "|---|---|---|---|---|---|",
        ]
        for n, fixed in sorted(losses.items()):
            lines.append(
                f"| {n} | {fixed.k} | {fixed.mean_xi:.3f} | {fixed.ridge_mean_xi:.3f} | "
                f"{fixed.loss.mean():.3f} | {fixed.loss.max():.3f} ({fixed.loss.idxmax():.4g}) |"
            )
        lines.append("")
    if not laws:
        return [*lines, "The law: too few densities with a placed k* to fit one.", ""]
    best = laws[0]
    lines += [
        f"![law]({name}_law.png)",
        "",
        "The law: each candidate log y = a + b log x fitted on the transition densities of "
        "every N at once, where k* is placed (not at an edge of the k run, below N - 1), "
        f"against one fit per N. A candidate collapses the N if the one fit's RMS residual is "
        f"at most {landscape.COLLAPSE} times that of the fits per N and no N's mean residual "
        "exceeds the one fit's RMS. The coverage N pi r^2 / L^2 = pi r^2 rho is rho times a "
        "constant: it collapses exactly as rho does.",
        "",
        "| law (one fit for all N) | RMS residual (log) | one fit per N | mean residual per N "
        "| densities | collapses |",
        "|---|---|---|---|---|---|",
    ]
    for law in laws:
        offsets = ", ".join(f"{n}: {v:+.3f}" for n, v in law.offsets.items())
        lines.append(
            f"| {law.formula()} | {law.rms:.3f} | {law.rms_per_n:.3f} | {offsets} | "
            f"{law.count} | {'yes' if law.collapses else 'no'} |"
        )
    a, b, c, rms = found.free
    lines += [
        "",
        f"Fitted freely, log k* = a + b log rho + c log N: k* = {math.exp(a):.3g} rho^{b:+.3f} "
        f"N^{c:+.3f} (RMS {rms:.3f}); c = 0 is the law in rho, c = 1 that of k*/N, c = b that "
        "in rho N.",
    ]
    collapsing = [law for law in laws if law.collapses]
    lines += [
        "",
        f"Of these, {collapsing[0].formula()} collapses the {len(collapsing[0].offsets)} N (RMS "
        f"residual {collapsing[0].rms:.3f} in log k*, a factor {math.exp(collapsing[0].rms):.2f})."
        if collapsing
        else "None of these collapses the N: k* depends on N in a way none of "
        f"these laws takes out (the best, {best.formula()}, leaves RMS {best.rms:.3f} against "
        f"{best.rms_per_n:.3f} for one fit per N).",
        "",
    ]
    return [*lines, *_judged_lines(found)]


def _judged_lines(found: landscape.Analysis) -> list[str]:
    """The report's table of the law's forms, each judged on the N it was not fitted on."""
    if not found.judged:
        return ["The law's forms: fewer than three N, none can be judged on a held-out N.", ""]
    sizes = sorted(found.judged[0].held_out.index.get_level_values("N").unique())
    ranges = list(found.judged[0].by_range())
    adopted = found.law
    mse, se = min((j.mse for j in found.judged), key=lambda m: m[0])
    lines = [
        "### The law that predicts: each form fitted on three N, asked for the fourth",
        "",
        "Each form of `swarm_abm.landscape.FORMS` is fitted (least squares in log k*) on the "
        "densities of three N and predicts those of the fourth (leave one N out); the error "
        "is log k* minus the prediction. The interval of a prediction is its "
        f"{landscape.LEVEL:.0%} prediction interval (t times the square root of the ridge's "
        "residual variance plus the fit's variance at that point); its coverage is the share of "
        "held-out k* inside the interval of the fit that did not see them. Adopted: the "
        "simplest form (fewest constants) whose held-out mean squared error is within one "
        f"standard error of the lowest (here {mse:.4f} + {se:.4f}).",
        "",
        "| form | constants | fitted on every N | RMS (fitted) | held-out RMS: "
        + ", ".join(f"N = {n}" for n in sizes)
        + " | held-out RMS, all | median abs. error (all) | held-out MSE | 95% interval "
        "coverage | adopted |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for j in found.judged:
        per_n = " / ".join(f"{j.rms(n):.3f}" for n in sizes)
        lines.append(
            f"| {j.form.name} | {j.form.parameters} | {j.fit.formula()} | {j.fit.rms:.3f} | "
            f"{per_n} | {j.rms():.3f} | {j.median():.3f} ({math.expm1(j.median()):.0%}) | "
            f"{j.mse[0]:.4f} +- {j.mse[1]:.4f} | {j.coverage():.0%} | "
            f"{'**yes**' if j is adopted else 'no'} |"
        )
    lines += [
        "",
        "Residuals of each form fitted on every N, by N and by range of rho N (mean, log k*):",
        "",
        "| form | "
        + " | ".join(f"N = {n}" for n in sizes)
        + " | "
        + " | ".join(f"rho N {r}" for r in ranges)
        + " |",
        "|---|" + "---|" * (len(sizes) + len(ranges)),
    ]
    for j in found.judged:
        offsets, by_range = j.offsets(), j.by_range()
        lines.append(
            f"| {j.form.name} | "
            + " | ".join(f"{offsets[n]:+.3f}" for n in sizes)
            + " | "
            + " | ".join(f"{by_range[r]:+.3f}" for r in ranges)
            + " |"
        )
    fit = adopted.fit
    lines += [
        "",
        f"The law adopted: **{fit.formula()}** ({adopted.form.name}; fitted on "
        f"{len(fit.residuals)} densities of N = {', '.join(map(str, fit.sizes))}, rho N "
        f"{fit.rho_n[0]:.3g}..{fit.rho_n[1]:.3g}; residual s = {fit.s:.3f} in log k* on "
        f"{fit.dof} degrees of freedom). Held out, it predicts N = "
        + ", ".join(f"{n} with RMS {adopted.rms(n):.3f}" for n in sizes)
        + f" (all: {adopted.rms():.3f}, median error {math.expm1(adopted.median()):.0%}); "
        f"{adopted.coverage():.0%} of the held-out k* lie in their {landscape.LEVEL:.0%} "
        "interval. Its constants are shipped in swarm_abm/data/landscape_law.json "
        "(`swarm_abm.landscape.best_k`). What leave one N out does not show: N beyond 20..50 "
        "(N = 20 and 50 held out are the only extrapolations it tests, by a factor 1.5 and "
        "1.25 in N), other presets, and the high and low phases, where k* is not defined.",
        "",
    ]
    return lines


def _band_lines(ridge: pd.DataFrame, gaps: pd.DataFrame) -> list[str]:
    """The report's lines on where k* is a band, and the runs that would place the ridge."""
    lines = [
        "Where k* is a band rather than a point (transition densities whose band of "
        "near-optimal k holds more than one k run):",
        "",
        "| N | densities | k* a band | widest band (k) | bootstrap interval of k* wider than a "
        "third of N |",
        "|---|---|---|---|---|",
    ]
    for n, part in ridge.groupby("N"):
        width = part["k_band_high"] - part["k_band_low"]
        wide = part["k_star_high"] - part["k_star_low"] > landscape.WIDE * n
        lines.append(
            f"| {n} | {len(part)} | {int((part['k_band_count'] > 1).sum())} | "
            f"{int(width.max())} | {int(wide.sum())} |"
        )
    near, seeds = gaps[gaps["why"] == "near"], gaps[gaps["why"] == "seeds"]
    total = int(gaps["runs"].sum())
    lines += [
        "",
        f"Runs that would place the ridge (not run yet): every k within {landscape.NEAR} of "
        f"k* at every transition density with {landscape.SEEDS} seeds ({len(near)} points, "
        f"{int(near['runs'].sum())} runs), and {landscape.SEEDS} more seeds of each k of the "
        f"band where the bootstrap interval of k* is wider than a third of N "
        f"({len(seeds)} points, {int(seeds['runs'].sum())} runs): {total} runs, about "
        f"{total * landscape.RUN_SECONDS / 3600:.1f} h of CPU ({landscape.RUN_SECONDS:.2f} s a "
        "run at T = 100,000, measured on the map's last resume) or "
        f"{total * landscape.RUN_SECONDS / 3600 / 2:.1f} h on 2 cores. Per N and density:",
        "",
        "| N | rho | k within 2 of k* not run | k given more seeds |",
        "|---|---|---|---|",
    ]
    for (n, rho), part in gaps.groupby(["N", "rho"]):
        missing = part.loc[part["why"] == "near", "k"].astype(int).tolist()
        more = part.loc[part["why"] == "seeds", "k"].astype(int).tolist()
        lines.append(
            f"| {n} | {rho:.4g} | {', '.join(map(str, missing)) or '-'} | "
            f"{', '.join(map(str, more)) or '-'} |"
        )
    return [*lines, ""]


def _adapting_panels(ridge: pd.DataFrame, compared, title: str, stem: Path) -> None:
    """Per N: the ridge's Xi*, the best single fixed k and each adapting strategy."""
    sizes = sorted({c.N for c in compared})
    fig, axes = panel_grid(len(sizes), 4.6, 3.6)
    for ax, n in zip(axes, sizes, strict=True):
        star = ridge[(ridge["N"] == n) & landscape.in_transition(ridge)]
        ax.plot(star["rho"], star["xi_star"], "k-", lw=1.4, label="ridge Xi* (every k)")
        mine = [c for c in compared if c.N == n]
        for c, colour in zip(
            mine, ("tab:red", "tab:blue", "tab:green", "tab:purple"), strict=False
        ):
            ax.plot(c.xi.index, c.xi, "o-", ms=2.5, color=colour, label=c.strategy)
        fixed = next((c for c in mine if c.fixed is not None), None)
        if fixed is not None:  # the same fixed k for every strategy of this N
            ax.plot(
                fixed.fixed_xi.index,
                fixed.fixed_xi,
                "k:",
                lw=1.2,
                label=f"fixed k = {fixed.fixed.k}",
            )
        ax.set_xscale("log")
        ax.set_xlabel(LABELS["rho"])
        ax.set_ylabel(LABELS["xi"])
        ax.set_title(f"N = {n}")
        ax.legend(fontsize=7)
    fig.suptitle(textwrap.fill(title, 62 * min(len(sizes), GRID_COLUMNS)), fontsize=9)
    _save(fig, stem)


def _adapting_lines(name: str, compared) -> list[str]:
    """The report's table of each adapting strategy against the ridge."""
    if not compared:
        return ["No strategy that adapts k has runs on the landscape's densities.", ""]
    lines = [
        f"![adaptive]({name}_adaptive.png)",
        "",
        "Strategies that adapt k against the ridge (the best of every k run at each density), "
        "at the transition densities they ran at; the bar: within "
        f"{landscape.BAR[50]} of the ridge at every density for N = 50, "
        f"{landscape.BAR[20]} for the others:",
        "",
        "| strategy | N | densities | mean Xi | ridge's mean Xi* | shortfall: mean | worst (at "
        "rho) | within the bar | best fixed k: its mean Xi there |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for c in sorted(compared, key=lambda c: (c.strategy, -c.N)):
        fixed = f"k = {c.fixed.k}: {c.fixed_xi.mean():.3f}" if c.fixed else "-"
        lines.append(
            f"| {c.strategy} | {c.N} | {len(c.xi)} | {c.xi.mean():.3f} | "
            f"{(c.xi + c.shortfall).mean():.3f} | {c.shortfall.mean():+.3f} | "
            f"{c.shortfall.max():+.3f} ({c.shortfall.idxmax():.4g}) | "
            f"{'yes' if c.within_bar else 'no'} | {fixed} |"
        )
    return [*lines, ""]


# -- the density drops ---------------------------------------------------------------------

_DROP_TITLES = {
    "loss": "(a) N = 40 loses half its trackers",
    "widening": "(b) the arena of N = 50 widens by sqrt 2",
}


def draw_drops(
    name: str,
    table: pd.DataFrame,
    out: str | Path,
    quick: bool = False,
    base: Params | None = None,
    steps: int | None = None,
) -> dict[str, Any]:
    """Draw the density-drops study; write its table, figures and recovery into ``out``.

    Writes ``NAME.csv`` ([`swarm_abm.drops.against_ridge`][]), as PNG and SVG ``NAME``
    (Xi after the drop against the density after it, per drop, with the ridge's Xi*) and
    ``NAME_recovery`` (the running Xi of the runs of a few densities, also stored read in
    windows: [`swarm_abm.drops.recovery`][]). It runs nothing. Every number comes from
    [`swarm_abm.drops`][].

    Returns:
        As [`draw`][]: ``points`` (the table), ``analysis`` and ``comparisons`` (empty).
    """
    base = base or Params.preset(FIGURES[name].preset)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    runs = drops.study_runs(table, name, quick, base, steps)
    if runs.empty:
        empty = {"points": pd.DataFrame(), "comparisons": pd.DataFrame()}
        return empty | {"analysis": ["No runs of the drops study are stored.", ""]}
    compared = drops.against_ridge(runs)
    compared.to_csv(out / f"{name}.csv", index=False)
    strategies = [*drops.FIXED, *LANDSCAPE_ADAPTING]
    strategies += sorted(set(compared["compared"]) - set(strategies))
    title = f"{FIGURES[name].title} (preset {preset_name(base)})"
    if quick:
        title += f"; REDUCED SWEEP (--quick): T = {steps or QUICK['steps']:,}, 1 seed"
    styles = {"k* before": ("k", "--"), "k* after": ("k", ":")}
    colours = plt.cm.tab10(np.arange(10))
    for i, strategy in enumerate(LANDSCAPE_ADAPTING):
        styles[strategy] = (colours[(3 + i) % 10], "-")
    drops_run = list(dict.fromkeys(compared["drop"]))
    fig, axes = plt.subplots(1, len(drops_run), figsize=(5.2 * len(drops_run), 3.9), squeeze=False)
    for ax, drop in zip(axes[0], drops_run, strict=True):
        part = compared[compared["drop"] == drop]
        star = part.drop_duplicates("rho_after").sort_values("rho_after")
        ax.plot(star["rho_after"], star["xi_star"], "-", color="0.6", lw=3, label="ridge Xi*")
        for strategy in strategies:
            curve = part[part["compared"] == strategy].sort_values("rho_after")
            if curve.empty:
                continue
            colour, line = styles.get(strategy, ("tab:blue", "-"))
            label = f"fixed k = {strategy}" if strategy in drops.FIXED else strategy
            ax.plot(curve["rho_after"], curve["xi_after"], line, marker="o", ms=2.5, lw=1.2,
                    color=colour, label=label)  # fmt: skip
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())  # about a decade
        ax.set_xlabel(r"density after the drop $\rho'$")
        ax.set_ylabel(r"$\Xi$ after the drop")
        ax.set_title(_DROP_TITLES.get(drop, drop), fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(textwrap.fill(title, 62 * len(drops_run)), fontsize=9)
    _save(fig, out / name)
    recoveries = drops.recovery(runs)
    if recoveries:
        _recovery_panels(recoveries, styles, title, out / f"{name}_recovery")
    lines = _drops_lines(name, runs, compared, strategies, recoveries)
    return {"points": compared, "analysis": lines, "comparisons": pd.DataFrame()}


def _recovery_panels(recoveries, styles, title: str, stem: Path) -> None:
    """The running Xi around the drop, per drop (rows) and density (columns)."""
    keys = list(dict.fromkeys((r.drop, r.rho_after) for r in recoveries))
    rows = list(dict.fromkeys(d for d, _ in keys))
    columns = max(sum(1 for d, _ in keys if d == row) for row in rows)
    fig, axes = plt.subplots(
        len(rows), columns, figsize=(4.2 * columns, 3.0 * len(rows)), squeeze=False
    )
    for r, drop in enumerate(rows):
        for c, rho in enumerate(rho for d, rho in keys if d == drop):
            ax = axes[r, c]
            for rec in (x for x in recoveries if (x.drop, x.rho_after) == (drop, rho)):
                smooth = np.convolve(rec.xi, np.ones(drops.SMOOTH) / drops.SMOOTH, "valid")
                colour, line = styles.get(rec.compared, ("tab:blue", "-"))
                ax.plot(rec.ends[drops.SMOOTH - 1 :], smooth, line, color=colour, lw=1.0,
                        label=rec.compared)  # fmt: skip
                if rec.steps is not None:
                    ax.plot(rec.drop_step + rec.steps, rec.level, "|", ms=12, color=colour)
            ax.axvline(recoveries[0].drop_step, color="k", lw=0.6)
            ax.set_title(f"{_DROP_TITLES.get(drop, drop)}, rho' = {rho:.3g}", fontsize=8)
            ax.set_xlabel("step")
            ax.set_ylabel(f"Xi, running over {drops.SMOOTH} windows")
            ax.legend(fontsize=6)
        for c in range(sum(1 for d, _ in keys if d == drop), columns):
            axes[r, c].set_visible(False)
    fig.suptitle(textwrap.fill(title, 60 * columns), fontsize=8)
    _save(fig, stem)


def _drops_lines(name, runs, compared, strategies, recoveries) -> list[str]:
    """The report's text on the drops: per density and strategy, then the summary, recovery."""
    steps = int(runs["steps"].iloc[0])
    drop_step = int(runs["drop_step"].iloc[0])
    present = [s for s in strategies if s in set(compared["compared"])]
    lines = [
        f"Figures: [{name}.png]({name}.png), [{name}_recovery.png]({name}_recovery.png); "
        f"the table: [{name}.csv]({name}.csv).",
        "",
        f"The density halves after step {drop_step:,} of T = {steps:,}: (a) N = 40 loses 20 "
        "trackers in the arena of a point of N = 20's map, so the 20 that remain are at that "
        "point; (b) N = 50 widens its arena by sqrt 2 onto a width of N = 50's map (to 12 "
        "digits). Xi' is Xi over the steps after the drop (recovery included); the ridge's "
        "Xi* and the fixed k are those of the k-rho map shipped with the package "
        "(docs/landscape): k* after the drop at its map point, k* before it read off the "
        "ridge of the N before at rho = N / L^2 (`map`: a point of it; `interpolated`: "
        "linearly in log rho between two; `nearest end`: beyond the map's densities, its "
        "nearest end's). A fixed k above the N' - 1 that remain runs as N' - 1. The "
        f"adapting strategies start at k = {ADAPTING_START_K}. Shortfall = Xi* - Xi' "
        f"(> 0: below the ridge); the bar: within {drops.TOLERANCE}.",
        "",
    ]
    for drop, part in compared.groupby("drop", sort=False):
        lines += [
            f"### {_DROP_TITLES.get(drop, drop)}",
            "",
            "| rho before | rho' after | k* before (read) | k* after | Xi* | "
            + " | ".join(f"{s}: Xi' (shortfall)" for s in present)
            + " |",
            "|---|---|---|---|---|" + "---|" * len(present),
        ]
        for rho, at in part.groupby("rho_after", sort=True):
            first = at.iloc[0]
            by = at.set_index("compared")
            cells = [
                f"{by.loc[s, 'xi_after']:.3f} ({by.loc[s, 'shortfall']:+.3f})" if s in by.index
                else "-"
                for s in present
            ]  # fmt: skip
            lines.append(
                f"| {first['rho_before']:.4g} | {rho:.4g} | {first['k_before']} "
                f"({first['k_before_read']}) | {first['k_after']} | {first['xi_star']:.3f} | "
                + " | ".join(cells)
                + " |"
            )
        lines.append("")
    table = drops.summary(compared, present)
    lines += [
        "Summary, per drop and strategy, over the densities above:",
        "",
        "| drop | strategy | densities | mean Xi' | mean Xi* | shortfall: mean | worst (at rho') "
        f"| within {drops.TOLERANCE} |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for row in table.itertuples():
        lines.append(
            f"| {row.drop} | {row.compared} | {row.densities} | {row.xi_after:.3f} | "
            f"{row.xi_star:.3f} | {row.shortfall:+.3f} | {row.worst:+.3f} ({row.worst_at:.4g}) "
            f"| {row.within} of {row.densities} |"
        )
    lines.append("")
    if not recoveries:
        return lines
    window = int(recoveries[0].ends[0])
    lines += [
        f"![recovery]({name}_recovery.png)",
        "",
        f"Recovery: at {RECOVERY_DENSITIES} densities per drop, every compared "
        f"strategy's replicates also read in {len(recoveries[0].xi)} windows of "
        f"{window:,} steps (the same runs, stored beside them: `same` says whether each "
        "one's Xi' equals that of the run read whole), their windows averaged. The level "
        "is the mean Xi over the last half of the steps after the drop; the running Xi at "
        "a step is the mean over the "
        f"{drops.SMOOTH} windows ({drops.SMOOTH * window:,} steps) from there; recovery takes "
        f"the steps from the drop to the first window from which the running Xi stays within "
        f"{drops.TOLERANCE} of the level up to T ('-': it never does). The noise is the "
        "running Xi's standard deviation over the last half: a recovery time means "
        f"something only where it is well below {drops.TOLERANCE}.",
        "",
        "| drop | rho' | strategy | Xi before | level after | recovery (steps) | noise | "
        "replicates | same |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    before = compared.set_index(["drop", "rho_after", "compared"])["xi_before"]
    for r in recoveries:
        steps_text = "-" if r.steps is None else f"{r.steps:,}"
        lines.append(
            f"| {r.drop} | {r.rho_after:.4g} | {r.compared} | "
            f"{before[(r.drop, r.rho_after, r.compared)]:.3f} | {r.level:.3f} | {steps_text} | "
            f"{r.noise:.3f} | {r.seeds} | {'yes' if r.same_as_stored else 'no'} |"
        )
    return [*lines, ""]
