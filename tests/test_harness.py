"""The browser harness ends the server and Chromium however its user is stopped."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from swarm_abm.dashboard.harness import alive, descendants

pytestmark = pytest.mark.slow  # starts a server and a browser

HERE = Path(__file__).resolve().parent

# What bench_dashboard.py does, short: serve, open Chromium, then wait to be stopped.
USER = """
import time
from swarm_abm.dashboard.harness import chromium, open_tab, served
with served() as (url, server), chromium() as browser:
    open_tab(browser, url)
    print("up", flush=True)
    time.sleep(120)
"""


# Bounds for a loaded machine: each wait ends at its event, the bound only at a hang.
STOPPED_WITHIN = 300  # s for the user's process to close Chromium and stop the server
GONE_WITHIN = 60  # s for what it started to be gone after that


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT], ids=["SIGTERM", "Ctrl-C"])
def test_a_stopped_user_leaves_no_server_and_no_browser(sig):
    user = subprocess.Popen(
        [sys.executable, "-c", USER],
        cwd=HERE.parent,
        stdout=subprocess.PIPE,
        text=True,
    )
    started: set[int] = set()
    try:
        assert user.stdout.readline().strip() == "up"
        started = descendants(user.pid)
        names = {psutil.Process(pid).name() for pid in started}
        assert any("chrom" in name for name in names), names
        assert any("solara" in name or "python" in name for name in names), names
        os.kill(user.pid, sig)
        user.wait(timeout=STOPPED_WITHIN)
        deadline = time.monotonic() + GONE_WITHIN
        while any(alive(pid) for pid in started) and time.monotonic() < deadline:
            time.sleep(0.2)
        left = [pid for pid in started if alive(pid)]
        assert left == [], f"left running: {left}"
    finally:
        # A failed test leaves nothing behind either: the user and all it started.
        left = started | descendants(user.pid)
        if user.poll() is None:
            user.kill()
            user.wait()
        for pid in left:
            if alive(pid):
                with contextlib.suppress(psutil.NoSuchProcess):
                    psutil.Process(pid).kill()
