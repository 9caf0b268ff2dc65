"""The dashboard's pure parts, without a browser: settings, curves, drawing, the player."""

from __future__ import annotations

import gc
import io
import math
import re
import threading
import weakref
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pandas as pd
import pytest
from conftest import script

from swarm_abm import Params, SwarmModel, simulate, sweep
from swarm_abm.dashboard import curves
from swarm_abm.dashboard.__main__ import command
from swarm_abm.dashboard.curves import Curve, density_curve, shipped_curve
from swarm_abm.dashboard.drawing import (
    arena_svg,
    k_histogram_svg,
    line_plot_svg,
    live_marker_svg,
    metrics_html,
    phase_diagram_svg,
)
from swarm_abm.dashboard.export import read_header
from swarm_abm.dashboard.player import History, LiveWidget
from swarm_abm.dashboard.settings import (
    DEFAULTS,
    INPUT,
    TEACHING_PRESETS,
    build,
    changed,
    clamp_k,
    params_of,
    parse_seed,
    slider_position,
    slider_value,
    typed,
    with_preset,
)
from swarm_abm.paper import LOG10_WIDTHS, PAPER_WIDTHS, QUICK, curve_runs, curve_widths, thin
from swarm_abm.params import MODEL_VERSION

DOCS = Path(__file__).resolve().parents[1] / "docs"


def settings(**changes):
    return {**DEFAULTS, **changes}


# -- settings -------------------------------------------------------------------------------


def test_the_default_settings_are_the_packages_defaults():
    assert params_of(DEFAULTS) == Params()
    built = build(DEFAULTS)
    assert built.seed == 1
    assert built.model.params == Params()
    assert built.model.engine == "fast"


def test_settings_to_params():
    params = params_of(settings(N=20, L=12, k=3, strategy="baseline"))
    assert params == Params(N=20, L=12.0, k=3, strategy="baseline")
    paper = params_of(with_preset(settings(N=20, L=12, k=3, strategy="baseline"), "paper"))
    assert paper == Params.paper(N=20, L=12.0, k=3, strategy="baseline")
    back = with_preset(with_preset(settings(), "paper"), "kfamily")
    assert params_of(back) == Params()
    assert isinstance(params.L, float)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"N": 1001}, "N: got 1001, expected at most 1000 in the dashboard"),
        ({"L": 1500.0}, "L: got 1500, expected at most 1000 in the dashboard"),
        ({"memory": 201}, "memory: got 201, expected at most 200 in the dashboard"),
        # below the page's bounds, Params judges and words it
        ({"L": 0.5}, "L: got 0.5, expected a number > 2 * wall_margin"),
        ({"N": 5, "k": 5}, "k: got 5, expected an integer in 1..N-1 = 1..4"),
        ({"N": 1}, "N: got 1"),
        ({"preset": "nope"}, "preset: got 'nope'"),
    ],
)
def test_settings_out_of_bounds_give_a_message(changes, message):
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        build(settings(**changes))


def test_seed_parsing():
    assert parse_seed("") is None
    assert parse_seed("  ") is None
    assert parse_seed(" 7 ") == 7
    assert parse_seed("0") == 0
    for text in ("abc", "-1", "1.5"):
        with pytest.raises(ValueError, match=re.escape(f"seed: got {text!r}")):
            parse_seed(text)
    with pytest.raises(ValueError, match=r"^seed: got 'abc'"):
        build(settings(seed="abc"))


def test_a_blank_seed_draws_a_short_random_one():
    built = build(settings(seed=""))
    assert 0 <= built.seed < 1_000_000
    assert SwarmModel.from_params(Params(), seed=built.seed, engine="fast").rng.integers(
        1 << 30
    ) == built.model.rng.integers(1 << 30)


@pytest.mark.parametrize(
    ("k", "n", "expected"),
    [(10, 50, 10), (10, 5, 4), (0, 50, 1), (10, 2, 1), (10, 0, 1), (2000, 5000, 999)],
)
def test_k_is_clamped_to_1_to_n_minus_1(k, n, expected):
    assert clamp_k(k, n) == expected


