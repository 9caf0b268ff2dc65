"""Phase diagrams of the swarm: the paper's figures, or any grid of runs.

    python batch/phase_sweep.py                  # every figure at the paper's scale
    python batch/phase_sweep.py --quick --figure fig4 --compare published
    python batch/phase_sweep.py grid --N 20 50 --k 10 15 --L 10 20 40 --seeds 3 --out runs/grid.csv

What a command writes goes under ``runs/`` of the folder it is started in (git ignores
it) unless ``--out`` says otherwise: ``runs/phase_diagrams/`` for the figures,
``runs/runs.csv`` for a grid. Finished runs go to an SQLite store (``OUT/runs.sqlite``, or
beside the grid's CSV); started again with the same command, a sweep skips them.
``--scheduler ADDRESS`` runs on a Dask cluster. Bad input: one line on stderr, exit status
2. See docs/sweeps.md.
"""

from __future__ import annotations

import argparse
import datetime
import math
import sys
from pathlib import Path
from typing import NoReturn

from swarm_abm import cli, paper, sweep
from swarm_abm.params import ENGINES, MODEL_VERSION, PRESETS, Params, describe

DEFAULT_FIGURES_OUT = Path("runs") / "phase_diagrams"
"""Where the figures, the report and their store go without ``--out`` (git ignores runs/)."""
DEFAULT_GRID_OUT = Path("runs") / "runs.csv"
"""Where a grid's CSV (and its store, beside it) goes without ``--out``."""


def Parser(**options) -> argparse.ArgumentParser:
    """An ArgumentParser whose errors are one line on stderr, exit status 2."""
    return cli.Parser(name="phase_sweep", **options)


def fail(message: str) -> NoReturn:
    """Print ``phase_sweep: error: MESSAGE`` on stderr and exit with status 2."""
    cli.fail("phase_sweep", message)


def integers(text: str) -> list[int]:
    """``5`` or an inclusive range ``1..49``."""
    low, sep, high = text.partition("..")
    try:
        values = list(range(int(low), int(high) + 1)) if sep else [int(text)]
    except ValueError:
        raise argparse.ArgumentTypeError(f"got {text!r}, expected an integer or A..B") from None
    if not values:
        raise argparse.ArgumentTypeError(f"got {text!r}: an empty range (A..B needs A <= B)")
    return values


def numbers(text: str) -> list[float]:
    """``10`` or ``A:B:COUNT``, COUNT values log-spaced from A to B (0 < A <= B)."""
    parts = text.split(":")
    try:
        values = [float(p) for p in parts]
    except ValueError:
        raise argparse.ArgumentTypeError(f"got {text!r}, expected a number or A:B:COUNT") from None
    if not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"got {text!r}, expected finite numbers")
    if len(values) == 1:
        return values
    if len(values) != 3 or values[2] != int(values[2]) or values[2] < 1:
        raise argparse.ArgumentTypeError(f"got {text!r}, expected A:B:COUNT with COUNT >= 1")
    low, high, count = values[0], values[1], int(values[2])
    if not 0 < low <= high or (count == 1 and low != high):
        raise argparse.ArgumentTypeError(f"got {text!r}: an empty or reversed range")
    return [sweep.canonical(low * (high / low) ** (i / max(count - 1, 1))) for i in range(count)]


