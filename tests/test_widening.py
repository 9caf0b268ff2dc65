"""The arena that widens part-way (the second density drop the paper names), on both engines."""

import math
import re

import numpy as np
import pytest
from conftest import script

from swarm_abm import Params, SwarmModel, sweep, trajectory
from swarm_abm.metrics import FAILURE_METRICS

SQRT2 = math.sqrt(2)

WIDENING = {
    "adaptive": Params(N=30, L=12.0, k=10, expand_step=700),
    "adaptive_k": Params(N=30, L=12.0, k=12, strategy="adaptive_k", k_window=50, expand_step=700),
    "baseline-factor-3": Params(N=20, L=8.0, k=15, strategy="baseline", expand_step=500,
                                expand_factor=3.0),
}  # fmt: skip


@pytest.mark.parametrize("params", WIDENING.values(), ids=WIDENING.keys())
def test_engines_are_equal_bit_for_bit_through_a_widening(params):
    mesa_run = trajectory(params, 1500, seed=4, engine="mesa")
    fast_run = trajectory(params, 1500, seed=4, engine="fast")
    for key in ("tracker_positions", "target_positions", "repulsion_radius"):
        assert np.array_equal(mesa_run[key], fast_run[key]), key
    assert np.array_equal(mesa_run["modes"], fast_run["modes"])
    assert mesa_run["summary"] == fast_run["summary"]
    # Inside the old walls until the widening (from the first move on: they start anywhere
    # in the square), and some tracker beyond them after it.
    x = fast_run["tracker_positions"]
    step, old_wall = params.expand_step, params.L / 2 - params.wall_margin
    new_wall = params.L * params.expand_factor / 2 - params.wall_margin
    assert np.abs(x[1 : step + 1]).max() <= old_wall
    assert old_wall < np.abs(x[step + 1 :]).max() <= new_wall


def test_a_widening_leaves_trackers_and_target_where_they_are_and_moves_the_walls(engine):
    model = SwarmModel(N=20, L=10.0, k=5, seed=2, engine=engine)
    model.advance(200)
    state = {name: getattr(model.swarm, name).copy() for name in model.swarm._fields}
    target = {name: getattr(model.target_state, name).copy() for name in ("position", "waypoint")}
    model.widen(2.0)
    for name, value in state.items():
        assert np.array_equal(getattr(model.swarm, name), value, equal_nan=True), name
    for name, value in target.items():
        assert np.array_equal(getattr(model.target_state, name), value), name
    assert np.array_equal(model.space.dimensions, [[-10.0, 10.0], [-10.0, 10.0]])
    assert np.array_equal(model.space.size, [20.0, 20.0])
    assert model.kernel_params.half_width == 10.0 and model.kernel_params.wall == 9.5
    assert len(model.trackers) == 20 and model.space.agent_positions.shape == (21, 2)
    model.advance(50)  # and the swarm runs on in the wider arena, its agents still true
    assert np.array_equal(model.target.position, model.target_state.position)
    assert all(np.array_equal(t.position, model.swarm.x[t.index]) for t in model.trackers)


def test_a_widening_draws_nothing_and_later_waypoints_cover_the_new_arena(engine):
    model = SwarmModel(N=10, L=6.0, k=3, seed=5, engine=engine)
    model.advance(100)
    rng_state = model.rng.bit_generator.state
    waypoint = model.target_state.waypoint.copy()
    model.widen(10.0)
    assert model.rng.bit_generator.state == rng_state
    waypoints = [waypoint]
    for _ in range(3000):
        model.advance(1)
        if not np.array_equal(model.target_state.waypoint, waypoints[-1]):
            waypoints.append(model.target_state.waypoint.copy())
    later = np.abs(np.array(waypoints[1:]))
    assert len(later) >= 5
    assert later.max() <= 30.0 and later.max() > 3.0  # over the new arena, beyond the old


def test_metrics_before_and_after_a_widening_split_the_run(engine):
    params = WIDENING["adaptive"].replace(expand_step=600)
    model = SwarmModel.from_params(params, seed=3, engine=engine, steps=1500)
    model.advance(400)
    assert math.isnan(model.xi_after) and model.xi_before == model.xi
    model.advance(1100)
    s = model.summary()
    assert list(s)[-len(FAILURE_METRICS) :] == list(FAILURE_METRICS)
    assert s["xi"] == pytest.approx((600 * s["xi_before"] + 900 * s["xi_after"]) / 1500)
    assert s["theta"] == pytest.approx((600 * s["theta_before"] + 900 * s["theta_after"]) / 1500)
    assert s["rho_after"] == params.rho_after == 30 / (12.0 * SQRT2) ** 2
    assert s["rho_after"] == pytest.approx(s["rho"] / 2)
    assert s["rho"] == 30 / 12.0**2  # the row's density: as the run started
    assert set(FAILURE_METRICS) <= set(model.datacollector.get_model_vars_dataframe().columns)


