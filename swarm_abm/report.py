"""The reports' Markdown, and the tables beside them, from the figures' results.

[`write`][] writes ``report.md`` of a sweep: its settings, the reproduction table, every
published curve against ours, the claims table, then each figure's section from its
result ([`swarm_abm.analysis`][]); [`write_tables`][] a figure's CSV (and the landscape's
ridge and law). Every number comes from a result, [`swarm_abm.claims`][] or
[`swarm_abm.published`][]; this module only formats. It imports without matplotlib.
"""

from __future__ import annotations

import datetime
import functools
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from . import claims, drops, landscape, phases
from .analysis import DROP_TITLES, SHIPPED_CURVES, Curves, CurvesPanel, Drops, Landscape, Result
from .claims import NO_DATA
from .paper import ADAPTING_START_K, RECOVERY_DENSITIES
from .params import MODEL_VERSION, preset_name

LAW_COMMAND = (
    "python batch/phase_sweep.py --figure landscape --out docs/landscape --draw-only --ship-law"
)
"""The command that writes the law shipped in ``swarm_abm/data`` (its provenance)."""


def _compared_label(path: str | None) -> str:
    if str(path) == SHIPPED_CURVES:
        return f"the authors' published curves (`--compare {path}`: swarm_abm/data)"
    return str(path)