@pytest.mark.parametrize(
    ("name", "text", "value"),
    [
        ("N", "37", 37),
        ("N", " 37 ", 37),
        ("L", "30.05", 30.05),
        ("L", "30", 30.0),
        ("seed", "", ""),
    ],
)
def test_a_typed_text_is_its_inputs_value(name, text, value):
    got = typed(INPUT[name], text)
    assert got == value and type(got) is type(value)


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("N", "abc", "N: got 'abc', expected a whole number"),
        ("N", "3.5", "N: got '3.5', expected a whole number"),
        ("k", "", "k: got '', expected a whole number"),
        ("L", "wide", "L: got 'wide', expected a number"),
    ],
)
def test_a_typed_text_that_is_no_number_gives_a_message(name, text, message):
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        typed(INPUT[name], text)


def test_a_valid_change_is_applied_and_a_new_n_takes_k_down_with_it():
    assert changed(DEFAULTS, "L", 23.75) == settings(L=23.75)
    assert changed(DEFAULTS, "N", 5) == settings(N=5, k=4)
    assert changed(settings(N=5, k=4), "N", 50) == settings(N=50, k=4)  # k stays where it was
    assert changed(DEFAULTS, "preset", "paper") == with_preset(DEFAULTS, "paper")


def test_a_teaching_button_sets_the_defaults_with_its_own_n_l_and_strategy():
    for name, chosen in TEACHING_PRESETS.items():
        params = params_of(chosen)
        own = {field: chosen[field] for field in ("N", "L", "strategy")}
        assert (params.memory, params.R_max) == (Params().memory, Params().R_max), name
        assert params == Params(**own), name
        assert build(chosen).seed == 1


@pytest.mark.parametrize(
    ("name", "value", "message"),
    [
        ("N", 0, "N: got 0, expected an integer >= 2"),
        ("N", 5000, "N: got 5000, expected at most 1000 in the dashboard"),
        ("L", 5000.0, "L: got 5000, expected at most 1000 in the dashboard"),
        # a k typed is judged as typed, not clamped to N - 1
        ("k", 50, "k: got 50, expected an integer in 1..N-1 = 1..49"),
        ("k", 0, "k: got 0, expected an integer in 1..N-1 = 1..49"),
        ("seed", "abc", "seed: got 'abc', expected a whole number >= 0"),
    ],
)
def test_a_change_to_invalid_settings_is_refused_with_a_message(name, value, message):
    before = dict(DEFAULTS)
    with pytest.raises(ValueError, match="^" + re.escape(message)):
        changed(DEFAULTS, name, value)
    assert before == DEFAULTS  # nothing changed, k neither


def test_the_log_slider_of_l_covers_the_papers_widths_in_round_values():
    spec = INPUT["L"]
    assert spec.scale == "log"
    low, high = slider_position(spec, spec.low), slider_position(spec, spec.high)
    assert low <= LOG10_WIDTHS[0] and high >= LOG10_WIDTHS[1]
    positions = np.round(np.arange(low, high + 1e-9, spec.step), 2)
    values = [slider_value(spec, p) for p in positions]
    assert values == sorted(set(values))  # every step is a different width
    assert [slider_position(spec, v) for v in values] == list(positions)  # and comes back
    assert slider_value(spec, 1.48) == 30.2


def test_the_log_slider_of_n_gives_the_papers_sizes_15_percent_of_its_track_in_whole_numbers():
    spec = INPUT["N"]
    assert spec.scale == "log"
    low, high = slider_position(spec, spec.low), slider_position(spec, spec.high)
    share = (slider_position(spec, 50) - slider_position(spec, 20)) / (high - low)
    assert 0.14 < share < 0.16 and slider_position(spec, 50) - low > 0.5 * (high - low)
    positions = np.round(np.arange(low, high + 1e-9, spec.step), 2)
    values = [slider_value(spec, p) for p in positions]
    assert all(isinstance(v, int) for v in values) and values[0] == 2 and values[-1] == 1000
    assert values == sorted(values)
    assert slider_value(spec, slider_position(spec, 50) + spec.step) == 51  # one key press


# -- curves ---------------------------------------------------------------------------------


def test_the_shipped_curves_are_found_for_the_default_settings_only():
    for strategy in ("adaptive", "baseline"):
        curve = shipped_curve(Params(strategy=strategy))
        assert curve is not None and len(curve) > 10
        assert (curve["strategy"] == strategy).all()
        assert (curve["N"] == 50).all() and (curve["k"] == 10).all()
        assert curve["rho"].is_monotonic_increasing
    # adaptive_k's constants do not change an adaptive run, so not its curve either
    assert shipped_curve(Params(theta_target=0.6)) is not None
    assert shipped_curve(Params(L=12.0)) is not None  # any L: the curve varies it
    assert shipped_curve(Params(N=40)) is None
    assert shipped_curve(Params(k=9)) is None
    assert shipped_curve(Params.paper()) is None


