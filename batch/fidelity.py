"""How close a configuration comes to the published family of the k sweeps (docs/fidelity.md).

    python batch/fidelity.py --set memory=0                  # one configuration, the screen
    python batch/fidelity.py --set memory=0 --set c=1,2      # a grid: every combination
    python batch/fidelity.py --set memory=0 --full           # every k of Fig. 7, every width

For each configuration (the preset's parameters with the ``--set`` changes) it runs the
points the authors' files of that family hold, stores them like any sweep (default
``docs/fidelity/runs.sqlite``: started again, it skips what is stored) and prints one row
of docs/fidelity.md's table: the Xi MAD on Fig. 7 for each N (k sweeps at rho = 0.0444,
the catalogue's Fig. 7 files), k* against the published k*, and the Xi MAD over the
transition of each density file of the family (Fig. 3's ``50agents_ne_k5/15/20/35`` and
``1T_k10_verification``).

The screen takes a subset (Fig. 7 for N = 50 and 20 at 11 and 7 values of k, every fourth
width of each density file's transition); ``--full`` takes all of them (Fig. 7 for N = 20,
30, 40, 50 at every k). Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import pandas as pd

from swarm_abm import cli, phases, published, sweep
from swarm_abm.paper import FIGURES
from swarm_abm.params import PARAMETERS, PRESETS, Params

PROG = "fidelity"
K_SWEEP_FIGURE = "fig7"
"""The figure of the k sweeps: its first panel's curves are the runs, its files the series."""
SCREEN_K = {50: (1, 2, 3, 5, 8, 12, 16, 19, 25, 35, 49), 20: (1, 3, 5, 8, 10, 14, 19)}
"""The screen's k of each N (``--full``: every k of the figure)."""
DENSITY_FIGURE = "fig3"
"""The figure of the family's density files (N = 50, k = 5, 15, 20, 35)."""
VERIFICATION = "1T_k10_verification_v15_score.csv"
"""A density file of the family that no figure plots (k = 10)."""


def k_sweep_series() -> dict[int, pd.DataFrame]:
    """The published k sweeps of :data:`K_SWEEP_FIGURE`, by N (as runs)."""
    theirs = published.as_runs(FIGURES[K_SWEEP_FIGURE].published)
    return {int(n): points for n, points in theirs.groupby("N")}


def density_series() -> dict[int, str]:
    """The family's density files (Xi), by k: :data:`DENSITY_FIGURE`'s and the verification."""
    files = [f for f in FIGURES[DENSITY_FIGURE].published if "_score" in f] + [VERIFICATION]
    theirs = published.as_runs(files)
    k_of = dict(zip(theirs["series"], theirs["k"], strict=True))
    return {int(k_of[s]): s for s in map(published.series_of, files)}


def configurations(settings: list[str], base: Params) -> list[dict]:
    """Every combination of ``NAME=V1,V2`` settings, as dicts of changes (validated)."""
    names, lists = [], []
    for setting in settings:
        name, sep, values = setting.partition("=")
        if not sep or not values:
            cli.fail(PROG, f"--set: got {setting!r}, expected NAME=VALUE[,VALUE...]")
        spec = PARAMETERS.get(name)
        if spec is None:
            cli.fail(
                PROG, f"--set: {name!r} is not a parameter; expected one of {', '.join(PARAMETERS)}"
            )
        try:
            lists.append([spec.kind(v) for v in values.split(",")])
        except ValueError:
            cli.fail(PROG, f"--set: got {values!r} for {name}, expected {spec.allowed()}")
        names.append(name)
    combos = [dict(zip(names, combo, strict=True)) for combo in itertools.product(*lists)]
    for changes in combos:
        try:
            base.replace(**changes)
        except ValueError as error:
            cli.fail(PROG, str(error))
    return combos


def transition_widths(series: str, every: int) -> list[float]:
    """Every ``every``-th width where the published Xi of ``series`` is in the transition."""
    data = published.load()
    xi = data[(data["series"] == series) & (data["metric"] == "xi")].sort_values("L")
    inside = xi[phases.in_transition(xi["value"])]
    return [sweep.canonical(float(v)) for v in inside["L"].iloc[::every]]


