"""The dashboard: ``solara run swarm_abm.dashboard`` (or ``swarm-dashboard``, or app.py).

A package of five seams: [`settings`][swarm_abm.dashboard.settings] (the inputs and the
model they build), [`curves`][swarm_abm.dashboard.curves] (the phase diagram's curves),
[`drawing`][swarm_abm.dashboard.drawing] (SVG of a frame),
[`player`][swarm_abm.dashboard.player] (the live view, stepped frame by frame) and
[`page`][swarm_abm.dashboard.page] (the components).
"""

import solara

from .page import TITLE, Page

# One route: without it, solara would also serve each submodule as a page of its own.
routes = [solara.Route(path="/", component=Page, label=TITLE)]

__all__ = ["TITLE", "Page", "routes"]
