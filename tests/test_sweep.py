import math
import os
import re
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from swarm_abm import Params, analysis, paper, simulate, sweep
from swarm_abm.metrics import SUMMARY

SCRIPT = Path(__file__).resolve().parents[1] / "batch" / "phase_sweep.py"
# A grid whose runs take long enough under the Mesa engine to be killed in the middle.
# Slow enough (a few seconds) that a kill after the first stored row lands mid-sweep.
SLOW_GRID = ["--N", "10", "--k", "3", "--L", *map(str, range(5, 17))]
SLOW_GRID += ["--steps", "2500", "--seeds", "1", "--engine", "mesa"]
PATIENT = ("--connect-timeout", "60")
SMALL_GRID = ["--N", "10", "16", "--k", "3", "5", "--L", "5", "9", "--steps", "300", "--seeds", "2"]


def cli(*args, **options):
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], capture_output=True, text=True, **options
    )


def start(*args):
    return subprocess.Popen(
        [sys.executable, str(SCRIPT), *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )


def stored_rows(path):
    if not path.exists():
        return 0
    try:
        with sqlite3.connect(path, timeout=10) as db:
            return db.execute("SELECT count(*) FROM runs").fetchone()[0]
    except sqlite3.OperationalError:  # the table is not created yet
        return 0


def wait_for_rows(path, minimum, process, timeout=120):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        # Whether it had ended before the rows were read: a sweep that stores its last rows
        # and exits between the two looks finished with rows missing otherwise.
        ended = process is not None and process.poll() is not None
        rows = stored_rows(path)
        if rows >= minimum:
            return rows
        assert not ended, "the sweep ended before storing a row"
        time.sleep(0.02)
    raise AssertionError(f"fewer than {minimum} rows after {timeout} s")


def group_alive(pgid):
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def wait_for_group_exit(pgid, timeout=20):
    deadline = time.monotonic() + timeout
    while group_alive(pgid):
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)
    return True


def grid_table(folder, *grid, processes="2", extra=()):
    out = folder / "runs.csv"
    result = cli("grid", *grid, "--out", str(out), "--processes", processes, *extra)
    assert result.returncode == 0, result.stderr
    return pd.read_csv(out)


# -- seeds, grids, runs -----------------------------------------------------------------


def test_run_seed_is_a_fixed_function_of_base_seed_params_and_replicate():
    p = Params.preset("reference", N=20, L=10.0, k=5)
    seed = sweep.run_seed(p, 0, 0)
    assert seed == 9144816292859172338  # the same on every machine and Python version
    assert sweep.run_seed(p, 1, 0) != seed
    assert sweep.run_seed(p, 0, 1) != seed
    assert sweep.run_seed(p.replace(k=6), 0, 0) != seed
    assert 0 <= seed < 2**63


def test_seeds_do_not_depend_on_the_order_of_the_runs():
    points = sweep.expand({"N": 20, "k": [3, 5], "L": [5.0, 8.0]})
    forward = {run.key: run.seed for run in sweep.make_runs(points, 2, 100)}
    backward = {run.key: run.seed for run in sweep.make_runs(points[::-1], 2, 100)}
    assert forward == backward
    assert len(set(forward.values())) == 8


def test_expand_takes_rho_as_a_width_and_skips_k_beyond_n_minus_1():
    points = sweep.expand({"N": [20, 50], "k": [10, 25], "rho": 0.02})
    assert [(p.N, p.k) for p in points] == [(20, 10), (50, 10), (50, 25)]
    assert points[0].L == pytest.approx(math.sqrt(20 / 0.02))
    assert points[0].rho == pytest.approx(0.02)
    (as_ints,) = sweep.expand({"L": 30, "w": 1})
    (as_floats,) = sweep.expand({"L": 30.0, "w": 1.0})
    assert sweep.run_seed(as_ints, 0, 0) == sweep.run_seed(as_floats, 0, 0)


@pytest.mark.parametrize(
    ("grid", "message"),
    [({"k": []}, "k: got an empty list"), ({"speed": 1}, "speed: not a parameter")],
)
def test_expand_rejects_empty_lists_and_unknown_names(grid, message):
    with pytest.raises(ValueError, match=message):
        sweep.expand(grid)


