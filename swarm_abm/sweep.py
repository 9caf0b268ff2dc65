"""Sweeps: grids of runs, their seeds, a durable results store, local and Dask execution.

A sweep is a list of [`Run`][] s. Each run's seed is derived from a base seed and the
run's parameters and replicate number ([`run_seed`][]), so the same run gets the same seed
in any order, process or machine, and its key ([`Run.key`][]) names it in the results
store. Runs of one point (same parameters, steps and engine; different replicates) form a
chunk that one task runs ([`run_chunk`][]); the local path runs the
chunks on a pool of worker processes, the Dask path submits the same function to a cluster.
Each finished chunk is written to the [`Store`][] at once, in one transaction, so a sweep
killed at any moment and started again ends with exactly the rows of an uninterrupted one.
"""

from __future__ import annotations

import dataclasses
import hashlib
import itertools
import json
import math
import numbers
import os
import sqlite3
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd
from tqdm.auto import tqdm

from .metrics import FAILURE_METRICS, SUMMARY
from .params import Params, check_engine, stored_fields
from .runs import row, run_all, simulate

FIELDS = tuple(f.name for f in dataclasses.fields(Params))
_FLOAT_FIELDS = {f.name for f in dataclasses.fields(Params) if f.type == "float"}
COLUMNS = (*FIELDS, "model_version", "replicate", "seed", *SUMMARY, "engine", *FAILURE_METRICS)
"""Columns of a sweep's tidy table, one row per run."""
WINDOWS_COLUMN = "xi_windows"
"""The column of a run read in windows ([`Run`][]): Xi in each window; None for the others."""


def canonical(value: float) -> float:
    """A float rounded to 12 significant digits.

    Grid values that are equal on paper are then equal here, whatever arithmetic produced them.
    """
    return float(f"{value:.12g}")


def _params_json(params: Params) -> str:
    return json.dumps(params.identity(), sort_keys=True)


def run_seed(params: Params, replicate: int, base_seed: int) -> int:
    """The seed of replicate ``replicate`` of ``params`` in a sweep with ``base_seed``.

    A 63-bit integer from the SHA-256 of the canonical JSON of all three: stable across
    processes, machines and Python versions (unlike ``hash``), independent of the order of
    runs in the sweep, and independent of the engine and T, so the fast and the Mesa engine
    and a quick and a full run of the same point share their initial state.
    """
    text = json.dumps([base_seed, _params_json(params), replicate])
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "big") >> 1


@dataclass(frozen=True)
class Run:
    """One run of a sweep.

    Args:
        params: the model's parameters.
        replicate: the replicate number of this point (0, 1, ...).
        seed: the run's seed (see [`run_seed`][]).
        steps: T.
        engine: ``"fast"`` or ``"mesa"``.
        windows: if > 0, the run is also read in this many equal windows of T (its row's
            ``xi_windows``, [`swarm_abm.runs.simulate`][]); the same seed, so the same run
            as the one read whole, stored under a key of its own.
    """

    params: Params
    replicate: int
    seed: int
    steps: int
    engine: str
    windows: int = 0

    @property
    def key(self) -> str:
        """The run's name in the results store: a hash of what determines its result."""
        what = [_params_json(self.params), self.seed, self.steps, self.engine]
        # A run read whole keeps the key it had before runs could be read in windows.
        text = json.dumps([*what, self.windows] if self.windows else what)
        return hashlib.sha256(text.encode()).hexdigest()[:32]

    @property
    def point(self) -> tuple[Params, int, str, int]:
        """What the replicates of one point share."""
        return self.params, self.steps, self.engine, self.windows


