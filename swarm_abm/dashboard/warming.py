"""The compiled code warmed in a background thread of the server, so a cold cache is not a freeze.

The first step of a model compiles numba code unless the cache has it (``scripts/setup.sh``
fills it; an edit of a compiled module or a fresh install empties it): a minute or more on a
slow machine. The server starts [`WARMING`][] when it imports the app
([`swarm_abm.dashboard.app`][]; the first page drawn starts it otherwise); it steps the
tiny models of [`swarm_abm.warmup.cases`][] that the page's fast engine uses. On a warm cache
that only loads, in about a second. While it runs the page shows [`MESSAGE`][] and Play,
Step and "Lose half the swarm" are disabled; once done the page carries ``#model-ready``
(what the browser tests wait for).
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable

from swarm_abm import warmup

MESSAGE = "Compiling the model (once after an install or an edit, 20 s or so)..."
"""What the page says while the compiled code is warmed."""


def warm_dashboard() -> float:
    """Step the warm-up cases of the engine the page uses (fast); the seconds it took."""
    todo = [case for case in warmup.cases() if case["engine"] == "fast"]
    return warmup.warm_up(out=sys.stderr, todo=todo)  # progress lines in the server's log


class Warming:
    """One background warm-up: started once, waited for by every page.

    Args:
        work: what warms (default [`warm_dashboard`][]); its exception is kept in
            [`error`][] and the page goes on (the model then reports it when stepped).
    """

    def __init__(self, work: Callable[[], object] | None = None) -> None:
        self.work = warm_dashboard if work is None else work
        self.error: str | None = None
        self._done = threading.Event()
        self._thread: threading.Thread | None = None
        self._lock = threading.Lock()

    def start(self) -> Warming:
        """Start the warm-up thread, unless it has been started already."""
        with self._lock:
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="warm-up", daemon=True)
                self._thread.start()
        return self

    def _run(self) -> None:
        try:
            self.work()
        except Exception as exc:  # the page must still come up
            self.error = repr(exc)
            print(f"warm-up failed: {exc!r}", file=sys.stderr)
        finally:
            self._done.set()

    @property
    def ready(self) -> bool:
        """Whether the warm-up has finished (the first step will not compile)."""
        return self._done.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        """Wait until it has finished (or ``timeout`` s); whether it has."""
        return self._done.wait(timeout)


WARMING = Warming()
"""The server's warm-up (started by [`app`][swarm_abm.dashboard.app] at import)."""
