"""The paper's constants and its figures, as data: what ``phase_sweep.py`` runs and draws.

T, the arena widths of the density sweeps, the figure catalogue (each figure a list of
panels, each panel curves of one metric against density or k), and the quick and full
scales. [`figure_runs`][] turns figures into the runs of a sweep ([`swarm_abm.sweep`][]
executes and stores them; [`swarm_abm.figures`][] draws them).
"""

from __future__ import annotations

import collections
import dataclasses
import itertools
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import landscape
from .metrics import FAILURE_METRICS, RUN_METRICS
from .params import Params
from .phases import in_transition
from .sweep import Run, canonical, expand, make_runs

PAPER_STEPS = 100_000
"""T of the paper's runs."""

LOG10_WIDTHS = (0.6, 2.65)
"""The paper's density sweeps run L from 10^0.6 to 10^2.65, log-spaced."""

PAPER_WIDTHS = tuple(float(f"{w:.12g}") for w in 10 ** np.linspace(*LOG10_WIDTHS, 125))
"""The paper's arena widths L = 10^0.6 ... 10^2.65 in 125 log steps. Rounded to 12
significant digits so that every machine builds the same floats (and so the same seeds)."""

DENSITY_SWEEP = {"L": PAPER_WIDTHS}
"""Along a density curve: the paper's 125 widths."""


PANEL_X = ("rho", "k", "k_over_N", "theta", "rho_after")
"""What a panel's curves run along ([`Panel`][])."""
PANEL_Y = (*RUN_METRICS, *FAILURE_METRICS)
"""What a panel plots: a run's metric."""
PANEL_MARKS = (
    "phases",
    "crossover",
    "optimum",
    "diagonal",
    "landscape",
    "drops",
)
"""What a panel may mark ([`Panel`][])."""


@dataclass(frozen=True)
class Panel:
    """One panel of a figure: curves of ``y`` against ``x``.

    Args:
        x: ``rho``, ``k``, ``k_over_N``, ``theta`` (then each point is one run's mean
            Theta and Xi: paper Fig. 4c) or ``rho_after`` (the density after a drop).
        y: a metric: ``xi``, ``theta``, ``delta_rho``, ``rho_local`` or one of a drop's.
        fixed: parameters fixed in the panel (``rho`` fixes L = sqrt(N / rho)).
        curves: parameter -> values; each combination is one curve. A tuple of such
            mappings gives the union of their curves; an element of the tuple may itself
            be a tuple of mappings, which a quick sweep keeps or leaves out together (the
            curves of one density).
        along: parameter -> values along each curve.
        marks: any of ``phases`` (the three density phases shaded), ``crossover`` (the
            densities where the best k changes, shaded), ``optimum`` (k* or Theta* marked),
            ``diagonal`` (the line y = rho), ``landscape`` (the panel is part of the k-rho
            map: the figure is analysed as one, [`Landscape`][swarm_abm.analysis.Landscape]),
            ``drops`` (the panel is one density drop of the ``drops`` study:
            [`Drops`][swarm_abm.analysis.Drops]).
        fail_at: if set, ``failure_fraction`` of the trackers fail after this fraction of
            T (``failure_step = fail_at * T``, rounded down).
        expand_at: if set, the arena widens by ``expand_factor`` after this fraction of T
            (``expand_step = expand_at * T``, rounded down).
        windows: if > 0, the runs at [`RECOVERY_DENSITIES`][] of the panel's widths are
            also run read in this many windows of T (a drop's recovery:
            [`windowed_points`][swarm_abm.paper.Panel.windowed_points]).
        windowed: the widths whose runs are preferred for that.
    """

    x: str
    y: str
    fixed: Mapping[str, Any]
    curves: Mapping[str, Sequence[Any]] | tuple[Mapping[str, Sequence[Any]], ...]
    along: Mapping[str, Sequence[Any]] = dataclasses.field(default_factory=lambda: DENSITY_SWEEP)
    marks: tuple[str, ...] = ()
    fail_at: float | None = None
    expand_at: float | None = None
    windows: int = 0
    windowed: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for name, value, allowed in (
            ("x", self.x, PANEL_X),
            ("y", self.y, PANEL_Y),
            *(("marks", mark, PANEL_MARKS) for mark in self.marks),
        ):
            if value not in allowed:
                raise ValueError(
                    f"Panel {name}: got {value!r}, expected one of {', '.join(allowed)}"
                )

    @property
    def drop(self) -> str | None:
        """The density drop the panel's runs go through: ``"loss"``, ``"widening"`` or None."""
        if self.fail_at is not None:
            return "loss"
        return "widening" if self.expand_at is not None else None

    def curve_points(
        self, quick: bool = False, base: Params | None = None, steps: int | None = None
    ) -> list[tuple[dict[str, Any], list[Params]]]:
        """Each curve's parameters (its label) and the points along it (see [`expand`][]).

        ``steps`` is T (default: the scale's), which places a failure (``fail_at``) or a
        widening (``expand_at``).
        """
        along = {name: thin(values, quick) for name, values in self.along.items()}
        fixed = dict(self.fixed)
        steps = steps or (QUICK if quick else FULL)["steps"]
        for at, field in ((self.fail_at, "failure_step"), (self.expand_at, "expand_step")):
            if at is not None:
                fixed[field] = int(at * steps)
        out = []
        sets = self.curves if isinstance(self.curves, tuple) else (self.curves,)
        for group in thin(sets, quick):  # the landscape has one curve set per density
            for curves in group if isinstance(group, tuple) else (group,):
                for combo in itertools.product(*curves.values()):
                    label = dict(zip(curves, combo, strict=True))
                    points = expand({**fixed, **label, **along}, base)
                    if points:
                        out.append((label, points))
        return out

    def windowed_points(
        self, quick: bool = False, base: Params | None = None, steps: int | None = None
    ) -> list[Params]:
        """The points whose runs are also read in ``windows`` windows of T.

        Every point at [`RECOVERY_DENSITIES`][] of the widths the panel runs (under
        ``quick``, of its reduced grid), spread evenly in density, both ends kept: of the
        ``windowed`` widths among them, or of all of them if it has none.
        """
        if not self.windows:
            return []
        points = [p for _, curve in self.curve_points(quick, base, steps) for p in curve]
        widths = sorted({p.L for p in points}, reverse=True)  # in rising density
        preferred = [w for w in widths if w in self.windowed] or widths
        chosen = set(spaced(preferred, RECOVERY_DENSITIES))
        return [p for p in points if p.L in chosen]


