"""Learn the constants of the rules that adapt k on two swarm sizes at once, seeds in stages.

    python batch/fit_adaptive_k.py [--rule adaptive_k law_k law_prior ...] [--sizes 30 70]
        [--trials 32] [--batch 8] [--most-seeds 8] [--finalists 3] [--final-seeds 8]
        [--out docs/adaptive_k/across] [--processes P]

The fitting set is the transition of each fit size's map (the ridge's densities with
0.1 <= Xi* < 0.95), at most ``DENSITIES_PER_SIZE`` of them spread evenly: N = 30 from the
landscape's map, N = 70 from its own (``paper.FIT_SIZES``; run ``phase_sweep.py --figure
landscape --figure landscape_fit`` first). Every other size mapped (N = 20, 40, 50, 100,
150) is one the fit never sees: ``batch/decide.py`` judges the rules there.

A rule ([`RULES`][]) is a strategy and which of its constants are learned (the others
fixed): the two rules of today (``adaptive_k``, ``law_k``) and those of ``law_feedback_k``
(the law as a prior with feedback, k a fraction of N, a set point that follows rho_L, a
ceiling on k as a fraction of N - 1 or of the law's plateau). The search is Optuna's CMA-ES
over a rule's constants, its first trial the defaults. A candidate's score is its mean
shortfall from the ridge plus its worst one, over the fitting set, from runs at the paper's
T = 100,000 (a shorter T ranked candidates backwards: the search of docs/adaptive_k/search),
on seeds every candidate shares (common random numbers). Seeds come in stages, 1, 2, 4 and 8
per density (the multi-fidelity: successive halving, [`kept`][], keeps the better half of
the candidates at each stage), so a score at one stage is the same quantity as at the last,
with more noise. The best ``--finalists`` candidates that reached the last stage, and the
rule's defaults, are judged again on ``--final-seeds`` seeds of their own (a sweep's seeds),
since the best of many noisy scores is biased upwards; the report gives each with its
standard error, and the rank correlation of the first stage's scores with the last's (how
well the cheap stage ranks).

Everything is stored in ``--out``: the Optuna studies (``study.sqlite``, one per rule), every
run (``runs.sqlite``, a sweep store), ``finalists.csv`` and ``report.md``. Started again, it
resumes: candidates asked but not told are scored from the stored runs first, and runs
already stored are not rerun. Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import optuna
import pandas as pd
from scipy import stats

from swarm_abm import Params, cli, decide, landscape, paper, sweep
from swarm_abm.params import LAW_FEEDBACK_K_DEFAULTS, MODEL_VERSION, STRATEGY

STEPS = paper.PAPER_STEPS
SEED_STAGES = (1, 2, 4, 8)
"""Seeds per density at each stage of a candidate (the pruner's steps)."""
DENSITIES_PER_SIZE = 8
SEARCH_SEED = 1
"""The base seed of the search's runs (the sweeps' own is 0: the finalists' runs)."""
ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "adaptive_k" / "across"


@dataclass(frozen=True)
class Range:
    """One constant's search range: low..high, on a log scale or not, integer or not."""

    low: float
    high: float
    log: bool = False
    integer: bool = False

    def suggest(self, trial: optuna.Trial, name: str) -> float | int:
        """The trial's value of ``name``."""
        if self.integer:
            return trial.suggest_int(name, int(self.low), int(self.high), log=self.log)
        return trial.suggest_float(name, self.low, self.high, log=self.log)


@dataclass(frozen=True)
class Rule:
    """A rule to learn: a strategy, the constants searched and those held fixed.

    Attributes:
        strategy: the strategy (``swarm_abm.params.STRATEGY``).
        doc: one line on what the rule is.
        space: each learned constant's range.
        fixed: constants held at a value other than the default.
        start: where the search starts, where not at the defaults.
    """

    strategy: str
    doc: str
    space: dict[str, Range]
    fixed: dict[str, float | str] = field(default_factory=dict)
    start: dict[str, float] = field(default_factory=dict)

    def constants(self, learned: dict[str, float]) -> dict[str, float | str]:
        """Every constant this rule sets: the fixed ones and the learned ``learned``."""
        return {**self.fixed, **learned}

    def first(self) -> dict[str, float]:
        """The constants the search starts from (its yardstick, the search's trial 0)."""
        defaults = Params()
        return {n: self.start.get(n, getattr(defaults, n)) for n in self.space}


_WINDOW = Range(200, 20_000, log=True, integer=True)
_LAW = {"law_scale": Range(0.05, 5.0, log=True), "law_exponent": Range(-1.5, 0.0)}
_FEEDBACK = {"law_gain": Range(0.0, 4.0), "theta_target": Range(0.2, 0.95)}
RULES: dict[str, Rule] = {
    "adaptive_k": Rule(
        "adaptive_k",
        "adaptive_k: k anchored on k_start, steered by the exploring fraction heard",
        {"theta_target": Range(0.2, 0.95), "k_gain": Range(0.0, 250.0), "k_window": _WINDOW},
    ),
    "law_k": Rule(
        "law_k",
        "law_k: the law of k* at the tracker's own rho_L",
        {**_LAW, "law_window": _WINDOW},
    ),
    "law_prior": Rule(
        "law_feedback_k",
        "the law as a prior, the exploring fraction heard as its correction",
        {**_LAW, **_FEEDBACK, "law_window": _WINDOW},
    ),
    "fraction_of_N": Rule(
        "law_feedback_k",
        "k a fraction of N (the law with b = 0), steered by the exploring fraction heard",
        {"law_scale": Range(0.02, 1.0, log=True), **_FEEDBACK, "law_window": _WINDOW},
        fixed={"law_exponent": 0.0},
        start={"law_scale": 0.3},
    ),
    "set_point": Rule(
        "law_feedback_k",
        "the law with feedback, its set point following rho_L as Theta* follows rho",
        {**_LAW, **_FEEDBACK, "theta_slope": Range(-0.2, 0.2), "law_window": _WINDOW},
    ),
    "bounded": Rule(
        "law_feedback_k",
        "the law with feedback, k at most a fraction k_cap of N - 1",
        {**_LAW, **_FEEDBACK, "k_cap": Range(0.2, 1.0), "law_window": _WINDOW},
    ),
    "plateau": Rule(
        "law_feedback_k",
        "the law with feedback, k at most a fraction k_cap of the law's plateau A N^c",
        {**_LAW, **_FEEDBACK, "k_cap": Range(0.2, 1.0), "law_window": _WINDOW},
        fixed={"k_ceiling": "plateau"},
    ),
    "count": Rule(
        "law_feedback_k",
        "the adopted rule, its law's k at most a count falling with rho_L, k at least a floor",
        {
            "count_cap": Range(8.0, 300.0, log=True),
            "count_exponent": Range(0.3, 3.0),
            "k_floor": Range(1.0, 15.0),
        },
        fixed=dict(LAW_FEEDBACK_K_DEFAULTS),
        # Probes at N = 200, rho = 0.055 (2 seeds, 20,000 steps): 38 (rho_L / 0.05)^-1.5
        # with a floor of 10 held k near 29 and Xi near 0.92, the adopted rule 52 and 0.83.
        start={"count_cap": 38.0, "count_exponent": 1.5, "k_floor": 10.0},
    ),
}
"""Every rule the search learns, by name."""


def fitting_set(sizes: tuple[int, ...]) -> pd.DataFrame:
    """The ridge at the fit sizes' transition densities (rows of ``landscape.ridge``).

    At most [`DENSITIES_PER_SIZE`][] per size, spread evenly over its transition.

    Raises:
        SystemExit: (status 2) if a size has no map with a transition.
    """
    maps = decide.map_runs(ROOT / "docs", sizes)
    ridge = landscape.ridge(maps, resamples=1) if not maps.empty else maps
    parts = []
    for n in sizes:
        part = ridge[ridge["N"] == n] if not ridge.empty else ridge
        part = part[landscape.in_transition(part)] if not part.empty else part
        if part.empty:
            cli.fail("fit_adaptive_k", f"no transition of N = {n} in a map (run its map first)")
        take = np.unique(np.linspace(0, len(part) - 1, DENSITIES_PER_SIZE).round().astype(int))
        parts.append(part.iloc[take])
    return pd.concat(parts, ignore_index=True)


def candidate(rule: Rule, learned: dict[str, float], n: int, L: float) -> Params:
    """The rule's strategy with ``learned`` at (N, L), from ``paper.ADAPTING_START_K``.

    Its other constants are the fields' defaults, not the strategy's own
    (``Strategy.defaults``, which this search found): the search stays what it was.
    """
    return Params.preset(
        paper.KFAMILY_PRESET,
        strategy=rule.strategy,
        k=paper.ADAPTING_START_K,
        N=n,
        L=L,
        **STRATEGY[rule.strategy].field_defaults() | rule.constants(learned),
    )


def search_runs(rule: Rule, learned: dict, fitting: pd.DataFrame, seeds: int) -> list:
    """A candidate's runs: every fitting density, replicates 0..seeds-1 on shared seeds."""
    runs = []
    for row in fitting.itertuples():
        point = candidate(rule, learned, int(row.N), float(row.L))
        for r in range(seeds):
            seed = decide.paired_seed(point, r, SEARCH_SEED)
            runs.append(sweep.Run(point, r, seed, STEPS, "fast"))
    return runs


def final_runs(rule: Rule, learned: dict, fitting: pd.DataFrame, seeds: int) -> list:
    """A finalist's runs on seeds of its own (a sweep's), every fitting density."""
    points = [candidate(rule, learned, int(r.N), float(r.L)) for r in fitting.itertuples()]
    return sweep.make_runs(points, seeds, STEPS)


def score(rows: pd.DataFrame, fitting: pd.DataFrame) -> dict[str, float]:
    """Mean Xi, mean and worst shortfall from the ridge, and the score (their sum).

    With the mean shortfall's standard error over the replicates (paired across densities).
    ``rows``: one candidate's runs at the fitting densities (columns N, L, xi, replicate).
    """
    star = fitting.set_index(["N", "L"])["xi_star"]
    xi = rows.groupby(["N", "L"])["xi"].mean().reindex(star.index)
    if xi.isna().any():
        raise ValueError("score: runs missing at some fitting densities")
    shortfall = star - xi
    # The mean shortfall of each replicate over the densities: the replicates share seeds
    # across densities only by chance, so they are independent draws of the mean.
    star_of_row = star.reindex(pd.MultiIndex.from_frame(rows[["N", "L"]])).to_numpy()
    per_replicate = (star_of_row - rows["xi"]).groupby(rows["replicate"].to_numpy()).mean()
    sem = per_replicate.std(ddof=1) / math.sqrt(len(per_replicate))
    return {
        "xi": float(xi.mean()),
        "mean_shortfall": float(shortfall.mean()),
        "mean_shortfall_sem": float(sem),
        "worst_shortfall": float(shortfall.max()),
        "score": float(shortfall.mean() + shortfall.max()),
    }


def cpu_seconds() -> float:
    """CPU time of this process and of its finished workers so far."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def study_of(name: str, rule: Rule, args: argparse.Namespace) -> optuna.Study:
    """The rule's study (created or resumed), its first trial the rule's defaults."""
    # CMA-ES starts at the middle of the ranges (its x0 is deprecated since Optuna 4.9); the
    # defaults are trial 0, the yardstick every finalist is judged beside.
    sampler = optuna.samplers.CmaEsSampler(
        popsize=args.batch,
        seed=0,
        consider_pruned_trials=True,  # a pruned score is the same quantity, noisier
        warn_independent_sampling=False,
    )
    study = optuna.create_study(
        study_name=name,
        storage=f"sqlite:///{args.out / 'study.sqlite'}",
        sampler=sampler,
        direction="minimize",
        load_if_exists=True,
    )
    if not study.trials:
        study.enqueue_trial(rule.first())
    return study


def stages(study, batch, rule, fitting, store, args, reported=None) -> None:
    """Score a batch of asked trials stage by stage; tell each when pruned or complete.

    At each stage the trials still in run their seeds together (one pool), report their
    score at that many seeds, and successive halving drops the worse half ([`kept`][]).
    ``reported``: per trial number, the stages it reported before a stop (resumed, it
    scores them again from the same stored runs, the same score, and reports only the rest).
    """
    reported = reported or {}
    alive = list(batch)
    last: dict[int, float] = {}
    spent: dict[int, float] = dict.fromkeys((t.number for t, _ in batch), 0.0)
    for seeds in (s for s in SEED_STAGES if s <= args.most_seeds):
        if not alive:
            break
        per = [search_runs(rule, learned, fitting, seeds) for _, learned in alive]
        every = [run for runs in per for run in runs]
        start = cpu_seconds()
        sweep.execute(every, store, args.processes, progress=args.progress)
        share = (cpu_seconds() - start) / len(alive)
        table = store.table(run.key for run in every)
        for (trial, _), runs in zip(alive, per, strict=True):
            result = score(table[table["key"].isin({r.key for r in runs})], fitting)
            if seeds not in reported.get(trial.number, ()):
                trial.report(result["score"], seeds)
            last[trial.number] = result["score"]
            spent[trial.number] += share
            for name, value in {**result, "cpu_seconds": spent[trial.number]}.items():
                trial.set_user_attr(name if name == "cpu_seconds" else f"{name}@{seeds}", value)
        # Every candidate of the batch has reported before any is judged, so each is ranked
        # against all of them (Optuna's pruner ranks one against those that asked before it:
        # the first of a batch would always go on).
        reached = [
            t.intermediate_values[seeds]
            for t in study.get_trials(deepcopy=False)
            if seeds in t.intermediate_values
        ]
        still = []
        for trial, learned in alive:
            if seeds < args.most_seeds and not kept(last[trial.number], reached):
                study.tell(trial, state=optuna.trial.TrialState.PRUNED)
            else:
                still.append((trial, learned))
        alive = still
    for trial, _ in alive:
        study.tell(trial, last[trial.number])


def kept(value: float, reached: list[float]) -> bool:
    """Successive halving: whether a score is in the better half of those at its stage.

    ``reached``: every score at that stage so far, this one among them (lower is better).
    """
    ranked = sorted(reached)
    return value <= ranked[max(len(ranked) // 2, 1) - 1]


def search(name: str, fitting: pd.DataFrame, store: sweep.Store, args) -> optuna.Study:
    """Run (or resume) the search of rule ``name`` up to ``args.trials`` told trials."""
    rule = RULES[name]
    study = study_of(name, rule, args)
    # Asked before a stop and never told: their runs are stored, so scoring them is cheap.
    stale = [t for t in study.trials if t.state == optuna.trial.TrialState.RUNNING]
    if stale:
        batch = [(optuna.Trial(study, t._trial_id), t.params) for t in stale]
        done = {t.number: set(t.intermediate_values) for t in stale}
        stages(study, batch, rule, fitting, store, args, done)
    while (done := _told(study)) < args.trials:
        asked = [study.ask() for _ in range(min(args.batch, args.trials - done))]
        batch = [(t, {n: r.suggest(t, n) for n, r in rule.space.items()}) for t in asked]
        stages(study, batch, rule, fitting, store, args)
        best = study.best_trial
        print(
            f"{name}: {_told(study)}/{args.trials} candidates; best score "
            f"{best.value:+.4f} at {_constants(best.params)}",
            flush=True,
        )
    return study


def _told(study: optuna.Study) -> int:
    told = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.PRUNED)
    return sum(t.state in told for t in study.trials)


def _complete(study: optuna.Study) -> list:
    done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    return sorted(done, key=lambda t: t.value)


def _constants(params: dict[str, float]) -> str:
    return ", ".join(f"{k} = {_value(v)}" for k, v in params.items())


def _value(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:.4g}"


def judge(name: str, study: optuna.Study, fitting, store, args) -> pd.DataFrame:
    """The finalists on seeds of their own, sorted by score: the first is the rule's best.

    The best ``args.finalists`` distinct candidates that reached the last stage, and the
    rule's defaults (trial 0: a search must beat them on fresh seeds, not in its own noisy
    proxy), whether pruned or not.
    """
    rule = RULES[name]
    finalists, seen = [], set()
    for t in _complete(study):
        key = tuple(sorted(t.params.items()))
        if key not in seen:
            seen.add(key)
            finalists.append(t)
        if len(finalists) == args.finalists:
            break
    first = min(study.trials, key=lambda t: t.number)
    if first not in finalists and first.state.is_finished():
        finalists.append(first)
    per = [final_runs(rule, t.params, fitting, args.final_seeds) for t in finalists]
    sweep.execute([r for runs in per for r in runs], store, args.processes, progress=args.progress)
    table = store.table(r.key for runs in per for r in runs)
    rows = []
    for t, runs in zip(finalists, per, strict=True):
        result = score(table[table["key"].isin({r.key for r in runs})], fitting)
        stage = max(t.intermediate_values)
        rows.append(
            {
                "rule": name,
                "strategy": rule.strategy,
                "trial": t.number,
                "defaults": t.number == first.number,
                "search_score": t.intermediate_values[stage],
                "search_seeds": stage,
                "first_stage_score": t.intermediate_values[SEED_STAGES[0]],
                **rule.constants(t.params),
                **result,
            }
        )
    return pd.DataFrame(rows).sort_values("score", ignore_index=True)


def _spearman(a, b) -> float:
    """Spearman's rank correlation of two samples; NaN below 3 pairs."""
    return float(stats.spearmanr(a, b).statistic) if len(a) >= 3 else math.nan


