"""The rules that adapt k against the ridge, decided beyond the noise: paired seeds, intervals.

    python batch/decide.py [--sizes 50 40 30 20 70 100 150 200] [--out docs/decide]
        [--processes P] [--most-seeds 128] [--rules-from docs/adaptive_k/across/finalists.csv ...]
        [--only RULE ...] [--report-only]
    python batch/decide.py --drops [--out docs/drops/decide] ...

At every transition density of each size's map (the ridge's densities with 0.1 <= Xi* <
0.95), five contenders run on the same seeds (``swarm_abm.decide.paired_seed``): the ridge's
k* (chosen on the map's own seeds), the best single fixed k of that N, and the rules
``adaptive_k``, ``law_k`` and ``law_feedback_k`` (the adopted rule) at their defaults (from
k = 10), and with ``--rules-from`` each
rule's best finalist of the search across sizes (batch/fit_adaptive_k.py). Each rule's
shortfall from k* is judged against the bar of its N (0.02 for N = 50, 0.03 for the others)
with its 95 % interval; where the interval straddles the bar, that rule gets more seeds (8,
16, 32, ...), and the ridge's k* and the fixed k with it, until the interval clears the
bar, the difference's standard error is at most 0.005 (the cap) or ``--most-seeds`` is
reached (the ceiling). Xi at k* on those seeds is the unbiased Xi* (fresh seeds: the
map's chose k*).

With ``--drops``, the densities are instead those of both density drops of the drops study
(half of N = 40 lost, or the arena of N = 50 widened by sqrt 2, at T / 2) whose ridge after the
drop is in the transition: every contender runs through the drop and is judged on Xi after it
(recovery included), the ridge's k* after the drop against each rule with the bar 0.02, and
the fixed contender is the ridge's k* before it (the swarm tuned before the drop).

The maps are read from docs/landscape/runs.sqlite (N = 20..50),
docs/landscape_fit/runs.sqlite (N = 70), docs/landscape_unfitted/runs.sqlite (N = 100,
150), docs/landscape_heldout/runs.sqlite (N = 200) and docs/landscape_unseen/runs.sqlite
(N = 300, judged only where ``--sizes`` names it); a size with no map there is skipped
with a line saying so. Everything is stored in
``--out``: the runs (``runs.sqlite``, a sweep store: started again, the study resumes and
reruns nothing), ``comparisons.csv``,
``ridge.csv`` (the ridge with ``xi_star_unbiased`` and ``xi_star_unbiased_sem``) and
``report.md``. Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import argparse
import datetime
import math
import resource
import shlex
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from swarm_abm import cli, decide, drops, landscape, paper, sweep
from swarm_abm.params import MODEL_VERSION, PARAMETERS, STRATEGY, Params

ROOT = Path(__file__).resolve().parent.parent
MAPS = ROOT / "docs"
"""Where each map's store is (``<MAPS>/<figure>/runs.sqlite``, ``swarm_abm.paper.MAPS``)."""
SIZES = (50, 40, 30, 20, *paper.FIT_MAPPED, *paper.UNFITTED_SIZES, *paper.HELDOUT_SIZES)
"""The sizes judged by default: every size mapped, N = 50 first (the strictest bar)."""
RULES = decide.at_defaults((*paper.LANDSCAPE_ADAPTING, "law_feedback_k"))
"""The rules judged by default, at their defaults: the landscape's and the adopted rule
(``law_feedback_k``'s own defaults, ``swarm_abm.params.LAW_FEEDBACK_K_DEFAULTS``)."""
STEPS = paper.PAPER_STEPS
OUT = Path("runs") / "decide"