KFAMILY_PRESET = "kfamily"
"""The preset of the figures the paper drew from the family of its k sweeps (Figs. 2, 3, 4,
6, 7, 8): memoryless trackers (docs/fidelity.md). Fig. 4 draws (a), (b) from the ``_e10``
files and (c) from the ``k_nm`` files; (c) is of this family and no preset reproduces the
``_e10`` files, so the whole figure uses this one."""
REFERENCE_PRESET = "reference"
"""The preset of the Julia file's family: it matches the ``1T_k*_50agents`` files (Figs. 1,
5, 9)."""
E10_PRESET = "reference"
"""The preset of figures drawn from the ``_e10`` files alone (Fig. A1): no preset reproduces
that family (docs/fidelity.md); ``reference`` is the nearest."""
DEFAULT_PRESET = KFAMILY_PRESET
"""The preset of a figure that names none."""


@dataclass(frozen=True)
class Figure:
    """A figure of the paper: a title and its panels, drawn side by side.

    Args:
        title: the figure's title.
        panels: its panels.
        preset: the preset whose runs it draws (the family of the files the paper plotted).
        published: the authors' files the paper plotted in it (swarm_abm/data/published.csv),
            drawn dashed beside our curves of the same N, k (and rho, n_local).
        source: where the choice of ``published`` comes from (the paper's caption, or a guess).
    """

    title: str
    panels: tuple[Panel, ...]
    preset: str = DEFAULT_PRESET
    published: tuple[str, ...] = ()
    source: str = ""


QUICK = {"steps": 5_000, "seeds": 1, "widths": 17, "k_values": 13}
"""The reduced sweep of ``--quick``: T, seeds per point, densities per curve, k per curve."""

FULL = {"steps": PAPER_STEPS, "seeds": 3}
"""The paper's scale (with 3 seeds per point where the paper has one)."""


def spaced(values: Sequence[Any], count: int) -> list[Any]:
    """``count`` of the values, evenly spaced in the list, both ends kept (all if fewer)."""
    values = list(values)
    if len(values) <= count:
        return values
    picks = np.linspace(0, len(values) - 1, count).round().astype(int)
    return [values[i] for i in sorted(set(picks))]


def thin(values: Sequence[Any], quick: bool) -> list[Any]:
    """All values, or under ``quick`` a few of them ([`spaced`][]).

    A few: ``QUICK['widths']`` of the paper's widths, ``QUICK['k_values']`` of anything else.
    """
    values = list(values)
    if not quick:
        return values
    return spaced(values, QUICK["widths"] if values == list(PAPER_WIDTHS) else QUICK["k_values"])


