"""The figures, drawn from their results: PNG and SVG, nothing computed here.

Each figure of [`swarm_abm.paper.FIGURES`][] is analysed once
([`swarm_abm.analysis.analyse`][]); [`draw`][] draws that result, with the authors' files
that the paper plots in it (the catalogue's ``published``) and any curves of ``--compare``
dashed beside ours. [`swarm_abm.report`][] writes the same result's Markdown and tables.
"""

from __future__ import annotations

import functools
import math
import textwrap
from pathlib import Path
from typing import Any

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")  # files only: never needs a display

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from . import drops, landscape, phases
from .analysis import DROP_TITLES, LABELS, Curves, CurvesPanel, Drops, Landscape, Result
from .paper import LANDSCAPE_ADAPTING, QUICK


def _tick_label(value: float, _position=None) -> str:
    """A log axis's tick as plain text: 0.02, 5, 300; 1e-04 below a thousandth."""
    if value <= 0:
        return ""
    return f"{value:g}" if 1e-3 <= value < 1e5 else f"{value:.0e}"


def readable_log_axes(fig) -> None:
    """Give every log axis of ``fig`` tick labels that do not overlap.

    Labelled ticks at 1, 2 and 5 times a power of ten over at most a decade and a half
    (1, 2, 3 and 5 where fewer than two of those fall inside: matplotlib would then fall back
    to linear ticks, which crowd at the axis's end), 1 and 3 over up to three decades, powers
    of ten beyond; plain numbers (0.02, not 2x10^-2); minor ticks unlabelled. Called on the
    figure once its data are drawn (the limits decide the ticks).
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
            if len(_ticks_inside(subs, *limits)) < 2:
                subs = (1.0, 2.0, 3.0, 5.0)
            axis.set_major_locator(matplotlib.ticker.LogLocator(10, subs=subs, numticks=15))
            axis.set_major_formatter(matplotlib.ticker.FuncFormatter(_tick_label))
            axis.set_minor_locator(matplotlib.ticker.LogLocator(10, subs="auto", numticks=15))
            axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def _ticks_inside(subs: tuple[float, ...], low: float, high: float) -> list[float]:
    """The ticks at ``subs`` times a power of ten between ``low`` and ``high``."""
    low, high = min(low, high), max(low, high)
    powers = range(math.floor(math.log10(low)), math.ceil(math.log10(high)) + 1)
    return [s * 10.0**p for p in powers for s in subs if low <= s * 10.0**p <= high]


@functools.singledispatch
def draw(result: Result, out: str | Path) -> list[Path]:
    """Draw a figure's result into ``out``: ``NAME.png`` and ``NAME.svg`` (and its others).

    Args:
        result: what [`swarm_abm.analysis.analyse`][] found for the figure.
        out: the output folder.

    Returns:
        The images written (none for a figure without runs but a figure of curves, which
        says "no runs" in its panels).
    """
    raise TypeError(f"no drawing for a result of type {type(result).__name__}")


def _title(result: Result, widths: bool = False) -> list[str]:
    """The title lines of a figure: a reduced figure says so on the image.

    ``widths``: a figure of density curves also says how many densities they have.
    """
    if not result.quick:
        return [result.title]
    reduced = (
        f"REDUCED SWEEP (--quick): T = {result.steps or QUICK['steps']:,}, {QUICK['seeds']} seed"
    )
    if widths:
        return [result.title, f"{reduced}, {QUICK['widths']} densities; not the paper's scale"]
    return [f"{result.title}; {reduced}"]


@draw.register
def _(result: Curves, out: str | Path) -> list[Path]:
    out = Path(out)
    n = len(result.panels)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 3.8), squeeze=False)
    for found, ax in zip(result.panels, axes[0], strict=True):
        if found.points.empty:
            ax.set_title(f"{found.letter} no runs")
            continue
        _draw_panel(ax, found)
    lines = _title(result, widths=True)
    width = 62 * n  # characters that fit over n panels at this size
    fig.suptitle("\n".join(textwrap.fill(line, width) for line in lines), fontsize=9)
    readable_log_axes(fig)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    written = [out / f"{result.name}.{suffix}" for suffix in ("png", "svg")]
    for path in written:
        fig.savefig(path, dpi=130)
    plt.close(fig)
    return written


def _draw_panel(ax, found: CurvesPanel) -> None:
    """One panel: its curves with their standard errors, the dashed curves beside, its marks."""
    panel, curves = found.panel, found.curves
    colours = list(plt.cm.viridis(np.linspace(0.0, 0.85, len(curves))))
    labelled_published = False
    for colour, curve_name in zip(colours, curves, strict=True):
        curve = found.curve(curve_name)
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
        for ref, label in (
            (found.published.get(curve_name), "published"),
            (found.compared.get(curve_name), "published (dashed)"),
        ):
            if ref is None:
                continue
            ax.plot(
                ref["x"],
                ref["y"],
                "--",
                lw=1.0,
                color=colour,
                label=None if labelled_published else label,
            )
            labelled_published = True
    _draw_marks(ax, found)
    if panel.x == "rho":
        ax.set_xscale("log")
    if panel.y == "rho_local":
        ax.set_yscale("log")
    ax.set_xlabel(LABELS.get(panel.x, LABELS["theta"]))
    ax.set_ylabel(LABELS[panel.y])
    ax.set_title(f"{found.letter} " + ", ".join(f"{k}={v}" for k, v in panel.fixed.items()))
    ax.legend(fontsize=7)


def _draw_marks(ax, found: CurvesPanel) -> None:
    """A panel's marks: the phases, the crossover, the optima, the diagonal."""
    panel, points = found.panel, found.points
    if "phases" in panel.marks and found.boundaries is not None:
        low = found.boundaries["rho_transition"].min()
        high = found.boundaries["rho_high"].max()
        left, right = points["x"].min(), points["x"].max()
        if math.isfinite(low):
            ax.axvspan(left, low, color="tab:red", alpha=0.08, lw=0, label="low phase")
        if math.isfinite(high):
            ax.axvspan(high, right, color="tab:green", alpha=0.08, lw=0, label="high phase")
    if found.crossover is not None and math.isfinite(found.crossover[0]):
        lo, hi = found.crossover
        ax.axvspan(lo, hi, color="grey", alpha=0.25, lw=0, label="crossover")
    if found.optima is not None:
        by = found.optimum_by
        for row in found.optima.itertuples():
            star = points[(points[by] == getattr(row, by)) & (points["k"] == row.k_star)]
            if panel.x == "theta":
                ax.axvline(row.theta_star, ls=":", color="k", lw=0.8)
            else:
                ax.plot(star["x"], star["y"], "*", ms=10, color="k")
    if "diagonal" in panel.marks:
        rho = np.sort(points["rho"].unique())
        ax.plot(rho, rho, "k--", lw=0.8, label=r"$\rho$")


