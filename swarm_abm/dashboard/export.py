"""What the page offers to download: the run's table as CSV, two of its panels as SVG.

The table is what the live plots keep (the step and the running Xi, Theta and rho_L, as
NetLogo's "export plot" writes a plot's points), in plain CSV columns named as the model's
DataCollector names them, under a header of ``#`` lines that say which run it is: the seed,
the engine and every parameter, as ``key=value`` with the value in JSON
([`run_csv`][]; [`read_header`][] reads them back). One file, not a file and a sidecar:
the run's identity cannot be parted from its rows, and ``pandas.read_csv(path,
comment="#")`` reads the rows as they are. The panels are the page's own SVG made into
documents that open on their own ([`standalone_svg`][]).
"""

from __future__ import annotations

import dataclasses
import html
import json
import re
from collections.abc import Sequence
from typing import Any

from swarm_abm import Params
from swarm_abm.params import MODEL_VERSION


@dataclasses.dataclass(frozen=True)
class Drop:
    """A density drop made on the page, after ``step`` steps of the run.

    Args:
        step: the steps run before it (the drop comes before the next one).
        lost: trackers that left ("Lose half the swarm"); None for a widening.
        factor: how many times wider the arena became ("Widen the arena"); None for a loss.
    """

    step: int
    lost: int | None = None
    factor: float | None = None

    def changes(self, params: Params) -> dict[str, Any]:
        """The Params fields that make a run of ``params`` drop so, after the same step.

        ``params`` is the swarm before the drop (a run has one drop at most).
        """
        if self.factor is not None:
            return {"expand_step": self.step, "expand_factor": self.factor}
        # Params rounds failure_fraction * N half up: lost / N gives back exactly lost
        return {"failure_step": self.step, "failure_fraction": self.lost / params.N}

    def json(self) -> dict[str, Any]:
        """Its fields but those it has not (a loss has no factor, a widening no loss)."""
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}


def replay(params: Params, drops: Sequence[Drop], last: int) -> tuple[Params, int | None]:
    """The Params that ``simulate`` reproduces a run's rows with, and its last such step.

    A run of ``params`` whose rows end at step ``last``, with ``drops`` made on the page
    (in order). Its first drop before ``last`` becomes the Params' failure or widening; a
    row at a step up to that drop's is a run without it. ``simulate`` makes one drop at
    most, so a second one before ``last`` ends what it reproduces.

    Returns:
        The Params, and the step after which rows are not reproduced (None: every row is).
    """
    before = [drop for drop in drops if drop.step < last]
    if not before:
        return params, None
    until = before[1].step if len(before) > 1 else None
    return params.replace(**before[0].changes(params)), until


def run_csv(
    params: Params,
    seed: int,
    engine: str,
    columns: Sequence[str],
    rows: Sequence[Sequence[float]],
    drops: Sequence[Drop] = (),
) -> str:
    """A run's rows as CSV, under a header of ``#`` lines that identify the run.

    Args:
        params: the parameters the run was started with (``SwarmModel.run_params``).
        seed: its seed.
        engine: its engine.
        columns: the names of the columns, ``step`` first.
        rows: one row per step kept, in order, a value per column.
        drops: the density drops made on the page, in order.

    Returns:
        The text: ``# key=value`` lines (model_version, seed, engine, params, drops; each
        value JSON), a line saying how ``swarm_abm.simulate`` reproduces the rows, then the
        columns and the rows (NaN as ``nan``).
    """
    last = int(rows[-1][0]) if rows else 0
    replayed, until = replay(params, drops, last)
    how = (
        "# swarm_abm.simulate(swarm_abm.Params(**params), step, seed, engine) gives a row's "
        + ", ".join(columns[1:])
    )
    if replayed != params:
        field = "expand_step" if replayed.expand_step is not None else "failure_step"
        step = getattr(replayed, field)
        how += f" (a row at a step up to {step}: the same run without {field})"
    if until is not None:
        how += f"; not a row after step {until}, past a second density drop"
    header = {
        "model_version": MODEL_VERSION,
        "seed": seed,
        "engine": engine,
        "params": dataclasses.asdict(replayed),
        "drops": [drop.json() for drop in drops],
    }
    lines = [
        "# swarm_abm: a dashboard run, the running metrics at the steps its plots kept",
        '# read it with pandas.read_csv(path, comment="#"); in each key=value line, JSON',
        *(f"# {key}={json.dumps(value)}" for key, value in header.items()),
        how,
        ",".join(columns),
        *(",".join([str(int(row[0])), *(repr(float(v)) for v in row[1:])]) for row in rows),
    ]
    return "\n".join(lines) + "\n"


_KEY = re.compile(r"# ([A-Za-z_]\w*)=(.*)")


def read_header(text: str) -> dict[str, Any]:
    """The ``# key=value`` lines of a CSV of [`run_csv`][], each value read from its JSON.

    ``Params(**header["params"])`` and ``header["seed"]`` then run it again.
    """
    found = (_KEY.fullmatch(line) for line in text.splitlines() if line.startswith("#"))
    return {match[1]: json.loads(match[2]) for match in found if match}


_SVG_NS = "http://www.w3.org/2000/svg"


def standalone_svg(svg: str, *overlays: str, title: str = "") -> str:
    """One of the page's SVG panels as a document of its own, its overlays drawn into it.

    The page's panels have the SVG namespace and their fonts and colours as attributes
    (no style sheet), and each overlay (the live dot) shares its panel's viewBox: its shapes
    are put inside the panel's root, and the root's width and height become the viewBox's,
    so the file opens at the size the page draws it.

    Args:
        svg: the panel (an ``<svg>`` element with a ``viewBox``).
        *overlays: SVG elements of the same viewBox, drawn over it in order ("" is none).
        title: the document's ``<title>`` (the panel's caption).
    """
    end = svg.index(">")
    root, body = svg[:end], svg[end + 1 : svg.rindex("</svg>")]
    width, height = re.search(r'viewBox="[^"]*?(\S+) (\S+)"', root).groups()
    root = re.sub(r' width="[^"]*"| style="[^"]*"', "", root)
    if "xmlns=" not in root:
        root += f' xmlns="{_SVG_NS}"'
    shapes = "".join(o[o.index(">") + 1 : o.rindex("</svg>")] for o in overlays if o)
    named = f"<title>{html.escape(title)}</title>" if title else ""
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'{root} width="{width}" height="{height}">{named}{body}{shapes}</svg>\n'
    )
