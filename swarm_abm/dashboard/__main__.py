"""``swarm-dashboard`` (or ``python -m swarm_abm.dashboard``): serve the dashboard.

The same as ``solara run swarm_abm.dashboard.app --no-check-version``; any other option of
``solara run`` may follow (``--host 0.0.0.0 --production`` for a class).
"""

from __future__ import annotations

import os
import shutil
import sys


def command(args: list[str]) -> list[str]:
    """The ``solara`` command line that serves the page, with ``args`` added."""
    # No query to the package index at every start (solara asks for a newer version).
    return ["solara", "run", "swarm_abm.dashboard.app", "--no-check-version", *args]


def main() -> None:
    """Replace this process by solara's documented command line (``solara run ...``)."""
    line = command(sys.argv[1:])
    # The solara of this environment: beside this interpreter, else on the PATH.
    beside = os.path.join(os.path.dirname(sys.executable), "solara")
    program = beside if os.access(beside, os.X_OK) else shutil.which("solara")
    if program is None:
        print("swarm-dashboard: error: the solara command is not installed", file=sys.stderr)
        raise SystemExit(2)
    os.execv(program, line)


if __name__ == "__main__":
    main()
