"""The tables of docs/odd.md (the model's ODD description), written from the code.

    .venv/bin/python scripts/odd.py           # rewrite them in docs/odd.md
    .venv/bin/python scripts/odd.py --check   # exit 1, naming them, if any differs

What the code describes, the ODD does not say again by hand: the parameters (their meaning,
default, bounds and the strategies that read them: ``swarm_abm.params.PARAMETERS``), the
strategies and the mechanisms each switches on (``swarm_abm.params.STRATEGY``), the
trackers' and the target's state variables (the ``Attributes`` of ``Swarm`` and
``TargetState``, ``swarm_abm.algorithms``) and what a run reports (``swarm_abm.metrics``).
Each table sits between ``<!-- odd: NAME ... -->`` and ``<!-- /odd: NAME -->``;
tests/test_odd.py fails when one is not what this script writes.
"""

from __future__ import annotations

import dataclasses
import inspect
import re
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from swarm_abm import metrics  # noqa: E402
from swarm_abm.algorithms import Swarm, TargetState  # noqa: E402
from swarm_abm.params import PARAMETERS, PRESET_CHANGES, PRESETS, STRATEGY, Strategy  # noqa: E402

ODD = ROOT / "docs" / "odd.md"
BLOCK = re.compile(r"(<!-- odd: (\w+) [^>]*-->\n)(.*?)(<!-- /odd: \2 -->)", re.DOTALL)


def _value(value) -> str:
    if value is None:
        return "none"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return f"`{value}`"
    return str(value)


def _short(value: Any) -> str:
    """A strategy's own default: a float to 4 significant digits (its field has them all)."""
    return f"{value:.4g}" if isinstance(value, float) else _value(value)


def parameters() -> str:
    """Every parameter: its meaning, default, what it may be, the presets' changes, readers."""
    everyone = set(STRATEGY)
    rows = [
        "| parameter | meaning | default (`kfamily`) | other presets | allowed | read by |",
        "|---|---|---|---|---|---|",
    ]
    for name, spec in PARAMETERS.items():
        changes = "; ".join(
            f"{preset}: {_value(PRESET_CHANGES[preset][name])}"
            for preset in PRESETS
            if name in PRESET_CHANGES[preset]
        )
        readers = set(spec.strategies)
        read_by = "every strategy" if readers == everyone else ", ".join(spec.strategies)
        own = [f"{strategy}: {_short(value)}" for strategy, value in spec.own_defaults.items()]
        default = "; ".join([_value(spec.default), *own])
        rows.append(
            f"| `{name}` | {spec.meaning} | {default} | {changes} | {spec.allowed()} | {read_by} |"
        )
    return "\n".join(rows)


MECHANISMS = [f for f in dataclasses.fields(Strategy) if f.type in (bool, "bool")]
"""The flags of a strategy: the paper's mechanisms it switches on or off."""


def strategies() -> str:
    """Every strategy: what it is, which mechanism it uses, the parameters only it reads."""
    names = [f.name for f in MECHANISMS]
    rows = [
        f"| strategy | what it is | {' | '.join(f'`{n}`' for n in names)} | its own parameters |",
        "|---|---|" + "---|" * len(names) + "---|",
    ]
    for strategy in STRATEGY.values():
        flags = " | ".join("yes" if getattr(strategy, n) else "no" for n in names)
        own = ", ".join(f"`{f}`" for f in strategy.fields)
        rows.append(f"| `{strategy.name}` | {strategy.doc} | {flags} | {own} |")
    return "\n".join(rows)


def attributes(cls: type) -> dict[str, str]:
    """The ``Attributes:`` section of a class's Google-style docstring, by name."""
    doc = inspect.getdoc(cls) or ""
    section = doc.split("Attributes:\n", 1)[1] if "Attributes:\n" in doc else ""
    found: dict[str, str] = {}
    for line in section.splitlines():
        entry = re.match(r"    (\w+): (.*)", line)
        if entry:
            found[entry.group(1)] = entry.group(2)
        elif line.startswith("        ") and found:
            last = next(reversed(found))
            found[last] += " " + line.strip()
        elif line.strip():
            break
    return found


def state(cls: type) -> Callable[[], str]:
    """The state variables of a NamedTuple of arrays, each with its docstring's words."""

    def table() -> str:
        described = attributes(cls)
        missing = set(cls._fields) - set(described)
        if missing:
            raise ValueError(f"{cls.__name__}'s docstring describes no {', '.join(missing)}")
        rows = ["| variable | what it is |", "|---|---|"]
        rows += [f"| `{name}` | {described[name]} |" for name in cls._fields]
        return "\n".join(rows)

    return table


def observation() -> str:
    """What a model reports: the DataCollector's columns and a run's summary."""
    names = lambda keys: ", ".join(f"`{k}`" for k in keys)  # noqa: E731
    return "\n".join(
        [
            f"- each collection (the DataCollector, `SwarmModel.reporters`): the last step's "
            f"{names(metrics.STEP_METRICS)}, then the running {names(metrics.RUN_METRICS)};",
            f"- a run's summary (`simulate`, `SwarmModel.summary()`): {names(metrics.SUMMARY)};",
            f"- a run with a density drop, after both: {names(metrics.FAILURE_METRICS)}.",
        ]
    )


BLOCKS: dict[str, Callable[[], str]] = {
    "parameters": parameters,
    "strategies": strategies,
    "trackers": state(Swarm),
    "target": state(TargetState),
    "observation": observation,
}
"""Each generated block of docs/odd.md, by the name its markers give."""


def written(text: str) -> str:
    """``text`` (docs/odd.md) with every block as the code writes it now.

    Raises:
        ValueError: naming a block the text lacks or one this script does not know.
    """
    found = [match.group(2) for match in BLOCK.finditer(text)]
    if sorted(found) != sorted(BLOCKS):
        raise ValueError(f"docs/odd.md has the blocks {found}, expected {list(BLOCKS)}")
    return BLOCK.sub(lambda m: f"{m.group(1)}{BLOCKS[m.group(2)]()}\n{m.group(4)}", text)


def main(argv: list[str]) -> int:
    """Rewrite docs/odd.md's blocks (or, with ``--check``, report those that differ)."""
    text = ODD.read_text()
    try:
        new = written(text)
    except ValueError as error:
        print(f"scripts/odd.py: error: {error}", file=sys.stderr)
        return 2
    if "--check" in argv:
        stale = [
            m.group(2)
            for m, n in zip(BLOCK.finditer(text), BLOCK.finditer(new), strict=True)
            if m.group(0) != n.group(0)
        ]
        if stale:
            print(f"docs/odd.md: not as the code has them: {', '.join(stale)}", file=sys.stderr)
            return 1
        return 0
    ODD.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
