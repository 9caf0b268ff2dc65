"""Decisions beyond the noise: paired seeds, intervals, and more seeds where undecided.

A bar such as "adaptive_k is within 0.02 of the ridge" is judged on means of a few noisy
runs. Two things make such a judgement unsafe, and this module answers each:

- **The winner's curse.** The ridge's Xi* is the largest of 10-20 noisy means, so it sits
  above the true best. Here k* is chosen on the map's seeds and Xi* is measured at that k*
  on fresh seeds ([`unbiased_ridge`][]): an unbiased estimate of what a swarm run at the
  chosen k* gets, with its standard error. [`synthetic_check`][] measures the bias of both
  estimates and the coverage of the interval on a landscape whose optimum is known.
- **Noise in a comparison.** Two contenders (a rule and the ridge's k*, say) are run on the
  same seeds ([`paired_seed`][]: common random numbers), and the bar is judged on their
  paired difference with its standard error and 95 % interval ([`Difference`][]). Where
  the interval straddles the bar, more seeds are run ([`seeds_wanted`][]), until it clears
  the bar or the standard error reaches [`SEM_CAP`][].

What pairing can share is what the model draws before the contenders differ: the start
(every tracker, the target, its heading and first waypoint are drawn first) and the
target's path until its first new waypoint after the contenders' trackers first make a
different number of draws (one stream serves both: docs/model.md, "Random draws"). Over
T = 100,000 steps that is a small part of a run. [`shared_start`][] checks it; the variance
pairing removes is measured by [`pairing_gain`][], not assumed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from . import landscape, phases
from .params import STRATEGY, Params
from .sweep import Run, Store, execute, run_seed

LEVEL = 0.95
"""The confidence level of every interval here."""
SEM_CAP = 0.005
"""Seeds are added to a comparison until its interval clears the bar or the standard error
of its difference is at most this (the cap: the report says where it was reached)."""
STAGES = (8, 16, 32, 64, 128)
"""The seeds a comparison has after each stage: doubled while it is undecided."""
CONTENDER_FIELDS = ("k", "strategy", *sorted({f for s in STRATEGY.values() for f in s.fields}))
"""The fields in which contenders at one environment may differ; a paired seed ignores
them, so every contender at the same environment and replicate gets the same seed."""


PAIRED_BASE_SEED = 2
"""The base seed of the paired runs: the sweeps' is 0 (the map's seeds), the search's of
batch/fit_adaptive_k.py 1, so the paired runs are fresh seeds for both."""


def environment(params: Params) -> Params:
    """What contenders at one environment share: ``params`` with their fields reset.

    The fields of [`CONTENDER_FIELDS`][] take their defaults (k at most N - 1, for a swarm
    smaller than the default k); N, L, the target and the preset's other fields stay.
    """
    defaults = Params()
    reset = {f: getattr(defaults, f) for f in CONTENDER_FIELDS}
    return params.replace(**reset | {"k": min(defaults.k, params.N - 1)})


def paired_seed(params: Params, replicate: int, base_seed: int = PAIRED_BASE_SEED) -> int:
    """The seed of replicate ``replicate`` at the [`environment`][] of ``params``.

    The same for every contender there (any k, strategy or strategy constant), different
    for another replicate, environment or ``base_seed``: a sweep's seed
    ([`swarm_abm.sweep.run_seed`][]) of the environment, so stable across processes and
    machines.
    """
    return run_seed(environment(params), replicate, base_seed)


@dataclass(frozen=True)
class Difference:
    """A paired difference of two contenders on the same seeds, judged against a bar.

    Attributes:
        mean: the mean of ``a - b`` over the seeds.
        sem: its standard error (NaN with one seed).
        n: the seeds.
        low: the lower end of its [`LEVEL`][] interval (Student's t).
        high: the upper end.
    """

    mean: float
    sem: float
    n: int
    low: float
    high: float

    @classmethod
    def of(cls, a: Any, b: Any | None = None) -> Difference:
        """The difference ``a - b`` of paired samples (or of ``a`` alone: its mean).

        Raises:
            ValueError: if the samples are empty or of different lengths.
        """
        a = np.asarray(a, float)
        d = a if b is None else a - np.asarray(b, float)
        if b is not None and np.shape(b) != a.shape:
            raise ValueError(f"paired samples: got lengths {a.size} and {np.size(b)}")
        if d.size == 0:
            raise ValueError("paired samples: got none, expected at least one")
        return cls.from_moments(float(d.mean()), _sem(d), d.size)

    @classmethod
    def none(cls) -> Difference:
        """The difference before any seed is run: NaN, its interval unbounded."""
        return cls(math.nan, math.nan, 0, -math.inf, math.inf)

    @classmethod
    def from_moments(cls, mean: float, sem: float, n: int) -> Difference:
        """The difference of a mean and its standard error over ``n`` seeds."""
        if n < 2 or not math.isfinite(sem):
            return cls(mean, math.nan, n, -math.inf, math.inf)
        half = stats.t.ppf(0.5 + LEVEL / 2, n - 1) * sem
        return cls(mean, sem, n, mean - half, mean + half)

    def verdict(self, bar: float) -> str:
        """``"below"`` (the interval lies below the bar), ``"above"`` or ``"undecided"``."""
        if self.high < bar:
            return "below"
        if self.low > bar:
            return "above"
        return "undecided"

    def judged(self, bar: float) -> str:
        """A shortfall: ``within`` the bar (its interval below), ``misses`` or ``undecided``."""
        return {"below": "within", "above": "misses"}.get(self.verdict(bar), "undecided")

    def capped(self) -> bool:
        """Whether its standard error has reached [`SEM_CAP`][] (no more seeds are added)."""
        return math.isfinite(self.sem) and self.sem <= SEM_CAP

    def text(self) -> str:
        """``+0.012 +- 0.004 (-0.001..+0.020, 16 seeds)``."""
        if not math.isfinite(self.sem):
            return f"{self.mean:+.3f} ({self.n} seed)"
        interval = f"{self.low:+.3f}..{self.high:+.3f}"
        return f"{self.mean:+.3f} +- {self.sem:.3f} ({interval}, {self.n} seeds)"


def _sem(values: np.ndarray) -> float:
    return float(values.std(ddof=1) / math.sqrt(values.size)) if values.size > 1 else math.nan


def mean_of(differences: list[Difference]) -> Difference:
    """The average of independent differences (one per density), with its standard error.

    Its interval takes the fewest seeds among them as the degrees of freedom (conservative).

    Raises:
        ValueError: for no differences.
    """
    if not differences:
        raise ValueError("mean_of: got no differences")
    mean = float(np.mean([d.mean for d in differences]))
    sem = math.sqrt(sum(d.sem**2 for d in differences)) / len(differences)
    return Difference.from_moments(mean, sem, min(d.n for d in differences))


def seeds_wanted(difference: Difference, bar: float, stages: tuple[int, ...] = STAGES) -> int:
    """The seeds a comparison should have: its own if decided or capped, else the next stage.

    A comparison with fewer seeds than the first stage gets the first stage. Past the last
    stage nothing more is asked (the report says the comparison stopped there).
    """
    if difference.n < stages[0]:
        return stages[0]
    if difference.verdict(bar) != "undecided" or difference.capped():
        return difference.n
    return next((s for s in stages if s > difference.n), difference.n)


def stop_reason(difference: Difference, bar: float, stages: tuple[int, ...] = STAGES) -> str:
    """Why a comparison has the seeds it has.

    ``decided`` (its interval clears the bar), ``cap`` (its standard error is at
    [`SEM_CAP`][]), ``ceiling`` (the last stage) or ``running`` (more seeds are wanted).
    """
    if difference.n >= stages[0] and difference.verdict(bar) != "undecided":
        return "decided"
    if difference.n >= stages[0] and difference.capped():
        return "cap"
    return "ceiling" if seeds_wanted(difference, bar, stages) == difference.n else "running"


def pairing_gain(a: Any, b: Any) -> float:
    """The share of the variance of ``a - b`` that pairing the seeds removes.

    Unpaired, the difference of two means of n seeds each has variance (var a + var b) / n;
    paired, var(a - b) / n. The gain is 1 - var(a - b) / (var a + var b): 0 when the two
    contenders' results are independent, near 1 when the seed decides most of them.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(1 - np.var(a - b, ddof=1) / (np.var(a, ddof=1) + np.var(b, ddof=1)))


def shared_start(seed: int, *contenders: Params, steps: int = 200) -> dict[str, Any]:
    """What two or more contenders share at one seed: the start, and the target's path.

    Args:
        seed: the seed every contender is run with.
        *contenders: their parameters (the same environment).
        steps: how far the target's path is compared.

    Returns:
        ``start`` (True: every tracker, the target and its waypoint start where the first
        contender's do), ``same_path_steps`` (the steps over which the target's position is
        the same for every contender, up to ``steps``).
    """
    from .model import SwarmModel  # the model only where this check runs

    models = [SwarmModel.from_params(p, seed=seed, engine="fast") for p in contenders]

    def target(m: SwarmModel) -> np.ndarray:
        return m.target_state.position.copy()

    def start_of(m: SwarmModel) -> np.ndarray:
        return np.concatenate([m.space.agent_positions.ravel(), m.target_state.waypoint])

    start = all(np.array_equal(start_of(m), start_of(models[0])) for m in models[1:])
    same = 0
    for step in range(steps):
        for m in models:
            m.step()
        if not all(np.array_equal(target(m), target(models[0])) for m in models[1:]):
            break
        same = step + 1
    return {"start": start, "same_path_steps": same}


def unbiased_ridge(ridge_: pd.DataFrame, fresh: pd.DataFrame) -> pd.DataFrame:
    """The ridge with Xi* measured on fresh seeds at the k* its own seeds chose.

    Args:
        ridge_: [`swarm_abm.landscape.ridge`][] of the map (k* chosen on the map's seeds).
        fresh: runs at (N, L, k*) on seeds the map did not use (columns ``N``, ``L``,
            ``k``, ``xi``), fixed-k runs of the map's strategy only.

    Returns:
        ``ridge_`` with ``xi_star_unbiased`` (the fresh runs' mean Xi at k*),
        ``xi_star_unbiased_sem`` and ``xi_star_unbiased_n`` (NaN and 0 where no fresh run
        is at k*). These replace the held-out estimate of the same name that
        [`swarm_abm.landscape.ridge`][] gives from the map's own seeds: where no fresh run
        is at k*, the column is NaN rather than a mix of the two estimates.
    """
    out = ridge_.copy()
    groups = {key: rows["xi"].to_numpy(float) for key, rows in fresh.groupby(["N", "L", "k"])}
    mean, sem, n = [], [], []
    for row in out.itertuples():
        values = groups.get((row.N, row.L, row.k_star), np.empty(0))
        mean.append(float(values.mean()) if values.size else math.nan)
        sem.append(_sem(values))
        n.append(values.size)
    return out.assign(xi_star_unbiased=mean, xi_star_unbiased_sem=sem, xi_star_unbiased_n=n)


@dataclass(frozen=True)
class SyntheticCheck:
    """The two estimates of Xi* on a landscape with a known optimum, over many trials.

    Attributes:
        trials: the landscapes drawn.
        naive_bias: the mean of (the largest of the map's means) - (the true best Xi).
        unbiased_bias: the mean of (the fresh estimate) - (the true Xi at the chosen k*).
        unbiased_bias_sem: its standard error over the trials.
        selection_loss: the mean of (the true best Xi) - (the true Xi at the chosen k*): what
            choosing k* on noisy means costs, which the fresh estimate does not hide.
        coverage: how often the fresh estimate's [`LEVEL`][] interval holds the true Xi at
            the chosen k*.
        held_out_bias: the mean of (the map's own held-out estimate,
            [`swarm_abm.landscape.held_out_best`][]) - (the true Xi at the chosen k*): no
            fresh run, the map's seeds only.
        held_out_bias_sem: its standard error over the trials.
        held_out_coverage: how often the held-out estimate's [`LEVEL`][] interval (Student's,
            on its folds) holds the true Xi at the chosen k*.
    """

    trials: int
    naive_bias: float
    unbiased_bias: float
    unbiased_bias_sem: float
    selection_loss: float
    coverage: float
    held_out_bias: float
    held_out_bias_sem: float
    held_out_coverage: float


def synthetic_check(
    trials: int = 20_000,
    ks: int = 15,
    map_seeds: int = 3,
    fresh_seeds: int = 8,
    noise: float = 0.04,
    seed: int = 0,
) -> SyntheticCheck:
    """Draw map and fresh seeds on a known landscape and score the two estimates of Xi*.

    The landscape is a ridge like the map's near its optimum: ``ks`` values of k evenly
    spaced in log k (x from -1 to 1), the true Xi 0.3 - 0.05 (x - x*)^2, the optimum x*
    drawn anew each trial in -0.8..0.8; each run adds independent Normal noise of standard
    deviation ``noise`` (the map's seed-to-seed spread at Xi ~ 0.3 is 0.02-0.05).

    Args:
        trials: landscapes drawn.
        ks: k compared.
        map_seeds: runs per k that choose k* (the map's 3).
        fresh_seeds: fresh runs at the chosen k*.
        noise: each run's standard deviation.
        seed: the check's random seed (the same arguments give the same result).
    """
    rng = np.random.default_rng(seed)
    grid = np.linspace(-1, 1, ks)
    centre = rng.uniform(-0.8, 0.8, (trials, 1))
    truth = 0.3 - 0.05 * (grid - centre) ** 2  # (trials, ks)
    runs = truth[:, None, :] + rng.normal(0, noise, (trials, map_seeds, ks))
    means = runs.mean(axis=1)
    chosen = phases.argmax_k(means, axis=1)
    at_chosen = truth[np.arange(trials), chosen]
    fresh = at_chosen[:, None] + rng.normal(0, noise, (trials, fresh_seeds))
    estimate = fresh.mean(axis=1)
    sem = fresh.std(axis=1, ddof=1) / math.sqrt(fresh_seeds)
    t = stats.t.ppf(0.5 + LEVEL / 2, fresh_seeds - 1)
    naive = means[np.arange(trials), chosen] - truth.max(axis=1)
    unbiased = estimate - at_chosen
    loss = truth.max(axis=1) - at_chosen
    covered = np.abs(unbiased) <= t * sem
    held, held_sem, folds = landscape.held_out_best(runs)
    held_t = stats.t.ppf(0.5 + LEVEL / 2, folds - 1)
    return SyntheticCheck(
        trials,
        float(np.mean(naive)),
        float(unbiased.mean()),
        _sem(unbiased),
        float(np.mean(loss)),
        float(np.mean(covered)),
        float(np.mean(held - at_chosen)),
        _sem(held - at_chosen),
        float(np.mean(np.abs(held - at_chosen) <= held_t * held_sem)),
    )


# -- the study: each rule against the ridge, on paired seeds -------------------------------------

RIDGE = "k*"
"""The contender at the ridge's k* (chosen on the map's seeds): its runs on the paired seeds
are the unbiased Xi* ([`unbiased_ridge`][])."""
FIXED = "fixed k"
"""The contender at the best single fixed k of its N ([`swarm_abm.landscape.fixed_k_loss`][])."""


Rules = Mapping[str, Mapping[str, Any]]
"""The rules a study judges, by name: each a strategy and constants, e.g. ``{"adaptive_k":
{"strategy": "adaptive_k"}}`` (its defaults) or a learned rule's ``{"strategy":
"law_feedback_k", "law_gain": 0.8, ...}``."""


def at_defaults(strategies: Iterable[str]) -> dict[str, dict[str, Any]]:
    """The [`Rules`][] of these strategies at their defaults, each named by its strategy."""
    return {name: {"strategy": name} for name in strategies}


@dataclass(frozen=True)
class Environment:
    """One density of one N's transition, where the contenders meet on paired seeds.

    Or one density of a density drop ([`drop_environments`][]): every contender runs
    through the drop, and is judged on Xi after it.

    Attributes:
        N: the swarm size (before a drop).
        L: the arena's width (as the map ran it; before a drop).
        rho: the density judged at: N / L^2, or the density after a drop.
        k_star: the map's k* there (chosen on the map's own seeds; after a drop, the
            ridge's k* at the density after it).
        fixed_k: the best single fixed k of this N over its transition (before a drop,
            the ridge's k* at the density before it: the swarm tuned before the drop).
        bar: the most a rule may fall short of the ridge ([`swarm_abm.landscape.BAR`][]).
        drop: ``""``, or the drop (a key of ``swarm_abm.paper.DROPS``).
        changes: the drop's parameters, as (field, value) pairs (none without a drop).
    """

    N: int
    L: float
    rho: float
    k_star: int
    fixed_k: int
    bar: float
    drop: str = ""
    changes: tuple[tuple[str, Any], ...] = ()

    @property
    def metric(self) -> str:
        """What the contenders are judged on: ``xi``, or ``xi_after`` after a drop."""
        return "xi_after" if self.drop else "xi"

    def contenders(self, rules: Rules) -> dict[str, Params]:
        """Every contender's parameters: the ridge's k*, the fixed k, and each rule.

        The rules start from ``paper.ADAPTING_START_K``, as the landscape starts them.
        """
        from .paper import ADAPTING_START_K, KFAMILY_PRESET  # the catalogue's constants

        base = Params.preset(KFAMILY_PRESET, N=self.N, L=self.L, **dict(self.changes))
        out = {RIDGE: base.replace(k=self.k_star), FIXED: base.replace(k=self.fixed_k)}
        return out | {
            name: base.replace(k=ADAPTING_START_K, **changes) for name, changes in rules.items()
        }


def environments(map_runs: pd.DataFrame, sizes: tuple[int, ...]) -> list[Environment]:
    """The transition densities of each size of the map, with their k* and fixed k.

    Args:
        map_runs: the map's fixed-k runs (the map's strategy only).
        sizes: the N to take.
    """
    from .landscape import BAR, fixed_k_loss, in_transition, points, ridge

    part = map_runs[map_runs["N"].isin(sizes)]
    if part.empty:
        return []
    ridge_ = ridge(part, resamples=1)  # k* only: its interval is not needed here
    fixed = fixed_k_loss(points(part), ridge_)
    out = []
    for row in ridge_[in_transition(ridge_)].itertuples():
        if row.N in fixed:
            bar = BAR.get(row.N, 0.03)
            out.append(Environment(row.N, row.L, row.rho, row.k_star, fixed[row.N].k, bar))
    return sorted(out, key=lambda e: (sizes.index(e.N), e.rho))


def drop_environments(steps: int, ridge_: pd.DataFrame | None = None) -> list[Environment]:
    """The densities of both drops of the ``drops`` study whose ridge after is in the transition.

    At each, the contenders run the drop as the study's figure runs it (``swarm_abm.paper``'s
    ``drops``, at ``steps``): the ridge's k* after the drop is the ridge contender, the k*
    before it the fixed one, and each is judged on Xi after the drop against
    [`swarm_abm.drops.TOLERANCE`][].

    Args:
        steps: T, which places the drop.
        ridge_: the ridge to read k* from (default: the shipped map's).
    """
    from .drops import TOLERANCE
    from .paper import FIGURES, drop_points
    from .params import EXPANSION_FIELDS, FAILURE_FIELDS

    figure = FIGURES["drops"]
    base = Params.preset(figure.preset)
    out = []
    for panel in figure.panels:
        _, runs = panel.curve_points(False, base, steps)[0]
        point = runs[0]  # every run of the panel has its drop's fields
        changes = tuple(
            (field, getattr(point, field))
            for field in (*FAILURE_FIELDS, *EXPANSION_FIELDS)
            if getattr(point, field) != getattr(base, field)
        )
        for p in drop_points(panel.drop, ridge_):
            if phases.in_transition(p.xi_star):
                env = (p.N, p.L, p.rho_after, p.k_after, p.k_before, TOLERANCE, panel.drop, changes)
                out.append(Environment(*env))
    return out


def map_runs(folder: Path, sizes: tuple[int, ...], steps: int = 100_000) -> pd.DataFrame:
    """The fixed-k runs of every map of ``sizes`` stored under ``folder`` (k sweeps only).

    Args:
        folder: where each map's store is, ``folder/<figure>/runs.sqlite``
            (``swarm_abm.paper.MAPS``); a map not there is left out.
        sizes: the N to take.
        steps: T of the runs taken (the paper's).
    """
    from .claims import runs_of
    from .landscape import k_sweeps
    from .paper import KFAMILY_PRESET, MAPS
    from .sweep import COLUMNS, Store

    base = Params.preset(KFAMILY_PRESET)
    parts = []
    for figure, held in MAPS.items():
        path = Path(folder) / figure / "runs.sqlite"
        if path.exists() and set(held) & set(sizes):
            table = runs_of(Store(path).table(), base)
            keep = (table["steps"] == steps) & (table["strategy"] == base.strategy)
            parts.append(table[keep & table["N"].isin(sizes)])
    table = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=COLUMNS)
    return k_sweeps(table)