def curve_widths(densities: int) -> list[float]:
    """``densities`` of the paper's widths, as [`thin`][] picks them ([`spaced`][]).

    So ``curve_widths(QUICK["widths"])`` are a quick sweep's widths.

    Raises:
        ValueError: unless ``densities`` >= 2.
    """
    if densities < 2:
        raise ValueError(f"densities: got {densities}, expected at least 2")
    return spaced(PAPER_WIDTHS, densities)


def curve_runs(params: Params, densities: int, steps: int, engine: str = "fast") -> list[Run]:
    """The runs of a density curve: ``params`` at ``densities`` of the paper's widths.

    A sweep's runs (one replicate, base seed 0), so a point of the dashboard's curves (and
    of those shipped with it, ``batch/make_phase_data.py``) is the run a sweep of the same
    point makes: same parameters, same seed and, run by
    [`run_chunk`][swarm_abm.sweep.run_chunk], the same row.
    """
    points = expand({"L": curve_widths(densities)}, base=params)
    return make_runs(points, seeds=1, steps=steps, engine=engine, base_seed=0)


_K1 = range(1, 50)  # k = 1..N-1: expand drops k > N - 1 for the smaller swarms
_NS = (20, 30, 40, 50)


LANDSCAPE_SIZES = (50, 40, 30, 20)
"""The swarm sizes of the k-rho landscape, N = 50 first (the size adaptive_k is fitted on:
a map stopped part-way has it)."""
LANDSCAPE_TRANSITION = {
    20: (0.011, 0.095),
    30: (0.009, 0.085),
    40: (0.0075, 0.08),
    50: (0.007, 0.075),
}
"""Per N, the densities where the best k gives Xi from 0.1 to 0.95, as a pilot placed them
(T = 20,000, one seed, k coarse, rho = 0.002 .. 0.8 in 24 log steps: docs/landscape.md),
each end moved outwards a little where the pilot's envelope was noisy."""
LANDSCAPE_INSIDE, LANDSCAPE_BELOW, LANDSCAPE_ABOVE = 25, 3, 2
"""Densities of the landscape: 25 log-spaced across each N's transition (its ends
included), continued in the same steps 3 below it and 2 above it."""
LANDSCAPE_BASE_K = {
    20: (1, 3, 6, 10, 14, 19),
    30: (1, 3, 7, 12, 18, 24, 29),
    40: (1, 3, 7, 12, 18, 25, 32, 39),
    50: (1, 3, 7, 12, 18, 25, 32, 40, 49),
}
"""The coarse k run at every density of the landscape: the map away from the ridge."""
RIDGE_GUESS = ({20: 11, 30: 15, 40: 16, 50: 19}, 0.0444, -0.9)
"""Where the ridge was expected, k* ~ k0 (rho / 0.0444)^-0.9: k0 the full-scale k* of
Fig. 7 (docs/paper), the slope that of N = 50's k* from rho = 0.02 to 0.08 there."""


def ridge_guess(n: int, rho: float) -> float:
    """The k* expected at density rho for N = n ([`RIDGE_GUESS`][])."""
    k0, rho0, slope = RIDGE_GUESS
    return k0[n] * (rho / rho0) ** slope


def landscape_densities(n: int) -> list[float]:
    """The densities for N = n: `LANDSCAPE_INSIDE` across its transition, a few either side."""
    low, high = LANDSCAPE_TRANSITION[n]
    step = math.log(high / low) / (LANDSCAPE_INSIDE - 1)
    steps = range(-LANDSCAPE_BELOW, LANDSCAPE_INSIDE + LANDSCAPE_ABOVE)
    return [float(f"{low * math.exp(step * i):.12g}") for i in steps]


def landscape_k(n: int, rho: float) -> list[int]:
    """The k run at density rho for N = n.

    The coarse set ([`LANDSCAPE_BASE_K`][]), and inside the transition every k within
    max(3, 15 %) of the expected k* ([`ridge_guess`][]).
    """
    ks = set(LANDSCAPE_BASE_K[n])
    low, high = LANDSCAPE_TRANSITION[n]
    if low * (1 - 1e-9) <= rho <= high * (1 + 1e-9):
        guess = ridge_guess(n, rho)
        ks |= {k for k in range(1, n) if abs(k - guess) <= max(3.0, 0.15 * guess)}
    return sorted(ks)


LANDSCAPE_ADAPTING = ("adaptive_k", "law_k")
"""The strategies that adapt k, run at every transition density of the landscape (starting
at [`ADAPTING_START_K`][]) and compared there with the ridge (the envelope over every k of
the map)."""
ADAPTING_START_K = 10
"""The k the strategies that adapt k start from wherever they are judged against a ridge:
the landscape, the unfitted sizes, the drops, the search (batch/fit_adaptive_k.py) and the
paired study (swarm_abm.decide)."""


