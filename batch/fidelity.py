"""How close a configuration comes to the published family of the k sweeps (docs/fidelity.md).

    python batch/fidelity.py --set memory=0                  # one configuration, the screen
    python batch/fidelity.py --set memory=0 --set c=1,2      # a grid: every combination
    python batch/fidelity.py --set memory=0 --full           # every k of Fig. 7, every width

For each configuration (the preset's parameters with the ``--set`` changes) it runs the
points the authors' files of that family hold, stores them like any sweep (default
``docs/fidelity/runs.sqlite``: started again, it skips what is stored) and prints one row
of docs/fidelity.md's table: the Xi MAD on Fig. 7 for each N (k sweeps at rho = 0.0444,
``sweep = k`` files), k* against the published k*, and the Xi MAD over the transition of each
density file of the family (``50agents_ne_k5/15/20/35`` and ``1T_k10_verification``).

The screen takes a subset (Fig. 7 for N = 50 and 20 at 11 and 7 values of k, every fourth
width of each density file's transition); ``--full`` takes all of them (Fig. 7 for N = 20,
30, 40, 50 at every k). Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
from pathlib import Path

import pandas as pd

from swarm_abm import phases, published, sweep
from swarm_abm.params import PRESETS, Params

K_SWEEP_FILES = {
    20: "20agents_ne21r2",
    30: "30agents_ne26",
    40: "40agents_ne30",
    50: "50agents_ne33r5",
}
"""The Fig. 7 / Fig. 6 series (``sweep = k``) by N, all at the paper's rho = 0.0444."""
K_SWEEP_RHO = 0.0444
SCREEN_K = {50: (1, 2, 3, 5, 8, 12, 16, 19, 25, 35, 49), 20: (1, 3, 5, 8, 10, 14, 19)}
DENSITY_FILES = {
    5: "50agents_ne_k5_v15",
    15: "50agents_ne_k15_v15",
    20: "50agents_ne_k20_v15",
    35: "50agents_ne_k35_v15",
    10: "1T_k10_verification_v15",
}
"""The density series of the k sweeps' family (N = 50) by k: they agree with the k sweeps at
rho = 0.0444 (issue 15)."""


def fail(message: str) -> None:
    """Print ``fidelity: error: MESSAGE`` on stderr and exit with status 2."""
    print(f"fidelity: error: {message}", file=sys.stderr)
    raise SystemExit(2)


class Parser(argparse.ArgumentParser):
    """Errors as one line on stderr, exit status 2."""

    def error(self, message: str) -> None:  # noqa: D102
        fail(message)


def configurations(settings: list[str], base: Params) -> list[dict]:
    """Every combination of ``NAME=V1,V2`` settings, as dicts of changes (validated)."""
    names, lists = [], []
    for setting in settings:
        name, sep, values = setting.partition("=")
        if not sep or not values:
            fail(f"--set: got {setting!r}, expected NAME=VALUE[,VALUE...]")
        if not hasattr(base, name):
            fail(f"--set: {name!r} is not a parameter")
        kind = type(getattr(base, name))
        try:
            lists.append([kind(float(v)) if kind is int else kind(v) for v in values.split(",")])
        except ValueError:
            fail(f"--set: got {values!r} for {name}, expected {kind.__name__}s")
        names.append(name)
    combos = [dict(zip(names, combo, strict=True)) for combo in itertools.product(*lists)]
    for changes in combos:
        try:
            base.replace(**changes)
        except ValueError as error:
            fail(str(error))
    return combos


def transition_widths(series: str, every: int) -> list[float]:
    """Every ``every``-th width where the published Xi of ``series`` is in the transition."""
    data = published.load()
    xi = data[(data["series"] == series) & (data["metric"] == "xi")].sort_values("L")
    inside = xi[(xi["value"] >= phases.XI_LOW) & (xi["value"] < phases.XI_HIGH)]
    return [sweep.canonical(float(v)) for v in inside["L"].iloc[::every]]


def k_sweep_width(n: int) -> float:
    """The width of Fig. 7's sweep of N trackers (as ``phase_sweep.py grid --rho`` gives it)."""
    return sweep.canonical(math.sqrt(n / K_SWEEP_RHO))


