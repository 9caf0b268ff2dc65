"""Cases of the bit-identity test of the model (tests/test_golden.py) and their fingerprints.

``.venv/bin/python tests/golden_cases.py --write`` writes tests/golden/runs.npz from the code
as it is, with the model's version (``swarm_abm.params.MODEL_VERSION``). A change of the
step that passes the test changes no result in any bit; one that changes results must raise
MODEL_VERSION and rewrite the file (the test fails on a file of another version, so the file
cannot be rewritten to accept a change without saying so).

Each case runs on both engines (:data:`BOTH`), except the N = 1000 ones: the fast engine's
cell-list search starts at N = 400 and the Mesa engine would take minutes there.
"""

import hashlib
import math
import sys
from pathlib import Path

import numpy as np

from swarm_abm import Params, SwarmModel, simulate
from swarm_abm.params import MODEL_VERSION

FILE = Path(__file__).parent / "golden" / "runs.npz"
SEED = 11


def _at(preset, n, rho, **kw):
    return Params.preset(preset, N=n, L=math.sqrt(n / rho), **kw)


BOTH = {
    "kfamily-N30": (_at("kfamily", 30, 0.1, k=8), 300),
    "paper-N30": (_at("paper", 30, 0.1, k=8), 300),
    "kfamily-n_local3-N30": (_at("kfamily", 30, 0.1, k=8, n_local=3), 300),
    "kfamily-d4-N30": (_at("kfamily", 30, 0.2, k=8, d=4), 300),
    "reference-N30-sparse": (_at("reference", 30, 0.05, k=10), 300),
    "reference-N30-dense": (_at("reference", 30, 0.5, k=10), 300),
    "baseline-N30": (_at("reference", 30, 0.2, k=10, strategy="baseline"), 300),
    "adaptive_k-N30": (
        _at("reference", 30, 0.1, k=5, strategy="adaptive_k", k_gain=40.0, k_window=20),
        300,
    ),
    "adaptive_k-all-N30-dense": (
        _at(
            "reference",
            30,
            0.5,
            k=5,
            strategy="adaptive_k",
            k_gain=40.0,
            k_window=20,
            k_adapted_for="all",
        ),
        300,
    ),
    "failure-N30": (_at("reference", 30, 0.2, k=10, failure_step=150, failure_fraction=0.5), 300),
}
FAST_ONLY = {
    "adaptive-N1000-sparse": (_at("reference", 1000, 0.05, k=15), 300),
    "adaptive-N1000-dense": (_at("kfamily", 1000, 0.5, k=15), 300),
    "adaptive_k-failure-N1000": (
        _at("reference", 1000, 0.2, k=12, strategy="adaptive_k", k_window=50, failure_step=150),
        300,
    ),
}
CASES = {**BOTH, **FAST_ONLY}
STATE = ("tracker_positions", "target_positions", "modes", "repulsion_radius", "k")
"""The state arrays kept at every step (trackers numbered as at the start; lost: NaN, 0)."""


def run(params, steps, engine):
    """The state at every step, the DataCollector's frame and the summary of one run."""
    model = SwarmModel.from_params(params, seed=SEED, engine=engine, steps=steps)
    n = params.N
    state = {
        "tracker_positions": np.full((steps + 1, n, 2), np.nan),
        "target_positions": np.empty((steps + 1, 2)),
        "modes": np.zeros((steps + 1, n), dtype=bool),
        "repulsion_radius": np.full((steps + 1, n), np.nan),
        "k": np.zeros((steps + 1, n), dtype=np.int64),
    }
    for t in range(steps + 1):
        if t:
            model.step()
        rows = model.original_index
        state["tracker_positions"][t, rows] = model.swarm.x
        state["target_positions"][t] = model.target_state.position
        state["modes"][t, rows] = model.swarm.tracking
        state["repulsion_radius"][t, rows] = model.swarm.R
        state["k"][t, rows] = model.swarm.k
    frame = model.datacollector.get_model_vars_dataframe()
    return state, frame, model.summary()


def _sha(array) -> str:
    a = np.ascontiguousarray(array)
    return hashlib.sha256(a.tobytes() + str(a.dtype).encode()).hexdigest()


def fingerprint(params, steps, engine):
    """sha256 of every state array and DataCollector column, and the summaries, by name."""
    state, frame, summary = run(params, steps, engine)
    out = {key: _sha(state[key]) for key in STATE}
    out |= {f"column/{name}": _sha(frame[name].to_numpy(dtype=float)) for name in frame}
    out["columns"] = ",".join(frame.columns)
    out["summary"] = repr(sorted(summary.items()))
    # runs.simulate, the sweeps' path, on the fast engine (on Mesa it would run the model twice).
    out["simulate"] = repr(sorted(simulate(params, steps, SEED, engine="fast").items()))
    return out, state


def write(path: Path = FILE) -> None:
    """Fingerprint every case on the fast engine and store them with MODEL_VERSION."""
    store = {"model_version": np.array(MODEL_VERSION)}
    for name, (params, steps) in CASES.items():
        fp, state = fingerprint(params, steps, "fast")
        store |= {f"{name}/{key}": value for key, value in fp.items()}
        store[f"{name}/final"] = state["tracker_positions"][-1]
        print(name, fp["tracker_positions"][:12], file=sys.stderr)
    np.savez_compressed(path, **store)
    print(f"wrote {path} (model version {MODEL_VERSION}, {len(CASES)} cases)", file=sys.stderr)


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/golden_cases.py --write  (rewrites tests/golden/runs.npz)")
    write()
