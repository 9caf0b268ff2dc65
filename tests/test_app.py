"""The dashboard in a real browser: ``solara run app.py`` driven by headless Chromium.

These tests never skip: the dashboard is the project's front door, so a missing Chromium
or Playwright is a failure (``make test`` installs Chromium; see scripts/setup.sh).
Every request that does not go to this machine is aborted, so they also prove the page
works offline. The server and the browser come from ``swarm_abm/dashboard/harness.py``, which
ends both however the tests end.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from xml.etree import ElementTree

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from playwright.sync_api import expect

from swarm_abm import Params, simulate
from swarm_abm.dashboard.export import read_header
from swarm_abm.dashboard.harness import READY_TIMEOUT_MS, chromium, open_tab, served
from swarm_abm.dashboard.warming import MESSAGE

pytestmark = pytest.mark.slow  # a browser and a server per module

TIMEOUT_MS = 30_000
"""Each action's wait once the page is ready; open_tab waits for the server's warm-up of the
compiled code (the page's #model-ready) with a timeout of its own, READY_TIMEOUT_MS."""


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """``solara run app.py`` on a free loopback port, stopped after the module's tests."""
    log = tmp_path_factory.mktemp("server") / "solara.log"  # kept for a failing run
    with served("app.py", log=log) as (url, _process):
        yield url


@pytest.fixture(scope="module")
def browser():
    with chromium() as launched:
        yield launched


@pytest.fixture
def page(server, browser):
    """A fresh tab (its own session) on the app, with every off-machine request aborted."""
    context, tab = open_tab(browser, server, TIMEOUT_MS)
    yield tab
    context.close()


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
    image = plt.imread(tmp_path / "dashboard.png")
    assert image.shape[0] >= 600 and image.shape[1] >= 800, "a page, not a fragment"
    colours = np.unique((image[..., :3] * 255).round().reshape(-1, 3), axis=0)
    assert len(colours) > 50, "a drawn page, not a blank one"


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
    # Not a wait for "nothing happens": a Step is answered after any frame still queued, so
    # two Steps that each add the same frame show that no play loop adds frames of its own.
    page.get_by_role("button", name="Step", exact=True).click()
    page.wait_for_function(f"document.querySelector('#step-count').innerText !== '{paused_at}'")
    frame = step_count(page) - paused_at
    page.get_by_role("button", name="Step", exact=True).click()
    page.wait_for_function(
        f"document.querySelector('#step-count').innerText !== '{paused_at + frame}'"
    )
    assert step_count(page) == paused_at + 2 * frame


def arena(tab, name: str) -> str:
    """A fact of the model drawn now (the arena's data-n, data-l, data-k, data-step)."""
    return tab.evaluate(f"document.querySelector('svg#arena')?.dataset.{name}")


def wait_arena(tab, name: str, value: str) -> None:
    tab.wait_for_function(f"document.querySelector('svg#arena')?.dataset.{name} === '{value}'")


def press(tab, slider: str, key: str) -> None:
    """A key pressed on a slider's thumb, as a keyboard user would."""
    thumb = tab.locator(f"#{slider} [role=slider]")
    thumb.focus()
    thumb.press(key)


def test_page_title_names_the_project(page):
    assert page.title() == "swarm_abm: search and track"


def test_changing_n_and_reset_draws_that_many_trackers(page):
    set_input(page, "N, trackers", "17")
    page.get_by_role("button", name="Reset", exact=True).click()
    wait_arena(page, "n", "17")
    assert tracker_count(page) == 17
    assert step_count(page) == 0


def test_each_slider_changes_the_model_from_the_keyboard(page):
    press(page, "slider-N", "ArrowRight")
    wait_arena(page, "n", "51")
    assert tracker_count(page) == 51
    expect(page.locator("#slider-N .number-caption")).to_have_text("N, trackers = 51")
    expect(page.locator("#slider-L")).to_contain_text("rho = N / L^2 = 0.05667")  # 51 / 30^2
    press(page, "slider-L", "ArrowLeft")  # log scale: 10^1.47
    wait_arena(page, "l", "29.5")
    expect(page.locator("#slider-L")).to_contain_text("rho = N / L^2 = 0.0586")
    press(page, "slider-L", "End")
    wait_arena(page, "l", "1000")
    press(page, "slider-k", "ArrowLeft")
    wait_arena(page, "k", "9")
    press(page, "slider-k", "End")  # k's slider ends at N - 1
    wait_arena(page, "k", "50")
    press(page, "slider-N", "Home")  # N = 2: k follows, to 1
    wait_arena(page, "n", "2")
    assert arena(page, "k") == "1"
    assert page.locator(".input-error").count() == 0


def test_an_exact_value_can_still_be_typed(page):
    set_input(page, "L, arena width", "23.75")
    wait_arena(page, "l", "23.75")
    expect(page.locator("#slider-L .number-caption")).to_have_text("L, arena width = 23.75")
    set_input(page, "k, neighbours", "3")
    wait_arena(page, "k", "3")


def test_k_is_kept_below_n(page):
    set_input(page, "N, trackers", "5")
    wait_arena(page, "n", "5")
    assert arena(page, "k") == "4"
    expect(page.locator("#slider-k")).to_contain_text("1..4")
    assert page.locator(".input-error").count() == 0


LABELS = {
    "N": "N, trackers",
    "L": "L, arena width",
    "k": "k, neighbours",
    "memory": "memory, steps",
    "v_target": "target speed",
    "seed": "seed (blank: random)",
}
"""Each typed input's field label, by the input's name."""


def shown(tab) -> dict:
    """What the page shows of the model and the inputs: the arena's N, L and k, each slider's
    caption and position, each field's text."""
    return {
        "arena": [arena(tab, name) for name in ("n", "l", "k")],
        "captions": tab.locator(".number-caption").all_inner_texts(),
        "sliders": [
            tab.locator(f"#slider-{name} [role=slider]").get_attribute("aria-valuenow")
            for name in ("N", "L", "k", "memory", "v_target")
        ],
        "fields": {name: tab.get_by_label(label).input_value() for name, label in LABELS.items()},
    }


def watch_models(tab) -> None:
    """Record in ``window.models`` each model the arena draws (its N, L and k), once each."""
    tab.evaluate(
        """() => {
            window.models = [];
            const seen = () => {
                const d = document.querySelector("svg#arena")?.dataset;
                const now = d && [d.n, d.l, d.k].join(",");
                if (now && now !== window.models.at(-1)) window.models.push(now);
            };
            seen();
            new MutationObserver(seen).observe(document.body, {
                childList: true, subtree: true, attributes: true
            });
        }"""
    )


def type_in(tab, label: str, text: str) -> None:
    """Type ``text`` into a field as a person does: one key every 150 ms, then Enter."""
    field = tab.get_by_label(label)
    field.click()
    field.press("Control+a")
    field.press_sequentially(text, delay=150)
    assert field.input_value() == text, f"{label}: the field lost what was typed"
    field.press("Enter")


@pytest.mark.parametrize("playing", [False, True], ids=["paused", "playing"])
def test_what_is_typed_while_a_curve_computes_is_what_the_model_gets(page, playing):
    # k = 7 has no shipped curve: one computes, a render of the page at each of its 20
    # densities (a tenth of a second apart, for small N). Each new N or k starts another, so
    # each value is typed while one computes, renders landing between its keys.
    set_input(page, "k, neighbours", "7")
    wait_arena(page, "k", "7")
    page.wait_for_selector(".curve-computing", state="attached")
    if playing:
        page.get_by_role("button", name="Play", exact=True).click()
    watch_models(page)
    for label, name, text in (
        ("N, trackers", "n", "37"),
        ("L, arena width", "l", "30.05"),
        ("k, neighbours", "k", "29"),
    ):
        type_in(page, label, text)
        wait_arena(page, name, text)
    # each committed value built one model, and nothing else was ever built
    assert page.evaluate("window.models") == [
        "50,30,7",
        "37,30,7",
        "37,30.05,7",
        "37,30.05,29",
    ]
    assert page.locator(".input-error").count() == 0


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("N", "0", "N: got 0, expected an integer >= 2"),
        ("N", "abc", "N: got 'abc', expected a whole number"),
        ("L", "5000", "L: got 5000, expected at most 1000 in the dashboard"),
        ("L", "0.5", "L: got 0.5, expected a number > 2 * wall_margin"),
        ("k", "50", "k: got 50, expected an integer in 1..N-1 = 1..49"),
        ("seed", "abc", "seed: got 'abc', expected a whole number >= 0"),
    ],
    ids=["N=0", "N=abc", "L=5000", "L=0.5", "k=50", "seed=abc"],
)
def test_a_bad_value_is_shown_beside_its_field_and_the_swarm_plays_on(page, name, text, message):
    before = shown(page)
    page.get_by_role("button", name="Play", exact=True).click()
    set_input(page, LABELS[name], text)
    block = page.locator(".swarm-input", has=page.get_by_label(LABELS[name]))
    expect(block.locator(".input-error")).to_contain_text(message)
    assert page.locator(".input-error").count() == 1
    # the last valid swarm stays drawn and running
    steps = step_count(page)
    page.wait_for_function(f"Number(document.querySelector('#step-count').innerText) > {steps}")
    assert tracker_count(page) == 50
    # the field keeps what was typed; nothing else changes, and the captions, the sliders and
    # the arena show the model's values
    after = shown(page)
    assert after["fields"].pop(name) == text
    before["fields"].pop(name)
    assert after == before
    assert "Traceback" not in page.inner_text("body")
    # a good value then clears the message and is applied
    good = {"N": "20", "L": "25", "k": "3", "seed": "7"}[name]
    set_input(page, LABELS[name], good)
    expect(page.locator(".input-error")).to_have_count(0)
    if name == "seed":
        expect(page.get_by_text("seed 7", exact=True)).to_be_visible()
    else:
        wait_arena(page, name.lower(), good)
    page.get_by_role("button", name="Pause", exact=True).click()


