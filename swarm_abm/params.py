"""The model's parameters and strategies: the one place where each is described.

Every parameter is one field of [`Params`][], declared with [`param`][]: its default,
its bounds, what it means and which strategies use it. The model's constructor, the
compiled code's ``swarm_abm.algorithms.KernelParams``, the command lines
(``python -m swarm_abm``, ``batch/phase_sweep.py grid``) and the dashboard's inputs are
all derived from these fields, so a new numeric parameter is one line here (and its use).

Every strategy is one [`Strategy`][] record in [`STRATEGY`][]: which of the paper's
mechanisms it switches on, the fields only it reads and its own defaults for them. The
rest of the package asks the record (``params.rules.memory``), never compares the
strategy's name.

A run's identity (what makes a stored run the same run) is [`Params.identity`][], with
the one table of how rows stored by older versions read ([`LATER_FIELDS`][]).

Names are those of docs/model.md; the defaults are the ``kfamily`` preset ([`PRESETS`][]),
which reproduces the family of the authors' files that the paper's connectivity figures
plot (docs/fidelity.md). [`Params.preset`][] gives the others.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import numbers
import types
import typing
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple

MODEL_VERSION = 1
"""The version of the model's behaviour. Runs stored so far are version 1; a change of
behaviour (not of speed) raises it, which gives every run a new key ([`Params.identity`][])."""

ENGINES = ("mesa", "fast")
"""``mesa``: the step run agent by agent in Python. ``fast``: the same step compiled by numba."""

PRESETS = ("kfamily", "reference", "paper")
"""Named sets of constants, each reproducing one family of the authors' published files
(docs/fidelity.md). ``kfamily`` (the defaults): the family of the paper's k sweeps (Figs. 2,
3, 4c, 6, 7): trackers keep no memory of a sighting (memory = 0: a sighting is used in the
step it is made only; Fig. 4c's files are tagged ``nm``) and explore with R up to
R_max = 7. ``reference``: memory = 20 and R_max = 6, the family of the authors' Julia file
(Fig. 1's ``1T_k*_50agents`` files). ``paper``: ``reference`` with the weights printed in
the paper (omega = 1, c = 0.5)."""
_REFERENCE = {"memory": 20, "R_max": 6.0}
PRESET_CHANGES = {
    "kfamily": {},
    "reference": _REFERENCE,
    "paper": {**_REFERENCE, "w": 1.0, "c": 0.5},
}
"""Each preset as changes to the defaults."""


# -- strategies -------------------------------------------------------------------------


@dataclass(frozen=True)
class Strategy:
    """One strategy of the trackers: which mechanisms of the paper it uses.

    Args:
        name: what ``Params.strategy`` calls it.
        doc: one line on what it is.
        adaptive_repulsion: the repulsion radius adapts (paper Algorithm 2, between R_min
            and R_max, starting at R_min); otherwise it stays at R_max.
        memory: a sighting stays usable for ``memory`` steps; otherwise for none.
        adapts_k: each tracker adapts its own k, by the exploring fraction it hears
            ([`swarm_abm.algorithms.adapt_connectivity`][]) or, with ``k_from_density``,
            by its own local density; otherwise every tracker keeps ``k``.
        k_from_density: under ``adapts_k``, k follows the k-rho map's law of k* at the
            tracker's own rho_L ([`swarm_abm.algorithms.connectivity_from_density`][]).
        k_feedback: under ``k_from_density``, the exploring fraction a tracker hears corrects
            the law's k, as it steers ``adaptive_k``'s, and k has a ceiling below N - 1.
        fields: the Params fields this strategy reads and some strategies do not: they name
            the runs of every strategy that reads them, and no other's.
        defaults: its own defaults, for some of its ``fields``: a Params of this strategy
            takes them where it is not given the field (``Params(strategy=...)``).
    """

    name: str
    doc: str
    adaptive_repulsion: bool = True
    memory: bool = True
    adapts_k: bool = False
    k_from_density: bool = False
    k_feedback: bool = False
    fields: tuple[str, ...] = ()
    defaults: dict[str, Any] = dataclasses.field(default_factory=dict, hash=False)

    def uses(self, feature: str | None) -> bool:
        """Whether this strategy has ``feature`` (a flag's name; None: every strategy has it)."""
        return feature is None or bool(getattr(self, feature))

    def default_of(self, name: str) -> Any:
        """The default of field ``name`` under this strategy: its own, else the field's."""
        return self.defaults.get(name, PARAMETERS[name].default)

    def field_defaults(self) -> dict[str, Any]:
        """The fields it has defaults of its own for, at the fields' defaults instead.

        What a rule searched or judged before the strategy had defaults of its own ran
        with: passed explicitly, a stored run of it keeps its key.
        """
        return {name: PARAMETERS[name].default for name in self.defaults}


ADAPTIVE_K_FIELDS = ("theta_target", "k_gain", "k_window", "k_adapted_for")
"""The fields ``adaptive_k`` reads and the paper's strategies do not."""
LAW_K_FIELDS = ("law_scale", "law_exponent", "law_window")
"""The fields ``law_k`` reads and the paper's strategies do not."""
LAW_FEEDBACK_K_FIELDS = (
    *LAW_K_FIELDS,
    *("theta_target", "law_gain", "theta_slope"),
    *("k_cap", "k_ceiling", "plateau_scale", "plateau_exponent"),
    *("count_cap", "count_exponent", "k_floor"),
)
"""The fields ``law_feedback_k`` reads and the paper's strategies do not."""
LAW_FEEDBACK_K_DEFAULTS = {
    # The adopted rule (docs/beyond.md, "The adopted rule"): bounded's best finalist of the
    # search across sizes (trial 27 of docs/adaptive_k/across/finalists.csv, learned on
    # N = 30 and 70), its ceiling the law's plateau at k_cap 1, chosen after bounded's own,
    # a fraction of N - 1, missed at N = 20. Unrounded: the constants its judged runs ran.
    "law_scale": 1.4251462041230223,
    "law_exponent": -0.44503720817971404,
    "law_window": 4179,
    "theta_target": 0.7719724271580142,
    "law_gain": 1.4545168219833084,
    "k_ceiling": "plateau",
}
"""``law_feedback_k``'s own defaults: where they differ from the fields' (which are
``adaptive_k``'s and ``law_k``'s, and what the search across sizes started from)."""

STRATEGY: dict[str, Strategy] = {
    s.name: s
    for s in (
        Strategy("adaptive", "the paper's search-and-track strategy (memory, adaptive R)"),
        Strategy(
            "baseline",
            "the rudimentary strategy of the paper's Fig. 9 (memoryless, R fixed at R_max)",
            adaptive_repulsion=False,
            memory=False,
        ),
        Strategy(
            "adaptive_k",
            "adaptive, with each tracker choosing its own k as it goes (beyond the paper)",
            adapts_k=True,
            fields=ADAPTIVE_K_FIELDS,
        ),
        Strategy(
            "law_k",
            "adaptive, with each tracker taking its k from the law of k* at its own local "
            "density (beyond the paper)",
            adapts_k=True,
            k_from_density=True,
            fields=LAW_K_FIELDS,
        ),
        Strategy(
            "law_feedback_k",
            "law_k, with the law's k corrected by the exploring fraction each tracker hears "
            "(beyond the paper)",
            adapts_k=True,
            k_from_density=True,
            k_feedback=True,
            fields=LAW_FEEDBACK_K_FIELDS,
            defaults=LAW_FEEDBACK_K_DEFAULTS,
        ),
    )
}
"""Every strategy, by name: the one table of them. [`add_strategy`][] adds one."""


def strategies() -> tuple[str, ...]:
    """The names of every strategy, those [`add_strategy`][] added among them."""
    return tuple(STRATEGY)


def add_strategy(strategy: Strategy) -> Strategy:
    """Add a strategy to [`STRATEGY`][] (its fields must be fields of [`Params`][]).

    Raises:
        ValueError: if the name is taken, a field is not a parameter or a default of its
            own is not one of its fields.
    """
    if strategy.name in STRATEGY:
        raise ValueError(f"strategy: {strategy.name!r} exists already")
    unknown = set(strategy.fields) - set(PARAMETERS)
    if unknown:
        raise ValueError(f"strategy {strategy.name!r}: not parameters: {', '.join(unknown)}")
    # a default of its own for a field it does not read would name no run and change none
    foreign = sorted(set(strategy.defaults) - set(strategy.fields))
    if foreign:
        raise ValueError(
            f"strategy {strategy.name!r}: defaults not its fields: {', '.join(foreign)}"
        )
    STRATEGY[strategy.name] = strategy
    return strategy


# -- how a parameter is described -------------------------------------------------------


class Bound(NamedTuple):
    """A bound that depends on other fields: how it reads (``"N-1"``) and its value."""

    text: str
    value: Callable[[Any], float]


ALWAYS = object()
"""``param(before=ALWAYS)``: the field has named runs from the first stored one."""


def param(
    default: Any,
    meaning: str,
    *,
    low: float | Bound | None = None,
    high: float | Bound | None = None,
    above: bool = False,
    choices: tuple[str, ...] | None = None,
    needs: str | None = None,
    kernel: bool = True,
    before: Any = ALWAYS,
) -> Any:
    """A field of [`Params`][], with what the rest of the package derives from it.

    Args:
        default: the value of the defaults (the ``kfamily`` preset).
        meaning: one line for a help text, a form's tooltip, a docstring.
        low: the least value allowed (a number or a [`Bound`][]), None for none.
        high: the largest value allowed, None for none.
        above: the value must be strictly above ``low``.
        choices: the values allowed for a text field.
        needs: the [`Strategy`][] flag the field is read under (``"memory"``,
            ``"adaptive_repulsion"``, ``"adapts_k"``); None: read by every strategy.
        kernel: a number the compiled code reads under the field's own name
            (``swarm_abm.algorithms.KernelParams``).
        before: the value every run had before the field existed ([`LATER_FIELDS`][]);
            [`ALWAYS`][] for the fields that named runs from the start. A new field
            gives it (usually its default: what the model did before it).
    """
    metadata = {
        "meaning": meaning,
        "low": low,
        "high": high,
        "above": above,
        "choices": choices,
        "needs": needs,
        "kernel": kernel,
        "before": before,
    }
    return dataclasses.field(default=default, metadata=metadata)


_N_MINUS_1 = Bound("N-1", lambda p: p.N - 1)
_R_MIN = Bound("R_min", lambda p: p.R_min)
_TWO_MARGINS = Bound("2 * wall_margin", lambda p: 2 * p.wall_margin)


K_ADAPTED_FOR = ("explorers", "all")
"""Under ``adaptive_k``, who listens to its adapted k: trackers in ``explore`` mode (those in
``track`` mode to at most the starting k), or every tracker (the first version of the rule)."""
COUNT_DENSITY = 0.05
"""The local density at which ``law_feedback_k``'s count is ``count_cap`` (near the top of
the transitions of N >= 100, where the best k was 14-19 at every size)."""
K_CEILINGS = ("fraction", "plateau")
"""Under ``law_feedback_k``, what k_cap is a fraction of: N - 1, or the law's plateau
(``Params.k_highest``)."""

FAILURE_FIELDS = ("failure_step", "failure_fraction")
"""The fields of a failure: they name a run only when it has one."""

EXPANSION_FIELDS = ("expand_step", "expand_factor")
"""The fields of a widening of the arena: they name a run only when it has one."""


@dataclass(frozen=True, kw_only=True)
class Params:
    """Every parameter of the model, validated on construction.

    Each field is described where it is declared ([`param`][]: default, bounds, meaning,
    the strategy flag it is read under); [`describe`][] lists them. In short: N trackers
    in a square of width L, each talking to its k nearest; speeds v_max and v_target;
    detection radius r_detect; memory t_mem; the attraction weights w (omega) and c; the
    adaptive repulsion between R_min and R_max (steps dR_explore, dR_track; exponent d);
    n_local neighbours for the local density; the target's waypoints (waypoint_reach,
    waypoint_timeout); the wall margin; the strategy ([`STRATEGY`][]) and
    ``adaptive_k``'s rule (theta_target, k_gain, k_window, k_adapted_for), ``law_k``'s
    (law_scale, law_exponent, law_window); a failure of failure_fraction of the trackers
    after failure_step steps, or a widening of the arena by expand_factor after expand_step
    steps (docs/model.md, "Density drops"; a run has at most one of the two).

    Fields are given by keyword. A field not given takes its default: its strategy's own
    where it has one ([`Strategy`][] ``defaults``: ``law_feedback_k``'s are the adopted
    rule's, [`LAW_FEEDBACK_K_DEFAULTS`][]), else the field's.

    Raises:
        ValueError: naming the parameter, the value given and what is allowed.
    """

    N: int = param(50, "number of trackers", low=2)
    L: float = param(
        30.0,
        "width of the square arena, centred on the origin",
        low=_TWO_MARGINS,
        above=True,
        kernel=False,
    )
    k: int = param(
        10,
        "connectivity: each tracker talks to its k nearest other trackers",
        low=1,
        high=_N_MINUS_1,
        kernel=False,
    )
    v_max: float = param(0.1, "tracker top speed", low=0)
    v_target: float = param(0.15, "target speed (constant; faster than the trackers)", low=0)
    r_detect: float = param(1.0, "a tracker sees the target at distance <= r_detect", low=0)
    memory: int = param(
        0,
        "steps a sighting stays usable after the step it is made in (t_mem)",
        low=0,
        needs="memory",
    )
    w: float = param(2.0, "inertia weight omega of the attraction velocity (paper: 1)", low=0)
    c: float = param(2.0, "social weight of the attraction velocity (paper: 0.5)", low=0)
    R_min: float = param(
        2.0,
        "lower bound of the adaptive repulsion radius",
        low=0,
        above=True,
        needs="adaptive_repulsion",
    )
    R_max: float = param(
        7.0, "upper bound of the adaptive repulsion radius (the fixed R without it)", low=_R_MIN
    )
    dR_explore: float = param(
        0.1,
        "repulsion radius increase per step while exploring",
        low=0,
        needs="adaptive_repulsion",
    )
    dR_track: float = param(
        0.75,
        "repulsion radius decrease per step while tracking",
        low=0,
        needs="adaptive_repulsion",
    )
    d: int = param(6, "repulsion exponent", low=1)
    n_local: int = param(
        6, "neighbours used for the local density (at most N - 1)", low=1, kernel=False
    )
    waypoint_reach: float = param(
        1.5, "the target picks a new waypoint once it is this close to it", low=0
    )
    waypoint_timeout: int = param(
        200, "the target picks a new waypoint after this many steps at the latest", low=1
    )
    wall_margin: float = param(
        0.5, "trackers are kept this far inside the walls", low=0, kernel=False
    )
    strategy: str = param("adaptive", "the trackers' strategy", choices=STRATEGY, kernel=False)
    theta_target: float = param(
        0.55,
        "the exploring fraction heard around a tracker at which it keeps its starting k",
        low=0,
        high=1,
        needs="adapts_k",
    )
    k_gain: float = param(
        70.0,
        "neighbours added per unit of exploring fraction above theta_target",
        low=0,
        needs="adapts_k",
    )
    k_window: int = param(
        3_000,
        "steps over which k relaxes to its goal (the running average's time constant)",
        low=1,
        needs="adapts_k",
    )
    k_adapted_for: str = param(
        "explorers",
        "who follows the adapted k: the explorers (a tracker that tracks keeps at most the "
        "starting k) or all trackers",
        choices=K_ADAPTED_FOR,
        needs="adapts_k",
        kernel=False,
        before="all",
    )
    law_scale: float = param(
        0.823,
        "the law's scale a: each tracker listens to N a (rho_L N)^b, rho_L its local density",
        low=0,
        above=True,
        needs="adapts_k",
    )
    law_exponent: float = param(
        -0.511,
        "the law's exponent b: each tracker listens to N a (rho_L N)^b",
        low=-3,
        high=3,
        needs="adapts_k",
    )
    law_window: int = param(
        4_710,
        "steps over which k relaxes to the law's k at the tracker's rho_L",
        low=1,
        needs="adapts_k",
    )
    law_gain: float = param(
        1.4,
        "the fraction of N added to the law's k per unit of exploring fraction above the set "
        "point (70 neighbours at N of 50, as adaptive_k's k_gain)",
        low=0,
        needs="k_feedback",
    )
    theta_slope: float = param(
        0.0,
        "how the set point follows the tracker's rho_L: theta_target + theta_slope ln(rho_L N)",
        low=-1,
        high=1,
        needs="k_feedback",
    )
    k_cap: float = param(
        1.0,
        "the largest k a tracker takes, as a fraction of k_ceiling's k (N - 1 or the plateau)",
        low=0,
        high=1,
        above=True,
        needs="k_feedback",
    )
    k_ceiling: str = param(
        "fraction",
        "what k_cap is a fraction of: N - 1 (fraction) or the law's plateau, "
        "plateau_scale N^plateau_exponent, at most N - 1 (plateau)",
        choices=K_CEILINGS,
        needs="k_feedback",
        kernel=False,
        before="fraction",
    )
    plateau_scale: float = param(
        1.657,
        "the plateau's scale A: the best k at low density is A N^c (the best_k law's, "
        "swarm_abm/data/landscape_law.json)",
        low=0,
        above=True,
        needs="k_feedback",
        kernel=False,
        before=1.657,
    )
    plateau_exponent: float = param(
        0.7842,
        "the plateau's exponent c: the best k at low density is A N^c (the best_k law's)",
        low=0,
        high=2,
        needs="k_feedback",
        kernel=False,
        before=0.7842,
    )
    count_cap: float | None = param(
        None,
        "a count the law's k is at most: count_cap (rho_L / "
        f"{COUNT_DENSITY:g})^-count_exponent, before the feedback (none: no such count)",
        low=0,
        above=True,
        needs="k_feedback",
        kernel=False,
        before=None,
    )
    count_exponent: float = param(
        1.0,
        "how fast that count falls with the tracker's rho_L (count_cap's exponent)",
        low=0,
        high=5,
        needs="k_feedback",
        before=1.0,
    )
    k_floor: float = param(
        1.0,
        "the least k level a tracker takes (at most the ceiling)",
        low=1,
        needs="k_feedback",
        kernel=False,
        before=1.0,
    )
    failure_step: int | None = param(
        None,
        "the step after which failure_fraction of the trackers fail (none: no failure)",
        low=0,
        kernel=False,
        before=None,
    )
    failure_fraction: float = param(
        0.5,
        "the fraction of the N trackers that fail, rounded half up; 2 must remain",
        low=0,
        high=1,
        kernel=False,
    )
    expand_step: int | None = param(
        None,
        "the step after which the arena widens by expand_factor (none: it never widens)",
        low=0,
        kernel=False,
        before=None,
    )
    expand_factor: float = param(
        math.sqrt(2),
        "the arena's new width over its old when it widens (sqrt 2 halves the density)",
        low=1,
        above=True,
        kernel=False,
    )

    @classmethod
    def paper(cls, **changes: Any) -> Params:
        """The paper's printed values (omega = 1, c = 0.5), with any changes given."""
        return cls.preset("paper", **changes)

    @classmethod
    def preset(cls, name: str, **changes: Any) -> Params:
        """Params of a named preset ([`PRESETS`][]; ``"kfamily"`` is the defaults)."""
        if name not in PRESETS:
            raise ValueError(f"preset: got {name!r}, expected one of {', '.join(PRESETS)}")
        return cls(**{**PRESET_CHANGES[name], **changes})

    def replace(self, **changes: Any) -> Params:
        """A copy with some fields changed, validated again.

        A new strategy brings its own defaults ([`Strategy`][] ``defaults``) for the
        fields not changed that are at the old strategy's default: Params's own defaults
        do the same.
        """
        new = STRATEGY.get(changes.get("strategy", self.strategy))
        if new is not None and new is not self.rules:
            for name in {*self.rules.defaults, *new.defaults} - changes.keys():
                if getattr(self, name) == self.rules.default_of(name):
                    changes[name] = new.default_of(name)
        return dataclasses.replace(self, **changes)

    def identity(self, version: int = MODEL_VERSION) -> dict[str, Any]:
        """What makes a run of these parameters the same run: the fields its key hashes.

        Every field and the model's version, but for the fields of a [`Strategy`][]'s
        ``fields`` that this run's strategy does not read (they change nothing there), a
        failure's fields in a run without one, a widening's in a run without one, and a field
        (or version) at the value of [`LATER_FIELDS`][] (so that runs stored before it
        existed keep their keys).
        """
        fields = dataclasses.asdict(self) | {"model_version": version}
        # A field another strategy reads too stays: it names this strategy's runs as well.
        for strategy in STRATEGY.values():
            for name in set(strategy.fields) - set(self.rules.fields):
                fields.pop(name, None)
        for step, names in (
            (self.failure_step, FAILURE_FIELDS),
            (self.expand_step, EXPANSION_FIELDS),
        ):
            if step is None:
                for name in names:
                    del fields[name]
        for name, before in LATER_FIELDS.items():
            if name in fields and fields[name] == before:
                del fields[name]
        return fields

    @property
    def rules(self) -> Strategy:
        """The record of this strategy ([`STRATEGY`][])."""
        return STRATEGY[self.strategy]

    @property
    def rho(self) -> float:
        """Swarm density N / L^2 (paper Eq. 6)."""
        return self.N / self.L**2

    @property
    def memory_steps(self) -> int:
        """The memory the model uses: 0 under a memoryless strategy."""
        return self.memory if self.rules.memory else 0

    @property
    def R_start(self) -> float:
        """Every tracker's first repulsion radius: R_min if it adapts, else R_max for good."""
        return self.R_min if self.rules.adaptive_repulsion else self.R_max

    @property
    def k_most(self) -> int:
        """The most neighbours a tracker may listen to: N - 1 if it adapts k, else k."""
        return self.N - 1 if self.rules.adapts_k else self.k

    @property
    def n_failed(self) -> int:
        """Trackers failing at ``failure_step``: failure_fraction * N, rounded half up (or 0)."""
        if self.failure_step is None:
            return 0
        return math.floor(self.failure_fraction * self.N + 0.5)

    @property
    def k_highest(self) -> float:
        """The largest k level a tracker takes: ``law_feedback_k``'s ceiling, else N - 1.

        k_cap of N - 1 (``k_ceiling`` "fraction"), or of the law's plateau A N^c
        ("plateau", at most N - 1): the best k at low density grows as N^0.78, not as N
        (docs/landscape), so a fixed fraction of N - 1 that suits one size is too low for a
        small swarm and too high for a large one. At least 1.
        """
        if not self.rules.k_feedback:
            return self.N - 1.0
        top = self.N - 1.0
        if self.k_ceiling == "plateau":
            top = min(self.plateau_scale * self.N**self.plateau_exponent, top)
        return max(1.0, self.k_cap * top)

    @property
    def k_lowest(self) -> float:
        """The least k level a tracker takes: ``law_feedback_k``'s ``k_floor``, else 1.

        At most [`k_highest`][Params.k_highest], so that a floor above a small swarm's
        ceiling leaves k at the ceiling.
        """
        if not self.rules.k_feedback:
            return 1.0
        return min(self.k_floor, self.k_highest)

    @property
    def n_local_used(self) -> int:
        """Neighbours the local density is computed from: n_local, at most N - 1."""
        return min(self.n_local, self.N - 1)

    def losing(self, count: int) -> Params:
        """The parameters of the swarm once ``count`` trackers have left it.

        N - count trackers, k at most the N - count - 1 others, no failure to come: the one
        place that says what a swarm is after a loss (the model's, the dashboard's and the
        figures' density after a failure is this one's ``rho``).

        Raises:
            ValueError: unless at least 2 trackers remain.
        """
        n = self.N - count
        if count < 0 or n < 2:
            raise ValueError(f"count: got {count}, which leaves {n}; 2 must remain")
        return self.replace(N=n, k=min(self.k, n - 1), failure_step=None)

    def widening(self, factor: float) -> Params:
        """The parameters of the swarm once its arena has widened ``factor`` times.

        The arena L x factor wide, no widening to come: the one place that says what a
        swarm is after a widening, as [`losing`][] after a loss (the walls move with L:
        half_width and wall of ``swarm_abm.algorithms.KernelParams``).

        Raises:
            ValueError: unless factor > 1 and the walls can hold the new width (finite).
        """
        if isinstance(factor, bool) or not isinstance(factor, numbers.Real) or not factor > 1:
            raise ValueError(f"expand_factor: got {factor!r}, expected a number > 1")
        width = self.L * factor
        if not math.isfinite(width):
            raise ValueError(
                f"expand_factor: got {factor!r}, which makes the arena L = {self.L:g} x "
                f"{factor:g} = {width} wide; the walls need a finite width"
            )
        return self.replace(L=width, expand_step=None)

    @property
    def after_failure(self) -> Params:
        """The swarm after its failure (itself if it has none)."""
        return self.losing(self.n_failed)

    @property
    def drop_step(self) -> int | None:
        """The step after which the density drops: ``failure_step`` or ``expand_step``."""
        return self.failure_step if self.failure_step is not None else self.expand_step

    @property
    def after_drop(self) -> Params:
        """The swarm after its density drop: a failure's or a widening's (itself if none)."""
        if self.expand_step is not None:
            return self.widening(self.expand_factor)
        return self.after_failure

    @property
    def rho_after(self) -> float:
        """The density after the drop (rho if there is none).

        N' / L^2 of the trackers that remain after a failure, N / (factor L)^2 after a
        widening.
        """
        return self.after_drop.rho

    def check_steps(self, steps: int) -> None:
        """Raise a ValueError unless the density drop, if any, comes within a run of T steps.

        The drop comes after ``drop_step`` steps, before the next one: at step T - 1 at the
        latest, so that at least one step runs after it (its ``_after`` metrics).
        """
        for name in ("failure_step", "expand_step"):
            step = getattr(self, name)
            if step is not None and step >= steps:
                raise ValueError(
                    f"{name}: got {step}, past the run's T = {steps} steps; expected an "
                    f"integer in 0..T-1 = 0..{steps - 1}"
                )

    def __post_init__(self) -> None:
        for spec in describe():
            spec.check_type(getattr(self, spec.name))
        for spec in describe():
            spec.check_value(self)
        if self.N - self.n_failed < 2:
            raise ValueError(
                f"failure_fraction: got {self.failure_fraction!r}, which leaves "
                f"{self.N - self.n_failed} of N = {self.N} trackers; at least 2 must remain"
            )
        if self.expand_step is not None:
            if self.failure_step is not None:
                raise ValueError(
                    f"expand_step: got {self.expand_step} with failure_step = "
                    f"{self.failure_step}; a run has one density drop at most (a failure or "
                    "a widening), expected none with a failure"
                )
            self.widening(self.expand_factor)  # the walls can hold the new width


_FIELDS_INIT = Params.__init__


@functools.wraps(_FIELDS_INIT)
def _init(self: Params, **fields: Any) -> None:
    # A field not given takes its strategy's own default where it has one, so that
    # Params(strategy="law_feedback_k") is the adopted rule; a dataclass default cannot
    # depend on another field.
    rules = STRATEGY.get(fields.get("strategy", PARAMETERS["strategy"].default))
    own = {} if rules is None else rules.defaults
    _FIELDS_INIT(self, **{**own, **fields})


Params.__init__ = _init


class Spec(NamedTuple):
    """A parameter as [`param`][] describes it (see there for the meaning of each)."""

    name: str
    kind: type
    optional: bool
    default: Any
    meaning: str
    low: float | Bound | None
    high: float | Bound | None
    above: bool
    choices: Any
    needs: str | None
    kernel: bool
    before: Any

    @property
    def numeric(self) -> bool:
        """A number (int or float), not a choice."""
        return self.kind in (int, float)

    @property
    def own_defaults(self) -> dict[str, Any]:
        """Each strategy's own default of this parameter ([`Strategy`][] ``defaults``), by name."""
        return {s.name: s.defaults[self.name] for s in STRATEGY.values() if self.name in s.defaults}

    @property
    def strategies(self) -> tuple[str, ...]:
        """The strategies that read this parameter.

        A field in some strategies' ``fields`` ([`Strategy`][]) is read by those alone; any
        other by every strategy with the flag it ``needs``.
        """
        owners = tuple(s.name for s in STRATEGY.values() if self.name in s.fields)
        return owners or tuple(s.name for s in STRATEGY.values() if s.uses(self.needs))

    def allowed(self, p: Params | None = None) -> str:
        """What the parameter may be, in words.

        A bound on another field reads as that field's name, and, given ``p``, with its
        value there too (``an integer in 1..N-1 = 1..19``).
        """
        if self.choices is not None:
            return f"one of {', '.join(self.choices)}"
        kind = "an integer" if self.kind is int else "a number"
        low, high = (_bound_text(b, p) for b in (self.low, self.high))
        if low is not None and high is not None:
            words = f"{kind} in {low[0]}..{high[0]}"
            if (low[0], high[0]) != (low[1], high[1]):
                words += f" = {low[1]}..{high[1]}"
        elif low is not None:
            words = f"{kind} {'>' if self.above else '>='} {low[0]}"
            if low[0] != low[1]:
                words += f" = {low[1]}"
        else:
            words = kind
        return f"{words}, or none" if self.optional else words

    def check_type(self, value: Any) -> None:
        """Raise a ValueError unless ``value`` is of the parameter's kind."""
        if value is None and self.optional:
            return
        if self.kind is int:
            if isinstance(value, bool) or not isinstance(value, numbers.Integral):
                raise ValueError(f"{self.name}: got {value!r}, expected an integer")
        elif self.kind is float:
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"{self.name}: got {value!r}, expected a number")
            if not math.isfinite(value):
                raise ValueError(f"{self.name}: got {value!r}, expected a finite number")
        elif self.choices is not None and value not in self.choices:
            raise ValueError(f"{self.name}: got {value!r}, expected {self.allowed()}")

    def check_value(self, p: Params) -> None:
        """Raise a ValueError unless ``p``'s value of the parameter is within its bounds."""
        value = getattr(p, self.name)
        if value is None or not self.numeric:
            return
        low = _bound_value(self.low, p)
        high = _bound_value(self.high, p)
        too_low = low is not None and (value <= low if self.above else value < low)
        if too_low or (high is not None and value > high):
            raise ValueError(f"{self.name}: got {value!r}, expected {self.allowed(p)}")


_KINDS = (int, float, str)
"""The kinds a parameter can be, each also ``KIND | None`` (None: an optional value)."""


def describe() -> tuple[Spec, ...]:
    """Every parameter of [`Params`][], in order, as [`param`][] describes it."""
    return _SPECS


def kind_of(annotation: Any) -> tuple[type, bool]:
    """A field's kind (``_KINDS``) and whether it may be None, from its annotation.

    Raises:
        TypeError: for an annotation that is none of ``int``, ``float``, ``str``, each
            optionally ``| None``.
    """
    union = typing.get_origin(annotation) in (typing.Union, types.UnionType)
    args = typing.get_args(annotation) if union else (annotation,)
    kinds = [a for a in args if a is not type(None)]
    if len(kinds) != 1 or kinds[0] not in _KINDS:
        raise TypeError(
            f"a parameter is int, float or str (or one of them | None), not {annotation}"
        )
    return kinds[0], len(kinds) < len(args)


def spec_of(field: dataclasses.Field, annotation: Any) -> Spec:
    """The [`Spec`][] of a field made by [`param`][], of type ``annotation``."""
    kind, optional = kind_of(annotation)
    return Spec(
        name=field.name,
        kind=kind,
        optional=optional,
        default=field.default,
        **field.metadata,
    )


def _bound_value(bound: float | Bound | None, p: Params) -> float | None:
    return bound.value(p) if isinstance(bound, Bound) else bound


def _bound_text(bound: float | Bound | None, p: Params | None) -> tuple[str, str] | None:
    if bound is None:
        return None
    if isinstance(bound, Bound):
        return bound.text, (f"{bound.value(p):g}" if p is not None else bound.text)
    return f"{bound:g}", f"{bound:g}"


_HINTS = typing.get_type_hints(Params)
_SPECS = tuple(spec_of(f, _HINTS[f.name]) for f in dataclasses.fields(Params))
PARAMETERS = {spec.name: spec for spec in _SPECS}
"""Every parameter's [`Spec`][], by name."""

LATER_FIELDS: dict[str, Any] = {
    **{spec.name: spec.before for spec in _SPECS if spec.before is not ALWAYS},
    "model_version": 1,
}
"""How rows stored before a field existed read: the value every such run had.

The one table of the history of a run's identity (made from each field's ``before``,
[`param`][], and the model's first version). A field (or the version) at its value here
does not name a run ([`Params.identity`][]), so the runs stored before it existed keep
their keys; a row without the field reads as this value ([`stored_fields`][])."""


def stored_fields(row: dict[str, Any]) -> dict[str, Any]:
    """The fields of a stored row as today's [`Params`][] reads them.

    A field the row lacks (it was stored before the field existed) reads as the value of
    [`LATER_FIELDS`][], or else today's default; a strategy's own fields in a row of
    another strategy read as today's defaults (they do not name such a run, so whatever
    defaults it was stored with, it then still matches its point).
    """
    fields = {}
    rules = STRATEGY.get(row.get("strategy", Params.strategy))
    for spec in _SPECS:
        value = row.get(spec.name, LATER_FIELDS.get(spec.name, spec.default))
        if _missing(value) and spec.name in LATER_FIELDS:
            value = LATER_FIELDS[spec.name]
        if (
            rules is not None
            and spec.name not in rules.fields
            and any(spec.name in s.fields for s in STRATEGY.values())
        ):
            value = spec.default
        fields[spec.name] = value
    version = row.get("model_version")
    fields["model_version"] = LATER_FIELDS["model_version"] if _missing(version) else version
    return fields


def _missing(value: Any) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def preset_name(p: Params, own: tuple[str, ...] = ()) -> str:
    """The name of the preset that ``p`` is, or ``"custom"``.

    Args:
        p: the parameters.
        own: fields ``p`` may set as it likes (it is then the preset with those values).
    """
    for name in PRESETS:
        if Params.preset(name, **{f: getattr(p, f) for f in own}) == p:
            return name
    return "custom"


def check_engine(engine: str) -> str:
    """Return ``engine`` if it names an engine, else raise a ValueError that lists them."""
    if engine not in ENGINES:
        raise ValueError(f"engine: got {engine!r}, expected one of {', '.join(ENGINES)}")
    return engine


def check_count(name: str, value: Any, minimum: int, allow_none: bool = False) -> None:
    """Raise a ValueError naming ``name`` unless ``value`` is an integer >= ``minimum``."""
    if value is None and allow_none:
        return
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"{name}: got {value!r}, expected an integer >= {minimum}")