def parse(argv: list[str]) -> argparse.Namespace:
    """The command line."""
    parser = cli.Parser(name="decide", description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--sizes", type=int, nargs="+", default=list(SIZES), help=f"Default: {SIZES}."
    )
    parser.add_argument("--out", type=Path, default=OUT, help=f"Default: {OUT}.")
    parser.add_argument("--processes", type=int, help="Worker processes. Default: one per core.")
    parser.add_argument(
        "--most-seeds",
        type=int,
        default=decide.STAGES[-1],
        help=f"The ceiling of seeds per density. Default: {decide.STAGES[-1]}.",
    )
    parser.add_argument(
        "--rules-from",
        type=Path,
        nargs="+",
        metavar="CSV",
        help="Also judge the best finalist of each rule in these finalists.csv "
        "(batch/fit_adaptive_k.py), named RULE (learned); not where it is the defaults.",
    )
    parser.add_argument(
        "--only",
        nargs="+",
        metavar="RULE",
        help="Judge only these rules, named as the report names them (adaptive_k, law_k, "
        "'bounded (learned)', ...). Default: every rule.",
    )
    parser.add_argument(
        "--drops",
        action="store_true",
        help="Judge the rules after both density drops (the drops study's densities), "
        "not at the sizes' transitions.",
    )
    parser.add_argument("--report-only", action="store_true", help="Run nothing; write the report.")
    parser.add_argument("--no-progress", action="store_true", help="Show no progress bar.")
    args = parser.parse_args(argv)
    args.argv = list(argv)  # the report's command line
    if args.processes is not None and args.processes < 1:
        cli.fail("decide", f"--processes: got {args.processes}, expected an integer >= 1")
    if args.most_seeds < decide.STAGES[0]:
        cli.fail("decide", f"--most-seeds: got {args.most_seeds}, expected >= {decide.STAGES[0]}")
    if any(n < 2 for n in args.sizes):
        cli.fail("decide", f"--sizes: got {args.sizes}, expected swarm sizes >= 2")
    args.stages = (*(s for s in decide.STAGES if s < args.most_seeds), args.most_seeds)
    args.rules = dict(RULES)
    for path in args.rules_from or ():
        try:
            learned = learned_rules(pd.read_csv(path))
        except (OSError, ValueError, KeyError) as error:
            cli.fail("decide", f"--rules-from: cannot read {path}: {error}")
        if twice := sorted(set(learned) & set(args.rules)):
            cli.fail("decide", f"--rules-from: {path} names {', '.join(map(repr, twice))} again")
        args.rules |= learned
    if args.only is not None:
        unknown = [name for name in args.only if name not in args.rules]
        if unknown:
            known = ", ".join(repr(name) for name in args.rules)
            cli.fail("decide", f"--only: no rule {', '.join(map(repr, unknown))}; rules: {known}")
        args.rules = {name: args.rules[name] for name in args.rules if name in args.only}
    return args


def learned_rules(finalists: pd.DataFrame) -> dict[str, dict]:
    """Each rule's best finalist (the lowest score on fresh seeds) as a rule to judge.

    A rule whose best finalist is its defaults (``defaults`` true) is left out: the search
    learned nothing there, and its defaults are a strategy of their own, judged as such.

    ``finalists``: batch/fit_adaptive_k.py's finalists.csv (columns ``rule``, ``score``,
    ``strategy``, ``defaults`` and the rule's constants).

    Raises:
        KeyError: if a column is missing.
        ValueError: if a constant is not a valid value of its parameter.
    """
    out = {}
    for name, rows in finalists.groupby("rule", sort=False):
        best = rows.sort_values("score").iloc[0]
        if best["defaults"]:
            continue
        fields = [c for c in rows.columns if c in PARAMETERS and c != "strategy"]
        constants = {c: _as_kind(c, best[c]) for c in fields if pd.notna(best[c])}
        # The search ran from the fields' defaults, not a strategy's own (Strategy.defaults)
        rule = {"strategy": best["strategy"], **STRATEGY[best["strategy"]].field_defaults()}
        rule |= constants
        Params(**rule)  # a bad constant: refused here, with its name
        out[f"{name} (learned)"] = rule
    return out