UNFITTED_SIZES = (100, 150)
"""Swarm sizes that nothing was fitted on, larger than the map's: the strategies that adapt
k are judged there against a ridge of their own (the ``landscape_unfitted`` figure)."""
HELDOUT_SIZES = (200,)
"""A swarm size mapped after the adopted rule (``law_feedback_k``'s defaults) was fixed:
nothing was fitted on it and no choice was made after seeing it, so the rule is judged
there on a size it never saw in any way (the ``landscape_heldout`` figure, then
batch/decide.py ``--sizes 200``)."""
UNSEEN_SIZES = (300,)
"""A swarm size mapped after ``law_feedback_k`` missed at N = 200 (docs/beyond.md), and
before the rule that is to mend that miss is fixed: the next rule is judged there on a size
it never saw (the ``landscape_unseen`` figure). Larger than every other size, since the
miss grows with N."""
FIT_SIZES = (30, 70)
"""The sizes the strategies that adapt k are fitted on together (batch/fit_adaptive_k.py):
N = 30 from the landscape's map, N = 70 from a map of its own (the ``landscape_fit``
figure). Every other size mapped (N = 20, 40, 50 and the unfitted ones) is one the fit
never saw."""
SIZE_TRANSITION = {
    70: (0.005, 0.07),
    100: (0.005, 0.065),
    150: (0.0035, 0.06),
    200: (0.003, 0.055),
    300: (0.0025, 0.05),
}
"""The transitions of the sizes mapped one by one, outside the landscape: extrapolated (not
a pilot): the ends of N = 20..50's transitions ([`LANDSCAPE_TRANSITION`][]) move as
N^-0.49 (low) and N^-0.26 (high); the low ends of N = 70 and 150 are moved lower still,
since at N = 100 the low end's Xi* was already 0.10 (N = 200's as 150's)."""
SIZE_DENSITIES = {70: 8, 100: 8, 150: 9, 200: 7, 300: 7}
"""Densities per size mapped one by one, log-spaced across its transition, ends included."""
SIZE_BASE_K = {
    # every part of 1..N-1 at once (at most 40 % apart), as for N = 150
    70: (1, 2, 4, 6, 9, 13, 18, 24, 31, 40, 50, 60, 69),
    100: (1, 5, 10, 20, 35, 50, 70, 99),
    # every part of 1..N-1 at once (at most 36 % apart): at N = 100 the law's guess was low
    # where k* is large, so the ridge of N = 150 is not looked for round the guess alone.
    150: (1, 2, 4, 7, 10, 14, 19, 25, 32, 40, 50, 60, 72, 85, 100, 115, 130, 149),
    # as for N = 150, at most 36 % apart over 1..N-1, one k fewer per density: it costs
    # about twice as much a run
    200: (1, 2, 4, 7, 10, 14, 19, 25, 33, 44, 58, 76, 100, 125, 155, 199),
    # as for N = 200, at most 36 % apart over 1..N-1
    300: (1, 2, 4, 7, 10, 14, 19, 25, 33, 44, 58, 76, 100, 130, 170, 230, 299),
}
"""The coarse k run at every density of a size mapped one by one."""
SIZE_GUESS = (0.555, -0.527)
"""Where its other k are placed: k*/N = a (rho N)^b with the map's law of 2026-12-17
(docs/landscape.md); k is run at 0.7 .. 1.4 times that. It places the runs only: the ridge
is read off them."""


FIT_MAPPED = tuple(n for n in FIT_SIZES if n in SIZE_TRANSITION)
"""The fit sizes with a map of their own (the ``landscape_fit`` figure): N = 70."""
MAPS = {
    "landscape": LANDSCAPE_SIZES,
    "landscape_unfitted": UNFITTED_SIZES,
    "landscape_fit": FIT_MAPPED,
    "landscape_heldout": HELDOUT_SIZES,
    "landscape_unseen": UNSEEN_SIZES,
}
"""Each figure that maps the k-rho landscape, and the sizes it maps (its store is
``<folder>/<figure>/runs.sqlite``, e.g. docs/landscape/runs.sqlite)."""


def size_densities(n: int) -> list[float]:
    """The densities of the size N = n mapped one by one ([`SIZE_TRANSITION`][])."""
    low, high = SIZE_TRANSITION[n]
    count = SIZE_DENSITIES[n]
    step = math.log(high / low) / (count - 1)
    return [float(f"{low * math.exp(step * i):.12g}") for i in range(count)]


