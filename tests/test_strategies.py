"""The strategy table: a strategy added from outside the package runs on both engines."""

import numpy as np
import pytest

from swarm_abm import Params, SwarmModel, simulate
from swarm_abm.params import (
    LAW_FEEDBACK_K_DEFAULTS,
    PARAMETERS,
    STRATEGY,
    Strategy,
    add_strategy,
)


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


def test_a_strategys_own_defaults_are_taken_where_a_field_is_not_given():
    adopted = Params(strategy="law_feedback_k")
    assert {name: getattr(adopted, name) for name in LAW_FEEDBACK_K_DEFAULTS} == (
        LAW_FEEDBACK_K_DEFAULTS
    )
    assert Params(strategy="law_feedback_k", theta_target=0.3).theta_target == 0.3
    assert (
        Params.preset("reference", strategy="law_feedback_k").law_gain
        == (LAW_FEEDBACK_K_DEFAULTS["law_gain"])
    )
    for strategy in ("adaptive", "adaptive_k", "law_k"):  # the fields' own defaults
        p = Params(strategy=strategy)
        assert all(getattr(p, n) == PARAMETERS[n].default for n in LAW_FEEDBACK_K_DEFAULTS)
    # a new strategy brings its defaults to the fields at the old one's; a changed one stays
    switched = adopted.replace(theta_target=0.3).replace(strategy="adaptive_k")
    assert switched.theta_target == 0.3
    assert switched.law_scale == PARAMETERS["law_scale"].default
    assert switched.replace(strategy="law_feedback_k") == adopted.replace(theta_target=0.3)
    assert adopted.replace(strategy="law_k").replace(strategy="law_feedback_k") == adopted
    with pytest.raises(ValueError, match="defaults not its fields: k_gain"):
        add_strategy(
            Strategy("other", "own k_gain", fields=("law_gain",), defaults={"k_gain": 9.0})
        )


def test_under_baseline_r_stays_at_r_max(engine):
    model = SwarmModel(N=12, L=8.0, k=3, strategy="baseline", seed=1, engine=engine)
    model.advance(50)
    assert np.all(model.swarm.R == Params.R_max)
