"""The model's results stay what they were, bit for bit, while MODEL_VERSION stays the same.

tests/golden/runs.npz holds, for each case of tests/golden_cases.py, sha256 of every state
array at every step (positions, target, modes, repulsion radius, each tracker's k), of every
DataCollector column, the summaries, and the final positions, with the MODEL_VERSION they
were written under. Each case is checked on both engines (the N = 1000 cases on the fast
one). A change that only makes the step faster must pass; one that changes results raises
MODEL_VERSION and rewrites the file (``.venv/bin/python tests/golden_cases.py --write``).
"""

import numpy as np
import pytest
from golden_cases import BOTH, CASES, FILE, fingerprint

from swarm_abm.params import MODEL_VERSION

GOLDEN = np.load(FILE)


def test_the_golden_runs_are_of_this_model_version():
    assert int(GOLDEN["model_version"]) == MODEL_VERSION, (
        f"tests/golden/runs.npz was written under model version {int(GOLDEN['model_version'])}"
        f", the model is version {MODEL_VERSION}: rewrite it (python tests/golden_cases.py "
        "--write) only with the version raised for a change of results"
    )


@pytest.mark.parametrize(
    ("name", "engine"),
    [(name, "fast") for name in CASES] + [(name, "mesa") for name in BOTH],
)
def test_runs_are_bit_identical_to_the_golden_runs(name, engine):
    params, steps = CASES[name]
    fp, state = fingerprint(params, steps, engine)
    np.testing.assert_array_equal(state["tracker_positions"][-1], GOLDEN[f"{name}/final"])
    stored = {key.split("/", 1)[1] for key in GOLDEN.files if key.startswith(f"{name}/")}
    assert stored - {"final"} == set(fp)
    for key, value in fp.items():
        assert value == str(GOLDEN[f"{name}/{key}"]), key
