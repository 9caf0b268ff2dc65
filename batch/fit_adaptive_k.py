"""Learn the constants of the strategies that adapt k, against the k-rho map's ridge.

    python batch/fit_adaptive_k.py [--strategy adaptive_k law_k] [--trials 96] [--batch 8]
        [--steps 50000] [--seeds 1] [--finalists 3] [--out docs/adaptive_k/search]
        [--map docs/landscape/runs.sqlite] [--processes P]

The fitting set is N = 50 at every other density of the map's transition (the ridge's
densities with 0.1 <= Xi* < 0.95, ``swarm_abm.landscape.in_transition``: 11 of 22); the
others, and N = 20, 30, 40, are never fitted on (the ``landscape`` figure judges the
adopted constants at all of them). Every candidate starts from k = 10, as in that figure.

The search is Optuna's CMA-ES sampler (a black-box optimiser for noisy objectives) over
each strategy's constants ([`SPACE`][]), started at today's defaults. A candidate's score
is its mean shortfall from the ridge (Xi* of the map at T = 100,000, 3 seeds) plus its worst
one, over the fitting set, from runs of ``--steps`` steps with ``--seeds`` seeds. Every
candidate runs on the same seeds (common random numbers: one seed per density and
replicate, whatever the constants), so two candidates' difference is less noisy than either.
The best ``--finalists`` candidates by that score are judged again at T = 100,000 with 3
seeds of their own (a sweep's seeds: the runs the ``landscape`` figure makes once they are
the defaults), since the best of many noisy scores is biased upwards.

Everything is stored in ``--out``: the Optuna study (``study.sqlite``, one study per
strategy), every run (``runs.sqlite``, a sweep store), and ``report.md`` (the fitting set,
the budget: candidates, runs and CPU time; the best candidates; the finalists). Started
again, it resumes: candidates asked but not scored are scored from the stored runs first,
then the search asks only for the trials still missing; runs already stored are not rerun.
Run the map first (``phase_sweep.py --figure landscape``).
"""

from __future__ import annotations

import argparse
import math
import resource
import sys
import time
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import optuna
import pandas as pd

from swarm_abm import Params, decide, landscape, paper, sweep
from swarm_abm.claims import runs_of
from swarm_abm.params import MODEL_VERSION

N = 50
FINAL_STEPS = paper.PAPER_STEPS
FINAL_SEEDS = 3
SEARCH_SEED = 1
"""The base seed of the search's runs (the sweeps' own is 0: the finalists' runs)."""
ROOT = Path(__file__).resolve().parent.parent
MAP = ROOT / "docs" / "landscape" / "runs.sqlite"
OUT = ROOT / "docs" / "adaptive_k" / "search"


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


SPACE: dict[str, dict[str, Range]] = {
    # k_adapted_for stays "explorers" (a choice, which CMA-ES does not search; the runs
    # that chose it are in docs/beyond.md).
    "adaptive_k": {
        "theta_target": Range(0.2, 0.95),
        "k_gain": Range(0.0, 250.0),
        "k_window": Range(200, 20_000, log=True, integer=True),
    },
    "law_k": {
        "law_scale": Range(0.05, 5.0, log=True),
        "law_exponent": Range(-1.5, 0.0),
        "law_window": Range(100, 20_000, log=True, integer=True),
    },
}
"""Each strategy's constants and where they are searched."""


def fitting_set(map_store: Path) -> pd.DataFrame:
    """The ridge of N = 50 at every other transition density of the map (rows of ``ridge``).

    Raises:
        SystemExit: (status 2) if the map lacks N = 50's k sweeps.
    """
    base = Params.preset(paper.KFAMILY_PRESET)
    table = runs_of(sweep.Store(map_store).table(), base)
    maps = table[
        (table["steps"] == FINAL_STEPS) & (table["N"] == N) & (table["strategy"] == base.strategy)
    ]
    maps = landscape.k_sweeps(maps)
    if maps.empty:
        sys.exit(f"fit_adaptive_k: no N = {N} k sweeps at T = {FINAL_STEPS:,} in {map_store}")
    ridge = landscape.ridge(maps, resamples=1)
    return ridge[landscape.in_transition(ridge)].iloc[::2].reset_index(drop=True)


def candidate(strategy: str, constants: dict[str, float]) -> Params:
    """The defaults with ``strategy`` and its ``constants``, from ``paper.ADAPTING_START_K``."""
    k = paper.ADAPTING_START_K
    return Params.preset(paper.KFAMILY_PRESET, strategy=strategy, k=k, **constants)