def positive(text: str) -> int:
    """An integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"got {text!r}, expected an integer >= 1") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"got {text!r}, expected an integer >= 1")
    return value


def common(parser: argparse.ArgumentParser, grid: bool) -> None:
    """Options of both commands (``grid``: of the grid command)."""
    scale = "Default: 3." if grid else f"Default: {paper.FULL['seeds']}, or 1 with --quick."
    steps = f"{paper.PAPER_STEPS}" + ("." if grid else f", or {paper.QUICK['steps']} with --quick.")
    parser.add_argument(
        "--engine", choices=ENGINES, default="fast", help="The engine of every run. Default: fast."
    )
    parser.add_argument(
        "--preset",
        choices=PRESETS,
        help="The parameters the grid does not set. Default: kfamily."
        if grid
        else "The parameters the figures do not set. Default: each figure's own (the family "
        "of the files it plots).",
    )
    parser.add_argument("--seeds", type=positive, help=f"Replicates per point. {scale}")
    parser.add_argument("--steps", type=positive, help=f"T of every run. Default: {steps}")
    parser.add_argument(
        "--base-seed", type=int, default=0, help="The sweep's base seed. Default: 0."
    )
    parser.add_argument(
        "--processes", type=positive, help="Local worker processes. Default: one per core."
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="Run on the Dask scheduler at this address (tcp://HOST:8786) instead.",
    )
    parser.add_argument(
        "--connect-timeout",
        type=float,
        default=10.0,
        metavar="SECONDS",
        help="How long to wait for the scheduler. Default: 10.",
    )
    parser.add_argument("--no-progress", action="store_true", help="Show no progress bar.")


def parse(argv: list[str]) -> argparse.Namespace:
    """The command line: ``grid ...`` or the figure options."""
    if argv[:1] == ["grid"]:
        parser = cli.Parser(
            name="phase_sweep",
            prog="phase_sweep.py grid",
            description="Run a cartesian grid of runs.",
        )
        common(parser, grid=True)
        width = parser.add_mutually_exclusive_group()
        width.add_argument(
            "--rho",
            type=numbers,
            nargs="+",
            help="Densities instead of widths: L = sqrt(N / rho). E.g. 0.01 0.1, or "
            "0.001:1:25 for 25 densities log-spaced from 0.001 to 1.",
        )
        # One option per parameter (Params' own description), each taking a list of values.
        cli.add_parameters(
            parser,
            {int: integers, float: numbers},
            nargs="+",
            groups={"L": width},
            helps={
                "N": "e.g. 20 50 or 20..50",
                "k": "e.g. 10 15 or 1..49",
                "L": "e.g. 10 20, or 4:400:25 for 25 widths log-spaced from 4 to 400",
            },
            base=Params.preset(cli.preset_of(argv[1:])),
        )
        parser.add_argument(
            "--out",
            type=Path,
            default=DEFAULT_GRID_OUT,
            help=f"The CSV of the runs, one row each. Default: {DEFAULT_GRID_OUT}.",
        )
        parser.add_argument(
            "--store",
            type=Path,
            help="The results store. Default: OUT with the suffix .sqlite.",
        )
        args = parser.parse_args(argv[1:])
        args.command = "grid"
    else:
        parser = cli.Parser(
            name="phase_sweep",
            prog="phase_sweep.py",
            description=__doc__.split("\n")[0],
            commands={"grid": "Any other grid of runs: every combination of the values given."},
        )
        common(parser, grid=False)
        parser.add_argument(
            "--figure",
            action="extend",
            nargs="+",
            choices=list(paper.FIGURES),
            metavar="NAME",
            help=f"The figures to draw: {', '.join(paper.FIGURES)}. Default: all of them but "
            "landscape and drops (run them by name).",
        )
        parser.add_argument(
            "--quick",
            action="store_true",
            help=f"A reduced sweep: T = {paper.QUICK['steps']}, {paper.QUICK['seeds']} seed, "
            f"{paper.QUICK['widths']} densities per curve, {paper.QUICK['k_values']} k per curve.",
        )
        parser.add_argument(
            "--compare",
            metavar="FILE",
            help="Also compare every figure's curves with these: published (the authors' "
            "N = 50 curves, shipped), or a tidy CSV with the columns N, k, strategy, rho, "
            "metric, value.",
        )
        parser.add_argument(
            "--out",
            type=Path,
            default=DEFAULT_FIGURES_OUT,
            help="The folder of the figures, the report and the store. "
            f"Default: {DEFAULT_FIGURES_OUT}.",
        )
        parser.add_argument(
            "--draw-only",
            action="store_true",
            help="Run nothing: draw the figures and the report from the runs already stored "
            "(of a sweep stopped part-way; started again without this, it resumes). A store "
            "that does not exist, or a figure with none of its runs (or of those it reads in "
            "windows) stored, is an error.",
        )
        parser.add_argument(
            "--ship-law",
            action="store_true",
            help="With --figure landscape: also copy the adopted law, the map with its "
            "errors and its ridge (OUT/landscape_law.json, OUT/landscape.csv, "
            "OUT/landscape_ridge.csv) into the package "
            "(swarm_abm/data), where best_k, the drops and the dashboard read them.",
        )
        args = parser.parse_args(argv)
        args.command = "figures"
    return args


def plan(args: argparse.Namespace) -> list[sweep.Run]:
    """The runs the command asks for."""
    base = base_of(args)
    if args.command == "figures":
        return paper.figure_runs(
            args.figure or list(paper.DEFAULT_FIGURES),
            args.quick,
            args.seeds,
            args.steps,
            args.engine,
            args.base_seed,
            base,
        )
    grid = {}
    for name in ("rho", *(spec.name for spec in describe())):
        values = getattr(args, name, None)
        if values:
            # Ranges and single values mix (--k 1..5 3): keep each value once, in order.
            flat = [v for group in values for v in (group if isinstance(group, list) else [group])]
            grid[name] = list(dict.fromkeys(flat))
    points = sweep.expand(grid, base or Params(), skip_invalid_k=False)
    return sweep.make_runs(
        points, args.seeds or 3, args.steps or paper.PAPER_STEPS, args.engine, args.base_seed
    )


def base_of(args: argparse.Namespace) -> Params | None:
    """The preset asked for on the command line, or None: each figure's own."""
    return Params.preset(args.preset) if args.preset else None


