"""``python -m swarm_abm``: one run of the model, its metrics printed."""

from __future__ import annotations

import argparse
import dataclasses
import sys

from .params import ENGINES, PRESETS, Params
from .runs import simulate


def main(argv: list[str] | None = None) -> int:
    """Parse the command line, run the model once, print the summary."""
    parser = argparse.ArgumentParser(prog="python -m swarm_abm", description=__doc__)
    defaults = Params()
    for field in dataclasses.fields(Params):
        kind = {"int": int, "int | None": int, "float": float, "str": str}[field.type]
        parser.add_argument(
            f"--{field.name}",
            type=kind,
            default=argparse.SUPPRESS,  # given values change the preset; the rest keep it
            metavar=kind.__name__.upper(),
            help=f"default: {getattr(defaults, field.name)!r} (reference preset)",
        )
    parser.add_argument("--preset", choices=PRESETS, default=PRESETS[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--engine", choices=ENGINES, default="fast")
    args = vars(parser.parse_args(argv))
    preset, steps, seed, engine = (args.pop(key) for key in ("preset", "steps", "seed", "engine"))
    try:
        params = dataclasses.replace(Params.preset(preset), **args)
        if steps < 1:
            raise ValueError(f"steps: got {steps}, expected an integer >= 1")
    except ValueError as error:
        parser.error(str(error))
    result = simulate(params, steps, seed, engine)
    print(f"N={params.N} L={params.L:g} k={params.k} rho={params.rho:.4g} seed={seed} ({engine})")
    for name, value in result.items():
        print(f"  {name:12s} {value:.6g}" if name != "steps" else f"  {name:12s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