def size_k(n: int, rho: float) -> list[int]:
    """The k run at density rho for the size N = n mapped one by one: coarse, round the guess."""
    a, b = SIZE_GUESS
    guess = n * a * (rho * n) ** b
    near = {round(guess * f) for f in (0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.4)}
    return sorted({k for k in (*SIZE_BASE_K[n], *near) if 1 <= k <= n - 1})


def landscape_transition(n: int) -> list[float]:
    """The landscape's densities inside N = n's transition (as the pilot placed it)."""
    low, high = LANDSCAPE_TRANSITION[n]
    return [r for r in landscape_densities(n) if low * (1 - 1e-9) <= r <= high * (1 + 1e-9)]


def landscape_width(n: int, rho: float) -> float:
    """The width of the landscape's point of N = n at density rho, as its sweep ran it."""
    return canonical(math.sqrt(n / rho))


# -- the density drops --------------------------------------------------------------------

DROP_AT = 0.5
"""The ``drops`` study's drop comes after this fraction of T (mid-run: T = 100,000 steps,
the drop after 50,000, recovery judged over the 50,000 after it)."""
DROPS = {"loss": (40, 20), "widening": (50, 50)}
"""The two drops the paper names, each halving rho, as (N before, N after): half of N = 40
lost (20 remain), or the arena of N = 50 widened by sqrt 2 (the ``expand_factor`` default)."""
RECOVERY_WINDOWS = 100
"""A recovery run of the ``drops`` study is read in this many equal windows of T (1,000
steps each at T = 100,000)."""
RECOVERY_DENSITIES = 3
"""Densities per drop whose runs are also run read in windows, for the recovery (spread
over those whose ridge after the drop is in the transition)."""


@dataclass(frozen=True)
class DropPoint:
    """One density of the ``drops`` study: a swarm before its drop and the map point after it.

    Attributes:
        drop: ``"loss"`` or ``"widening"`` ([`DROPS`][]).
        N: trackers before the drop.
        L: the arena's width before the drop.
        N_after: trackers after it.
        L_after: the width after it: a width of the map of N_after (after a widening, to
            the rounding of L x sqrt 2: 1e-11 relative).
        rho_after: the density after the drop, a density of the map of N_after.
        k_before: the ridge's k* of N at the density before the drop, N / L^2.
        k_before_read: how k_before was read off N's ridge
            ([`landscape.k_star_at`][swarm_abm.landscape.k_star_at]).
        k_after: the ridge's k* of N_after at rho_after (a point of the map).
        xi_star: the ridge's Xi* there (NaN if the ridge lacks the point).
        xi_star_unbiased: the ridge's Xi* there on held-out seeds
            ([`landscape.held_out_best`][swarm_abm.landscape.held_out_best]; NaN without).
        xi_star_unbiased_sem: its standard error.
    """

    drop: str
    N: int
    L: float
    N_after: int
    L_after: float
    rho_after: float
    k_before: int
    k_before_read: str
    k_after: int
    xi_star: float
    xi_star_unbiased: float = math.nan
    xi_star_unbiased_sem: float = math.nan

    @property
    def rho(self) -> float:
        """The density before the drop, N / L^2."""
        return self.N / self.L**2


def drop_points(drop: str, ridge: Any = None) -> list[DropPoint]:
    """The densities of one drop of the ``drops`` study: where the map has the density after.

    At every transition density of the map of N_after ([`landscape_transition`][]): after a
    loss, N = 40 in the arena of the map's point of N = 20 (the same L: the 20 that remain
    are exactly at that point); after a widening, N = 50 in an arena sqrt 2 narrower than
    the map's point of N = 50 (to 12 digits, as every width of a sweep). The fixed k are
    the ridge's: k* before at N / L^2 from N's ridge, k* after at the map point.

    Args:
        drop: a key of [`DROPS`][].
        ridge: the ridge to read k* from (default: the shipped map's,
            [`landscape.shipped_ridge`][swarm_abm.landscape.shipped_ridge]).

    Returns:
        One [`DropPoint`][] per density, in rising density; none if the ridge lacks N.
    """
    ridge = landscape.shipped_ridge() if ridge is None else ridge
    n, n_after = DROPS[drop]
    if not {n, n_after} <= set(ridge["N"]):
        return []
    out = []
    for rho_after in landscape_transition(n_after):
        width = landscape_width(n_after, rho_after)
        before = width if drop == "loss" else canonical(width / Params.expand_factor)
        k_before, read = landscape.k_star_at(ridge, n, n / before**2)
        k_after, _ = landscape.k_star_at(ridge, n_after, n_after / width**2)
        star = ridge[(ridge["N"] == n_after) & np.isclose(ridge["L"], width, rtol=1e-9, atol=0)]
        stars = [
            float(star[c].iloc[0]) if len(star) and c in star else math.nan
            for c in ("xi_star", "xi_star_unbiased", "xi_star_unbiased_sem")
        ]
        point = (drop, n, before, n_after, width, rho_after, k_before, read, k_after)
        out.append(DropPoint(*point, *stars))
    return out


