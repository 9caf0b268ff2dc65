"""The paper's three density phases, read off a density curve Xi(rho).

The paper (Sect. 4.1) calls *low density* the densities where the swarm barely tracks
the target at all, *high density* those where it tracks it almost always, and the
*transition* the sharp rise in between. We draw the lines at fixed levels of Xi:

- low: Xi < ``XI_LOW`` = 0.1;
- transition: ``XI_LOW`` <= Xi < ``XI_HIGH``;
- high: Xi >= ``XI_HIGH`` = 0.95.

The boundaries of a curve are the densities where Xi first reaches each level
(interpolated linearly in log rho between the two densities around the crossing).
"""

from __future__ import annotations

import math

import numpy as np

XI_LOW = 0.1
XI_HIGH = 0.95
PHASES = ("low", "transition", "high")


def phase_of_xi(xi: float) -> str:
    """The phase a tracking performance Xi belongs to: ``low``, ``transition`` or ``high``."""
    if xi < XI_LOW:
        return "low"
    return "transition" if xi < XI_HIGH else "high"


def crossing(rho, xi, level: float) -> float:
    """The lowest density at which the curve Xi(rho) reaches ``level`` (NaN if never).

    The curve need not be sorted; it is sorted by rho first. Between the last point below
    the level and the first at or above it, rho is interpolated linearly in log rho.
    """
    rho = np.asarray(rho, dtype=float)
    xi = np.asarray(xi, dtype=float)
    order = np.argsort(rho)
    rho, xi = rho[order], xi[order]
    above = np.flatnonzero(xi >= level)
    if above.size == 0:
        return math.nan
    j = int(above[0])
    if j == 0:
        return float(rho[0])
    x0, x1 = math.log(rho[j - 1]), math.log(rho[j])
    fraction = (level - xi[j - 1]) / (xi[j] - xi[j - 1])
    return float(math.exp(x0 + fraction * (x1 - x0)))


def phase_boundaries(rho, xi) -> tuple[float, float]:
    """The densities where the curve enters the transition phase and the high phase."""
    return crossing(rho, xi, XI_LOW), crossing(rho, xi, XI_HIGH)