def densities_per_curve(names: list[str], args: argparse.Namespace) -> str:
    """The densities along the density curves of these figures (as planned), e.g. "125 or 16".

    A map of the k-rho landscape counts its densities per N (its panels along k have one
    set of curves per density), not those of the adapting strategies run on part of them.
    """
    maps = [
        panel
        for name in names
        for panel in paper.FIGURES[name].panels
        if "landscape" in panel.marks and panel.x == "k"
    ]
    if maps:
        counts = {
            len(
                {
                    p.L
                    for _, points in panel.curve_points(args.quick, base_of(args), args.steps)
                    for p in points
                }
            )
            for panel in maps
        }
    else:
        counts = {
            max(len(points) for _, points in curves)
            for name in names
            for panel in paper.FIGURES[name].panels
            if panel.x in ("rho", "rho_after")
            and (curves := panel.curve_points(args.quick, base_of(args), args.steps))
        }
    return " or ".join(str(n) for n in sorted(counts, reverse=True)) or "-"


def nothing_to_draw(args: argparse.Namespace, store_path: Path) -> None:
    """Fail (one line, exit 2, nothing written) unless every figure asked has a run stored.

    ``--draw-only`` on a mistyped folder, or on a store of another scale (``--quick`` left
    out), would otherwise draw blank figures over the ones there. A figure with runs read
    in windows (the drops' recovery) needs one of those stored too: drawing runs nothing.
    """
    if not store_path.is_file():
        fail(f"--draw-only: no store at {store_path}, so nothing to draw")
    names = list(dict.fromkeys(args.figure or paper.DEFAULT_FIGURES))
    store = sweep.Store(store_path)
    try:
        stored = store.keys()
    finally:
        store.close()
    planned = {name: plan(argparse.Namespace(**{**vars(args), "figure": [name]})) for name in names}
    empty = [name for name in names if not any(run.key in stored for run in planned[name])]
    scale = "quick" if args.quick else "full"
    if empty:
        fail(
            f"--draw-only: {store_path} holds none of the runs of {', '.join(empty)} at the "
            f"{scale} scale and settings asked, so nothing to draw"
        )
    unread = [
        name
        for name, runs in planned.items()
        if (windowed := [run for run in runs if run.windows])
        and not any(run.key in stored for run in windowed)
    ]
    if unread:
        fail(
            f"--draw-only: {store_path} holds none of the runs of {', '.join(unread)} read in "
            f"windows (its recovery) at the {scale} scale, so it cannot be drawn; the same "
            "command without --draw-only runs them"
        )


