"""Trackers that fail part-way: they leave the model, on both engines alike."""

import math
import re

import numpy as np
import pytest

from swarm_abm import Params, SwarmModel, sweep, trajectory
from swarm_abm.metrics import FAILURE_METRICS

FAILING = {
    "adaptive": Params(N=30, L=15.0, k=10, failure_step=1000, failure_fraction=0.5),
    "adaptive_k": Params(N=30, L=15.0, k=12, strategy="adaptive_k", k_window=50, failure_step=1000),
    "baseline-k-above-survivors": Params(
        N=20, L=8.0, k=15, strategy="baseline", failure_step=700, failure_fraction=0.4
    ),
}


@pytest.mark.parametrize("params", FAILING.values(), ids=FAILING.keys())
def test_engines_are_equal_bit_for_bit_through_a_failure(params):
    mesa_run = trajectory(params, 2000, seed=4, engine="mesa")
    fast_run = trajectory(params, 2000, seed=4, engine="fast")
    for key in ("tracker_positions", "target_positions", "repulsion_radius"):
        assert np.array_equal(mesa_run[key], fast_run[key], equal_nan=True), key
    assert np.array_equal(mesa_run["modes"], fast_run["modes"])
    assert mesa_run["summary"] == fast_run["summary"]
    lost = np.isnan(fast_run["tracker_positions"][-1, :, 0])
    assert lost.sum() == params.n_failed
    step = params.failure_step
    # They leave once failure_step steps have run: in the state after step failure_step - 1,
    # gone from the state after step failure_step.
    assert not np.isnan(fast_run["tracker_positions"][step - 1]).any()
    assert np.isnan(fast_run["tracker_positions"][step][lost]).all()


def test_the_survivors_keep_their_state_and_order_and_the_lost_leave_mesa(engine):
    model = SwarmModel(N=20, L=10.0, k=15, seed=2, engine=engine)
    model.advance(300)
    before = {name: getattr(model.swarm, name).copy() for name in ("x", "v", "R", "seen_t")}
    target = model.target_state.position.copy()
    agents = list(model.trackers)
    model.remove_trackers(8)
    keep = model.original_index
    assert len(keep) == 12 and np.all(np.diff(keep) > 0)
    for name, value in before.items():
        assert np.array_equal(getattr(model.swarm, name), value[keep]), name
    assert np.array_equal(model.target_state.position, target)
    assert np.array_equal(model.target.position, target)
    assert len(model.trackers) == 12 and len(model.agents) == 13
    assert [t for t in model.trackers] == [agents[i] for i in keep]
    assert all(np.array_equal(t.position, model.swarm.x[t.index]) for t in model.trackers)
    assert model.space.agent_positions.shape == (13, 2)
    assert set(model.swarm.k) == {11}  # k = 15 is more than the 11 others left
    model.advance(50)  # and the smaller swarm runs on
    assert np.array_equal(model.target.position, model.target_state.position)


def test_which_trackers_fail_is_drawn_from_the_model_rng():
    def lost(seed):
        model = SwarmModel(N=40, L=20.0, k=5, seed=seed, engine="fast")
        model.advance(10)
        model.remove_trackers(20)
        return set(range(40)) - set(model.original_index)

    assert lost(1) == lost(1)
    assert lost(1) != lost(2)


def test_failure_fraction_rounds_half_up_and_leaves_at_least_two():
    assert Params(N=25, failure_step=0, failure_fraction=0.5).n_failed == 13
    assert Params(N=25, failure_step=0, failure_fraction=0.02).n_failed == 1  # 0.5 -> 1
    assert Params(N=25, failure_fraction=0.5).n_failed == 0  # no failure_step: no failure
    with pytest.raises(
        ValueError, match=re.escape("failure_fraction: got 0.95, which leaves 1 of N = 20")
    ):
        Params(N=20, k=5, failure_step=10, failure_fraction=0.95)
    with pytest.raises(ValueError, match="failure_step: got -1"):
        Params(failure_step=-1)
    with pytest.raises(
        ValueError, match=re.escape("failure_fraction: got 1.5, expected a number in 0..1")
    ):
        Params(failure_fraction=1.5)
    with pytest.raises(ValueError, match=re.escape("failure_step: got 2.5, expected an integer")):
        Params(failure_step=2.5)
    model = SwarmModel(N=10, L=6.0, k=3, seed=1)
    with pytest.raises(ValueError, match="count: got 9, which leaves 1"):
        model.remove_trackers(9)


def test_runs_without_a_failure_keep_their_names_in_the_store():
    # The failure's fields do not name a run without one: stored sweeps stay valid. These
    # keys were those of the sweep before failures existed (the reference preset was the
    # defaults then).
    p = Params.preset("reference")
    assert "failure_step" not in p.identity()
    assert sweep.run_seed(p, 2, 0) == 8994913189551072933
    assert sweep.Run(p, 2, 8994913189551072933, 100000, "fast").key == (
        "4a6d3150a1e0b9277ec6aed33590a12e"
    )
    failing = p.replace(failure_step=500)
    assert sweep.run_seed(failing, 2, 0) != sweep.run_seed(p, 2, 0)


def test_metrics_before_and_after_the_failure_split_the_run(engine):
    params = FAILING["adaptive"].replace(failure_step=600)
    model = SwarmModel.from_params(params, seed=3, engine=engine, steps=1500)
    model.advance(400)
    assert math.isnan(model.xi_after) and model.xi_before == model.xi
    model.advance(1100)
    s = model.summary()
    assert list(s)[-len(FAILURE_METRICS) :] == list(FAILURE_METRICS)
    assert s["xi"] == pytest.approx((600 * s["xi_before"] + 900 * s["xi_after"]) / 1500)
    assert s["theta"] == pytest.approx((600 * s["theta_before"] + 900 * s["theta_after"]) / 1500)
    assert s["rho_after"] == pytest.approx(15 / 15.0**2)
    frame = model.datacollector.get_model_vars_dataframe()
    assert set(FAILURE_METRICS) <= set(frame.columns)


def test_after_remove_trackers_the_model_describes_the_swarm_as_it_is_now(engine):
    model = SwarmModel(N=30, L=15.0, k=20, seed=4, engine=engine)
    model.advance(40)
    model.remove_trackers(12)
    assert model.params == Params(N=18, L=15.0, k=17)  # k lowered to the N - 1 left
    assert model.params == model.run_params.losing(12)
    assert model.run_params == Params(N=30, L=15.0, k=20)
    assert model.rho == pytest.approx(18 / 15.0**2)
    assert model.delta_rho == pytest.approx(model.rho_local - 18 / 15.0**2)
    assert model.summary()["rho"] == pytest.approx(30 / 15.0**2)  # the row's: as it started
    model.advance(10)
    assert model.swarm.x.shape == (18, 2) and len(model.trackers) == 18


def test_the_density_after_a_failure_has_one_definition(engine):
    params = Params(N=25, L=15.0, failure_step=20, failure_fraction=0.5)
    assert params.rho_after == params.after_failure.rho == (25 - 13) / 15.0**2
    model = SwarmModel(params, seed=1, engine=engine)
    model.advance(30)
    assert model.params == params.after_failure
    assert model.rho == model.rho_after == params.rho_after
