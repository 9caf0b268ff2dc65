"""The covering tests of one mutant, those that run its line first (scripts/mutants.sh).

`map MODULE MAP -- PYTEST_ARGS` runs the covering tests once under coverage and writes, for
each line of swarm_abm/MODULE.py, the tests that ran it (MAP, a JSON file). `run MODULE
ORIGINAL MAP -- PYTEST_ARGS` is a mutant's test command: it runs first the tests that ran the
mutated lines (those of MODULE that differ from ORIGINAL), and only if they all pass every
covering test. A mutant is killed exactly when the covering tests fail on it, as without the
map (the second run is the whole command); the map only puts first the tests that can fail,
so that most mutants are killed in a few seconds instead of a full run. Without coverage
installed, or for a line run on import (a constant, a default) or by no test, the whole
command runs at once.
"""

from __future__ import annotations

import difflib
import json
import shutil
import subprocess
import sys
from pathlib import Path


def covering_files(pytest_args: list[str]) -> list[str]:
    """The test files named in pytest's arguments."""
    return [a for a in pytest_args if a.startswith("tests/") and a.endswith(".py")]


def write_map(module: str, out: Path, pytest_args: list[str]) -> int:
    """Run the covering tests under coverage and write each line's tests to out."""
    try:
        import coverage
        import coverage.parser
    except ImportError:
        print("mutants: no coverage installed: every mutant runs all its covering tests")
        return 0
    rc = Path("mutants-coverage.rc")
    rc.write_text("[run]\ndynamic_context = test_function\ndata_file = mutants.coverage\n")
    source = f"swarm_abm/{module}.py"
    command = [sys.executable, "-m", "coverage", "run", f"--rcfile={rc}", f"--include={source}"]
    code = subprocess.call([*command, "-m", "pytest", *pytest_args])
    if code != 0:
        print(f"mutants: the covering tests fail under coverage (exit {code}): no map")
        return code
    data = coverage.CoverageData("mutants.coverage")
    data.read()
    (measured,) = [f for f in data.measured_files() if f.endswith(source)]
    ran = data.contexts_by_lineno(measured)
    # coverage keys a statement by its first line; a mutant may change a later one
    parser = coverage.parser.PythonParser(filename=source)
    parser.parse_source()
    count = len(Path(source).read_text().splitlines())
    lines = {n: sorted(ran.get(parser.first_line(n), ())) for n in range(1, count + 1)}
    out.write_text(json.dumps({n: c for n, c in lines.items() if c}, indent=0))
    return 0


def tests_of(lines: set[int], map_path: Path) -> list[str] | None:
    """The test functions (`test_x.test_y`) that ran any of lines, None if all tests must run.

    A line run on import (the empty context) or by no test is no guide to which tests see it.
    """
    ran = json.loads(map_path.read_text())
    tests: set[str] = set()
    for n in lines:
        contexts = ran.get(str(n))
        if not contexts or "" in contexts:
            return None
        tests.update(contexts)
    return sorted(tests)


def changed_lines(original: Path, mutant: Path) -> set[int]:
    """The lines (from 1) of original that mutant changes."""
    a = original.read_text().splitlines()
    b = mutant.read_text().splitlines()
    lines = set()
    for tag, i1, i2, _, _ in difflib.SequenceMatcher(None, a, b, autojunk=False).get_opcodes():
        if tag != "equal":
            lines.update(range(i1 + 1, max(i2, i1 + 1) + 1))
    return lines


def run(module: str, original: Path, map_path: Path, pytest_args: list[str]) -> int:
    """Run a mutant's covering tests, those that run its lines first.

    Each mutant starts on the package's data as the session found it (``original-data``
    beside ORIGINAL, mutants.sh's copy): a mutant of a writer (``landscape.ship``'s default
    folder) can copy a test's files into it, and every later mutant would fail on them.
    """
    pristine = original.parent / "original-data"
    if pristine.is_dir():
        shutil.rmtree("swarm_abm/data")
        shutil.copytree(pristine, "swarm_abm/data")
    pytest = [sys.executable, "-m", "pytest"]
    source = Path(f"swarm_abm/{module}.py")
    first = None
    if map_path.exists():
        first = tests_of(changed_lines(original, source), map_path)
    files = covering_files(pytest_args)
    if first:
        others = [a for a in pytest_args if a not in files]
        ids = [f"tests/{t.split('.')[0]}.py::{t.split('.')[-1]}" for t in first]
        ids = [i for i in ids if i.split("::")[0] in files]
        if ids:
            code = subprocess.call([*pytest, *others, *ids])
            # 1: a test failed (2 to 5: interrupted, an error of pytest, no test: not a kill)
            if code == 1:
                return code
    return subprocess.call([*pytest, *pytest_args])


def main(argv: list[str]) -> int:
    """The command line: `map MODULE MAP -- ARGS` or `run MODULE ORIGINAL MAP -- ARGS`."""
    split = argv.index("--")
    head, pytest_args = argv[:split], argv[split + 1 :]
    if head[0] == "map":
        return write_map(head[1], Path(head[2]), pytest_args)
    return run(head[1], Path(head[2]), Path(head[3]), pytest_args)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