def _as_kind(name: str, value):
    """A constant read from a CSV, as its parameter's kind (a whole float as an integer)."""
    value = value.item() if isinstance(value, np.generic) else value  # a text one is a str
    if PARAMETERS[name].kind is int and isinstance(value, float) and value.is_integer():
        return int(value)
    return value


def judge_all(
    table: pd.DataFrame, envs: list[decide.Environment], rules: decide.Rules, stages
) -> list[decide.Judged]:
    """Every rule at every environment on the stored paired runs."""
    return [j for env in envs for j in decide.judge(table, env, rules, STEPS, stages)]


def run(args: argparse.Namespace) -> int:
    """Run the study stage by stage, then write its tables and report."""
    if args.drops:
        maps, envs = None, decide.drop_environments(STEPS)
    else:
        sizes = tuple(args.sizes)
        maps = decide.map_runs(MAPS, sizes, STEPS)
        have = set(maps["N"].unique())
        for n in sizes:
            if n not in have:
                print(f"decide: N = {n}: no map at T = {STEPS:,} under {MAPS}")
        envs = decide.environments(maps, tuple(n for n in sizes if n in have))
    if not envs:
        cli.fail("decide", "no transition density to judge: run the maps first")
    store = sweep.Store(args.out / "runs.sqlite")
    start, cpu_start, ran = time.perf_counter(), _cpu(), 0

    def wanted(table: pd.DataFrame) -> list[sweep.Run]:
        judged = judge_all(table, envs, args.rules, args.stages)
        return decide.wanted_runs(judged, args.rules, STEPS)

    if not args.report_only:
        ran = decide.run_stages(store, wanted, args.processes, not args.no_progress)
    judged = judge_all(store.table(), envs, args.rules, args.stages)
    write(args, maps, envs, judged, ran, time.perf_counter() - start, _cpu() - cpu_start)
    print(f"decide: wrote {args.out / 'report.md'}")
    return 0


