"""A run's identity: stored runs keep their keys; a new model version gives new ones."""

import json
import sqlite3
from pathlib import Path

import pytest

from swarm_abm.params import (
    MODEL_VERSION,
    PARAMETERS,
    STRATEGY,
    Params,
    Strategy,
    add_strategy,
    stored_fields,
)
from swarm_abm.sweep import Run, run_seed

ROOT = Path(__file__).resolve().parent.parent

# Computed at main b57501f, before Params described its fields and while the reference
# preset was the defaults: (seed of replicate 2 with base seed 0, key of that run at
# T = 20,000 on the fast engine).
GOLDEN = {
    "reference": (
        Params.preset("reference"),
        8994913189551072933,
        "3a0e0b995a59c005e1498bb927db73ff",
    ),
    "baseline": (
        Params.preset("reference", strategy="baseline", N=20, L=12.5, k=5),
        2374362892740970272,
        "8b1a3f765b5de2c5d1e7bb8d3196f96a",
    ),
    "adaptive_k": (
        Params.preset("reference", strategy="adaptive_k"),
        7323616105918057105,
        "0c13a2f8224b8a6711c7510ebf552dde",
    ),
    "adaptive_k, the first rule": (
        Params.preset("reference", strategy="adaptive_k", k_adapted_for="all", theta_target=0.6),
        8692640072330036654,
        "5d8200252caa62345980477b52f09846",
    ),
    "failure": (
        Params.preset("reference", failure_step=1000, failure_fraction=0.25),
        8017296068275526676,
        "6405cafb6b36b9f57f6892bc3bbe604a",
    ),
    "paper": (Params.paper(k=7, L=40.0), 2926037727841531730, "4d126c533b42a67b906b5c0dc49b11d8"),
}


@pytest.mark.parametrize("name", GOLDEN)
def test_runs_keep_the_seeds_and_keys_they_had_before(name):
    params, seed, key = GOLDEN[name]
    assert MODEL_VERSION == 1
    assert run_seed(params, 2, 0) == seed
    assert Run(params, 2, seed, 20_000, "fast").key == key


def test_a_later_model_version_names_every_run_anew():
    for params, _, _ in GOLDEN.values():
        assert params.identity(version=1) == params.identity()
        assert "model_version" not in params.identity(version=1)
        assert params.identity(version=2) == {**params.identity(), "model_version": 2}


def test_a_strategys_own_fields_name_only_its_runs():
    assert "theta_target" not in Params().identity()
    assert Params().identity() == Params(theta_target=0.9, k_gain=1.0).identity()
    assert (
        Params(strategy="adaptive_k").identity()
        != Params(strategy="adaptive_k", theta_target=0.9).identity()
    )


def test_a_strategy_sharing_a_field_leaves_adaptive_ks_keys_and_stored_runs_as_they_were():
    before = {
        name: (Run(p, 2, seed, 20_000, "fast").key, p.identity())
        for name, (p, seed, _) in GOLDEN.items()
    }
    toy = add_strategy(Strategy("toy_sharing", "reads theta_target", fields=("theta_target",)))
    try:
        for name, (params, seed, key) in GOLDEN.items():
            assert (Run(params, 2, seed, 20_000, "fast").key, params.identity()) == before[name]
            assert Run(params, 2, seed, 20_000, "fast").key == key
        at = {t: Params(strategy="adaptive_k", theta_target=t).identity() for t in (0.5, 0.6)}
        assert at[0.5] != at[0.6]
        assert {"theta_target", "k_gain"} <= set(at[0.5])
        own = Params(strategy=toy.name, theta_target=0.5).identity()
        assert own["theta_target"] == 0.5 and "k_gain" not in own
        assert "theta_target" not in Params().identity()
        assert PARAMETERS["theta_target"].strategies == ("adaptive_k", "law_feedback_k", toy.name)
        assert PARAMETERS["k_gain"].strategies == ("adaptive_k",)
    finally:
        del STRATEGY[toy.name]


def test_a_row_stored_before_a_field_existed_reads_as_what_it_ran():
    row = {**vars(Params(strategy="adaptive_k"))}
    del row["k_adapted_for"], row["failure_step"], row["failure_fraction"]
    fields = stored_fields(row)
    assert fields["k_adapted_for"] == "all"  # the only rule before the field had a name
    assert fields["failure_step"] is None
    assert fields["model_version"] == 1


@pytest.mark.parametrize("store", ["docs/paper/runs.sqlite"])
def test_every_stored_run_of_the_docs_has_the_key_its_row_gives(store):
    db = sqlite3.connect(ROOT / store)
    rows = [(key, json.loads(row)) for key, row in db.execute("SELECT key, row FROM runs")]
    assert rows
    for key, row in rows:
        fields = stored_fields(row)
        assert fields.pop("model_version") == 1
        run = Run(Params(**fields), row["replicate"], row["seed"], row["steps"], row["engine"])
        assert run.key == key
