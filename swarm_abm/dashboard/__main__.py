"""``swarm-dashboard`` (or ``python -m swarm_abm.dashboard``): serve the dashboard.

The same as ``solara run swarm_abm.dashboard --no-check-version``; any other option of
``solara run`` may follow (``--host 0.0.0.0 --production`` for a class).
"""

from __future__ import annotations

import sys


def command(args: list[str]) -> list[str]:
    """The ``solara`` command line that serves the page, with ``args`` added."""
    # No query to the package index at every start (solara asks for a newer version).
    return ["solara", "run", "swarm_abm.dashboard", "--no-check-version", *args]


def main() -> None:
    """Run solara's own command line in this process."""
    from solara.__main__ import main as solara_main

    sys.argv = command(sys.argv[1:])
    sys.exit(solara_main())


if __name__ == "__main__":
    main()