def test_the_shipped_curves_are_a_sweeps_runs_at_the_paper_widths():
    for strategy in ("adaptive", "adaptive_k"):
        curve = shipped_curve(Params(strategy=strategy))
        assert set(curve["L"]) <= set(PAPER_WIDTHS)
        steps = int(curve["steps"].iloc[0])
        runs = curve_runs(Params(strategy=strategy), len(curve), steps)
        assert sorted(curve["key"]) == sorted(run.key for run in runs)
        assert sorted(curve["seed"]) == sorted(run.seed for run in runs)
        assert (curve["replicate"] == 0).all()


def test_a_shipped_curve_is_not_computed():
    curve = density_curve(Params(L=12.0), progress=lambda done, total: pytest.fail("computed"))
    assert "shipped" in curve.source


@pytest.fixture
def small_curves(monkeypatch):
    """Curves of 3 densities x 50 steps, and an empty cache."""
    monkeypatch.setattr(curves, "PAGE_CURVE_DENSITIES", 3)
    monkeypatch.setattr(curves, "page_curve_steps", lambda n: 50)
    monkeypatch.setattr(curves, "_curves", {})


def test_a_curve_is_computed_with_its_progress_then_kept(small_curves):
    seen = []
    curve = density_curve(Params(N=7, k=3), progress=lambda done, total: seen.append((done, total)))
    assert seen == [(0, 3), (1, 3), (2, 3)]
    assert len(curve.points) == 3 and "wall_time" not in curve.points
    assert curve.points["rho"].is_monotonic_increasing
    assert (curve.points["steps"] == 50).all()
    assert "3 densities x 50 steps, computed here" in curve.source
    assert density_curve(Params(N=7, k=3, L=9.0), progress=lambda *a: pytest.fail()) is curve


def test_a_curve_point_is_the_stored_sweep_run_of_the_same_point(small_curves, tmp_path):
    params = Params(N=7, k=3, strategy="adaptive_k")
    curve = density_curve(params)
    # a sweep of the same points: the paper's widths (a quick sweep's are curve_widths(17)),
    # base seed 0, replicate 0, the same T
    widths = curve_widths(3)
    assert widths == [PAPER_WIDTHS[0], PAPER_WIDTHS[62], PAPER_WIDTHS[-1]]
    assert curve_widths(QUICK["widths"]) == thin(PAPER_WIDTHS, quick=True)
    runs = sweep.make_runs(sweep.expand({"L": widths}, base=params), seeds=1, steps=50)
    store = sweep.Store(tmp_path / "runs.sqlite")
    stored = sweep.sweep(runs, store, processes=1, progress=False, say=None)
    store.close()
    stored = stored.sort_values("rho", ignore_index=True)
    points = curve.points
    assert set(points["seed"]) == {sweep.run_seed(r.params, 0, 0) for r in runs}
    assert points["key"].tolist() == stored["key"].tolist()
    columns = [c for c in points.columns if c != "failure_step"]  # None here, NaN there
    pd.testing.assert_frame_equal(points[columns], stored[columns], check_dtype=False)
    assert stored["failure_step"].isna().all() and points["failure_step"].isna().all()


def test_a_cancelled_curve_stops_and_is_not_kept(small_curves):
    cancel = threading.Event()
    cancel.set()
    assert density_curve(Params(N=7, k=3), cancel) is None
    assert curves._curves == {}


# -- drawing --------------------------------------------------------------------------------


def count(svg: str, css_class: str) -> int:
    return len(re.findall(rf'class="{css_class}[ "]', svg))


def test_the_arena_draws_one_circle_per_tracker_and_the_target():
    model = SwarmModel(N=37, L=20.0, k=5, seed=3, engine="fast")
    model.advance(30)
    svg = arena_svg(model, None)
    assert count(svg, "tracker") == 37
    assert count(svg, "tracker track") + count(svg, "tracker explore") == 37
    assert count(svg, "tracker track") == int(model.swarm.tracking.sum())
    assert count(svg, "target") == 1 and count(svg, "link") == 0
    assert 'data-step="30"' in svg and 'data-n="37"' in svg


