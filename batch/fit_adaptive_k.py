"""Fit adaptive_k's two constants (theta_target, k_rate) on N = 50, in the transition phase.

    python batch/fit_adaptive_k.py [--steps 50000] [--seeds 2]

For 8 densities of the N = 50 transition phase (L = 22 ... 80), it runs the fixed k = 5, 10,
..., 40 and adaptive_k for each candidate pair of constants, and prints, per candidate, the
mean and the worst shortfall of Xi from the best fixed k at each density (the upper
envelope), and how often it beats every single fixed k on average. The constants in
swarm_abm/params.py were chosen from this table.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np

from swarm_abm import Params, simulate_many

WIDTHS = np.geomspace(22.0, 80.0, 8)
FIXED_K = (5, 10, 15, 20, 25, 30, 35, 40)
THETA_TARGETS = (0.5, 0.6, 0.65, 0.7, 0.8)
K_RATES = (0.01, 0.02, 0.1)


def main() -> None:
    """Run the fitting grid and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--N", type=int, default=50)
    args = parser.parse_args()
    seeds = range(1000, 1000 + args.seeds)
    runs = [(Params(N=args.N, L=float(L), k=k), s) for L in WIDTHS for k in FIXED_K for s in seeds]
    candidates = list(itertools.product(THETA_TARGETS, K_RATES))
    runs += [
        (Params(N=args.N, L=float(L), k=10, strategy="adaptive_k", theta_target=t, k_rate=r), s)
        for L in WIDTHS
        for t, r in candidates
        for s in seeds
    ]
    frame = simulate_many(runs, args.steps)
    mean = frame.groupby(["L", "strategy", "k", "theta_target", "k_rate"], as_index=False)[
        "xi"
    ].mean()
    fixed = mean[mean.strategy == "adaptive"].pivot(index="L", columns="k", values="xi")
    envelope = fixed.max(axis=1)
    print(
        "best fixed k per L:",
        dict(zip(np.round(fixed.index, 1), fixed.idxmax(axis=1), strict=True)),
    )
    print("envelope:", np.round(envelope.values, 3).tolist())
    print("fixed k, mean Xi over the L:", np.round(fixed.mean().values, 3).tolist())
    best_single = fixed.mean().max()
    adaptive = mean[mean.strategy == "adaptive_k"]
    for (t, r), group in adaptive.groupby(["theta_target", "k_rate"]):
        xi = group.set_index("L")["xi"].reindex(fixed.index)
        gap = envelope - xi
        print(
            f"theta_target={t:.2f} k_rate={r:.2f}: mean Xi {xi.mean():.3f} "
            f"(best single k {best_single:.3f}), shortfall mean {gap.mean():+.3f} "
            f"worst {gap.max():+.3f}; per L {np.round(xi.values, 3).tolist()}"
        )


if __name__ == "__main__":
    main()
