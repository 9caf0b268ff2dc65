"""Fit adaptive_k's constants (theta_target, k_gain, k_window, k_adapted_for) on N = 50.

    python batch/fit_adaptive_k.py [--theta-target 0.5 0.55] [--k-gain 50 70]
        [--k-window 1000 3000] [--k-adapted-for explorers all] [--steps 100000] [--seeds 2]
        [--processes P]

At every third of the paper's widths inside the N = 50 transition phase (rho = 0.0083 ...
0.065, 10 widths), it runs the fixed k = 5, 10, ..., 40 and adaptive_k (starting at k = 10)
for each candidate, and prints, per candidate, the mean Xi over those widths, the mean and
the worst shortfall from the best fixed k at each width (the upper envelope), and the best
single fixed k's mean. The constants in swarm_abm/params.py were chosen from such tables
(README, Beyond the paper, has the runs and what each gave).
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
    parser.add_argument(
        "--theta-target", type=float, nargs="+", default=[0.5, 0.55], help="Default: 0.5 0.55."
    )
    parser.add_argument(
        "--k-gain", type=float, nargs="+", default=[50.0, 70.0], help="Default: 50 70."
    )
    parser.add_argument("--k-window", type=int, nargs="+", default=[3_000], help="Default: 3000.")
    parser.add_argument(
        "--k-adapted-for", nargs="+", default=["explorers", "all"], help="Default: explorers all."
    )
    parser.add_argument(
        "--steps", type=int, default=100_000, help="T of every run. Default: 100000."
    )
    parser.add_argument("--seeds", type=int, default=2, help="Replicates per point. Default: 2.")
    parser.add_argument(
        "--processes", type=int, default=None, help="Worker processes. Default: one per core."
    )
    args = parser.parse_args()
    widths = [w for w in PAPER_WIDTHS if TRANSITION[0] <= N / w**2 <= TRANSITION[1]][::3]
    seeds = range(1000, 1000 + args.seeds)
    runs = [(Params(N=N, L=L, k=k), s) for L in widths for k in FIXED_K for s in seeds]
    candidates = itertools.product(
        args.theta_target, args.k_gain, args.k_window, args.k_adapted_for
    )
    for candidate in candidates:
        rule = dict(zip(ADAPTIVE_K_FIELDS, candidate, strict=True))
        adaptive_k = Params(N=N, k=10, strategy="adaptive_k", **rule)
        runs += [(adaptive_k.replace(L=L), s) for L in widths for s in seeds]
    frame = simulate_many(runs, args.steps, processes=args.processes)
    rule_fields = list(ADAPTIVE_K_FIELDS)
    # The rule's fields as text (one of them is), "-" for the fixed-k runs: one key per rule.
    frame[rule_fields] = frame[rule_fields].astype(str)
    frame.loc[frame["strategy"] != "adaptive_k", rule_fields] = "-"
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
    for candidate, group in adaptive.groupby(level=rule_fields):
        xi = group.droplevel(rule_fields).reindex(fixed.index)
        gap = envelope - xi
        name = " ".join(f"{f}={v}" for f, v in zip(rule_fields, candidate, strict=True))
        rows.append(
            (
                xi.mean(),
                f"{name}: mean Xi {xi.mean():.3f}, shortfall mean {gap.mean():+.3f} worst "
                f"{gap.max():+.3f}, more than 0.02 short at {(gap > 0.02).sum()} of {len(gap)}",
            )
        )
    for _, line in sorted(rows):
        print(line)


if __name__ == "__main__":
    main()
