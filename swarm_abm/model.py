"""The Mesa model: N trackers and one target in a square arena (docs/model.md; paper Sect. 3)."""

from __future__ import annotations

import inspect
import math
from typing import Any

import mesa
import numpy as np
from mesa.experimental.continuous_space import ContinuousSpace

from . import kernel
from .agents import Target, Tracker
from .algorithms import KernelParams, Swarm, TargetState
from .metrics import (
    FAILURE_METRICS,
    LAST_SIZE,
    REPORTERS,
    STEP_METRICS,
    STEPS,
    TOTALS_SIZE,
    around_failure,
    coverage,
    explore_fraction,
    record_step,
    running,
    summary,
)
from .neighbours import Lists
from .params import PARAMETERS, Params, check_count, check_engine


def initial_state(p: Params, rng: np.random.Generator) -> dict[str, np.ndarray]:
    """The seeded initial state (docs/model.md), drawn in this order from ``rng``.

    Tracker positions uniform in the square (N x 2, row by row), the target's position
    uniform in the square, its heading uniform in (-180, 180) degrees, its first waypoint
    uniform in the square.
    """
    half = p.L / 2
    trackers = rng.uniform(-half, half, size=(p.N, 2))
    target = rng.uniform(-half, half, size=2)
    angle = rng.uniform(-math.pi, math.pi)
    waypoint = rng.uniform(-half, half, size=2)
    heading = np.array([math.cos(angle), math.sin(angle)])
    return {"trackers": trackers, "target": target, "heading": heading, "waypoint": waypoint}


def _lists(p: Params) -> Lists:
    """Neighbour lists long enough for every k a tracker of ``p`` may use."""
    return Lists.new(p.N, max(p.k_most, p.n_local_used), p.L)


def new_swarm(p: Params, x: np.ndarray) -> Swarm:
    """The trackers' state at the start, at positions ``x``: the one place it is made.

    A strategy's new per-tracker field (a field of [`Swarm`][swarm_abm.algorithms.Swarm])
    gets its starting value here; rows leave it as they leave every field
    ([`SwarmModel.remove_trackers`][]).
    """
    n = p.N
    return Swarm(
        x=x,
        v=np.zeros((n, 2)),
        tracking=np.zeros(n, dtype=np.bool_),
        R=np.full(n, p.R_start),
        seen_t=np.full(n, -1, dtype=np.int64),
        seen_p=np.zeros((n, 2)),
        attraction=np.full((n, 2), np.nan),
        density=np.full(n, -1.0),
        k=np.full(n, p.k, dtype=np.int64),
        k_level=np.full(n, float(p.k)),
    )


def _reported(source: str, name: str) -> property:
    """A metric of the model as an attribute: ``name`` of what method ``source`` returns."""
    return property(lambda model: getattr(model, source)()[name], doc=f"{source}()[{name!r}]")


