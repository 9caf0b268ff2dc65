"""The paper's metrics (Sect. 3.4): one definition each, used by both engines and the sweeps.

Per step the model records the coverage cov(t), the fraction of trackers exploring and the
local density of every tracker; it keeps their running sums in a small ``totals`` array
that the compiled engine updates in place. [`summary`][] turns the sums into the paper's
Xi, Theta, rho_L and Delta rho.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# Layout of the ``totals`` array both engines accumulate into.
STEPS, COVERED, EXPLORING, LOCAL_DENSITY_SUM, LOCAL_DENSITY_COUNT, TOTALS_SIZE = range(6)
# Layout of the ``last`` array: the values of the most recent step, for the DataCollector.
LAST_COVERED, LAST_EXPLORE_FRACTION, LAST_LOCAL_DENSITY, LAST_SIZE = range(4)

# The metrics' names, here and nowhere else.
RUN_METRICS = ("xi", "theta", "rho_local", "delta_rho")
"""A run's metrics: Xi (Eq. 4), Theta (Eq. 5), rho_L (Eq. 7) and Delta rho = rho_L - rho."""
SUMMARY = ("xi", "theta", "rho", "rho_local", "delta_rho", "steps")
"""The keys of [`summary`][]: the run's metrics, its density rho = N / L^2 and its T."""
STEP_METRICS = ("covered", "explore_fraction", "local_density")
"""The most recent step's cov(t), fraction exploring and mean local density."""
REPORTERS = (*STEP_METRICS, *RUN_METRICS)
"""The DataCollector's columns: the last step's values, then the running metrics."""
FAILURE_METRICS = ("xi_before", "theta_before", "xi_after", "theta_after", "rho_after")
"""Of a run with a failure (``Params.failure_step``): Xi and Theta over the steps before it
and over the steps after it, and the density of the trackers that remain. They follow the
summary's keys, and the DataCollector's columns, of such a run."""


@njit(cache=True, inline="always")
def coverage(x, target, r_detect):
    """cov(o, t) of paper Eq. 3: 1 if any tracker is within r_detect of the target, else 0."""
    r2 = r_detect * r_detect
    for i in range(x.shape[0]):
        dx = x[i, 0] - target[0]
        dy = x[i, 1] - target[1]
        if dx * dx + dy * dy <= r2:
            return 1
    return 0


@njit(cache=True, inline="always")
def explore_fraction(tracking):
    """The fraction of trackers in the exploratory state, S_exp = 1 (inner sum of Eq. 5)."""
    n_track = 0
    for i in range(tracking.shape[0]):
        if tracking[i]:
            n_track += 1
    return (tracking.shape[0] - n_track) / tracking.shape[0]


@njit(cache=True, inline="always")
def local_density(nearest_d2, n_local):
    """One tracker's local density (n_local + 1) / (pi Lbar^2) of paper Eq. 7.

    Lbar is the mean distance to the n_local nearest other trackers, given as squared
    distances in ascending order (they are summed in that order).

    Zero distances: when every one of the n_local nearest sits on the tracker's own
    point (Lbar = 0), the density is undefined; this returns -1.0 and the tracker is left
    out of that step's mean (see [`record_step`][]), so rho_L stays finite.
    """
    total = 0.0
    for m in range(n_local):
        total += math.sqrt(nearest_d2[m])
    mean_distance = total / n_local
    if mean_distance == 0.0:
        return -1.0
    return (n_local + 1) / (math.pi * mean_distance * mean_distance)


@njit(cache=True, inline="always")
def record_step(totals, last, covered, exploring, density):
    """Add one step's cov, explore fraction and local densities to the running sums.

    ``density`` holds each tracker's local density, -1 where it is undefined; those are
    left out. The densities are summed in tracker order.
    """
    density_sum = 0.0
    density_count = 0
    for i in range(density.shape[0]):
        if density[i] >= 0.0:
            density_sum += density[i]
            density_count += 1
    totals[STEPS] += 1.0
    totals[COVERED] += covered
    totals[EXPLORING] += exploring
    totals[LOCAL_DENSITY_SUM] += density_sum
    totals[LOCAL_DENSITY_COUNT] += density_count
    last[LAST_COVERED] = covered
    last[LAST_EXPLORE_FRACTION] = exploring
    last[LAST_LOCAL_DENSITY] = density_sum / density_count if density_count > 0 else np.nan


def running(totals: np.ndarray, rho: float) -> dict[str, float]:
    """Xi (Eq. 4), Theta (Eq. 5), rho_L (Eq. 7) and Delta rho so far, from the running sums.

    All are NaN before the first step.
    """
    steps = totals[STEPS]
    count = totals[LOCAL_DENSITY_COUNT]
    xi = totals[COVERED] / steps if steps else math.nan
    theta = totals[EXPLORING] / steps if steps else math.nan
    rho_local = totals[LOCAL_DENSITY_SUM] / count if count else math.nan
    return dict(zip(RUN_METRICS, (xi, theta, rho_local, rho_local - rho), strict=True))


def summary(totals: np.ndarray, rho: float) -> dict[str, float]:
    """The summary of a run: xi, theta, rho, rho_local, delta_rho and steps."""
    values = {**running(totals, rho), "rho": rho, "steps": totals[STEPS]}
    return {name: (int if name == "steps" else float)(values[name]) for name in SUMMARY}


def around_failure(
    totals: np.ndarray, at_failure: np.ndarray, rho: float, rho_after: float
) -> dict[str, float]:
    """Xi and Theta before and after a failure, from the running sums now and at the failure.

    Args:
        totals: the running sums now.
        at_failure: the running sums when the trackers failed (``totals`` itself while the
            failure is still to come: then the ``_after`` metrics are NaN).
        rho: the swarm's density before the failure.
        rho_after: the density of the trackers that remain after it.
    """
    before = running(at_failure, rho)
    after = running(totals - at_failure, rho_after)
    values = (before["xi"], before["theta"], after["xi"], after["theta"], rho_after)
    return {name: float(v) for name, v in zip(FAILURE_METRICS, values, strict=True)}
