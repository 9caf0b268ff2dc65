"""The live view of one model: its buttons, arena, plots, numbers and phase diagram.

A frame is not a render of the page. [`LiveWidget`][] is one widget that holds the model,
steps it and sets the few strings a frame changes (arena, plots, numbers, diagram); the
widget library sends only those. The page's components re-render only when an input, the
curve or its progress changes. (Re-rendering the whole live component per frame cost the
server most of a frame's time, which is what made thirty tabs a slideshow.)

Play is driven by the browser: the widget's Vue code asks for the next frame only after
the previous one has arrived, so a slow browser slows its own simulation instead of piling
up frames. Each frame is computed in the session's own message handler, so the model is
never stepped by two threads at once.
"""

from __future__ import annotations

import gc
import math
import threading
import time

import ipyvue
import numpy as np
import traitlets

from swarm_abm import SwarmModel
from swarm_abm.landscape import best_k
from swarm_abm.params import preset_name
from swarm_abm.phases import phase_of_xi

from .curves import curve_xi_at, shipped_landscape
from .drawing import (
    EXPLORE_COLOUR,
    RHO_LOCAL_COLOUR,
    TARGET_COLOUR,
    TRACK_COLOUR,
    arena_svg,
    landscape_axes,
    landscape_marker_svg,
    landscape_svg,
    line_plot_svg,
    live_marker_svg,
    metrics_html,
    phase_diagram_svg,
)
from .export import Drop, run_csv, standalone_svg
from .settings import DEFAULT_STEPS_PER_FRAME

FRAME_INTERVAL_MS = 50
"""Shortest time between two frames asked for by the browser (at most 20 frames/s)."""

PLOT_INTERVAL_S = 0.25
"""While playing, the live plots are redrawn at most this often (the arena at every frame):
their running averages barely move from one frame to the next, and redrawing three plots
cost the browser about as much as the arena."""

HISTORY_POINTS = 400
"""Most points a live plot keeps (and draws)."""

WIDEN_FACTOR = math.sqrt(2)
"""How many times wider the arena is after "Widen the arena": the density halves, as "Lose
half the swarm" halves it by the other drop."""

SERIES = ("xi", "theta", "rho_local")
"""The model's running metrics the live plots show."""


COLLECT_DELAY_S = 2.0
"""A closed tab's model is collected this long after its widget closes (once its session is
torn down; many tabs closed together are collected once)."""

_collector: threading.Timer | None = None
_collector_lock = threading.Lock()


def _collect_soon() -> None:
    """Run the cyclic garbage collector soon, in a thread of its own.

    A closed session is a web of cycles (Mesa's agents and their model point at each other,
    and so do the widgets and components): only the cyclic collector frees it, and left to
    itself it may not run for a long time, so a server that many tabs have visited would
    keep their models.
    """
    global _collector
    with _collector_lock:
        if _collector is None or not _collector.is_alive():
            _collector = threading.Timer(COLLECT_DELAY_S, gc.collect)
            _collector.daemon = True
            _collector.start()


