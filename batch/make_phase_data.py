"""Precompute the dashboard's phase-diagram curves for the default settings.

Writes ``swarm_abm/data/phase_curve.csv``: Xi(rho) for the defaults (the ``kfamily``
preset: N = 50, k = 10, memory = 0, R_max = 7, v_target = 0.15), each strategy (adaptive,
baseline, adaptive_k), at 40 of the paper's 125 widths L = 10^0.6 ... 10^2.65. The runs are
the ones the dashboard would compute for the same settings (``swarm_abm.paper.curve_runs``),
only more densities and longer, and they are a sweep's runs: each row is the one a sweep of
the same point, seed (base seed 0, replicate 0) and T stores (``swarm_abm.sweep.run_chunk``).

Usage::

    python batch/make_phase_data.py [--densities 40] [--steps 20000] [--processes N]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import pandas as pd
from tqdm.auto import tqdm

from swarm_abm import Params, strategies
from swarm_abm.paper import curve_runs
from swarm_abm.runs import run_all
from swarm_abm.sweep import chunks, run_chunk

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "swarm_abm" / "data" / "phase_curve.csv"


def main() -> None:
    """Run the curves and write the CSV."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--densities", type=int, default=40)
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--processes", type=int, default=None)
    parser.add_argument("--out", type=Path, default=OUT)
    args = parser.parse_args()

    runs = []
    for strategy in strategies():
        params = Params(strategy=strategy)  # the dashboard's defaults: the kfamily preset
        runs += curve_runs(params, args.densities, args.steps)
    start = time.perf_counter()
    rows = []
    with tqdm(total=len(runs), unit="run") as bar:
        for _, done in run_all(run_chunk, [(chunk,) for chunk in chunks(runs)], args.processes):
            rows += done
            bar.update(len(done))
    wall = time.perf_counter() - start
    frame = pd.DataFrame(rows).sort_values(["strategy", "rho"])
    args.out.parent.mkdir(parents=True, exist_ok=True)
    frame.to_csv(args.out, index=False)
    print(f"{len(runs)} runs x {args.steps:,} steps in {wall:.1f} s -> {args.out}")
    summary = frame.pivot_table(index="L", columns="strategy", values="xi")
    with pd.option_context("display.width", 120, "display.max_rows", 100):
        print(summary.round(3))


if __name__ == "__main__":
    main()