def _cpu() -> float:
    """CPU seconds of this process and its finished children."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def comparisons(judged: list[decide.Judged]) -> pd.DataFrame:
    """One row per rule and density: the paired differences and their verdicts."""
    rows = []
    for j in judged:
        e = j.environment
        rows.append(
            {
                **({"drop": e.drop} if e.drop else {}),
                "N": e.N,
                "L": e.L,
                "rho": e.rho,
                "k_star": e.k_star,
                "fixed_k": e.fixed_k,
                "rule": j.rule,
                "bar": e.bar,
                "seeds": j.shortfall.n,
                "xi_star_unbiased": j.ridge.mean,
                "xi_star_unbiased_sem": j.ridge.sem,
                "shortfall": j.shortfall.mean,
                "shortfall_sem": j.shortfall.sem,
                "shortfall_low": j.shortfall.low,
                "shortfall_high": j.shortfall.high,
                "over_fixed": j.over_fixed.mean,
                "over_fixed_sem": j.over_fixed.sem,
                "pairing_gain": j.gain,
                "verdict": j.verdict,
                "stopped": j.reason,
            }
        )
    return pd.DataFrame(rows)


def write(
    args: argparse.Namespace,
    maps: pd.DataFrame | None,
    envs: list[decide.Environment],
    judged: list[decide.Judged],
    ran: int,
    wall: float,
    cpu: float,
) -> None:
    """comparisons.csv, ridge.csv (not after drops) and report.md in ``args.out``."""
    args.out.mkdir(parents=True, exist_ok=True)
    table = comparisons(judged)
    table.to_csv(args.out / "comparisons.csv", index=False)
    ridge_ = None
    if maps is not None:
        fresh = sweep.Store(args.out / "runs.sqlite").table()
        fresh = fresh[(fresh["strategy"] == Params().strategy) & (fresh["steps"] == STEPS)]
        ridge_ = decide.unbiased_ridge(landscape.ridge(maps), fresh)
        ridge_ = ridge_[landscape.in_transition(ridge_)]
        ridge_.to_csv(args.out / "ridge.csv", index=False)
    draw(table, args.out / "shortfalls.png", args.drops)
    (args.out / "report.md").write_text(report(args, envs, table, ridge_, ran, wall, cpu))


def draw(table: pd.DataFrame, path: Path, drops_: bool = False) -> None:
    """Each rule's shortfall with its 95 % interval at every density, the bar drawn.

    One panel per size (or drop), rho (or rho after the drop) on a log axis; a density not
    yet run on two seeds is left out.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from swarm_abm import figures

    shown = table[table["seeds"] > 1]
    if shown.empty:
        path.unlink(missing_ok=True)  # no stale figure beside the report
        return
    key = "drop" if drops_ else "N"
    groups = list(shown.groupby(key, sort=False))
    columns = min(len(groups), 4)
    rows = math.ceil(len(groups) / columns)
    fig, axes = plt.subplots(
        rows, columns, figsize=(3.6 * columns, 3.0 * rows), squeeze=False, layout="constrained"
    )
    rules = list(dict.fromkeys(shown["rule"]))
    for ax, (name, part) in zip(axes.flat, groups, strict=False):
        for i, rule in enumerate(rules):
            mine = part[part["rule"] == rule]
            shift = 1 + 0.012 * (i - (len(rules) - 1) / 2)  # side by side, in log rho
            y = mine["shortfall"].to_numpy(float)
            error = [y - mine["shortfall_low"], mine["shortfall_high"] - y]
            ax.errorbar(mine["rho"] * shift, y, yerr=error, fmt="o", ms=3, capsize=1.5,
                        lw=0.8, color=f"C{i}", label=rule)  # fmt: skip
        ax.axhline(float(part["bar"].iloc[0]), color="k", ls="--", lw=0.8)
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set(xscale="log", xlabel="rho after the drop" if drops_ else "rho")
        before = f"{name}, N = {part['N'].iloc[0]} before the drop"
        ax.set_title(before if drops_ else f"N = {name}", fontsize=9)
    for ax in axes.flat[len(groups) :]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("Xi(k*) - Xi(rule)")
    axes.flat[0].legend(fontsize=6.5, loc="upper left")
    fig.suptitle(
        "Each rule's shortfall from the ridge's k* on paired seeds (95 % intervals; dashed: "
        "the bar)",
        fontsize=9,
    )
    figures.readable_log_axes(fig)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(
    args: argparse.Namespace,
    envs: list[decide.Environment],
    table: pd.DataFrame,
    ridge_: pd.DataFrame | None,
    ran: int,
    wall: float,
    cpu: float,
) -> str:
    """The study's report in Markdown (``ridge_``: the unbiased ridge, None after drops)."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    stored = len(sweep.Store(args.out / "runs.sqlite").keys())
    command = "python batch/decide.py " + shlex.join(args.argv)
    where = "after both density drops" if args.drops else "against the ridge"
    lines = [
        f"# The rules that adapt k {where}, on paired seeds: report",
        "",
        f"- command: {command.strip()}",
        f"- date: {now}",
        f"- model version: {MODEL_VERSION}",
        f"- T (steps): {STEPS}; engine: fast; preset: {paper.KFAMILY_PRESET}",
        f"- paired runs stored: {stored}; run by this command: {ran} in {wall / 60:.1f} min "
        f"wall, {cpu / 60:.1f} min CPU",
        f"- seeds per density: stages {', '.join(map(str, args.stages))}; cap: standard "
        f"error of a difference <= {decide.SEM_CAP}",
        "",
    ]
    if args.drops:
        lines += _drops_lines()
    else:
        lines += _ridge_lines(ridge_)
    if (args.out / "shortfalls.png").exists():
        lines += ["![shortfalls](shortfalls.png)", ""]
    lines += _shared(envs[0], args.rules)
    for rule in args.rules:
        lines += _rule_section(table[table["rule"] == rule], rule, args.drops)
    lines += _allocation(table, args.rules)
    return "\n".join(lines) + "\n"


def _drops_lines() -> list[str]:
    """What the drops' comparisons are."""
    return [
        "## The drops",
        "",
        "At every density of both drops of the drops study (docs/drops) whose ridge after the "
        "drop is in the transition: (a) N = 40 loses half its trackers after step 50,000, so "
        "the 20 that remain are at a point of N = 20's map; (b) the arena of N = 50 widens by "
        "sqrt 2 after step 50,000, onto a width of N = 50's map. Every contender runs through "
        "the drop and is judged on Xi' (Xi over the steps after the drop, recovery "
        "included). The ridge contender is the fixed k* of the ridge after the drop (the "
        "post-drop ridge, run through the same drop on the same seeds); the fixed one is "
        f"the k* before it (the swarm tuned before the drop). The bar: within {drops.TOLERANCE} "
        "of the ridge contender.",
        "",
    ]


