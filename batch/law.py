"""The law of k* refitted on every size mapped, each form judged on the sizes it left out.

    python batch/law.py [--sizes 20 30 40 50 70 100 150 200] [--out runs/law] [--partial]
        [--paired] [--most-seeds 32] [--processes P] [--no-progress]

Reads every k-rho map under docs/ (``swarm_abm.paper.MAPS``: the landscape's N = 20..50,
N = 70's, the unfitted sizes' and the held-out N = 200's; the unseen N = 300's only where
``--sizes`` names it, ``SIZES``); a size whose map is not complete (fewer of its runs
stored than its figure plans) is left out with a line saying so, unless ``--partial``.
Every form of the law (``swarm_abm.landscape.FORMS``) is fitted on every size but one and
predicts the one left out (``swarm_abm.landscape.judge``). At a left-out size, a density of
its transition where k* is placed (``landscape.law_points``) is missed twice over:

- **band**: the law's k lies outside the near-optimal band: the k run whose mean Xi is
  within 0.01 of Xi* (``landscape.NEAR_XI``), widened to the band's 95 % bootstrap interval
  (``landscape.near_band``: each point's seeds resampled) and to the ridge's own band
  (within one standard error of Xi*), whichever reaches further;
- **interval**: the law's 95 % prediction interval does not hold the ridge's k*; the miss
  is **decided** where k*'s own 95 % bootstrap interval (``landscape.ridge``: each point's
  seeds resampled) lies wholly outside it too, and undecided where the two meet (with 3
  seeds a point, k* is placed no better than that).

The bar: at most one of each per left-out size. With ``--paired``, every band miss of the
adopted form is decided beyond the map's noise: the law's k and the ridge's k* run on the
same seeds (``swarm_abm.decide.paired_seed``, those of ``batch/decide.py``, whose runs at k*
in docs/decide/runs.sqlite are reused), their difference judged against 0.01 with its 95 %
interval, more seeds (8, 16, 32) where it straddles 0.01 (``paired.csv``; the law's runs in
``--out``'s ``runs.sqlite``, resumable). The adopted form is the one-standard-error
rule's (``landscape.adopt``), and the report says which forms clear the bar at every size.
It also shows the collapse (k*/N against rho N for every size: the sizes on one curve if rho
N is the variable). Written to ``--out``: ``report.md``, ``misses.csv`` (one row per form,
left-out size and density), ``collapse.png`` and ``law.json`` (the adopted form fitted on
every size, in the shipped law's format; copy it to swarm_abm/data/landscape_law.json to
ship it). Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from swarm_abm import cli, decide, figures, landscape, paper, sweep
from swarm_abm.params import MODEL_VERSION, Params

ROOT = Path(__file__).resolve().parent.parent
MAPS = ROOT / "docs"
MAPPED = tuple(sorted(n for sizes in paper.MAPS.values() for n in sizes))
"""Every size with a map (``swarm_abm.paper.MAPS``)."""
SIZES = tuple(n for n in MAPPED if n not in paper.UNSEEN_SIZES)
"""The sizes fitted by default: every size mapped but the unseen one (N = 300, held back
until the rule after ``law_feedback_k`` is fixed; ``--sizes`` names it to take it in)."""
OUT = Path("runs") / "law"
MOST_MISSES = 1
"""Misses of each kind a left-out size may have (the bar)."""
STEPS = paper.PAPER_STEPS
DECIDED = MAPS / "decide" / "runs.sqlite"
"""The paired-seed study's store (batch/decide.py): its runs at k* are the law's pairs."""
LAW_K = "the law's k"


def complete_sizes(sizes: tuple[int, ...]) -> dict[int, tuple[int, int]]:
    """Per size, its map's runs stored and planned (the fixed-k runs of its figure)."""
    out = {}
    for figure, held in paper.MAPS.items():
        store = MAPS / figure / "runs.sqlite"
        stored = sweep.Store(store).keys() if store.exists() else set()
        for n in set(held) & set(sizes):
            planned = {
                r.key
                for r in paper.figure_runs([figure])
                if r.params.N == n and not r.params.rules.adapts_k
            }
            out[n] = (len(planned & stored), len(planned))
    return out