def test_a_teaching_button_sets_the_defaults_and_its_own_controls(page):
    active = re.compile(r"\bv-item--active\b")
    page.get_by_role("button", name="reference", exact=True).click()
    expect(page.get_by_label(LABELS["memory"])).to_have_value("20")
    page.get_by_role("button", name="Baseline (L = 20)").click()
    wait_arena(page, "l", "20")
    # expect() retries: the controls may be redrawn after the arena
    expect(page.get_by_label("L, arena width")).to_have_value("20.0")
    expect(page.get_by_role("button", name="baseline", exact=True)).to_have_class(active)
    # back on the defaults (the kfamily preset: memory 0), whatever preset was chosen before
    expect(page.get_by_role("button", name="kfamily", exact=True)).to_have_class(active)
    expect(page.get_by_label(LABELS["memory"])).to_have_value("0")
    page.wait_for_selector("svg#phase-diagram", state="attached")


def test_each_tab_has_its_own_model(page, server, browser):
    other_context, other = open_tab(browser, server, TIMEOUT_MS)
    try:
        page.get_by_role("button", name="Step", exact=True).click()
        page.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
        frame = step_count(page)
        # The other tab's own Step is answered after anything the first tab's could have sent
        # it: if the models were shared it would show two frames, not one.
        other.get_by_role("button", name="Step", exact=True).click()
        other.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
        assert step_count(other) == frame
        assert step_count(page) == frame
    finally:
        other_context.close()


