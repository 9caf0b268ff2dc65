"""The swarm_abm dashboard: ``solara run app.py``.

One page: the controls of the model (sidebar), the arena drawn to scale, live plots of
Xi, Theta and rho_L, the current metrics and phase, and the phase diagram Xi(rho) with a
marker where the live swarm sits. Everything is drawn as SVG in the browser from a few
kilobytes sent per frame, which is what lets the page show >= 5 frames and >= 100 model
steps per second (server-side matplotlib PNGs cost ~60 ms each).

Design notes:

- Every model lives inside a component (``Page``), so each browser session (tab) gets
  its own; nothing model-like is built at module level. The only module-level state is
  a cache of phase-diagram curves, which are plain data and the same for everyone.
- Play is driven by the browser: a small Vue widget (``Player``) asks the server for the
  next frame only after the previous one has arrived. Each frame is computed in the
  session's own message handler, so the model is never stepped by two threads at once
  and a slow browser slows the simulation instead of piling up frames.
- Inputs are bounded (N <= ``N_MAX``) and every invalid combination is turned into a
  message in the page; the page has no code console.
"""

from __future__ import annotations

import dataclasses
import functools
import html
import importlib.resources
import math
import os
import secrets
import threading
from collections.abc import Callable
from typing import Any

import ipyvue
import numpy as np
import pandas as pd
import solara
import solara.server.settings
import traitlets

from swarm_abm import STRATEGIES, Params, SwarmModel
from swarm_abm.algorithms import nearest
from swarm_abm.paper import LOG10_WIDTHS
from swarm_abm.params import PRESETS
from swarm_abm.phases import PHASES, XI_HIGH, XI_LOW, phase_boundaries, phase_of_xi

# A classroom server should not report its use to a third party: solara's default sends
# usage statistics to Mixpanel. SOLARA_TELEMETRY_MIXPANEL_ENABLE=True turns it back on.
if "SOLARA_TELEMETRY_MIXPANEL_ENABLE" not in os.environ:
    solara.server.settings.telemetry.mixpanel_enable = False
# The "runs on Solara" badge would cover the phase diagram's caption.
if "SOLARA_THEME_SHOW_BANNER" not in os.environ:
    solara.server.settings.theme.show_banner = False

N_MAX = 1000
"""Largest swarm the page accepts: bounded so that no input can freeze a shared server."""

L_MAX = 1000.0
"""Widest arena the page accepts."""

STEPS_PER_FRAME = (1, 2, 5, 10, 20, 50, 100, 200)
DEFAULT_STEPS_PER_FRAME = 10
FRAME_INTERVAL_MS = 50
"""Shortest time between two frames asked for by the browser (at most 20 frames/s)."""

HISTORY_POINTS = 400
"""Points drawn per live plot; longer histories are thinned evenly."""

EXPLORE_COLOUR = "#1f77b4"
TRACK_COLOUR = "#ff7f0e"
TARGET_COLOUR = "#d62728"
PHASE_COLOURS = {"low": "#fde0dd", "transition": "#fff7bc", "high": "#e5f5e0"}

DEFAULTS: dict[str, Any] = {
    "preset": "reference",
    "N": Params.N,
    "L": Params.L,
    "k": Params.k,
    "memory": Params.memory,
    "v_target": Params.v_target,
    "strategy": Params.strategy,
    "seed": "1",
}
"""The controls' first values; the first model is built from exactly these."""

# -- teaching presets ---------------------------------------------------------------------

TEACHING_PRESETS: dict[str, dict[str, Any]] = {
    "Low density": {"N": 50, "L": 100.0, "strategy": "adaptive"},
    "Transition": {"N": 50, "L": 40.0, "strategy": "adaptive"},
    "High density": {"N": 50, "L": 15.0, "strategy": "adaptive"},
    "Adaptive (L = 20)": {"N": 50, "L": 20.0, "strategy": "adaptive"},
    "Baseline (L = 20)": {"N": 50, "L": 20.0, "strategy": "baseline"},
}
"""What each teaching button sets (on top of ``DEFAULTS``: reference preset, k = 10, seed 1).
On the shipped default curve (``swarm_abm/data/phase_curve.csv``, 20,000 steps) Xi is
about 0.01 at L = 100, 0.46 at L = 40 and 1.0 at L = 15; at L = 20 the adaptive strategy
tracks almost always (Xi ~ 1.0) and the baseline about a third of the time (Xi ~ 0.38)."""

