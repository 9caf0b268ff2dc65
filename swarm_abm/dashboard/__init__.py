"""The dashboard: ``solara run swarm_abm.dashboard`` (or ``swarm-dashboard``, or app.py).

A package of five seams: :mod:`.settings` (the inputs and the model they build),
:mod:`.curves` (the phase diagram's curves), :mod:`.drawing` (SVG of a frame),
:mod:`.player` (the live view, stepped frame by frame) and :mod:`.page` (the components).
"""

import solara

from .page import TITLE, Page

# One route: without it, solara would also serve each submodule as a page of its own.
routes = [solara.Route(path="/", component=Page, label=TITLE)]

__all__ = ["TITLE", "Page", "routes"]