def bands(runs: pd.DataFrame, ridge: pd.DataFrame) -> pd.DataFrame:
    """The ridge with ``near_low`` and ``near_high``: the near-optimal band of k.

    The k run whose mean Xi is within ``landscape.NEAR_XI`` of Xi*, widened to that band's
    95 % interval (``landscape.near_band``) and to the ridge's own band (within one
    standard error), whichever reaches further.

    Args:
        runs: the maps' runs, with their replicates (the interval resamples them).
        ridge: their ridge (``landscape.ridge``).
    """
    near = landscape.near_band(runs).set_index(["N", "L"])
    at = near.loc[list(zip(ridge["N"], ridge["L"], strict=True))]
    low = np.min([at["near_low"], at["near_low_low"], ridge["k_band_low"]], axis=0)
    high = np.max([at["near_high"], at["near_high_high"], ridge["k_band_high"]], axis=0)
    return ridge.assign(near_low=low, near_high=high)


def misses(
    judged: list[landscape.Judged], banded: pd.DataFrame, points: pd.DataFrame | None = None
) -> pd.DataFrame:
    """Per form, left-out size and density: the law's k and both misses.

    The law's k is that of the form fitted on the other sizes, read off its held-out errors
    (``landscape.Judged.held_out``: log k* minus that prediction), with that fit's 95 %
    prediction interval (``law_low``, ``law_high``). An interval miss is ``decided`` where
    the ridge's own 95 % interval of k* does not reach the law's interval either.

    Args:
        judged: the forms, each judged by leaving one size out.
        banded: the ridge with its near-optimal band ([`bands`][]) and k*'s interval
            (``k_star_low``, ``k_star_high``).
        points: the maps' mean Xi per N, L and k (``landscape.points``). Given, the table
            adds ``xi_at_law_k``, the mean Xi at the law's k rounded (linear in k between
            the k run on either side), and ``xi_lost``, Xi* held out minus it: what
            following the law costs there, without the winner's curse of the map's own Xi*.
    """
    data = landscape.law_points(banded).set_index(["N", "rho"])
    # Each density's row of the map, read once for every form judged there.
    curves = (
        {}
        if points is None
        else {key: landscape.at_point(points, key[0], r["L"]) for key, r in data.iterrows()}
    )
    rows = []
    for j in judged:
        for (n, rho), error in j.held_out.items():
            r = data.loc[(n, rho)]
            law_k = float(r["k_star"] * np.exp(-error))  # error = log k* - the prediction
            low, high = j.interval.loc[(n, rho)]
            interval_miss = not bool(j.covered[(n, rho)])
            apart = r["k_star_high"] < low or r["k_star_low"] > high
            row = {
                "form": j.form.name,
                "N": n,
                "rho": rho,
                "k_star": int(r["k_star"]),
                "near_low": int(r["near_low"]),
                "near_high": int(r["near_high"]),
                "law_k": law_k,
                "band_miss": not (r["near_low"] <= round(law_k) <= r["near_high"]),
                "law_low": float(low),
                "law_high": float(high),
                "k_star_low": float(r["k_star_low"]),
                "k_star_high": float(r["k_star_high"]),
                "interval_miss": interval_miss,
                "interval_decided": interval_miss and bool(apart),
            }
            if points is not None:
                on = curves[(n, rho)]
                row["xi_at_law_k"] = float(np.interp(round(law_k), on["k"], on["xi"]))
                row["xi_lost"] = float(r["xi_star_unbiased"]) - row["xi_at_law_k"]
            rows.append(row)
    return pd.DataFrame(rows)


def environments(maps: pd.DataFrame, table: pd.DataFrame) -> list[tuple[decide.Environment, int]]:
    """The band misses of the adopted form, each as a paired-seed environment and the law's k.

    Args:
        maps: the maps' runs (``decide.map_runs``).
        table: the adopted form's rows of [`misses`][].
    """
    missed = table[table["band_miss"]]
    envs = {
        (e.N, round(e.rho, 12)): e for e in decide.environments(maps, tuple(missed["N"].unique()))
    }
    out = []
    for r in missed.itertuples():
        env = envs[(r.N, round(r.rho, 12))]
        out.append((dataclasses.replace(env, bar=landscape.NEAR_XI), round(r.law_k)))
    return out