# -- the phase-diagram curve --------------------------------------------------------------

CURVE_WIDTHS = tuple(10**e for e in LOG10_WIDTHS)
"""Arena widths of a curve: the paper's sweep, L = 10^0.6 ... 10^2.65, log-spaced."""
CURVE_SEED = 1
"""Run i of a curve has seed CURVE_SEED + i."""
SHIPPED_CURVE = "phase_curve.csv"
"""The precomputed curves in ``swarm_abm/data`` (made by ``batch/make_phase_data.py``)."""
PAGE_CURVE_DENSITIES = 20
"""Densities of a curve computed in the page (the shipped curves have more)."""


def page_curve_steps(n: int) -> int:
    """Steps per run of a curve computed in the page: fewer for big swarms, so it stays short."""
    return int(min(10_000, max(2_000, 2_000_000 // n)))


def curve_runs(params: Params, densities: int) -> list[tuple[Params, int]]:
    """The (params, seed) runs of a density curve: ``params`` at the paper's widths."""
    widths = np.logspace(math.log10(CURVE_WIDTHS[0]), math.log10(CURVE_WIDTHS[1]), densities)
    return [(params.replace(L=float(w)), CURVE_SEED + i) for i, w in enumerate(widths)]


def curve_key(params: Params) -> Params:
    """What a curve depends on: every parameter but L (the one the curve varies)."""
    return params.replace(L=Params.L)


@functools.cache
def _shipped_curves() -> pd.DataFrame:
    path = importlib.resources.files("swarm_abm") / "data" / SHIPPED_CURVE
    try:
        with path.open() as handle:
            return pd.read_csv(handle)
    except FileNotFoundError:
        return pd.DataFrame()


def shipped_curve(params: Params) -> pd.DataFrame | None:
    """The shipped curve for these parameters (any L), or None if none was shipped."""
    frame = _shipped_curves()
    if frame.empty:
        return None
    mask = np.ones(len(frame), dtype=bool)
    # Only the fields that name a run (Params.identity): adaptive_k's constants do not
    # change a curve of another strategy, whatever defaults it was shipped with.
    for name, value in params.identity().items():
        if name == "L" or name not in frame:
            continue
        column = frame[name]
        if isinstance(value, str):
            mask &= (column == value).to_numpy()
        else:
            mask &= np.isclose(column.to_numpy(dtype=float), value, rtol=1e-12, atol=0)
    rows = frame[mask]
    return rows.sort_values("rho").reset_index(drop=True) if len(rows) else None


_curves: dict[Params, pd.DataFrame] = {}
_curve_lock = threading.Lock()  # one curve computed at a time: the server stays responsive


def curve_run(params: Params, seed: int, steps: int) -> dict[str, Any]:
    """One run of a curve: the row :func:`swarm_abm.run_row` gives, less its wall time.

    Advanced in short chunks: a compiled call holds the GIL for its whole length, and a
    run of many seconds in one call would freeze every session's play meanwhile. The
    chunking does not change the run (the engine carries its state from call to call).
    """
    model = SwarmModel.from_params(params, seed=seed, engine="fast", steps=steps)
    chunk = max(1, 20_000 // params.N)  # some tens of milliseconds of compiled work
    while model.t < steps:
        model.advance(min(chunk, steps - model.t))
    return {**dataclasses.asdict(params), "seed": seed, **model.summary(), "engine": "fast"}


def density_curve(
    params: Params, cancel: threading.Event | None = None
) -> tuple[pd.DataFrame, str] | None:
    """Xi against rho for ``params`` at every density: shipped, cached or computed now.

    Returns:
        The curve (one row per density, sorted by rho) and where it came from, or None if
        ``cancel`` was set before it was done.
    """
    key = curve_key(params)
    shipped = shipped_curve(key)
    if shipped is not None:
        steps = int(shipped["steps"].iloc[0])
        return shipped, f"{len(shipped)} densities x {steps:,} steps, shipped with the package"
    steps = page_curve_steps(key.N)
    source = f"{PAGE_CURVE_DENSITIES} densities x {steps:,} steps, computed here"
    with _curve_lock:
        if key not in _curves:
            rows = []
            for run_params, seed in curve_runs(key, PAGE_CURVE_DENSITIES):
                if cancel is not None and cancel.is_set():
                    return None
                rows.append(curve_run(run_params, seed, steps))
            _curves[key] = pd.DataFrame(rows).sort_values("rho").reset_index(drop=True)
    return _curves[key], source


def curve_xi_at(curve: pd.DataFrame, rho: float) -> float:
    """Xi of the curve at density rho, interpolated in log rho (clamped at its ends)."""
    return float(np.interp(math.log(rho), np.log(curve["rho"]), curve["xi"]))


# -- building a model from the controls ---------------------------------------------------


def parse_seed(text: str) -> int | None:
    """The seed typed in the page (a string), or None for a fresh random seed.

    Raises:
        ValueError: if it is not a whole number >= 0.
    """
    text = (text or "").strip()
    if not text:
        return None
    try:
        seed = int(text)
    except ValueError:
        seed = -1
    if seed < 0:
        raise ValueError(f"seed: got {text!r}, expected a whole number >= 0 (blank: random)")
    return seed


def params_of(settings: dict[str, Any]) -> Params:
    """The model parameters the controls describe.

    Raises:
        ValueError: naming the parameter, the value given and what is allowed.
    """
    n, width = settings["N"], settings["L"]
    if isinstance(n, int) and n > N_MAX:
        raise ValueError(f"N: got {n}, expected at most {N_MAX} in the dashboard")
    if isinstance(width, int | float) and width > L_MAX:
        raise ValueError(f"L: got {width:g}, expected at most {L_MAX:g} in the dashboard")
    return Params.preset(
        settings["preset"],
        N=n,
        L=float(width),
        k=settings["k"],
        memory=settings["memory"],
        v_target=float(settings["v_target"]),
        strategy=settings["strategy"],
    )


@dataclasses.dataclass
class Built:
    """A model built from the controls, or the message saying why it could not be."""

    model: SwarmModel | None = None
    seed: int | None = None
    error: str | None = None


def build(settings: dict[str, Any], steps_per_frame: int) -> Built:
    """A new fast-engine model for the controls' values, or a message (never an exception)."""
    try:
        params = params_of(settings)
        seed = parse_seed(settings["seed"])
    except ValueError as error:
        return Built(error=str(error))
    if seed is None:
        seed = secrets.randbelow(1_000_000)  # short, so that a user can type it back in
    model = SwarmModel.from_params(params, seed=seed, engine="fast", collect_every=steps_per_frame)
    return Built(model=model, seed=seed)


def clamp_k(k: int, n: Any) -> int:
    """The k to use: within 1..N-1 (N taken within 2..N_MAX, whatever was typed)."""
    n = min(max(n, 2), N_MAX) if isinstance(n, int) else 2
    return min(max(int(k), 1), n - 1)


# -- what a frame shows -------------------------------------------------------------------


class History:
    """The live plots' data: step, Xi, Theta and rho_L after every frame.

    Read from the model's DataCollector, whose last row is the frame just run.
    """

    def __init__(self) -> None:
        self.steps: list[int] = []
        self.values: dict[str, list[float]] = {"xi": [], "theta": [], "rho_local": []}

    def record(self, model: SwarmModel) -> None:
        """Append the model's last collected row."""
        self.steps.append(model.steps)
        for name, values in self.values.items():
            values.append(float(model.datacollector.model_vars[name][-1]))

    def thinned(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """Steps and values of one series, at most HISTORY_POINTS of them."""
        steps, values = np.asarray(self.steps), np.asarray(self.values[name])
        if len(steps) > HISTORY_POINTS:
            keep = np.unique(np.linspace(0, len(steps) - 1, HISTORY_POINTS).astype(int))
            steps, values = steps[keep], values[keep]
        return steps, values


def k_nearest(model: SwarmModel, i: int) -> np.ndarray:
    """Indices of the k nearest other trackers of tracker i (the model's own definition)."""
    k = model.params.k
    idx, d2 = np.empty(k, dtype=np.int64), np.empty(k)
    nearest(model.swarm.x, i, k, idx, d2)
    return idx


def arena_svg(model: SwarmModel, selected: int | None) -> str:
    """The arena to scale: walls, target and its detection radius, trackers by mode.

    With ``selected``, that tracker is ringed, with its repulsion radius and lines to its
    k nearest neighbours.
    """
    p = model.params
    half = p.L / 2
    pad = p.L * 0.02
    dot = p.L / 110  # trackers are points in the model; drawn big enough to see
    x = model.swarm.x
    tracking = model.swarm.tracking
    parts = [
        f'<svg id="arena" data-step="{model.steps}" data-n="{p.N}" '
        f'viewBox="{-half - pad:.4g} {-half - pad:.4g} {p.L + 2 * pad:.4g} {p.L + 2 * pad:.4g}" '
        'width="100%" style="max-width:560px;background:#fff" '
        'xmlns="http://www.w3.org/2000/svg">',
        f'<rect class="wall" x="{-half:.4g}" y="{-half:.4g}" width="{p.L:.4g}" '
        f'height="{p.L:.4g}" fill="#fafafa" stroke="#222" stroke-width="2" '
        'vector-effect="non-scaling-stroke"/>',
    ]
    if selected is not None and 0 <= selected < p.N:
        xi_, yi_ = x[selected]
        for j in k_nearest(model, selected):
            parts.append(
                f'<line class="link" x1="{xi_:.3f}" y1="{-yi_:.3f}" x2="{x[j, 0]:.3f}" '
                f'y2="{-x[j, 1]:.3f}" stroke="#888" stroke-width="1" '
                'vector-effect="non-scaling-stroke"/>'
            )
        parts.append(
            f'<circle class="repulsion" cx="{xi_:.3f}" cy="{-yi_:.3f}" '
            f'r="{model.swarm.R[selected]:.3f}" fill="none" stroke="#555" '
            'stroke-dasharray="4 3" stroke-width="1" vector-effect="non-scaling-stroke"/>'
        )
    tx, ty = model.target_state.position
    size = 1.6 * dot
    parts.append(
        f'<circle class="detection" cx="{tx:.3f}" cy="{-ty:.3f}" r="{p.r_detect:.4g}" '
        f'fill="{TARGET_COLOUR}" fill-opacity="0.15" stroke="{TARGET_COLOUR}" '
        'stroke-width="1" vector-effect="non-scaling-stroke"/>'
    )
    for i in range(p.N):
        mode = "track" if tracking[i] else "explore"
        colour = TRACK_COLOUR if tracking[i] else EXPLORE_COLOUR
        parts.append(
            f'<circle class="tracker {mode}" cx="{x[i, 0]:.3f}" cy="{-x[i, 1]:.3f}" '
            f'r="{dot:.3g}" fill="{colour}"/>'
        )
    if selected is not None and 0 <= selected < p.N:
        parts.append(
            f'<circle class="selected" cx="{x[selected, 0]:.3f}" cy="{-x[selected, 1]:.3f}" '
            f'r="{2.2 * dot:.3g}" fill="none" stroke="#000" stroke-width="2" '
            'vector-effect="non-scaling-stroke"/>'
        )
    parts.append(
        f'<path class="target" d="M {tx - size:.3f} {-ty:.3f} L {tx:.3f} {-ty - size:.3f} '
        f'L {tx + size:.3f} {-ty:.3f} L {tx:.3f} {-ty + size:.3f} Z" '
        f'fill="{TARGET_COLOUR}" stroke="#000" stroke-width="1" '
        'vector-effect="non-scaling-stroke"/>'
    )
    parts.append("</svg>")
    return "".join(parts)


_W, _H = 360, 150  # a plot's size in pixels
_M = {"left": 44, "right": 10, "top": 22, "bottom": 24}


def _frame(plot_id: str, title: str) -> list[str]:
    return [
        f'<svg id="{plot_id}" class="plot" viewBox="0 0 {_W} {_H}" width="100%" '
        f'style="max-width:{_W}px" xmlns="http://www.w3.org/2000/svg" font-family="sans-serif">',
        f'<text x="{_M["left"]}" y="14" font-size="12" font-weight="bold">{html.escape(title)}'
        "</text>",
    ]


def _tick(label: str, x: float, y: float, anchor: str) -> str:
    return f'<text x="{x:.1f}" y="{y:.1f}" font-size="10" text-anchor="{anchor}">{label}</text>'


def _fmt(value: float) -> str:
    return f"{value:.3g}" if math.isfinite(value) else "-"


def line_plot_svg(
    plot_id: str,
    title: str,
    steps: np.ndarray,
    values: np.ndarray,
    y_range: tuple[float, float],
    colour: str,
    reference: float | None = None,
) -> str:
    """A small line plot of ``values`` against ``steps`` (optionally a dashed reference)."""
    x0, x1 = _M["left"], _W - _M["right"]
    y0, y1 = _H - _M["bottom"], _M["top"]
    low, high = y_range
    s_max = max(int(steps[-1]) if len(steps) else 0, 1)

    def sx(s):
        return x0 + (x1 - x0) * np.asarray(s, dtype=float) / s_max

    def sy(v):
        return y0 + (y1 - y0) * (np.asarray(v, dtype=float) - low) / (high - low)

    parts = _frame(plot_id, title)
    parts.append(
        f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="#fff" stroke="#999"/>'
    )
    for v in (low, (low + high) / 2, high):
        parts.append(_tick(_fmt(v), x0 - 4, float(sy(v)) + 3, "end"))
    parts.append(_tick("0", x0, _H - 8, "start"))
    parts.append(_tick(f"{s_max:,} steps", x1, _H - 8, "end"))
    if reference is not None and low <= reference <= high:
        y = float(sy(reference))
        parts.append(
            f'<line x1="{x0}" y1="{y:.1f}" x2="{x1}" y2="{y:.1f}" stroke="#444" '
            'stroke-dasharray="4 3"/>'
        )
    finite = np.isfinite(values)
    if finite.any():
        xs, ys = sx(steps[finite]), sy(np.clip(values[finite], low, high))
        points = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(xs, ys, strict=True))
        parts.append(
            f'<polyline class="series" points="{points}" fill="none" stroke="{colour}" '
            'stroke-width="1.5"/>'
        )
    parts.append("</svg>")
    return "".join(parts)


def phase_diagram_svg(curve: pd.DataFrame, rho: float, live_xi: float) -> str:
    """Xi against rho (log axis) with the phase bands and a marker at the live swarm."""
    width, height = 420, 220
    x0, x1, y0, y1 = 48, width - 12, height - 30, 24
    log_rho = np.log10(curve["rho"].to_numpy())
    lo, hi = math.floor(log_rho.min()), math.ceil(log_rho.max())

    def sx(log_r):
        return x0 + (x1 - x0) * (np.asarray(log_r, dtype=float) - lo) / (hi - lo)

    def sy(v):
        return y0 + (y1 - y0) * np.asarray(v, dtype=float)

    parts = [
        f'<svg id="phase-diagram" class="plot" viewBox="0 0 {width} {height}" width="100%" '
        f'style="max-width:{width}px" xmlns="http://www.w3.org/2000/svg" '
        'font-family="sans-serif">',
        f'<text x="{x0}" y="14" font-size="12" font-weight="bold">'
        "Tracking performance Xi against density rho</text>",
    ]
    enter_transition, enter_high = phase_boundaries(curve["rho"], curve["xi"])
    edges = [lo, hi, hi]
    if math.isfinite(enter_transition):
        edges[0] = math.log10(enter_transition)
    if math.isfinite(enter_high):
        edges[1] = math.log10(enter_high)
    bands = zip(PHASES, [lo, edges[0], edges[1]], [edges[0], edges[1], hi], strict=True)
    for name, a, b in bands:
        if b > a:
            xa, xb = float(sx(a)), float(sx(b))
            parts.append(
                f'<rect class="band" x="{xa:.1f}" y="{y1}" width="{xb - xa:.1f}" '
                f'height="{y0 - y1}" fill="{PHASE_COLOURS[name]}"/>'
            )
            parts.append(_tick(name, (xa + xb) / 2, y1 + 12, "middle"))
    parts.append(
        f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="none" stroke="#999"/>'
    )
    for level in (XI_LOW, XI_HIGH):
        y = float(sy(level))
        parts.append(
            f'<line x1="{x0}" y1="{y:.1f}" x2="{x1}" y2="{y:.1f}" stroke="#bbb" '
            'stroke-dasharray="2 3"/>'
        )
    for v in (0, 0.5, 1):
        parts.append(_tick(f"{v:g}", x0 - 4, float(sy(v)) + 3, "end"))
    for e in range(lo, hi + 1):
        parts.append(_tick(f"1e{e}", float(sx(e)), height - 16, "middle"))
    parts.append(_tick("rho = N / L^2", (x0 + x1) / 2, height - 3, "middle"))
    xs, ys = sx(log_rho), sy(curve["xi"].to_numpy())
    points = " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(xs, ys, strict=True))
    parts.append(f'<polyline points="{points}" fill="none" stroke="#333" stroke-width="1.5"/>')
    for a, b in zip(xs, ys, strict=True):
        parts.append(f'<circle class="curve-point" cx="{a:.1f}" cy="{b:.1f}" r="2" fill="#333"/>')
    marker_x = float(sx(min(max(math.log10(rho), lo), hi)))
    parts.append(
        f'<line id="rho-marker" x1="{marker_x:.1f}" y1="{y1}" x2="{marker_x:.1f}" y2="{y0}" '
        f'stroke="{TARGET_COLOUR}" stroke-width="2"/>'
    )
    if math.isfinite(live_xi):
        parts.append(
            f'<circle id="live-marker" cx="{marker_x:.1f}" cy="{float(sy(live_xi)):.1f}" r="5" '
            f'fill="{TARGET_COLOUR}" stroke="#000"/>'
        )
    parts.append("</svg>")
    return "".join(parts)


# -- components ---------------------------------------------------------------------------

_PLAYER_VUE = """
<template><span class="swarm-player" style="display: none"></span></template>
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


class PlayerWidget(ipyvue.VueTemplate):
    """Asks the server for a frame, waits for it to arrive, then asks for the next one."""

    template = traitlets.Unicode(_PLAYER_VUE).tag(sync=True)
    playing = traitlets.Bool(False).tag(sync=True)
    frame = traitlets.Int(0).tag(sync=True)
    interval = traitlets.Int(FRAME_INTERVAL_MS).tag(sync=True)
    handler = traitlets.Any(None)  # not synced: the Python callback of a tick

    def vue_tick(self, data=None):
        """Called by the browser when it is ready for the next frame."""
        if self.handler is not None:
            self.handler()


@solara.component
def Player(playing: bool, frame: int, on_tick: Callable[[], None]):
    """The browser-side clock of Play (an invisible element)."""
    return PlayerWidget.element(playing=playing, frame=frame, handler=on_tick)


def phase_panel(result: solara.Result, params: Params, live_xi: float) -> None:
    """The phase diagram of the settings (a spinner while their curve is computed)."""
    key = curve_key(params)
    if result.state == solara.ResultState.ERROR:
        solara.Error(f"Could not compute the phase diagram: {result.error}")
    elif result.state != solara.ResultState.FINISHED or result.value is None:
        with solara.Row(style={"align-items": "center"}):
            solara.SpinnerSolara(size="60px")
            solara.Text(
                f"Computing Xi(rho) for N={key.N}, k={key.k} "
                f"({PAGE_CURVE_DENSITIES} densities x {page_curve_steps(key.N):,} steps)...",
                classes=["curve-computing"],
            )
    else:
        curve, source = result.value
        solara.HTML(tag="div", unsafe_innerHTML=phase_diagram_svg(curve, params.rho, live_xi))
        solara.Text(
            f"N={key.N}, k={key.k}, {key.strategy}, memory={key.memory}, "
            f"v_target={key.v_target:g}: {source}. Red line: this swarm's rho; dot: its live Xi.",
            style={"font-size": "12px", "color": "#555"},
        )


def _metrics_html(model: SwarmModel, curve_phase: str | None) -> str:
    xi = model.xi
    live_phase = phase_of_xi(xi) if math.isfinite(xi) else "-"
    rows = [
        ("step", f'<span id="step-count">{model.steps}</span>'),
        ("rho = N / L^2", f"{model.rho:.4g}"),
        ("Xi (tracking performance)", _fmt(xi)),
        ("Theta (exploration ratio)", _fmt(model.theta)),
        ("rho_L (local density)", _fmt(model.rho_local)),
        ("Delta rho = rho_L - rho", _fmt(model.delta_rho)),
        ("phase of these settings (curve)", f'<b id="phase">{curve_phase or "..."}</b>'),
        ("phase of the live Xi so far", live_phase),
    ]
    if model.params.strategy == "adaptive_k":  # each tracker's own k: show where they went
        ks = model.swarm.k
        rows.append(("k, mean (min..max)", f"{ks.mean():.1f} ({ks.min()}..{ks.max()})"))
    cells = "".join(
        f'<tr><td style="padding:1px 10px 1px 0;color:#555">{a}</td><td>{b}</td></tr>'
        for a, b in rows
    )
    return f'<table id="metrics" style="font-size:14px">{cells}</table>'


@solara.component
def Live(
    model: SwarmModel,
    seed: int,
    playing: bool,
    on_playing: Callable[[bool], None],
    steps_per_frame: int,
    on_steps_per_frame: Callable[[int], None],
    selected: int | None,
    on_reset: Callable[[], None],
):
    """The running model: its buttons, arena, plots, metrics and phase diagram."""
    frame, set_frame = solara.use_state(0)
    history = solara.use_memo(History, [model])
    error, set_error = solara.use_state(None)
    key = curve_key(model.params)
    curve = solara.use_thread(
        lambda cancel: density_curve(key, cancel), dependencies=[key], intrusive_cancel=False
    )
    phase = None
    if curve.state == solara.ResultState.FINISHED and curve.value is not None:
        phase = phase_of_xi(curve_xi_at(curve.value[0], model.rho))

    def advance() -> None:
        try:
            model.collect_every = steps_per_frame
            model.step()
            history.record(model)
        except Exception as exc:  # a failing model must stop the play, not the page
            on_playing(False)
            set_error(f"The model stopped: {exc!r}")
        set_frame(lambda f: f + 1)

    def on_tick() -> None:
        if playing:
            advance()
        else:
            set_frame(lambda f: f + 1)  # answer anyway, so the browser's clock never waits

    Player(playing=playing, frame=frame, on_tick=on_tick)
    with solara.Row(style={"align-items": "center", "flex-wrap": "wrap"}):
        solara.Button(
            "Pause" if playing else "Play",
            icon_name="mdi-pause" if playing else "mdi-play",
            on_click=lambda: on_playing(not playing),
            color="primary",
            classes=["play-button"],
        )
        solara.Button("Step", icon_name="mdi-skip-next", on_click=advance, disabled=playing)
        solara.Button("Reset", icon_name="mdi-restore", on_click=on_reset)
        solara.Select(
            "steps per frame",
            value=steps_per_frame,
            values=list(STEPS_PER_FRAME),
            on_value=on_steps_per_frame,
            style={"max-width": "140px"},
        )
        solara.Text(f"seed {seed}", style={"color": "#555"})
    if error:
        solara.Error(error)
    with solara.Columns([5, 4]):
        with solara.Column():
            solara.HTML(tag="div", unsafe_innerHTML=arena_svg(model, selected))
            solara.HTML(
                tag="div",
                unsafe_innerHTML=(
                    f'<span style="color:{EXPLORE_COLOUR}">&#9679; exploring</span> &nbsp; '
                    f'<span style="color:{TRACK_COLOUR}">&#9679; tracking</span> &nbsp; '
                    f'<span style="color:{TARGET_COLOUR}">&#9670; target</span>, its '
                    "detection radius shaded; the box is the arena's walls, to scale."
                ),
                style={"font-size": "13px"},
            )
            # A plain function, not a component: a component given the same (mutable) model
            # again is not re-rendered, and the numbers would freeze.
            solara.HTML(tag="div", unsafe_innerHTML=_metrics_html(model, phase))
        with solara.Column():
            steps, xi = history.thinned("xi")
            solara.HTML(
                tag="div",
                unsafe_innerHTML=line_plot_svg(
                    "plot-xi", "Xi (running)", steps, xi, (0, 1), TARGET_COLOUR
                ),
            )
            steps, theta = history.thinned("theta")
            solara.HTML(
                tag="div",
                unsafe_innerHTML=line_plot_svg(
                    "plot-theta", "Theta (running)", steps, theta, (0, 1), EXPLORE_COLOUR
                ),
            )
            steps, rho_local = history.thinned("rho_local")
            finite = rho_local[np.isfinite(rho_local)]
            top = max(float(finite.max()) if finite.size else 0.0, model.rho) * 1.15 or 1.0
            solara.HTML(
                tag="div",
                unsafe_innerHTML=line_plot_svg(
                    "plot-rho-local",
                    "rho_L (running); dashed: rho",
                    steps,
                    rho_local,
                    (0, top),
                    "#2ca02c",
                    reference=model.rho,
                ),
            )
            phase_panel(curve, model.params, model.xi)


@solara.component
def Controls(settings: dict[str, Any], on_settings: Callable[[dict[str, Any]], None]):
    """The model's inputs; k is kept within 1..N-1 whatever is typed."""

    def change(**fields: Any) -> None:
        new = {**settings, **fields}
        new["k"] = clamp_k(new["k"], new["N"])
        on_settings(new)

    n_for_k = min(max(settings["N"], 2), N_MAX)
    solara.ToggleButtonsSingle(
        value=settings["preset"], values=list(PRESETS), on_value=lambda v: change(preset=v)
    )
    solara.InputInt(
        f"N, trackers (2..{N_MAX})", value=settings["N"], on_value=lambda v: change(N=v)
    )
    solara.InputFloat("L, arena width", value=settings["L"], on_value=lambda v: change(L=v))
    solara.SliderInt(
        f"k = {settings['k']} neighbours (1..{n_for_k - 1})",
        value=settings["k"],
        min=1,
        max=max(n_for_k - 1, 1),
        on_value=lambda v: change(k=v),
    )
    solara.SliderInt(
        f"memory = {settings['memory']} steps",
        value=settings["memory"],
        min=0,
        max=200,
        on_value=lambda v: change(memory=v),
        disabled=settings["strategy"] == "baseline",
    )
    solara.SliderFloat(
        f"target speed = {settings['v_target']:.2f} (trackers: {Params.v_max:g})",
        value=settings["v_target"],
        min=0.0,
        max=0.5,
        step=0.01,
        on_value=lambda v: change(v_target=v),
    )
    solara.ToggleButtonsSingle(
        value=settings["strategy"], values=list(STRATEGIES), on_value=lambda v: change(strategy=v)
    )
    solara.InputText(
        "seed (blank: random)",
        value=settings["seed"],
        on_value=lambda v: change(seed=v),
        continuous_update=False,
    )


@solara.component
def Page():
    """The dashboard: one model per browser session."""
    settings, set_settings = solara.use_state(DEFAULTS)
    resets, set_resets = solara.use_state(0)
    playing, set_playing = solara.use_state(False)
    steps_per_frame, set_steps_per_frame = solara.use_state(DEFAULT_STEPS_PER_FRAME)
    show_links, set_show_links = solara.use_state(False)
    selected, set_selected = solara.use_state(0)

    built = solara.use_memo(
        lambda: build(settings, steps_per_frame), [tuple(settings.items()), resets]
    )

    def teach(name: str) -> None:
        set_settings({**DEFAULTS, **TEACHING_PRESETS[name]})
        set_resets(lambda r: r + 1)

    solara.Title("swarm_abm: search and track")
    with solara.Sidebar():
        solara.HTML(tag="h3", unsafe_innerHTML="Model")
        Controls(settings, set_settings)
        n = built.model.params.N if built.model else 2
        solara.Checkbox(
            label="show k-nearest links of one tracker",
            value=show_links,
            on_value=set_show_links,
        )
        if show_links:
            solara.SliderInt(
                "tracker", value=min(selected, n - 1), min=0, max=n - 1, on_value=set_selected
            )
        solara.HTML(tag="h3", unsafe_innerHTML="For a class", style={"margin-top": "12px"})
        with solara.Row(style={"flex-wrap": "wrap"}):
            for name in TEACHING_PRESETS:
                solara.Button(name, on_click=functools.partial(teach, name), small=True)
        solara.Text("docs/teaching.md says what to look at in each.")

    solara.Text(
        "N trackers (slower than the target) search an L x L arena and track the target "
        "together, each talking to its k nearest neighbours."
    )
    if built.error:
        solara.Error(built.error, classes=["settings-error"])
        return
    link_to = min(selected, built.model.params.N - 1) if show_links else None
    Live(
        built.model,
        built.seed,
        playing,
        set_playing,
        steps_per_frame,
        set_steps_per_frame,
        link_to,
        lambda: set_resets(lambda r: r + 1),
    )
