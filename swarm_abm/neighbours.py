"""The fast engine's neighbour search: exactly the lists [`algorithms.nearest`][] gives.

The k-nearest-neighbour network changes slowly: trackers move at most v_max a step, and
most steps a tracker's nearest others are the ones of the step before. So each
tracker keeps a short list of *candidates* (its m nearest plus [`SKIN`][] more, as they
were when the list was last rebuilt) and, each step, only re-measures and re-sorts them.
The list is proved to still hold the m nearest by a bound, not assumed:

    any non-candidate j was at least ``outside`` away at the rebuild (the distance of the
    nearest one left out); since then tracker i has moved |x_i - anchor_i|, and j no more
    than ``drift``, the sum over the steps since of the largest move any tracker made in
    each; so j is now at least  outside - |x_i - anchor_i| - drift  away.

If the m-th candidate is strictly closer than that, no non-candidate can be among the m
nearest or tie with them, and the sorted candidates are the definition's list, ties
included. Otherwise the list is rebuilt: from all N distances for small swarms, through a
cell list (built at most once a step) for large ones. A few ulp of rounding are absorbed by
a margin of 1e-9 of the arena's half width, far above any rounding error and far below
anything that matters for how long a list lasts.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .algorithms import insert_nearest, nearest

SKIN = 8
"""Candidates kept beyond the m needed: more last longer, fewer cost less each step."""

CELL_LIST_FROM = 400
"""Swarms of at least this many trackers rebuild lists through a cell list."""

_POINTS_PER_CELL = 2.0
_ROUNDING = 1e-9  # margin of the bound, in units of the arena's half width
_UP = 1.0 + 1e-9  # rounds each step's largest move up, above the rounding of the sum


class Lists(NamedTuple):
    """Each tracker's candidate list and what proves it, allocated once per model.

    Attributes:
        nearest_idx: (N, C) candidates in ascending (distance, index) order; the first m
            are the tracker's m nearest others.
        nearest_d2: (N, C) their squared distances this step.
        count: (N,) candidates held (0: none yet).
        outside: (N,) distance to the nearest tracker left out at the rebuild (inf if none).
        anchor: (N, 2) the tracker's position at the rebuild.
        drift_at: (N,) ``drift`` at the rebuild.
        rebuilt: (N,) the step of the rebuild.
        previous: (N, 2) positions at the last update, to measure the moves since.
        drift: (1,) the sum, over all updates so far, of the largest move since the last.
        row: (N,) squared distances from the tracker at hand (work space).
        cell_start: (cells + 1,) cell c holds ``cell_order[cell_start[c]:cell_start[c + 1]]``.
        cell_order: (N,) trackers sorted by cell.
        cell_of: (N, 2) each tracker's cell column and row.
        cell_state: (3,) cells per axis, cell width and the step the cells were built (-1).
    """

    nearest_idx: np.ndarray
    nearest_d2: np.ndarray
    count: np.ndarray
    outside: np.ndarray
    anchor: np.ndarray
    drift_at: np.ndarray
    rebuilt: np.ndarray
    previous: np.ndarray
    drift: np.ndarray
    row: np.ndarray
    cell_start: np.ndarray
    cell_order: np.ndarray
    cell_of: np.ndarray
    cell_state: np.ndarray

    @classmethod
    def new(cls, n: int, m_most: int, width: float) -> Lists:
        """Lists for n trackers needing at most their m_most nearest, in an arena this wide."""
        capacity = max(1, min(n - 1, m_most + SKIN + 1))
        side = max(1, int(math.sqrt(n / _POINTS_PER_CELL))) if n >= CELL_LIST_FROM else 1
        return cls(
            nearest_idx=np.full((n, capacity), -1, dtype=np.int64),
            nearest_d2=np.zeros((n, capacity)),
            count=np.zeros(n, dtype=np.int64),
            outside=np.zeros(n),
            anchor=np.zeros((n, 2)),
            drift_at=np.zeros(n),
            rebuilt=np.zeros(n, dtype=np.int64),
            previous=np.zeros((n, 2)),
            drift=np.zeros(1),
            row=np.zeros(n),
            cell_start=np.zeros(side * side + 1, dtype=np.int64),
            cell_order=np.zeros(n, dtype=np.int64),
            cell_of=np.zeros((n, 2), dtype=np.int64),
            cell_state=np.array([side, width / side, -1.0]),
        )


@njit(cache=True, nogil=True, _nrt=False)
def update(x, k, t, p, lists):
    """Bring every tracker's list up to date for step t (the lists of the definition).

    Afterwards the first max(k_i, n_local) entries of row i are tracker i's nearest
    others, as [`algorithms.nearest`][] orders them. The moves since the last update
    are measured here, whatever made them (a step, the wall clamp of the first step, an
    edit of the positions).

    Args:
        x: positions (N, 2), as they are for the whole of step t's search.
        k: each tracker's connectivity (N,).
        t: the step.
        p: `swarm_abm.algorithms.KernelParams` (n_local, half_width).
        lists: [`Lists`][], updated in place.
    """
    n = x.shape[0]
    margin = _ROUNDING * p.half_width
    largest = 0.0
    for i in range(n):
        dx = x[i, 0] - lists.previous[i, 0]
        dy = x[i, 1] - lists.previous[i, 1]
        largest = max(largest, dx * dx + dy * dy)
        lists.previous[i, 0] = x[i, 0]
        lists.previous[i, 1] = x[i, 1]
    lists.drift[0] += math.sqrt(largest) * _UP
    drift = lists.drift[0]
    for i in range(n):
        m = max(k[i], p.n_local)
        count = lists.count[i]
        idx, d2 = lists.nearest_idx[i], lists.nearest_d2[i]
        if count > 0:
            for a in range(count):
                j = idx[a]
                dx = x[i, 0] - x[j, 0]
                dy = x[i, 1] - x[j, 1]
                d2[a] = dx * dx + dy * dy
            sort_candidates(idx, d2, count)
            sx = x[i, 0] - lists.anchor[i, 0]
            sy = x[i, 1] - lists.anchor[i, 1]
            shift = math.sqrt(sx * sx + sy * sy)
            bound = lists.outside[i] - shift - (drift - lists.drift_at[i]) - margin
            if count >= m and bound > 0.0 and d2[m - 1] < bound * bound:
                continue
        rebuild(x, i, m, t, p, lists)


@njit(cache=True, inline="always")
def before(d2_a, j_a, d2_b, j_b):
    """Whether candidate a comes before b: the nearer first, ties by the lower index."""
    return d2_a < d2_b or (d2_a == d2_b and j_a < j_b)


@njit(cache=True, nogil=True, _nrt=False)
def sort_candidates(idx, d2, count):
    """Insertion sort of the first ``count`` candidates by (distance, index).

    Last step's order is nearly right. A candidate already behind the one before it is
    left where it is without a store, so the common case is a pass of loads and
    compares (storing it back each time chained every step to the one before through
    memory: measured 15-25% slower).
    """
    for a in range(1, count):
        j, dd = idx[a], d2[a]
        if not before(dd, j, d2[a - 1], idx[a - 1]):
            continue
        b = a - 1
        while b > 0 and before(dd, j, d2[b - 1], idx[b - 1]):
            b -= 1
        for c in range(a, b, -1):
            d2[c] = d2[c - 1]
            idx[c] = idx[c - 1]
        d2[b] = dd
        idx[b] = j


@njit(cache=True, inline="always")
def rebuild(x, i, m, t, p, lists):
    """A new list for tracker i: its m + SKIN nearest, and the distance of the next one."""
    n = x.shape[0]
    size = min(n - 1, m + SKIN)
    found = min(n - 1, size + 1)  # one more than kept: the nearest left out
    idx, d2 = lists.nearest_idx[i], lists.nearest_d2[i]
    if n >= CELL_LIST_FROM:
        if lists.cell_state[2] != t:
            build_cells(x, p, lists)
            lists.cell_state[2] = t
        nearest_in_cells(x, i, found, idx, d2, lists)
    elif lists.count[i] == 0:
        nearest(x, i, found, idx, d2)
    else:
        nearest_seeded(x, i, found, lists.count[i], idx, d2, lists.row)
    lists.count[i] = size
    lists.outside[i] = math.sqrt(d2[size]) if found > size else np.inf
    lists.anchor[i, 0] = x[i, 0]
    lists.anchor[i, 1] = x[i, 1]
    lists.drift_at[i] = lists.drift[0]
    lists.rebuilt[i] = t


@njit(cache=True, inline="always")
def nearest_seeded(x, i, m, old, idx, d2, row):
    """[`algorithms.nearest`][] of m, starting from the ``old`` candidates in ``idx``.

    They come sorted, with this step's distances ([`update`][] has just sorted them),
    so the nearest m of them stand as they are and every other tracker is turned away by
    one comparison unless it is nearer than the m-th. Ties are settled as in
    [`algorithms.insert_nearest`][]. Inserting the old candidates one by one instead,
    and marking them with a flag tested for every tracker (a branch mispredicted for
    about half of them), made a rebuild 3-6 times slower (measured at N = 50).
    """
    n = x.shape[0]
    for j in range(n):
        dx = x[i, 0] - x[j, 0]
        dy = x[i, 1] - x[j, 1]
        row[j] = dx * dx + dy * dy
    row[i] = np.inf
    kept = min(old, m)
    for a in range(kept):
        row[idx[a]] = np.inf
    for a in range(kept, m):  # empty places, behind any tracker (at least m exist)
        d2[a] = np.inf
        idx[a] = n
    for j in range(n):
        if row[j] <= d2[m - 1] and row[j] < np.inf:
            insert_nearest(j, row[j], m, m, idx, d2)


@njit(cache=True, inline="always")
def build_cells(x, p, lists):
    """Sort the trackers into square cells over the arena (a counting sort)."""
    n = x.shape[0]
    side = int(lists.cell_state[0])
    h = lists.cell_state[1]
    start, order, cell_of = lists.cell_start, lists.cell_order, lists.cell_of
    start[:] = 0
    for j in range(n):
        cx = min(max(int((x[j, 0] + p.half_width) / h), 0), side - 1)
        cy = min(max(int((x[j, 1] + p.half_width) / h), 0), side - 1)
        cell_of[j, 0] = cx
        cell_of[j, 1] = cy
        start[cy * side + cx + 1] += 1
    for c in range(side * side):
        start[c + 1] += start[c]
    for j in range(n):
        c = cell_of[j, 1] * side + cell_of[j, 0]
        order[start[c]] = j
        start[c] += 1
    # Filling moved each start to the next cell's; shift them back.
    for c in range(side * side, 0, -1):
        start[c] = start[c - 1]
    start[0] = 0


@njit(cache=True, inline="always")
def _visit_cell(x, i, gx, gy, side, lists, count, m, idx, d2):
    c = gy * side + gx
    for a in range(lists.cell_start[c], lists.cell_start[c + 1]):
        j = lists.cell_order[a]
        if j != i:
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            count = insert_nearest(j, dx * dx + dy * dy, count, m, idx, d2)
    return count


@njit(cache=True, inline="always")
def nearest_in_cells(x, i, m, idx, d2, lists):
    """[`algorithms.nearest`][] through the cell list: rings of cells around tracker i.

    After ring r, every tracker closer than r h has been seen (tracker i lies inside its
    own cell); the search stops once the m-th nearest found is closer than that.
    """
    side = int(lists.cell_state[0])
    h = lists.cell_state[1]
    cx, cy = lists.cell_of[i, 0], lists.cell_of[i, 1]
    count = 0
    r = 0
    while True:
        for gx in range(max(cx - r, 0), min(cx + r, side - 1) + 1):
            for gy in (cy - r, cy + r):
                if 0 <= gy < side:
                    count = _visit_cell(x, i, gx, gy, side, lists, count, m, idx, d2)
                if r == 0:
                    break
        if r > 0:
            for gy in range(max(cy - r + 1, 0), min(cy + r - 1, side - 1) + 1):
                for gx in (cx - r, cx + r):
                    if 0 <= gx < side:
                        count = _visit_cell(x, i, gx, gy, side, lists, count, m, idx, d2)
        # 1 - 1e-9: a coordinate on a cell edge may be floored into either cell.
        reach = r * h * (1.0 - 1e-9)
        if count == m and d2[m - 1] < reach * reach:
            return
        if r >= side:
            return
        r += 1