def test_the_links_go_to_the_trackers_k_nearest():
    model = SwarmModel(N=20, L=10.0, k=4, seed=1, engine="fast")
    svg = arena_svg(model, 3)
    assert count(svg, "link") == 4 and count(svg, "selected") == 1
    x = model.swarm.x
    others = np.argsort(np.hypot(*(x - x[3]).T))[1:5]
    for j in others:
        assert f'x2="{x[j, 0]:.3f}" y2="{-x[j, 1]:.3f}"' in svg


def test_under_adaptive_k_each_tracker_links_to_its_own_k():
    model = SwarmModel(N=20, L=10.0, k=4, seed=1, engine="fast", strategy="adaptive_k")
    model.swarm.k[:] = [7 if i == 2 else 2 for i in range(20)]
    assert count(arena_svg(model, 2), "link") == 7
    assert count(arena_svg(model, 5), "link") == 2


def test_a_line_plot_draws_its_finite_points():
    svg = line_plot_svg(
        "p", "Xi", np.array([10, 20, 30]), np.array([np.nan, 0.5, 1.0]), (0, 1), "#000"
    )
    points = re.search(r'class="series" points="([^"]*)"', svg).group(1)
    assert len(points.split()) == 2
    assert "series" not in line_plot_svg("p", "Xi", np.array([]), np.array([]), (0, 1), "#000")


def test_the_phase_diagram_marks_the_live_swarm():
    points = shipped_curve(Params())
    curve = Curve(points, "shipped")
    svg = phase_diagram_svg(curve, 0.05)
    assert count(svg, "curve-point") == len(points)
    assert svg.count('id="rho-marker"') == 1 and svg.endswith("</svg>")
    marker = live_marker_svg(curve, 0.05, 0.4)
    assert marker.count('id="live-marker"') == 1
    # the dot sits on the red line, at its Xi: the two share the diagram's coordinates
    x = re.search(r'id="rho-marker" x1="([^"]+)"', svg).group(1)
    assert re.search(r'id="live-marker" cx="([^"]+)"', marker).group(1) == x
    assert live_marker_svg(curve, 0.05, float("nan")) == ""


# -- the player -----------------------------------------------------------------------------


def test_history_stays_bounded_and_even_over_a_long_run():
    model = SwarmModel(N=10, L=10.0, k=3, seed=1, engine="fast")
    history = History(capacity=16)
    xi_at = {}  # the model's own Xi after each step, to check the kept points against
    for _ in range(1000):
        model.advance(1)
        history.record(model)
        xi_at[model.steps] = model.xi
    steps, xi = history.series("xi")
    assert 8 <= len(steps) < 16
    assert len(set(np.diff(steps))) == 1  # evenly spaced
    assert steps[-1] > 900  # ... over the whole run so far
    assert xi.tolist() == [xi_at[step] for step in steps]
    assert len(set(xi.tolist())) > 1


def test_the_live_widget_plays_frames_without_growing_the_datacollector():
    model = build(DEFAULTS).model
    widget = LiveWidget(model=model)
    rows = len(model.datacollector.model_vars["xi"])
    widget.vue_tick()  # paused: answers, does not step
    assert model.steps == 0 and widget.frame >= 1
    widget.playing = True
    widget.steps_per_frame = 5
    for _ in range(3):
        widget.vue_tick()
    assert model.steps == 15
    assert 'data-step="15"' in widget.arena
    assert '<span id="step-count">15</span>' in widget.metrics
    assert len(model.datacollector.model_vars["xi"]) == rows
    widget.playing = False  # paused: the plots catch up with the arena
    assert "15 steps" in widget.plots
    widget.model = build(DEFAULTS).model  # a new model: history and frame start again
    assert 'data-step="0"' in widget.arena and "series" not in widget.plots
    widget.close()


def test_a_closed_widget_lets_its_model_go():
    model = build(DEFAULTS).model
    freed = weakref.ref(model)
    widget = LiveWidget(model=model, playing=True)
    widget.vue_tick()
    del model
    widget.close()  # what solara does to every widget of a closed tab's session
    gc.collect()
    assert freed() is None


def test_the_installed_entry_serves_the_package_without_app_py():
    import swarm_abm.dashboard.app as app

    assert [route.path for route in app.routes] == ["/"]
    assert app.routes[0].component is app.Page
    assert command(["--port", "1"]) == [
        "solara",
        "run",
        "swarm_abm.dashboard.app",
        "--no-check-version",
        "--port",
        "1",
    ]


