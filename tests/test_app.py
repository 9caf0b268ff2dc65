"""The dashboard in a real browser: ``solara run app.py`` driven by headless Chromium.

These tests never skip: the dashboard is the project's front door, so a missing Chromium
or Playwright is a failure (``make test`` installs Chromium; see scripts/setup.sh).
Every request that does not go to this machine is aborted, so they also prove the page
works offline.
"""

from __future__ import annotations

import os
import re
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from playwright.sync_api import expect

pytestmark = pytest.mark.slow  # a browser and a server per module

ROOT = Path(__file__).resolve().parent.parent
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
TIMEOUT_MS = 30_000


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def wait_for_server(url: str, process: subprocess.Popen, timeout: float = 90) -> None:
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


def is_local(url: str) -> bool:
    return url.split("://", 1)[-1].startswith(("127.0.0.1", "localhost", "[::1]"))


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """The app served on a free loopback port, stopped after the module's tests."""
    solara_bin = Path(sys.executable).with_name("solara")
    port = free_port()
    log = tmp_path_factory.mktemp("server") / "solara.log"
    with log.open("w") as out:
        process = subprocess.Popen(
            [
                *(str(solara_bin), "run", "app.py", "--production", "--no-open"),
                *("--port", str(port), "--host", "127.0.0.1"),
            ],
            cwd=ROOT,
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    url = f"http://127.0.0.1:{port}/"
    try:
        wait_for_server(url, process)
        yield url
    finally:
        process.terminate()
        try:
            process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
    # the log is kept in the tmp folder for a failing run


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    if not Path(CHROMIUM).exists():
        pytest.fail(f"Chromium not found at {CHROMIUM}: apt-get install -y chromium")
    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield launched
        launched.close()


@pytest.fixture
def page(server, browser):
    """A fresh tab (its own session) on the app, with every off-machine request aborted."""
    context = browser.new_context(viewport={"width": 1400, "height": 1000})
    tab = context.new_page()
    tab.set_default_timeout(TIMEOUT_MS)
    blocked: list[str] = []

    def route(request_route):
        if is_local(request_route.request.url):
            request_route.continue_()
        else:
            blocked.append(request_route.request.url)
            request_route.abort()

    tab.route("**/*", route)
    tab.page_errors = []
    tab.on("pageerror", lambda error: tab.page_errors.append(str(error)))
    tab.failed = []
    tab.on("response", lambda r: tab.failed.append(r.url) if r.status >= 400 else None)
    tab.goto(server)
    tab.wait_for_selector("svg#arena circle.tracker")
    tab.blocked = blocked
    yield tab
    context.close()


def open_tab(server, browser):
    context = browser.new_context()
    tab = context.new_page()
    tab.set_default_timeout(TIMEOUT_MS)
    tab.route("**/*", lambda r: r.continue_() if is_local(r.request.url) else r.abort())
    tab.goto(server)
    tab.wait_for_selector("svg#arena circle.tracker")
    return context, tab


def step_count(tab) -> int:
    return int(tab.inner_text("#step-count"))


def tracker_count(tab) -> int:
    return tab.locator("svg#arena circle.tracker").count()


def set_input(tab, label: str, value: str) -> None:
    field = tab.get_by_label(label)
    field.fill(value)
    field.press("Enter")


def test_page_renders_arena_plots_metrics_and_phase_diagram_offline(page, tmp_path):
    assert tracker_count(page) == 50  # the controls' default N
    assert page.locator("svg#arena .target").count() == 1
    assert page.locator("svg#arena .detection").count() == 1
    assert page.locator("svg#arena rect.wall").count() == 1
    for plot in ("plot-xi", "plot-theta", "plot-rho-local"):
        assert page.locator(f"svg#{plot}").count() == 1
    page.wait_for_selector("svg#phase-diagram #rho-marker", state="attached")
    assert page.inner_text("#phase") in ("low", "transition", "high")
    assert step_count(page) == 0
    assert page.blocked == [], "the page asked for something off this machine"
    assert page.failed == [], "the page asked for files the server does not have"
    assert page.page_errors == []
    page.screenshot(path=str(tmp_path / "dashboard.png"), full_page=True)
    assert (tmp_path / "dashboard.png").stat().st_size > 0


def test_step_advances_the_step_count(page):
    page.get_by_role("button", name="Step", exact=True).click()
    page.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
    first = step_count(page)
    assert first > 0
    page.get_by_role("button", name="Step", exact=True).click()
    page.wait_for_function(f"document.querySelector('#step-count').innerText !== '{first}'")
    assert step_count(page) == 2 * first  # each Step is one frame of the same length
    assert page.locator("svg#plot-xi polyline.series").count() == 1


def test_play_runs_and_pause_stops(page):
    page.get_by_role("button", name="Play", exact=True).click()
    page.wait_for_function("Number(document.querySelector('#step-count').innerText) >= 50")
    page.get_by_role("button", name="Pause", exact=True).click()
    page.wait_for_selector("button:has-text('Play')")
    paused_at = step_count(page)
    page.wait_for_timeout(500)
    assert step_count(page) == paused_at


def test_changing_n_and_reset_draws_that_many_trackers(page):
    set_input(page, "N, trackers (2..1000)", "17")
    page.get_by_role("button", name="Reset", exact=True).click()
    page.wait_for_function("document.querySelector('svg#arena').dataset.n === '17'")
    assert tracker_count(page) == 17
    assert step_count(page) == 0


def test_k_is_kept_below_n(page):
    set_input(page, "N, trackers (2..1000)", "5")
    page.wait_for_function("document.querySelector('svg#arena').dataset.n === '5'")
    page.wait_for_selector(".v-label:has-text('k = 4 neighbours (1..4)')")
    assert page.locator(".settings-error").count() == 0


def test_invalid_input_shows_a_message_not_a_traceback(page):
    set_input(page, "L, arena width", "0.5")
    message = page.locator(".settings-error")
    message.wait_for()
    assert "L: got 0.5" in message.inner_text()
    assert page.locator("svg#arena").count() == 0
    assert "Traceback" not in page.inner_text("body")
    set_input(page, "N, trackers (2..1000)", "5000")
    page.wait_for_function("document.querySelector('.settings-error')?.innerText.includes('N:')")
    set_input(page, "N, trackers (2..1000)", "50")
    set_input(page, "L, arena width", "30")
    page.wait_for_selector("svg#arena circle.tracker")
    set_input(page, "seed (blank: random)", "abc")
    page.wait_for_function(
        "document.querySelector('.settings-error')?.innerText.includes('seed: got')"
    )


def test_teaching_preset_sets_the_controls(page):
    page.get_by_role("button", name="Baseline (L = 20)").click()
    # L = 20 and a wall padding of 2 %: the arena's viewBox starts at -10.4
    page.wait_for_function(
        "document.querySelector('svg#arena').getAttribute('viewBox').startsWith('-10.4 ')"
    )
    expect(page.get_by_label("L, arena width")).to_have_value("20.0")
    # expect() retries: the toggle may be redrawn after the arena (it failed once under load)
    expect(page.get_by_role("button", name="baseline", exact=True)).to_have_class(
        re.compile(r"\bv-item--active\b")
    )
    page.wait_for_selector("svg#phase-diagram", state="attached")


def test_each_tab_has_its_own_model(page, server, browser):
    other_context, other = open_tab(server, browser)
    try:
        page.get_by_role("button", name="Step", exact=True).click()
        page.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
        other.wait_for_timeout(300)
        assert step_count(other) == 0
        assert step_count(page) > 0
    finally:
        other_context.close()


def test_phase_diagram_is_computed_for_new_settings_with_a_spinner(page):
    # A curve computed in well under a second may show its spinner for less than a polling
    # interval (CI once missed the one of N = 10), so: a curve of some seconds (N = 40, not
    # shipped), and a MutationObserver set up before the input changes records the spinner.
    page.wait_for_selector("svg#phase-diagram", state="attached")  # the shipped curve is up
    page.evaluate(
        """() => {
            window.spinnerText = "";
            new MutationObserver(() => {
                const spinner = document.querySelector(".curve-computing");
                if (spinner) window.spinnerText = spinner.innerText;
            }).observe(document.body, {childList: true, subtree: true, characterData: true});
        }"""
    )
    set_input(page, "N, trackers (2..1000)", "40")
    page.wait_for_function("window.spinnerText.includes('N=40')")
    page.wait_for_selector("svg#phase-diagram #rho-marker", state="attached", timeout=120_000)
    assert page.locator("svg#phase-diagram circle.curve-point").count() == 20
    assert page.inner_text("#phase") in ("low", "transition", "high")


def test_adaptive_k_shows_where_the_trackers_k_went(page):
    assert "k, mean" not in page.inner_text("#metrics")  # one k for all: nothing to show
    page.get_by_role("button", name="adaptive_k", exact=True).click()
    page.get_by_role("button", name="Reset", exact=True).click()
    page.wait_for_function("document.querySelector('#metrics').innerText.includes('k, mean')")
    assert "10.0 (10..10)" in page.inner_text("#metrics")  # every tracker starts at k = 10