def contenders(env: decide.Environment, law_k: int) -> dict[str, Params]:
    """The ridge's k* and the law's k at ``env``, the first as ``batch/decide.py`` runs it."""
    ridge = env.contenders({})[decide.RIDGE]
    return {decide.RIDGE: ridge, LAW_K: ridge.replace(k=law_k)}


def paired(
    table: pd.DataFrame, env: decide.Environment, law_k: int, stages: tuple[int, ...]
) -> dict:
    """The law's k against k* at ``env`` on the paired seeds in ``table``.

    Returns:
        ``shortfall`` (Xi(k*) - Xi(the law's k), a ``decide.Difference``, NaN before any
        run), ``verdict`` (``within`` 0.01, ``misses`` or ``undecided``), ``reason`` (why it
        has the seeds it has) and ``wanted`` (the seeds it asks for).
    """
    both = contenders(env, law_k)
    seeds = [decide.paired_seed(both[decide.RIDGE], r) for r in range(stages[-1])]
    xi = {name: decide.paired(table, p, seeds, STEPS) for name, p in both.items()}
    common = xi[decide.RIDGE].index.intersection(xi[LAW_K].index)
    if common.size == 0:
        return {
            "shortfall": decide.Difference.none(),
            "verdict": "undecided",
            "reason": "running",
            "wanted": stages[0],
        }
    shortfall = decide.Difference.of(xi[decide.RIDGE][common], xi[LAW_K][common])
    return {
        "shortfall": shortfall,
        "verdict": shortfall.judged(env.bar),
        "reason": decide.stop_reason(shortfall, env.bar, stages),
        "wanted": decide.seeds_wanted(shortfall, env.bar, stages),
    }


def decide_paired(maps, table, args) -> pd.DataFrame:
    """Run the law's k and k* on paired seeds at every band miss, stage by stage; the verdicts.

    Runs already stored in the paired-seed study's store ([`DECIDED`][]) or in ``--out``'s
    are not run again; new ones go to ``--out``'s ``runs.sqlite``.
    """
    envs = environments(maps, table)
    store = sweep.Store(args.out / "runs.sqlite")
    shared = sweep.Store(DECIDED).table() if DECIDED.exists() else None

    def wanted(have: pd.DataFrame) -> list[sweep.Run]:
        runs = []
        for env, k in envs:
            seeds = paired(have, env, k, args.stages)["wanted"]
            runs += [decide.paired_run(p, r, STEPS) for p in contenders(env, k).values()
                     for r in range(seeds)]  # fmt: skip
        return runs

    decide.run_stages(store, wanted, args.processes, not args.no_progress, "law", shared)
    have = decide.stored(store, shared)
    judged = [paired(have, env, k, args.stages) for env, k in envs]
    rows = []
    for (env, k), j in zip(envs, judged, strict=True):
        d = j["shortfall"]
        rows.append(
            {
                "N": env.N,
                "rho": env.rho,
                "k_star": env.k_star,
                "law_k": k,
                "seeds": d.n,
                "shortfall": d.mean,
                "shortfall_sem": d.sem,
                "shortfall_low": d.low,
                "shortfall_high": d.high,
                "verdict": j["verdict"],
                "stopped": j["reason"],
            }
        )
    return pd.DataFrame(rows, columns=PAIRED_COLUMNS)


PAIRED_COLUMNS = (
    "N", "rho", "k_star", "law_k", "seeds", "shortfall", "shortfall_sem", "shortfall_low",
    "shortfall_high", "verdict", "stopped",
)  # fmt: skip
"""The columns of ``paired.csv``: one row per band miss of the adopted form."""


def verdicts(table: pd.DataFrame) -> pd.DataFrame:
    """Per form and left-out size: the densities judged, both misses, and the bar."""
    out = table.groupby(["form", "N"], sort=False).agg(
        densities=("rho", "size"),
        band=("band_miss", "sum"),
        interval=("interval_miss", "sum"),
        decided=("interval_decided", "sum"),
    )
    out["clears"] = (out["band"] <= MOST_MISSES) & (out["interval"] <= MOST_MISSES)
    return out.reset_index()


