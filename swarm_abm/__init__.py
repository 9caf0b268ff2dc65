"""swarm_abm: a robot swarm that searches for and tracks a target faster than any of its robots.

After Kwa, Philippot and Bouffanais, "Effect of Swarm Density on Collective Tracking
Performance". The model's semantics: docs/model.md (the ``reference`` preset).
"""

from .agents import Target, Tracker
from .model import REPORTERS, SwarmModel
from .params import ENGINES, STRATEGIES, Params
from .runs import run_row, simulate, simulate_many, trajectory

__all__ = [
    "ENGINES",
    "REPORTERS",
    "STRATEGIES",
    "Params",
    "SwarmModel",
    "Target",
    "Tracker",
    "run_row",
    "simulate",
    "simulate_many",
    "trajectory",
]
