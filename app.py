"""The swarm_abm dashboard: ``solara run app.py`` (the page lives in swarm_abm.dashboard).

Installed without this repository, the same page starts with ``swarm-dashboard`` or
``solara run swarm_abm.dashboard`` (README, Dashboard).
"""

from swarm_abm.dashboard import Page

__all__ = ["Page"]