def write(
    out: str | Path,
    results: Mapping[str, Result],
    settings: Mapping[str, Any],
    compared_path: str | None = None,
    checked: Sequence[claims.Row] = (),
    compared: pd.DataFrame | None = None,
) -> Path:
    """Write ``out/report.md``: settings, reproduction table, claims, then each figure.

    Args:
        out: the output folder (where the figures are).
        results: figure name -> its result ([`swarm_abm.analysis.analyse`][]).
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
    title = "The paper's phase diagrams, reproduced"
    if len(names) == 1:
        title = results[names[0]].figure.title
    lines = [f"# {title}: report", ""]
    lines += [f"- {key}: {value}" for key, value in settings.items()]
    lines.append("")
    comparisons = [r.comparisons for r in results.values() if not r.comparisons.empty]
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
                bar = f"{row.tolerance:g}"
                within = "yes" if phases.within(row.mad, row.tolerance) else "no"
            lines.append(
                f"| {row.curve} | {row.strategy} | {row.metric} | {row.mad:.4f} | {row.points} "
                f"| {bar} | {within} |"
            )
        lines += ["", "rho_local is a diagnostic, not a target (see swarm_abm/data/README.md).", ""]
    if compared is not None and not compared.empty:
        lines += _comparison_lines(compared)
    if any(NO_DATA not in (c.verdict, c.published_verdict) for c in checked):
        lines += claims_table(checked)
    for name, result in results.items():
        figure = result.figure
        lines += [f"## {name}: {figure.title}", "", f"![{name}]({name}.png)", ""]
        lines += [f"Preset: `{figure.preset}`. Published (dashed): "]
        files = ", ".join(f"`{f}`" for f in figure.published) or "none shipped"
        lines[-1] += f"{files}" + (f" ({figure.source})." if figure.source else ".")
        lines.append("")
        lines += [f"Points: [{name}.csv]({name}.csv)", "", *figure_lines(result)]
    path = Path(out) / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def claims_table(rows: Sequence[claims.Row]) -> list[str]:
    """The report's section on the claims: one row per claim with both verdicts, their counts."""
    lines = [
        "## The paper's claims, checked on our runs and on the published data",
        "",
        "Computed by `swarm_abm.claims` each time the report is written, with the same code on "
        "our runs (each figure's preset, at this sweep's scale) and on the authors' files that "
        "the paper plots in the claim's figure (swarm_abm/data/published.csv). Each claim "
        'states the bar that decides it; "no data" where the runs or the shipped files '
        "cannot decide it (most published curves are of N = 50 only). A bar that failed on "
        "the paper's own data was changed, and the claim says so. A claim of several cases "
        "(curves, swarm sizes, panels) holds where every case meets its bars, and is partly "
        "true where some case does or every case meets the bars for partly.",
        "",
        "| # | figure | claim | the paper | our runs | ours | published data | published |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for number, r in enumerate(rows, 1):
        quote = r.quote.replace("|", "\\|")
        lines.append(
            f'| {number} | {r.figure} | {r.claim} | "{quote}" | {r.ours} | **{r.verdict}** '
            f"| {r.published} | **{r.published_verdict}** |"
        )
    for who, verdicts in (
        ("ours", [r.verdict for r in rows]),
        ("published data", [r.published_verdict for r in rows]),
    ):
        counts = pd.Series(verdicts).value_counts()
        lines.append(f"\nVerdicts, {who}: " + ", ".join(f"{v}: {n}" for v, n in counts.items()))
    return [*lines, ""]


@functools.singledispatch
def figure_lines(result: Result) -> list[str]:
    """A figure's section of the report, after its image: what its result found."""
    raise TypeError(f"no report for a result of type {type(result).__name__}")


@figure_lines.register
def _(result: Curves) -> list[str]:
    return [line for panel in result.panels if not panel.points.empty for line in _marks(panel)]


def _marks(found: CurvesPanel) -> list[str]:
    """Markdown lines on a panel's marks: phase boundaries, crossover, optima."""
    panel, tag = found.panel, found.tag
    lines = []
    if panel.x == "rho" and panel.y == "xi":
        lines += [
            f"Phase boundaries, {tag} (Xi = {phases.XI_LOW} and Xi = {phases.XI_HIGH}):",
            "",
            "| curve | rho, start of transition | rho, start of high phase |",
            "|---|---|---|",
        ]
        lines += [
            f"| {b.curve} | {b.rho_transition:.4g} | {b.rho_high:.4g} |"
            for b in found.boundaries.itertuples()
        ]
        lines.append("")
    if found.crossover is not None:
        lo, hi = found.crossover
        lines.append(f"Crossover region, {tag}: rho = {lo:.4g} .. {hi:.4g}")
        lines.append("")
        lines += _k_star_lines(found.k_star)
    if found.optima is not None:
        by = found.optimum_by
        lines.append(f"Optimal connectivity, {tag}:")
        lines.append("")
        lines.append(f"| {by} | k* | Xi* | Theta* |")
        lines.append("|---|---|---|---|")
        for row in found.optima.itertuples():
            lines.append(
                f"| {getattr(row, by)} | {row.k_star} | {row.xi_star:.3f} | {row.theta_star:.3f} |"
            )
        lines.append("")
    return lines


@figure_lines.register
def _(result: Landscape) -> list[str]:
    if result.found is None:
        return ["No runs of the landscape are stored.", ""]
    return [
        *_landscape_lines(result.name, result.found),
        *_adapting_lines(result.name, result.found.against),
    ]


@figure_lines.register
def _(result: Drops) -> list[str]:
    if result.runs.empty:
        return ["No runs of the drops study are stored.", ""]
    return _drops_lines(result)


@functools.singledispatch
def write_tables(result: Result, out: str | Path) -> list[Path]:
    """Write a figure's tables into ``out``: ``NAME.csv``, the points it plots.

    A landscape also writes ``NAME_ridge.csv`` ([`ridge`][swarm_abm.landscape.ridge]) and
    ``NAME_law.json``, the adopted law's constants with their provenance
    ([`swarm_abm.landscape.law_record`][]: what ``--ship-law`` copies into the package).
    A figure without runs writes nothing.

    Returns:
        The files written.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{result.name}.csv"
    result.points.to_csv(path, index=False)
    return [path]


@write_tables.register
def _(result: Drops, out: str | Path) -> list[Path]:
    return [] if result.runs.empty else write_tables.dispatch(Result)(result, out)


@write_tables.register
def _(result: Landscape, out: str | Path) -> list[Path]:
    found, name, out = result.found, result.name, Path(out)
    if found is None:
        return []
    written = write_tables.dispatch(Result)(result, out)
    written.append(out / f"{name}_ridge.csv")
    found.ridge.to_csv(written[-1], index=False)
    if found.law is not None:
        provenance = {
            "made by": LAW_COMMAND,
            "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d"),
            "model version": MODEL_VERSION,
            "preset": preset_name(result.base),
            "runs": f"{len(result.runs)} map runs of {out / 'runs.sqlite'}",
            "fitted on": f"{len(found.law.fit.residuals)} transition densities of "
            f"{out / f'{name}_ridge.csv'} where k* is placed (swarm_abm.landscape.law_points)",
            "adopted": f"{found.law.form.name}: the simplest form that predicts a held-out N "
            "best (swarm_abm.landscape.adopt)",
        }
        record = landscape.law_record(found.law.fit, provenance)
        written.append(out / f"{name}_law.json")
        written[-1].write_text(json.dumps(record, indent=1) + "\n")
    return written


def _hours(seconds: float) -> str:
    """A duration as it reads: minutes below an hour, hours above."""
    return f"{seconds / 60:.0f} min" if seconds < 3600 else f"{seconds / 3600:.1f} h"


def _held_out_lines(ridge: pd.DataFrame) -> list[str]:
    """How far the ridge's Xi* sits above Xi* held out, over the transition, per N."""
    measured = ridge[ridge["xi_star_unbiased_n"] > 1]
    if measured.empty:
        return []
    lift = measured["xi_star"] - measured["xi_star_unbiased"]
    per_n = "; ".join(
        f"N = {n}: {part.mean():+.4f}" for n, part in lift.groupby(measured["N"], sort=True)
    )
    return [
        "",
        f"Over the {len(measured)} transition densities, Xi* sits {lift.mean():+.4f} "
        f"(standard error {lift.sem():.4f}) above Xi* held out on average ({per_n}); "
        f"largest {lift.max():+.3f}.",
    ]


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


def _k_star_lines(segments: pd.DataFrame) -> list[str]:
    """k* along the densities ([`phases.k_star_segments`][]): Markdown lines."""
    lines = ["Optimal k* per density (runs of equal k*):", ""]
    lines += ["| rho from | rho to | k* | Xi* | Theta* (mean) |", "|---|---|---|---|---|"]
    lines += [
        f"| {s.rho_from:.4g} | {s.rho_to:.4g} | {s.k_star} | {s.xi_star:.3f} | {s.theta_star:.3f} |"
        for s in segments.itertuples()
    ]
    return [*lines, ""]


def _interval(row, column: str, digits: int) -> str:
    value, low, high = row[column], row[f"{column}_low"], row[f"{column}_high"]
    return f"{value:.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def _landscape_lines(name: str, found: landscape.Analysis) -> list[str]:
    """The report's text on the landscape: counts, the ridge, the loss, the law search."""
    points, ridge, losses, laws = found.points, found.ridge, found.losses, found.laws
    inside = landscape.in_transition(ridge)
    lines = [
        f"Figures: [{name}_ridge.png]({name}_ridge.png), [{name}_loss.png]({name}_loss.png)"
        + (f", [{name}_law.png]({name}_law.png)" if found.judged else "")  # as it is drawn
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
        f"point's standard error (median over the map: {points['xi_sem'].median():.3f}). "
        "Xi* held out removes that: in each fold k* is chosen on all seeds but one and read on "
        "that one (swarm_abm.landscape.held_out_best), with the folds' standard error.",
        *_held_out_lines(ridge[inside]),
        "",
        "The band of near-optimal k: every k run whose mean Xi is within one standard error "
        "(of the replicates at k*) of Xi*; where it holds more than one k, k* is a band rather "
        "than a point.",
        "",
        "| N | rho | k* | near-optimal band (k run in it) | Xi* | Xi* held out (s.e.) | Theta* |",
        "|---|---|---|---|---|---|---|",
    ]
    for _, row in ridge[inside].iterrows():
        k = f"{row['k_star']} [{row['k_star_low']:.0f}, {row['k_star_high']:.0f}]"
        band = f"{row['k_band_low']}..{row['k_band_high']} ({row['k_band_count']})"
        held = (
            f"{row['xi_star_unbiased']:.3f} ({row['xi_star_unbiased_sem']:.3f})"
            if row["xi_star_unbiased_n"] > 1
            else "-"
        )
        lines.append(
            f"| {row['N']} | {row['rho']:.4g} | {k}{' (edge)' if row['edge'] else ''} | {band} | "
            f"{_interval(row, 'xi_star', 3)} | {held} | {_interval(row, 'theta_star', 3)} |"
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
        *([f"![law]({name}_law.png)", ""] if found.judged else []),  # drawn with forms judged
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
        return [f"The law's forms: {found.no_law}; none can be judged on a held-out N.", ""]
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
        f"{_hours(total * landscape.RUN_SECONDS)} of CPU ({landscape.RUN_SECONDS:.2f} s a "
        "run at T = 100,000, measured on N = 20..50's map; a larger N costs more) or "
        f"{_hours(total * landscape.RUN_SECONDS / 2)} on 2 cores. Per N and density:",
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


def _drops_lines(result: Drops) -> list[str]:
    """The report's text on the drops: per density and strategy, then the summary, recovery."""
    name, runs, compared, recoveries = result.name, result.runs, result.against, result.recoveries
    steps = int(runs["steps"].iloc[0])
    drop_step = int(runs["drop_step"].iloc[0])
    present = result.present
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
            f"### {DROP_TITLES.get(drop, drop)}",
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
    table = result.summary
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