def test_the_arena_and_numbers_follow_a_swarm_that_lost_trackers():
    model = SwarmModel(N=30, L=15.0, k=5, seed=2, engine="fast")
    model.advance(20)
    model.remove_trackers(15)
    svg = arena_svg(model, 20)  # the selected tracker is gone: nothing is ringed
    assert count(svg, "tracker") == 15 and 'data-n="15"' in svg
    assert count(svg, "selected") == 0
    html = metrics_html(model, None)
    assert f'<span id="rho-now">{15 / 15.0**2:.4g}</span> (N = 15 left)' in html


def test_the_arena_and_numbers_follow_an_arena_that_widened():
    model = SwarmModel(N=30, L=15.0, k=5, seed=2, engine="fast")
    widget = LiveWidget(model=model)
    widget.widen_arena()
    width = 15.0 * math.sqrt(2)
    assert model.params.L == width and model.rho == pytest.approx(30 / 15.0**2 / 2)
    svg = widget.arena
    assert f'data-l="{width:g}"' in svg and count(svg, "tracker") == 30
    assert (
        f'<rect class="wall" x="{-width / 2:.4g}" y="{-width / 2:.4g}" width="{width:.4g}"' in svg
    )
    assert f'<span id="rho-now">{model.rho:.4g}</span> (L = <span id="width-now">{width:.4g}' in (
        widget.metrics
    )
    widget.close()


def test_under_adaptive_k_a_histogram_counts_every_trackers_k():
    model = SwarmModel(N=20, L=10.0, k=4, seed=1, engine="fast", strategy="adaptive_k")
    model.swarm.k[:] = [1] * 5 + [19] * 15
    svg = k_histogram_svg(model.swarm.k, 19)
    heights = [float(h) for h in re.findall(r'height="([0-9.]+)" fill', svg)]
    assert len(heights) == 2 and max(heights) == 36.0 and min(heights) == 12.0
    assert 'class="k-histogram" data-trackers="20"' in metrics_html(model, None)
    assert "k-histogram" not in metrics_html(SwarmModel(N=20, L=10.0, k=4, seed=1), None)


def test_the_curve_caption_names_the_memory_in_use_and_the_preset():
    baseline = Params.preset("reference", strategy="baseline")  # memory 20, unused
    shipped = density_curve(Params(strategy="baseline"))  # any curve: the caption is the model's
    widget = LiveWidget(model=SwarmModel(baseline, seed=1), curve=shipped)
    assert "baseline, no memory" in widget.caption and "preset reference" in widget.caption
    widget.model = SwarmModel(Params(k=12, memory=3), seed=1)  # (the caption's curve kept)
    assert "memory=3" in widget.caption and "custom settings" in widget.caption
    widget.close()


def test_a_plot_of_one_step_says_step():
    assert ">1 step<" in line_plot_svg("p", "Xi", np.array([1]), np.array([0.5]), (0, 1), "red")
    assert ">2 steps<" in line_plot_svg("p", "Xi", np.array([2]), np.array([0.5]), (0, 1), "red")


# -- downloads ------------------------------------------------------------------------------


def played(drops: tuple[str, ...] = (), frames: int = 3) -> LiveWidget:
    """A dense swarm (Xi > 0 soon) played ``frames`` frames of 5 steps, then each drop
    (a LiveWidget method) followed by as many frames again."""
    widget = LiveWidget(model=SwarmModel(N=12, L=6.0, k=4, seed=5, engine="fast"), seed=5)
    widget.playing, widget.steps_per_frame = True, 5
    for drop in ("", *drops):
        if drop:
            getattr(widget, drop)()
        for _ in range(frames):
            widget.vue_tick()
    return widget


def read_run(text: str) -> tuple[dict, pd.DataFrame]:
    return read_header(text), pd.read_csv(io.StringIO(text), comment="#")


def reproduces(params: Params, header: dict, row) -> bool:
    again = simulate(params, int(row.step), header["seed"], header["engine"])
    return all(
        again[name] == pytest.approx(getattr(row, name), rel=1e-12, abs=0)
        for name in ("xi", "theta", "rho_local")
    )


def test_the_runs_csv_is_its_plots_points_under_its_seed_and_params():
    widget = played()
    header, rows = read_run(widget.run_csv())
    assert list(rows.columns) == ["step", "xi", "theta", "rho_local"]
    assert rows.step.tolist() == [5, 10, 15] == widget.history.series("xi")[0].tolist()
    assert rows.xi.iloc[-1] > 0  # a dense swarm: something to reproduce
    assert (header["seed"], header["engine"], header["drops"]) == (5, "fast", [])
    assert header["model_version"] == MODEL_VERSION
    params = Params(**header["params"])
    assert params == widget.model.run_params
    assert all(reproduces(params, header, row) for row in rows.itertuples())
    widget.close()