def test_after_a_widening_the_model_describes_the_arena_as_it_is_now(engine):
    params = Params(N=25, L=15.0, k=8, expand_step=20, expand_factor=1.5)
    model = SwarmModel(params, seed=1, engine=engine)
    model.advance(30)
    assert model.params == params.after_drop == params.widening(1.5)
    assert model.params.L == 22.5 and model.params.expand_step is None
    # no widening to come: the arena now is the run of a swarm in a 22.5 wide arena
    assert model.params.identity() == Params(N=25, L=22.5, k=8).identity()
    assert model.run_params == params
    assert model.rho == model.rho_after == 25 / 22.5**2
    assert model.delta_rho == pytest.approx(model.rho_local - 25 / 22.5**2)


def test_bad_widenings_get_one_clear_error():
    for factor in (1.0, 0.5):
        with pytest.raises(
            ValueError, match=re.escape(f"expand_factor: got {factor}, expected a number > 1")
        ):
            Params(expand_step=10, expand_factor=factor)
    with pytest.raises(ValueError, match=r"^expand_factor: got 1e\+308, which makes the arena"):
        Params(expand_step=10, expand_factor=1e308)
    with pytest.raises(ValueError, match=re.escape("expand_step: got -1, expected an integer")):
        Params(expand_step=-1)
    with pytest.raises(
        ValueError, match=re.escape("expand_step: got 10 with failure_step = 5; a run has one")
    ):
        Params(expand_step=10, failure_step=5)
    with pytest.raises(
        ValueError,
        match=re.escape("expand_step: got 500, past the run's T = 500 steps; expected an "
                        "integer in 0..T-1 = 0..499"),
    ):  # fmt: skip
        SwarmModel(expand_step=500, steps=500)
    with pytest.raises(ValueError, match=re.escape("failure_step: got 900, past the run's T")):
        sweep.make_runs([Params(failure_step=900)], seeds=1, steps=800)
    model = SwarmModel(N=10, L=6.0, k=3, seed=1)
    with pytest.raises(ValueError, match=re.escape("expand_factor: got 1, expected a number > 1")):
        model.widen(1)
    assert model.params.L == 6.0  # a refused widening leaves the arena as it was


def test_runs_without_a_widening_keep_their_names_in_the_store():
    p = Params.preset("reference")
    assert not {"expand_step", "expand_factor"} & set(p.identity())
    assert p.identity() == p.replace(expand_factor=3.0).identity()
    # The key this run had before the widening existed (tests/test_failure.py has it too).
    assert sweep.Run(p, 2, 8994913189551072933, 100000, "fast").key == (
        "4a6d3150a1e0b9277ec6aed33590a12e"
    )
    widening = p.replace(expand_step=500)
    assert widening.identity()["expand_factor"] == SQRT2
    assert sweep.run_seed(widening, 2, 0) != sweep.run_seed(p, 2, 0)
    assert sweep.run_seed(widening, 2, 0) != sweep.run_seed(
        widening.replace(expand_factor=2.0), 2, 0
    )


def _phase_sweep():
    return script("batch/phase_sweep.py", "phase_sweep")


@pytest.mark.parametrize(
    ("command", "argv", "message"),
    [
        ("main", ["--expand_step", "10", "--expand_factor", "1"], "expand_factor: got 1.0"),
        ("main", ["--expand_step", "300", "--steps", "200"], "expand_step: got 300, past"),
        ("main", ["--expand_step", "5", "--failure_step", "5"], "a run has one density drop"),
        ("grid", ["--expand_step", "10", "--expand_factor", "0.5"], "expand_factor: got 0.5"),
        ("grid", ["--expand_step", "10", "--steps", "10"], "expand_step: got 10, past"),
    ],
)
def test_a_bad_widening_on_a_command_line_is_one_line_with_status_2(
    command, argv, message, capsys, tmp_path
):
    if command == "main":
        from swarm_abm.__main__ import main

        prefix = "python -m swarm_abm: error: "
    else:
        main = _phase_sweep().main
        argv = ["grid", *argv, "--out", str(tmp_path / "runs.csv")]
        prefix = "phase_sweep: error: "
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(prefix) and message in err
    assert not list(tmp_path.iterdir())  # nothing run, no store left behind


def test_a_widening_on_the_command_line_reports_the_metrics_after_it(capsys):
    from swarm_abm.__main__ import main

    assert (
        main(["--N", "12", "--L", "8", "--k", "4", "--steps", "300", "--expand_step", "150"]) == 0
    )
    printed = capsys.readouterr().out
    assert f"rho_after    {12 / (8 * SQRT2) ** 2:.6g}" in printed