def test_run_chunk_gives_the_result_of_simulate_for_each_seed():
    runs = sweep.make_runs([Params(N=12, L=6.0, k=4)], seeds=2, steps=500)
    rows = sweep.run_chunk(runs)
    assert len(rows) == 2
    for run, row in zip(runs, rows, strict=True):
        expected = simulate(run.params, 500, run.seed)
        assert row["seed"] == run.seed and row["key"] == run.key
        assert row["xi"] == expected["xi"] and row["theta"] == expected["theta"]
        assert row["rho_local"] == expected["rho_local"]
        assert row["steps"] == 500


def test_a_run_read_in_windows_is_the_same_run_under_a_key_of_its_own():
    whole, windowed = (
        sweep.make_runs([Params(N=12, L=6.0, k=4)], seeds=1, steps=500, windows=w)[0]
        for w in (0, 5)
    )
    assert windowed.seed == whole.seed and windowed.key != whole.key
    (read,) = sweep.run_chunk([windowed])
    expected = simulate(whole.params, 500, whole.seed)
    assert {name: read[name] for name in expected} == expected
    assert len(read[sweep.WINDOWS_COLUMN]) == 5  # windows of 100 steps: their mean is Xi
    assert sum(read[sweep.WINDOWS_COLUMN]) / 5 == pytest.approx(expected["xi"])
    with pytest.raises(ValueError, match="windows: got 501"):
        sweep.make_runs([Params(N=12, L=6.0, k=4)], seeds=1, steps=500, windows=501)


def test_a_density_curve_is_compared_in_log_rho_inside_the_published_range():
    from swarm_abm.published import compare_curve

    published = pd.DataFrame({"rho": [0.01, 1.0], "xi": [0.0, 1.0]})
    ours = pd.DataFrame({"rho": [0.001, 0.01, 0.1, 1.0], "xi": [0.5, 0.1, 0.5, 0.9]})
    out = compare_curve(ours, published, "rho", ("xi",))
    assert out["xi_points"] == 3  # 0.001 lies outside the published range
    assert out["xi_mad"] == pytest.approx((0.1 + 0.0 + 0.1) / 3)


def test_store_keeps_each_run_once(tmp_path):
    store = sweep.Store(tmp_path / "runs.sqlite")
    rows = sweep.run_chunk(sweep.make_runs([Params(N=10, L=5.0, k=3)], 2, 200))
    store.add(rows)
    store.add(rows[:1])
    table = store.table()
    assert len(table) == 2
    assert set(table.columns) == {*sweep.COLUMNS, sweep.WINDOWS_COLUMN, "key"}
    assert store.keys() == {row["key"] for row in rows}


def test_a_row_stored_under_other_adaptive_k_defaults_still_matches_its_point(tmp_path):
    # Runs of the adaptive strategy do not depend on adaptive_k's constants; a store written
    # while those had other defaults must still give its rows to the points that draw them.
    store = sweep.Store(tmp_path / "runs.sqlite")
    rows = sweep.run_chunk(sweep.make_runs([Params(N=10, L=5.0, k=3)], 1, 200))
    store.add([{**row, "theta_target": 0.123, "k_gain": 7.0} for row in rows])
    table = store.table()
    assert table.loc[0, "theta_target"] == Params().theta_target
    assert table.loc[0, "k_gain"] == Params().k_gain
    panel = paper.Panel("rho", "xi", {"N": 10, "k": 3}, {"strategy": ("adaptive",)}, {"L": (5.0,)})
    points = analysis.panel_points("fig", 0, panel, table, False, None)
    assert len(points) == 1 and points.loc[0, "n"] == 1


# -- the paper's figures ------------------------------------------------------------------


def test_every_figure_of_the_paper_is_defined():
    papers = {f"fig{i}" for i in range(1, 10)} | {"figA1"}
    beyond = {
        "published",
        "landscape",
        "landscape_unfitted",
        "landscape_fit",
        "landscape_heldout",
        "landscape_unseen",
        "drops",
    }
    assert set(paper.FIGURES) == papers | beyond


def test_the_first_published_curves_share_fig1s_runs_where_they_share_its_curves():
    # Both are of the reference preset; fig1 has k = 10 and 15 of the four (5, 10, 15, 20).
    fig1 = {run.key for run in paper.figure_runs(["fig1"])}
    first = paper.figure_runs(["published"])
    shared = {run.key for run in first if run.params.k in (10, 15)}
    assert shared and shared <= fig1
    assert not {run.key for run in first if run.params.k in (5, 20)} & fig1


