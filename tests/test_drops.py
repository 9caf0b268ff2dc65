"""The density-drops study: its points on the map, its numbers, its figure and report."""

import dataclasses
import math
import os
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import script

from swarm_abm import Params, analysis, drops, figures, landscape, model, paper, report, sweep

ROOT = Path(__file__).resolve().parents[1]
DOCS_RIDGE = ROOT / "docs" / "landscape" / "landscape_ridge.csv"


def test_the_shipped_maps_ridge_is_the_ridge_of_the_landscapes_report():
    shipped = landscape.shipped_ridge()
    docs = pd.read_csv(DOCS_RIDGE)
    both = shipped.merge(docs, on=["N", "L"], suffixes=("", "_docs"))
    assert len(both) == len(docs) == len(shipped)
    assert (both["k_star"] == both["k_star_docs"]).all()
    assert np.allclose(both["xi_star"], both["xi_star_docs"], rtol=0, atol=1e-9)


def test_k_star_is_read_off_the_ridge_at_a_point_between_two_and_beyond_the_ends():
    ridge = pd.DataFrame({"N": [30] * 3, "rho": [0.01, 0.02, 0.04], "k_star": [20, 10, 4]})
    assert landscape.k_star_at(ridge, 30, 0.02) == (10, "map")
    assert landscape.k_star_at(ridge, 30, 0.02 * (1 + 1e-12)) == (10, "map")  # to 1e-9
    # halfway in log rho between 0.01 and 0.02: (20 + 10) / 2
    assert landscape.k_star_at(ridge, 30, math.sqrt(0.01 * 0.02)) == (15, "interpolated")
    assert landscape.k_star_at(ridge, 30, 0.03)[1] == "interpolated"
    assert landscape.k_star_at(ridge, 30, 0.001) == (20, "nearest end")
    assert landscape.k_star_at(ridge, 30, 0.5) == (4, "nearest end")
    with pytest.raises(ValueError, match="N: got 40"):
        landscape.k_star_at(ridge, 40, 0.02)
    one = ridge[ridge["rho"] == 0.02]  # a ridge of one density: its k* either side
    assert landscape.k_star_at(one, 30, 0.01) == (10, "nearest end")
    assert landscape.k_star_at(one, 30, 0.04) == (10, "nearest end")


@pytest.mark.parametrize("drop", paper.DROPS)
def test_after_each_drop_the_swarm_is_at_a_point_of_the_map(drop):
    docs = pd.read_csv(DOCS_RIDGE)
    points = paper.drop_points(drop)
    assert [p.rho_after for p in points] == paper.landscape_transition(points[0].N_after)
    for p in points:
        changes = {"failure_step": 10} if drop == "loss" else {"expand_step": 10}
        after = Params(N=p.N, L=p.L, **changes).after_drop
        assert after.N == p.N_after == paper.DROPS[drop][1]
        assert p.L_after == paper.landscape_width(p.N_after, p.rho_after)
        if drop == "loss":
            assert after.L == p.L_after  # the same arena: exactly the map's point
        else:
            assert after.L == pytest.approx(p.L_after, rel=1e-11)
        assert after.rho == pytest.approx(p.rho / 2, rel=1e-11)  # the density halves
        star = docs[(docs["N"] == p.N_after) & np.isclose(docs["L"], p.L_after, rtol=1e-9)]
        assert len(star) == 1 and p.k_after == star["k_star"].iloc[0]
        assert p.k_before_read in ("map", "interpolated", "nearest end")
        assert 1 <= p.k_before <= p.N - 1


def test_the_drops_figure_compares_both_fixed_k_and_every_adapting_strategy():
    runs = paper.figure_runs(["drops"], quick=True, steps=1000)
    kinds = {(r.params.N, r.params.failure_step, r.params.expand_step) for r in runs}
    assert kinds == {(40, 500, None), (50, None, 500)}
    assert {r.params.strategy for r in runs} == {"adaptive", *paper.LANDSCAPE_ADAPTING}
    assert {r.params.k for r in runs if r.params.strategy != "adaptive"} == {10}
    assert {r.params.expand_factor for r in runs if r.params.expand_step} == {math.sqrt(2)}
    for drop in paper.DROPS:
        for p in paper.drop_points(drop):
            fixed = {
                r.params.k for r in runs if r.params.L == p.L and r.params.strategy == "adaptive"
            }
            assert fixed in (set(), {p.k_before, p.k_after})  # quick: some densities left out
    assert len({r.params.L for r in runs}) == 2 * 13
    assert "drops" not in paper.DEFAULT_FIGURES
    assert [panel.drop for panel in paper.FIGURES["drops"].panels] == ["loss", "widening"]
    assert {panel.drop for panel in paper.FIGURES["landscape"].panels} == {None}


