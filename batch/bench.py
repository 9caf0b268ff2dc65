"""Benchmark of the engines, measured side by side in one run on this machine.

    python batch/bench.py            # the full tables, including one whole density curve
    python batch/bench.py --quick    # shorter timings, the curve at 2,000 steps per run

Prints Markdown: time per step of the Mesa engine, the fast engine and the same model as
plain Python (``NUMBA_DISABLE_JIT=1``, in a subprocess) at N = 50, k = 15, rho = 0.05;
the Mesa and fast engines at N = 20 .. 1000; the fast engine up to N = 100,000 against
N log N; how much of its speed a second Python thread keeps while a kernel runs; and the
wall time of one density curve of the paper (125 widths x T = 100,000, N = 50, k = 15) on
all cores. Time it on a quiet machine: a sweep running beside it halves every figure.
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import subprocess
import sys
import threading
import time

import numpy as np

from swarm_abm import Params, SwarmModel, simulate_many
from swarm_abm.paper import PAPER_WIDTHS

RHO = 0.05  # the transition phase


def at_density(n: int, k: int = 15) -> Params:
    """The benchmark's model: n trackers at density RHO."""
    return Params(N=n, k=min(k, n - 1), L=math.sqrt(n / RHO))


def seconds_per_step(params: Params, engine: str, budget: float) -> float:
    """Median seconds per step over five timed chunks of about ``budget`` seconds in all."""
    model = SwarmModel.from_params(params, seed=1, engine=engine)
    model.advance(5)  # compile (or load the compiled cache) and leave the first steps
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


def plain_python_seconds_per_step(params: Params, budget: float) -> float:
    """The fast engine's code run as plain Python (numba off), timed in a subprocess."""
    code = (
        "import sys, time; from swarm_abm import Params, SwarmModel\n"
        f"m = SwarmModel.from_params(Params(N={params.N}, k={params.k}, L={params.L!r}),"
        " seed=1, engine='fast')\n"
        "m.advance(2); s = time.perf_counter(); n = 0\n"
        f"while time.perf_counter() - s < {budget}: m.advance(5); n += 5\n"
        "print((time.perf_counter() - s) / n)"
    )
    env = os.environ | {"NUMBA_DISABLE_JIT": "1"}
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return float(out.stdout.split()[-1])


def python_rate(seconds: float) -> float:
    """Iterations per second of a small pure-Python loop over ``seconds``."""
    count, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        count += sum(range(50))
    return count / seconds


def gil_share(budget: float) -> float:
    """The speed a Python thread keeps while another thread runs a kernel (1 = all of it)."""
    alone = python_rate(budget)
    model = SwarmModel.from_params(at_density(2000), seed=1, engine="fast")
    model.advance(1)
    stop = threading.Event()

    def run_until_stopped() -> None:
        while not stop.is_set():
            model.advance(20)

    worker = threading.Thread(target=run_until_stopped, daemon=True)
    worker.start()
    beside = python_rate(budget)
    stop.set()
    worker.join()
    return beside / alone


def main() -> None:
    """Run the benchmark and print the tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short timings, short curve")
    args = parser.parse_args()
    budget = 0.5 if args.quick else 2.0
    curve_steps = 2_000 if args.quick else 100_000

    cpu = platform.processor() or platform.machine()
    print(f"# swarm_abm benchmark, {datetime.date.today()}, {os.cpu_count()} cores, {cpu}\n")

    reference = at_density(50)
    seconds_per_step(reference, "fast", budget)  # warm up: the first timing runs slow
    fast = seconds_per_step(reference, "fast", budget)
    mesa = seconds_per_step(reference, "mesa", budget)
    plain = plain_python_seconds_per_step(reference, budget * 2)
    print(f"N = 50, k = 15, rho = {RHO} (L = {reference.L:.1f}):\n")
    print("| engine | per step | fast engine faster by |")
    print("|---|---|---|")
    print(f"| fast (compiled) | {fast * 1e6:.1f} us | 1x |")
    print(f"| plain Python (NUMBA_DISABLE_JIT=1) | {plain * 1e3:.2f} ms | {plain / fast:.0f}x |")
    print(f"| mesa (agent by agent) | {mesa * 1e3:.2f} ms | {mesa / fast:.0f}x |")

    print("\n| N | k | L | mesa (ms/step) | fast (us/step) | fast / mesa speed-up |")
    print("|---|---|---|---|---|---|")
    for n in (20, 50, 200, 1000):
        params = at_density(n)
        mesa = seconds_per_step(params, "mesa", budget * (2 if n >= 200 else 1))
        fast = seconds_per_step(params, "fast", budget)
        row = f"| {n} | {params.k} | {params.L:.1f} | {mesa * 1e3:.2f} | {fast * 1e6:.1f} |"
        print(f"{row} {mesa / fast:.0f}x |")

    print("\n| N | fast (ms/step) | steps/s | per N log N (ns) |")
    print("|---|---|---|---|")
    for n in (1000, 10_000, 30_000, 100_000):
        fast = seconds_per_step(at_density(n), "fast", budget)
        print(f"| {n} | {fast * 1e3:.2f} | {1 / fast:.0f} | {fast / (n * math.log(n)) * 1e9:.2f} |")

    share = gil_share(budget)
    print(
        f"\nA Python thread keeps {share:.0%} of its speed while another thread runs the "
        "kernel (N = 2,000): the kernel releases the GIL."
    )

    runs = [(Params(N=50, k=15, L=float(L)), i) for i, L in enumerate(PAPER_WIDTHS)]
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