def draw_collapse(banded: pd.DataFrame, fit: landscape.LawFit, path: Path) -> None:
    """The sizes' ridges in rho N, and in the adopted law's own variables, with its curve.

    Left: k*/N against rho N, one colour per size, the near-optimal band as bars (one curve
    if rho N collapsed the sizes). Right (a law with a break): k* N^-c against rho N^p, the
    adopted law's power of N on its plateau and in its break, with the law's curve.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = landscape.law_points(banded)
    panels = 2 if fit.form.falls else 1
    fig, axes = plt.subplots(1, panels, figsize=(6.2 * panels, 4.5), layout="constrained")
    axes = np.atleast_1d(axes)
    terms = dict(zip(fit.form.terms, fit.coefficients, strict=True))
    c = terms.get("log N", 0.0) + (1.0 if fit.form.per_n else 0.0)  # k* ~ N^c on the plateau
    for n, part in data.groupby("N"):
        rho, k, low, high = (
            part[col].to_numpy(float) for col in ("rho", "k_star", "near_low", "near_high")
        )
        for ax, x, scale in (
            (axes[0], rho * n, n),
            *(((axes[1], rho * n**fit.form.break_power, n**c),) if panels == 2 else ()),
        ):
            y = k / scale
            ax.errorbar(
                x,
                y,
                yerr=[y - low / scale, high / scale - y],
                fmt="o",
                ms=4,
                capsize=2,
                label=f"N = {n}",
            )
    axes[0].set(xscale="log", yscale="log", xlabel="rho N", ylabel="k* / N")
    axes[0].set_title("The ridge of every size mapped (bars: the near-optimal band)", fontsize=10)
    axes[0].legend(fontsize=8)
    if panels == 2:
        p = f"{fit.form.break_power:.3g}"
        x = np.geomspace(*axes[1].get_xlim(), 200)
        curve = math.exp(terms["1"]) * np.maximum(1.0, x / math.exp(fit.log_x0)) ** terms["fall"]
        axes[1].plot(x, curve, "k-", lw=1.2, label=fit.formula())
        axes[1].set(xscale="log", yscale="log", xlabel=f"rho N^{p}", ylabel=f"k* / N^{c:.3g}")
        axes[1].set_title("The same ridges in the adopted law's variables", fontsize=10)
        axes[1].legend(fontsize=6.5)
    figures.readable_log_axes(fig)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def report(args, counts, judged, adopted, table, fit, decided=None) -> str:
    """The report (Markdown); ``decided``: the band misses on paired seeds, if run."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    used = sorted(table["N"].unique())
    lines = [
        "# The law of k* on every size mapped, judged on the sizes it left out: report",
        "",
        f"- command: python batch/law.py {' '.join(args.argv)}".rstrip(),
        f"- date: {now}; model version {MODEL_VERSION}; maps of T = {paper.PAPER_STEPS:,}, "
        "3 seeds a point",
        "- maps (runs stored of planned): "
        + ", ".join(f"N = {n}: {s:,} of {p:,}" for n, (s, p) in sorted(counts.items())),
        f"- sizes fitted: {', '.join(map(str, used))}",
        f"- near-optimal band: every k run with mean Xi within {landscape.NEAR_XI} of Xi*, "
        f"widened to the band's 95 % interval ({landscape.BOOTSTRAP} resamples of each "
        "point's seeds) and to the ridge's own band (within one standard error of Xi*), "
        "whichever reaches further",
        f"- the bar: at most {MOST_MISSES} density a left-out size with the law's k outside "
        f"the band, and at most {MOST_MISSES} with k* outside its 95 % interval",
        "",
        "![collapse](collapse.png)",
        "",
        "## Each form, left out one size at a time",
        "",
        "Per left-out size: band misses / interval misses (in brackets: those decided, k*'s "
        "own 95 % interval outside the law's too) of its transition densities; a form clears "
        "the bar at a size with at most one of each.",
        "",
        "| form | held-out RMS error (log k*) | coverage of the 95 % interval | "
        + " | ".join(f"N = {n}" for n in used)
        + " | clears at every size |",
        "|---|---|---|" + "---|" * len(used) + "---|",
    ]
    per = verdicts(table)
    for j in judged:
        mine = per[per["form"] == j.form.name].set_index("N")
        cells = [
            f"{mine.loc[n, 'band']} / {mine.loc[n, 'interval']} ({mine.loc[n, 'decided']}) "
            f"of {mine.loc[n, 'densities']}"
            for n in used
        ]
        every = "yes" if mine["clears"].all() else "no"
        lines.append(
            f"| {j.form.text} | {j.rms():.3f} | {j.coverage():.0%} | "
            + " | ".join(cells)
            + f" | {every} |"
        )
    if "xi_lost" in table:
        lines += [
            "",
            "## What following the law costs",
            "",
            "Xi lost at a left-out size's transition densities: Xi* held out (k* chosen on two "
            "of a point's three seeds, Xi read on the third) minus the map's mean Xi at the "
            "law's k (rounded; linear in k between the k run): mean / largest (< 0: the law's "
            "k did better than the held-out k*, within the noise of 3 seeds).",
            "",
            "| form | " + " | ".join(f"N = {n}" for n in used) + " |",
            "|---|" + "---|" * len(used),
        ]
        for j in judged:
            lost = table[table["form"] == j.form.name].groupby("N")["xi_lost"]
            mean, worst = lost.mean(), lost.max()
            lines.append(
                f"| {j.form.text} | "
                + " | ".join(f"{mean[n]:+.3f} / {worst[n]:+.3f}" for n in used)
                + " |"
            )
    lines += [
        "",
        f"Adopted (the one-standard-error rule on the held-out mean squared error): "
        f"**{adopted.form.text}**, fitted on every size: `{fit.formula()}` (residual s = "
        f"{fit.s:.3f} in log k*, {fit.dof} degrees of freedom). Written to law.json.",
    ]
    lines += _interval_lines(table[table["form"] == adopted.form.name])
    if decided is not None:
        lines += _paired_lines(decided, args)
    return "\n".join(lines) + "\n"


