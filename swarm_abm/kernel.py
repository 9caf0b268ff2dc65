"""The fast engine: SPEC's step (the paper's Algorithm 3) as one compiled loop over arrays.

It calls the same functions of :mod:`swarm_abm.algorithms` as the Mesa agents do, in the
same order, so a run is the same run in either engine. What it adds is speed in the one
place that costs: finding each tracker's nearest others. Last step's neighbour list is
kept while a cheap test proves it still holds, and large swarms use a cell list instead
of all N^2 distances. Both give exactly the brute-force answer, ties included.
"""

from __future__ import annotations

from numba import njit

from . import algorithms as alg
from .metrics import coverage, explore_fraction, record_step
from .neighbours import CELL_LIST_FROM, cell_list, nearest_cached, nearest_in_cells


@njit(cache=True)
def run(s, target, totals, last, n_steps, p, rng, scratch):
    """Advance the model ``n_steps`` steps in place (SPEC steps 1-6 each step).

    Args:
        s: the trackers' state (:class:`~swarm_abm.algorithms.Swarm`).
        target: the target's state (:class:`~swarm_abm.algorithms.TargetState`).
        totals: running sums of the metrics (:mod:`swarm_abm.metrics` layout); totals[0] is t.
        last: the last step's covered, explore fraction and mean local density.
        n_steps: how many steps to run.
        p: :class:`~swarm_abm.algorithms.KernelParams`.
        rng: the model's numpy Generator; it is advanced exactly as the Mesa engine would.
        scratch: :class:`~swarm_abm.neighbours.Scratch`; its neighbour lists carry over.
    """
    n = s.x.shape[0]
    m = scratch.nearest_idx.shape[1]
    t0 = int(totals[0])
    for t in range(t0, t0 + n_steps):
        covered = coverage(s.x, target.position, p.r_detect)
        alg.move_target(target, p, rng)
        exploring = explore_fraction(s.tracking)
        for i in range(n):
            alg.sense(i, t, s.x, s.seen_t, s.seen_p, target.position, p)
        if n >= CELL_LIST_FROM:
            cells = cell_list(s.x)
        for i in range(n):
            idx, d2 = scratch.nearest_idx[i], scratch.nearest_d2[i]
            if n >= CELL_LIST_FROM:
                nearest_in_cells(s.x, i, m, idx, d2, cells)
            else:
                nearest_cached(s.x, i, m, idx, d2, scratch.row, scratch.member)
            alg.share_and_steer(i, t, idx, d2, s, p, rng)
        for i in range(n):
            alg.move_tracker(i, s.x, s.v, p)
        record_step(totals, last, covered, exploring, s.density)