@draw.register
def _(result: Landscape, out: str | Path) -> list[Path]:
    """The k-rho map's figures, as PNG and SVG.

    ``NAME`` (heatmaps of Xi over log rho and k per N with the ridge), ``NAME_ridge`` (k*,
    Xi*, Theta* against rho with their intervals), ``NAME_loss`` (the best single fixed k
    against the ridge), ``NAME_law`` (k*/N against rho N with the adopted law, its 95 %
    prediction band and the power law; each form's held-out errors) and ``NAME_adaptive``
    (the adapting strategies against the ridge).
    """
    found, name, out = result.found, result.name, Path(out)
    if found is None:
        return []
    out.mkdir(parents=True, exist_ok=True)
    (title,) = _title(result)
    points, ridge = found.points, found.ridge
    sizes = sorted(points["N"].unique())
    colours = dict(zip(sizes, plt.cm.viridis(np.linspace(0.0, 0.85, len(sizes))), strict=True))
    stems = [out / name, out / f"{name}_ridge", out / f"{name}_loss"]
    _heatmaps(points, ridge, sizes, title, stems[0])
    _ridge_panels(ridge, sizes, colours, title, stems[1])
    _loss_panel(found.losses, colours, title, stems[2])
    if found.judged:
        stems.append(out / f"{name}_law")
        _law_panel(result, colours, title, stems[-1])
    if found.against:
        stems.append(out / f"{name}_adaptive")
        _adapting_panels(result.ridge_in_transition, found.against, title, stems[-1])
    return [stem.with_suffix(f".{suffix}") for stem in stems for suffix in ("png", "svg")]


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
        edges = phases.cell_edges(np.log10(rho))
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