def search_runs(params: Params, fitting: pd.DataFrame, steps: int, seeds: int) -> list:
    """A candidate's runs: every fitting density, on seeds shared by every candidate."""
    runs = []
    for L in fitting["L"]:
        point = params.replace(L=float(L))
        for r in range(seeds):
            seed = decide.paired_seed(point, r, SEARCH_SEED)
            runs.append(sweep.Run(point, r, seed, steps, "fast"))
    return runs


def final_runs(params: Params, fitting: pd.DataFrame, steps: int, seeds: int) -> list:
    """A finalist's runs (T = 100,000 and 3 seeds by default), with a sweep's own seeds."""
    points = [params.replace(L=float(L)) for L in fitting["L"]]
    return sweep.make_runs(points, seeds, steps)


def score(rows: pd.DataFrame, fitting: pd.DataFrame) -> dict[str, float]:
    """Mean Xi, mean and worst shortfall from the ridge, and the search's score (their sum).

    ``rows``: one candidate's runs at the fitting densities.
    """
    xi = rows.groupby("L")["xi"].mean()
    star = fitting.set_index("L")["xi_star"]
    shortfall = star - xi.reindex(star.index)
    if shortfall.isna().any():
        raise ValueError("score: runs missing at some fitting densities")
    return {
        "xi": float(xi.mean()),
        "mean_shortfall": float(shortfall.mean()),
        "worst_shortfall": float(shortfall.max()),
        "score": float(shortfall.mean() + shortfall.max()),
    }


def run_and_score(
    batch: list[tuple[optuna.trial.FrozenTrial | optuna.Trial, dict[str, float]]],
    strategy: str,
    fitting: pd.DataFrame,
    store: sweep.Store,
    args: argparse.Namespace,
) -> list[dict[str, float]]:
    """Run a batch of candidates together (one pool for all) and score each."""
    per = [search_runs(candidate(strategy, c), fitting, args.steps, args.seeds) for _, c in batch]
    every = [run for runs in per for run in runs]
    sweep.execute(every, store, args.processes, progress=args.progress)
    table = store.table(run.key for run in every)
    return [score(table[table["key"].isin({r.key for r in runs})], fitting) for runs in per]


def cpu_seconds() -> float:
    """CPU time of this process and of its finished workers so far."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def search(strategy: str, fitting: pd.DataFrame, store: sweep.Store, args) -> optuna.Study:
    """Run (or resume) the search of ``strategy``'s constants up to ``args.trials``."""
    space = SPACE[strategy]
    defaults = Params()
    sampler = optuna.samplers.CmaEsSampler(
        x0={name: getattr(defaults, name) for name in space},
        popsize=args.batch,
        seed=0,
        warn_independent_sampling=False,
    )
    study = optuna.create_study(
        study_name=strategy,
        storage=f"sqlite:///{args.out / 'study.sqlite'}",
        sampler=sampler,
        direction="minimize",
        load_if_exists=True,
    )
    if not study.trials:  # the first candidate is the defaults: the search's yardstick
        study.enqueue_trial({name: getattr(defaults, name) for name in space})
    study.set_user_attr("steps", args.steps)
    study.set_user_attr("seeds", args.seeds)
    # Asked before a stop and never told: their runs are stored, so scoring them is cheap.
    stale = [t for t in study.trials if t.state == optuna.trial.TrialState.RUNNING]
    if stale:
        tell(study, [(t, t.params) for t in stale], strategy, fitting, store, args)
    while (done := _complete(study)) < args.trials:
        size = min(args.batch, args.trials - done)
        asked = [study.ask() for _ in range(size)]
        batch = [(t, {name: r.suggest(t, name) for name, r in space.items()}) for t in asked]
        tell(study, batch, strategy, fitting, store, args)
        best = study.best_trial
        print(
            f"{strategy}: {_complete(study)}/{args.trials} candidates; best score "
            f"{best.value:+.4f} at {_constants(best.params)}",
            flush=True,
        )
    return study


def tell(study, batch, strategy, fitting, store, args) -> None:
    """Score a batch of asked trials and tell the study, with their CPU time."""
    start = cpu_seconds()
    results = run_and_score(batch, strategy, fitting, store, args)
    used = (cpu_seconds() - start) / len(batch)
    for (trial, _), result in zip(batch, results, strict=True):
        for name, value in result.items():
            study._storage.set_trial_user_attr(trial._trial_id, name, value)
        study._storage.set_trial_user_attr(trial._trial_id, "cpu_seconds", used)
        study.tell(trial.number, result["score"])


