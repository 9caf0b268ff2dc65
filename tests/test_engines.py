"""The fast engine is the Mesa model: same seed, same run, step for step."""

import os
import subprocess
import sys
from pathlib import Path

import mesa
import numpy as np
import pytest

import swarm_abm
from swarm_abm import Params, SwarmModel, kernel, simulate, simulate_many, trajectory
from swarm_abm.algorithms import KernelParams
from swarm_abm.neighbours import CELL_LIST_FROM, Lists, update

CASES = {
    "adaptive-N20-mid": Params(N=20, L=10.0, k=5),
    "baseline-N20-mid": Params(N=20, L=10.0, k=5, strategy="baseline"),
    "k1": Params(N=15, L=8.0, k=1),
    "k=N-1": Params(N=15, L=8.0, k=14),
    "dense-N50": Params(N=50, L=4.0, k=15),
    "sparse-N30": Params(N=30, L=50.0, k=10),
    "paper-preset-N50": Params.paper(N=50, L=20.0, k=20),
    "small-k-below-n_local": Params(N=25, L=6.0, k=3),
    "adaptive_k-N30": Params(N=30, L=20.0, k=5, strategy="adaptive_k", k_gain=40.0, k_window=50),
    "adaptive_k-all-N30": Params(
        N=30, L=20.0, k=5, strategy="adaptive_k", k_gain=40.0, k_window=50, k_adapted_for="all"
    ),
    "law_k-N30": Params(N=30, L=20.0, k=5, strategy="law_k", law_window=50),
    "law_feedback_k-N30": Params(
        N=30, L=20.0, k=5, strategy="law_feedback_k", law_window=50, theta_slope=0.05, k_cap=0.7
    ),
    "law_feedback_k-plateau-N30": Params(
        N=30, L=20.0, k=5, strategy="law_feedback_k", law_window=50, k_ceiling="plateau", k_cap=0.5
    ),
}


@pytest.mark.parametrize("params", CASES.values(), ids=CASES.keys())
def test_fast_engine_reproduces_the_mesa_model_step_for_step(params):
    steps = 2000
    mesa_run = trajectory(params, steps, seed=7, engine="mesa")
    fast_run = trajectory(params, steps, seed=7, engine="fast")
    for key in ("tracker_positions", "target_positions", "modes", "repulsion_radius"):
        differ = mesa_run[key] != fast_run[key]
        steps_differing = np.flatnonzero(differ.reshape(steps + 1, -1).any(axis=1))
        assert not steps_differing.size, f"{key} differ from step {steps_differing[:1]}"
    assert mesa_run["summary"] == fast_run["summary"]
    assert fast_run["modes"].any(), "the case should see the target at least once"


def test_the_adaptive_k_case_changes_k_within_the_compared_steps():
    model = SwarmModel.from_params(CASES["adaptive_k-N30"], seed=7, engine="fast")
    model.advance(2000)
    assert (model.swarm.k != 5).any(), "the equality test would not cover a changing k"


@pytest.mark.slow
def test_summaries_of_many_seeds_agree_between_engines():
    # The engines share every floating-point operation, so the runs do not drift apart
    # and the summaries agree seed by seed (which implies equal distributions).
    # batch/engine_agreement.py runs the 20 seeds x 20,000 steps version at N = 50.
    params = Params(N=12, L=12.0, k=4)
    for seed in range(20):
        fast = simulate(params, 1500, seed, engine="fast")
        slow = simulate(params, 1500, seed, engine="mesa")
        assert fast == pytest.approx(slow, abs=1e-12), f"seed {seed}"


def _brute(x, i, m):
    d2 = ((x - x[i]) ** 2).sum(axis=1)
    others = np.array([j for j in range(len(x)) if j != i])
    order = others[np.lexsort((others, d2[others]))][:m]
    return order, d2[order]


def _layout(name, n, rng):
    if name == "uniform":
        return rng.uniform(-40, 40, size=(n, 2))
    if name == "clustered":
        return np.concatenate([rng.normal(0, 0.2, (n - 20, 2)), rng.uniform(-40, 40, (20, 2))])
    if name == "grid-ties":  # a lattice of spacing 0.05: many equal distances
        return rng.integers(-60, 61, size=(n, 2)) * 0.05
    return np.column_stack([rng.uniform(-30, 30, n), np.zeros(n)])  # a line


