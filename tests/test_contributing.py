"""docs/contributing.md as it is: a strategy and a metric added from outside the package.

Nothing here edits another test or a file of the package: the toy strategy goes in with
``add_strategy`` and out again, the toy metric is a column of a subclass's DataCollector,
and both run on the two engines.
"""

import numpy as np
import pytest

from swarm_abm import Params, SwarmModel, simulate, sweep
from swarm_abm.algorithms import Swarm
from swarm_abm.model import new_swarm
from swarm_abm.params import STRATEGY, Strategy, add_strategy, strategies


@pytest.fixture
def steady():
    """A toy strategy: the paper's memory, but a repulsion radius fixed at R_max."""
    strategy = add_strategy(
        Strategy("steady", "memory, no adaptive repulsion (a toy)", adaptive_repulsion=False)
    )
    yield strategy
    del STRATEGY[strategy.name]


class Spread(SwarmModel):
    """A toy metric: how far the trackers are, on average, from their centroid."""

    reporters = (*SwarmModel.reporters, "spread")

    @property
    def spread(self) -> float:
        x = self.swarm.x
        return float(np.linalg.norm(x - x.mean(axis=0), axis=1).mean())


def test_a_toy_strategy_and_a_toy_metric_run_the_same_on_both_engines(steady):
    params = Params(N=12, L=8.0, k=3, strategy="steady", memory=20)
    assert "steady" in strategies() and params.R_start == params.R_max
    frames = {}
    for engine in ("fast", "mesa"):
        model = Spread(params, steps=60, engine=engine, seed=4)
        while model.running:
            model.step()
        assert np.all(model.swarm.R == params.R_max)  # its own rule holds
        frames[engine] = model.datacollector.get_model_vars_dataframe()
    assert frames["fast"].equals(frames["mesa"])
    assert frames["fast"]["spread"].notna().all() and frames["fast"]["spread"].iloc[-1] > 0
    # a strategy of its own, with runs of its own in a sweep
    assert simulate(params, 60, 4) != simulate(params.replace(strategy="adaptive"), 60, 4)
    run = sweep.make_runs([params], seeds=1, steps=60)[0]
    assert run.key != sweep.make_runs([params.replace(strategy="adaptive")], 1, 60)[0].key


def test_every_field_of_the_trackers_state_starts_in_one_place_and_leaves_with_its_row():
    # A strategy's per-tracker state is a field of algorithms.Swarm, started in
    # model.new_swarm; a tracker that leaves takes its row of every field with it.
    p = Params(N=10, L=6.0, k=4)
    swarm = new_swarm(p, np.zeros((p.N, 2)))
    assert set(swarm._fields) == set(Swarm._fields)
    assert all(len(field) == p.N for field in swarm)
    model = SwarmModel(p, seed=3, engine="fast")
    model.advance(30)
    before = {name: np.array(field) for name, field in zip(Swarm._fields, model.swarm, strict=True)}
    kept = model.original_index.copy()
    model.remove_trackers(4)
    rows = np.searchsorted(kept, model.original_index)
    for name, field in zip(Swarm._fields, model.swarm, strict=True):
        expected = before[name][rows]
        if name == "k":
            expected = np.minimum(expected, model.params.N - 1)
        if name == "k_level":
            expected = np.minimum(expected, model.params.N - 1.0)
        np.testing.assert_array_equal(field, expected, err_msg=name)
