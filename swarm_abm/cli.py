"""Command-line options made from [`Params`][swarm_abm.params.Params]'s own description.

``python -m swarm_abm`` and ``batch/phase_sweep.py grid`` take one option per parameter;
both are generated here from [`swarm_abm.params.describe`][], so a new parameter is an
option of both without being named in either.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, NoReturn

from .params import PRESETS, Params, Spec, describe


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
    base: Params | None = None,
    specs: Iterable[Spec] | None = None,
) -> None:
    """Add ``--NAME`` for every parameter; given values land under NAME, others are absent.

    Each option's help is a sentence: what the parameter means, what it may be, and its
    value in ``base`` (the preset in use). An optional parameter also takes ``none``.

    Args:
        parser: where the options go.
        types: how a value is read, by the parameter's kind (``int``, ``float``).
        nargs: argparse's nargs of every option (``"+"`` for a grid's lists).
        groups: an argparse group to put a parameter's option in, by name.
        helps: a help text to use instead of the parameter's meaning, by name.
        base: the parameters whose values the help gives as defaults (default: ``Params()``).
        specs: the parameters (default: every one, [`swarm_abm.params.describe`][]).
    """
    groups, helps = groups or {}, helps or {}
    base = base or Params()
    for spec in describe() if specs is None else specs:
        options: dict[str, Any] = {"default": argparse.SUPPRESS, "nargs": nargs}
        if spec.choices is not None:
            options["choices"] = _Choices(spec)
            options["metavar"] = "{" + ",".join(spec.choices) + "}"
        else:
            read = types[spec.kind]
            options["type"] = _or_none(read) if spec.optional else read
            options["metavar"] = spec.kind.__name__.upper()
        options["help"] = help_text(spec, getattr(base, spec.name), helps.get(spec.name))
        groups.get(spec.name, parser).add_argument(f"--{spec.name}", **options)


def help_text(spec: Spec, default: Any, example: str | None = None) -> str:
    """A parameter's help: ``Meaning. What it may be (EXAMPLE). Default: VALUE.``."""
    allowed = spec.allowed() + (f" ({example})" if example else "")
    value = "none" if default is None else f"{default:g}" if spec.kind is float else default
    text = f"{spec.meaning[0].upper()}{spec.meaning[1:]}. {allowed[0].upper()}{allowed[1:]}."
    return f"{text} Default: {value}.".replace("%", "%%")


def _or_none(read: Callable[[str], Any]) -> Callable[[str], Any]:
    """``read``, but ``none`` reads as None (an optional parameter left unset)."""

    def value(text: str) -> Any:
        return None if text.lower() == "none" else read(text)

    value.__name__ = getattr(read, "__name__", "value")  # argparse names it in its errors
    return value


def preset_of(argv: Sequence[str], default: str = PRESETS[0]) -> str:
    """The ``--preset`` a command line names, for its help's defaults (else ``default``).

    A wrong name gives ``default`` here: the command's own parser then reports it.
    """
    first = argparse.ArgumentParser(add_help=False)
    first.add_argument("--preset", default=default)
    preset = first.parse_known_args(list(argv))[0].preset
    return preset if preset in PRESETS else default


class _Choices:
    """A parameter's choices as they are when the line is read (strategies added since too)."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec

    def __contains__(self, value: object) -> bool:
        return value in self.spec.choices

    def __iter__(self):
        return iter(self.spec.choices)