@pytest.mark.parametrize("n", [40, CELL_LIST_FROM + 100], ids=["cached", "cell-list"])
@pytest.mark.parametrize("layout", ["uniform", "clustered", "grid-ties", "line"])
def test_neighbour_lists_equal_brute_force_as_trackers_move(n, layout):
    # Trackers move on a lattice of 0.05 (so that the grid's ties stay ties), some far,
    # one now and then jumps across the arena; k differs from tracker to tracker.
    rng = np.random.default_rng(n + len(layout))
    params = Params(N=n, L=100.0, k=min(12, n - 1))
    p = KernelParams.of(params)
    x = _layout(layout, n, rng)
    k = rng.integers(1, 13, size=n)
    lists = Lists.new(n, 12, params.L)
    checked = rebuilt_some = 0
    for t in range(40):
        before = lists.rebuilt.copy()
        update(x, k, t, p, lists)
        rebuilt_some += t > 0 and bool((lists.rebuilt != before).any())
        for i in range(0, n, 1 if n < 100 else 7):
            m = max(k[i], p.n_local)
            order, dist = _brute(x, i, m)
            assert lists.nearest_idx[i, :m].tolist() == order.tolist(), f"step {t}, tracker {i}"
            assert np.array_equal(lists.nearest_d2[i, :m], dist)
            checked += 1
        step = rng.integers(-4, 5, size=(n, 2)) * 0.05
        x = np.clip(x + step * (rng.random((n, 1)) < 0.5), -49.5, 49.5)
        if t % 10 == 9:
            x[rng.integers(n)] = rng.integers(-60, 61, size=2) * 0.05
    assert checked and rebuilt_some, "the lists should be both reused and rebuilt"


def test_neighbour_lists_are_reused_on_most_steps():
    # Not a timing: a count of how often the proof holds, the reason the lists exist.
    model = SwarmModel(N=50, L=31.6, k=15, engine="fast", seed=3)
    model.advance(3000)
    rebuilt = model.lists.rebuilt.copy()
    rebuilds = 0
    for _ in range(200):
        model.advance(1)
        rebuilds += int((model.lists.rebuilt != rebuilt).sum())
        rebuilt = model.lists.rebuilt.copy()
    assert rebuilds < 0.5 * 200 * 50


def test_large_swarm_through_the_cell_list_equals_the_mesa_model():
    params = Params(N=CELL_LIST_FROM + 50, L=60.0, k=8)
    mesa_run = trajectory(params, 15, seed=2, engine="mesa")
    fast_run = trajectory(params, 15, seed=2, engine="fast")
    assert np.array_equal(mesa_run["tracker_positions"], fast_run["tracker_positions"])


@pytest.mark.slow
def test_ten_thousand_trackers_run_as_the_mesa_model_does():
    params = Params(N=10_000, L=500.0, k=15)
    fast = SwarmModel.from_params(params, seed=1, engine="fast")
    mesa_model = SwarmModel.from_params(params, seed=1, engine="mesa")
    for model in (fast, mesa_model):
        model.advance(2)
    assert np.array_equal(fast.swarm.x, mesa_model.swarm.x)
    assert fast.summary() == mesa_model.summary() and fast.summary()["steps"] == 2


@pytest.mark.slow
def test_simulate_many_gives_one_tidy_row_per_run_in_order():
    runs = [(Params(N=10, L=L, k=3), seed) for L in (5.0, 20.0) for seed in (1, 2)]
    frame = simulate_many(runs, steps=300, processes=2, progress=False)
    assert len(frame) == 4
    expected = {"N", "L", "k", "seed", "xi", "theta", "rho", "rho_local", "delta_rho"}
    assert expected | {"steps", "engine", "wall_time", "strategy"} <= set(frame.columns)
    assert frame["L"].tolist() == [5.0, 5.0, 20.0, 20.0]
    assert frame["seed"].tolist() == [1, 2, 1, 2]
    serial = simulate_many(runs, steps=300, processes=1, progress=False)
    for column in ("xi", "theta", "rho_local"):
        assert frame[column].tolist() == serial[column].tolist()
    assert frame.loc[0, "xi"] == simulate(runs[0][0], 300, 1)["xi"]


