"""Fit adaptive_k's three constants (theta_target, k_gain, k_window) on N = 50, in the transition.

    python batch/fit_adaptive_k.py [--theta-target 0.5 0.55] [--k-gain 25 50]
        [--k-window 1000 3000] [--steps 100000] [--seeds 2] [--processes P]

At every third of the paper's widths inside the N = 50 transition phase (rho = 0.0083 ...
0.065, 10 widths), it runs the fixed k = 5, 10, ..., 40 and adaptive_k (starting at k = 10)
for each candidate triple, and prints, per candidate, the mean Xi over those widths, the
mean and the worst shortfall from the best fixed k at each width (the upper envelope), and
the best single fixed k's mean. The constants in swarm_abm/params.py were chosen from this
table: the highest mean Xi (README, Beyond the paper, has the table of the run).
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np

from swarm_abm import Params, simulate_many
from swarm_abm.paper import FIXED_K, PAPER_WIDTHS
from swarm_abm.params import ADAPTIVE_K_FIELDS

N = 50
TRANSITION = (0.0083, 0.065)
"""The N = 50 transition phase of the fixed-k envelope (Xi from 0.1 to 0.95) at full scale."""


def main() -> None:
    """Run the fitting grid and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--theta-target", type=float, nargs="+", default=[0.5, 0.55])
    parser.add_argument("--k-gain", type=float, nargs="+", default=[25.0, 50.0])
    parser.add_argument("--k-window", type=int, nargs="+", default=[1_000, 3_000])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--processes", type=int, default=None)
    args = parser.parse_args()
    widths = [w for w in PAPER_WIDTHS if TRANSITION[0] <= N / w**2 <= TRANSITION[1]][::3]
    seeds = range(1000, 1000 + args.seeds)
    runs = [(Params(N=N, L=L, k=k), s) for L in widths for k in FIXED_K for s in seeds]
    candidates = list(itertools.product(args.theta_target, args.k_gain, args.k_window))
    for theta, gain, window in candidates:
        rule = {"theta_target": theta, "k_gain": gain, "k_window": window}
        adaptive_k = Params(N=N, k=10, strategy="adaptive_k", **rule)
        runs += [(adaptive_k.replace(L=L), s) for L in widths for s in seeds]
    frame = simulate_many(runs, args.steps, processes=args.processes)
    rule_fields = list(ADAPTIVE_K_FIELDS)
    frame.loc[frame["strategy"] != "adaptive_k", rule_fields] = -1
    mean = frame.groupby(["L", "strategy", "k", *rule_fields]).xi.mean()
    fixed = mean.xs("adaptive", level="strategy").droplevel(rule_fields).unstack("k")
    envelope = fixed.max(axis=1)
    rho = np.round(N / fixed.index**2, 4).tolist()
    print(f"N = {N}, T = {args.steps:,}, {args.seeds} seeds, rho = {rho}")
    print("best fixed k per width:", fixed.idxmax(axis=1).tolist())
    print("fixed k, mean Xi over the widths:", fixed.mean().round(3).to_dict())
    print(f"best single k: {fixed.mean().max():.3f}")
    adaptive = mean.xs("adaptive_k", level="strategy").droplevel("k")
    rows = []
    for (theta, gain, window), group in adaptive.groupby(level=rule_fields):
        xi = group.droplevel(rule_fields).reindex(fixed.index)
        gap = envelope - xi
        rows.append(
            (
                xi.mean(),
                f"theta_target={theta:.2f} k_gain={gain:g} k_window={window:g}: mean Xi "
                f"{xi.mean():.3f}, shortfall mean {gap.mean():+.3f} worst {gap.max():+.3f}",
            )
        )
    for _, line in sorted(rows):
        print(line)


if __name__ == "__main__":
    main()
