"""The Mesa agents: trackers and the target, on Mesa's array-backed continuous space.

An agent's state is a row of the model's arrays ([`Swarm`][swarm_abm.algorithms.Swarm]), so
that the compiled engine can update every agent at once and the agents still read true.
The behaviour itself lives in [`swarm_abm.algorithms`][].
"""

from __future__ import annotations

import numpy as np
from mesa.experimental.continuous_space import ContinuousSpaceAgent

from . import algorithms as alg


class Tracker(ContinuousSpaceAgent):
    """A robot of the swarm: explores, and tracks the target once it or a neighbour sees it.

    Args:
        model: the [`SwarmModel`][swarm_abm.model.SwarmModel].
        space: the model's continuous space.
        index: the tracker's row in the model's state arrays (its place in the update order).
        position: the initial position.
    """

    def __init__(self, model, space, index: int, position) -> None:
        super().__init__(space, model)
        self.index = index
        self.position = position

    @property
    def velocity(self) -> np.ndarray:
        """Velocity kept from the last step (speed-limited)."""
        return self.model.swarm.v[self.index]

    @property
    def mode(self) -> str:
        """``"track"`` or ``"explore"``."""
        return "track" if self.model.swarm.tracking[self.index] else "explore"

    @property
    def repulsion_radius(self) -> float:
        """The adaptive repulsion radius R."""
        return float(self.model.swarm.R[self.index])

    @property
    def sighting(self) -> tuple[np.ndarray, int] | None:
        """The tracker's own sighting (target position, time), or None."""
        s = self.model.swarm
        if s.seen_t[self.index] < 0:
            return None
        return s.seen_p[self.index].copy(), int(s.seen_t[self.index])

    @property
    def local_density(self) -> float:
        """Local density of the last step (NaN where undefined: see metrics.local_density)."""
        value = float(self.model.swarm.density[self.index])
        return value if value >= 0 else float("nan")

    def sense(self, t: int) -> None:
        """Step 3 (docs/model.md): look for the target; forget a sighting that is too old."""
        m = self.model
        s = m.swarm
        alg.sense(self.index, t, s.x, s.seen_t, s.seen_p, m.target_state.position, m.kernel_params)

    def share_and_steer(self, t: int) -> None:
        """Steps 4-5 (docs/model.md): ask the k nearest for sightings (Algorithm 1) and steer."""
        m, i = self.model, self.index
        idx, d2 = m.lists.nearest_idx[i], m.lists.nearest_d2[i]
        needed = max(m.swarm.k[i], m.kernel_params.n_local)  # as many as the step reads
        alg.nearest(m.swarm.x, i, needed, idx, d2)
        alg.share_and_steer(i, t, idx, d2, m.swarm, m.kernel_params, m.rng)

    def move(self) -> None:
        """Step 6 (docs/model.md): move by the velocity, stay inside the wall margin."""
        s = self.model.swarm
        alg.move_tracker(self.index, s.x, s.v, self.model.kernel_params)


class Target(ContinuousSpaceAgent):
    """The target: faster than any tracker, heading for random waypoints (non-evasive).

    Args:
        model: the [`SwarmModel`][swarm_abm.model.SwarmModel].
        space: the model's continuous space.
        position: the initial position.
    """

    def __init__(self, model, space, position) -> None:
        super().__init__(space, model)
        self.position = position

    @property
    def waypoint(self) -> np.ndarray:
        """The waypoint the target heads for."""
        return self.model.target_state.waypoint

    def move(self) -> None:
        """Step 1 (docs/model.md), after coverage: head for the waypoint, renew it when due."""
        alg.move_target(self.model.target_state, self.model.kernel_params, self.model.rng)
