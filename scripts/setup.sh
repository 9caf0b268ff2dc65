#!/usr/bin/env bash
# Set up the project's environment in .venv from scratch: a Python >= 3.12, the package with
# its test and docs tools (and altair, for Mesa's SolaraViz), its compiled code (cached)
# and, for the browser tests, Debian's Chromium. Safe to run again.
#
#   bash scripts/setup.sh [--browser] [--latest]
#
# The versions are those CI tested (scripts/constraints.txt); --latest takes the newest that
# pyproject.toml allows instead (make test-latest, make lock). VENV names the environment's
# folder (default .venv).
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${VENV:-.venv}
BROWSER=0
CONSTRAINTS=(-c scripts/constraints.txt)
for arg in "$@"; do
    case "$arg" in
    --browser) BROWSER=1 ;;
    --latest) CONSTRAINTS=() ;;
    *)
        echo "setup: unknown option $arg (expected --browser, --latest)" >&2
        exit 2
        ;;
    esac
done

find_python() {
    # .python-version selects 3.12 under pyenv; otherwise look for any suitable interpreter.
    for candidate in python3 python3.12 python3.13 "$HOME/.pyenv/versions/3.12.1/bin/python3"; do
        if command -v "$candidate" >/dev/null 2>&1 &&
            "$candidate" -c 'import sys; sys.exit(not (3, 12) <= sys.version_info[:2] < (3, 14))' 2>/dev/null; then
            command -v "$candidate"
            return 0
        fi
    done
    return 1
}

if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import sys; sys.exit(sys.version_info < (3, 12))'; then
    if ! PYTHON=$(find_python); then
        echo "setup: no Python 3.12 or 3.13 found (Mesa 3.5 needs >= 3.12)." >&2
        echo "setup: install one (e.g. 'pyenv install 3.12', or 'uv python install 3.12') and run again." >&2
        exit 1
    fi
    echo "setup: creating $VENV with $("$PYTHON" --version)"
    rm -rf "$VENV"
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet "${CONSTRAINTS[@]}" -e ".[test,docs,viz]"

# Compile every numba function once and cache it, so that neither the dashboard's first step
# nor the first test waits a minute for the compiler (on a warm cache this takes seconds).
"$VENV/bin/python" -m swarm_abm.warmup

if [ "$BROWSER" = 1 ] && ! command -v chromium >/dev/null 2>&1; then
    if [ "$(id -u)" = 0 ]; then
        echo "setup: installing Debian's chromium for the browser tests"
        apt-get update -qq && apt-get install -y -qq chromium >/dev/null
    else
        echo "setup: the browser tests need Chromium: sudo apt-get install -y chromium" >&2
        exit 1
    fi
fi
