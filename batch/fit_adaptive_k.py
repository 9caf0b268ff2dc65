"""Fit adaptive_k's constants (theta_target, k_gain, k_window, k_adapted_for) on the landscape.

    python batch/fit_adaptive_k.py [--store docs/landscape/runs.sqlite]
        [--theta-target 0.5 0.55] [--k-gain 50 70] [--k-window 3000]
        [--k-adapted-for explorers] [--steps 100000] [--seeds 3] [--processes P]

Fits on N = 50 of the k-rho landscape (the default preset), at every other density of its
transition (``swarm_abm.paper.landscape_transition(50)[::2]``: 13 of 25); the other 12 and
N = 20, 30, 40 are kept for testing (the ``landscape`` figure runs adaptive_k at all of
them). Each candidate runs from k = 10 as a sweep's runs (base seed 0, like the figure's) into
the map's store, so the sweep is resumable and the adopted candidate's runs are the figure's.
It prints, per candidate, the mean Xi over the fitting densities, the mean and the worst
shortfall from the ridge (the best of every k the map ran at each density), and the best
single fixed k's mean. Run the map first: ``phase_sweep.py --figure landscape``.
"""

from __future__ import annotations

import argparse
import itertools
import sys
from pathlib import Path

from swarm_abm import Params, landscape, paper, sweep
from swarm_abm.claims import runs_of
from swarm_abm.params import ADAPTIVE_K_FIELDS

N = 50
STORE = Path(__file__).resolve().parent.parent / "docs" / "landscape" / "runs.sqlite"


def fitting_densities() -> list[float]:
    """The densities fitted on: every other of N = 50's transition in the landscape."""
    return paper.landscape_transition(N)[::2]


def main() -> int:
    """Run the candidates and print the table; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--store", type=Path, default=STORE, help=f"The map's store. Default: {STORE}."
    )
    parser.add_argument(
        "--theta-target", type=float, nargs="+", default=[0.5, 0.55], help="Default: 0.5 0.55."
    )
    parser.add_argument(
        "--k-gain", type=float, nargs="+", default=[50.0, 70.0], help="Default: 50 70."
    )
    parser.add_argument("--k-window", type=int, nargs="+", default=[3_000], help="Default: 3000.")
    parser.add_argument(
        "--k-adapted-for", nargs="+", default=["explorers"], help="Default: explorers."
    )
    parser.add_argument(
        "--steps", type=int, default=paper.PAPER_STEPS, help="T of every run. Default: 100000."
    )
    parser.add_argument("--seeds", type=int, default=3, help="Replicates per point. Default: 3.")
    parser.add_argument(
        "--processes", type=int, default=None, help="Worker processes. Default: one per core."
    )
    args = parser.parse_args()
    base = Params.preset(paper.KFAMILY_PRESET)
    store = sweep.Store(args.store)
    rho = fitting_densities()
    fixed = sweep.expand({"N": N, "rho": rho}, base)
    widths = {p.L for p in fixed}
    table = runs_of(store.table(), base)
    table = table[(table["steps"] == args.steps) & (table["N"] == N) & table["L"].isin(widths)]
    maps = table[table["strategy"] == base.strategy]
    if maps["L"].nunique() < len(widths):
        print(f"fit_adaptive_k: the map in {args.store} lacks N = {N} densities", file=sys.stderr)
        return 2
    ridge = landscape.ridge(maps, resamples=1)
    points = []
    candidates = list(
        itertools.product(args.theta_target, args.k_gain, args.k_window, args.k_adapted_for)
    )
    for candidate in candidates:
        rule = dict(zip(ADAPTIVE_K_FIELDS, candidate, strict=True))
        points += sweep.expand(
            {"N": N, "k": 10, "rho": rho}, base.replace(strategy="adaptive_k", **rule)
        )
    runs = sweep.make_runs(points, args.seeds, args.steps)
    frame = sweep.sweep(runs, store, args.processes)
    print(f"N = {N}, T = {args.steps:,}, {args.seeds} seeds, rho = {[round(r, 4) for r in rho]}")
    print(f"ridge k* per density: {ridge['k_star'].tolist()}")
    rows = []
    for candidate in candidates:
        rule = dict(zip(ADAPTIVE_K_FIELDS, candidate, strict=True))
        mine = frame
        for field, value in rule.items():
            mine = mine[mine[field] == value]
        (c,) = landscape.against_ridge(mine, landscape.points(maps), ridge) or (None,)
        if c is None:
            continue
        name = " ".join(f"{f}={v}" for f, v in rule.items())
        rows.append(
            (
                c.xi.mean(),
                f"{name}: mean Xi {c.xi.mean():.3f}, shortfall from the ridge mean "
                f"{c.shortfall.mean():+.3f} worst {c.shortfall.max():+.3f} (rho "
                f"{c.shortfall.idxmax():.4g}), more than 0.02 short at "
                f"{(c.shortfall > 0.02).sum()} of {len(c.shortfall)}",
            )
        )
    if rows and c.fixed is not None:
        print(
            f"ridge mean Xi* {(c.xi + c.shortfall).mean():.3f}; best single fixed k over these "
            f"densities: k = {c.fixed.k}, mean Xi {c.fixed_xi.mean():.3f}"
        )
    for _, line in sorted(rows):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
