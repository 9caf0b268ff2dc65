"""The model's parameters and their validation: the one place where both live.

Names and defaults are those of docs/model.md (the ``reference`` preset, which reproduces
the authors' published curves). :meth:`Params.paper` gives the values printed in the
paper (omega = 1, c = 0.5).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass
from typing import Any

STRATEGIES = ("adaptive", "baseline", "adaptive_k")
"""``adaptive``: the paper's search-and-track strategy (memory and adaptive repulsion).
``baseline``: the rudimentary strategy of the paper's Fig. 9 (memoryless, R fixed at R_max).
``adaptive_k``: ``adaptive``, with each tracker choosing its own k as it goes (beyond the
paper; see :func:`swarm_abm.algorithms.adapt_connectivity`)."""

ENGINES = ("mesa", "fast")
"""``mesa``: the step run agent by agent in Python. ``fast``: the same step compiled by numba."""

PRESETS = ("reference", "paper")
ADAPTIVE_K_FIELDS = ("theta_target", "k_gain", "k_window", "k_adapted_for")
"""The fields only ``adaptive_k`` uses."""
K_ADAPTED_FOR = ("explorers", "all")
"""Under ``adaptive_k``, who listens to its adapted k: trackers in ``explore`` mode (those in
``track`` mode to at most the starting k), or every tracker (the first version of the rule)."""
BEFORE_THEY_EXISTED = {"k_adapted_for": "all"}
"""Fields whose value, in runs stored before the field existed, was not today's default."""
FAILURE_FIELDS = ("failure_step", "failure_fraction")
"""The fields of a failure: they name a run only when it has one."""


