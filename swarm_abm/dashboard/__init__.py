"""The dashboard: ``solara run swarm_abm.dashboard.app`` (or ``swarm-dashboard``, or app.py).

A package of six seams: [`settings`][swarm_abm.dashboard.settings] (the inputs and the
model they build), [`curves`][swarm_abm.dashboard.curves] (the phase diagram's curves),
[`drawing`][swarm_abm.dashboard.drawing] (SVG of a frame),
[`player`][swarm_abm.dashboard.player] (the live view, stepped frame by frame),
[`export`][swarm_abm.dashboard.export] (the downloads: the run's CSV, its panels' SVG) and
[`page`][swarm_abm.dashboard.page] (the components); [`app`][swarm_abm.dashboard.app] is
what a server runs. Importing this package, or any module of it but ``app``, starts no
thread and changes no server setting: ``app`` does both.
"""

from .page import TITLE, Page

__all__ = ["TITLE", "Page"]
