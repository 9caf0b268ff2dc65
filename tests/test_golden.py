"""The step's results stay what they were, bit for bit, while MODEL_VERSION stays the same.

tests/golden/runs.npz was written by tests/golden_cases.py on main's code of 2026-12-16
(issue 16): sha256 of every state array at every step, the summaries, and the final
positions, for baseline, adaptive, adaptive_k and failures, sparse and dense, N = 50 and
N = 1000. A change that only makes the step faster must pass it.
"""

from pathlib import Path

import numpy as np
import pytest
from golden_cases import CASES, KEYS, SEED, fingerprint

from swarm_abm import simulate

GOLDEN = np.load(Path(__file__).parent / "golden" / "runs.npz")


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES.keys())
def test_runs_are_bit_identical_to_the_golden_runs(name):
    params, steps = CASES[name]
    fp, run = fingerprint(params, steps)
    np.testing.assert_array_equal(run["tracker_positions"][-1], GOLDEN[f"{name}/final"])
    for key in KEYS:
        assert fp[key] == str(GOLDEN[f"{name}/{key}"]), key
    assert repr(sorted(run["summary"].items())) == str(GOLDEN[f"{name}/summary"])
    assert repr(sorted(simulate(params, steps, SEED).items())) == str(GOLDEN[f"{name}/simulate"])
