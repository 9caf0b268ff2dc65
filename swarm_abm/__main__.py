"""``python -m swarm_abm``: one run of the model, its metrics printed; or the best k.

One option per parameter (``--N 40 --L 20 --strategy baseline``; ``--help`` lists them,
with their bounds and defaults). ``python -m swarm_abm best-k --N 37 --L 40`` (or ``--rho``
instead of ``--L``) prints the best k the landscape's law predicts for that swarm, in one
line ([`swarm_abm.landscape.best_k`][]); ``--help`` lists the subcommands ([`COMMANDS`][]).
Bad input: one line on stderr, exit status 2; a mistyped subcommand or option is named with
the closest there is ("did you mean best-k?").
"""

from __future__ import annotations

import sys

from .cli import Parser, add_parameters, fail, preset_of
from .landscape import best_k, shipped_law
from .params import ENGINES, PRESETS, Params
from .runs import simulate

PROG = "python -m swarm_abm"
BEST_K = "best-k"
"""The subcommand that prints the best k for a swarm (the first word of the line)."""
COMMANDS = {
    BEST_K: "The best k for N trackers in an L x L arena (or at density rho), from the "
    "k-rho landscape's law, with its 95% interval.",
}
"""Every subcommand and what it does, in one line: the run's ``--help`` lists them."""


def best_k_main(argv: list[str]) -> int:
    """``python -m swarm_abm best-k --N N (--L L | --rho RHO)``: the best k, in one line."""
    prog = f"{PROG} {BEST_K}"
    parser = Parser(
        prog=prog,
        description="The best connectivity k* the k-rho landscape's law predicts for N "
        "trackers in an L x L arena (or at density rho), with its 95% prediction interval.",
    )
    parser.add_argument("--N", type=int, required=True, help="The swarm size (>= 2).")
    where = parser.add_mutually_exclusive_group(required=True)
    where.add_argument("--L", type=float, help="The arena's width (> 0).")
    where.add_argument("--rho", type=float, help="The density N / L^2 (> 0), instead of L.")
    args = parser.parse_args(argv)
    try:
        best = best_k(args.N, args.L, rho=args.rho)
    except ValueError as error:
        fail(prog, str(error))
    fit, provenance = shipped_law()
    where_ = "inside" if best.inside else "outside (extrapolated)"
    print(
        f"N={best.N} rho={best.rho:.4g}: best k = {best.k} (95% interval {best.low}..{best.high})"
        f"; {where_} the range the law was fitted on (N {fit.sizes[0]}..{fit.sizes[-1]}, rho N "
        f"{fit.rho_n[0]:.3g}..{fit.rho_n[1]:.3g}); law {fit.formula()}, model version "
        f"{provenance['model version']}"
    )
    return 0


def main(argv: list[str] | None = None) -> int:
    """Parse the command line, run the model once, print the summary (or ``best-k``)."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == [BEST_K]:
        return best_k_main(argv[1:])
    preset = preset_of(argv)
    parser = Parser(
        prog=PROG,
        commands=COMMANDS,
        description="One run of the model (the options below), its metrics printed; or a command.",
    )
    parser.add_argument(
        "--preset",
        choices=PRESETS,
        default=PRESETS[0],
        help=f"The set of constants the options change. Default: {PRESETS[0]}.",
    )
    parser.add_argument(
        "--steps", type=int, default=20_000, help="Steps T of the run. Default: 20000."
    )
    parser.add_argument(
        "--seed", type=int, default=1, help="Seed of the run's random numbers. Default: 1."
    )
    parser.add_argument(
        "--engine",
        choices=ENGINES,
        default="fast",
        help="fast (compiled) or mesa (agent by agent, the same run). Default: fast.",
    )
    # Given values change the preset; the rest keep it (the help gives its values).
    add_parameters(parser, {int: int, float: float}, base=Params.preset(preset))
    args = vars(parser.parse_args(argv))
    preset, steps, seed, engine = (args.pop(key) for key in ("preset", "steps", "seed", "engine"))
    try:
        params = Params.preset(preset).replace(**args)
        if steps < 1:
            raise ValueError(f"steps: got {steps}, expected an integer >= 1")
        params.check_steps(steps)
    except ValueError as error:
        fail(PROG, str(error))
    result = simulate(params, steps, seed, engine)
    print(f"N={params.N} L={params.L:g} k={params.k} rho={params.rho:.4g} seed={seed} ({engine})")
    for name, value in result.items():
        print(f"  {name:12s} {value:.6g}" if name != "steps" else f"  {name:12s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