def test_two_tabs_play_at_once_each_its_own_model(page, server, browser):
    other_context, other = open_tab(browser, server, TIMEOUT_MS)
    try:
        set_input(other, "N, trackers", "17")
        wait_arena(other, "n", "17")
        for tab in (page, other):
            tab.get_by_role("button", name="Play", exact=True).click()
        before = step_count(page), step_count(other)
        for tab, start in zip((page, other), before, strict=True):
            tab.wait_for_function(
                f"Number(document.querySelector('#step-count').innerText) >= {start + 50}"
            )
        assert tracker_count(page) == 50 and tracker_count(other) == 17
        for tab in (page, other):
            tab.get_by_role("button", name="Pause", exact=True).click()
    finally:
        other_context.close()


def test_the_curve_of_new_settings_shows_its_progress(page):
    # A MutationObserver set up before the input changes records every progress shown (a
    # curve of some seconds: N = 40 is not shipped, 20 densities x 10,000 steps).
    page.wait_for_selector("svg#phase-diagram", state="attached")  # the shipped curve is up
    page.evaluate(
        """() => {
            window.progress = [];
            window.spinnerText = "";
            new MutationObserver(() => {
                const bar = document.querySelector(".curve-computing");
                if (!bar) return;
                window.spinnerText = bar.innerText;
                window.progress.push(Number(bar.dataset.done));
            }).observe(document.body, {
                childList: true, subtree: true, characterData: true, attributes: true
            });
        }"""
    )
    set_input(page, "N, trackers", "40")
    page.wait_for_function("window.spinnerText.includes('N=40')")
    page.wait_for_selector("svg#phase-diagram #rho-marker", state="attached", timeout=120_000)
    assert "of 20 densities" in page.evaluate("window.spinnerText")
    progress = page.evaluate("window.progress")
    assert progress == sorted(progress), "the progress went back"
    assert any(0 < done < 20 for done in progress), progress
    assert page.locator("svg#phase-diagram circle.curve-point").count() == 20
    assert page.inner_text("#phase") in ("low", "transition", "high")