def rank_agreement(study: optuna.Study, finals: pd.DataFrame) -> dict[str, float]:
    """Spearman's rank correlation of the first stage's scores with later ones.

    ``last_stage``: over the candidates that reached the last stage, their first-stage score
    against their last-stage score; ``finalists``: the finalists' first-stage score against
    their score on fresh seeds. NaN where fewer than 3 candidates.
    """
    done = _complete(study)
    return {
        "last_stage": _spearman(
            [t.intermediate_values[SEED_STAGES[0]] for t in done], [t.value for t in done]
        ),
        "last_stage_n": len(done),
        "finalists": _spearman(finals["first_stage_score"], finals["score"]),
        "finalists_n": len(finals),
    }


def pooled_agreement(finals: pd.DataFrame, column: str) -> tuple[float, float, float]:
    """Spearman's rank correlation of ``column`` with the fresh score over every finalist.

    Every rule's finalists together (a rule has too few to rank on its own), with a 95 %
    bootstrap interval (finalists resampled in pairs, seed 0). NaN below 3 finalists.
    """
    x, y = finals[column].to_numpy(float), finals["score"].to_numpy(float)
    r = _spearman(x, y)
    if math.isnan(r):
        return r, math.nan, math.nan
    interval = stats.bootstrap(
        (x, y),
        lambda a, b: stats.spearmanr(a, b).statistic,
        paired=True,
        vectorized=False,
        n_resamples=2000,
        method="percentile",
        rng=np.random.default_rng(0),
    ).confidence_interval
    return r, float(interval.low), float(interval.high)


