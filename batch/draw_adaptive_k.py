"""Draw the adaptive_k figure from whatever a store holds (replicates 0 and 1) and report it.

    python batch/draw_adaptive_k.py STORE.sqlite

Used for docs/adaptive_k/: N = 50 at all 125 widths, N = 30 and 20 at the widths around
their transition only (a partial sweep: the full one did not fit in the session).
"""

import sys

from swarm_abm import Params, figures
from swarm_abm.sweep import Store

out = "docs/adaptive_k"
table = Store(sys.argv[1] if len(sys.argv) > 1 else "phase_diagrams/runs.sqlite").table()
table = table[(table.replicate < 2) & (table.steps == 100_000)]
result = figures.draw("adaptive_k", table, out, None, False, Params())
counts = result["points"].groupby(["panel", "curve"]).size()
print(counts.to_string())
settings = {
    "runs": "phase_sweep.py --figure adaptive_k --seeds 2 (N = 50, all 125 widths) and grid "
    "(N = 30, 20: the 44 / 43 widths around the transition), T = 100,000, 2 seeds",
    "points per curve": dict(counts.groupby(level=0).min()),
}
print(figures.write_report(out, {"adaptive_k": result}, settings, None))
