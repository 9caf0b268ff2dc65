"""The fast engine: the model's step (the paper's Algorithm 3) as one compiled loop over arrays.

It calls the same functions of [`swarm_abm.algorithms`][] as the Mesa agents do, in the
same order, so a run is the same run in either engine. What it adds is speed in the one
place that costs: finding each tracker's nearest others ([`swarm_abm.neighbours`][]), which
gives exactly the brute-force answer, ties included. Positions move only after every
tracker has steered, so all trackers' lists are brought up to date before the first steers.

The loop is compiled without numba's reference counting (``_nrt=False``): it allocates
nothing, and counting the references of the state arrays passed through the inlined
algorithms cost two thirds of each step (atomic increments, measured with perf). It
releases the GIL (``nogil``), so a run in one thread never stalls the others.
"""

from __future__ import annotations

from numba import njit

from . import algorithms as alg
from . import neighbours
from .metrics import coverage, explore_fraction, record_step


@njit(cache=True, nogil=True, _nrt=False)
def run(s, target, totals, last, n_steps, p, rng, lists):
    """Advance the model ``n_steps`` steps in place (steps 1-6 of docs/model.md each step).

    Args:
        s: the trackers' state ([`Swarm`][swarm_abm.algorithms.Swarm]).
        target: the target's state ([`TargetState`][swarm_abm.algorithms.TargetState]).
        totals: running sums of the metrics ([`swarm_abm.metrics`][] layout); totals[0] is t.
        last: the last step's covered, explore fraction and mean local density.
        n_steps: how many steps to run.
        p: `swarm_abm.algorithms.KernelParams`.
        rng: the model's numpy Generator; it is advanced exactly as the Mesa engine would.
        lists: [`Lists`][swarm_abm.neighbours.Lists]; the neighbour lists carry over.
    """
    n = s.x.shape[0]
    t0 = int(totals[0])
    for t in range(t0, t0 + n_steps):
        covered = coverage(s.x, target.position, p.r_detect)
        alg.move_target(target, p, rng)
        exploring = explore_fraction(s.tracking)
        for i in range(n):
            alg.sense(i, t, s.x, s.seen_t, s.seen_p, target.position, p)
        neighbours.update(s.x, s.k, t, p, lists)
        for i in range(n):
            alg.share_and_steer(i, t, lists.nearest_idx[i], lists.nearest_d2[i], s, p, rng)
        for i in range(n):
            alg.move_tracker(i, s.x, s.v, p)
        record_step(totals, last, covered, exploring, s.density)
