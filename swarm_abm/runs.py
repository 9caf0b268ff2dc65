"""Running the model: one run, one run step by step, many runs on all cores.

Every entry point takes a seed and gives the same result for it in any process and on
either engine.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import time
from collections.abc import Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

import numpy as np
import pandas as pd
from tqdm.auto import tqdm

from .model import SwarmModel
from .params import Params, check_engine

SUMMARY_COLUMNS = ("xi", "theta", "rho", "rho_local", "delta_rho", "steps")

# A fast-engine run is one kernel call; chunks this long keep a Mesa-engine run's memory
# and progress reporting sensible without costing the fast engine anything measurable.
_CHUNK = 10_000


def simulate(params: Params, steps: int, seed: int, engine: str = "fast") -> dict[str, Any]:
    """Run the model for ``steps`` steps and return its summary.

    Args:
        params: the model's parameters.
        steps: number of steps T.
        seed: seed of the run's random generator.
        engine: ``"fast"`` (compiled) or ``"mesa"`` (agent by agent).

    Returns:
        The dict of :meth:`SwarmModel.summary`: xi, theta, rho, rho_local, delta_rho, steps.
    """
    model = SwarmModel.from_params(params, seed=seed, engine=check_engine(engine), steps=steps)
    while model.t < steps:
        model.advance(min(_CHUNK, steps - model.t))
    return model.summary()


def trajectory(params: Params, steps: int, seed: int, engine: str = "fast") -> dict[str, Any]:
    """Run the model and keep its state at every step.

    Returns:
        ``tracker_positions`` (steps + 1, N, 2), ``target_positions`` (steps + 1, 2),
        ``modes`` (steps + 1, N; True where tracking), ``repulsion_radius`` (steps + 1, N),
        all starting with the initial state, and ``summary`` (as :func:`simulate`).
    """
    model = SwarmModel.from_params(params, seed=seed, engine=check_engine(engine), steps=steps)
    n = params.N
    x = np.empty((steps + 1, n, 2))
    target = np.empty((steps + 1, 2))
    modes = np.empty((steps + 1, n), dtype=bool)
    radius = np.empty((steps + 1, n))
    for t in range(steps + 1):
        if t:
            model.advance(1)
        x[t] = model.swarm.x
        target[t] = model.target_state.position
        modes[t] = model.swarm.tracking
        radius[t] = model.swarm.R
    return {
        "tracker_positions": x,
        "target_positions": target,
        "modes": modes,
        "repulsion_radius": radius,
        "summary": model.summary(),
    }


def run_row(params: Params, seed: int, steps: int, engine: str = "fast") -> dict[str, Any]:
    """One run as one tidy row: every parameter, the seed, the summary, engine, wall time."""
    start = time.perf_counter()
    result = simulate(params, steps, seed, engine)
    return {
        **dataclasses.asdict(params),
        "seed": seed,
        **result,
        "engine": engine,
        "wall_time": time.perf_counter() - start,
    }


def simulate_many(
    runs: Iterable[tuple[Params, int]],
    steps: int,
    engine: str = "fast",
    processes: int | None = None,
    progress: bool = True,
) -> pd.DataFrame:
    """Run many (params, seed) pairs on all cores; one row per run, in the order given.

    Args:
        runs: (params, seed) pairs.
        steps: steps T of every run.
        engine: ``"fast"`` or ``"mesa"``.
        processes: worker processes (default: every core; 1 runs in this process).
        progress: show a progress bar.

    Returns:
        A DataFrame with the columns of :func:`run_row`.
    """
    check_engine(engine)
    runs = list(runs)
    processes = processes or os.cpu_count() or 1
    rows: list[dict[str, Any] | None] = [None] * len(runs)
    bar = tqdm(total=len(runs), disable=not progress, unit="run")
    if processes == 1 or len(runs) <= 1:
        for i, (params, seed) in enumerate(runs):
            rows[i] = run_row(params, seed, steps, engine)
            bar.update()
    else:
        # forkserver: forking this (multi-threaded) process could deadlock a child.
        context = multiprocessing.get_context("forkserver")
        with ProcessPoolExecutor(min(processes, len(runs)), mp_context=context) as pool:
            futures = {
                pool.submit(run_row, params, seed, steps, engine): i
                for i, (params, seed) in enumerate(runs)
            }
            for future in as_completed(futures):
                rows[futures[future]] = future.result()
                bar.update()
    bar.close()
    return pd.DataFrame(rows)