def points(params: Params, full: bool) -> list[Params]:
    """The configuration's points: the k sweeps' curves and the family's density files."""
    out = []
    panel = FIGURES[K_SWEEP_FIGURE].panels[0]
    for label, curve in panel.curve_points(base=params):
        n = label["N"]
        if full or n in SCREEN_K:
            out += [p for p in curve if full or p.k in SCREEN_K[n]]
    for k, series in density_series().items():
        out += [params.replace(N=50, k=k, L=w) for w in transition_widths(series, 1 if full else 4)]
    return out


def measure(table: pd.DataFrame) -> dict[str, float]:
    """The row of docs/fidelity.md for the runs of one configuration in ``table``."""
    means = table.groupby(["N", "k", "L"], as_index=False)[["xi", "theta"]].mean()
    means["rho"] = means["N"] / means["L"] ** 2
    rho = FIGURES[K_SWEEP_FIGURE].panels[0].fixed["rho"]
    row = {}
    for n, theirs in k_sweep_series().items():
        ours = means[(means["N"] == n) & (means["rho"].sub(rho).abs() < 1e-9)]
        if ours.empty:
            continue
        compared = published.compare_curve(ours, theirs, "k")
        row[f"fig7_N{n}"] = compared["xi_mad"]
        row[f"theta_N{n}"] = compared["theta_mad"]
        row[f"kstar_N{n}"] = published.optimum(ours)[0]
        row[f"pub_kstar_N{n}"] = published.optimum(theirs)[0]
    for k, series in density_series().items():
        ours = means[(means["N"] == 50) & (means["k"] == k)]
        theirs = published.as_runs([f"{series}_score.csv"])
        row[f"density_k{k}"] = published.compare_curve(ours, theirs, "rho")["xi_mad_transition"]
    return row


def main(argv: list[str] | None = None) -> None:
    """Run and measure every configuration asked for; print docs/fidelity.md's rows."""
    parser = cli.Parser(name=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--preset",
        choices=PRESETS,
        default=PRESETS[0],
        help=f"The parameters --set changes. Default: {PRESETS[0]}.",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="NAME=V[,V...]",
        help="A parameter's values, e.g. c=1,2 (several --set: every combination).",
    )
    parser.add_argument("--full", action="store_true", help="Every k of Fig. 7 and every width.")
    parser.add_argument(
        "--steps", type=int, default=100_000, help="T of every run. Default: 100000."
    )
    parser.add_argument("--seeds", type=int, default=2, help="Replicates per point. Default: 2.")
    parser.add_argument(
        "--processes", type=int, default=None, help="Local worker processes. Default: one per core."
    )
    parser.add_argument(
        "--store",
        type=Path,
        default=Path("docs/fidelity/runs.sqlite"),
        help="The results store. Default: docs/fidelity/runs.sqlite.",
    )
    args = parser.parse_args(argv)
    if args.steps < 1 or args.seeds < 1:
        cli.fail(PROG, "--steps and --seeds: expected integers >= 1")
    base = Params.preset(args.preset)
    configs = configurations(args.set, base)
    try:
        store = sweep.Store(args.store)
    except OSError as error:
        cli.fail(PROG, str(error))
    ns = sorted(k_sweep_series())
    densities = density_series()
    header = ["changes", *[f"Fig. 7 N={n}" for n in ns], "k* (ours/published)"]
    header += [s.removesuffix("_v15") for s in densities.values()]
    rows = []
    for changes in configs:
        params = base.replace(**changes)
        runs = sweep.make_runs(points(params, args.full), args.seeds, args.steps)
        table = sweep.sweep(runs, store, processes=args.processes, say=None)
        row = measure(table)
        label = ", ".join(f"{k}={v}" for k, v in changes.items()) or "(preset)"
        figs = [f"{row[f'fig7_N{n}']:.3f}" if f"fig7_N{n}" in row else "" for n in ns]
        stars = " ".join(
            f"{row[f'kstar_N{n}']}/{row[f'pub_kstar_N{n}']}" for n in ns if f"kstar_N{n}" in row
        )
        dens = [f"{row[f'density_k{k}']:.3f}" for k in densities]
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