@pytest.mark.parametrize(
    ("drop", "field"), [("lose_half", "failure_step"), ("widen_arena", "expand_step")]
)
def test_a_drop_made_on_the_page_is_in_the_csvs_params_and_reproduced(drop, field):
    widget = played((drop,))
    text = widget.run_csv()
    header, rows = read_run(text)
    params = Params(**header["params"])
    assert getattr(params, field) == 15 and rows.step.tolist() == [5, 10, 15, 20, 25, 30]
    assert header["drops"] == [widget.drops[0].json()]
    assert f"a row at a step up to 15: the same run without {field}" in text
    without = params.replace(**{field: None})
    for row in rows.itertuples():  # every row, before the drop and after it
        assert reproduces(params if row.step > 15 else without, header, row), row
    widget.close()


def test_only_the_first_of_two_drops_is_reproduced_and_the_csv_says_so():
    widget = played(("lose_half", "widen_arena"))
    text = widget.run_csv()
    header, rows = read_run(text)
    params = Params(**header["params"])
    assert (params.failure_step, params.expand_step) == (15, None)
    assert [d["step"] for d in header["drops"]] == [15, 30]
    assert "not a row after step 30, past a second density drop" in text
    assert all(reproduces(params, header, row) for row in rows.itertuples() if 15 < row.step <= 30)
    widget.close()


def test_a_drop_after_the_last_row_is_listed_but_not_in_the_params():
    widget = played()
    widget.lose_half()
    header = read_header(widget.run_csv())
    assert header["drops"] == [{"step": 15, "lost": 6}]
    assert Params(**header["params"]) == widget.model.run_params  # no failure_step: no row after it


@pytest.mark.parametrize(
    ("method", "dot"), [("diagram_svg", "live-marker"), ("landscape_svg", "landscape-live")]
)
def test_a_panels_svg_is_a_document_of_its_own_with_its_live_dot(method, dot):
    widget = played()
    widget.curve = density_curve(Params())  # any curve: the one shipped for the defaults
    text = getattr(widget, method)()
    assert text.startswith("<?xml")
    root = ElementTree.fromstring(text.encode())
    svg = "{http://www.w3.org/2000/svg}"
    assert root.tag == svg + "svg" and root.get("font-family") == "sans-serif"
    assert (root.get("width"), root.get("height")) == tuple(root.get("viewBox").split()[2:])
    assert root.find(f".//{svg}circle[@id='{dot}']") is not None  # drawn into it
    assert root.find(svg + "title").text  # its caption
    widget.close()