def _drop_panel(drop: str) -> Panel:
    """One drop of the ``drops`` figure: per density, the two fixed k and the adapting."""
    n, n_after = DROPS[drop]
    points = drop_points(drop)
    groups = tuple(
        (
            {"L": (p.L,), "k": tuple(sorted({p.k_before, p.k_after}))},
            {"L": (p.L,), "k": (ADAPTING_START_K,), "strategy": LANDSCAPE_ADAPTING},
        )
        for p in points
    )
    inside = tuple(p.L for p in points if in_transition(p.xi_star))
    loss = drop == "loss"
    return Panel(
        "rho_after",
        "xi_after",
        {"N": n, **({"failure_fraction": (n - n_after) / n} if loss else {})},
        groups,
        {},
        ("drops",),
        fail_at=DROP_AT if loss else None,
        expand_at=None if loss else DROP_AT,
        windows=RECOVERY_WINDOWS,
        windowed=inside,
    )


def _landscape(n: int) -> Panel:
    """The landscape of N = n: at each density, its k (one curve set per density)."""
    curves = tuple({"rho": (rho,), "k": landscape_k(n, rho)} for rho in landscape_densities(n))
    return Panel("k", "xi", {"N": n}, curves, {}, ("landscape",))


def _size_maps(sizes: tuple[int, ...]) -> tuple[Panel, ...]:
    """Sizes mapped one by one: each size's map along k, then the strategies that adapt k."""
    maps = tuple(
        Panel(
            "k",
            "xi",
            {"N": n},
            tuple({"rho": (rho,), "k": size_k(n, rho)} for rho in size_densities(n)),
            {},
            ("landscape",),
        )
        for n in sizes
    )
    return maps + tuple(_adapting(n, size_densities(n)) for n in sizes)


def _adapting(n: int, densities) -> Panel:
    """The strategies that adapt k at N = n's map densities, run after it, against its ridge."""
    return Panel(
        "rho",
        "xi",
        {"N": n, "k": ADAPTING_START_K},
        {"strategy": LANDSCAPE_ADAPTING},
        {"rho": densities},
        ("landscape",),
    )


def _density(y: str, fixed: dict, curves: dict, marks: tuple[str, ...] = ()) -> Panel:
    return Panel("rho", y, fixed, curves, DENSITY_SWEEP, marks)


def _at_rho(x: str, y: str, rho: float, marks: tuple[str, ...] = ()) -> Panel:
    return Panel(x, y, {"rho": rho}, {"N": _NS}, {"k": _K1}, marks)


def _files(pattern: str, *values: object, metrics: Sequence[str] = ("score", "engagement")):
    """The authors' file names ``pattern`` with each value and metric word filled in."""
    return tuple(pattern.format(v, m) for v in values for m in metrics)


_K_SWEEPS = ("20agents_ne21r2", "30agents_ne26", "40agents_ne30", "50agents_ne33r5")
_DENSITY_NE = _files("50agents_ne_k{}_v15_{}.csv", 5, 15, 20, 35, metrics=("score", "engagement"))
_DENSITY_NE_LOCAL = _files("50agents_ne_k{}_v15_{}.csv", 5, 15, 20, 35, metrics=("density",))
_E10 = _files("50agents_ne_k{}_v15_{}_e10.csv", 5, 10, 20, 30, 40)
_K_NM = _files("50agents_ne{}_v15_nm_{}.csv", 35, 30, 25)
_1T = _files("1T_k{}_50agents_v15_{}.csv", 10, 15, 25)
LEGACY_PUBLISHED = (
    *_files("50agents_ne_k5_v15_{1}_e10.csv", 5),
    *_files("1T_k10_50agents_v15_{1}.csv", 10),
    *_files("50agents_ne_k{}_v15_{}.csv", 15, 20, metrics=("score", "engagement", "density")),
)
"""The four N = 50 curves first compared with (k = 5, 10, 15, 20), one file each."""


class Catalogue(collections.UserDict):
    """Figures by name; a figure given as a function is made when first asked for, then kept.

    The ``drops`` figure's panels read their k off the shipped map's ridge: made lazily,
    importing this module reads no file and computes nothing.
    """

    def __getitem__(self, name: str) -> Figure:
        figure = self.data[name]
        if callable(figure):
            figure = self.data[name] = figure()
        return figure


