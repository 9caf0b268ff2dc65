"""The strategy table: a strategy added from outside the package runs on both engines."""

import numpy as np
import pytest

from swarm_abm import Params, SwarmModel, simulate
from swarm_abm.params import STRATEGY, Strategy, add_strategy


@pytest.fixture
def toy():
    """A toy strategy: the adaptive repulsion without memory (not one of the paper's)."""
    strategy = add_strategy(
        Strategy(
            "forgetful", "adaptive repulsion, no memory", adaptive_repulsion=True, memory=False
        )
    )
    yield strategy
    del STRATEGY[strategy.name]


def test_a_toy_strategy_added_from_a_test_runs_the_same_on_both_engines(toy):
    params = Params(N=15, L=10.0, k=4, strategy=toy.name, memory=20)
    assert params.memory_steps == 0 and params.R_start == params.R_min
    runs = {engine: simulate(params, 300, seed=3, engine=engine) for engine in ("fast", "mesa")}
    assert runs["fast"] == runs["mesa"]
    # and it is its own strategy: neither of the two it borrows from
    assert runs["fast"] != simulate(params.replace(strategy="adaptive"), 300, seed=3)
    assert runs["fast"] != simulate(params.replace(strategy="baseline"), 300, seed=3)


def test_the_flags_of_the_packages_strategies():
    own = ("adaptive", "baseline", "adaptive_k", "law_k", "law_feedback_k")
    flags = {  # one added later leaves them alone
        n: (s.adaptive_repulsion, s.memory, s.adapts_k, s.k_from_density, s.k_feedback)
        for n, s in STRATEGY.items()
        if n in own
    }
    assert flags == {
        "adaptive": (True, True, False, False, False),
        "baseline": (False, False, False, False, False),
        "adaptive_k": (True, True, True, False, False),
        "law_k": (True, True, True, True, False),
        "law_feedback_k": (True, True, True, True, True),
    }


def test_a_strategy_name_is_taken_once_and_its_fields_must_be_parameters():
    with pytest.raises(ValueError, match="exists already"):
        add_strategy(Strategy("adaptive", "again"))
    with pytest.raises(ValueError, match="not parameters: gain"):
        add_strategy(Strategy("other", "a field that is none", fields=("gain",)))


def test_under_baseline_r_stays_at_r_max(engine):
    model = SwarmModel(N=12, L=8.0, k=3, strategy="baseline", seed=1, engine=engine)
    model.advance(50)
    assert np.all(model.swarm.R == Params.R_max)
