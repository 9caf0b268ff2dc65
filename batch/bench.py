"""Benchmark of the engines, measured side by side in one run on this machine.

    python batch/bench.py            # the full tables, including one whole density curve
    python batch/bench.py --quick    # shorter timings, the curve at 2,000 steps per run

Prints Markdown: time per step of the Mesa engine, the fast engine and the same model as
plain Python (``NUMBA_DISABLE_JIT=1``, in a subprocess) at N = 50, k = 15, rho = 0.05;
the fast engine against the arithmetic floor (:func:`floor_steps`: the least a step must
compute) at N = 50 (rho = 0.05 and a dense 0.5), 1,000 and 10,000; the Mesa and fast
engines at N = 20 .. 1000; the fast engine up to N = 100,000 against N log N; how much of
its speed a second Python thread keeps while a kernel runs; and the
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
from numba import njit

from swarm_abm import Params, SwarmModel, simulate_many
from swarm_abm.algorithms import nearest
from swarm_abm.metrics import coverage, explore_fraction
from swarm_abm.paper import PAPER_WIDTHS

RHO = 0.05  # the transition phase


def at_density(n: int, k: int = 15, rho: float = RHO) -> Params:
    """The benchmark's model: n trackers at density rho."""
    return Params(N=n, k=min(k, n - 1), L=math.sqrt(n / rho))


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


@njit(cache=True, nogil=True, error_model="numpy")
def floor_steps(x, v, R, tracking, neighbours, point, n_steps, p, rng):
    """The arithmetic floor: what any step must compute, given fixed lists of neighbours.

    Per tracker, one r ~ U(0, 1), the attraction w v + c r (point - x), R's update, the
    repulsion sum of (a/r)^6 r_hat over its k ``neighbours`` (a^2 = pi R^2 / k; the power
    by multiplication from r^2: one square root and one division a neighbour), the speed
    limit, then the move with the wall clamp; coverage and the exploring count over all
    trackers. No neighbour search, no memory, no target motion. Returns the sums of
    coverage and explore fraction, so that nothing is optimised away.
    """
    n, k = neighbours.shape
    vx_new = np.empty(n)
    vy_new = np.empty(n)
    covered = 0.0
    exploring = 0.0
    for _ in range(n_steps):
        covered += coverage(x, point, p.r_detect)
        exploring += explore_fraction(tracking)
        for i in range(n):
            r = rng.random()
            vx = p.w * v[i, 0] + p.c * r * (point[0] - x[i, 0])
            vy = p.w * v[i, 1] + p.c * r * (point[1] - x[i, 1])
            if tracking[i]:
                if R[i] > p.R_min:
                    R[i] -= p.dR_track
            elif R[i] < p.R_max:
                R[i] += p.dR_explore
            a2 = math.pi * R[i] * R[i] / k
            for a in range(k):
                j = neighbours[i, a]
                dx = x[i, 0] - x[j, 0]
                dy = x[i, 1] - x[j, 1]
                r2 = dx * dx + dy * dy
                if r2 == 0.0:  # two trackers on one point: no direction to repel in
                    continue
                inverse_r = 1.0 / math.sqrt(r2)
                q = a2 * inverse_r * inverse_r
                strength = q * q * q * inverse_r
                vx += strength * dx
                vy += strength * dy
            speed = math.sqrt(vx * vx + vy * vy)
            if speed > p.v_max:
                vx *= p.v_max / speed
                vy *= p.v_max / speed
            vx_new[i] = vx
            vy_new[i] = vy
        for i in range(n):
            v[i, 0] = vx_new[i]
            v[i, 1] = vy_new[i]
            x[i, 0] = min(max(x[i, 0] + v[i, 0], -p.wall), p.wall)
            x[i, 1] = min(max(x[i, 1] + v[i, 1], -p.wall), p.wall)
    return covered, exploring


class Floor:
    """The arithmetic floor of a model's step, set up from the model as it is now."""

    def __init__(self, model: SwarmModel) -> None:
        s, k = model.swarm, model.params.k
        self.x, self.v, self.R = s.x.copy(), s.v.copy(), s.R.copy()
        self.tracking = s.tracking.copy()
        self.neighbours = np.empty((len(self.x), k), dtype=np.int64)
        d2 = np.empty(k)
        for i in range(len(self.x)):
            nearest(self.x, i, k, self.neighbours[i], d2)
        self.point = model.target_state.position.copy()
        self.p, self.rng = model.kernel_params, np.random.default_rng(1)

    def advance(self, n: int) -> None:
        """Run n steps of the floor."""
        floor_steps(
            self.x, self.v, self.R, self.tracking, self.neighbours, self.point, n, self.p, self.rng
        )


def against_floor(params: Params, budget: float) -> tuple[float, float, float]:
    """CPU seconds per step of the fast engine and of the floor, and their ratio.

    The two run in alternating chunks of about the same length, timed in this thread's
    CPU time (a shared machine's other work then weighs on both alike, and not at all on
    the waits); the ratio is the median of the chunks' ratios.
    """
    model = SwarmModel.from_params(params, seed=1, engine="fast")
    model.advance(500)  # compile, and let the swarm spread out of its uniform start
    floor = Floor(model)
    floor.advance(1)
    chunk = {}
    for name, engine in (("fast", model), ("floor", floor)):
        start = time.thread_time()
        engine.advance(20)
        per_step = max((time.thread_time() - start) / 20, 1e-8)
        chunk[name] = max(1, int(budget / 10 / per_step))
    fast, low = [], []
    for _ in range(5):
        for name, engine, out in (("fast", model, fast), ("floor", floor, low)):
            start = time.thread_time()
            engine.advance(chunk[name])
            out.append((time.thread_time() - start) / chunk[name])
    ratio = float(np.median(np.array(fast) / np.array(low)))
    return float(np.median(fast)), float(np.median(low)), ratio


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

    print("\nThe fast engine against the arithmetic floor (CPU time per step, k = 15):\n")
    print("| N | rho | fast (us/step) | floor (us/step) | fast / floor | fast per tracker (ns) |")
    print("|---|---|---|---|---|---|")
    per_tracker = {}
    for n, rho in ((50, RHO), (50, 0.5), (1000, RHO), (10_000, RHO)):
        fast, low, ratio = against_floor(at_density(n, rho=rho), budget)
        per_tracker[n, rho] = fast / n
        row = f"| {n} | {rho} | {fast * 1e6:.1f} | {low * 1e6:.1f} | {ratio:.2f} |"
        print(f"{row} {fast / n * 1e9:.0f} |")
    growth = per_tracker[10_000, RHO] / per_tracker[50, RHO]
    print(f"\nPer tracker-step, N = 10,000 takes {growth:.2f}x as long as N = 50 (goal: <= 2).")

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