def paired_run(params: Params, replicate: int, steps: int) -> Run:
    """Replicate ``replicate`` of a contender, on its environment's paired seed."""
    return Run(params, replicate, paired_seed(params, replicate), steps, "fast")


def paired(
    table: pd.DataFrame, params: Params, seeds: list[int], steps: int, metric: str = "xi"
) -> pd.Series:
    """A contender's Xi (or another ``metric`` of its runs) on the paired seeds stored.

    Args:
        table: a store's rows ([`swarm_abm.sweep.Store.table`][]).
        params: the contender.
        seeds: its environment's paired seeds, replicate 0 first ([`paired_seed`][]).
        steps: T.
        metric: the column read.

    Returns:
        The values by replicate.
    """
    keys = {Run(params, r, seed, steps, "fast").key: r for r, seed in enumerate(seeds)}
    rows = table[table["key"].isin(keys)]
    return pd.Series(rows[metric].to_numpy(float), index=rows["key"].map(keys)).sort_index()


@dataclass(frozen=True)
class Judged:
    """One rule at one environment, on the paired seeds run so far.

    Attributes:
        environment: where.
        rule: the rule's name ([`Rules`][]).
        ridge: Xi at the ridge's k* on the paired seeds (the unbiased Xi*: its mean).
        shortfall: Xi(k*) - Xi(rule), paired; judged against the environment's bar.
        over_fixed: Xi(rule) - Xi(fixed k), paired.
        gain: the share of the shortfall's variance pairing removed ([`pairing_gain`][]).
        reason: why it has the seeds it has ([`stop_reason`][]).
        wanted: the seeds it asks for ([`seeds_wanted`][]).
    """

    environment: Environment
    rule: str
    ridge: Difference
    shortfall: Difference
    over_fixed: Difference
    gain: float
    reason: str
    wanted: int

    @property
    def verdict(self) -> str:
        """``within`` (the interval below the bar), ``misses`` (above it) or ``undecided``."""
        return self.shortfall.judged(self.environment.bar)