class History:
    """The live plots' data: step, Xi, Theta and rho_L, spread evenly over the whole run.

    Bounded: once ``capacity`` points are kept, every other one is dropped and points are
    recorded half as often. An hour of play keeps the same few hundred points as a minute
    (the model's DataCollector, which keeps a row per collect, is not used while playing).
    These points are also the run's table the page offers as CSV.
    """

    def __init__(self, capacity: int = HISTORY_POINTS) -> None:
        self.capacity = capacity
        self.stride = 1  # frames per point kept
        self.frames = 0
        self.rows: list[tuple[int, float, float, float]] = []
        """One per point kept: (step, *SERIES). A download reads it from a thread of its own
        while frames run: a row is appended whole and the list is replaced, not edited."""

    def record(self, model: SwarmModel) -> None:
        """Count one frame; keep the model's running metrics if it is a frame kept."""
        self.frames += 1
        if self.frames % self.stride:
            return
        self.rows.append((model.steps, *(getattr(model, name) for name in SERIES)))
        if len(self.rows) >= self.capacity:
            # keep the points at multiples of the doubled stride: spacing stays even
            self.rows = self.rows[1::2]
            self.stride *= 2

    def series(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Steps and values of one series."""
        rows, column = self.rows, 1 + SERIES.index(name)
        steps = np.array([row[0] for row in rows], dtype=np.int64)
        return steps, np.array([row[column] for row in rows], dtype=float)


def plots_html(history: History, rho: float) -> str:
    """The three live plots: Xi, Theta and rho_L (against the global rho, dashed)."""
    steps, xi = history.series("xi")
    _, theta = history.series("theta")
    _, rho_local = history.series("rho_local")
    finite = rho_local[np.isfinite(rho_local)]
    top = max(float(finite.max()) if finite.size else 0.0, rho) * 1.15 or 1.0
    return "".join(
        (
            line_plot_svg("plot-xi", "Xi (running)", steps, xi, (0, 1), TARGET_COLOUR),
            line_plot_svg("plot-theta", "Theta (running)", steps, theta, (0, 1), EXPLORE_COLOUR),
            line_plot_svg(
                "plot-rho-local",
                "rho_L (running); dashed: rho",
                steps,
                rho_local,
                (0, top),
                RHO_LOCAL_COLOUR,
                reference=rho,
            ),
        )
    )


# Only what a frame changes is in this template: Vue renders it again at every frame, and
# the page's buttons (Vuetify components) would be rendered again with it.
_TEMPLATE = """
<template>
  <div class="swarm-live" style="display:flex;flex-wrap:wrap;gap:16px">
    <div style="flex:5 1 340px;min-width:min(300px,100%)">
      <div v-if="error" class="model-error error--text" style="margin:8px 0">{{ error }}</div>
      <div v-html="arena" style="contain:content"></div>
      <div style="font-size:13px">
        <span style="color:EXPLORE">&#9679; exploring</span> &nbsp;
        <span style="color:TRACK">&#9679; tracking</span> &nbsp;
        <span style="color:TARGET">&#9670; target</span>, its detection radius shaded;
        the box is the arena's walls, to scale.
      </div>
      <div v-html="metrics" style="contain:content"></div>
    </div>
    <div style="flex:4 1 300px;min-width:min(300px,100%)">
      <div v-html="plots" style="contain:content"></div>
      <div v-if="!diagram" class="curve-computing" :data-done="curve_done"
        :data-total="curve_total" style="max-width:420px;margin:12px 0">
        <div>{{ curve_status }}: {{ curve_done }} of {{ curve_total }} densities</div>
        <v-progress-linear class="curve-progress" height="8"
          :value="curve_total ? 100 * curve_done / curve_total : 0"></v-progress-linear>
      </div>
      <div style="position:relative;max-width:420px;contain:content">
        <div v-html="diagram"></div>
        <div v-html="marker" style="position:absolute;left:0;top:0;width:100%"></div>
      </div>
      <div v-if="diagram" style="font-size:12px;color:#555">{{ caption }}</div>
      <div style="position:relative;max-width:420px;contain:content;margin-top:12px">
        <div v-html="landscape"></div>
        <div v-html="landscape_marker" style="position:absolute;left:0;top:0;width:100%"></div>
      </div>
      <div style="font-size:12px;color:#555">{{ landscape_caption }}</div>
    </div>
  </div>
</template>
<script>
module.exports = {
  data() { return { pending: false, sent: 0, timer: null }; },
  mounted() { this.schedule(); },
  destroyed() { clearTimeout(this.timer); },
  watch: {
    frame() { this.pending = false; this.schedule(); },
    playing() { this.schedule(); },
  },
  methods: {
    schedule() {
      clearTimeout(this.timer);
      if (!this.playing || this.pending) return;
      const wait = Math.max(0, this.interval - (Date.now() - this.sent));
      this.timer = setTimeout(() => {
        if (!this.playing) return;
        this.pending = true;
        this.sent = Date.now();
        this.tick();
        // A frame that never comes back (a dropped message) must not stop the play.
        this.timer = setTimeout(() => { this.pending = false; this.schedule(); }, 3000);
      }, wait);
    },
  },
};
</script>
"""


class LiveWidget(ipyvue.VueTemplate):
    """One model, live: steps it on the browser's clock and sends what each frame changes.

    The page sets ``model`` and its ``seed``, ``playing``, ``steps_per_frame``,
    ``selected``, ``curve`` and the curve's progress; the rest is what it draws. A model
    that fails stops the play (``playing`` is set False, which the page hears) and shows
    why. What the page offers to download comes from here too: [`run_csv`][],
    [`diagram_svg`][], [`landscape_svg`][].
    """

    template = traitlets.Unicode(
        _TEMPLATE.replace("EXPLORE", EXPLORE_COLOUR)
        .replace("TRACK", TRACK_COLOUR)
        .replace("TARGET", TARGET_COLOUR)
    ).tag(sync=True)
    playing = traitlets.Bool(False).tag(sync=True)
    frame = traitlets.Int(0).tag(sync=True)
    interval = traitlets.Int(FRAME_INTERVAL_MS).tag(sync=True)
    steps_per_frame = traitlets.Int(DEFAULT_STEPS_PER_FRAME).tag(sync=True)
    curve_status = traitlets.Unicode("").tag(sync=True)
    curve_done = traitlets.Int(0).tag(sync=True)
    curve_total = traitlets.Int(0).tag(sync=True)
    # what a frame draws
    arena = traitlets.Unicode("").tag(sync=True)
    plots = traitlets.Unicode("").tag(sync=True)
    metrics = traitlets.Unicode("").tag(sync=True)
    diagram = traitlets.Unicode("").tag(sync=True)
    marker = traitlets.Unicode("").tag(sync=True)
    caption = traitlets.Unicode("").tag(sync=True)
    landscape = traitlets.Unicode("").tag(sync=True)
    landscape_marker = traitlets.Unicode("").tag(sync=True)
    landscape_caption = traitlets.Unicode("").tag(sync=True)
    error = traitlets.Unicode("").tag(sync=True)
    # not synced: Python objects of the page
    model = traitlets.Any(None)
    seed = traitlets.Any(None)
    selected = traitlets.Any(None)
    curve = traitlets.Any(None)

    def __init__(self, **kwargs) -> None:
        self.history = History()
        self.drops: list[Drop] = []  # made with the buttons, in order
        self.plotted = 0.0  # time.monotonic() of the last plots sent
        super().__init__(**kwargs)

    @traitlets.observe("model")
    def _new_model(self, change) -> None:
        self.history = History()
        self.drops = []
        self.error = ""
        self.draw()

    @traitlets.observe("selected", "curve")
    def _redraw(self, change) -> None:
        self.draw()

    @traitlets.observe("playing")
    def _paused(self, change) -> None:
        if not change["new"]:
            self.draw()  # the plots of the frame the play stopped at

    def vue_tick(self, data=None) -> None:
        """Called by the browser when it is ready for the next frame."""
        if self.playing:
            self.advance()
        else:
            self.frame += 1  # answer anyway, so the browser's clock never waits

    def close(self) -> None:
        """Closed with its session (a tab closed): let the model go now, not some day."""
        super().close()
        self.model = self.curve = None
        _collect_soon()

    def lose_half(self) -> None:
        """Half the trackers (rounded down) fail now: the teaching demo of a density that falls.

        They are drawn with the model's RNG and leave it (``SwarmModel.remove_trackers``); the
        rest play on at half the density. At least 2 must remain.
        """
        model = self.model
        if model is None:
            return
        n = model.params.N
        if n < 4:
            self.error = f"Only {n} trackers are left: at least 2 must remain after losing half."
            return
        model.remove_trackers(n // 2)
        self.drops.append(Drop(model.t, lost=n // 2))
        self.draw()

    def widen_arena(self) -> None:
        """The arena widens sqrt 2 times now: the other demo of a density that halves.

        The trackers and the target stay where they are and the walls move out
        (``SwarmModel.widen``); the swarm plays on at half the density, in an arena drawn to
        its new width.
        """
        if self.model is None:
            return
        self.model.widen(WIDEN_FACTOR)
        self.drops.append(Drop(self.model.t, factor=WIDEN_FACTOR))
        self.draw()

    def advance(self) -> None:
        """Run one frame (``steps_per_frame`` model steps) and draw it."""
        if self.model is None:
            return
        try:
            self.model.advance(self.steps_per_frame)
            self.history.record(self.model)
        except Exception as exc:  # a failing model must stop the play, not the page
            self.playing = False
            self.error = f"The model stopped: {exc!r}"
        self.draw(plots=not self.playing or time.monotonic() - self.plotted >= PLOT_INTERVAL_S)

    def draw(self, plots: bool = True) -> None:
        """Set what the browser shows from the model as it is now (one message).

        Args:
            plots: redraw the live plots too.
        """
        model = self.model
        if model is None:
            return
        curve = self.curve
        rho = model.rho  # the swarm as it is now: lower after a failure
        phase = phase_of_xi(curve_xi_at(curve, rho)) if curve is not None else None
        with self.hold_sync():
            self.arena = arena_svg(model, self.selected)
            self.metrics = metrics_html(model, phase)
            if plots:
                self.plots = plots_html(self.history, rho)
                self.plotted = time.monotonic()
            if curve is None:
                self.diagram = self.marker = ""
            else:
                # sent once per curve and model: a string equal to the last is not sent again
                self.diagram = phase_diagram_svg(curve, rho)
                self.marker = live_marker_svg(curve, rho, model.xi)
                p = model.run_params  # the settings the curve is of
                memory = f"memory={p.memory_steps}" if p.memory_steps else "no memory"
                preset = preset_name(p, own=("N", "k", "L", "strategy"))
                self.caption = (
                    f"N={p.N}, k={p.k}, {p.strategy}, {memory}, v_target={p.v_target:g}, "
                    + (f"preset {preset}" if preset != "custom" else "custom settings")
                    + f": {curve.source}. Red line: this swarm's rho; dot: its live Xi."
                )
            self.draw_landscape(model)
            self.frame += 1

    def draw_landscape(self, model: SwarmModel) -> None:
        """The k-rho panel of the swarm's N now (shipped map or predicted), its (rho, k) live."""
        n = model.params.N  # fewer after a failure: that N's map, if shipped
        k = float(model.swarm.k.mean())  # under adaptive_k, each tracker's own: their mean
        self.landscape = landscape_svg(n)
        self.landscape_marker = landscape_marker_svg(n, model.rho, k)
        if not self.landscape_marker:
            self.landscape_caption = ""
            return
        preset = preset_name(model.run_params, own=("N", "k", "L", "strategy"))
        note = "" if preset == "kfamily" else " These settings are not the map's preset."
        lo, hi = (10**v for v in landscape_axes(n))
        if not lo <= model.rho <= hi:
            note += f" This swarm's rho lies outside the drawn range ({lo:.3g} .. {hi:.3g})."
        here = f"dot: this swarm (rho = {model.rho:.3g}, k = {k:.3g})."
        if shipped_landscape(n) is not None:
            self.landscape_caption = (
                "The map shipped with the package (kfamily preset; docs/landscape). White "
                f"line: the best k at each density; {here}" + note
            )
        else:
            best = best_k(n, rho=model.rho)
            self.landscape_caption = (
                f"Predicted, not run: no map of N = {n} is shipped, so the panel draws the best "
                "k the landscape's law predicts (dashed line; shaded: its 95% interval; "
                f"docs/landscape). At this density: k* = {best.k} ({best.low}..{best.high})"
                + ("" if best.inside else ", extrapolated beyond the N and rho N it was fitted on")
                + f"; {here}"
                + note
            )

    def run_csv(self) -> str:
        """The run's table as CSV: the live plots' points, under the run's seed and Params."""
        model = self.model
        # copies (each one step under the GIL): frames may run on while this is written
        rows, drops = list(self.history.rows), list(self.drops)
        return run_csv(model.run_params, self.seed, model.engine, ("step", *SERIES), rows, drops)

    def diagram_svg(self) -> str:
        """The phase diagram, its live dot drawn in, as an SVG document ("" before its curve)."""
        diagram, marker, caption = self.diagram, self.marker, self.caption
        return standalone_svg(diagram, marker, title=caption) if diagram else ""

    def landscape_svg(self) -> str:
        """The landscape panel, its live dot drawn in, as an SVG document."""
        return standalone_svg(self.landscape, self.landscape_marker, title=self.landscape_caption)
