"""The dashboard served and driven in a real browser: one harness for tests and benchmarks.

``served()`` starts ``solara run`` on a free loopback port in a process group of its own;
``chromium()`` launches Debian's headless Chromium through Playwright; ``open_tab()``
opens a tab with every request that does not go to this machine aborted. Both context
managers end what they started however the ``with`` block ends: normally, by an
exception (a failing test), by Ctrl-C, or by SIGTERM (which [`served`][] turns into an
exception, so that the ``finally`` blocks run). The server also gets SIGTERM if this
process dies outright (``kill -9``), from the kernel (``PR_SET_PDEATHSIG``).

Used by ``tests/test_app.py``, ``tests/test_harness.py`` and ``batch/bench_dashboard.py``
(``from swarm_abm.dashboard.harness import ...``). Process and memory figures come from
psutil ([`rss_mb`][], [`cpu_seconds`][], [`descendants`][], [`alive`][]). Serving
``app.py`` needs a checkout of the repository ([`ROOT`][]).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import psutil

ROOT = Path(__file__).resolve().parents[2]
"""The checkout this package sits in (where ``app.py`` is)."""
CHROMIUM = os.environ.get("CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
_PR_SET_PDEATHSIG = 1
READY_TIMEOUT_MS = 900_000
"""How long [`open_tab`][] waits for the page's ``#model-ready`` (the server's warm-up of
the compiled code: a second on a warm cache, minutes on a cold one on a slow, busy machine)."""


def free_port() -> int:
    """A free TCP port on the loopback interface."""
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def is_local(url: str) -> bool:
    """Whether ``url`` is on this machine."""
    return url.split("://", 1)[-1].startswith(("127.0.0.1", "localhost", "[::1]"))


def _die_with_parent() -> None:  # runs in the child, between fork and exec
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


def _raise_on_sigterm() -> None:
    """Make SIGTERM raise SystemExit in the main thread (its default ends Python at once)."""
    if threading.current_thread() is not threading.main_thread():
        return
    if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:
        signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))


def wait_for_server(url: str, process: subprocess.Popen, timeout: float = 300) -> None:
    """Wait until the server answers at ``url``.

    Raises:
        RuntimeError: if it exits or does not answer within ``timeout`` seconds.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if process.poll() is not None:
            raise RuntimeError(f"solara exited with code {process.returncode}")
        try:
            with urllib.request.urlopen(url, timeout=2):
                return
        except OSError:
            time.sleep(0.3)
    raise RuntimeError(f"solara did not answer at {url} within {timeout} s")


def _stop(process: subprocess.Popen) -> None:
    """End the server's whole process group: SIGTERM, then SIGKILL after 10 s."""
    if process.poll() is not None:
        return
    for sig, wait in ((signal.SIGTERM, 10), (signal.SIGKILL, 5)):
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, sig)
        try:
            process.wait(timeout=wait)
            return
        except subprocess.TimeoutExpired:
            continue


@contextlib.contextmanager
def served(
    app: str = "app.py",
    cwd: Path = ROOT,
    log: Path | None = None,
    command: list[str] | None = None,
    env: dict[str, str] | None = None,
) -> Iterator[tuple[str, subprocess.Popen]]:
    """Serve the dashboard on a free loopback port; yields its URL and the process.

    Args:
        app: what ``solara run`` serves (a file in ``cwd`` or a module name).
        cwd: the server's working directory.
        log: where its output goes (default: nowhere).
        command: the command instead of ``solara run APP``; host, port and
            ``--production --no-open --no-check-version`` are added to it.
        env: variables set for the server on top of this process's (``NUMBA_CACHE_DIR``).
    """
    _raise_on_sigterm()
    port = free_port()
    base = command or [str(Path(sys.executable).with_name("solara")), "run", app]
    argv = [
        *base,
        *("--production", "--no-open", "--no-check-version"),
        *("--port", str(port), "--host", "127.0.0.1"),
    ]
    out = log.open("w") if log is not None else subprocess.DEVNULL
    try:
        process = subprocess.Popen(
            argv,
            cwd=cwd,
            env={**os.environ, **env} if env else None,
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,  # its own process group: stopped with all its children
            preexec_fn=_die_with_parent,
        )
    finally:
        if log is not None:
            out.close()
    url = f"http://127.0.0.1:{port}/"
    try:
        wait_for_server(url, process)
        yield url, process
    finally:
        _stop(process)


@contextlib.contextmanager
def chromium() -> Iterator:
    """Headless Chromium driven by Playwright; closed (with its driver) on leaving."""
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        raise RuntimeError(f"Chromium not found at {CHROMIUM}: apt-get install -y chromium")
    _raise_on_sigterm()
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        try:
            yield browser
        finally:
            browser.close()


def open_tab(
    browser,
    url: str,
    timeout_ms: float = 30_000,
    viewport=None,
    ready_timeout_ms: float = READY_TIMEOUT_MS,
    wait_ready: bool = True,
):
    """A new tab (its own session) on ``url``, once the arena is drawn and the model is ready.

    Ready is the page's ``#model-ready`` marker: the server's warm-up of the compiled code is
    done (the page said it was compiling until then), so a first Step does not compile. That
    wait has its own generous ``ready_timeout_ms``; ``timeout_ms`` is every later action's.
    With ``wait_ready=False`` it returns once the page has loaded, perhaps still compiling.

    Requests that do not go to this machine are aborted and listed in ``tab.blocked``;
    script errors are listed in ``tab.page_errors``, answers >= 400 in ``tab.failed``.

    Returns:
        The browser context (close it to close the tab) and the tab.
    """
    context = browser.new_context(viewport=viewport or {"width": 1400, "height": 1000})
    tab = context.new_page()
    tab.set_default_timeout(timeout_ms)
    tab.blocked, tab.page_errors, tab.failed = [], [], []

    def route(request_route):
        if is_local(request_route.request.url):
            request_route.continue_()
        else:
            tab.blocked.append(request_route.request.url)
            request_route.abort()

    tab.route("**/*", route)
    tab.on("pageerror", lambda error: tab.page_errors.append(str(error)))
    tab.on("response", lambda r: tab.failed.append(r.url) if r.status >= 400 else None)
    tab.goto(url, timeout=ready_timeout_ms)
    if wait_ready:
        tab.wait_for_selector("#model-ready", state="attached", timeout=ready_timeout_ms)
        tab.wait_for_selector("svg#arena circle.tracker")
    return context, tab


def rss_mb(pid: int) -> float:
    """Resident memory of a process in MB."""
    return psutil.Process(pid).memory_info().rss / 2**20


def cpu_seconds() -> dict[tuple[int, str], float]:
    """CPU time (user + system, s) used so far by each process, by (pid, command name)."""
    used = {}
    for process in psutil.process_iter(["name", "cpu_times"]):
        times = process.info["cpu_times"]
        if times is not None:
            used[(process.pid, process.info["name"])] = times.user + times.system
    return used


def descendants(pid: int) -> set[int]:
    """Every living process started, directly or not, by ``pid``."""
    try:
        return {child.pid for child in psutil.Process(pid).children(recursive=True)}
    except psutil.NoSuchProcess:
        return set()


def alive(pid: int) -> bool:
    """Whether process ``pid`` runs (a zombie does not)."""
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False
