"""Compile and cache every numba function once, so that no first step stalls.

``python -m swarm_abm.warmup`` (run by ``scripts/setup.sh``) builds a tiny model for each
strategy on each engine, with a failure, and steps it: every compiled function of
``algorithms.py``, ``metrics.py`` and ``kernel.py`` is compiled for the types the model and
the dashboard use and written to the cache (``swarm_abm/__pycache__/numba-<hash>/``, see
``swarm_abm/__init__.py``). On a warm cache it only loads, in a few seconds.
"""

import sys
import time

from .model import SwarmModel
from .params import ENGINES, strategies


def cases() -> list[dict]:
    """The tiny models whose steps reach every compiled function (one per engine and strategy)."""
    return [
        {"engine": engine, "strategy": strategy, "failure_step": 5, "failure_fraction": 0.5}
        for engine in ENGINES
        for strategy in strategies()
    ]


def warm_up(out=None, todo: list[dict] | None = None) -> float:
    """Build and step every case of [`cases`][]; return the seconds it took.

    Args:
        out: a text stream for the progress lines (default: ``sys.stdout``).
        todo: the cases to step (default: all of [`cases`][]; the dashboard steps only
            its engine's).
    """
    out = sys.stdout if out is None else out
    start = time.perf_counter()
    todo = cases() if todo is None else todo
    for number, case in enumerate(todo, 1):
        print(
            f"warm-up {number}/{len(todo)}: {case['engine']} engine, {case['strategy']} "
            "(compiled once, then loaded from the cache)",
            file=out,
            flush=True,
        )
        model = SwarmModel(N=8, L=4.0, k=3, steps=10, seed=0, **case)
        while model.running:
            model.step()
    seconds = time.perf_counter() - start
    print(f"warm-up: done in {seconds:.0f} s", file=out, flush=True)
    return seconds


if __name__ == "__main__":
    warm_up()