def _interval_lines(adopted: pd.DataFrame) -> list[str]:
    """The report's section on the adopted form's interval misses, against k*'s interval."""
    missed = adopted[adopted["interval_miss"]]
    lines = [
        "",
        "## The adopted form's interval misses, against k*'s own interval",
        "",
        "At a left-out size, k* outside the law's 95 % prediction interval: **misses** where "
        "k*'s own 95 % bootstrap interval (each point's 3 seeds resampled, the argmax taken "
        "anew) lies outside it too, **undecided** where the two intervals meet.",
        "",
    ]
    if missed.empty:
        return [*lines, "None: the law's interval holds k* at every left-out density."]
    lines += [
        "| N | rho | k* (95 %) | the law's k (95 %) | verdict |",
        "|---|---|---|---|---|",
    ]
    for r in missed.itertuples():
        lines.append(
            f"| {r.N} | {r.rho:.4g} | {r.k_star} ({r.k_star_low:.0f}..{r.k_star_high:.0f}) | "
            f"{r.law_k:.1f} ({r.law_low:.1f}..{r.law_high:.1f}) | "
            f"{'misses' if r.interval_decided else 'undecided'} |"
        )
    per = adopted.groupby("N")["interval_decided"].sum()
    worst = per.max()
    lines += [
        "",
        f"Decided misses a size: at most {worst} (N = "
        f"{', '.join(str(n) for n in per.index[per == worst])}); the bar allows {MOST_MISSES}.",
    ]
    return lines