_FIGURES: dict[str, Figure | Callable[[], Figure]] = {
    "fig1": Figure(
        "Tracking performance vs density, N = 20..50",
        tuple(_density("xi", {"k": k}, {"N": _NS}, ("phases",)) for k in (10, 15, 25)),
        REFERENCE_PRESET,
        tuple(f for f in _1T if "score" in f),
        "README of the data: the Fig. 1 files are 1T_k*_50agents_* (only N = 50 is shipped)",
    ),
    "fig2": Figure(
        "Tracking performance and density difference vs density, N = 50",
        tuple(_density(y, {"N": 50}, {"k": (5, 15, 20, 35)}) for y in ("xi", "delta_rho")),
        KFAMILY_PRESET,
        (*_DENSITY_NE, *_DENSITY_NE_LOCAL),
        "a guess: the caption names no k; the ne_k*_density files are the only plain-series "
        "rho_L files of N = 50 and have the k = 5, 15, 20, 35 of Fig. 3",
    ),
    "fig3": Figure(
        "Tracking performance and exploration ratio vs density, N = 50",
        tuple(_density(y, {"N": 50}, {"k": (5, 15, 20, 35)}, ("phases",)) for y in ("xi", "theta")),
        KFAMILY_PRESET,
        _DENSITY_NE,
        "the paper plots 50agents_ne_k5_* and 50agents_ne_k35_*; k = 15, 20 from the same "
        "series (the caption says k = 5, 15, 25, 35; no ne_k25 file is shipped)",
    ),
    "fig4": Figure(
        "Crossover in k and the optimal exploration ratio, N = 50",
        (
            _density("xi", {"N": 50}, {"k": (5, 10, 20, 30, 40)}, ("crossover",)),
            _density("theta", {"N": 50}, {"k": (5, 10, 20, 30, 40)}),
            Panel(
                "theta",
                "xi",
                {"N": 50},
                {"rho": (0.080, 0.056, 0.041)},
                {"k": range(2, 41)},
                ("optimum",),
            ),
        ),
        KFAMILY_PRESET,
        (*_E10, *_K_NM),
        "(a), (b): the _e10 files (k = 5, 10, 20, 30, 40, as plotted); (c): the k_nm files "
        "50agents_ne25/30/35_v15_nm_* (whose family is not known)",
    ),
    "fig5": Figure(
        "Exploration ratio vs density, N = 20..50",
        tuple(_density("theta", {"k": k}, {"N": _NS}) for k in (10, 15, 25)),
        REFERENCE_PRESET,
        tuple(f for f in _1T if "engagement" in f),
        "a guess: the Theta files of Fig. 1's series (only N = 50 is shipped)",
    ),
    "fig6": Figure(
        "Exploration ratio vs k/N at rho = 0.0444",
        (_at_rho("k_over_N", "theta", 0.0444),),
        KFAMILY_PRESET,
        _files("{}_v15_{}.csv", *_K_SWEEPS, metrics=("engagement", "score")),
        "README of the data: the sweep = k files",
    ),
    "fig7": Figure(
        "Tracking performance vs k and k/N at rho = 0.0444",
        (_at_rho("k", "xi", 0.0444, ("optimum",)), _at_rho("k_over_N", "xi", 0.0444)),
        KFAMILY_PRESET,
        _files("{}_v15_{}.csv", *_K_SWEEPS),
        "README of the data: the sweep = k files",
    ),
    "fig8": Figure(
        "Tracking performance vs k and k/N at rho = 0.02",
        (_at_rho("k", "xi", 0.02, ("optimum",)), _at_rho("k_over_N", "xi", 0.02)),
        KFAMILY_PRESET,
        (),
        "no file at rho = 0.02 is shipped; the preset a guess (the k sweeps' family)",
    ),
    "fig9": Figure(
        "Adaptive search-and-track strategy vs the rudimentary baseline, N = 50, k = 10",
        (_density("xi", {"N": 50, "k": 10}, {"strategy": ("adaptive", "baseline")}),),
        REFERENCE_PRESET,
        ("1T_k10_50agents_v15_score.csv",),
        "a guess: the adaptive curve as in Fig. 1 (k = 10); the baseline's file is not shipped",
    ),
    "figA1": Figure(
        "Local density from 3..16 neighbours, N = 50, k = 20",
        (_density("rho_local", {"N": 50, "k": 20}, {"n_local": (3, 4, 6, 10, 16)}, ("diagonal",)),),
        E10_PRESET,
        _files("50agents_ne_k20_v15_{1}_e10_r{0}.csv", 3, 4, 6, 10, 16, metrics=("density",)),
        "the density_e10_localnN files (rho_L from N neighbours)",
    ),
    "landscape": Figure(
        "The k-rho landscape: Xi over density and connectivity, N = 20..50, and its ridge k*",
        (
            *(_landscape(n) for n in LANDSCAPE_SIZES),
            # Run after the map: the strategies that adapt k, against its ridge.
            *(_adapting(n, landscape_transition(n)) for n in LANDSCAPE_SIZES),
        ),
        KFAMILY_PRESET,
    ),
    "landscape_unfitted": Figure(
        "Strategies that adapt k against the ridge of a swarm size nothing was fitted on",
        _size_maps(UNFITTED_SIZES),
        KFAMILY_PRESET,
    ),
    "landscape_fit": Figure(
        "The map of N = 70, the second size the strategies that adapt k are fitted on, and "
        "those strategies against its ridge",
        _size_maps(FIT_MAPPED),
        KFAMILY_PRESET,
    ),
    "landscape_heldout": Figure(
        "The map of N = 200, a size mapped after the adopted rule was fixed, and the "
        "strategies that adapt k against its ridge",
        _size_maps(HELDOUT_SIZES),
        KFAMILY_PRESET,
    ),
    "landscape_unseen": Figure(
        "The map of N = 300, a size mapped after the adopted rule missed at N = 200, and the "
        "strategies that adapt k against its ridge",
        _size_maps(UNSEEN_SIZES),
        KFAMILY_PRESET,
    ),
    "drops": lambda: Figure(
        "Both drops the paper names, at T / 2: half of N = 40 lost, or the arena of N = 50 "
        "widened by sqrt 2; Xi after the drop against the map's ridge",
        tuple(_drop_panel(drop) for drop in DROPS),
        KFAMILY_PRESET,
    ),
    "published": Figure(
        "The curves the authors published (N = 50, k = 5, 10, 15, 20), reproduced",
        tuple(_density(y, {"N": 50}, {"k": (5, 10, 15, 20)}, ("phases",)) for y in ("xi", "theta")),
        REFERENCE_PRESET,
        LEGACY_PUBLISHED,
        "the four curves first compared with (one file each, two families)",
    ),
}
FIGURES = Catalogue(_FIGURES)
"""Every figure of the paper; the k-rho maps (``landscape``, ``landscape_unfitted``,
``landscape_fit``) and ``drops`` (beyond the paper); and ``published``: the four N = 50
curves first compared with (swarm_abm/data/published.csv), whose runs the paper's figures
share. ``python batch/phase_sweep.py`` draws the paper's and ``published``
([`DEFAULT_FIGURES`][])."""

