"""Benchmark of the two engines, measured side by side in one run on this machine.

    python batch/bench.py            # the full table, including one whole density curve
    python batch/bench.py --quick    # shorter timings, the curve at 2,000 steps per run

Prints Markdown: time per step of the Mesa and the fast engine at N = 20, 50, 200, 1000,
their ratio, the fast engine up to N = 10,000 against N log N, and the wall time of one
density curve of the paper (125 widths x T = 100,000, N = 50, k = 15) on all cores.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import time

import numpy as np

from swarm_abm import Params, SwarmModel, simulate_many


def seconds_per_step(params: Params, engine: str, budget: float) -> float:
    """Median seconds per step over a few timed chunks of about ``budget`` seconds in all."""
    model = SwarmModel.from_params(params, seed=1, engine=engine)
    model.advance(5)  # compile (or load the compiled cache) and leave the initial transient
    start = time.perf_counter()
    model.advance(1)
    estimate = max(time.perf_counter() - start, 1e-7)
    chunk = max(1, int(budget / 5 / estimate))
    timings = []
    for _ in range(5):
        start = time.perf_counter()
        model.advance(chunk)
        timings.append((time.perf_counter() - start) / chunk)
    return float(np.median(timings))


def main() -> None:
    """Run the benchmark and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short timings, short curve")
    args = parser.parse_args()
    budget = 0.5 if args.quick else 2.0
    curve_steps = 2_000 if args.quick else 100_000

    cpu = platform.processor() or platform.machine()
    print(f"# swarm_abm benchmark, {datetime.date.today()}, {os.cpu_count()} cores, {cpu}\n")
    print("| N | k | L | mesa (ms/step) | fast (us/step) | fast / mesa speed-up |")
    print("|---|---|---|---|---|---|")
    for n in (20, 50, 200, 1000):
        k = min(15, n - 1)
        params = Params(N=n, k=k, L=math.sqrt(n / 0.05))  # rho = 0.05: the transition
        mesa = seconds_per_step(params, "mesa", budget * (2 if n >= 200 else 1))
        fast = seconds_per_step(params, "fast", budget)
        row = f"| {n} | {k} | {params.L:.1f} | {mesa * 1e3:.2f} | {fast * 1e6:.1f} |"
        print(f"{row} {mesa / fast:.0f}x |")

    print("\n| N | fast (ms/step) | steps/s | per N log N (ns) |")
    print("|---|---|---|---|")
    for n in (1000, 2000, 5000, 10_000):
        params = Params(N=n, k=15, L=math.sqrt(n / 0.05))
        fast = seconds_per_step(params, "fast", budget)
        print(f"| {n} | {fast * 1e3:.2f} | {1 / fast:.0f} | {fast / (n * math.log(n)) * 1e9:.1f} |")

    widths = np.logspace(0.6, 2.65, 125)
    runs = [(Params(N=50, k=15, L=float(L)), i) for i, L in enumerate(widths)]
    start = time.perf_counter()
    frame = simulate_many(runs, steps=curve_steps, progress=False)
    wall = time.perf_counter() - start
    step_time = frame["wall_time"].sum() / (len(runs) * curve_steps)
    print(
        f"\nOne density curve (125 widths x T = {curve_steps:,}, N = 50, k = 15) on "
        f"{os.cpu_count()} cores: {wall:.1f} s wall ({step_time * 1e6:.1f} us/step per core)."
    )


if __name__ == "__main__":
    main()
