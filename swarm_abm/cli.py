"""Command-line options made from :class:`~swarm_abm.params.Params`'s own description.

``python -m swarm_abm`` and ``batch/phase_sweep.py grid`` take one option per parameter;
both are generated here from :func:`swarm_abm.params.describe`, so a new parameter is an
option of both without being named in either.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Mapping
from typing import Any, NoReturn

from .params import Spec, describe


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (``NAME: error: ...``), status 2.

    Args:
        name: what the error line starts with (default: the program's name).
        **options: those of ArgumentParser.
    """

    def __init__(self, name: str | None = None, **options: Any) -> None:
        super().__init__(**options)
        self.name = name or self.prog

    def error(self, message: str) -> NoReturn:  # noqa: D102
        fail(self.name, message)


def fail(prog: str, message: str) -> NoReturn:
    """Print ``PROG: error: MESSAGE`` on stderr and exit with status 2."""
    print(f"{prog}: error: {message}", file=sys.stderr)
    raise SystemExit(2)


def add_parameters(
    parser: argparse.ArgumentParser,
    types: Mapping[type, Callable[[str], Any]],
    nargs: str | None = None,
    groups: Mapping[str, Any] | None = None,
    helps: Mapping[str, str] | None = None,
) -> None:
    """Add ``--NAME`` for every parameter; given values land under NAME, others are absent.

    Args:
        parser: where the options go.
        types: how a value is read, by the parameter's kind (``int``, ``float``).
        nargs: argparse's nargs of every option (``"+"`` for a grid's lists).
        groups: an argparse group to put a parameter's option in, by name.
        helps: a help text to use instead of the parameter's meaning, by name.
    """
    groups, helps = groups or {}, helps or {}
    for spec in describe():
        options: dict[str, Any] = {"default": argparse.SUPPRESS, "nargs": nargs}
        if spec.choices is not None:
            options["choices"] = _Choices(spec)
            options["metavar"] = "{" + ",".join(spec.choices) + "}"
        else:
            options["type"] = types[spec.kind]
            options["metavar"] = spec.kind.__name__.upper()
        text = helps.get(spec.name, spec.meaning)
        options["help"] = f"{text}; {spec.allowed()}; default {spec.default!r}".replace("%", "%%")
        groups.get(spec.name, parser).add_argument(f"--{spec.name}", **options)


class _Choices:
    """A parameter's choices as they are when the line is read (strategies added since too)."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec

    def __contains__(self, value: object) -> bool:
        return value in self.spec.choices

    def __iter__(self):
        return iter(self.spec.choices)
