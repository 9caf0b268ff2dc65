"""The command lines' help and errors: every subcommand listed, a mistyped word named.

``python -m swarm_abm`` and ``batch/phase_sweep.py`` read their lines with
[`swarm_abm.cli.Parser`][]: each lists its subcommands in ``--help``, a line each, and
answers a mistyped subcommand or option with the closest it knows, in one line, exit 2.
"""

import subprocess
import sys
from pathlib import Path

import pytest

from swarm_abm.__main__ import COMMANDS, PROG, main

ROOT = Path(__file__).resolve().parent.parent


def test_the_help_lists_every_subcommand_with_a_line_each(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--help"])
    assert done.value.code == 0
    text = capsys.readouterr().out
    lines = text.splitlines()
    start = lines.index("commands (each has its own --help):")
    assert COMMANDS and "best-k" in COMMANDS
    listed = [
        line.split()[0] for line in lines[start + 1 :] if line.startswith("  ") and line[2] != " "
    ]
    assert listed[: len(COMMANDS)] == list(COMMANDS)
    assert text.index("commands (") < text.index("options:")  # before the options, as argparse
    assert "--N INT" in text  # and the run's options still


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["bestk", "--N", "37", "--L", "40"], "unrecognized command bestk (did you mean best-k?)"),
        (["--sead", "3"], "unrecognized argument --sead (did you mean --seed?)"),
        # not read as --n_local, which it begins
        (["--n", "20"], "unrecognized argument --n (did you mean --N?)"),
        (["--strategi", "baseline"], "unrecognized argument --strategi (did you mean --strategy?)"),
    ],
)
def test_a_mistyped_subcommand_or_option_is_named_with_the_closest(argv, message, capsys):
    with pytest.raises(SystemExit) as done:
        main(argv)
    assert done.value.code == 2
    assert capsys.readouterr().err == f"{PROG}: error: {message}\n"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        # named, rather than "the following arguments are required: --N"
        (["--n", "37", "--L", "40"], "unrecognized argument --n (did you mean --N?)"),
        (["--N", "37", "--rhoo", "0.1"], "unrecognized argument --rhoo (did you mean --rho?)"),
    ],
)
def test_a_mistyped_option_of_best_k_is_named_with_the_closest(argv, message, capsys):
    with pytest.raises(SystemExit) as done:
        main(["best-k", *argv])
    assert done.value.code == 2
    assert capsys.readouterr().err == f"{PROG} best-k: error: {message}\n"


def test_a_word_with_nothing_close_is_refused_without_a_guess(capsys):
    with pytest.raises(SystemExit) as done:
        main(["--N", "20", "zzz"])
    assert done.value.code == 2
    assert capsys.readouterr().err == f"{PROG}: error: unrecognized command zzz\n"


def test_negative_values_are_values_not_options(capsys):
    assert main(["--law_exponent", "-0.5", "--strategy", "law_k", "--N", "6", "--L", "5",
                 "--k", "2", "--steps", "20"]) == 0  # fmt: skip
    assert "N=6" in capsys.readouterr().out


def test_the_sweeps_grid_command_is_listed_and_a_typo_named():
    script = str(ROOT / "batch" / "phase_sweep.py")
    shown = subprocess.run([sys.executable, script, "--help"], capture_output=True, text=True)
    assert shown.returncode == 0 and "\n  grid  " in shown.stdout
    typo = subprocess.run(
        [sys.executable, script, "gird", "--N", "20"], capture_output=True, text=True
    )
    assert typo.returncode == 2
    assert typo.stderr == "phase_sweep: error: unrecognized command gird (did you mean grid?)\n"
