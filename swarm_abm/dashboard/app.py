"""The dashboard served: ``solara run swarm_abm.dashboard.app`` (``swarm-dashboard``, app.py).

This is the one module whose import does something beyond defining: it is what a server
imports to serve the page, so importing it sets solara's server settings for a classroom
([`configure_server`][]) and starts the background warm-up of the compiled code
(``warming.WARMING``). Every other module of
[`swarm_abm.dashboard`][] imports cleanly: no thread, no setting changed (tests import
``drawing`` and ``harness`` without a server).
"""

from __future__ import annotations

import os

import solara
import solara.server.settings

from . import warming
from .page import TITLE, Page


def configure_server() -> None:
    """Solara's server settings for a classroom; each yields to its environment variable.

    No usage statistics sent to a third party (solara's default sends them to Mixpanel;
    ``SOLARA_TELEMETRY_MIXPANEL_ENABLE=True`` turns it back on), no "runs on Solara" badge
    over the phase diagram's caption, and the browser tab's name before the page's own
    ``solara.Title`` takes over.
    """
    if "SOLARA_TELEMETRY_MIXPANEL_ENABLE" not in os.environ:
        solara.server.settings.telemetry.mixpanel_enable = False
    if "SOLARA_THEME_SHOW_BANNER" not in os.environ:
        solara.server.settings.theme.show_banner = False
    if "SOLARA_THEME_TITLE" not in os.environ:
        solara.server.settings.theme.title = TITLE


configure_server()
# Compiled code warmed now, in the background: the first tab need not wait for a compile.
warming.WARMING.start()

# One route: without it, solara would also serve each submodule as a page of its own.
routes = [solara.Route(path="/", component=Page, label=TITLE)]

__all__ = ["TITLE", "Page", "configure_server", "routes"]