def judge(
    table: pd.DataFrame,
    env: Environment,
    rules: Rules,
    steps: int,
    stages: tuple[int, ...] = STAGES,
) -> list[Judged]:
    """Each rule at ``env`` on the paired seeds in ``table`` (the first ``stages[-1]``).

    A rule with fewer than two seeds shared with the ridge's k* is judged on none (NaN)
    and asks for the first stage.
    """
    contenders = env.contenders(rules)
    seeds = [paired_seed(contenders[RIDGE], r) for r in range(stages[-1])]
    xi = {name: paired(table, p, seeds, steps, env.metric) for name, p in contenders.items()}
    out = []
    for rule in rules:
        common = xi[RIDGE].index.intersection(xi[rule].index).intersection(xi[FIXED].index)
        ridge_, own, fixed = (xi[name][common].to_numpy() for name in (RIDGE, rule, FIXED))
        if common.size == 0:
            empty = Difference.none()
            out.append(Judged(env, rule, empty, empty, empty, math.nan, "running", stages[0]))
            continue
        shortfall = Difference.of(ridge_, own)
        gain = pairing_gain(ridge_, own) if common.size > 2 else math.nan
        out.append(
            Judged(
                env,
                rule,
                Difference.of(ridge_),
                shortfall,
                Difference.of(own, fixed),
                gain,
                stop_reason(shortfall, env.bar, stages),
                seeds_wanted(shortfall, env.bar, stages),
            )
        )
    return out