def _paired_lines(decided: pd.DataFrame, args) -> list[str]:
    """The report's section on the adopted form's band misses, decided on paired seeds."""
    counts = decided.groupby("N")["verdict"].value_counts().unstack(fill_value=0)
    lines = [
        "",
        "## The adopted form's band misses on paired seeds",
        "",
        f"Each band miss of the adopted form: Xi(k*) - Xi(the law's k) on the same seeds (those "
        f"of batch/decide.py), with its 95 % interval, judged against {landscape.NEAR_XI}: "
        "**within** (the interval below it: the law's k is near-optimal after all), "
        "**misses** (above it) or undecided; seeds "
        f"{', '.join(map(str, args.stages))} where the interval straddles it, to a standard "
        f"error of {decide.SEM_CAP} (the cap) at most. In paired.csv.",
        "",
        "| N | within / misses / undecided |",
        "|---|---|",
    ]
    for n, row in counts.iterrows():
        lines.append(
            f"| {n} | {row.get('within', 0)} / {row.get('misses', 0)} / {row.get('undecided', 0)} |"
        )
    lines += [
        "",
        "| N | rho | k* | the law's k | Xi(k*) - Xi(law's k) (95 %) | seeds | verdict | stopped |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in decided.itertuples():
        interval = f"{r.shortfall:+.3f} ({r.shortfall_low:+.3f}..{r.shortfall_high:+.3f})"
        lines.append(
            f"| {r.N} | {r.rho:.4g} | {r.k_star} | {r.law_k} | {interval} | {r.seeds} | "
            f"{r.verdict} | {r.stopped} |"
        )
    return lines


def parse(argv: list[str]) -> argparse.Namespace:
    """The command line."""
    parser = cli.Parser(name="law", description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--sizes", type=int, nargs="+", default=list(SIZES),
        help=f"The sizes fitted. Default: {' '.join(map(str, SIZES))}.",
    )  # fmt: skip
    parser.add_argument("--out", type=Path, default=OUT, help=f"Default: {OUT}.")
    parser.add_argument(
        "--partial", action="store_true", help="Fit on sizes whose map is not complete too."
    )
    parser.add_argument(
        "--paired", action="store_true", help="Decide the band misses on paired seeds."
    )
    parser.add_argument(
        "--most-seeds", type=int, default=32, help="The paired seeds' ceiling. Default: 32."
    )
    parser.add_argument("--processes", type=int, help="Worker processes. Default: one per core.")
    parser.add_argument("--no-progress", action="store_true", help="Show no progress bar.")
    args = parser.parse_args(argv)
    if args.processes is not None and args.processes < 1:
        cli.fail("law", f"--processes: got {args.processes}, expected an integer >= 1")
    if args.most_seeds < decide.STAGES[0]:
        cli.fail("law", f"--most-seeds: got {args.most_seeds}, expected >= {decide.STAGES[0]}")
    args.stages = (*(n for n in decide.STAGES if n < args.most_seeds), args.most_seeds)
    unknown = sorted(set(args.sizes) - set(MAPPED))
    if unknown:
        cli.fail("law", f"--sizes: no map of N = {unknown[0]} (mapped: {MAPPED})")
    args.argv = argv
    return args


def main(argv: list[str] | None = None) -> int:
    """Fit, judge, draw and write the report; returns the exit status."""
    args = parse(sys.argv[1:] if argv is None else argv)
    counts = complete_sizes(tuple(args.sizes))
    sizes = []
    for n in args.sizes:
        stored, planned = counts[n]
        if stored < planned and not args.partial:
            print(f"law: N = {n} left out: its map has {stored} of {planned} runs (--partial)")
        elif stored:
            sizes.append(n)
    if len(sizes) < 3:
        cli.fail("law", f"{len(sizes)} sizes with a map, need 3 to leave one out")
    maps = decide.map_runs(MAPS, tuple(sizes))
    ridge, points = landscape.ridge(maps), landscape.points(maps)
    banded = bands(maps, ridge)
    judged = landscape.judge_forms(ridge)
    adopted = landscape.adopt(judged)
    table = misses(judged, banded, points)
    args.out.mkdir(parents=True, exist_ok=True)
    table.to_csv(args.out / "misses.csv", index=False)
    decided = None
    if args.paired:
        decided = decide_paired(maps, table[table["form"] == adopted.form.name], args)
        decided.to_csv(args.out / "paired.csv", index=False)
    fit = adopted.fit
    draw_collapse(banded, fit, args.out / "collapse.png")
    provenance = {"command": "python batch/law.py " + " ".join(args.argv), "sizes": sizes}
    (args.out / "law.json").write_text(json.dumps(landscape.law_record(fit, provenance), indent=1))
    text = report(args, counts, judged, adopted, table, fit, decided)
    (args.out / "report.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