@dataclass(frozen=True)
class Params:
    """Every parameter of the model, validated on construction.

    Args:
        N: number of trackers.
        L: width of the square arena, centred on the origin.
        k: connectivity: each tracker talks to its k nearest other trackers (1..N-1).
        v_max: tracker top speed.
        v_target: target speed (constant; faster than the trackers).
        r_detect: a tracker sees the target at distance <= r_detect.
        memory: steps a sighting stays usable (t_mem); a sighting is usable for memory + 1 steps.
        w: inertia weight omega of the attraction velocity (paper: 1).
        c: social weight of the attraction velocity (paper: 0.5).
        R_min: lower bound of the adaptive repulsion radius.
        R_max: upper bound of the adaptive repulsion radius.
        dR_explore: radius increase per step while exploring.
        dR_track: radius decrease per step while tracking.
        d: repulsion exponent.
        n_local: neighbours used for the local density (capped at N - 1 for small swarms).
        waypoint_reach: the target renews its waypoint within this distance of it.
        waypoint_timeout: ... or after this many steps.
        wall_margin: trackers are kept this far inside the walls.
        strategy: ``"adaptive"``, ``"baseline"`` (memoryless, constant R = R_max: paper
            Fig. 9) or ``"adaptive_k"`` (each tracker adapts its own k; ``k`` is then every
            tracker's starting value). Under ``baseline`` the fields memory, dR_explore and
            dR_track are unused.
        theta_target: ``adaptive_k`` only: the exploring fraction a tracker hears around
            itself at which it keeps its starting k (about the paper's Theta*).
        k_gain: ``adaptive_k`` only: neighbours added per unit of exploring fraction above
            theta_target (and removed below it).
        k_window: ``adaptive_k`` only: steps over which k relaxes to its goal (the time
            constant of the running average).
        k_adapted_for: ``adaptive_k`` only: ``"explorers"`` (a tracker listens to its
            adapted k while it explores, and to at most the starting k while it tracks) or
            ``"all"`` (always to its adapted k: the first version of the rule). The constants were
            fitted on N = 50 only, in its transition phase, with ``batch/fit_adaptive_k.py``
            (T = 100,000, 2 seeds, 10 widths; README, Beyond the paper).
        failure_step: after this many steps (before the next), ``failure_fraction`` of the
            trackers fail: they stop and leave the model. None (the default): no failure.
        failure_fraction: the fraction of the N trackers that fail, rounded half up to a
            count (:attr:`n_failed`); at least 2 trackers must remain. Which ones is drawn
            with the model's RNG (docs/model.md, "Failures").

    Raises:
        ValueError: naming the parameter, the value given and what is allowed.
    """

    N: int = 50
    L: float = 30.0
    k: int = 10
    v_max: float = 0.1
    v_target: float = 0.15
    r_detect: float = 1.0
    memory: int = 20
    w: float = 2.0
    c: float = 2.0
    R_min: float = 2.0
    R_max: float = 6.0
    dR_explore: float = 0.1
    dR_track: float = 0.75
    d: int = 6
    n_local: int = 6
    waypoint_reach: float = 1.5
    waypoint_timeout: int = 200
    wall_margin: float = 0.5
    strategy: str = "adaptive"
    theta_target: float = 0.55
    k_gain: float = 70.0
    k_window: int = 3_000
    k_adapted_for: str = "explorers"
    failure_step: int | None = None
    failure_fraction: float = 0.5

    @classmethod
    def paper(cls, **changes: Any) -> Params:
        """The paper's printed values (omega = 1, c = 0.5), with any changes given."""
        return cls(**{"w": 1.0, "c": 0.5, **changes})

    @classmethod
    def preset(cls, name: str, **changes: Any) -> Params:
        """Params of a named preset, ``"reference"`` (the default) or ``"paper"``."""
        if name not in PRESETS:
            raise ValueError(f"preset: got {name!r}, expected one of {', '.join(PRESETS)}")
        return cls.paper(**changes) if name == "paper" else cls(**changes)

    def replace(self, **changes: Any) -> Params:
        """A copy with some fields changed, validated again."""
        return dataclasses.replace(self, **changes)

    def identity(self) -> dict[str, Any]:
        """The fields that determine a run: all but those of a strategy or event not in use.

        ``adaptive_k``'s theta_target, k_gain and k_window do not change a run of another strategy,
        so they do not name it (and runs stored before they existed keep their names); nor do
        the failure's fields name a run without one, nor ``k_adapted_for = "all"`` (the
        only rule before the field existed).
        """
        fields = dataclasses.asdict(self)
        if self.strategy != "adaptive_k":
            for name in ADAPTIVE_K_FIELDS:
                del fields[name]
        if self.failure_step is None:  # and runs stored before failures existed keep theirs
            for name in FAILURE_FIELDS:
                del fields[name]
        if fields.get("k_adapted_for") == BEFORE_THEY_EXISTED["k_adapted_for"]:
            del fields["k_adapted_for"]  # the rule of the runs stored before it had a name
        return fields

    @property
    def rho(self) -> float:
        """Swarm density N / L^2 (paper Eq. 6)."""
        return self.N / self.L**2

    @property
    def memory_steps(self) -> int:
        """The memory the model uses: 0 under the memoryless baseline."""
        return 0 if self.strategy == "baseline" else self.memory

    @property
    def n_failed(self) -> int:
        """Trackers failing at ``failure_step``: failure_fraction * N, rounded half up (or 0)."""
        if self.failure_step is None:
            return 0
        return math.floor(self.failure_fraction * self.N + 0.5)

    @property
    def n_local_used(self) -> int:
        """Neighbours the local density is computed from: n_local, at most N - 1."""
        return min(self.n_local, self.N - 1)

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if field.type == "int" or (field.type == "int | None" and value is not None):
                _check_int(field.name, value)
            elif field.type == "float":
                _check_real(field.name, value)
        if self.strategy not in STRATEGIES:
            raise ValueError(
                f"strategy: got {self.strategy!r}, expected one of {', '.join(STRATEGIES)}"
            )
        _check_range("N", self.N, 2, None, "an integer >= 2")
        _check_range("k", self.k, 1, self.N - 1, f"an integer in 1..N-1 = 1..{self.N - 1}")
        for name in ("v_max", "v_target", "r_detect", "w", "c", "dR_explore", "dR_track"):
            _check_range(name, getattr(self, name), 0, None, "a number >= 0")
        if self.k_adapted_for not in K_ADAPTED_FOR:
            raise ValueError(
                f"k_adapted_for: got {self.k_adapted_for!r}, expected one of "
                f"{', '.join(K_ADAPTED_FOR)}"
            )
        _check_range("theta_target", self.theta_target, 0, 1, "a number in 0..1")
        for name in ("memory", "waypoint_reach", "wall_margin", "k_gain"):
            _check_range(name, getattr(self, name), 0, None, "a number >= 0")
        for name in ("d", "n_local", "waypoint_timeout", "k_window"):
            _check_range(name, getattr(self, name), 1, None, "an integer >= 1")
        _check_range("R_min", self.R_min, 0, None, "a number > 0", strict=True)
        _check_range("R_max", self.R_max, self.R_min, None, f"a number >= R_min = {self.R_min}")
        if self.failure_step is not None:
            _check_range("failure_step", self.failure_step, 0, None, "an integer >= 0 or None")
        _check_range("failure_fraction", self.failure_fraction, 0, 1, "a number in 0..1")
        if self.N - self.n_failed < 2:
            raise ValueError(
                f"failure_fraction: got {self.failure_fraction!r}, which leaves "
                f"{self.N - self.n_failed} of N = {self.N} trackers; at least 2 must remain"
            )
        margin = 2 * self.wall_margin
        _check_range(
            "L", self.L, margin, None, f"a number > 2 * wall_margin = {margin:g}", strict=True
        )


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


def _check_int(name: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name}: got {value!r}, expected an integer")


def _check_real(name: str, value: Any) -> None:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name}: got {value!r}, expected a number")
    if not math.isfinite(value):
        raise ValueError(f"{name}: got {value!r}, expected a finite number")


def _check_range(
    name: str, value: float, low: float, high: float | None, allowed: str, strict: bool = False
) -> None:
    too_low = value <= low if strict else value < low
    if too_low or (high is not None and value > high):
        raise ValueError(f"{name}: got {value!r}, expected {allowed}")