def test_figure_grids_follow_the_paper():
    figa1 = paper.FIGURES["figA1"].panels[0]
    assert figa1.curves == {"n_local": (3, 4, 6, 10, 16)}
    fig4c = paper.FIGURES["fig4"].panels[2]
    curves = fig4c.curve_points()
    assert [label["rho"] for label, _ in curves] == [0.080, 0.056, 0.041]
    assert [p.k for p in curves[0][1]] == list(range(2, 41))
    fig6 = paper.FIGURES["fig6"].panels[0].curve_points()
    assert {label["N"]: max(p.k for p in points) for label, points in fig6} == {
        20: 19,
        30: 29,
        40: 39,
        50: 49,
    }
    assert all(p.rho == pytest.approx(0.0444) for _, points in fig6 for p in points)
    widths = paper.FIGURES["fig1"].panels[0].curve_points()[0][1]
    assert len(widths) == 125
    assert widths[0].L == pytest.approx(10**0.6) and widths[-1].L == pytest.approx(10**2.65)


def test_full_scale_has_three_replicates_of_paper_length_and_quick_is_smaller():
    full = paper.figure_runs(["fig9"])
    assert {run.steps for run in full} == {100_000}
    assert len(full) == 2 * 125 * 3
    quick = paper.figure_runs(["fig9"], quick=True)
    assert len(quick) < len(full) / 10


def test_figure_runs_rejects_unknown_names():
    with pytest.raises(ValueError, match="figure: got 'fig10'"):
        paper.figure_runs(["fig10"])


# -- the command line ---------------------------------------------------------------------


@pytest.mark.slow
def test_grid_writes_one_row_per_run_and_a_rerun_runs_nothing(tmp_path):
    table = grid_table(tmp_path, *SMALL_GRID)
    assert len(table) == 2 * 2 * 2 * 2
    assert {"N", "k", "L", "seed", "xi", "theta", "rho", "rho_local", "delta_rho"} <= set(
        table.columns
    )
    assert set(table["engine"]) == {"fast"} and set(table["steps"]) == {300}
    # in the grid's order (the parameters' order, N, L, k; then the replicate), 12 digits
    assert list(table["N"]) == [10] * 8 + [16] * 8
    assert list(table["L"][:8]) == [5.0] * 4 + [9.0] * 4
    assert list(table["k"][:4]) == [3, 3, 5, 5] and list(table["replicate"][:2]) == [0, 1]
    for value in filter(math.isfinite, table.select_dtypes("float").to_numpy().ravel()):
        assert float(f"{value:.12g}") == value, f"{value!r} has more than 12 digits"
    again = cli("grid", *SMALL_GRID, "--out", str(tmp_path / "runs.csv"))
    assert again.returncode == 0
    assert "16 runs: 0 run now, 16 already stored" in again.stdout
    pd.testing.assert_frame_equal(pd.read_csv(tmp_path / "runs.csv"), table)


def test_engines_give_the_same_rows():
    points = sweep.expand({"N": 10, "k": 3, "L": [5.0, 8.0]})
    fast = [sweep.run_chunk(chunk) for chunk in sweep.chunks(sweep.make_runs(points, 1, 200))]
    mesa = [
        sweep.run_chunk(chunk)
        for chunk in sweep.chunks(sweep.make_runs(points, 1, 200, engine="mesa"))
    ]
    for fast_rows, mesa_rows in zip(fast, mesa, strict=True):
        for f, m in zip(fast_rows, mesa_rows, strict=True):
            assert f.keys() == m.keys() and f["engine"] == "fast" and m["engine"] == "mesa"
            assert f["seed"] == m["seed"] and f["key"] != m["key"]
            assert [f[c] for c in SUMMARY] == [m[c] for c in SUMMARY]


@pytest.mark.slow
def test_a_sweep_killed_and_restarted_ends_with_the_rows_of_an_uninterrupted_one(tmp_path):
    (tmp_path / "whole").mkdir()
    whole = grid_table(tmp_path / "whole", *SLOW_GRID)
    out = tmp_path / "killed" / "runs.csv"
    process = start("grid", *SLOW_GRID, "--out", str(out), "--processes", "2")
    try:
        rows = wait_for_rows(out.with_suffix(".sqlite"), 1, process)
        os.kill(process.pid, signal.SIGKILL)  # the sweep's process only, as kill -9 PID does
        assert process.wait() == -signal.SIGKILL
        assert wait_for_group_exit(process.pid), "worker processes outlived the sweep"
    finally:
        if group_alive(process.pid):
            os.killpg(process.pid, signal.SIGKILL)
    kept = stored_rows(out.with_suffix(".sqlite"))
    assert rows <= kept < len(whole)
    assert not out.exists()
    restarted = cli("grid", *SLOW_GRID, "--out", str(out))
    assert restarted.returncode == 0, restarted.stderr
    assert f"{len(whole) - kept} run now, {kept} already stored" in restarted.stdout
    pd.testing.assert_frame_equal(pd.read_csv(out), whole)