def test_recovery_is_the_first_window_from_which_the_running_xi_stays_near_its_level():
    ends = np.arange(1, 41) * 100  # 40 windows of 100 steps, the drop after step 1000
    xi = np.r_[np.full(10, 0.2), np.full(8, 0.3), np.full(22, 0.6)]
    level, steps, noise = drops.recovery_of(ends, xi, 1000)
    assert level == pytest.approx(0.6)
    assert steps == 800  # the first window of 0.6 starts 800 steps after the drop
    assert noise == pytest.approx(0.0, abs=1e-12)
    # A series that swings by more than the tolerance to the end never settles.
    swinging = np.r_[np.full(10, 0.2), np.tile([0.0, 1.0], 15)]
    assert drops.recovery_of(ends, swinging, 1000)[1] is None


def test_a_series_at_its_level_from_the_drop_recovers_in_no_steps_even_at_the_last_windows():
    ends = np.arange(1, 41) * 100
    flat = np.full(40, 0.6)
    assert drops.recovery_of(ends, flat, 0) == (pytest.approx(0.6), 0, pytest.approx(0.0))
    # Five windows after the drop are one running Xi (over 5 windows): recovered at once.
    assert drops.recovery_of(ends, flat, 3500) == (pytest.approx(0.6), 0, pytest.approx(0.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # four are too few, and said so without a numpy warning
        assert drops.recovery_of(ends, flat, 3600)[1:] == (
            None,
            pytest.approx(math.nan, nan_ok=True),
        )
    # One window 0.11 off is 0.022 off over five: recovery waits for it to leave the running Xi.
    spike = flat.copy()
    spike[15] += 0.11
    assert drops.recovery_of(ends, spike, 1000)[1] == 600
    spike[15] = 0.6 + 0.09  # 0.018 off over five: within the tolerance, no delay
    assert drops.recovery_of(ends, spike, 1000)[1] == 0
    at_the_bar = np.zeros(40)
    at_the_bar[15] = 0.1  # 0.02 off over five: exactly the tolerance, within it
    assert drops.recovery_of(ends, at_the_bar, 1000)[1] == 0


def test_the_running_xi_drawn_is_the_one_recovery_reads_and_is_none_for_too_few_windows():
    xi = np.r_[np.full(10, 0.2), np.linspace(0.2, 0.6, 10), np.full(20, 0.6)]
    means = [xi[j : j + drops.SMOOTH].mean() for j in range(len(xi) - drops.SMOOTH + 1)]
    assert drops.running(xi) == pytest.approx(means)
    assert drops.running(xi[: drops.SMOOTH - 1]).size == 0  # fewer windows than it averages
    ends = np.arange(1, 41) * 100
    level, steps, _ = drops.recovery_of(ends, xi, 1000)
    settled = np.abs(drops.running(xi[10:]) - level) <= drops.TOLERANCE
    assert steps == 100 * int(np.flatnonzero(~settled)[-1] + 1)


def test_the_noise_is_that_of_the_running_xi_over_the_last_half_after_the_drop():
    ends = np.arange(1, 41) * 100
    # 30 windows after the drop: 26 running Xi, the last 13 all over windows of 0.6
    xi = np.r_[np.full(10, 0.2), np.full(12, 0.4), np.full(18, 0.6)]
    _, steps, noise = drops.recovery_of(ends, xi, 1000)
    assert steps == 1200
    assert noise == pytest.approx(0.0, abs=1e-12)


def test_the_tables_run_in_order_of_drop_density_and_strategy_whatever_the_stores_order():
    point = ["rho_before", "N_before", "L_before", "N_after", "L_after", "k_before"]
    point += ["k_before_read", "k_after", "xi_star", "k_run"]
    keys = [(d, r, c) for d in ("widening", "loss") for r in (0.02, 0.01) for c in drops.FIXED]
    keys += [(d, 0.01, "adaptive_k") for d in ("widening", "loss")]
    rows = []
    for seed, (drop, rho, compared) in enumerate(keys):
        run = dict.fromkeys(point, 1) | {"drop": drop, "rho_after": rho, "compared": compared}
        # at rho' = 0.01 the shortfall is exactly the bar: within it
        xi_after, xi_star = (0.02, 0.04) if rho == 0.01 else (0.5, 1.0)
        run |= {"xi_before": 0.5, "xi_after": xi_after, "xi_star": xi_star, "theta_after": 1.0}
        run |= {"seed": seed}
        run |= {"steps": 4000, "drop_step": 2000}
        rows += [run | {sweep.WINDOWS_COLUMN: None}, run | {sweep.WINDOWS_COLUMN: [0.5] * 40}]
    runs = pd.DataFrame(rows).sample(frac=1, random_state=1)
    compared = drops.against_ridge(runs)[["drop", "rho_after", "compared"]]
    assert list(compared.itertuples(index=False, name=None)) == sorted(keys)
    recovered = drops.recovery(runs)
    assert [(r.drop, r.rho_after, r.compared) for r in recovered] == sorted(keys)
    with pytest.raises(dataclasses.FrozenInstanceError):
        recovered[0].steps = 0  # a recovery is read, never changed
    # The summary: the drops in order, each drop's strategies in the order given.
    strategies = ["k* before", "k* after", "adaptive_k"]
    summary = drops.summary(drops.against_ridge(runs), strategies)
    assert list(summary[["drop", "compared"]].itertuples(index=False, name=None)) == [
        (drop, name) for drop in ("loss", "widening") for name in strategies
    ]
    assert list(summary.columns) == [
        "drop", "compared", "densities", "xi_after", "xi_star", "shortfall", "worst",
        "worst_at", "within",
    ]  # fmt: skip
    assert (summary["within"] == 1).all()


def test_a_fixed_k_run_is_compared_as_the_k_star_it_runs_and_a_missing_run_is_left_out():
    planned = [r for r in paper.figure_runs(["drops"], steps=300) if not r.windows]
    stored = [r for r in planned if r.params != planned[0].params]  # the first point's not run
    table = pd.DataFrame([dataclasses.asdict(r.params) | {"seed": r.seed} for r in stored])
    table[sweep.WINDOWS_COLUMN] = None
    runs = drops.study_runs(table, steps=300)
    assert set(runs["seed"]) == {r.seed for r in stored}
    assert runs.index.equals(pd.RangeIndex(len(runs)))  # a row per run and way it is compared
    fixed = runs[runs["compared"].isin(drops.FIXED)]
    before = fixed["compared"] == drops.FIXED[0]
    assert before.any() and not before.all()
    assert (fixed["k_run"] == fixed["k_before"].where(before, fixed["k_after"])).all()


@pytest.fixture
def small_drops():
    """The drops figure at three of its densities per drop, as ``drops_test``."""
    name = "drops_test"
    panels = tuple(
        dataclasses.replace(panel, curves=panel.curves[::12])
        for panel in paper.FIGURES["drops"].panels
    )
    paper.FIGURES[name] = paper.Figure("Both drops, a test", panels, paper.KFAMILY_PRESET)
    yield name
    del paper.FIGURES[name]


def test_the_drops_study_runs_at_small_scale_and_writes_its_figures_and_report(
    small_drops, tmp_path
):
    name, steps = small_drops, 300
    runs = paper.figure_runs([name], steps=steps, seeds=2)
    store = sweep.Store(tmp_path / "runs.sqlite")
    table = sweep.sweep(runs, store, processes=1, progress=False, say=None)
    store.close()
    result = analysis.analyse(name, table, steps=steps)
    figures.draw(result, tmp_path)
    report.write_tables(result, tmp_path)
    written_report = report.write(tmp_path, {name: result}, {"T (steps)": steps})
    for stem in (name, f"{name}_recovery"):
        assert (tmp_path / f"{stem}.png").exists() and (tmp_path / f"{stem}.svg").exists()
    written = pd.read_csv(tmp_path / f"{name}.csv")
    assert set(written["drop"]) == set(paper.DROPS) and len(set(written["rho_after"])) == 6
    assert set(written["compared"]) == {*drops.FIXED, *paper.LANDSCAPE_ADAPTING}
    assert (written["n"] == 2).all()
    assert written["xi_after"].between(0, 1).all() and written["xi_star"].between(0, 1).all()
    assert np.allclose(written["shortfall"], written["xi_star"] - written["xi_after"])
    lines = report.figure_lines(result)
    assert any(line.startswith("| rho before | rho' after | k* before (read)") for line in lines)
    rows = [line for line in lines if line.startswith(("| loss |", "| widening |"))]
    per_drop = len(drops.FIXED) + len(paper.LANDSCAPE_ADAPTING)
    summary_rows = 2 * per_drop
    # recovery at the densities whose ridge is in the transition (at most 3 a drop)
    inside = written[written["xi_star"].between(0.1, 0.95, inclusive="left")]
    densities = [
        min(paper.RECOVERY_DENSITIES, inside_n or all_n)
        for inside_n, all_n in (
            (inside[inside["drop"] == d]["rho_after"].nunique(),
             written[written["drop"] == d]["rho_after"].nunique())
            for d in paper.DROPS
        )
    ]  # fmt: skip
    assert len(rows) == summary_rows + sum(densities) * per_drop
    assert all(line.endswith("| 2 | yes |") for line in rows[summary_rows:])  # the same runs
    assert "## drops_test: Both drops, a test" in written_report.read_text()


def _phase_sweep():
    return script("batch/phase_sweep.py", "phase_sweep")


def test_the_recovery_runs_are_planned_once_each_at_a_few_densities_per_drop():
    runs = paper.figure_runs(["drops"])
    windowed = [r for r in runs if r.windows]
    assert {r.windows for r in windowed} == {paper.RECOVERY_WINDOWS}
    whole = {(r.params, r.seed) for r in runs if not r.windows}
    assert {(r.params, r.seed) for r in windowed} <= whole  # the same runs, read in windows
    assert len({r.key for r in runs}) == len(runs)
    for drop, panel in zip(paper.DROPS, paper.FIGURES["drops"].panels, strict=True):
        widths = {r.params.L for r in windowed if r.params.N == paper.DROPS[drop][0]}
        assert len(widths) == paper.RECOVERY_DENSITIES
        assert widths <= set(panel.windowed)  # whose ridge after the drop is in the transition


def test_a_sweep_of_the_drops_stores_their_recovery_and_draw_only_runs_nothing(
    small_drops, tmp_path, monkeypatch, capsys
):
    phase_sweep = _phase_sweep()
    out = tmp_path / "drops"
    argv = ["--figure", small_drops, "--steps", "300", "--seeds", "2", "--out", str(out)]
    assert phase_sweep.main([*argv, "--processes", "1", "--no-progress"]) == 0
    store = sweep.Store(out / "runs.sqlite")
    table = store.table()
    store.close()
    planned = paper.figure_runs([small_drops], steps=300, seeds=2)
    windowed = table[table[sweep.WINDOWS_COLUMN].notna()]
    assert len(windowed) == sum(1 for r in planned if r.windows) > 0
    assert {len(w) for w in windowed[sweep.WINDOWS_COLUMN]} == {paper.RECOVERY_WINDOWS}
    # Drawn again: any run would be in this process (one core), and none is.
    (out / "report.md").unlink()
    monkeypatch.setattr(os, "cpu_count", lambda: 1)

    def no_run(*args, **kwargs):
        raise AssertionError("--draw-only ran the model")

    monkeypatch.setattr(model.SwarmModel, "__init__", no_run)
    assert phase_sweep.main([*argv, "--draw-only"]) == 0
    text = (out / "report.md").read_text()
    assert text.startswith("# Both drops, a test: report\n")  # the figure's own title
    recovered = [line for line in text.splitlines() if line.endswith("| 2 | yes |")]
    per_drop = len(drops.FIXED) + len(paper.LANDSCAPE_ADAPTING)
    densities = {(r.params.N, r.params.L) for r in planned if r.windows}
    assert len(recovered) == len(densities) * per_drop


def test_draw_only_on_a_drops_store_without_their_recovery_says_so_in_one_line(
    small_drops, tmp_path, capsys
):
    out = tmp_path / "drops"
    runs = paper.figure_runs([small_drops], steps=300)
    store = sweep.Store(out / "runs.sqlite")
    sweep.sweep([r for r in runs if not r.windows], store, 1, progress=False, say=None)
    store.close()
    argv = ["--figure", small_drops, "--steps", "300", "--out", str(out), "--draw-only"]
    with pytest.raises(SystemExit) as stopped:
        _phase_sweep().main(argv)
    assert stopped.value.code == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "read in windows (its recovery)" in error, error
    assert sorted(p.name for p in out.iterdir()) == ["runs.sqlite"]  # nothing drawn