def _complete(study: optuna.Study) -> int:
    return sum(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials)


def _constants(params: dict[str, float]) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in params.items())


def judge(
    strategy: str, study: optuna.Study, fitting: pd.DataFrame, store: sweep.Store, args
) -> pd.DataFrame:
    """The finalists at T = 100,000 with 3 seeds, sorted by that score: the first is adopted.

    The best ``args.finalists`` distinct candidates of the search, and the defaults it
    started from (the incumbent: a search must beat it at full scale, not in its own noisy
    proxy).
    """
    trials = sorted(
        (t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE),
        key=lambda t: t.value,
    )
    finalists, seen = [], set()
    for t in trials:
        key = tuple(sorted(t.params.items()))
        if key not in seen:
            seen.add(key)
            finalists.append(t)
        if len(finalists) == args.finalists:
            break
    incumbent = min(trials, key=lambda t: t.number)
    if incumbent not in finalists:
        finalists.append(incumbent)
    per = [
        final_runs(candidate(strategy, t.params), fitting, args.final_steps, args.final_seeds)
        for t in finalists
    ]
    sweep.execute([r for runs in per for r in runs], store, args.processes, progress=args.progress)
    table = store.table(r.key for runs in per for r in runs)
    rows = []
    for t, runs in zip(finalists, per, strict=True):
        result = score(table[table["key"].isin({r.key for r in runs})], fitting)
        rank = trials.index(t) + 1
        rows.append({"strategy": strategy, "search_rank": rank, **t.params, **result})
    return pd.DataFrame(rows).sort_values("score", ignore_index=True)


def report(studies, finals: pd.DataFrame, fitting: pd.DataFrame, args, wall: float) -> str:
    """The search's report (Markdown)."""
    lines = [
        "# Learning the constants of the strategies that adapt k",
        "",
        f"- command: python batch/fit_adaptive_k.py {' '.join(sys.argv[1:])}".rstrip(),
        f"- date: {datetime.now(UTC):%Y-%m-%d %H:%M} UTC; model version {MODEL_VERSION}",
        f"- fitting set: N = {N}, the {len(fitting)} densities of every other transition "
        "density of the map (docs/landscape/runs.sqlite): rho = "
        + ", ".join(f"{r:.4g}" for r in fitting["rho"]),
        f"- the ridge there (Xi*, map at T = {FINAL_STEPS:,}, 3 seeds): mean "
        f"{fitting['xi_star'].mean():.3f}; k* = {', '.join(map(str, fitting['k_star']))}",
        f"- search: Optuna {optuna.__version__} CMA-ES (population {args.batch}, started at "
        f"the defaults), runs of T = {args.steps:,} with {args.seeds} seed(s) per density "
        "(common random numbers); score = mean + worst shortfall from Xi* (lower is better)",
        f"- finalists: the best {args.finalists} by score, judged at T = "
        f"{args.final_steps:,} with {args.final_seeds} seeds of their own",
        f"- wall time of this invocation: {wall / 60:.1f} min",
        "",
        "## Budget",
        "",
        "| strategy | candidates | search runs | search CPU | finalist runs |",
        "|---|---|---|---|---|",
    ]
    for strategy, study in studies.items():
        done = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
        cpu = sum(t.user_attrs.get("cpu_seconds", math.nan) for t in done)
        lines.append(
            f"| {strategy} | {len(done)} | {len(done) * len(fitting) * args.seeds} | "
            f"{cpu / 60:.1f} min | {args.finalists * len(fitting) * args.final_seeds} |"
        )
    for strategy, study in studies.items():
        names = list(SPACE[strategy])
        done = sorted(
            (t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE),
            key=lambda t: t.value,
        )
        lines += [
            "",
            f"## {strategy}: the best candidates of the search (T = {args.steps:,})",
            "",
            "| trial | " + " | ".join(names) + " | mean Xi | mean shortfall | worst | score |",
            "|---" * (len(names) + 5) + "|",
        ]
        for t in done[:10]:
            a = t.user_attrs
            values = " | ".join(f"{t.params[n]:.4g}" for n in names)
            lines.append(
                f"| {t.number} | {values} | {a['xi']:.3f} | {a['mean_shortfall']:+.3f} | "
                f"{a['worst_shortfall']:+.3f} | {t.value:+.3f} |"
            )
        first = [t for t in done if t.number == min(u.number for u in study.trials)]
        for t in first:
            lines.append(
                f"\nThe first trial ({t.number}) is the defaults the search started from "
                f"({_constants(t.params)}): score {t.value:+.3f}."
            )
        mine = finals[finals["strategy"] == strategy]
        lines += [
            "",
            f"## {strategy}: the finalists at T = {args.final_steps:,}, {args.final_seeds} seeds",
            "",
            f"The best {args.finalists} of the search and the defaults it started from (rank "
            f"{mine['search_rank'].max()} or better), on seeds of their own; the first row, "
            "the best score here, is the one to adopt.",
            "",
            "| search rank | "
            + " | ".join(names)
            + " | mean Xi | mean shortfall | worst | score |",
            "|---" * (len(names) + 5) + "|",
        ]
        for _, row in mine.iterrows():
            values = " | ".join(f"{row[n]:.4g}" for n in names)
            lines.append(
                f"| {row['search_rank']} | {values} | {row['xi']:.3f} | "
                f"{row['mean_shortfall']:+.3f} | {row['worst_shortfall']:+.3f} | "
                f"{row['score']:+.3f} |"
            )
    return "\n".join(lines) + "\n"