def report(studies, finals: pd.DataFrame, fitting: pd.DataFrame, args, wall: float) -> str:
    """The search's report (Markdown)."""
    sizes = ", ".join(str(n) for n in args.sizes)
    lines = [
        "# The rules that adapt k, learned on two swarm sizes at once",
        "",
        f"- command: python batch/fit_adaptive_k.py {' '.join(args.argv)}".rstrip(),
        f"- date: {datetime.now(UTC):%Y-%m-%d %H:%M} UTC; model version {MODEL_VERSION}",
        f"- fitting set: N = {sizes}, {len(fitting)} transition densities of their maps (at "
        f"most {DENSITIES_PER_SIZE} per size, spread evenly): "
        + "; ".join(
            f"N = {n}: rho = " + ", ".join(f"{r:.4g}" for r in part["rho"])
            for n, part in fitting.groupby("N")
        ),
        f"- the ridge there (Xi* of the maps, T = {STEPS:,}, 3 seeds): mean "
        f"{fitting['xi_star'].mean():.3f}",
        f"- search: Optuna {optuna.__version__} CMA-ES (population {args.batch}; trial 0 "
        "each rule's defaults), successive halving over seeds: "
        + ", ".join(str(s) for s in SEED_STAGES if s <= args.most_seeds)
        + f" seeds per density at T = {STEPS:,} (common random numbers); score = mean + "
        "worst shortfall from Xi* (lower is better)",
        f"- finalists: the best {args.finalists} of the last stage and the defaults, on "
        f"{args.final_seeds} seeds of their own",
        f"- wall time of this invocation: {wall / 60:.1f} min",
        "",
        "## The rules, each at its best finalist on fresh seeds",
        "",
        "| rule | what it is | candidates (pruned) | CPU | mean shortfall | worst | score "
        "| first stage ranks the last (Spearman, n) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, study in studies.items():
        told = [t for t in study.trials if t.state.is_finished()]
        pruned = sum(t.state == optuna.trial.TrialState.PRUNED for t in told)
        cpu = sum(t.user_attrs.get("cpu_seconds", 0.0) for t in told)
        mine = finals[finals["rule"] == name]
        best = mine.iloc[0]
        agree = rank_agreement(study, mine)
        lines.append(
            f"| {name} | {RULES[name].doc} | {len(told)} ({pruned}) | {cpu / 3600:.1f} h | "
            f"{best['mean_shortfall']:+.3f} ± {best['mean_shortfall_sem']:.3f} | "
            f"{best['worst_shortfall']:+.3f} | {best['score']:+.3f} | "
            f"{agree['last_stage']:.2f} ({agree['last_stage_n']}) |"
        )
    first, last = (pooled_agreement(finals, c) for c in ("first_stage_score", "search_score"))
    lines += [
        "",
        f"Over all {len(finals)} finalists, the proxies rank the fresh scores (Spearman, 95 % "
        f"bootstrap interval): the first stage's scores ({SEED_STAGES[0]} seed a density) "
        f"{first[0]:.2f} ({first[1]:.2f}..{first[2]:.2f}), the search's last scores "
        f"{last[0]:.2f} ({last[1]:.2f}..{last[2]:.2f}).",
    ]
    for name in studies:
        names = [*RULES[name].fixed, *RULES[name].space]
        mine = finals[finals["rule"] == name]
        agree = rank_agreement(studies[name], mine)
        lines += [
            "",
            f"## {name}: the finalists on {args.final_seeds} fresh seeds",
            "",
            f"{RULES[name].doc}. Rank correlation of the finalists' first-stage scores with "
            f"their fresh ones: {agree['finalists']:.2f} ({agree['finalists_n']} finalists).",
            "",
            "| trial | " + " | ".join(names) + " | search score (seeds) | mean shortfall "
            "| worst | score |",
            "|---" * (len(names) + 5) + "|",
        ]
        for _, row in mine.iterrows():
            values = " | ".join(_value(row[n]) for n in names)
            mark = " (defaults)" if row["defaults"] else ""
            lines.append(
                f"| {row['trial']}{mark} | {values} | {row['search_score']:+.3f} "
                f"({row['search_seeds']}) | {row['mean_shortfall']:+.3f} ± "
                f"{row['mean_shortfall_sem']:.3f} | {row['worst_shortfall']:+.3f} | "
                f"{row['score']:+.3f} |"
            )
    return "\n".join(lines) + "\n"


def parse(argv: list[str]) -> argparse.Namespace:
    """The command line."""
    parser = cli.Parser(name="fit_adaptive_k", description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--rule", nargs="+", default=list(RULES), choices=list(RULES),
        help=f"The rules learned. Default: {' '.join(RULES)}.",
    )  # fmt: skip
    parser.add_argument(
        "--sizes", type=int, nargs="+", default=list(paper.FIT_SIZES),
        help=f"The sizes fitted on together. Default: {' '.join(map(str, paper.FIT_SIZES))}.",
    )  # fmt: skip
    parser.add_argument("--trials", type=int, default=32, help="Candidates per rule. Default: 32.")
    parser.add_argument("--batch", type=int, default=8, help="CMA-ES population. Default: 8.")
    parser.add_argument(
        "--most-seeds", type=int, default=SEED_STAGES[-1],
        help=f"The last stage's seeds per density. Default: {SEED_STAGES[-1]}.",
    )  # fmt: skip
    parser.add_argument("--finalists", type=int, default=3, help="Judged again. Default: 3.")
    parser.add_argument(
        "--final-seeds", type=int, default=8, help="A finalist's fresh seeds. Default: 8."
    )
    parser.add_argument("--out", type=Path, default=OUT, help=f"Default: {OUT}.")
    parser.add_argument("--processes", type=int, help="Worker processes. Default: one per core.")
    parser.add_argument(
        "--no-progress", dest="progress", action="store_false", help="No progress bars."
    )
    args = parser.parse_args(argv)
    for name in ("trials", "batch", "most_seeds", "finalists", "final_seeds", "processes"):
        value = getattr(args, name)
        if value is not None and value < 1:
            parser.error(f"--{name.replace('_', '-')}: got {value}, expected an integer >= 1")
    if args.most_seeds not in SEED_STAGES:
        parser.error(f"--most-seeds: got {args.most_seeds}, expected one of {SEED_STAGES}")
    for n in args.sizes:
        if n < 2:
            parser.error(f"--sizes: got {n}, expected swarm sizes >= 2")
    args.sizes = tuple(args.sizes)
    args.argv = argv
    return args


def main(argv: list[str]) -> int:
    """Search, judge the finalists and write the report; returns the exit status."""
    args = parse(argv)
    start = time.perf_counter()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    fitting = fitting_set(args.sizes)
    args.out.mkdir(parents=True, exist_ok=True)
    store = sweep.Store(args.out / "runs.sqlite")
    print(f"fitting set: {len(fitting)} densities of N = {', '.join(map(str, args.sizes))}")
    studies = {name: search(name, fitting, store, args) for name in args.rule}
    finals = pd.concat([judge(n, studies[n], fitting, store, args) for n in args.rule])
    finals.to_csv(args.out / "finalists.csv", index=False)
    text = report(studies, finals, fitting, args, time.perf_counter() - start)
    (args.out / "report.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
