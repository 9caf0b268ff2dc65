"""The prototype screen of docs/fidelity.md: hypotheses the package does not implement.

    git worktree add ../proto b57501f              # a checkout of b57501f beside this one
    git -C ../proto apply "$PWD/docs/fidelity/prototype.patch"
    PYTHONPATH=../proto T=50000 SEEDS=2 .venv/bin/python docs/fidelity/screen.py NAME memory=0

(run from this clone; ``../proto`` is any folder outside it). The patch adds the
prototype's switches to the package as it was at b57501f (share_window, k_rep, a_scale,
k_exp, own_use, own_mem: docs/fidelity.md says what each does); NAME labels
the result; each ``field=value`` (a JSON value) changes one parameter. Prints one JSON line:
the Xi (and Theta) MAD against the k sweeps (N = 50 at 8 values of k, N = 20 at 4) and
against three widths of each of the ``ne_k5``, ``ne_k15`` and ``ne_k35`` density files, each
point as ours/published.
"""

import json
import math
import os
import sys
import time
from multiprocessing import Pool
from pathlib import Path

import numpy as np
import pandas as pd

from swarm_abm.params import Params
from swarm_abm.runs import simulate

DATA = Path(__file__).resolve().parents[2] / "swarm_abm" / "data" / "published.csv"
T = int(os.environ.get("T", 50000))
SEEDS = int(os.environ.get("SEEDS", 2))
KS50 = [1, 3, 5, 8, 12, 19, 30, 49]
KS20 = [2, 5, 10, 19]
DENSITY = {5: "50agents_ne_k5_v15", 15: "50agents_ne_k15_v15", 35: "50agents_ne_k35_v15"}
RHOS = [0.15, 0.06, 0.024]


def job(args):
    """One run: its parameters, seed, Xi and Theta."""
    changes, seed = args
    summary = simulate(Params(**changes), T, seed)
    return changes, seed, summary["xi"], summary["theta"]


def points(changes):
    """The screen's points with ``changes`` applied."""
    out = [dict(N=50, L=33.5, k=k) for k in KS50] + [dict(N=20, L=21.2, k=k) for k in KS20]
    out += [dict(N=50, L=round(math.sqrt(50 / r), 3), k=k) for k in DENSITY for r in RHOS]
    return [{**p, **changes} for p in out]


def main():
    """Run the screen for the configuration on the command line and print its line."""
    published = pd.read_csv(DATA)
    name, changes = sys.argv[1], {}
    for arg in sys.argv[2:]:
        field, value = arg.split("=")
        changes[field] = json.loads(value)
    start = time.time()
    with Pool(int(os.environ.get("PROCS", 2))) as pool:
        results = pool.map(job, [(p, s) for p in points(changes) for s in range(SEEDS)])
    runs = pd.DataFrame([{**c, "seed": s, "xi": x, "theta": t} for c, s, x, t in results])
    means = runs.groupby(["N", "L", "k"])[["xi", "theta"]].mean().reset_index()
    out = {"name": name, "over": changes, "T": T, "seeds": SEEDS}
    for n, width in ((50, 33.5), (20, 21.2)):
        theirs = published[(published.sweep == "k") & (published.N == n)]
        theirs = theirs.pivot_table(index="k", columns="metric", values="value")
        ours = means[(means.N == n) & (means.L == width)].set_index("k")
        pub = theirs.loc[ours.index]
        out[f"k{n}_xi"] = round(float((ours.xi - pub.xi).abs().mean()), 3)
        out[f"k{n}_th"] = round(float((ours.theta - pub.theta).abs().mean()), 3)
        out[f"k{n}_ours"] = " ".join(
            f"{k}:{x:.2f}/{p:.2f}" for k, x, p in zip(ours.index, ours.xi, pub.xi, strict=True)
        )
    for k, series in DENSITY.items():
        xi = published[published.file == f"{series}_score.csv"].sort_values("rho")
        ours = means[(means.N == 50) & (means.k == k) & (means.L != 33.5)]
        pub = np.interp(50 / ours.L**2, xi.rho, xi.value)
        out[f"d{k}_xi"] = round(float(np.abs(ours.xi.to_numpy() - pub).mean()), 3)
        out[f"d{k}"] = " ".join(f"{x:.2f}/{p:.2f}" for x, p in zip(ours.xi, pub, strict=True))
    out["sec"] = round(time.time() - start)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