def expand(
    grid: Mapping[str, Any],
    base: Params | None = None,
    skip_invalid_k: bool = True,
) -> list[Params]:
    """The cartesian product of a grid of parameter values, as Params.

    Args:
        grid: parameter name -> one value or a list of values. Besides the fields of
            [`Params`][], ``rho`` fixes the density: L = sqrt(N / rho).
        base: the values of every parameter the grid does not name (default: ``Params()``,
            the ``kfamily`` preset).
        skip_invalid_k: leave out combinations with k > N - 1 (paper Fig. 1 has k = 25 for
            N = 20..50; Fig. 6 has k = 1..N-1), so one k list serves several N.

    Returns:
        One Params per combination, in the grid's order.

    Raises:
        ValueError: naming a parameter with an invalid value, or an empty list.
    """
    base = base or Params()
    names = list(grid)
    lists = []
    for name in names:
        values = grid[name]
        values = list(values) if isinstance(values, list | tuple | range) else [values]
        if not values:
            raise ValueError(f"{name}: got an empty list, expected at least one value")
        if name != "rho" and name not in FIELDS:
            raise ValueError(f"{name}: not a parameter; expected one of rho, {', '.join(FIELDS)}")
        lists.append(values)
    out = []
    for combo in itertools.product(*lists):
        changes = dict(zip(names, combo, strict=True))
        n, k = changes.get("N", base.N), changes.get("k", base.k)
        if skip_invalid_k and isinstance(n, int) and isinstance(k, int) and k > n - 1:
            continue
        rho = changes.pop("rho", None)
        if rho is not None:
            if not (isinstance(rho, int | float) and rho > 0 and math.isfinite(rho)):
                raise ValueError(f"rho: got {rho!r}, expected a number > 0")
            changes["L"] = math.sqrt(n / rho)
        for name, value in changes.items():
            # 30 and 30.0 are one run: float fields are stored (and hashed) as floats.
            if name in _FLOAT_FIELDS and _is_number(value):
                changes[name] = canonical(float(value))
        out.append(base.replace(**changes))
    return out


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def make_runs(
    points: Iterable[Params],
    seeds: int,
    steps: int,
    engine: str = "fast",
    base_seed: int = 0,
    windows: int = 0,
) -> list[Run]:
    """``seeds`` replicates of every point (duplicates dropped), T = ``steps``.

    ``windows``: each run is read in that many windows of T as well ([`Run`][]).

    Raises:
        ValueError: for fewer than one seed or step, more windows than steps, or a point
            whose density drop comes past T
            ([`Params.check_steps`][swarm_abm.params.Params.check_steps]).
    """
    check_engine(engine)
    if seeds < 1 or steps < 1:
        raise ValueError(f"seeds and steps: got {seeds} and {steps}, expected integers >= 1")
    if not 0 <= windows <= steps:
        raise ValueError(f"windows: got {windows}, expected 0 .. T = {steps} (a step or more each)")
    runs = {}
    for params in points:
        params.check_steps(steps)
        for r in range(seeds):
            run = Run(params, r, run_seed(params, r, base_seed), steps, engine, windows)
            runs.setdefault(run.key, run)
    return list(runs.values())


def chunks(runs: Iterable[Run]) -> list[list[Run]]:
    """The runs grouped by point, in the order their points first appear."""
    groups: dict[Any, list[Run]] = {}
    for run in runs:
        groups.setdefault(run.point, []).append(run)
    return list(groups.values())


def run_chunk(chunk: Sequence[Run]) -> list[dict[str, Any]]:
    """Run the replicates of one point and return their tidy rows.

    Each run is [`swarm_abm.runs.simulate`][] (the model run to T, its row's metrics
    from [`SwarmModel.summary`][]), so a sweep's row is the row of any other run of the
    same parameters and seed. The same function runs chunks locally and on a Dask cluster.
    """
    rows = []
    for run in chunk:
        summary = simulate(run.params, run.steps, run.seed, run.engine, run.windows)
        rows.append(
            row(run.params, run.seed, summary, run.engine, replicate=run.replicate, key=run.key)
        )
    return rows


class Store:
    """The results store: an SQLite database, one row per finished run, keyed by run key.

    Append-only: rows are only ever inserted, each chunk in one transaction, so a process
    killed at any moment leaves the rows of the chunks it finished and nothing else (SQLite's
    journal rolls a half-written transaction back on the next open).

    Args:
        path: the database file; its folder is created if needed.

    Raises:
        OSError: if the file cannot be created or written.
    """

    def __init__(self, path: str | os.PathLike) -> None:
        self.path = Path(path)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.db = sqlite3.connect(self.path, timeout=60)
            with self.db:
                self.db.execute(
                    "CREATE TABLE IF NOT EXISTS runs (key TEXT PRIMARY KEY, row TEXT NOT NULL)"
                )
        except (OSError, sqlite3.Error) as error:
            raise OSError(f"cannot write the results store {self.path}: {error}") from error

    def keys(self) -> set[str]:
        """The keys of every stored run."""
        return {key for (key,) in self.db.execute("SELECT key FROM runs")}

    def add(self, rows: Iterable[Mapping[str, Any]]) -> None:
        """Store rows (with their ``key``) in one transaction; rows already there are kept."""
        with self.db:
            self.db.executemany(
                "INSERT OR IGNORE INTO runs (key, row) VALUES (?, ?)",
                [(row["key"], json.dumps(row)) for row in rows],
            )

    def table(self, keys: Iterable[str] | None = None) -> pd.DataFrame:
        """The stored rows (of ``keys`` only, if given) as a tidy DataFrame, sorted by key."""
        rows = [json.loads(row) for (row,) in self.db.execute("SELECT row FROM runs")]
        # Rows stored by older versions read as today's Params reads them (stored_fields).
        frame = pd.DataFrame(
            [row | stored_fields(row) for row in rows], columns=[*COLUMNS, WINDOWS_COLUMN, "key"]
        )
        if keys is not None:
            frame = frame[frame["key"].isin(set(keys))]
        return frame.sort_values("key", ignore_index=True)

    def close(self) -> None:
        """Close the database."""
        self.db.close()


