"""Cases of the bit-identity test of the neighbour search (tests/test_golden.py).

``python tests/golden_cases.py`` writes tests/golden/runs.npz from the code as it is. It was
written from main's code of 2026-12-16 (4f2e3e3, on the reference preset, then the
defaults), so any later change of the step that passes the test changes no result in any bit
(a change that does must raise MODEL_VERSION and rewrite the file).
"""

import hashlib
import math
import sys
from pathlib import Path

import numpy as np

from swarm_abm import Params, simulate, trajectory


def _at(n, rho, **kw):
    return Params.preset("reference", N=n, L=math.sqrt(n / rho), **kw)


CASES = {
    "adaptive-N50-sparse": (_at(50, 0.05, k=15), 3000),
    "adaptive-N50-dense": (_at(50, 0.5, k=15), 3000),
    "baseline-N50-sparse": (_at(50, 0.05, k=15, strategy="baseline"), 3000),
    "baseline-N50-dense": (_at(50, 0.5, k=15, strategy="baseline"), 3000),
    "adaptive_k-N50": (_at(50, 0.1, k=5, strategy="adaptive_k", k_gain=40.0, k_window=50), 3000),
    "adaptive_k-all-N50-dense": (
        _at(50, 0.5, k=8, strategy="adaptive_k", k_gain=40.0, k_window=50, k_adapted_for="all"),
        3000,
    ),
    "failure-N50": (_at(50, 0.2, k=10, failure_step=1000, failure_fraction=0.5), 3000),
    "adaptive-N1000-sparse": (_at(1000, 0.05, k=15), 1000),
    "adaptive-N1000-dense": (_at(1000, 0.5, k=15), 1000),
    "adaptive_k-failure-N1000": (
        _at(1000, 0.2, k=12, strategy="adaptive_k", k_window=50, failure_step=400),
        1000,
    ),
}
KEYS = ("tracker_positions", "target_positions", "modes", "repulsion_radius")
SEED = 11


def fingerprint(params, steps):
    """sha256 of every array of the run, and the summary."""
    run = trajectory(params, steps, seed=SEED, engine="fast")
    out = {}
    for key in KEYS:
        a = np.ascontiguousarray(run[key])
        out[key] = hashlib.sha256(a.tobytes() + str(a.dtype).encode()).hexdigest()
    return out, run


if __name__ == "__main__":
    store = {}
    for name, (params, steps) in CASES.items():
        fp, run = fingerprint(params, steps)
        for key in KEYS:
            store[f"{name}/{key}"] = fp[key]
        store[f"{name}/summary"] = repr(sorted(run["summary"].items()))
        store[f"{name}/final"] = run["tracker_positions"][-1]
        store[f"{name}/simulate"] = repr(sorted(simulate(params, steps, SEED).items()))
        print(name, fp["tracker_positions"][:12], file=sys.stderr)
    np.savez_compressed(Path(__file__).parent / "golden" / "runs.npz", **store)