def test_adaptive_k_shows_where_the_trackers_k_went(page):
    assert "k, mean" not in page.inner_text("#metrics")  # one k for all: nothing to show
    page.get_by_role("button", name="adaptive_k", exact=True).click()
    page.get_by_role("button", name="Reset", exact=True).click()
    page.wait_for_function("document.querySelector('#metrics').innerText.includes('k, mean')")
    assert "10.0 (10..10)" in page.inner_text("#metrics")  # every tracker starts at k = 10
    assert page.locator("#metrics svg.k-histogram").get_attribute("data-trackers") == "50"


def test_losing_half_the_swarm_halves_the_trackers_and_the_density(page):
    rho = float(page.inner_text("#rho-now"))
    page.get_by_role("button", name="Lose half the swarm").click()
    page.wait_for_function("document.querySelector('svg#arena').dataset.n === '25'")
    assert tracker_count(page) == 25
    assert float(page.inner_text("#rho-now")) == pytest.approx(rho / 2, rel=1e-3)
    page.get_by_role("button", name="Step", exact=True).click()  # and the smaller swarm runs
    page.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
    assert tracker_count(page) == 25 and page.page_errors == []


def test_widening_the_arena_halves_the_density_and_the_arena_follows(page):
    rho = float(page.inner_text("#rho-now"))
    width = float(page.locator("svg#arena").get_attribute("data-l"))
    page.get_by_role("button", name="Widen the arena").click()
    page.wait_for_function(f"Number(document.querySelector('svg#arena').dataset.l) > {width}")
    wall = page.locator("svg#arena rect.wall")
    assert float(wall.get_attribute("width")) == pytest.approx(width * 2**0.5, rel=1e-3)
    assert float(page.inner_text("#rho-now")) == pytest.approx(rho / 2, rel=1e-3)
    assert float(page.inner_text("#width-now")) == pytest.approx(width * 2**0.5, rel=1e-3)
    assert tracker_count(page) == 50
    page.get_by_role("button", name="Step", exact=True).click()  # and the swarm runs on
    page.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
    assert tracker_count(page) == 50 and page.page_errors == []


def download(tab, label: str, folder: Path) -> Path:
    """Click a download button; the file the browser saves, under the name it suggests."""
    with tab.expect_download() as info:
        tab.get_by_role("button", name=label, exact=True).click()
    path = folder / info.value.suggested_filename
    info.value.save_as(path)
    return path


def step_to(tab, steps: int) -> None:
    tab.get_by_role("button", name="Step", exact=True).click()
    tab.wait_for_function(f"document.querySelector('#step-count').innerText === '{steps}'")


def test_the_runs_table_downloads_as_csv_that_simulate_reproduces(page, tmp_path):
    set_input(page, "L, arena width", "10")  # dense: Xi > 0 within a few frames
    wait_arena(page, "l", "10")
    step_to(page, 10)  # a frame is 10 steps
    step_to(page, 20)
    page.get_by_role("button", name="Lose half the swarm").click()
    wait_arena(page, "n", "25")
    step_to(page, 30)
    path = download(page, "Data (CSV)", tmp_path)
    assert path.name == "swarm_abm_N50_L10_k10_seed1.csv"
    rows = pd.read_csv(path, comment="#")
    assert rows.step.tolist() == [10, 20, 30]  # one row per frame run
    header = read_header(path.read_text())
    assert header["seed"] == 1 and page.get_by_text("seed 1", exact=True).count() == 1
    params = Params(**header["params"])
    assert (params.N, params.L, params.k, params.failure_step) == (50, 10.0, 10, 20)
    assert header["drops"] == [{"step": 20, "lost": 25}]
    again = simulate(params, 30, header["seed"], header["engine"])
    last = rows.iloc[-1]
    assert last["xi"] > 0
    for name in ("xi", "theta", "rho_local"):
        assert again[name] == pytest.approx(last[name], rel=1e-12, abs=0), name


