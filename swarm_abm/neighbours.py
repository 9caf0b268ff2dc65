"""Fast ways to find each tracker's nearest others, exactly as :func:`algorithms.nearest` does.

The k-nearest-neighbour network changes slowly: most steps, a tracker's nearest others are
the same as one step before. :func:`nearest_cached` proves that with one pass over the
distances and then only re-sorts the short list; it falls back to the full selection when
the list changed. For large swarms :func:`nearest_in_cells` avoids the N^2 distances with a
cell list. Both return the lists of the definition, in the same order, ties included.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from .algorithms import insert_nearest, nearest

CELL_LIST_FROM = 400
"""Swarms of at least this many trackers use the cell list; smaller ones the cached search."""

_POINTS_PER_CELL = 2.0
_MAX_CELLS_PER_AXIS = 4096


class Scratch(NamedTuple):
    """Working arrays of the neighbour search, allocated once per model.

    Attributes:
        nearest_idx: (N, m) each tracker's m nearest others, -1 before the first search.
        nearest_d2: (N, m) their squared distances.
        row: (N,) squared distances from the tracker at hand.
        member: (N,) marks the tracker at hand's current list.
    """

    nearest_idx: np.ndarray
    nearest_d2: np.ndarray
    row: np.ndarray
    member: np.ndarray

    @classmethod
    def new(cls, n: int, m: int) -> Scratch:
        """Scratch arrays for n trackers and lists of the m nearest."""
        return cls(
            nearest_idx=np.full((n, m), -1, dtype=np.int64),
            nearest_d2=np.zeros((n, m)),
            row=np.zeros(n),
            member=np.zeros(n, dtype=np.bool_),
        )


@njit(cache=True)
def nearest_cached(x, i, m, idx, d2, row, member):
    """:func:`algorithms.nearest`, reusing the list of the step before in ``idx``.

    The old list still holds when every tracker outside it is strictly farther than its
    farthest member; then only its order is redone. Otherwise the old members go in
    first, so that nearly every other tracker is turned away by one comparison; the
    result is the same whatever order the candidates come in
    (:func:`algorithms.insert_nearest`).
    """
    n = x.shape[0]
    if idx[0] < 0:
        nearest(x, i, m, idx, d2)
        return
    for j in range(n):
        dx = x[i, 0] - x[j, 0]
        dy = x[i, 1] - x[j, 1]
        row[j] = dx * dx + dy * dy
    worst = 0.0
    for a in range(m):
        d2[a] = row[idx[a]]
        worst = max(worst, d2[a])
        row[idx[a]] = np.inf
    row[i] = np.inf
    if row.min() > worst:
        # The old order is nearly right: a plain insertion sort (measured ~20% faster per
        # step at N = 50 than re-inserting through insert_nearest).
        for a in range(1, m):
            j, dd = idx[a], d2[a]
            b = a
            while b > 0 and (d2[b - 1] > dd or (d2[b - 1] == dd and idx[b - 1] > j)):
                d2[b] = d2[b - 1]
                idx[b] = idx[b - 1]
                b -= 1
            d2[b] = dd
            idx[b] = j
        return
    count = 0
    for a in range(m):
        j = idx[a]
        member[j] = True
        count = insert_nearest(j, d2[a], count, m, idx, d2)
    for j in range(n):
        if member[j]:
            member[j] = False
        elif j != i:
            count = insert_nearest(j, row[j], count, m, idx, d2)


class CellList(NamedTuple):
    """Trackers sorted into square cells of width h over their bounding box."""

    x0: float
    y0: float
    h: float
    nx: int
    ny: int
    start: np.ndarray  # cell c holds order[start[c]:start[c + 1]]
    order: np.ndarray
    cell_x: np.ndarray
    cell_y: np.ndarray


@njit(cache=True)
def cell_list(x):
    """Sort the trackers into cells of about two trackers each (a counting sort)."""
    n = x.shape[0]
    x0, x1 = x[:, 0].min(), x[:, 0].max()
    y0, y1 = x[:, 1].min(), x[:, 1].max()
    width = max(x1 - x0, 1e-12)
    height = max(y1 - y0, 1e-12)
    h = math.sqrt(width * height * _POINTS_PER_CELL / n)
    h = max(h, width / (_MAX_CELLS_PER_AXIS - 1), height / (_MAX_CELLS_PER_AXIS - 1))
    nx = int(width / h) + 1
    ny = int(height / h) + 1
    cell_x = np.empty(n, dtype=np.int64)
    cell_y = np.empty(n, dtype=np.int64)
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    for j in range(n):
        cell_x[j] = min(int((x[j, 0] - x0) / h), nx - 1)
        cell_y[j] = min(int((x[j, 1] - y0) / h), ny - 1)
        start[cell_y[j] * nx + cell_x[j] + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for j in range(n):
        c = cell_y[j] * nx + cell_x[j]
        order[fill[c]] = j
        fill[c] += 1
    return CellList(x0, y0, h, nx, ny, start, order, cell_x, cell_y)


@njit(cache=True)
def _visit_cell(x, i, gx, gy, cells, count, m, idx, d2):
    c = gy * cells.nx + gx
    for a in range(cells.start[c], cells.start[c + 1]):
        j = cells.order[a]
        if j != i:
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            count = insert_nearest(j, dx * dx + dy * dy, count, m, idx, d2)
    return count


@njit(cache=True)
def nearest_in_cells(x, i, m, idx, d2, cells):
    """:func:`algorithms.nearest` through a cell list: rings of cells around tracker i.

    After ring r, every tracker closer than r h has been seen (tracker i lies inside its
    own cell); the search stops once the m-th nearest found is closer than that.
    """
    cx, cy = cells.cell_x[i], cells.cell_y[i]
    count = 0
    r = 0
    while True:
        for gx in range(max(cx - r, 0), min(cx + r, cells.nx - 1) + 1):
            for gy in (cy - r, cy + r):
                if 0 <= gy < cells.ny:
                    count = _visit_cell(x, i, gx, gy, cells, count, m, idx, d2)
                if r == 0:
                    break
        if r > 0:
            for gy in range(max(cy - r + 1, 0), min(cy + r - 1, cells.ny - 1) + 1):
                for gx in (cx - r, cx + r):
                    if 0 <= gx < cells.nx:
                        count = _visit_cell(x, i, gx, gy, cells, count, m, idx, d2)
        # 1 - 1e-9: a coordinate on a cell edge may be floored into either cell.
        reach = r * cells.h * (1.0 - 1e-9)
        if count == m and d2[m - 1] < reach * reach:
            return
        if r > cells.nx and r > cells.ny:
            return
        r += 1
