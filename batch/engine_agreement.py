"""Do the two engines agree over long runs? 20 seeds x 20,000 steps, N = 50, both engines.

    python batch/engine_agreement.py [--seeds 20] [--steps 20000] [--N 50] [--L 25] [--k 15]

Prints each seed's Xi and Theta from both engines, the largest difference, and a two-sample
Kolmogorov-Smirnov test of the two engines' Xi and Theta distributions (scipy.stats.ks_2samp).
The engines share every floating-point operation (swarm_abm.algorithms), so the runs are
expected to be identical, not merely alike.
"""

from __future__ import annotations

import argparse

from scipy.stats import ks_2samp

from swarm_abm import Params, simulate_many


def main() -> None:
    """Run both engines over the same seeds and compare their summaries."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=20, help="Seeds compared. Default: 20.")
    parser.add_argument("--steps", type=int, default=20_000, help="T of every run. Default: 20000.")
    parser.add_argument("--N", type=int, default=50, help="Number of trackers. Default: 50.")
    parser.add_argument("--L", type=float, default=25.0, help="Width of the arena. Default: 25.")
    parser.add_argument("--k", type=int, default=15, help="Connectivity. Default: 15.")
    args = parser.parse_args()
    params = Params(N=args.N, L=args.L, k=args.k)
    runs = [(params, seed) for seed in range(args.seeds)]
    fast = simulate_many(runs, args.steps, engine="fast")
    mesa = simulate_many(runs, args.steps, engine="mesa")
    for seed in range(args.seeds):
        print(
            f"seed {seed:2d}: xi {fast.xi[seed]:.6f} / {mesa.xi[seed]:.6f}, "
            f"theta {fast.theta[seed]:.6f} / {mesa.theta[seed]:.6f} (fast / mesa)"
        )
    for metric in ("xi", "theta", "rho_local"):
        difference = (fast[metric] - mesa[metric]).abs().max()
        test = ks_2samp(fast[metric], mesa[metric])
        print(
            f"{metric}: max |fast - mesa| = {difference:.3g}; KS statistic {test.statistic:.3f}, "
            f"p = {test.pvalue:.3f}"
        )
    print(
        f"wall time per run: fast {fast.wall_time.mean():.2f} s, mesa {mesa.wall_time.mean():.1f} s"
    )


if __name__ == "__main__":
    main()