def main(argv: list[str]) -> int:
    """Run the command; returns the exit status."""
    args = parse(argv)
    try:
        runs = plan(args)
        compared = None
        if args.command == "figures" and args.compare:
            from swarm_abm import analysis

            compared = analysis.load_compared(args.compare)
    except ValueError as error:
        fail(str(error))
    if args.command == "grid":
        if args.out.is_dir():
            fail(f"--out: {args.out} is a folder, expected a CSV file name")
        store_path = args.store or args.out.with_suffix(".sqlite")
    else:
        store_path = args.out / "runs.sqlite"
        if args.draw_only:
            nothing_to_draw(args, store_path)
    try:
        # The scheduler first: a command that cannot reach it leaves no store behind.
        client = sweep.connect(args.scheduler, args.connect_timeout) if args.scheduler else None
    except OSError as error:
        fail(str(error))
    try:
        store = sweep.Store(store_path)
    except OSError as error:
        if client is not None:
            client.close()
        fail(str(error))
    try:
        if getattr(args, "draw_only", False):
            table = store.table(run.key for run in runs)
        else:
            table = sweep.sweep(runs, store, args.processes, client, not args.no_progress)
    except KeyboardInterrupt:
        print("phase_sweep: interrupted; finished runs are stored", file=sys.stderr)
        return 130
    finally:
        if client is not None:
            client.close()
    if args.command == "grid":
        # In the grid's order (the store's is by key); floats to 12 digits, as canonical()
        # rounds the grid's values: the digits below are the sums' rounding, not the model.
        order = {run.key: i for i, run in enumerate(runs)}
        table = table.sort_values("key", key=lambda keys: keys.map(order), ignore_index=True)
        table = table.drop(columns=["key", sweep.WINDOWS_COLUMN])
        table.to_csv(args.out, index=False, float_format="%.12g")
        print(f"wrote {args.out} ({len(table)} rows)")
        return 0
    from swarm_abm import analysis, claims, figures, report

    names = args.figure or list(paper.DEFAULT_FIGURES)
    results = {
        name: analysis.analyse(name, table, compared, args.quick, base_of(args), args.steps)
        for name in dict.fromkeys(names)
    }
    for result in results.values():
        figures.draw(result, args.out)
        report.write_tables(result, args.out)
    scale = paper.QUICK if args.quick else paper.FULL
    stats = table.attrs.get("stats")
    settings = {
        "command": "python batch/phase_sweep.py " + " ".join(argv),
        "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        "model version": MODEL_VERSION,
        "T (steps)": args.steps or scale["steps"],
        "replicates per point": args.seeds or scale["seeds"],
        (
            "densities per N"
            if all(paper.FIGURES[n].panels[0].marks == ("landscape",) for n in names)
            else "densities per curve"
        ): densities_per_curve(names, args),
        "engine": args.engine,
        "preset": args.preset or "each figure's own (named in its section)",
        "base seed": args.base_seed,
        "runs": len(runs),
    }
    if stats is not None:
        settings["wall time"] = (
            f"{stats['seconds'] / 60:.1f} min for the {stats['ran']} runs run by this command "
            f"({stats['done_before']} were already stored)"
        )
    if len(table) < len(runs):
        settings["runs"] = (
            f"{len(runs)}, of which {len(table)} are stored and drawn here: the sweep was "
            "stopped part-way (the same command without --draw-only resumes it)"
        )
    # The report speaks of the figures run: the claims and series of the others are left out.
    checked = claims.check_all(table, base_of(args), figures=names, results=results)
    comparisons = claims.curve_comparisons(table, figures=names)
    written = report.write(args.out, results, settings, args.compare, checked, comparisons)
    if args.ship_law:
        from swarm_abm import landscape

        try:
            if "landscape" not in results:
                raise FileNotFoundError("it needs --figure landscape with its runs")
            shipped = landscape.ship(args.out)
        except FileNotFoundError as error:
            fail(f"--ship-law: no law and map were drawn: {error}")
        print(f"wrote {', '.join(map(str, shipped))}")
    figures_written = f"{len(results)} figure{'s' if len(results) != 1 else ''}"
    print(f"wrote {figures_written} (PNG, SVG, CSV) and {written}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