def test_the_phase_diagram_and_the_landscape_download_as_svg_documents(page, tmp_path):
    page.wait_for_selector("svg#phase-diagram", state="attached")  # its curve is shipped
    step_to(page, 10)  # a live Xi: the diagram's dot (none before the first step)
    for label, panel, dot in (
        ("Phase diagram (SVG)", "phase-diagram", "live-marker"),
        ("Landscape (SVG)", "landscape", "landscape-live"),
    ):
        path = download(page, label, tmp_path)
        assert path.name == f"swarm_abm_N50_L30_k10_seed1_{panel.replace('-', '_')}.svg"
        root = ElementTree.parse(path).getroot()
        svg = "{http://www.w3.org/2000/svg}"
        assert root.tag == svg + "svg" and root.get("id") == panel
        assert len(root) > page.locator(f"svg#{panel} > *").count()  # all the page draws, ...
        assert root.find(f"{svg}circle[@id='{dot}']") is not None  # ... and the live dot


def test_the_installed_command_serves_the_page_without_app_py(browser, tmp_path):
    command = [str(Path(sys.executable).with_name("swarm-dashboard"))]
    with served(command=command, cwd=tmp_path, log=tmp_path / "solara.log") as (url, _):
        context, tab = open_tab(browser, url, TIMEOUT_MS)
        try:
            assert tab.locator("svg#arena circle.tracker").count() == 50
            assert tab.title() == "swarm_abm: search and track"
        finally:
            context.close()


def test_a_cold_cache_says_it_is_compiling_then_steps(browser, tmp_path):
    # An empty compile cache: the server's warm-up compiles (tens of seconds), and the page
    # says so, with Play and Step disabled, until it is done.
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    with served(log=tmp_path / "solara.log", env=env) as (url, _):
        context, tab = open_tab(browser, url, TIMEOUT_MS, wait_ready=False)
        try:
            tab.wait_for_selector(".model-compiling", timeout=READY_TIMEOUT_MS)
            assert MESSAGE in tab.inner_text(".model-compiling")
            expect(tab.get_by_role("button", name="Step", exact=True)).to_be_disabled()
            expect(tab.get_by_role("button", name="Play", exact=True)).to_be_disabled()
            tab.wait_for_selector("#model-ready", state="attached", timeout=READY_TIMEOUT_MS)
            assert tab.locator(".model-compiling").count() == 0
            tab.get_by_role("button", name="Step", exact=True).click()
            tab.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
            assert tab.page_errors == []
        finally:
            context.close()


def in_view(tab, selector: str) -> bool:
    """Whether the element is inside the viewport as the page stands (no scrolling), and not
    covered (by the settings' sheet, say) at the middle of its top, centre and bottom."""
    element = tab.locator(selector).first
    box, view = element.bounding_box(), tab.viewport_size
    return (
        box is not None
        and box["x"] >= 0
        and box["y"] >= 0
        and box["x"] + box["width"] <= view["width"] + 0.5
        and box["y"] + box["height"] <= view["height"] + 1
        and element.evaluate(
            """e => { const r = e.getBoundingClientRect(), x = r.left + r.width / 2;
            return [r.top + 3, r.top + r.height / 2, r.bottom - 3].every(y => {
                const top = document.elementFromPoint(x, y);
                return top !== null && (e.contains(top) || top.contains(e)); }); }"""
        )
    )


def test_on_a_phone_it_opens_on_the_swarm_and_play_runs_it(server, browser):
    context, tab = open_tab(browser, server, TIMEOUT_MS, viewport={"width": 390, "height": 844})
    try:
        # the swarm first: Play, the arena (as wide as the screen at most) and Xi in view
        for selector in ("button.play-button", "svg#arena", "td:text('Xi (tracking performance)')"):
            assert in_view(tab, selector), selector
        settings = tab.get_by_label("N, trackers")
        expect(settings).to_be_hidden()
        # Play is pressed as a finger would: a click that lands on it, nothing over it
        tab.get_by_role("button", name="Play", exact=True).click()
        tab.wait_for_function("Number(document.querySelector('#step-count').innerText) >= 20")
        tab.get_by_role("button", name="Pause", exact=True).click()
        # the settings a tap away, and away again
        tab.get_by_role("button", name="Settings", exact=True).click()
        expect(settings).to_be_visible()
        set_input(tab, "N, trackers", "12")
        wait_arena(tab, "n", "12")
        tab.get_by_role("button", name="Hide settings", exact=True).click()
        expect(settings).to_be_hidden()
        assert tab.page_errors == []
    finally:
        context.close()