DEFAULT_FIGURES = tuple(
    name for name in FIGURES if not name.startswith("landscape") and name != "drops"
)
"""The figures drawn when none is named. The landscape (4,410 runs at full scale, about an
hour on 2 cores) is run by name: ``phase_sweep.py --figure landscape``; so is the ``drops``
study, which reads its fixed k off the landscape's map."""


def figure_runs(
    names: Iterable[str],
    quick: bool = False,
    seeds: int | None = None,
    steps: int | None = None,
    engine: str = "fast",
    base_seed: int = 0,
    base: Params | None = None,
) -> list[Run]:
    """The runs that figures ``names`` need (each run once, however many figures share it).

    Args:
        names: keys of [`FIGURES`][].
        quick: the reduced sweep ([`QUICK`][]) instead of the paper's scale ([`FULL`][]).
        seeds: replicates per point (default 3, or 1 under ``quick``).
        steps: T (default 100,000, or [`QUICK`][]'s under ``quick``).
        engine: ``"fast"`` or ``"mesa"``.
        base_seed: the sweep's base seed.
        base: the parameters the figures do not set (default: each figure's ``preset``).

    Returns:
        The runs, then those also read in windows
        ([`Panel.windowed_points`][swarm_abm.paper.Panel.windowed_points]): the same runs,
        under keys of their own.

    Raises:
        ValueError: for an unknown figure name.
    """
    scale = QUICK if quick else FULL
    points = []
    windowed: dict[int, list[Params]] = {}
    for name in names:
        if name not in FIGURES:
            raise ValueError(f"figure: got {name!r}, expected one of {', '.join(FIGURES)}")
        preset = base or Params.preset(FIGURES[name].preset)
        for panel in FIGURES[name].panels:
            for _, curve in panel.curve_points(quick, preset, steps):
                points.extend(curve)
            if panel.windows:
                windowed.setdefault(panel.windows, []).extend(
                    panel.windowed_points(quick, preset, steps)
                )
    seeds, steps = seeds or scale["seeds"], steps or scale["steps"]
    runs = make_runs(points, seeds, steps, engine, base_seed)
    for windows, at in windowed.items():
        runs += make_runs(at, seeds, steps, engine, base_seed, windows)
    return runs
