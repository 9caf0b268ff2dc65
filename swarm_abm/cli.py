"""Command-line options made from [`Params`][swarm_abm.params.Params]'s own description.

``python -m swarm_abm`` and ``batch/phase_sweep.py grid`` take one option per parameter;
both are generated here from [`swarm_abm.params.describe`][], so a new parameter is an
option of both without being named in either.
"""

from __future__ import annotations

import argparse
import difflib
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, NoReturn

from .params import PRESETS, Params, Spec, describe


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr (``NAME: error: ...``), status 2.

    A word or option it does not know is named with the closest it knows ("did you mean
    best-k?"); an option is never read from a prefix of its name (``--n`` is not
    ``--n_local``: the parameters' names differ by case and by a suffix). Its commands are
    words that start the line (``python -m swarm_abm best-k``): the program hands the rest
    of the line to the command's own parser before this one reads it; this one lists them
    in its help, a line each, and names the closest to a word it does not know.

    Args:
        name: what the error line starts with (default: the program's name).
        commands: each command's name and what it does, in one line.
        **options: those of ArgumentParser.
    """

    def __init__(
        self, name: str | None = None, commands: Mapping[str, str] | None = None, **options: Any
    ) -> None:
        super().__init__(**{"allow_abbrev": False, **options})
        self.name = name or self.prog
        self.commands = dict(commands or {})

    def error(self, message: str) -> NoReturn:  # noqa: D102
        fail(self.name, message)

    def parse_args(self, args=None, namespace=None):  # noqa: D102
        args = list(sys.argv[1:] if args is None else args)
        positional = any(not action.option_strings for action in self._actions)
        if self.commands and args and not args[0].startswith("-") and not positional:
            self.error(f"unrecognized command {args[0]}{self._closest(args[0])}")
        # Before argparse reads the line: a mistyped option would otherwise be reported as
        # a missing required one (best-k --n 37 --L 40: "required: --N").
        for arg in args:
            if arg == "--":
                break
            known = arg.split("=", 1)[0] in self._option_string_actions
            if arg.startswith("-") and not _is_number(arg) and not known:
                self.error(f"unrecognized argument {arg}{self._closest(arg)}")
        parsed, extras = self.parse_known_args(args, namespace)
        if extras:
            word = extras[0]
            what = "command" if self.commands and not word.startswith("-") else "argument"
            self.error(f"unrecognized {what} {word}{self._closest(word)}")
        return parsed

    def format_help(self) -> str:  # noqa: D102
        text = super().format_help()
        if not self.commands:
            return text
        formatter = self.formatter_class(prog=self.prog)
        formatter.start_section("commands (each has its own --help)")
        for command, line in self.commands.items():
            line = line.replace("%", "%%")  # argparse formats a help with %
            formatter.add_argument(argparse.Action([], command, metavar=command, help=line))
        formatter.end_section()
        # After the usage and the description, before the options.
        parts = text.split("\n\n")
        parts.insert(2 if self.description else 1, formatter.format_help().strip("\n"))
        return "\n\n".join(parts)

    def _closest(self, word: str) -> str:
        """`` (did you mean X?)`` with the option or command nearest to ``word``, or nothing."""
        name = word.split("=", 1)[0]
        known = [*self._option_string_actions] if name.startswith("-") else [*self.commands]
        same = [k for k in known if k.lower() == name.lower()]  # --n for --N
        # Names compared without their dashes, which every option shares.
        bare = {k.lstrip("-"): k for k in known}
        close = difflib.get_close_matches(name.lstrip("-"), list(bare), n=1, cutoff=0.6)
        found = same or [bare[c] for c in close]
        return f" (did you mean {found[0]}?)" if found else ""


def _is_number(text: str) -> bool:
    """``-3`` or ``-0.5``: a value, not an option."""
    try:
        float(text)
    except ValueError:
        return False
    return True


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
    """A parameter's help: ``Meaning. What it may be (EXAMPLE). Default: VALUE.``.

    A strategy's own default of the parameter follows the value (``Strategy.defaults``):
    ``Default: 0.55 (law_feedback_k: 0.771972).``
    """

    def shown(value: Any) -> str:
        return "none" if value is None else f"{value:g}" if spec.kind is float else str(value)

    allowed = spec.allowed() + (f" ({example})" if example else "")
    own = [f"{name}: {shown(value)}" for name, value in spec.own_defaults.items()]
    value = shown(default) + (f" ({'; '.join(own)})" if own else "")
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
