"""The swarm_abm dashboard: ``solara run app.py`` (the page lives in swarm_abm.dashboard).

Installed without this repository, the same page starts with ``swarm-dashboard`` or
``solara run swarm_abm.dashboard.app`` (README, Dashboard). Importing the app sets the
server's settings and starts the warm-up of the compiled code
(``swarm_abm/dashboard/app.py``).
"""

from swarm_abm.dashboard.app import Page, routes

__all__ = ["Page", "routes"]
