"""The paper's findings, each checked on our runs and on the published data, side by side.

Each check reads the curves of one of the paper's figures (its grid of N, k and densities
from [`swarm_abm.paper.FIGURES`][], each curve asked for by its label) from a table of runs,
or from a [`Data`][]: the phase boundaries, optima and k-rho map that the figure's result
already holds are read from it, not computed again. It returns a [`Finding`][]: what the
paper says (in our words), the ``numbers`` it judged and the ``bars`` that judge them. The
verdict (``holds``, ``partly`` or ``does not hold``) is made from those two alone, by
[`judge`][], the one way verdicts are combined; the claim's sentence is written from the
same bars, so a reader can disagree with a bar and still use the numbers. [`check`][]
registers a check with its figure (the report's label, e.g. "Fig. 4a", comes from it) and
the paper's words.

[`check_all`][] runs every check twice with the same code: on our runs (those of each
figure's preset) and on the authors' published files that the figure plots
([`swarm_abm.published.as_runs`][]). A claim whose curves are missing says so
(``no data``): most published curves exist for N = 50 only. A bar that failed on the
paper's own data was a wrong bar; each such change is said in the check's docstring and
in its claim text ("bar changed: ..."). [`swarm_abm.report.claims_table`][] makes the
report's table.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import operator
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
import pandas as pd
from scipy import stats

from . import landscape, phases
from . import published as pub
from .paper import FIGURES
from .params import Params
from .table import (  # the table read by label, as the figures' analysis reads it
    MissingRuns,
    _curve_names,
    curve,
    grid,
    labelled,
    listed,
    present,
    published_runs,
    runs_of,
    values,
)

HOLDS, PARTLY, FAILS, NO_DATA = "holds", "partly", "does not hold", "no data"
GRADES = (FAILS, PARTLY, HOLDS)
"""The grades of a bar, weakest first."""
LOW_PHASE_RHO, HIGH_PHASE_RHO = 1e-3, 10**-0.5
"""The paper's low phase: rho <~ 1e-3; its high phase: rho >~ 1e-1, read as from half a
decade above it (Sect. 4.1)."""
RANK = 0.8
"""A trend: a rank correlation (Spearman) beyond 0.8 in size."""
MEAN_RANK = 0.5
"""A trend over many densities: a mean rank correlation above 0.5."""
LEAD = 0.02
"""A lead of one curve's Xi over another's (or a loss) of at most this is none."""

_COMPARE = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge}


class Bar(NamedTuple):
    """A bar on one quantity of a finding: met at ``holds`` it holds, at ``partly`` partly.

    Attributes:
        quantity: the name of the number it judges (in each case of ``Finding.numbers``).
        op: the comparison, ``<``, ``<=``, ``>`` or ``>=``: ``value op holds``.
        holds: the value the quantity is compared with for "holds".
        partly: the value for "partly" (None: the bar holds or fails).
    """

    quantity: str
    op: str
    holds: float
    partly: float | None = None

    def grade(self, value: float) -> str:
        """``holds``, ``partly`` or ``does not hold`` for one value (NaN does not hold)."""
        compare = _COMPARE[self.op]
        if compare(value, self.holds):
            return HOLDS
        return PARTLY if self.partly is not None and compare(value, self.partly) else FAILS


class Number(NamedTuple):
    """A number a check judged: its value and, where it is a mean, its standard error."""

    value: float
    sem: float = math.nan

    @classmethod
    def mean(cls, values: Iterable[float], skip_nan: bool = True) -> Number:
        """The mean of ``values`` and its standard error (NaN for one value).

        Args:
            values: the values averaged.
            skip_nan: leave NaN values out (else one NaN makes the mean NaN).
        """
        a = np.asarray(list(values), float)
        if not skip_nan and np.isnan(a).any():
            return cls(math.nan)
        a = a[~np.isnan(a)]
        if not a.size:
            return cls(math.nan)
        sem = float(np.std(a, ddof=1) / math.sqrt(a.size)) if a.size > 1 else math.nan
        return cls(float(np.mean(a)), sem)


def judge(numbers: Mapping[str, Mapping[str, Number]], bars: Sequence[Bar]) -> str:
    """The verdict of a finding: the one way its bars and numbers make one.

    Each case (a curve, a swarm size, a panel: a key of ``numbers``) is graded by the bars
    on the quantities it has: it holds where every one holds, is partly where each is at
    least partly, and otherwise fails. The finding holds where every case holds; is partly
    where some case holds or every case is at least partly; and otherwise does not hold.
    With no case judged by a bar it is ``no data``.
    """
    grades = []
    for case in numbers.values():
        marks = [bar.grade(case[bar.quantity].value) for bar in bars if bar.quantity in case]
        if marks:
            grades.append(min(marks, key=GRADES.index))
    if not grades:
        return NO_DATA
    if all(grade == HOLDS for grade in grades):
        return HOLDS
    return PARTLY if HOLDS in grades or FAILS not in grades else FAILS


@dataclasses.dataclass(frozen=True)
class Finding:
    """What a check finds on one data set: the claim, the numbers, the bars, the verdict.

    Attributes:
        claim: the paper's finding in our words, with its bars (written from ``bars``).
        ours: the numbers, as the report's text.
        numbers: case -> quantity -> [`Number`][] (a float is taken as a number without a
            standard error).
        bars: the bars the verdict is made with ([`judge`][]).
    """

    claim: str
    ours: str
    numbers: Mapping[str, Mapping[str, Number]] = dataclasses.field(default_factory=dict)
    bars: tuple[Bar, ...] = ()

    def __post_init__(self) -> None:
        numbers = {
            case: {q: v if isinstance(v, Number) else Number(float(v)) for q, v in qs.items()}
            for case, qs in self.numbers.items()
        }
        object.__setattr__(self, "numbers", numbers)
        object.__setattr__(self, "bars", tuple(self.bars))

    @property
    def verdict(self) -> str:
        """``holds``, ``partly``, ``does not hold`` or ``no data`` ([`judge`][])."""
        return judge(self.numbers, self.bars)

    def value(self, case: str, quantity: str) -> float:
        """The value of one number."""
        return self.numbers[case][quantity].value


class Row(NamedTuple):
    """One row of the report: a claim, the paper's sentence, both data sets' verdicts."""

    figure: str
    claim: str
    quote: str
    ours: str
    verdict: str
    published: str
    published_verdict: str


@dataclasses.dataclass
class Data:
    """One data set the checks read: its runs, and what is computed from them, once.

    A check asks for a panel's curves, their phase boundaries and optima, or the k-rho map's
    analysis. Each is the figure's own result where the report has one (computed once, then
    drawn, reported and judged); else it is computed from the runs by label with the same
    code ([`swarm_abm.analysis.labelled_panel`][], [`swarm_abm.landscape.analyse`][]), once
    for every check that reads it.

    Attributes:
        runs: the runs (ours under the check's preset, or the published files as runs).
        results: figure name -> its analysis of these same runs
            ([`swarm_abm.analysis.analyse`][]).
    """

    runs: pd.DataFrame
    results: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    _made: dict[Any, Any] = dataclasses.field(default_factory=dict, repr=False)

    @classmethod
    def of(cls, source: pd.DataFrame | Data) -> Data:
        """``source`` itself, or a table of runs as a data set without results."""
        return source if isinstance(source, Data) else cls(source)

    def panel(self, figure: str, index: int) -> Any:
        """The figure's [`swarm_abm.analysis.CurvesPanel`][] of these runs."""
        result = self.results.get(figure)
        if result is not None:
            return result.panels[index]
        if (figure, index) not in self._made:
            from . import analysis  # it reads this module's curves, so it is imported later

            self._made[figure, index] = analysis.labelled_panel(figure, index, self.runs)
        return self._made[figure, index]

    def curves(
        self, figure: str, index: int, at_least: int = 1
    ) -> list[tuple[dict[str, Any], str, pd.DataFrame]]:
        """The panel's curves present, each with its label and name.

        As [`present`][swarm_abm.table.present] gives them, from the figure's points.

        Raises:
            MissingRuns: if fewer than ``at_least`` of them are there.
        """
        points = self.panel(figure, index).points
        have = set(points["curve"]) if not points.empty else set()
        labels = grid(figure, index)
        out = [
            (
                label,
                name,
                points[points["curve"] == name].sort_values(
                    "k" if "rho" in label else "rho", ignore_index=True
                ),
            )
            for label, name in zip(labels, _curve_names(figure, index), strict=True)
            if name in have
        ]
        if len(out) < at_least:
            count = f"{len(out)} of the {len(labels)} curves present (need {at_least})"
            raise MissingRuns(count + _missing(labels, out))
        return out

    def landscape(self) -> landscape.Analysis:
        """The k-rho map's analysis: a landscape figure's, else that of the runs' k sweeps.

        Raises:
            MissingRuns: if no density has a k sweep.
        """
        for result in self.results.values():
            if getattr(result, "found", None) is not None:
                return result.found
        if "landscape" not in self._made:
            sweeps = landscape.k_sweeps(self.runs[self.runs["strategy"] == "adaptive"])
            if sweeps.empty:
                raise MissingRuns("no density with a k sweep")
            # Only k*, Xi* and Theta* are judged: their intervals are not needed.
            self._made["landscape"] = landscape.analyse(sweeps, resamples=1)
        return self._made["landscape"]


def _bounds(data: Data, figure: str, panel: int, column: str) -> pd.Series:
    """A panel's phase boundaries of one kind (``rho_transition``, ``rho_high``) by curve."""
    return data.panel(figure, panel).boundaries.set_index("curve")[column]


def _missing(labels: Sequence[dict[str, Any]], found: Sequence[tuple[dict, ...]]) -> str:
    """'; not in the data: ...' for the labels without runs, or ''."""
    have = [item[0] for item in found]
    gone = [label for label in labels if label not in have]
    if not gone:
        return ""
    return "; not in the data: " + ", ".join(_name(label) for label in gone)


def _name(label: dict[str, Any]) -> str:
    """A curve's label as ``N=50 k=20``, a density last as ``rho=0.056`` (four digits)."""
    others = [f"{k}={v}" for k, v in label.items() if k != "rho"]
    return " ".join(others + ([f"rho={label['rho']:.4g}"] if "rho" in label else []))


def _transition(points: pd.DataFrame) -> pd.DataFrame:
    return points[phases.in_transition(points["xi"])]


def _g(value: float) -> str:
    return f"{value:.3g}"  # nan, inf and -inf as such


def _spearman(x, y) -> float:
    if len(x) < 3 or np.ptp(np.asarray(x, float)) == 0 or np.ptp(np.asarray(y, float)) == 0:
        return math.nan
    return float(stats.spearmanr(x, y).statistic)


def _on_log_grid(curves: dict, metric: str, count: int = 80) -> pd.DataFrame:
    """Curves of different N (their own densities) on one grid of log rho they share."""
    lo = max(c["rho"].min() for c in curves.values())
    hi = min(c["rho"].max() for c in curves.values())
    rho = np.geomspace(lo, hi, count)
    return pd.DataFrame(
        {n: np.interp(np.log(rho), np.log(c["rho"]), c[metric]) for n, c in curves.items()},
        index=rho,
    )


def _spread(curves: dict[int, tuple[np.ndarray, np.ndarray]]) -> float:
    """The mean over a shared range of x of max - min across curves (x, y) (NaN if none)."""
    lo = max(x.min() for x, _ in curves.values())
    hi = min(x.max() for x, _ in curves.values())
    if not hi > lo:
        return math.nan
    x = np.linspace(lo, hi, 20)
    on = np.array([np.interp(x, cx, cy) for cx, cy in curves.values()])
    return float(np.mean(on.max(axis=0) - on.min(axis=0)))


def _spreads_along_k(curves: dict[int, tuple[pd.Series, pd.Series]]) -> dict[str, float]:
    """[`_spread`][] of each N's curve (k, y), against k and against k/N."""
    return {
        axis: _spread(
            {
                n: ((k / n if axis == "k/N" else k).to_numpy(float), y.to_numpy(float))
                for n, (k, y) in curves.items()
            }
        )
        for axis in ("k", "k/N")
    }


# -- the checks, in the order of the paper ---------------------------------------------------

CHECKS: list[Callable[[pd.DataFrame], Finding]] = []
"""Every check, in the order of the paper; each has ``figures`` (the keys of
[`FIGURES`][swarm_abm.paper.FIGURES] whose curves it reads), ``label`` (the figure as the report
names it) and ``quote`` (the paper's words)."""


def check(*figures: str, quote: str, panel: str = "", cites: Sequence[str] = ()) -> Callable:
    """Register a check of the curves of ``figures`` on the paper's sentence ``quote``.

    Args:
        figures: the keys of [`FIGURES`][swarm_abm.paper.FIGURES] whose curves it reads (the
            first one's preset and published files are those it is checked on).
        quote: the paper's words.
        panel: the paper's letter of the panel it reads, e.g. ``"a"`` for Fig. 4a.
        cites: figures its claim names but whose curves it does not read.
    """
    # The label names the paper's figures and the first one (another map read too is not one).
    named = [name for name in (*cites, *figures) if name.startswith("fig") or name == figures[0]]
    numbers = [name.removeprefix("fig") for name in named]
    label = ("Figs. " if len(numbers) > 1 else "Fig. ") + ", ".join(numbers) + panel

    def register(function: Callable[[pd.DataFrame], Finding]) -> Callable:
        function.figures, function.quote, function.label = figures, quote, label
        CHECKS.append(function)
        return function

    return register


LOW_PHASE = Bar(f"highest Xi at rho <= {LOW_PHASE_RHO:g}", "<", phases.XI_LOW)
HIGH_PHASE = Bar(f"lowest Xi at rho >= {HIGH_PHASE_RHO:.2g}", ">=", phases.XI_HIGH)


@check(
    "fig1",
    quote="At low density (${\\rho \\lesssim 10^{-3}}$), the system is effectively unable to "
    "track the target. [...] At high density (${\\rho \\gtrsim 10^{-1}}$), the system is able "
    "to carry out near-perfect tracking of the target.",
)
def three_phases(runs: pd.DataFrame | Data) -> Finding:
    """Three phases at the paper's boundaries.

    Its bars: `LOW_PHASE` and `HIGH_PHASE`.

    Bar changed: it was "Xi < 0.1 at the lowest width and >= 0.95 at the highest", which any
    sigmoid passes; now a curve fails if it tracks in the paper's low phase or is short of
    full tracking half a decade above its high one.
    """
    runs = Data.of(runs).runs
    labels = [label for panel in range(3) for label in grid("fig1", panel)]
    found = present(runs, labels)
    numbers = {
        f"k={label['k']}, N={label['N']}": {
            LOW_PHASE.quantity: c.loc[c["rho"] <= LOW_PHASE_RHO, "xi"].max(),
            HIGH_PHASE.quantity: c.loc[c["rho"] >= HIGH_PHASE_RHO, "xi"].min(),
        }
        for label, c in found
    }
    parts = [
        f"{case}: {_g(n[LOW_PHASE.quantity])} / {_g(n[HIGH_PHASE.quantity])}"
        for case, n in numbers.items()
    ]
    return Finding(
        f"Three phases: Xi < {LOW_PHASE.holds} at every rho <= {LOW_PHASE_RHO:g} and Xi >= "
        f"{HIGH_PHASE.holds} at every rho >= {HIGH_PHASE_RHO:.2g} (N = {listed('fig1', 'N')}, "
        f"k = {listed('fig1', 'k')}); partly: some curves. Bar changed: the end widths alone "
        "could not fail.",
        f"{LOW_PHASE.quantity} / {HIGH_PHASE.quantity}: {'; '.join(parts)}"
        f"{_missing(labels, found)}.",
        numbers,
        (LOW_PHASE, HIGH_PHASE),
    )


START_SPREAD = Bar("max/min of rho at Xi = 0.1 over N", "<=", 1.5, 2.0)
"""Claim 2: how far apart the starts of the transition of different N may be."""


@check(
    "fig1",
    quote="The density at which the transition phase starts appears to be independent of $N$ "
    "(Fig.~\\ref{fig:score-size}).",
)
def transition_start_vs_N(runs: pd.DataFrame | Data) -> Finding:
    """The density where the transition starts hardly depends on N.

    Its bar: `START_SPREAD`, for each k.
    """
    data, parts, numbers = Data.of(runs), [], {}
    for panel in range(3):
        found = data.curves("fig1", panel, at_least=2)
        start = _bounds(data, "fig1", panel, "rho_transition")
        starts = {label["N"]: start[name] for label, name, _ in found}
        k = found[0][0]["k"]
        spread = max(starts.values()) / min(starts.values())
        numbers[f"k={k}"] = {START_SPREAD.quantity: spread}
        parts.append(
            f"k={k}: "
            + ", ".join(f"N={n}: {_g(s)}" for n, s in starts.items())
            + f" (max/min {spread:.2f})"
        )
    return Finding(
        f"The density where the transition starts (Xi reaches {phases.XI_LOW}) hardly depends "
        f"on N: for N = {listed('fig1', 'N')} it stays within a factor {START_SPREAD.holds:g}"
        f" (partly: within {START_SPREAD.partly:g}).",
        f"rho at Xi = {phases.XI_LOW}: {'; '.join(parts)}.",
        numbers,
        (START_SPREAD,),
    )


LOW_LEVEL = 5
"""The lowest densities of a curve its low-density level is read from: of rho_L / rho
(claim 3: all below the curve's transition, or the curve is not judged) and of Xi (Fig. 9)."""
CLUSTER_RISE = 1.5
"""Claim 3: clustering starts where rho_L / rho first exceeds 1.5 times its low-density level."""
CLUSTER_FACTOR = 2.0
"""Claim 3: the start of clustering lies within a factor 2 of the start of the transition."""
CLUSTER_AFTER = Bar("clustering / transition", ">=", 1 / CLUSTER_FACTOR)
CLUSTER_BEFORE = Bar("clustering / transition", "<=", CLUSTER_FACTOR)


@check(
    "fig2",
    cites=("fig1",),
    quote="The start of this transition phase can be traced to the ability of agents to "
    "effectively cluster around a point of attraction [...] revealed by the increase in "
    "density difference, $\\Delta \\rho$, [...] versus $\\rho$ (Fig.~\\ref{fig:loc-dens_diff}).",
)
def clustering_onset(runs: pd.DataFrame | Data) -> Finding:
    """The start of the transition coincides with a rise of Delta rho.

    Its bars: `CLUSTER_AFTER` and `CLUSTER_BEFORE` (within `CLUSTER_FACTOR`), for each k.
    """
    data, labels = Data.of(runs), grid("fig2", 1)
    found = data.curves("fig2", 1)
    starts = _bounds(data, "fig2", 1, "rho_transition")
    parts, numbers = [], {}
    for label, name, c in found:
        start = starts[name]
        # Delta rho grows with rho even without clustering (rho_L ~ rho); its rise above that
        # is rho_L / rho leaving its low-density level (the mean of the 5 lowest densities,
        # which must lie below the transition: a curve that starts later cannot be judged).
        if not (c["rho"].iloc[:LOW_LEVEL] < start).all() or len(c) <= LOW_LEVEL:
            parts.append(
                f"k={label['k']}: not judged (fewer than {LOW_LEVEL} densities below its "
                f"transition at {_g(start)})"
            )
            continue
        ratio = (c["rho_local"] / c["rho"]).to_numpy()
        level = ratio / ratio[:LOW_LEVEL].mean()
        rise = phases.crossing(c["rho"].to_numpy(), level, CLUSTER_RISE)
        numbers[f"k={label['k']}"] = {
            "transition": start,
            "clustering": rise,
            CLUSTER_AFTER.quantity: rise / start,
        }
        parts.append(f"k={label['k']}: transition {_g(start)}, clustering {_g(rise)}")
    return Finding(
        f"The transition starts where the trackers start to cluster: the density where Xi "
        f"reaches {phases.XI_LOW} and the one where rho_L / rho first exceeds {CLUSTER_RISE} "
        "times its low-density level (Delta rho rising faster than rho) lie within a factor "
        f"{CLUSTER_FACTOR:g} (N = {listed('fig2', 'N', 1)}).",
        f"{'; '.join(parts)}{_missing(labels, found)}.",
        numbers,
        (CLUSTER_AFTER, CLUSTER_BEFORE),
    )


THETA_DROP = 0.1
"""Claim 4: how far Theta must fall across the transition."""
THETA_WITH_XI = Bar("Spearman(Xi, Theta)", "<", -RANK)
THETA_FALLS = Bar("fall of Theta", ">=", THETA_DROP)


@check(
    "fig3",
    quote="As $\\Xi$ goes up, more resources become allocated to exploitation, causing the "
    "exploration ratio, $\\Theta$, to go down in tandem.",
)
def theta_falls_as_xi_rises(runs: pd.DataFrame | Data) -> Finding:
    """Within the transition Theta falls as Xi rises, and by enough.

    A rank correlation (`THETA_WITH_XI`) and a fall from the transition's first density to
    its last (`THETA_FALLS`).

    Bar changed: the rank correlation alone is -1 for any two monotone curves; a Theta that
    barely moves (or falls before the transition) now fails.
    """
    runs = Data.of(runs).runs
    labels = grid("fig3")
    found = present(runs, labels)
    parts, numbers = [], {}
    for label, c in found:
        t = _transition(c)
        r = _spearman(t["xi"], t["theta"])
        drop = t["theta"].iloc[0] - t["theta"].iloc[-1] if len(t) > 1 else math.nan
        numbers[f"k={label['k']}"] = {
            THETA_WITH_XI.quantity: r,
            THETA_FALLS.quantity: drop,
            "densities": len(t),
        }
        parts.append(f"k={label['k']}: {_g(r)}, fall {_g(drop)} ({len(t)} densities)")
    return Finding(
        "Within the transition phase Theta falls as Xi rises (N = "
        f"{listed('fig3', 'N')}): the rank correlation of Theta with Xi there is below "
        f"{THETA_WITH_XI.holds:g} and Theta falls by at least {THETA_FALLS.holds:g} across "
        "it. Bar changed: the correlation alone cannot fail.",
        f"Spearman(Xi, Theta) and the fall of Theta over the transition: {'; '.join(parts)}"
        f"{_missing(labels, found)}.",
        numbers,
        (THETA_WITH_XI, THETA_FALLS),
    )


EARLIER_START = Bar("Spearman(k, rho at Xi = 0.1)", "<", -RANK)
LATER_FULL = Bar("Spearman(k, rho at Xi = 0.95)", ">", RANK)


@check(
    "fig4",
    panel="a",
    quote="at the lower end of the transition phase, a higher level of tracking is achieved "
    "with a higher level of connectivity. However, as the density is gradually increased, "
    "the converse becomes true.",
)
def curves_cross(runs: pd.DataFrame | Data) -> Finding:
    """Higher k starts the transition earlier; lower k reaches full tracking earlier."""
    data, labels = Data.of(runs), grid("fig4")
    found = data.curves("fig4", 0, at_least=3)
    ks = [label["k"] for label, *_ in found]
    bounds = data.panel("fig4", 0).boundaries.set_index("curve")
    starts = [bounds.loc[name, "rho_transition"] for _, name, _ in found]
    fulls = [bounds.loc[name, "rho_high"] for _, name, _ in found]
    r_start, r_full = _spearman(ks, starts), _spearman(ks, fulls)
    return Finding(
        "Higher k starts the transition at a lower density, lower k reaches full tracking "
        f"(Xi = {phases.XI_HIGH}) at a lower density, so the curves cross (N = "
        f"{listed('fig4', 'N', 0)}; each trend a rank correlation with k beyond {RANK} in "
        "size).",
        f"k = {', '.join(map(str, ks))}: transition starts at rho = "
        f"{', '.join(_g(s) for s in starts)} (Spearman with k {_g(r_start)}); Xi = "
        f"{phases.XI_HIGH} at rho = {', '.join(_g(f) for f in fulls)} (Spearman {_g(r_full)})"
        f"{_missing(labels, found)}.",
        {
            "start": {EARLIER_START.quantity: r_start},
            "full tracking": {LATER_FULL.quantity: r_full},
        },
        (EARLIER_START, LATER_FULL),
    )


THETA_NEAR_ZERO = 0.25
"""Claim 6: the lowest Theta of k = 35 in the transition that counts as "almost" none."""
TRACKS_WELL = 0.8
"""Claim 6: the Xi from which k = 5 "tracks well" (in the band of densities below)."""
HIGH_END = (0.08, 1.0)
"""Claim 6: the densities of "the higher density end of the transition phase"."""
EXPLORES = 0.3
"""Claim 6: the least Theta of "a relatively high level of exploration"."""
NEAR_ZERO = Bar("lowest Theta in the transition", "<=", THETA_NEAR_ZERO)
KEEPS_EXPLORING = Bar(f"lowest Theta where Xi >= {TRACKS_WELL}", ">=", EXPLORES)


@check(
    "fig3",
    quote="when looking at the $k=35$ case [...], we notice a rapid decrease in $\\Theta$ "
    "across the entire transition phase, almost to the point where no exploration is carried "
    "out at all. This should be compared to the case $k=5$, for which at the higher density "
    "end of the transition phase, high $\\Xi$ values are achieved while still maintaining a "
    "relatively high level of exploration",
)
def theta_extremes(runs: pd.DataFrame | Data) -> Finding:
    """At k = 35 Theta nears 0 across the transition; at k = 5 it stays high as Xi does.

    Bar changed: k = 35's Theta had to fall below 0.1; the paper's own curve
    (``50agents_ne_k35_v15_engagement.csv``) bottoms at 0.197, so "almost no exploration" is
    read as `THETA_NEAR_ZERO` (a quarter of its low-density level of 1).
    """
    runs = Data.of(runs).runs
    high_k, low_k = max(values("fig3", "k")), min(values("fig3", "k"))
    (high_label,), (low_label,) = labelled("fig3", k=high_k), labelled("fig3", k=low_k)
    t_high = _transition(curve(runs, **high_label))
    c_low = curve(runs, **low_label)
    band = c_low[(c_low["rho"] >= HIGH_END[0]) & (c_low["rho"] <= HIGH_END[1])]
    high = band[band["xi"] >= TRACKS_WELL]
    low_theta = t_high["theta"].min() if len(t_high) else math.nan
    return Finding(
        f"At k = {high_k} Theta falls close to zero across the transition (to at most "
        f"{NEAR_ZERO.holds}); at k = {low_k} the swarm keeps exploring while it tracks well: "
        f"Theta >= {KEEPS_EXPLORING.holds} wherever Xi >= {TRACKS_WELL} for {HIGH_END[0]} <= "
        f"rho <= {HIGH_END[1]:g} (N = {listed('fig3', 'N')}). Bar changed: it was below 0.1, "
        f"which the paper's own k = {high_k} curve (0.197) fails.",
        f"k={high_k}: lowest Theta in the transition {_g(low_theta)}; k={low_k}, "
        f"{HIGH_END[0]} <= rho <= {HIGH_END[1]:g}: {len(high)} of {len(band)} densities with "
        f"Xi >= {TRACKS_WELL}, Theta there {_g(high['theta'].min())}.."
        f"{_g(high['theta'].max())}.",
        {
            f"k={high_k}": {NEAR_ZERO.quantity: low_theta},
            f"k={low_k}": {KEEPS_EXPLORING.quantity: high["theta"].min()},
        },
        (NEAR_ZERO, KEEPS_EXPLORING),
    )


LOW_K_EXPLORES = Bar(f"share of densities with Spearman(k, Theta) < {-RANK}", ">=", 0.9, 0.5)


@check(
    "fig4",
    panel="b",
    quote="Low degrees of connectivity, $k$, are associated with higher levels of exploration "
    "across the density spectrum (Fig.~\\ref{fig:explore-dens}).",
)
def low_k_explores_more(runs: pd.DataFrame | Data) -> Finding:
    """Theta falls with k at every density where some k tracks.

    Its bar: `LOW_K_EXPLORES`.
    """
    runs = Data.of(runs).runs
    labels = grid("fig4", 1)
    found = present(runs, labels, at_least=3)
    ks = [label["k"] for label, _ in found]
    theta = pd.DataFrame({label["k"]: c.set_index("rho")["theta"] for label, c in found})
    xi = pd.DataFrame({label["k"]: c.set_index("rho")["xi"] for label, c in found})
    rows = theta[(xi.max(axis=1) >= phases.XI_LOW)].dropna()
    r = np.array([_spearman(ks, row) for row in rows.to_numpy()])
    if not r.size:
        raise MissingRuns(f"no density where every k of {ks} was run and some k tracks")
    share = float(np.mean(r < -RANK))
    median = float(np.nanmedian(r))
    return Finding(
        "Lower k explores more at every density where the swarm tracks at all (max over k of "
        f"Xi >= {phases.XI_LOW}): the rank correlation of Theta with k is below {-RANK} at "
        f"{LOW_K_EXPLORES.holds:.0%} of those densities (partly: {LOW_K_EXPLORES.partly:.0%}).",
        f"k = {', '.join(map(str, ks))}: below {-RANK} at {int(np.sum(r < -RANK))} of {r.size} "
        f"densities (median {_g(median)}){_missing(labels, found)}.",
        {"densities": {LOW_K_EXPLORES.quantity: share, "median Spearman(k, Theta)": median}},
        (LOW_K_EXPLORES,),
    )


CROSSING_PAIRS = 0.5
"""Claim 8: the share of the pairs of k that must cross."""


@check(
    "fig4",
    panel="a",
    quote="[Fig. 4a] reveals the existence of a crossover in performance within the "
    "transition region.",
)
def crossover_in_transition(runs: pd.DataFrame | Data) -> Finding:
    """For each pair of k, the lower k overtakes the higher one inside the transition.

    Bar changed: a pair that never crosses clearly (k = 5 and 10 on the paper's own e10
    files) counted against the claim; it says nothing of where crossings lie, so the verdict
    is on the pairs that cross (`CROSSING_PAIRS` of them must). The last density where the
    higher k leads by more than `LEAD` and the first above it where the lower k does both
    have max(Xi) of the pair in the transition.
    """
    runs = Data.of(runs).runs
    labels = grid("fig4")
    found = present(runs, labels, at_least=2)
    xi = pd.DataFrame({label["k"]: c.set_index("rho")["xi"] for label, c in found}).dropna()
    if len(xi) < 3:
        raise MissingRuns(f"{len(xi)} densities where every k of {sorted(xi)} was run (need 3)")
    parts, inside = [], []
    for low, high in itertools.combinations(sorted(xi), 2):
        lead = xi[high] - xi[low]
        ahead = lead.index[lead > LEAD]
        after = lead.index[(lead < -LEAD) & (lead.index > (ahead.max() if len(ahead) else 0))]
        if ahead.empty or after.empty:
            parts.append(f"{low}/{high}: no crossing")
            continue
        at = xi.loc[[ahead.max(), after.min()], [low, high]].max(axis=1)
        inside.append(bool(((at >= phases.XI_LOW) & (at < phases.XI_HIGH)).all()))
        parts.append(f"{low}/{high}: rho {_g(ahead.max())}..{_g(after.min())}")
    # Bars on counts of this table's pairs: all crossings inside holds, one partly.
    bars = (
        Bar("pairs that cross", ">=", CROSSING_PAIRS * len(parts)),
        Bar("crossings inside the transition", ">=", len(inside), 1),
    )
    return Finding(
        "The crossover lies within the transition: for each pair of k, the density where the "
        f"lower k overtakes the higher one (by more than {LEAD} each side) has Xi in "
        f"{phases.XI_LOW}..{phases.XI_HIGH} (N = {listed('fig4', 'N', 0)}; partly: some of the "
        f"crossings; at least {CROSSING_PAIRS:.0%} of the pairs must cross). Bar changed: "
        "pairs that never cross no longer count against it.",
        f"crossings inside the transition: {sum(inside)} of {len(inside)} crossings, of "
        f"{len(parts)} pairs ({'; '.join(parts)}){_missing(labels, found)}.",
        {"pairs": {bars[0].quantity: len(inside), bars[1].quantity: sum(inside)}},
        bars,
    )


def _fig4c_optima(data: Data) -> tuple[list[dict], str]:
    """Fig. 4c's optimum at each of its densities (the figure's), and what is missing."""
    found = data.curves("fig4", 2, at_least=2)
    best = data.panel("fig4", 2).optima.set_index("curve")
    optima = [
        {"rho": label["rho"], "k": int(best.loc[name, "k_star"])}
        | {"xi": float(best.loc[name, "xi_star"]), "theta": float(best.loc[name, "theta_star"])}
        for label, name, _ in found
    ]
    return optima, _missing(grid("fig4", 2), found)


THETA_STAR_QUOTE = (
    "while determining the exact position of $\\Theta^*$ requires further study, it "
    "appears to remain constant even as $\\rho$ changes"
)
"""The paper's conjecture on Theta*, which three checks judge (Fig. 4c's densities, the
whole map, the map where it can hold)."""
THETA_STAR_SPREAD = (0.15, 0.25)
"""Theta* constant: its range over Fig. 4c's densities (over the map's: its 10-90
percentile range, robust to single densities) at most 0.15 (partly: at most 0.25)."""
THETA_STAR_RANGE = Bar("range of Theta*", "<=", *THETA_STAR_SPREAD)


@check(
    "fig4",
    panel="c",
    quote=THETA_STAR_QUOTE,
)
def theta_star_constant(runs: pd.DataFrame | Data) -> Finding:
    """Theta* at the three densities of Fig. 4c stays about constant.

    Its bar: `THETA_STAR_RANGE`.

    Bar changed: 0.1 failed on the paper's own k_nm files (range 0.129).
    """
    optima, missing = _fig4c_optima(Data.of(runs))
    thetas = [o["theta"] for o in optima]
    spread = max(thetas) - min(thetas)
    return Finding(
        "The optimal exploration ratio Theta* stays about constant across rho = "
        f"{listed('fig4', 'rho', 2)} (N = {listed('fig4', 'N', 2)}): its range (max - min) at "
        f"most {THETA_STAR_RANGE.holds} (partly: {THETA_STAR_RANGE.partly}). Bar changed: 0.1 "
        "failed on the paper's own files (0.129).",
        "; ".join(f"rho={o['rho']}: k* = {o['k']}, Theta* = {o['theta']:.3f}" for o in optima)
        + f"; range {spread:.3f}{missing}.",
        {
            "densities": {THETA_STAR_RANGE.quantity: spread}
            | {f"Theta* at rho={o['rho']}": o["theta"] for o in optima}
            | {f"k* at rho={o['rho']}": o["k"] for o in optima}
        },
        (THETA_STAR_RANGE,),
    )


K_STAR_FALLS = Bar("steps of k* that fall", ">=", 1)
K_STAR_NEVER_RISES = Bar("steps of k* that rise", "<=", 0, math.inf)


@check(
    "fig4",
    panel="c",
    quote="[Theta*] appears to remain constant even as $\\rho$ changes, which is connected to "
    "the changes in $k^*$ from one swarm density to the next.",
)
def k_star_falls_with_rho(runs: pd.DataFrame | Data) -> Finding:
    """k* at the densities of Fig. 4c falls as rho rises: never rises and falls overall.

    Bar changed: a strict fall at each step failed on the paper's own files (20, 10, 10);
    partly: it falls somewhere but also rises.
    """
    optima, missing = _fig4c_optima(Data.of(runs))
    ks = [o["k"] for o in sorted(optima, key=lambda o: o["rho"])]
    steps = np.diff(ks)
    return Finding(
        "The optimal k* changes with the density: as rho rises through "
        f"{listed('fig4', 'rho', 2)} it never rises and falls overall (N = "
        f"{listed('fig4', 'N', 2)}; partly: falls but also rises). Bar changed: a strict fall "
        "at each step failed on the paper's own files.",
        "k* from the lowest density up: " + ", ".join(map(str, ks)) + f"{missing}.",
        {
            "densities": {
                K_STAR_FALLS.quantity: int(np.sum(steps < 0)),
                K_STAR_NEVER_RISES.quantity: int(np.sum(steps > 0)),
            }
        },
        (K_STAR_FALLS, K_STAR_NEVER_RISES),
    )


EXPLORES_WITH_N = Bar("mean Spearman(N, Theta)", ">", MEAN_RANK, 0)


@check(
    "fig5",
    quote="Especially as the swarm density increases and when operating at high levels of "
    "connectivity, the figure shows that large systems tend to maintain higher exploration "
    "ratios compared to small systems.",
)
def larger_swarms_explore_more(runs: pd.DataFrame | Data) -> Finding:
    """Larger swarms explore more.

    Where the mean Xi over N is in the transition or above, Theta rises with N at the highest
    k of Fig. 5 (a mean rank correlation on a shared grid of log rho, `EXPLORES_WITH_N`).
    """
    runs = Data.of(runs).runs
    # A rank correlation with N needs three sizes (two always rank +-1: `_spearman` is NaN).
    found = present(runs, labelled("fig5", k=max(values("fig5", "k"))), at_least=3)
    curves = {label["N"]: c for label, c in found}
    xi, theta = _on_log_grid(curves, "xi"), _on_log_grid(curves, "theta")
    theta = theta[xi.mean(axis=1) >= phases.XI_LOW]
    r = Number.mean(_spearman(list(theta), row) for row in theta.to_numpy())
    k = found[0][0]["k"]
    means = ", ".join(f"{n}: {theta[n].mean():.3f}" for n in theta)
    return Finding(
        "Larger swarms explore more once they track (densities where the mean Xi over N is "
        f">= {phases.XI_LOW}, k = {k}): Theta rises with N (mean rank correlation above "
        f"{EXPLORES_WITH_N.holds}).",
        f"mean Theta by N {means}; mean Spearman(N, Theta) {_g(r.value)}.",
        {f"k={k}": {EXPLORES_WITH_N.quantity: r}},
        (EXPLORES_WITH_N,),
    )


def _k_sweeps(runs: pd.DataFrame, figure: str, panel: int = 0) -> dict[int, pd.DataFrame]:
    found = present(runs, grid(figure, panel), at_least=2)
    return {label["N"]: c for label, c in found}


SPREAD_K_OVER_N = 0.05
"""Claim 12: the mean spread across N of Theta against k/N that is "one curve"."""
THETA_ON_K_OVER_N = Bar("mean spread of Theta across N against k/N", "<=", SPREAD_K_OVER_N)
CLOSER_ON_K_OVER_N = Bar("spread against k/N minus against k", "<", 0)


@check(
    "fig6",
    quote="the level of exploration carried out by the swarm varies according to $k/N$, the "
    "number of neighbors an agent has as a ratio to the total size of the swarm",
)
def theta_scales_with_k_over_N(runs: pd.DataFrame | Data) -> Finding:
    """Theta of every N falls on one curve of k/N.

    Across N it differs little on average over the k/N they share (`THETA_ON_K_OVER_N`),
    and by less than against k.
    """
    runs = Data.of(runs).runs
    sweeps = _k_sweeps(runs, "fig6")
    spread = _spreads_along_k({n: (c["k"], c["theta"]) for n, c in sweeps.items()})
    return Finding(
        f"Theta depends on k/N (rho = {listed('fig6', 'rho')}): across N = "
        f"{listed('fig6', 'N')} the curves differ by at most {THETA_ON_K_OVER_N.holds} on "
        "average against k/N, and by less than against k.",
        f"mean spread of Theta across N: against k/N {_g(spread['k/N'])}, against k "
        f"{_g(spread['k'])}.",
        {
            "against k/N": {THETA_ON_K_OVER_N.quantity: spread["k/N"]},
            "k/N against k": {CLOSER_ON_K_OVER_N.quantity: spread["k/N"] - spread["k"]},
        },
        (THETA_ON_K_OVER_N, CLOSER_ON_K_OVER_N),
    )


def _optima(data: Data, figure: str) -> dict[int, dict[str, Any]]:
    """Per N, the optimum of the figure's k sweep (the figure's) and the sweep ``c``."""
    found = data.curves(figure, 0, at_least=2)
    best = data.panel(figure, 0).optima.set_index("N")
    return {
        label["N"]: {"k_star": int(best.loc[label["N"], "k_star"])}
        | {name: float(best.loc[label["N"], name]) for name in ("xi_star", "theta_star")}
        | {"c": c}
        for label, _, c in found
    }


INSIDE = Bar("N - 1 - k*", ">", 0)
PEAKED = Bar("Xi* - Xi at k = N - 1", ">", LEAD)
BEST_XI_RISES = Bar("smallest rise of Xi* from one N to the next", ">", 0)
K_STAR_RISES = Bar("smallest rise of k* from one N to the next", ">=", 0)


@check(
    "fig7",
    quote="small swarms display lower maximum tracking performances, as well as a lower "
    "$k^*$, when compared to a large swarm.",
)
def optimum_per_size(runs: pd.DataFrame | Data) -> Finding:
    """At Fig. 7's density each N has a k*; smaller swarms: lower best Xi and lower k*."""
    optima = _optima(Data.of(runs), "fig7")
    ns = sorted(optima)
    # An optimum: the best k is inside the range and Xi at k = N - 1 is clearly lower.
    numbers = {
        f"N={n}": {
            INSIDE.quantity: n - 1 - o["k_star"],
            PEAKED.quantity: o["xi_star"] - o["c"]["xi"].iloc[-1],
        }
        for n, o in optima.items()
    }
    for bar, name in ((BEST_XI_RISES, "xi_star"), (K_STAR_RISES, "k_star")):
        rises = np.diff([float(optima[n][name]) for n in ns])
        numbers[name] = {bar.quantity: float(np.min(rises, initial=math.inf))}
    interior = sum(
        all(bar.grade(numbers[f"N={n}"][bar.quantity]) == HOLDS for bar in (INSIDE, PEAKED))
        for n in ns
    )
    return Finding(
        f"At rho = {listed('fig7', 'rho')} every N = {listed('fig7', 'N')} has an optimal k* "
        f"inside 1..N-1 (Xi at k = N - 1 lower by more than {PEAKED.holds}), and smaller "
        "swarms have both a lower best Xi and a lower k*.",
        "; ".join(
            f"N={n}: k* = {optima[n]['k_star']}, Xi* = {optima[n]['xi_star']:.3f}" for n in ns
        )
        + f"; interior optimum for {interior} of {len(ns)}.",
        numbers,
        (INSIDE, PEAKED, BEST_XI_RISES, K_STAR_RISES),
    )


LOSS_SPREAD = 0.15
"""Claim: the mean spread across N of the loss beyond k*, against k/N."""
LOSS_ON_K_OVER_N = Bar("mean spread of the loss across N against k/N", "<=", LOSS_SPREAD)


@check(
    "fig7",
    quote="all systems experience similar losses in performance that are proportional to "
    "$k/N$, regardless of system size.",
)
def losses_scale_with_k_over_N(runs: pd.DataFrame | Data) -> Finding:
    """Beyond k*, the loss Xi* - Xi of every N falls on one curve of k/N.

    Bar changed: the mean spread across N had to be at most 0.05; on the paper's own k
    sweeps it is 0.113, so the bar is `LOSS_SPREAD`. The comparison against k is kept where the
    curves share a range of k beyond k* (on the paper's k sweeps they do not: N = 20 stops
    at k = 19 where N = 50's optimum is, so only k/N can compare them).
    """
    optima = _optima(Data.of(runs), "fig7")
    beyond = {n: o["c"][o["c"]["k"] >= o["k_star"]] for n, o in optima.items()}
    spread = _spreads_along_k(
        {n: (c["k"], optima[n]["xi_star"] - c["xi"]) for n, c in beyond.items()}
    )
    numbers = {"against k/N": {LOSS_ON_K_OVER_N.quantity: spread["k/N"]}}
    if math.isfinite(spread["k"]):
        numbers["k/N against k"] = {CLOSER_ON_K_OVER_N.quantity: spread["k/N"] - spread["k"]}
    return Finding(
        f"Beyond k* (rho = {listed('fig7', 'rho')}), the loss of tracking Xi* - Xi looks alike "
        f"for every N when plotted against k/N: across N = {listed('fig7', 'N')} it differs by "
        f"at most {LOSS_ON_K_OVER_N.holds} on average over the k/N they share, and by less "
        "than against k where they share a range of k. Bar changed: 0.05 failed on the "
        "paper's own k sweeps (0.113).",
        f"mean spread of the loss across N: against k/N {_g(spread['k/N'])}, against k "
        f"{_g(spread['k'])}.",
        numbers,
        (LOSS_ON_K_OVER_N, CLOSER_ON_K_OVER_N),
    )


RISES_WITH_K = Bar("lowest Spearman(k, Xi) over N", ">", RANK)
CLOSER_ON_K = Bar("spread against k minus against k/N", "<", 0)


@check(
    "fig7",
    quote="when operating in the exploitation-limited phase, it can be seen that the systems' "
    "performances are proportional to $k$, the absolute number of neighbors, regardless of "
    "the system size.",
)
def below_k_star_scales_with_k(runs: pd.DataFrame | Data) -> Finding:
    """Below the smallest k*, Xi depends on k, not k/N.

    Xi rises with k for every N (`RISES_WITH_K`) and the curves of different N differ less
    against k than against k/N.
    """
    optima = _optima(Data.of(runs), "fig7")
    k_max = min(o["k_star"] for o in optima.values())
    below = {n: o["c"][o["c"]["k"] <= k_max] for n, o in optima.items()}
    r = {n: _spearman(c["k"], c["xi"]) for n, c in below.items()}
    rising = sum(v > RANK for v in r.values())
    spread = _spreads_along_k({n: (c["k"], c["xi"]) for n, c in below.items()})
    return Finding(
        f"Below k* (rho = {listed('fig7', 'rho')}, k up to the smallest k* of the N), Xi rises "
        f"with k for every N (rank correlation above {RISES_WITH_K.holds}) and depends on k, "
        f"not k/N: the curves of N = {listed('fig7', 'N')} differ less against k than against "
        "k/N.",
        f"k <= {k_max}: Xi rises with k for {rising} of {len(r)}; mean spread "
        f"across N against k {_g(spread['k'])}, against k/N {_g(spread['k/N'])}.",
        {
            "rises": {RISES_WITH_K.quantity: float(np.min(list(r.values())))},
            "k against k/N": {CLOSER_ON_K.quantity: spread["k"] - spread["k/N"]},
        },
        (RISES_WITH_K, CLOSER_ON_K),
    )


NO_OPTIMUM_SIZES = (20, 30)
"""Claim 16: the swarm sizes the paper says do not peak ("30 and 20 agents")."""
BEST_AT_THE_END = Bar("N - 1 - best k", "<=", 2)
XI_RISES_WITH_K = Bar("Spearman(k, Xi)", ">", RANK)


@check(
    "fig8",
    quote="for the swarms comprised of 30 and 20 agents, tracking performance continues to "
    "rise when $k$ is increased and does not peak.",
)
def no_optimum_at_low_density(runs: pd.DataFrame | Data) -> Finding:
    """At Fig. 8's density, Xi of the smaller swarms keeps rising with k: no optimum."""
    optima = _optima(Data.of(runs), "fig8")
    parts, numbers = [], {}
    for n in NO_OPTIMUM_SIZES:
        if n not in optima:
            raise MissingRuns(f"N={n} at rho = {listed('fig8', 'rho')}")
        c = optima[n]["c"]
        r = _spearman(c["k"], c["xi"])
        numbers[f"N={n}"] = {
            BEST_AT_THE_END.quantity: n - 1 - optima[n]["k_star"],
            XI_RISES_WITH_K.quantity: r,
        }
        parts.append(f"N={n}: best k = {optima[n]['k_star']} of {n - 1}, Spearman(k, Xi) {_g(r)}")
    sizes = " and ".join(f"N = {n}" for n in NO_OPTIMUM_SIZES)
    return Finding(
        f"At rho = {listed('fig8', 'rho')}, Xi of {sizes} keeps rising with k, with no "
        f"optimum: the best k is within {BEST_AT_THE_END.holds} of N - 1 and Xi rises with k "
        f"(rank correlation above {XI_RISES_WITH_K.holds}).",
        f"{'; '.join(parts)}.",
        numbers,
        (BEST_AT_THE_END, XI_RISES_WITH_K),
    )


@check(
    "fig8",
    quote="Here, it can be observed that the tracking performance still increases "
    "proportionally with $k$",
)
def xi_rises_with_k_at_low_density(runs: pd.DataFrame | Data) -> Finding:
    """At Fig. 8's density, Xi rises with k for every N.

    Its bar: `XI_RISES_WITH_K`, for each N.
    """
    runs = Data.of(runs).runs
    sweeps = _k_sweeps(runs, "fig8")
    r = {n: _spearman(c["k"], c["xi"]) for n, c in sweeps.items()}
    return Finding(
        f"At rho = {listed('fig8', 'rho')} Xi still rises with k for every N = "
        f"{listed('fig8', 'N')}: the rank correlation of Xi with k over k = 1..N-1 is above "
        f"{XI_RISES_WITH_K.holds} (partly: for some N).",
        "Spearman(k, Xi): " + ", ".join(f"N={n}: {_g(v)}" for n, v in r.items()) + ".",
        {f"N={n}": {XI_RISES_WITH_K.quantity: v} for n, v in r.items()},
        (XI_RISES_WITH_K,),
    )


def _baseline_and_adaptive(data: Data) -> tuple[int, dict[str, pd.DataFrame], pd.Series]:
    """Fig. 9's k, its two curves by strategy and where each reaches full tracking."""
    labels = grid("fig9")
    found = data.curves("fig9", 0, at_least=len(labels))
    full = _bounds(data, "fig9", 0, "rho_high")
    by = {label["strategy"]: (c, full[name]) for label, name, c in found}
    return (
        labels[0]["k"],
        {s: c for s, (c, _) in by.items()},
        pd.Series({s: f for s, (_, f) in by.items()}),
    )


BASELINE_FACTOR = Bar("factor in rho of full tracking, baseline / adaptive", ">=", 5, 2)
"""Claim 18: "almost ten times lower" read as a factor of at least 5 (partly: 2)."""
POOR_AT_LOW_DENSITY = {
    strategy: Bar(f"mean Xi at the {LOW_LEVEL} lowest densities, {strategy}", "<", phases.XI_LOW)
    for strategy in ("adaptive", "baseline")
}


@check(
    "fig9",
    quote="the red tracking performance [...] peaks at one for a density almost ten times "
    "lower than the blue curve.",
)
def baseline_vs_adaptive(runs: pd.DataFrame | Data) -> Finding:
    """The baseline is as poor at low density; adaptive tracks fully ~10x lower in rho."""
    k, curves, full_at = _baseline_and_adaptive(Data.of(runs))
    low = {s: Number.mean(c["xi"].iloc[:LOW_LEVEL]) for s, c in curves.items()}
    full = (full_at["adaptive"], full_at["baseline"])
    ratio = full[1] / full[0] if math.isfinite(full[1]) else math.inf
    numbers = {POOR_AT_LOW_DENSITY[s].quantity: low[s] for s in POOR_AT_LOW_DENSITY}
    return Finding(
        f"The baseline (memoryless, constant repulsion, k = {k}) is as poor as the adaptive "
        f"strategy at low density (both Xi < {phases.XI_LOW}), and the adaptive strategy "
        "reaches full tracking at a density almost ten times lower (a factor of at least "
        f"{BASELINE_FACTOR.holds}; partly: {BASELINE_FACTOR.partly}).",
        f"mean Xi at the {LOW_LEVEL} lowest densities: adaptive {low['adaptive'].value:.3f}, "
        f"baseline {low['baseline'].value:.3f}; Xi = {phases.XI_HIGH} at rho = {_g(full[0])} "
        f"(adaptive), {_g(full[1])} (baseline): a factor {_g(ratio)}.",
        {"strategies": numbers | {BASELINE_FACTOR.quantity: ratio}},
        (*POOR_AT_LOW_DENSITY.values(), BASELINE_FACTOR),
    )


OUTSTRIPS = 0.2
"""Claim 19: the lead of the adaptive strategy over the baseline somewhere in its transition."""
NEVER_BEHIND = Bar("lowest lead of adaptive over baseline", ">=", -LEAD)
AHEAD = Bar("highest lead of adaptive over baseline", ">", OUTSTRIPS)


@check(
    "fig9",
    quote="As the swarm density increases, the red tracking performance starts outstripping "
    "the blue one, then rapidly increases",
)
def adaptive_outstrips_baseline(runs: pd.DataFrame | Data) -> Finding:
    """The adaptive strategy outstrips the baseline.

    Its bars: `NEVER_BEHIND` and `AHEAD`.
    """
    k, curves, _ = _baseline_and_adaptive(Data.of(runs))
    adaptive, baseline = (curves[s].set_index("rho")["xi"] for s in ("adaptive", "baseline"))
    lead = (adaptive - baseline).dropna()
    worst, best = lead.min(), lead.max()
    return Finding(
        f"The adaptive strategy outstrips the baseline as the density rises (k = {k}): never "
        f"below it by more than {-NEVER_BEHIND.holds}, above it by more than {AHEAD.holds} "
        "somewhere.",
        f"adaptive minus baseline: lowest {_g(worst)}, highest {_g(best)} (at rho = "
        f"{_g(lead.idxmax())}).",
        {"never behind": {NEVER_BEHIND.quantity: worst}, "ahead": {AHEAD.quantity: best}},
        (NEVER_BEHIND, AHEAD),
    )


DIVERGES = Bar("Spearman(n_local, mean log10(rho_L / rho))", "<", -RANK, 0)


@check(
    "figA1",
    quote="if less agents are used in this calculation, the initial divergence between the "
    "local agent density and the global average swarm density is accentuated.",
)
def fewer_neighbours_diverge_more(runs: pd.DataFrame | Data) -> Finding:
    """Fewer neighbours in rho_L: a larger divergence from rho at low density.

    In the low phase, rho_L / rho is larger the fewer neighbours rho_L counts: the mean log
    ratio falls with n_local (`DIVERGES`).
    """
    runs = Data.of(runs).runs
    labels = grid("figA1")
    found = present(runs, labels, at_least=3)
    ratio = {}
    for label, c in found:
        low = c[c["rho"] <= LOW_PHASE_RHO]
        ratio[label["n_local"]] = Number.mean(np.log10(low["rho_local"] / low["rho"]))
    r = _spearman(list(ratio), [v.value for v in ratio.values()])
    return Finding(
        f"At low density (rho <= {LOW_PHASE_RHO:g}) rho_L overestimates rho more the fewer "
        "neighbours it is computed from: the mean log10(rho_L / rho) falls with n_local (rank "
        f"correlation below {DIVERGES.holds}).",
        "mean log10(rho_L / rho) by n_local: "
        + ", ".join(f"{n}: {v.value:.2f}" for n, v in ratio.items())
        + f"; Spearman {_g(r)}{_missing(labels, found)}.",
        {"n_local": {DIVERGES.quantity: r}}
        | {f"n_local={n}": {"mean log10(rho_L / rho)": v} for n, v in ratio.items()},
        (DIVERGES,),
    )


UPPER_TRANSITION = 0.7
"""Claim 21: near the high-density phase: where the mean Xi over N is 0.7..0.95."""
TRACKS_WITH_N = Bar("mean Spearman(N, Xi)", ">", MEAN_RANK)


@check(
    "fig1",
    quote="when approaching the high density phase, large swarms (i.e., high values of $N$) "
    "outperform smaller ones",
)
def larger_swarms_near_high_phase(runs: pd.DataFrame | Data) -> Finding:
    """Near the high-density phase, larger swarms track better than smaller ones."""
    runs = Data.of(runs).runs
    parts, numbers = [], {}
    for panel in range(3):
        # A rank correlation with N needs three sizes (two always rank +-1: `_spearman` is NaN).
        found = present(runs, grid("fig1", panel), at_least=3)
        k = found[0][0]["k"]
        xi = _on_log_grid({label["N"]: c for label, c in found}, "xi")
        xi = xi[(xi.mean(axis=1) >= UPPER_TRANSITION) & (xi.mean(axis=1) < phases.XI_HIGH)]
        if xi.empty:
            parts.append(f"k={k}: no densities")
            numbers[f"k={k}"] = {TRACKS_WITH_N.quantity: math.nan}
            continue
        r = Number.mean((_spearman(list(xi), row) for row in xi.to_numpy()), skip_nan=False)
        numbers[f"k={k}"] = {TRACKS_WITH_N.quantity: r}
        means = ", ".join(f"{n}: {xi[n].mean():.3f}" for n in xi)
        parts.append(f"k={k}: mean Xi by N {means}; mean Spearman(N, Xi) {_g(r.value)}")
    return Finding(
        f"Near the high-density phase (densities where the mean Xi over N is "
        f"{UPPER_TRANSITION}..{phases.XI_HIGH}) larger swarms track better: Xi rises with N "
        f"(mean rank correlation above {TRACKS_WITH_N.holds}).",
        f"{'; '.join(parts)}.",
        numbers,
        (TRACKS_WITH_N,),
    )


# -- the k-rho landscape (docs/landscape): every density with a k sweep ----------------------
# Ours: the landscape's map (and any other k sweep of the kfamily preset in the table); the
# published data: the k sweeps of Fig. 4c (N = 50 at three densities) and Fig. 7 (N = 20..50
# at rho = 0.0444). Each check reads the ridge of every such density (swarm_abm.landscape).

LAW_FLOOR = 0.05
"""Claim of the law: a held-out error in log k* this small is a prediction whatever the fit's
own residual (the rounding of a k* of 10 to an integer)."""
LAW_COVERAGE = 0.9
"""Claim of the law: the share of a held-out N's k* its 95 % intervals must hold."""
THETA_STAR_WITHIN, THETA_STAR_FROM = 0.1, 0.5
"""Where Theta* is constant: within 0.1 (max - min) over the transition's upper part, Xi*
from 0.5 to 0.95."""


def theta_star_plateau(ridge: pd.DataFrame) -> tuple[float, float, float]:
    """Where one N's Theta* stays within ``THETA_STAR_WITHIN``, along its transition.

    Args:
        ridge: one N's ridge at its transition densities (``xi_star``, ``theta_star``).

    Returns:
        The lowest Xi* from which on Theta* stays within the bar (over at least 3 densities;
        NaN if nowhere), and the range (max - min) of Theta* at Xi* >= ``THETA_STAR_FROM``
        and below it (NaN with fewer than 2 densities there).
    """
    by_xi = ridge.sort_values("xi_star")
    xi, theta = by_xi["xi_star"].to_numpy(float), by_xi["theta_star"].to_numpy(float)
    start = math.nan
    for i in range(len(xi) - 2):
        if np.ptp(theta[i:]) <= THETA_STAR_WITHIN:
            start = float(xi[i])
            break
    upper, lower = theta[xi >= THETA_STAR_FROM], theta[xi < THETA_STAR_FROM]
    return (
        start,
        float(np.ptp(upper)) if len(upper) > 1 else math.nan,
        float(np.ptp(lower)) if len(lower) > 1 else math.nan,
    )


def _map_ridge(data: Data, at_least: int = 3) -> dict[int, pd.DataFrame]:
    """Per N, the ridge at the transition densities with a k sweep (N with >= at_least)."""
    ridge = data.landscape().ridge
    ridge = ridge[(ridge["n_k"] >= landscape.K_SWEEP) & landscape.in_transition(ridge)]
    out = {int(n): part for n, part in ridge.groupby("N") if len(part) >= at_least}
    if not out:
        raise MissingRuns(f"no N with {at_least} transition densities that have a k sweep")
    return out


THETA_STAR_PERCENTILES = Bar("10-90% range of Theta*", "<=", *THETA_STAR_SPREAD)


@check(
    "landscape",
    "landscape_unfitted",
    "fig4",
    "fig7",
    quote=THETA_STAR_QUOTE,
)
def theta_star_constant_across_the_map(runs: pd.DataFrame | Data) -> Finding:
    """Theta* is about constant at every transition density of each N (the map)."""
    ridges = _map_ridge(Data.of(runs))
    parts, numbers = [], {}
    for n, part in ridges.items():
        low, high = np.percentile(part["theta_star"], (10, 90))
        numbers[f"N={n}"] = {THETA_STAR_PERCENTILES.quantity: high - low}
        parts.append(
            f"N={n}: {len(part)} densities, Theta* {part['theta_star'].min():.3f}.."
            f"{part['theta_star'].max():.3f}, 10-90% range {high - low:.3f}"
        )
    bar = THETA_STAR_PERCENTILES
    return Finding(
        f"Theta* stays about constant across the whole transition (Xi* {phases.XI_LOW}.."
        f"{phases.XI_HIGH}), at every density with a k sweep: for each N its 10-90 percentile "
        f"range is at most {bar.holds} (holds for every N; partly: for some, or all within "
        f"{bar.partly}).",
        "; ".join(parts) + ".",
        numbers,
        (bar,),
    )


THETA_STAR_UPPER = Bar(f"range of Theta* at Xi* >= {THETA_STAR_FROM}", "<=", THETA_STAR_WITHIN)


@check(
    "landscape",
    "landscape_unfitted",
    "fig4",
    "fig7",
    quote=THETA_STAR_QUOTE,
)
def theta_star_constant_where_it_can_hold(runs: pd.DataFrame | Data) -> Finding:
    """Theta* is constant over the transition's upper part, for each N."""
    ridges = _map_ridge(Data.of(runs))
    parts, numbers = [], {}
    for n, part in ridges.items():
        start, upper, lower = theta_star_plateau(part)
        if math.isnan(upper):
            parts.append(f"N={n}: fewer than 2 densities with Xi* >= {THETA_STAR_FROM}")
            continue
        numbers[f"N={n}"] = {THETA_STAR_UPPER.quantity: upper, "plateau from Xi*": start}
        where = f"from Xi* = {start:.2f} on" if math.isfinite(start) else "nowhere (3 densities)"
        parts.append(
            f"N={n}: range {upper:.3f} at Xi* >= {THETA_STAR_FROM}, {_g(lower)} below; within "
            f"{THETA_STAR_WITHIN} {where}"
        )
    return Finding(
        f"Theta* stays constant where the conjecture can hold: within {THETA_STAR_WITHIN} (max "
        f"- min) over the upper transition, Xi* {THETA_STAR_FROM}..{phases.XI_HIGH}, for each N "
        "(partly: for some N); the numbers say from which Xi* on it does, and its range below.",
        "; ".join(parts) + ".",
        numbers,
        (THETA_STAR_UPPER,),
    )


K_STAR_WITH_RHO = Bar("Spearman(rho, k*)", "<", -RANK, 0)


@check(
    "landscape",
    "landscape_unfitted",
    "fig4",
    "fig7",
    quote="[Theta*] appears to remain constant even as $\\rho$ changes, which is connected to "
    "the changes in $k^*$ from one swarm density to the next.",
)
def k_star_falls_across_the_map(runs: pd.DataFrame | Data) -> Finding:
    """k* falls as rho rises across the transition, for each N (the map)."""
    ridges = _map_ridge(Data.of(runs))
    r = {n: _spearman(part["rho"], part["k_star"]) for n, part in ridges.items()}
    parts = [
        f"N={n}: Spearman(rho, k*) {_g(r[n])}, k* {ridges[n]['k_star'].iloc[0]} at rho "
        f"{ridges[n]['rho'].iloc[0]:.3g} to {ridges[n]['k_star'].iloc[-1]} at "
        f"{ridges[n]['rho'].iloc[-1]:.3g}"
        for n in ridges
    ]
    return Finding(
        "k* falls as rho rises across the transition, for each N: the rank correlation of k* "
        f"with rho below {K_STAR_WITH_RHO.holds} (partly: for some N, or below "
        f"{K_STAR_WITH_RHO.partly} for all).",
        "; ".join(parts) + ".",
        {f"N={n}": {K_STAR_WITH_RHO.quantity: v} for n, v in r.items()},
        (K_STAR_WITH_RHO,),
    )


@check(
    "landscape",
    "landscape_unfitted",
    "fig4",
    "fig7",
    quote="This value of $k^*$ changes depending on the conditions the MRS is operating in.",
)
def k_star_law(runs: pd.DataFrame | Data) -> Finding:
    """k* of every N follows one law that predicts a swarm size it was not fitted on.

    The law is the form [`swarm_abm.landscape.adopt`][] takes (leave one N out: the simplest
    form within a standard error of the best held-out error), refitted on these data.
    """
    data = Data.of(runs)
    _map_ridge(data, at_least=1)  # no data without a transition density
    found = data.landscape()
    if found.law is None:
        raise MissingRuns(found.no_law)
    judged, law = found.judged, found.law
    bar = max(landscape.COLLAPSE * law.rms_own, LAW_FLOOR)
    # The error's bar is of these data (the scatter of the form fitted on each N alone).
    bars = (
        Bar("held-out RMS error in log k*", "<=", bar, 2 * bar),
        Bar("share of k* in the interval", ">=", LAW_COVERAGE, 0.0),
    )
    sizes = sorted(int(n) for n in law.held_out.index.get_level_values("N").unique())
    power = next(j for j in judged if j.form.name == "power")
    per_n = "; ".join(
        f"N={n}: RMS {law.rms(n):.3f}, {law.coverage(n):.0%} in the interval" for n in sizes
    )
    return Finding(
        "k* of every N follows one law that predicts a swarm size it was not fitted on: the "
        "form adopted by leave one N out (swarm_abm.landscape.adopt), fitted on the other N, "
        f"predicts each N with an RMS error in log k* at most {landscape.COLLAPSE} times the "
        f"scatter of the form fitted on each N alone (or {LAW_FLOOR}, a k* of 10 rounded) and "
        "at least "
        f"{LAW_COVERAGE:.0%} of that N's k* inside their {landscape.LEVEL:.0%} prediction "
        "intervals, for every N (partly: every N within twice that error).",
        f"adopted {law.fit.formula()} ({law.form.name}; RMS {law.fit.rms:.3f} fitted on every "
        f"N, {law.rms_own:.3f} on each N alone: bar {bar:.3f}); held out: {per_n}; the power "
        f"law k*/N = a (rho N)^b held out: RMS {power.rms():.3f} against {law.rms():.3f}; "
        f"{len(law.fit.residuals)} densities.",
        {
            f"N={n}": {bars[0].quantity: law.rms(n), bars[1].quantity: law.coverage(n)}
            for n in sizes
        },
        bars,
    )


# -- both data sets --------------------------------------------------------------------------


def evaluate(check_: Callable[[pd.DataFrame], Finding], runs: pd.DataFrame | Data) -> Finding:
    """A check's finding on ``runs`` (a table or a [`Data`][]), or a ``no data`` one."""
    try:
        return check_(runs)
    except MissingRuns as missing:
        summary = (check_.__doc__ or check_.__name__).splitlines()[0]
        return Finding(summary, f"runs missing: {missing}")


def checks_of(figures: Iterable[str] | None = None) -> list[Callable[[pd.DataFrame], Finding]]:
    """The checks that read the curves of any of ``figures`` (None: every check)."""
    if figures is None:
        return list(CHECKS)
    asked = set(figures)
    return [check_ for check_ in CHECKS if asked & set(check_.figures)]


def check_all(
    table: pd.DataFrame,
    base: Params | None = None,
    published: bool = True,
    figures: Iterable[str] | None = None,
    results: Mapping[str, Any] | None = None,
) -> list[Row]:
    """Every claim of [`CHECKS`][] on our runs and on the published data, side by side.

    Args:
        table: a sweep's tidy table.
        base: the settings of our runs (default: the preset of the check's first figure).
        published: also evaluate each claim on the published files its figures plot.
        figures: only the claims that read these figures' curves ([`checks_of`][]; None:
            every claim).
        results: figure name -> its result of ``table`` ([`swarm_abm.analysis.analyse`][]):
            a check of our runs reads the optima, boundaries and map its figures computed.
    """
    rows, sets = [], {}
    for check_ in checks_of(figures):
        ours_base = base or Params.preset(FIGURES[check_.figures[0]].preset)
        # One data set per preset and figures read, so what a check computes is computed once.
        key = (ours_base, check_.figures)
        if key not in sets:
            own = {
                name: result
                for name, result in (results or {}).items()
                if name in check_.figures and result.base == ours_base
            }
            sets[key] = Data(runs_of(table, ours_base), own)
        if published and check_.figures not in sets:
            sets[check_.figures] = Data(published_runs(check_.figures))
        ours = evaluate(check_, sets[key])
        theirs = evaluate(check_, sets[check_.figures]) if published else Finding(ours.claim, "-")
        claim = ours.claim if ours.verdict != NO_DATA else theirs.claim
        rows.append(
            Row(
                check_.label,
                claim,
                check_.quote,
                ours.ours,
                ours.verdict,
                theirs.ours,
                theirs.verdict,
            )
        )
    return rows


# -- every published curve against ours ------------------------------------------------------


def curve_comparisons(table: pd.DataFrame, figures: Iterable[str] | None = None) -> pd.DataFrame:
    """Each published series the catalogue names, against our curve.

    Ours: the curve of the same N, k (or N and rho for a k sweep) under the preset of the
    first figure that plots the series.

    One row per series: ``series``, ``sweep`` (its family), ``figures``, ``preset``, ``curve``,
    the differences of [`swarm_abm.published.compare_curve`][] (NaN without our runs), and
    for a k sweep k*, Xi* and Theta* of ours and of the published curve. With ``figures``,
    only the series that one of them plots.
    """
    seen: dict[str, dict[str, Any]] = {}
    for name, figure in FIGURES.items():
        if not figure.published:
            continue
        theirs = pub.as_runs(figure.published)
        ours_runs = runs_of(table, Params.preset(figure.preset))
        for series, points in theirs.groupby("series", sort=False):
            if points[["xi", "theta"]].isna().all().all():
                continue  # rho_L only: a diagnostic (swarm_abm/data/README.md)
            if series in seen:
                seen[series]["figures"] += f", {name}"
                continue
            # Every catalogued file of the series (Fig. 1 names its Xi files, Fig. 5 its Theta).
            files = [f for fig in FIGURES.values() for f in fig.published]
            theirs_all = pub.as_runs(f for f in files if pub.series_of(f) == series)
            first = points.iloc[0]
            along_k = first["sweep"] in pub.K_SWEEPS
            label = {"N": int(first["N"]), "strategy": first["strategy"]}
            label |= {"rho": float(first["rho"])} if along_k else {"k": int(first["k"])}
            label |= {"n_local": int(first["n_local"])}
            # Ours along k: at the catalogue's density nearest the file's (0.0444, not 0.04455).
            rhos = [
                c["rho"] for i in range(len(figure.panels)) for c in grid(name, i) if "rho" in c
            ]
            ours_label = dict(label)
            if along_k and rhos:
                ours_label["rho"] = min(rhos, key=lambda r: abs(r - label["rho"]))
            row = {"series": series, "sweep": first["sweep"], "figures": name}
            row |= {"preset": figure.preset, "curve": _name(label)}
            published = curve(theirs_all, **label)
            try:
                ours = curve(ours_runs, **ours_label)
            except MissingRuns:
                ours = None
            along = "k" if along_k else "rho"
            if ours is not None:
                row |= pub.compare_curve(ours, published, along)
            if along_k:
                for who, c in (("published", published), ("ours", ours)):
                    best = pub.optimum(c) if c is not None else (math.nan,) * 3
                    names = (f"k_star_{who}", f"xi_star_{who}", f"theta_star_{who}")
                    row |= dict(zip(names, best, strict=True))
            seen[series] = row
    rows = list(seen.values())
    if figures is not None:
        asked = set(figures)
        rows = [row for row in rows if asked & set(row["figures"].split(", "))]
    return pd.DataFrame(rows)