def python_blocks(page: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", page.read_text(), re.DOTALL)


def test_the_pages_recipe_reads_a_downloaded_csv_back_and_reproduces_its_last_row(
    tmp_path, monkeypatch
):
    widget = played(("lose_half",))
    (code,) = [c for c in python_blocks(DOCS / "dashboard.md") if "read_header" in c]
    name = re.search(r'Path\("([^"]+\.csv)"\)', code)[1]
    (tmp_path / name).write_text(widget.run_csv())
    monkeypatch.chdir(tmp_path)
    names: dict = {}
    exec(compile(code, "docs/dashboard.md (Downloads)", "exec"), names)
    last = names["rows"].iloc[-1]
    assert last["step"] == 30 and names["header"]["drops"] == [{"step": 15, "lost": 6}]
    for metric in ("xi", "theta", "rho_local"):
        assert names["again"][metric] == pytest.approx(last[metric], rel=1e-12, abs=0)
    widget.close()


def test_before_its_curve_the_phase_diagram_has_no_svg_to_offer():
    widget = LiveWidget(model=SwarmModel(seed=1), seed=1)
    assert widget.diagram_svg() == ""
    widget.close()


def test_the_solaraviz_example_of_the_dashboard_page_runs_and_renders():
    import solara

    (code,) = [c for c in python_blocks(DOCS / "dashboard.md") if "SolaraViz" in c]
    names: dict = {"__name__": "viz"}
    exec(compile(code, "docs/dashboard.md (SolaraViz)", "exec"), names)
    model = names["model"]
    solara.render(names["page"], handle_error=False)  # the space and the Xi plot drawn
    for _ in range(20):
        model.step()
    assert model.steps == 20 and 0 <= model.xi <= 1
    assert len(model.datacollector.get_model_vars_dataframe()["xi"]) == 21
    # the sliders' names are SwarmModel's own keyword arguments
    slider = {n: v for n, v in names["model_params"].items() if isinstance(v, dict)}
    other = SwarmModel(**{n: v["value"] for n, v in slider.items()}, L=30.0, seed=1)
    assert (other.params.N, other.params.k) == (50, 10)


IMPORT_EFFECTS = """
import importlib, json, sys, threading
import solara.server.settings as settings

SECTIONS = ("assets", "kernel", "main", "oauth", "search", "server", "session", "ssg",
            "state", "telemetry", "theme")


def state():
    values = {name: repr(sorted(vars(getattr(settings, name)).items())) for name in SECTIONS}
    return {"threads": {t.name for t in threading.enumerate()}, "settings": values}


effects = {}
for module in sys.argv[1:]:  # each in turn: what its import did, measured right after it
    before = state()
    importlib.import_module(module)
    after = state()
    effects[module] = {
        "changed": [n for n in SECTIONS if before["settings"][n] != after["settings"][n]],
        "new_threads": sorted(after["threads"] - before["threads"]),
    }
print(json.dumps(effects))
"""


def import_effects(*modules: str) -> dict:
    """For each module, imported in turn in one fresh interpreter: the solara settings
    sections its import changed and the threads it started."""
    import json
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-c", IMPORT_EFFECTS, *modules], capture_output=True, text=True,
        timeout=600,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout.strip().splitlines()[-1])


DASHBOARD = Path(__file__).parents[1] / "swarm_abm" / "dashboard"


def test_importing_any_dashboard_module_starts_no_thread_and_changes_no_server_setting():
    modules = [
        "swarm_abm.dashboard.harness",  # what the browser tests import first
        "swarm_abm.dashboard",
        *(f"swarm_abm.dashboard.{p.stem}" for p in sorted(DASHBOARD.glob("*.py"))),
    ]
    modules.remove("swarm_abm.dashboard.__init__")
    modules.remove("swarm_abm.dashboard.app")
    effects = import_effects(*dict.fromkeys(modules))
    assert len(effects) == len(list(DASHBOARD.glob("*.py"))) - 1
    assert effects == {m: {"changed": [], "new_threads": []} for m in effects}


def test_the_app_entry_point_sets_the_server_up_and_starts_the_warm_up():
    effects = import_effects("swarm_abm.dashboard.app")["swarm_abm.dashboard.app"]
    assert effects["changed"] == ["telemetry", "theme"]
    assert "warm-up" in effects["new_threads"]


def test_the_teaching_pictures_keep_a_colour_few_pixels_have():
    # Median cut gave the few tracking robots' orange away to the many greys and blues.
    from PIL import Image, ImageDraw, ImageFilter

    from swarm_abm.dashboard.drawing import TRACK_COLOUR

    bench = script("batch/bench_dashboard.py", "bench_dashboard")
    rng = np.random.default_rng(1)
    picture = Image.new("RGB", (600, 400), "white")
    draw = ImageDraw.Draw(picture)
    for grey in rng.integers(0, 256, 300):  # text and axes in every shade
        x, y = rng.integers(0, 580), rng.integers(0, 390)
        draw.rectangle((x, y, x + 20, y + 2), fill=(int(grey),) * 3)
    for x, y in rng.integers(0, 590, (300, 2)):  # the many exploring robots
        draw.ellipse((x, y % 390, x + 6, y % 390 + 6), fill="#1f77b4")
    for x, y in ((100, 100), (300, 200), (500, 300)):  # three tracking robots
        draw.ellipse((x, y, x + 6, y + 6), fill=TRACK_COLOUR)
    picture = picture.filter(ImageFilter.SMOOTH)  # a browser's antialiasing: many colours
    orange = np.array(Image.new("RGB", (1, 1), TRACK_COLOUR)).reshape(3).astype(int)

    def oranges(image):
        pixels = np.asarray(image.convert("RGB")).astype(int)
        return int((np.abs(pixels - orange).sum(axis=-1) <= 24).sum())

    assert oranges(picture) > 0
    assert oranges(bench.shrink(picture)) >= oranges(picture) // 2  # mostly kept, not lost