def main() -> int:
    """Search, judge the finalists and write the report; returns the exit status."""
    parser = argparse.ArgumentParser(
        description="Learn the constants of the strategies that adapt k against the map's "
        "ridge (N = 50, every other transition density), with Optuna's CMA-ES; resumable."
    )
    parser.add_argument(
        "--strategy", nargs="+", default=list(SPACE), choices=list(SPACE),
        help=f"The strategies whose constants are learned. Default: {' '.join(SPACE)}.",
    )  # fmt: skip
    parser.add_argument(
        "--trials", type=int, default=96, help="Candidates per strategy. Default: 96."
    )
    parser.add_argument(
        "--batch", type=int, default=8, help="CMA-ES population, run together. Default: 8."
    )
    parser.add_argument(
        "--steps", type=int, default=50_000, help="T of a search run. Default: 50000."
    )
    parser.add_argument(
        "--seeds", type=int, default=1, help="Seeds per density in the search. Default: 1."
    )
    parser.add_argument(
        "--finalists", type=int, default=3, help="Candidates judged at full scale. Default: 3."
    )
    parser.add_argument(
        "--final-steps", type=int, default=FINAL_STEPS,
        help=f"T of a finalist's runs. Default: {FINAL_STEPS}.",
    )  # fmt: skip
    parser.add_argument(
        "--final-seeds", type=int, default=FINAL_SEEDS,
        help=f"Seeds per density of a finalist. Default: {FINAL_SEEDS}.",
    )  # fmt: skip
    parser.add_argument(
        "--out", type=Path, default=OUT, help=f"The search's folder. Default: {OUT}."
    )
    parser.add_argument("--map", type=Path, default=MAP, help=f"The map's store. Default: {MAP}.")
    parser.add_argument(
        "--processes", type=int, default=None, help="Worker processes. Default: one per core."
    )
    parser.add_argument(
        "--no-progress", dest="progress", action="store_false", help="No progress bars."
    )
    args = parser.parse_args()
    for name in ("trials", "batch", "steps", "seeds", "finalists", "final_steps", "final_seeds"):
        if getattr(args, name) < 1:
            option = name.replace("_", "-")
            parser.error(f"--{option}: got {getattr(args, name)}, expected an integer >= 1")
    if not args.map.exists():
        parser.error(f"--map: no store at {args.map} (run phase_sweep.py --figure landscape)")
    start = time.perf_counter()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    args.out.mkdir(parents=True, exist_ok=True)
    fitting = fitting_set(args.map)
    store = sweep.Store(args.out / "runs.sqlite")
    print(f"fitting set: N = {N}, rho = {', '.join(f'{r:.4g}' for r in fitting['rho'])}")
    studies = {s: search(s, fitting, store, args) for s in args.strategy}
    finals = pd.concat([judge(s, studies[s], fitting, store, args) for s in args.strategy])
    finals.to_csv(args.out / "finalists.csv", index=False)
    text = report(studies, finals, fitting, args, time.perf_counter() - start)
    (args.out / "report.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
