"""The phase diagram's curve Xi(rho) of the page's settings: shipped, cached or computed.

Curves are plain data, the same for every tab, so the server keeps one cache of them and
computes one at a time (a class asking for thirty curves at once would otherwise share the
cores thirty ways and wait thirty times as long for each). A curve's runs are a sweep's
([`swarm_abm.paper.curve_runs`][]: the paper's widths, the sweep's seeds and rows), so a
point of a curve is the stored run of a sweep of the same point and T.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib.resources
import math
import threading
from collections.abc import Callable

import numpy as np
import pandas as pd

from swarm_abm import Params, landscape
from swarm_abm.paper import curve_runs
from swarm_abm.params import stored_fields
from swarm_abm.sweep import run_chunk

SHIPPED_CURVE = "phase_curve.csv"
"""The precomputed curves in ``swarm_abm/data`` (made by ``batch/make_phase_data.py``)."""
PAGE_CURVE_DENSITIES = 20
"""Densities of a curve computed in the page (the shipped curves have more)."""


@dataclasses.dataclass(frozen=True, eq=False)
class Curve:
    """A density curve: one row per density (sorted by rho) and where it came from.

    Compared by identity: two curves are the same only if they are the same object (which
    is what the page's widgets need to know, and cheap).
    """

    points: pd.DataFrame
    source: str

    @functools.cached_property
    def log_rho(self) -> np.ndarray:
        """log10 of the densities (computed once: the page asks at every frame)."""
        return np.log10(self.points["rho"].to_numpy(dtype=float))

    @functools.cached_property
    def xi(self) -> np.ndarray:
        """Xi at each density."""
        return self.points["xi"].to_numpy(dtype=float)


def page_curve_steps(n: int) -> int:
    """Steps per run of a curve computed in the page: fewer for big swarms, so it stays short."""
    return int(min(10_000, max(2_000, 2_000_000 // n)))


def curve_key(params: Params) -> Params:
    """What a curve depends on: every parameter but L (the one the curve varies)."""
    return params.replace(L=Params.L)


def _read_shipped(name: str, empty: pd.DataFrame) -> pd.DataFrame:
    """A table shipped in ``swarm_abm/data``, or ``empty`` if the package lacks it."""
    path = importlib.resources.files("swarm_abm") / "data" / name
    try:
        with path.open() as handle:
            return pd.read_csv(handle)
    except FileNotFoundError:
        return empty


@functools.cache
def _shipped_curves() -> pd.DataFrame:
    return _read_shipped(SHIPPED_CURVE, pd.DataFrame())


def shipped_curve(params: Params) -> pd.DataFrame | None:
    """The shipped curve for these parameters (any L), or None if none was shipped."""
    frame = _shipped_curves()
    if frame.empty:
        return None
    # Each shipped row read as the store reads it (stored_fields), then compared by what
    # names a run (Params.identity), L aside: the one definition of "the same run".
    wanted = {name: v for name, v in params.identity().items() if name != "L"}
    mask = np.zeros(len(frame), dtype=bool)
    for i, stored in enumerate(frame.to_dict("records")):
        fields = stored_fields(stored)
        version = fields.pop("model_version")
        try:
            identity = Params(**fields).identity(version)
        except ValueError:
            continue
        identity.pop("L")
        mask[i] = _same(identity, wanted)
    rows = frame[mask]
    return rows.sort_values("rho").reset_index(drop=True) if len(rows) else None


_curves: dict[Params, Curve] = {}
_curve_lock = threading.Lock()  # one curve computed at a time (module docstring)


def density_curve(
    params: Params,
    cancel: threading.Event | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> Curve | None:
    """Xi against rho for ``params`` at every density: shipped, cached or computed now.

    A computed curve runs in the calling thread; the compiled kernel releases the GIL, so
    the tabs playing meanwhile are not stalled.

    Args:
        params: the settings (their L is ignored).
        cancel: stop between two runs once set.
        progress: called with (densities done, densities in all) as the curve is computed.

    Returns:
        The curve, or None if ``cancel`` was set before it was done.
    """
    key = curve_key(params)
    shipped = shipped_curve(key)
    if shipped is not None:
        steps = int(shipped["steps"].iloc[0])
        return Curve(
            shipped, f"{len(shipped)} densities x {steps:,} steps, shipped with the package"
        )
    steps = page_curve_steps(key.N)
    runs = curve_runs(key, PAGE_CURVE_DENSITIES, steps)
    with _curve_lock:
        if key not in _curves:
            rows = []
            for done, run in enumerate(runs):
                if cancel is not None and cancel.is_set():
                    return None
                if progress is not None:
                    progress(done, len(runs))
                rows += run_chunk([run])  # a sweep's row of the same run
            points = pd.DataFrame(rows)
            _curves[key] = Curve(
                points.sort_values("rho").reset_index(drop=True),
                f"{len(runs)} densities x {steps:,} steps, computed here",
            )
    return _curves[key]


def landscape_sizes() -> list[int]:
    """The N the shipped landscape has a map for."""
    return sorted(int(n) for n in landscape.shipped_map()["N"].unique())


@functools.cache
def shipped_landscape(n: int) -> pd.DataFrame | None:
    """The shipped map of N = n (one row per k and density, sorted), or None if none."""
    frame = landscape.shipped_map()
    rows = frame[frame["N"] == n]
    return rows.sort_values(["rho", "k"]).reset_index(drop=True) if len(rows) else None


def curve_xi_at(curve: Curve, rho: float) -> float:
    """Xi of the curve at density rho, interpolated in log rho (clamped at its ends)."""
    return float(np.interp(math.log10(rho), curve.log_rho, curve.xi))


def _same(a: dict, b: dict) -> bool:
    """Two identities are equal (floats to 12 significant digits, as a CSV keeps them)."""
    if a.keys() != b.keys():
        return False
    return all(
        math.isclose(x, y, rel_tol=1e-12, abs_tol=0)
        if isinstance(x, float) and isinstance(y, float)
        else x == y
        for x, y in ((a[k], b[k]) for k in a)
    )
