"""Running the model: one run, one run step by step, many runs on all cores.

Every entry point takes a seed and gives the same result for it in any process and on
either engine.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
import threading
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

import numpy as np
import pandas as pd
from tqdm.auto import tqdm

from .metrics import COVERED
from .model import SwarmModel
from .params import MODEL_VERSION, Params, check_engine

# A fast-engine run is one kernel call; chunks this long keep a Mesa-engine run's memory
# and progress reporting sensible without costing the fast engine anything measurable.
_CHUNK = 10_000


def window_ends(steps: int, windows: int) -> np.ndarray:
    """The step each of ``windows`` equal windows of T = ``steps`` ends at."""
    return np.linspace(0, steps, windows + 1).round().astype(int)[1:]


def simulate(
    params: Params, steps: int, seed: int, engine: str = "fast", windows: int = 0
) -> dict[str, Any]:
    """Run the model for ``steps`` steps and return its summary.

    Args:
        params: the model's parameters.
        steps: number of steps T.
        seed: seed of the run's random generator.
        engine: ``"fast"`` (compiled) or ``"mesa"`` (agent by agent).
        windows: if > 0, also Xi over each of this many equal windows of T
            ([`window_ends`][]). A run advanced in pieces is the same run, so its summary
            is that of the run read whole.

    Returns:
        The dict of [`SwarmModel.summary`][]: xi, theta, rho, rho_local, delta_rho, steps;
        with ``windows``, also ``xi_windows``, Xi in each window.
    """
    model = SwarmModel.from_params(params, seed=seed, engine=check_engine(engine), steps=steps)
    if not windows:
        while model.t < steps:
            model.advance(min(_CHUNK, steps - model.t))
        return model.summary()
    xi = []
    for end in window_ends(steps, windows):
        start, covered = model.t, model.totals[COVERED]
        model.advance(end - start)
        xi.append(float((model.totals[COVERED] - covered) / (end - start)))
    return model.summary() | {"xi_windows": xi}


def trajectory(params: Params, steps: int, seed: int, engine: str = "fast") -> dict[str, Any]:
    """Run the model and keep its state at every step.

    Returns:
        ``tracker_positions`` (steps + 1, N, 2), ``target_positions`` (steps + 1, 2),
        ``modes`` (steps + 1, N; True where tracking), ``repulsion_radius`` (steps + 1, N),
        all starting with the initial state, and ``summary`` (as [`simulate`][]). Trackers
        are numbered as at the start; after a failure, a lost tracker's position and radius
        are NaN and its mode False.
    """
    model = SwarmModel.from_params(params, seed=seed, engine=check_engine(engine), steps=steps)
    n = params.N
    x = np.full((steps + 1, n, 2), np.nan)
    target = np.empty((steps + 1, 2))
    modes = np.zeros((steps + 1, n), dtype=bool)
    radius = np.full((steps + 1, n), np.nan)
    for t in range(steps + 1):
        if t:
            model.advance(1)
        rows = model.original_index
        x[t, rows] = model.swarm.x
        target[t] = model.target_state.position
        modes[t, rows] = model.swarm.tracking
        radius[t, rows] = model.swarm.R
    return {
        "tracker_positions": x,
        "target_positions": target,
        "modes": modes,
        "repulsion_radius": radius,
        "summary": model.summary(),
    }


def row(
    params: Params, seed: int, summary: dict[str, Any], engine: str, **extra: Any
) -> dict[str, Any]:
    """A finished run as one tidy row: parameters, model version, seed, summary, engine.

    Args:
        params: the run's parameters.
        seed: the run's seed.
        summary: its metrics, as [`SwarmModel.summary`][] gives them
            ([`swarm_abm.metrics.SUMMARY`][]).
        engine: the engine that ran it.
        **extra: further columns (a sweep's replicate and key, a wall time).
    """
    fields = {**dataclasses.asdict(params), "model_version": MODEL_VERSION}
    return {**fields, "seed": seed, **summary, "engine": engine, **extra}


def run_row(params: Params, seed: int, steps: int, engine: str = "fast") -> dict[str, Any]:
    """Run the model and return its [`row`][], with the run's wall time."""
    start = time.perf_counter()
    result = simulate(params, steps, seed, engine)
    return row(params, seed, result, engine, wall_time=time.perf_counter() - start)


def run_all(
    function: Callable[..., Any], jobs: Sequence[tuple], processes: int | None = None
) -> Iterator[tuple[int, Any]]:
    """``(i, function(*jobs[i]))`` for every job, in the order they finish.

    With one process (or one job) they run here, in order; otherwise on a pool of worker
    processes, started with ``spawn``: a fresh interpreter for each, as on every platform
    (fork, Linux's default, can deadlock a child of a process that runs threads, and this
    one may: a progress bar's monitor, a dashboard's server). Workers exit as soon as this
    process is gone, even after a ``kill -9``. If the caller stops early (an error, Ctrl-C),
    the jobs not yet started are cancelled.

    Args:
        function: a module-level function (the workers import it by name).
        jobs: the arguments of each call.
        processes: worker processes (default: every core).
    """
    processes = processes or os.cpu_count() or 1
    if processes == 1 or len(jobs) <= 1:
        for i, job in enumerate(jobs):
            yield i, function(*job)
        return
    pool = ProcessPoolExecutor(
        min(processes, len(jobs)),
        mp_context=multiprocessing.get_context("spawn"),
        initializer=_exit_with_parent,
        initargs=(os.getpid(),),
    )
    with pool:
        futures = {pool.submit(function, *job): i for i, job in enumerate(jobs)}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise


def _exit_with_parent(parent: int) -> None:
    """In a worker: exit as soon as the process that started it is gone.

    A process killed with ``kill -9`` cannot stop its workers, and they would otherwise
    wait for work forever.
    """

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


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
        A DataFrame with the columns of [`run_row`][].
    """
    check_engine(engine)
    jobs = [(params, seed, steps, engine) for params, seed in runs]
    rows: list[dict[str, Any] | None] = [None] * len(jobs)
    with tqdm(total=len(jobs), disable=not progress, unit="run") as bar:
        for i, result in run_all(run_row, jobs, processes):
            rows[i] = result
            bar.update()
    return pd.DataFrame(rows)