def points(params: Params, full: bool) -> list[Params]:
    """The configuration's points: Fig. 7's k sweeps and the family's density files."""
    out = []
    for n in K_SWEEP_FILES:
        if not full and n not in SCREEN_K:
            continue
        ks = range(1, n) if full else SCREEN_K[n]
        out += [params.replace(N=n, k=k, L=k_sweep_width(n)) for k in ks]
    for k, series in DENSITY_FILES.items():
        out += [params.replace(N=50, k=k, L=w) for w in transition_widths(series, 1 if full else 4)]
    return out


def measure(table: pd.DataFrame) -> dict[str, float]:
    """The row of docs/fidelity.md for the runs of one configuration in ``table``."""
    means = table.groupby(["N", "k", "L"], as_index=False)[["xi", "theta"]].mean()
    means["rho"] = means["N"] / means["L"] ** 2
    row = {}
    for n, series in K_SWEEP_FILES.items():
        ours = means[(means["N"] == n) & (means["L"] == k_sweep_width(n))]
        if ours.empty:
            continue
        theirs = published.as_runs([f"{series}_v15_score.csv", f"{series}_v15_engagement.csv"])
        compared = published.compare_curve(ours, theirs, "k")
        row[f"fig7_N{n}"] = compared["xi_mad"]
        row[f"theta_N{n}"] = compared["theta_mad"]
        row[f"kstar_N{n}"] = published.optimum(ours)[0]
        row[f"pub_kstar_N{n}"] = published.optimum(theirs)[0]
    for k, series in DENSITY_FILES.items():
        ours = means[(means["N"] == 50) & (means["k"] == k)]
        theirs = published.as_runs([f"{series}_score.csv"])
        row[f"density_k{k}"] = published.compare_curve(ours, theirs, "rho")["xi_mad_transition"]
    return row


def main(argv: list[str] | None = None) -> None:
    """Run and measure every configuration asked for; print docs/fidelity.md's rows."""
    parser = Parser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--preset", choices=PRESETS, default=PRESETS[0])
    parser.add_argument("--set", action="append", default=[], metavar="NAME=V[,V...]")
    parser.add_argument("--full", action="store_true", help="every k and every width")
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--processes", type=int, default=None)
    parser.add_argument("--store", type=Path, default=Path("docs/fidelity/runs.sqlite"))
    args = parser.parse_args(argv)
    if args.steps < 1 or args.seeds < 1:
        fail("--steps and --seeds: expected integers >= 1")
    base = Params.preset(args.preset)
    try:
        store = sweep.Store(args.store)
    except OSError as error:
        fail(str(error))
    header = ["changes", *[f"Fig. 7 N={n}" for n in K_SWEEP_FILES], "k* (ours/published)"]
    header += [f"{s.removesuffix('_v15')}" for s in DENSITY_FILES.values()]
    rows = []
    for changes in configurations(args.set, base):
        params = base.replace(**changes)
        runs = sweep.make_runs(points(params, args.full), args.seeds, args.steps)
        table = sweep.sweep(runs, store, processes=args.processes, say=None)
        row = measure(table)
        label = ", ".join(f"{k}={v}" for k, v in changes.items()) or "(preset)"
        figs = [f"{row[f'fig7_N{n}']:.3f}" if f"fig7_N{n}" in row else "" for n in K_SWEEP_FILES]
        stars = " ".join(
            f"{row[f'kstar_N{n}']}/{row[f'pub_kstar_N{n}']}"
            for n in K_SWEEP_FILES
            if f"kstar_N{n}" in row
        )
        dens = [f"{row[f'density_k{k}']:.3f}" for k in DENSITY_FILES]
        rows.append([label, *figs, stars, *dens])
        print("| " + " | ".join(rows[-1]) + " |", flush=True)
    print()
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for r in rows:
        print("| " + " | ".join(r) + " |")
    scope = "every k of Fig. 7, every transition width" if args.full else "the screen"
    print(f"\n({scope}; T = {args.steps:,}, {args.seeds} seeds; preset {args.preset})")


if __name__ == "__main__":
    main()
