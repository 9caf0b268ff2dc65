"""swarm_abm: a robot swarm that searches for and tracks a target faster than any of its robots.

After Kwa, Philippot and Bouffanais, "Effect of Swarm Density on Collective Tracking
Performance". The model's semantics: docs/model.md (the defaults are the ``kfamily`` preset).
"""

import hashlib
import os
from pathlib import Path

from numba.core import config as _numba_config


def source_digest(folder: Path) -> str:
    """A short hash of the source of the modules in ``folder`` that compile with numba."""
    digest = hashlib.sha256()
    for path in sorted(folder.glob("*.py")):
        source = path.read_bytes()
        if b"@njit" in source:
            digest.update(path.name.encode() + b"\0" + source + b"\0")
    return digest.hexdigest()[:16]


# numba checks a cached function against the timestamp of its own file only, not of the
# functions it inlines from other files: after an edit of algorithms.py, kernel.run would
# load stale machine code. A cache folder named by a hash of the compiled modules' source
# gives every version of them its own cache. Set before any compiled function is defined; a
# NUMBA_CACHE_DIR the user sets wins.
if not os.environ.get("NUMBA_CACHE_DIR"):
    _here = Path(__file__).parent
    _numba_config.CACHE_DIR = str(_here / "__pycache__" / f"numba-{source_digest(_here)}")

from .agents import Target, Tracker  # noqa: E402  (after the cache is set)
from .metrics import REPORTERS  # noqa: E402
from .model import SwarmModel  # noqa: E402
from .params import ENGINES, Params, strategies  # noqa: E402
from .runs import run_row, simulate, simulate_many, trajectory  # noqa: E402

__all__ = [
    "ENGINES",
    "REPORTERS",
    "Params",
    "SwarmModel",
    "Target",
    "Tracker",
    "run_row",
    "simulate",
    "simulate_many",
    "source_digest",
    "strategies",
    "trajectory",
]