def _ridge_lines(ridge_: pd.DataFrame) -> list[str]:
    """The unbiased ridge: the synthetic check, and the winner's curse measured."""
    check = decide.synthetic_check()
    lines = [
        "## The unbiased ridge",
        "",
        "k* is chosen on the map's 3 seeds; Xi* is measured at that k* on the paired seeds "
        "(fresh: the map never ran them). The map's own Xi* (the largest of its means) sits "
        "above it by the winner's curse.",
        "",
        f"On a landscape with a known optimum (`decide.synthetic_check`: {check.trials:,} "
        "trials, 15 k, 3 map seeds, 8 fresh seeds, noise 0.04 a run): the map's maximum is "
        f"{check.naive_bias:+.4f} above the true best on average; the fresh estimate is "
        f"{check.unbiased_bias:+.4f} +- {check.unbiased_bias_sem:.4f} from the true Xi at the "
        f"chosen k*, and its 95 % interval holds it in {check.coverage:.1%} of trials. "
        f"Choosing k* on noisy means costs {check.selection_loss:.4f} of true Xi on average "
        "(the fresh estimate measures what the chosen k* gives, not the unknown best). "
        "Without fresh runs, the map's own seeds held out one at a time "
        f"(`landscape.held_out_best`, the maps' ridge tables) are {check.held_out_bias:+.4f} "
        f"+- {check.held_out_bias_sem:.4f} from it, and their 95 % interval holds it in "
        f"{check.held_out_coverage:.1%} of trials (3 folds: a rough interval).",
        "",
    ]
    measured = ridge_[ridge_["xi_star_unbiased_n"] > 0]
    if not measured.empty:
        lift = measured["xi_star"] - measured["xi_star_unbiased"]
        lines += [
            f"Over the {len(measured)} densities measured, the map's Xi* is "
            f"{lift.mean():+.4f} above the unbiased one on average "
            f"(standard error {lift.std(ddof=1) / math.sqrt(len(lift)):.4f}; largest "
            f"{lift.max():+.3f}).",
            "",
        ]
    return lines


def _shared(env: decide.Environment, rules: decide.Rules) -> list[str]:
    """What the contenders share at one seed: the start and the target's first steps."""
    contenders = list(env.contenders(rules).values())
    seed = decide.paired_seed(contenders[0], 0)
    same = decide.shared_start(seed, *contenders, steps=5000)
    start = "the same start" if same["start"] else "different starts (a bug)"
    return [
        "## What the paired seeds share",
        "",
        f"At N = {env.N}, rho = {env.rho:.4g}, replicate 0 (seed {seed}), the {len(contenders)} "
        f"contenders have {start}, and the target's path is the same for "
        f"{same['same_path_steps']:,} steps (of 5,000 compared): after that it draws its "
        "waypoints from a stream their trackers have drawn from differently. Each rule's "
        "section gives the share of the variance that pairing removed over the whole run.",
        "",
    ]


