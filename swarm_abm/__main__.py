"""``python -m swarm_abm``: one run of the model, its metrics printed.

One option per parameter (``--N 40 --L 20 --strategy baseline``; ``--help`` lists them,
with their bounds and defaults). Bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import sys

from .cli import Parser, add_parameters, fail, preset_of
from .params import ENGINES, PRESETS, Params
from .runs import simulate

PROG = "python -m swarm_abm"


def main(argv: list[str] | None = None) -> int:
    """Parse the command line, run the model once, print the summary."""
    argv = sys.argv[1:] if argv is None else argv
    preset = preset_of(argv)
    parser = Parser(prog=PROG, description="One run of the model, its metrics printed.")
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