def test_mesa_batch_run_of_the_fast_engine_gives_the_summary():
    results = mesa.batch_run(
        SwarmModel,
        {"N": 10, "k": 3, "L": [5.0, 20.0], "engine": "fast", "collect_every": 250, "steps": 1000},
        rng=[3],
        max_steps=1000,
        display_progress=False,
    )
    assert len(results) == 2
    for row in results:
        expected = simulate(Params(N=10, k=3, L=row["L"]), 1000, 3)
        assert row["xi"] == pytest.approx(expected["xi"])
        assert row["theta"] == pytest.approx(expected["theta"])


def test_kernel_state_is_what_the_mesa_agents_show():
    model = SwarmModel(N=10, L=6.0, k=3, seed=1, engine="fast", collect_every=50)
    model.step()
    for tracker in model.trackers:
        assert np.array_equal(tracker.position, model.swarm.x[tracker.index])
        assert tracker.mode == ("track" if model.swarm.tracking[tracker.index] else "explore")
        assert np.array_equal(tracker.velocity, model.swarm.v[tracker.index])
    assert model.steps == 50


def test_two_threads_running_kernels_at_once_give_the_results_of_one_after_another():
    from concurrent.futures import ThreadPoolExecutor

    from swarm_abm import kernel

    assert kernel.run.targetoptions.get("nogil"), "the kernel should release the GIL"
    runs = [(Params(N=40, L=20.0, k=10), 3), (Params(N=30, L=12.0, k=5, strategy="adaptive_k"), 4)]
    one_after_another = [simulate(p, 3000, seed) for p, seed in runs]
    with ThreadPoolExecutor(2) as pool:
        at_once = list(pool.map(lambda run: simulate(run[0], 3000, run[1]), runs))
    assert at_once == one_after_another


@pytest.mark.parametrize("engine", ["mesa", "fast"])
def test_plain_python_gives_the_compiled_run_bit_for_bit(engine, tmp_path):
    # NUMBA_DISABLE_JIT=1 runs every compiled function as Python (to edit and step
    # through a rule); it must be the same model, not an approximation of it.
    params = Params(N=12, L=8.0, k=3)
    code = (
        "import sys, numpy as np; from swarm_abm import Params, trajectory; "
        f"run = trajectory(Params(N=12, L=8.0, k=3), 40, seed=5, engine={engine!r}); "
        "np.save(sys.argv[1], run['tracker_positions']); print(repr(run['summary']))"
    )
    out = tmp_path / "x.npy"
    env = os.environ | {"NUMBA_DISABLE_JIT": "1"}
    plain = subprocess.run(
        [sys.executable, "-c", code, str(out)], env=env, capture_output=True, text=True, check=True
    )
    compiled = trajectory(params, 40, seed=5, engine=engine)
    assert np.array_equal(np.load(out), compiled["tracker_positions"])
    assert plain.stdout.strip() == repr(compiled["summary"])


def test_the_compile_cache_is_named_by_the_compiled_modules_source(tmp_path):
    (tmp_path / "rule.py").write_text("@njit\ndef f():\n    return 1\n")
    (tmp_path / "plot.py").write_text("x = 1\n")
    before = swarm_abm.source_digest(tmp_path)
    (tmp_path / "plot.py").write_text("x = 2\n")
    assert swarm_abm.source_digest(tmp_path) == before  # no compiled code changed
    (tmp_path / "rule.py").write_text("@njit\ndef f():\n    return 2\n")
    assert swarm_abm.source_digest(tmp_path) != before
    cache = Path(kernel.run._cache._cache_path)
    if os.environ.get("NUMBA_CACHE_DIR"):  # the user's folder is used as it is
        assert cache.is_relative_to(Path(os.environ["NUMBA_CACHE_DIR"]).resolve())
        return
    digest = swarm_abm.source_digest(Path(swarm_abm.__file__).parent)
    assert f"numba-{digest}" in cache.parts