def _rule_section(part: pd.DataFrame, rule: str, drops_: bool = False) -> list[str]:
    """One rule's verdicts, per size (or, with ``drops_``, per drop)."""
    fixed, rho = ("k* before", "rho'") if drops_ else ("the fixed k", "rho")
    lines = [
        f"## {rule} " + ("after the drops" if drops_ else "against the ridge"),
        "",
        "Shortfall: Xi at k* minus the rule's Xi on the same seeds (> 0: below the ridge); over "
        f"{fixed}: the rule's Xi minus "
        + ("Xi at the k* before the drop" if drops_ else "the best single fixed k's")
        + ". A mean over densities averages each density's paired difference (its error from "
        "theirs; the seeds shown are the fewest any density had).",
        "",
    ]
    if part.empty:
        return [*lines, "No densities judged.", ""]
    lines += [
        f"| {'drop' if drops_ else 'N'} | densities | within the bar | misses it | undecided | "
        "stopped at the cap / ceiling | mean shortfall | worst shortfall (interval) | "
        f"over {fixed}, mean |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for n, every in part.groupby("drop" if drops_ else "N", sort=False):
        rows = every[every["seeds"] > 1]
        if rows.empty:
            lines.append(f"| {n} | {len(every)} | no paired runs yet | | | | | | |")
            continue
        worst = rows.loc[rows["shortfall"].idxmax()]
        over, mean = _average(rows, "over_fixed"), _average(rows, "shortfall")
        counts = rows["verdict"].value_counts()
        stops = rows["stopped"].value_counts()
        # A study under way: the means are over the densities with runs, so say how many.
        judged = len(every) if len(rows) == len(every) else f"{len(rows)} of {len(every)}"
        lines.append(
            f"| {n} | {judged} | {counts.get('within', 0)} | {counts.get('misses', 0)} | "
            f"{counts.get('undecided', 0)} | {stops.get('cap', 0)} / {stops.get('ceiling', 0)} | "
            f"{mean.text()} | {worst['shortfall']:+.3f} ({worst['shortfall_low']:+.3f}.."
            f"{worst['shortfall_high']:+.3f}) at {rho} = {worst['rho']:.4g} | {over.text()} |"
        )
    gain = part["pairing_gain"].dropna()
    if not gain.empty:
        quartiles = f"{gain.quantile(0.25):.0%}..{gain.quantile(0.75):.0%}"
        lines += [
            "",
            f"Pairing the seeds removed {gain.median():.0%} of the shortfall's variance "
            f"(median over densities; quartiles {quartiles}).",
        ]
    return [*lines, ""]


def _average(rows: pd.DataFrame, column: str) -> decide.Difference:
    """The average over densities of a column of paired differences, with its error."""
    return decide.mean_of(
        [
            decide.Difference.from_moments(mean, sem, n)
            for mean, sem, n in zip(rows[column], rows[f"{column}_sem"], rows["seeds"], strict=True)
        ]
    )


def _allocation(table: pd.DataFrame, rules: decide.Rules) -> list[str]:
    if table.empty:
        return []
    per_density = table.groupby(["N", "L"]).agg(
        seeds=("seeds", "max"),
        rules=("seeds", "sum"),
        k_star=("k_star", "first"),
        fixed_k=("fixed_k", "first"),
    )
    # k* and the fixed k (one contender where they are the same k) run the most seeds any
    # rule of the density has; each rule its own.
    shared = 2 - (per_density["k_star"] == per_density["fixed_k"])
    used = int((per_density["seeds"] * shared + per_density["rules"]).sum())
    most = int(per_density["seeds"].max())
    equal = int((most * (shared + len(rules))).sum())
    return [
        "## Runs used",
        "",
        f"{used:,} paired runs over {len(per_density)} densities (the ridge's k* and the fixed "
        f"k where it is another k, on the seeds of the density's most demanding rule; each of "
        f"{len(rules)} rules on its own); an equal allocation giving every contender of every "
        f"density the {most} seeds the most demanding one got would take {equal:,}.",
        "",
    ]


def main(argv: list[str] | None = None) -> int:
    """The command line's entry point."""
    args = parse(sys.argv[1:] if argv is None else argv)
    np.seterr(all="ignore")
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