def connect(address: str, timeout: float = 10.0):
    """A ``dask.distributed`` client of the scheduler at ``address``.

    Raises:
        OSError: if the scheduler cannot be reached within ``timeout`` seconds.
    """
    from distributed import Client  # only the Dask path pays for importing distributed

    try:
        return Client(address, timeout=timeout)
    except (OSError, TimeoutError, ValueError, TypeError) as error:
        raise OSError(f"cannot reach the Dask scheduler at {address}: {error}") from error


def execute(
    runs: Sequence[Run],
    store: Store,
    processes: int | None = None,
    client: Any = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Run every run not yet in ``store``, storing each chunk as soon as it finishes.

    Args:
        runs: the sweep.
        store: where finished runs go (and which runs are already done).
        processes: local worker processes (default: every core; 1 runs in this process).
        client: a ``dask.distributed`` Client; if given, chunks run on its cluster, one task
            per chunk (a task lost with a killed worker is rerun by the scheduler).
        progress: show a progress bar (runs done, runs left, ETA).

    Returns:
        ``total``, ``done_before``, ``ran`` (runs) and ``seconds``.
    """
    start = time.perf_counter()
    stored = store.keys()
    todo = [run for run in runs if run.key not in stored]
    done_before = len(runs) - len(todo)
    bar = tqdm(
        total=len(runs),
        initial=done_before,
        disable=not progress,
        unit="run",
        dynamic_ncols=True,
        bar_format="{l_bar}{bar}| {n_fmt}/{total_fmt} runs done{postfix} "
        "[{elapsed}<{remaining}, {rate_fmt}]",
    )

    def finish(rows: list[dict[str, Any]]) -> None:
        store.add(rows)
        bar.set_postfix_str(f"{bar.total - bar.n - len(rows)} left", refresh=False)
        bar.update(len(rows))

    bar.set_postfix_str(f"{len(todo)} left", refresh=False)
    work = chunks(todo)
    for rows in _results(work, processes, client):
        finish(rows)
    bar.close()
    return {
        "total": len(runs),
        "done_before": done_before,
        "ran": len(todo),
        "seconds": time.perf_counter() - start,
    }


def _results(work: list[list[Run]], processes: int | None, client: Any) -> Iterable[list[dict]]:
    """The rows of each chunk, in the order the chunks finish."""
    if not work:
        return
    if client is not None:
        from distributed import as_completed as dask_completed

        futures = [
            client.submit(run_chunk, chunk, key=f"swarm-run-{chunk[0].key}", pure=False)
            for chunk in work
        ]
        for future in dask_completed(futures):
            yield future.result()
        return
    for _, rows in run_all(run_chunk, [(chunk,) for chunk in work], processes):
        yield rows


def sweep(
    runs: Sequence[Run],
    store: Store,
    processes: int | None = None,
    client: Any = None,
    progress: bool = True,
    say: Callable[[str], None] | None = print,
) -> pd.DataFrame:
    """Run a sweep (see [`execute`][]), print a summary line and return its tidy table.

    The table's ``attrs["stats"]`` is what [`execute`][] returned (its wall time).
    """
    stats = execute(runs, store, processes, client, progress)
    if say:
        say(
            f"{stats['total']} runs: {stats['ran']} run now, {stats['done_before']} already "
            f"stored; {stats['seconds']:.1f} s; store {store.path}"
        )
    table = store.table(run.key for run in runs)
    table.attrs["stats"] = stats
    return table