@pytest.mark.slow
def test_quick_figures_write_png_svg_csv_and_a_report(tmp_path):
    out = tmp_path / "figs"
    reference = tmp_path / "published.csv"
    pd.DataFrame(
        {
            "N": 50,
            "k": 10,
            "strategy": "adaptive",
            "rho": [0.001, 1.0],
            "metric": "xi",
            "value": [0.0, 1.0],
        }
    ).to_csv(reference, index=False)
    result = cli(
        "--figure", "fig9", "--quick", "--steps", "200", "--out", str(out),
        "--compare", str(reference),
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    for suffix in ("png", "svg", "csv"):
        assert (out / f"fig9.{suffix}").stat().st_size > 0
    points = pd.read_csv(out / "fig9.csv")
    assert set(points["curve"]) == {"strategy=adaptive", "strategy=baseline"}
    report = (out / "report.md").read_text()
    assert "![fig9](fig9.png)" in report
    assert "| N=50, k=10 | adaptive | xi |" in report
    assert "Phase boundaries" in report
    # Of the figures asked for only: Fig. 9's one published series, not every figure's.
    assert re.findall(r"^\| `([^`]*)` \|", report, re.MULTILINE) == ["1T_k10_50agents_v15"]


# -- bad input ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    """A finished small sweep, whose store bad commands must leave as it is."""
    folder = tmp_path_factory.mktemp("stored")
    table = grid_table(folder, *SMALL_GRID)
    return folder, table


@pytest.mark.slow
def test_a_scheduler_that_cannot_be_reached_leaves_no_store_behind(tmp_path):
    out = tmp_path / "new"
    result = cli(
        "grid", "--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "1",
        "--out", str(out / "runs.csv"),
    )  # fmt: skip
    assert result.returncode == 2 and "cannot reach" in result.stderr
    assert not out.exists()


@pytest.mark.slow
@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--figure", "fig10"], "invalid choice: 'fig10'"),
        (["grid", "--N", "ten"], "got 'ten', expected an integer"),
        (["grid", "--k", "5..3"], "empty range"),
        (["grid", "--L", "40:10:3"], "empty or reversed range"),
        (["grid", "--L", "10", "--rho", "0.1"], "not allowed with argument"),
        (["grid", "--N", "20", "--k", "30"], "k: got 30, expected an integer in 1..N-1"),
        (["grid", "--L", "0.5"], "L: got 0.5, expected a number > 2 * wall_margin"),
        (["grid", "--steps", "0"], "--steps: got '0', expected an integer >= 1"),
        (["--compare", "/nonexistent/published.csv"], "compare: cannot read"),
        (["grid", "--scheduler", "tcp://127.0.0.1:9", "--connect-timeout", "1"], "cannot reach"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_leaves_the_store_alone(stored, args, message):
    folder, table = stored
    before = (folder / "runs.sqlite").read_bytes()
    if args[0] == "grid":
        args = [*args, "--out", str(folder / "runs.csv")]
    else:
        args = [*args, "--out", str(folder)]
    result = cli(*args)
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("phase_sweep: error:")
    assert message in result.stderr
    assert (folder / "runs.sqlite").read_bytes() == before
    pd.testing.assert_frame_equal(pd.read_csv(folder / "runs.csv"), table)


@pytest.mark.slow
def test_an_output_folder_that_cannot_be_written_is_one_line_exit_2(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    result = cli("grid", *SMALL_GRID, "--out", str(blocker / "sub" / "runs.csv"))
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "cannot write the results store" in result.stderr
    assert blocker.read_text() == "not a folder"


# -- Dask -----------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cluster():
    import distributed  # a declared dependency: missing, it fails, it does not skip

    with (
        distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield cluster, client


@pytest.mark.slow
def test_a_dask_cluster_gives_the_table_of_the_local_run(tmp_path, stored, cluster):
    _, local = stored
    address = cluster[0].scheduler_address
    # A generous timeout: on a loaded machine the handshake alone can take seconds.
    table = grid_table(tmp_path, *SMALL_GRID, extra=("--scheduler", address, *PATIENT))
    pd.testing.assert_frame_equal(table, local)


@pytest.mark.slow
def test_a_worker_killed_mid_sweep_loses_no_runs(tmp_path, cluster):
    (tmp_path / "local").mkdir()
    local = grid_table(tmp_path / "local", *SLOW_GRID)
    dask_cluster, client = cluster
    pids = list(client.run(os.getpid).values())
    out = tmp_path / "dask" / "runs.csv"
    address = dask_cluster.scheduler_address
    process = start("grid", *SLOW_GRID, "--out", str(out), "--scheduler", address, *PATIENT)
    rows = wait_for_rows(out.with_suffix(".sqlite"), 1, process)
    os.kill(pids[0], signal.SIGKILL)
    assert process.wait(timeout=180) == 0
    assert rows < len(local)
    pd.testing.assert_frame_equal(pd.read_csv(out), local)
    assert pids[0] not in client.run(os.getpid).values()  # that worker did die


def test_the_published_curves_ship_with_the_package_and_load_by_name():
    shipped = analysis.load_compared("published")
    curves = shipped.groupby(["N", "k", "metric"]).size()
    assert set(shipped["k"]) == {5, 10, 15, 20} and set(shipped["N"]) == {50}
    assert {"xi", "theta"} <= set(shipped["metric"])
    assert curves.loc[(50, 10, "xi")] == 125  # one value per width of the density sweep


@pytest.mark.slow
def test_draw_only_runs_nothing_and_says_how_much_of_the_sweep_it_drew(tmp_path):
    out = tmp_path / "figs"
    quick = ["--figure", "fig9", "--quick", "--steps", "200", "--out", str(out), "--no-progress"]
    ran = cli(*quick)
    assert ran.returncode == 0, ran.stderr
    assert stored_rows(out / "runs.sqlite") == 34  # 2 curves x 17 widths x 1 seed
    assert "stopped part-way" not in (out / "report.md").read_text()
    # Twice the seeds: half the runs are stored, and the redraw says so, running none.
    drawn = cli(*quick, "--seeds", "2", "--draw-only")
    assert drawn.returncode == 0, drawn.stderr
    assert stored_rows(out / "runs.sqlite") == 34
    assert "68, of which 34 are stored and drawn here" in (out / "report.md").read_text()


def test_draw_only_on_a_store_that_does_not_exist_says_so_and_writes_nothing(tmp_path):
    out = tmp_path / "empty_never"  # a mistyped folder
    done = cli("--draw-only", "--figure", "fig1", "--out", str(out))
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1, done.stderr
    assert done.stderr.startswith("phase_sweep: error: --draw-only: no store at ")
    assert not out.exists()
    assert done.stdout == ""


def test_draw_only_with_none_of_the_runs_asked_for_stored_overwrites_nothing(tmp_path):
    out = tmp_path / "quick"
    ran = cli("--figure", "fig9", "--quick", "--steps", "200", "--out", str(out), "--no-progress")
    assert ran.returncode == 0, ran.stderr
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    done = cli("--draw-only", "--figure", "fig9", "--out", str(out))  # --quick left out
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1, done.stderr
    assert "holds none of the runs of fig9 at the full scale" in done.stderr
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


@pytest.mark.slow
def test_the_documented_default_commands_write_only_under_runs(tmp_path):
    """What ``phase_sweep.py`` writes without --out (docs/sweeps.md) goes to runs/, git-ignored."""
    cwd = tmp_path / "clone"
    cwd.mkdir()
    grid = cli("grid", "--N", "10", "--k", "3", "--L", "5", "--steps", "50", "--seeds", "1",
               "--no-progress", cwd=cwd)  # fmt: skip
    assert grid.returncode == 0, grid.stderr
    figures_run = cli("--figure", "fig9", "--quick", "--steps", "50", "--no-progress", cwd=cwd)
    assert figures_run.returncode == 0, figures_run.stderr
    assert [p.name for p in cwd.iterdir()] == ["runs"]
    written = {str(p.relative_to(cwd)) for p in (cwd / "runs").rglob("*") if p.is_file()}
    assert {"runs/runs.csv", "runs/runs.sqlite", "runs/phase_diagrams/report.md"} <= written
    assert "/runs/" in (Path(__file__).resolve().parents[1] / ".gitignore").read_text().split()


def test_a_panel_with_a_typo_is_refused_where_it_is_written():
    with pytest.raises(ValueError, match="Panel x: got 'rh', expected one of rho, k"):
        paper.Panel("rh", "xi", {"N": 50}, {"k": (5,)})
    with pytest.raises(ValueError, match="Panel marks: got 'phase'"):
        paper.Panel("rho", "xi", {"N": 50}, {"k": (5,)}, marks=("phase",))