def test_on_a_phone_a_slider_moved_in_the_open_settings_shows_its_effect_in_view(server, browser):
    context, tab = open_tab(browser, server, TIMEOUT_MS, viewport={"width": 390, "height": 844})
    try:
        tab.get_by_role("button", name="Settings", exact=True).click()
        expect(tab.get_by_label("N, trackers")).to_be_visible()
        for slider in ("slider-N", "slider-L", "slider-k", "slider-v_target"):
            tab.locator(f"#{slider}").scroll_into_view_if_needed()  # within the sheet
            assert in_view(tab, f"#{slider}"), slider
            assert in_view(tab, "svg#arena"), f"the arena is out of view beside {slider}"
        # N's slider is logarithmic, as L's: one key press is 2.3 %, 50 -> 51, then 52
        expect(tab.locator("#slider-N")).to_contain_text("2..1000, log scale")
        press(tab, "slider-N", "ArrowRight")
        wait_arena(tab, "n", "51")
        press(tab, "slider-N", "ArrowRight")
        wait_arena(tab, "n", "52")
        assert tracker_count(tab) == 52
        assert in_view(tab, "svg#arena") and in_view(tab, "#slider-N")  # seen as it moved
        press(tab, "slider-L", "ArrowLeft")
        wait_arena(tab, "l", "29.5")
        assert in_view(tab, "svg#arena")
        tab.get_by_role("button", name="Hide settings", exact=True).click()
        expect(tab.get_by_label("N, trackers")).to_be_hidden()
        assert tab.page_errors == []
    finally:
        context.close()


def test_on_a_tablet_the_settings_sit_beside_the_swarm(server, browser):
    context, tab = open_tab(browser, server, TIMEOUT_MS, viewport={"width": 820, "height": 1180})
    try:
        expect(tab.get_by_label("N, trackers")).to_be_visible()
        expect(tab.get_by_role("button", name="Settings", exact=True)).to_be_hidden()
        for selector in ("button.play-button", "svg#arena"):
            assert in_view(tab, selector), selector
        settings = tab.locator("#settings").bounding_box()
        arena = tab.locator("svg#arena").bounding_box()
        assert settings["x"] + settings["width"] <= arena["x"], "beside, not over it"
        tab.get_by_role("button", name="Step", exact=True).click()
        tab.wait_for_function("document.querySelector('#step-count').innerText !== '0'")
    finally:
        context.close()


def test_the_landscape_panel_shows_the_map_of_n_and_the_predicted_ridge_without_one(page):
    page.wait_for_selector("svg#landscape", state="attached")
    page.wait_for_selector("#landscape-live", state="attached")  # laid over the map
    assert page.locator("svg#landscape").get_attribute("data-n") == "50"
    assert page.locator("svg#landscape rect.cell").count() > 100  # drawn at once, shipped
    assert page.locator("svg#landscape polyline.ridge").count() == 1
    set_input(page, "N, trackers", "37")
    page.get_by_role("button", name="Reset", exact=True).click()
    # A new N rebuilds the model and its curves: on a loaded machine that can take longer
    # than an action's 30 s, so these waits end at their event with the warm-up's bound.
    page.wait_for_selector(
        "svg#landscape.predicted[data-n='37']", state="attached", timeout=READY_TIMEOUT_MS
    )
    assert page.locator("svg#landscape polyline.ridge.predicted").count() == 1
    assert "PREDICTED" in page.locator("svg#landscape").text_content()


def test_after_a_predicted_ridge_the_panel_shows_a_shipped_map_again(page):
    set_input(page, "N, trackers", "37")
    page.get_by_role("button", name="Reset", exact=True).click()
    page.wait_for_selector(
        "svg#landscape.predicted[data-n='37']", state="attached", timeout=READY_TIMEOUT_MS
    )
    set_input(page, "N, trackers", "20")
    page.get_by_role("button", name="Reset", exact=True).click()
    page.wait_for_selector("svg#landscape[data-n='20']", state="attached", timeout=120_000)
    assert page.locator("#landscape-live").count() == 1