class SwarmModel(mesa.Model):
    """Search and track: a swarm of slow trackers against one fast target.

    Each step runs the model's steps 1-6 (docs/model.md; the paper's Algorithm 3), either
    agent by agent in Python (``engine="mesa"``) or in one compiled loop
    (``engine="fast"``); both update the same arrays, draw the same random numbers and
    give the same run for the same seed.

    Args:
        params: the model's parameters (default: ``Params()``, the ``kfamily`` preset).
        steps: stop (``running = False``) after this many steps; None runs on.
        engine: ``"mesa"`` (default) or ``"fast"``.
        collect_every: model steps per call of [`step`][]; the DataCollector records
            once per call. Large values let the fast engine run at compiled speed under
            ``mesa.batch_run``; ``model.steps`` always counts model steps.
        seed: seed of the model's numpy Generator, the only source of randomness.
        **fields: any field of [`Params`][swarm_abm.params.Params] (N, L, k, strategy, ...),
            changing ``params``: the keyword arguments ``mesa.batch_run`` and a Solara
            page pass. The signature lists them all, with their defaults.

    Attributes:
        params: the swarm as it is now (after [`remove_trackers`][], its N and k; after
            [`widen`][], its L).
        run_params: the parameters the run was started with (its row and its key).

    Raises:
        ValueError: for any invalid parameter (see [`Params`][swarm_abm.params.Params]),
            or a density drop past ``steps``.
    """

    reporters: tuple[str, ...] = REPORTERS
    """The DataCollector's columns, each an attribute of the model (a failure's metrics
    follow them in a run with one). A subclass adds a metric of its own here."""

    def __init__(
        self,
        params: Params | None = None,
        *,
        steps: int | None = None,
        engine: str = "mesa",
        collect_every: int = 1,
        seed: int | None = None,
        **fields: Any,
    ) -> None:
        unknown = set(fields) - set(PARAMETERS)
        if unknown:
            raise TypeError(f"SwarmModel: not a parameter: {', '.join(sorted(unknown))}")
        params = (params or Params()).replace(**fields)
        self.engine = check_engine(engine)
        check_count("steps", steps, allow_none=True, minimum=0)
        if steps is not None:
            params.check_steps(steps)
        check_count("collect_every", collect_every, minimum=1)
        super().__init__(rng=seed)
        self.run_params = params
        """The parameters the run was started with (its row and its key)."""
        self.run_steps = steps
        self.collect_every = collect_every
        self._place(params, initial_state(params, self.rng))
        self.totals = np.zeros(TOTALS_SIZE)
        self.last = np.full(LAST_SIZE, np.nan)
        self.original_index = np.arange(params.N)
        """Each row's tracker as numbered at the start (rows close up when trackers leave)."""
        self.at_failure: np.ndarray | None = None
        """The running sums at the density drop, a failure or a widening (None before
        ``drop_step``)."""
        failure = FAILURE_METRICS if params.drop_step is not None else ()
        columns = (*self.reporters, *failure)
        self.datacollector = mesa.DataCollector(model_reporters={r: r for r in columns})
        self.running = steps is None or steps > 0
        self.datacollector.collect(self)

    def _place(self, p: Params, init: dict[str, np.ndarray]) -> None:
        """The space, the agents and their state arrays, at the initial state ``init``."""
        half = p.L / 2
        self.space = ContinuousSpace(
            [[-half, half], [-half, half]], torus=False, random=self.random, n_agents=p.N + 1
        )
        for i in range(p.N):
            Tracker(self, self.space, i, init["trackers"][i])
        self.trackers = self.agents_by_type[Tracker]  # in creation order: the update order
        self.target = Target(self, self.space, init["target"])
        # Views of the space's own array (sized N + 1 above, so never reallocated): the
        # agents' positions and the engines' state are one memory.
        positions = self.space.agent_positions
        self.swarm = new_swarm(p, positions[: p.N])
        self.target_state = TargetState(
            position=positions[p.N],
            heading=init["heading"],
            waypoint=init["waypoint"],
            timer=np.zeros(1, dtype=np.int64),
        )
        self._describe(p)

    def _describe(self, p: Params) -> None:
        """Make ``p`` the swarm as it is now: its parameters, as the engines read them."""
        self.params = p
        self.kernel_params = KernelParams.of(p)
        self.lists = _lists(p)

    @classmethod
    def from_params(cls, params: Params, seed: int | None = None, **options: Any) -> SwarmModel:
        """A model of ``params``; ``options`` are steps, engine and collect_every."""
        return cls(params, **options, seed=seed)

    # -- the step -------------------------------------------------------------------------

    def step(self) -> None:
        """Advance ``collect_every`` model steps (fewer if ``steps`` ends the run), then collect."""
        n = self.collect_every
        if self.run_steps is not None:
            n = min(n, self.run_steps - self.t)
        self.advance(n)
        self.datacollector.collect(self)
        if self.run_steps is not None and self.t >= self.run_steps:
            self.running = False

    def advance(self, n: int = 1) -> None:
        """Advance n model steps without collecting data (the density drop, if due, on the way).

        The drop (a failure or a widening of the arena) comes once ``drop_step`` steps
        have run, before the next step.
        """
        end = self.t + n
        p = self.run_params
        due = p.drop_step
        if due is not None and self.at_failure is None and self.t <= due <= end:
            self._run(due - self.t)
            self.at_failure = self.totals.copy()
            if p.expand_step is not None:
                self.widen(p.expand_factor)
            else:
                self.remove_trackers(p.n_failed)
        self._run(end - self.t)
        self.steps = self.t

    def _run(self, n: int) -> None:
        if self.engine == "fast":
            kernel.run(
                self.swarm,
                self.target_state,
                self.totals,
                self.last,
                n,
                self.kernel_params,
                self.rng,
                self.lists,
            )
        else:
            for _ in range(n):
                self._mesa_step()

    def remove_trackers(self, count: int) -> None:
        """``count`` trackers, drawn with the model's RNG, stop and leave the model.

        The draw is ``rng.choice(N, count, replace=False)`` over the rows now in the model
        (one draw from the model's one generator, between two steps, on either engine). The
        others keep their state and their order, in rows closed up as Mesa's space closes
        up its position array; the Mesa agents of the lost ones are removed. A k above the
        N - 1 that remain is lowered to N - 1 (no tracker can hear more trackers than there
        are). Afterwards [`params`][] describes the swarm as it is now
        ([`Params.losing`][]: its N, its k), and so do [`rho`][], [`delta_rho`][] and
        the other running metrics. ``failure_step`` calls this; the dashboard's button
        does too.

        Raises:
            ValueError: unless ``count`` leaves at least 2 trackers.
        """
        n = self.swarm.x.shape[0]
        check_count("count", count, minimum=0)
        now = self.params.losing(count)
        lost = np.sort(self.rng.choice(n, size=count, replace=False))
        keep = np.setdiff1d(np.arange(n), lost)
        old, target = self.swarm, self.target_state
        trackers = list(self.trackers)
        for i in lost:
            trackers[i].remove()
        for row, i in enumerate(keep):
            trackers[i].index = row
        m = len(keep)
        positions = self.space.agent_positions  # closed up: the survivors, then the target
        rows = Swarm(*(field[keep] for field in old))  # every field, whatever a strategy adds
        self.swarm = rows._replace(
            x=positions[:m], k=np.minimum(rows.k, m - 1), k_level=np.minimum(rows.k_level, m - 1.0)
        )
        self.target_state = target._replace(position=positions[m])
        self._describe(now)
        self.original_index = self.original_index[keep]

    def widen(self, factor: float) -> None:
        """The arena widens ``factor`` times, about its centre, between two steps.

        The trackers and the target stay where they are (inside the old walls, so inside
        the new ones); the Mesa space is resized to the new width and the walls move with
        it (the half width and the wall margin's bound of the compiled code's
        ``KernelParams``). The target keeps heading for its current waypoint; the next
        waypoint it draws lies anywhere in the new arena. Nothing is drawn from the RNG.
        Afterwards [`params`][] describes the arena as it is now
        ([`Params.widening`][]: its L), and so do [`rho`][] and the running metrics.
        ``expand_step`` calls this; the dashboard's "Widen the arena" button does too.

        Raises:
            ValueError: unless ``factor`` > 1 and the new width is finite.
        """
        now = self.params.widening(factor)
        half = now.L / 2
        space = self.space
        # Mesa's ContinuousSpace has no resize: its bounds are these three arrays, and the
        # agents' positions (the engines' state) stay in its array, untouched.
        space.dimensions = np.array([[-half, half], [-half, half]])
        space.size = space.dimensions[:, 1] - space.dimensions[:, 0]
        space.center = np.sum(space.dimensions, axis=1) / 2
        self._describe(now)

    def _mesa_step(self) -> None:
        """One step (the paper's Algorithm 3), agent by agent."""
        t = self.t
        covered = coverage(self.swarm.x, self.target_state.position, self.params.r_detect)
        self.target.move()
        exploring = explore_fraction(self.swarm.tracking)
        for tracker in self.trackers:
            tracker.sense(t)
        for tracker in self.trackers:  # sequential: each reads the others' state as it is now
            tracker.share_and_steer(t)
        for tracker in self.trackers:
            tracker.move()
        record_step(self.totals, self.last, covered, exploring, self.swarm.density)

    # -- what the model reports -----------------------------------------------------------

    @property
    def t(self) -> int:
        """Model steps run so far (the time t of the next step)."""
        return int(self.totals[STEPS])

    @property
    def rho(self) -> float:
        """Swarm density N / L^2 of the swarm as it is now (lower after a loss or a widening)."""
        return self.params.rho

    def last_step(self) -> dict[str, float]:
        """The last step's values (metrics' [`STEP_METRICS`][swarm_abm.metrics.STEP_METRICS]).

        NaN before the first step.
        """
        return dict(zip(STEP_METRICS, map(float, self.last), strict=True))

    def running_metrics(self) -> dict[str, float]:
        """Xi, Theta, rho_L and Delta rho so far ([`running`][swarm_abm.metrics.running])."""
        return running(self.totals, self.rho)

    def around_failure(self) -> dict[str, float]:
        """The metrics of [`FAILURE_METRICS`][swarm_abm.metrics.FAILURE_METRICS] so far.

        Around the run's density drop: a failure or a widening of the arena.
        """
        at_failure = self.totals if self.at_failure is None else self.at_failure
        p = self.run_params
        return around_failure(self.totals, at_failure, p.rho, p.rho_after)

    covered = _reported("last_step", "covered")
    """cov(t) of the last step (NaN before the first)."""
    explore_fraction = _reported("last_step", "explore_fraction")
    """Fraction of trackers exploring in the last step."""
    local_density = _reported("last_step", "local_density")
    """Mean local density over the trackers in the last step."""
    xi = _reported("running_metrics", "xi")
    """Running tracking performance Xi."""
    theta = _reported("running_metrics", "theta")
    """Running exploration ratio Theta."""
    rho_local = _reported("running_metrics", "rho_local")
    """Running mean local density rho_L."""
    delta_rho = _reported("running_metrics", "delta_rho")
    """Running density difference rho_L - rho."""
    xi_before = _reported("around_failure", "xi_before")
    """Xi before the density drop (so far, while it is to come)."""
    theta_before = _reported("around_failure", "theta_before")
    """Theta before the density drop (so far, while it is to come)."""
    xi_after = _reported("around_failure", "xi_after")
    """Xi since the density drop (NaN before it)."""
    theta_after = _reported("around_failure", "theta_after")
    """Theta since the density drop (NaN before it)."""
    rho_after = _reported("around_failure", "rho_after")
    """The density after the drop: of the trackers that remain, or in the widened arena."""

    def summary(self) -> dict[str, float]:
        """xi, theta, rho, rho_local, delta_rho and steps of the run so far: its row's metrics.

        rho (and so delta_rho) is the density the run started with, N / L^2 of
        [`run_params`][] (the row's N and L). With a density drop (``failure_step`` or
        ``expand_step``), also xi_before, theta_before, xi_after, theta_after and
        rho_after, the density after it ([`swarm_abm.metrics.FAILURE_METRICS`][]).
        """
        result = summary(self.totals, self.run_params.rho)
        if self.run_params.drop_step is not None:
            result |= self.around_failure()
        return result


def _signature() -> inspect.Signature:
    """SwarmModel's signature as callers see it: every Params field a keyword argument.

    ``mesa.batch_run``, Solara and ``help()`` read it; the fields are not listed twice.
    """
    own = inspect.signature(SwarmModel.__init__).parameters
    keyword = inspect.Parameter.KEYWORD_ONLY
    fields = [
        inspect.Parameter(spec.name, keyword, default=spec.default, annotation=spec.kind)
        for spec in PARAMETERS.values()
    ]
    options = [p for name, p in own.items() if name not in ("fields",)]
    return inspect.Signature([*options[:2], *fields, *options[2:]])


SwarmModel.__init__.__signature__ = _signature()