def wanted_runs(judged: list[Judged], rules: Rules, steps: int) -> list[Run]:
    """The runs the judged comparisons ask for.

    Each rule runs the paired seeds its own comparison wants; the ridge's k* and the fixed k,
    which every rule of the environment is compared with, run as many as the most demanding
    rule wants. A rule's seeds are the first of the ridge's, so every pair stays paired,
    and a rule already decided is not run on seeds another rule needed.
    """
    seeds: dict[tuple[Environment, str], int] = {}  # (environment, contender) -> seeds
    for j in judged:
        seeds[j.environment, j.rule] = j.wanted
        for name in (RIDGE, FIXED):
            seeds[j.environment, name] = max(seeds.get((j.environment, name), 0), j.wanted)
    contenders = {env: env.contenders(rules) for env in {env for env, _ in seeds}}
    runs = [
        paired_run(contenders[env][name], r, steps)
        for (env, name), n in seeds.items()
        for r in range(n)
    ]
    return list({run.key: run for run in runs}.values())  # k* and the fixed k may be one k


def stored(store: Store, also: pd.DataFrame | None = None) -> pd.DataFrame:
    """The store's runs, and ``also`` another store's rows that count as stored.

    A run in both (run by one study before the other stored it) is one row: a key names
    one run, whose row is the same wherever it ran, and a comparison must not count its
    seed twice.
    """
    if also is None:
        return store.table()
    return pd.concat([also, store.table()]).drop_duplicates("key", ignore_index=True)


def run_stages(
    store: Store,
    wanted: Callable[[pd.DataFrame], list[Run]],
    processes: int | None = None,
    progress: bool = True,
    name: str = "decide",
    also: pd.DataFrame | None = None,
) -> int:
    """Run the runs the comparisons want, judged again after each stage, until none is new.

    Args:
        store: where the runs go (a stopped study resumes: stored runs are not run again).
        wanted: from the stored runs' table to the runs wanted now (e.g. [`wanted_runs`][]
            of the comparisons judged on it).
        processes: worker processes (default: one per core).
        progress: show a progress bar.
        name: the command, which names each stage's line.
        also: another store's rows whose runs count as stored.

    Returns:
        The runs run.
    """
    ran = 0
    while True:
        table = stored(store, also)
        have = set(table["key"])
        todo = list({r.key: r for r in wanted(table) if r.key not in have}.values())
        if not todo:
            return ran
        seeds = max(r.replicate for r in todo) + 1
        print(f"{name}: {len(todo)} paired runs for up to {seeds} seeds a comparison")
        ran += execute(todo, store, processes, progress=progress)["ran"]