def _held_out_band(ax, rho: pd.Series, ridge: pd.DataFrame, colour, label=None) -> None:
    """The ridge's Xi* on held-out seeds, dashed, +- its standard error, shaded (if it has it)."""
    if "xi_star_unbiased" not in ridge or not ridge["xi_star_unbiased"].notna().any():
        return
    held, sem = ridge["xi_star_unbiased"], ridge["xi_star_unbiased_sem"]
    ax.plot(rho, held, "--", lw=0.8, color=colour, label=label)
    ax.fill_between(rho, held - sem, held + sem, color=colour, alpha=0.15, lw=0)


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
            if column == "xi_star":
                _held_out_band(ax, part["rho"], part, colours[n])
        ax.set_xscale("log")
        ax.set_xlabel(LABELS["rho"])
        ax.set_ylabel(label)
        ax.legend(fontsize=7)
    axes[0].set_title(
        "best k per density (95% seed-bootstrap interval; shaded: k within a s.e.)", fontsize=9
    )
    if "xi_star_unbiased" in ridge and ridge["xi_star_unbiased"].notna().any():
        axes[1].set_title("dashed, shaded: Xi* on held-out seeds +- its s.e.", fontsize=9)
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


def _law_panel(result: Landscape, colours, title: str, stem: Path) -> None:
    """k*/N against rho N for each N with the adopted law and its band; held-out errors."""
    found, data = result.found, result.fitted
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


def _adapting_panels(ridge: pd.DataFrame, compared, title: str, stem: Path) -> None:
    """Per N: the ridge's Xi* (at the transition densities), the fixed k, each adapting rule."""
    sizes = sorted({c.N for c in compared})
    fig, axes = panel_grid(len(sizes), 4.6, 3.6)
    for ax, n in zip(axes, sizes, strict=True):
        star = ridge[ridge["N"] == n]
        ax.plot(star["rho"], star["xi_star"], "k-", lw=1.4, label="ridge Xi* (every k)")
        _held_out_band(ax, star["rho"], star, "k", "Xi* held out +- s.e.")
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


@draw.register
def _(result: Drops, out: str | Path) -> list[Path]:
    """The drops, as PNG and SVG.

    ``NAME`` (Xi after the drop against the density after it, per drop, with the ridge's
    Xi*) and ``NAME_recovery`` (the running Xi of the runs of a few densities, also stored
    read in windows).
    """
    name, out = result.name, Path(out)
    if result.runs.empty:
        return []
    out.mkdir(parents=True, exist_ok=True)
    compared = result.against
    (title,) = _title(result)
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
        _held_out_band(ax, star["rho_after"], star, "0.3", "Xi* held out +- s.e.")
        for strategy in result.strategies:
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
        ax.set_title(DROP_TITLES.get(drop, drop), fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(textwrap.fill(title, 62 * len(drops_run)), fontsize=9)
    stems = [out / name]
    _save(fig, stems[0])
    if result.recoveries:
        stems.append(out / f"{name}_recovery")
        _recovery_panels(result.recoveries, styles, title, stems[-1])
    return [stem.with_suffix(f".{suffix}") for stem in stems for suffix in ("png", "svg")]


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
                colour, line = styles.get(rec.compared, ("tab:blue", "-"))
                ax.plot(rec.ends[drops.SMOOTH - 1 :], rec.running, line, color=colour, lw=1.0,
                        label=rec.compared)  # fmt: skip
                if rec.steps is not None:
                    ax.plot(rec.drop_step + rec.steps, rec.level, "|", ms=12, color=colour)
            ax.axvline(recoveries[0].drop_step, color="k", lw=0.6)
            ax.set_title(f"{DROP_TITLES.get(drop, drop)}, rho' = {rho:.3g}", fontsize=8)
            ax.set_xlabel("step")
            ax.set_ylabel(f"Xi, running over {drops.SMOOTH} windows")
            ax.legend(fontsize=6)
        for c in range(sum(1 for d, _ in keys if d == drop), columns):
            axes[r, c].set_visible(False)
    fig.suptitle(textwrap.fill(title, 60 * columns), fontsize=8)
    _save(fig, stem)
