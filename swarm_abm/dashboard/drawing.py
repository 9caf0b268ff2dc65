"""What a frame shows, as SVG and HTML strings: the arena, the live plots, the phase diagram.

Pure functions of the model (or of plain arrays): the browser draws the strings, so a frame
costs the server a few string joins, not a rendered image.
"""

from __future__ import annotations

import functools
import html
import math

import numpy as np

from swarm_abm import SwarmModel
from swarm_abm.algorithms import nearest
from swarm_abm.phases import PHASES, XI_HIGH, XI_LOW, phase_boundaries, phase_of_xi

from .curves import Curve

EXPLORE_COLOUR = "#1f77b4"
TRACK_COLOUR = "#ff7f0e"
TARGET_COLOUR = "#d62728"
RHO_LOCAL_COLOUR = "#2ca02c"
PHASE_COLOURS = {"low": "#fde0dd", "transition": "#fff7bc", "high": "#e5f5e0"}

# Attributes, not a <style> element in the arena: a style sheet that came with every frame
# made the browser recompute the style of the whole page each time.
_NSS = 'vector-effect="non-scaling-stroke"'
_MODE = {True: f'track" fill="{TRACK_COLOUR}', False: f'explore" fill="{EXPLORE_COLOUR}'}


def k_nearest(model: SwarmModel, i: int) -> np.ndarray:
    """Indices of the k nearest other trackers of tracker i (the model's own definition).

    k is tracker i's own k: all trackers share Params.k but under ``adaptive_k``.
    """
    k = int(model.swarm.k[i])
    idx, d2 = np.empty(k, dtype=np.int64), np.empty(k)
    nearest(model.swarm.x, i, k, idx, d2)
    return idx


def arena_svg(model: SwarmModel, selected: int | None) -> str:
    """The arena to scale: walls, target and its detection radius, trackers by mode.

    With ``selected``, that tracker is ringed, with its repulsion radius and lines to its
    k nearest neighbours. The y axis points up, as in the model.
    """
    p = model.params
    half = p.L / 2
    pad = p.L * 0.02
    dot = p.L / 110  # trackers are points in the model; drawn big enough to see
    x = model.swarm.x
    n = p.N  # the swarm as it is now: fewer once trackers have failed
    parts = [
        f'<svg id="arena" data-step="{model.steps}" data-n="{n}" data-l="{p.L:g}" '
        f'data-k="{p.k}" '
        f'viewBox="{-half - pad:.4g} {-half - pad:.4g} {p.L + 2 * pad:.4g} {p.L + 2 * pad:.4g}" '
        'width="100%" style="max-width:560px;background:#fff" '
        'xmlns="http://www.w3.org/2000/svg">',
        f'<rect class="wall" x="{-half:.4g}" y="{-half:.4g}" width="{p.L:.4g}" '
        f'height="{p.L:.4g}" fill="#fafafa" stroke="#222" stroke-width="2" {_NSS}/>',
    ]
    show = selected is not None and 0 <= selected < n
    if show:
        xs, ys = x[selected]
        parts.extend(
            f'<line class="link" x1="{xs:.3f}" y1="{-ys:.3f}" x2="{x[j, 0]:.3f}" '
            f'y2="{-x[j, 1]:.3f}" stroke="#888" stroke-width="1" {_NSS}/>'
            for j in k_nearest(model, selected)
        )
        parts.append(
            f'<circle class="repulsion" cx="{xs:.3f}" cy="{-ys:.3f}" '
            f'r="{model.swarm.R[selected]:.3f}" fill="none" stroke="#555" '
            f'stroke-dasharray="4 3" stroke-width="1" {_NSS}/>'
        )
    tx, ty = model.target_state.position
    parts.append(
        f'<circle class="detection" cx="{tx:.3f}" cy="{-ty:.3f}" r="{p.r_detect:.4g}" '
        f'fill="{TARGET_COLOUR}" fill-opacity="0.15" stroke="{TARGET_COLOUR}" '
        f'stroke-width="1" {_NSS}/>'
    )
    r = f"{dot:.3g}"
    parts.extend(
        f'<circle class="tracker {_MODE[mode]}" cx="{a:.3f}" cy="{-b:.3f}" r="{r}"/>'
        for (a, b), mode in zip(x.tolist(), model.swarm.tracking.tolist(), strict=True)
    )
    if show:
        parts.append(
            f'<circle class="selected" cx="{xs:.3f}" cy="{-ys:.3f}" r="{2.2 * dot:.3g}" '
            f'fill="none" stroke="#000" stroke-width="2" {_NSS}/>'
        )
    size = 1.6 * dot
    parts.append(
        f'<path class="target" d="M {tx - size:.3f} {-ty:.3f} L {tx:.3f} {-ty - size:.3f} '
        f'L {tx + size:.3f} {-ty:.3f} L {tx:.3f} {-ty + size:.3f} Z" '
        f'fill="{TARGET_COLOUR}" stroke="#000" stroke-width="1" {_NSS}/>'
    )
    parts.append("</svg>")
    return "".join(parts)


_W, _H = 360, 150  # a plot's size in pixels
_M = {"left": 44, "right": 10, "top": 22, "bottom": 24}


def _tick(label: str, x: float, y: float, anchor: str) -> str:
    return f'<text x="{x:.1f}" y="{y:.1f}" font-size="10" text-anchor="{anchor}">{label}</text>'


def fmt(value: float) -> str:
    """A metric for the page: three significant digits, ``-`` while undefined."""
    return f"{value:.3g}" if math.isfinite(value) else "-"


def _points(xs: np.ndarray, ys: np.ndarray) -> str:
    return " ".join(f"{a:.1f},{b:.1f}" for a, b in zip(xs.tolist(), ys.tolist(), strict=True))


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
    steps, values = np.asarray(steps), np.asarray(values, dtype=float)
    x0, x1 = _M["left"], _W - _M["right"]
    y0, y1 = _H - _M["bottom"], _M["top"]
    low, high = y_range
    s_max = max(int(steps[-1]) if len(steps) else 0, 1)

    def sx(s):
        return x0 + (x1 - x0) * np.asarray(s, dtype=float) / s_max

    def sy(v):
        return y0 + (y1 - y0) * (np.asarray(v, dtype=float) - low) / (high - low)

    parts = [
        f'<svg id="{plot_id}" class="plot" viewBox="0 0 {_W} {_H}" width="100%" '
        f'style="max-width:{_W}px" xmlns="http://www.w3.org/2000/svg" font-family="sans-serif">',
        f'<text x="{x0}" y="14" font-size="12" font-weight="bold">{html.escape(title)}</text>',
        f'<rect x="{x0}" y="{y1}" width="{x1 - x0}" height="{y0 - y1}" fill="#fff" stroke="#999"/>',
    ]
    for v in (low, (low + high) / 2, high):
        parts.append(_tick(fmt(v), x0 - 4, float(sy(v)) + 3, "end"))
    parts.append(_tick("0", x0, _H - 8, "start"))
    parts.append(_tick(f"{s_max:,} step{'s' if s_max != 1 else ''}", x1, _H - 8, "end"))
    if reference is not None and low <= reference <= high:
        y = float(sy(reference))
        parts.append(
            f'<line x1="{x0}" y1="{y:.1f}" x2="{x1}" y2="{y:.1f}" stroke="#444" '
            'stroke-dasharray="4 3"/>'
        )
    finite = np.isfinite(values)
    if finite.any():
        xs, ys = sx(steps[finite]), sy(np.clip(values[finite], low, high))
        parts.append(
            f'<polyline class="series" points="{_points(xs, ys)}" fill="none" '
            f'stroke="{colour}" stroke-width="1.5"/>'
        )
    parts.append("</svg>")
    return "".join(parts)


_PD_W, _PD_H = 420, 220  # the phase diagram's size in pixels
_PD_X0, _PD_X1, _PD_Y0, _PD_Y1 = 48, _PD_W - 12, _PD_H - 30, 24


def _diagram_axes(curve: Curve) -> tuple[int, int]:
    return math.floor(curve.log_rho.min()), math.ceil(curve.log_rho.max())


def _diagram_x(log_rho, lo: int, hi: int):
    return _PD_X0 + (_PD_X1 - _PD_X0) * (np.asarray(log_rho, dtype=float) - lo) / (hi - lo)


def _diagram_y(xi):
    return _PD_Y0 + (_PD_Y1 - _PD_Y0) * np.asarray(xi, dtype=float)


@functools.lru_cache(maxsize=256)
def phase_diagram_svg(curve: Curve, rho: float) -> str:
    """Xi against rho (log axis) with the phase bands and a line at this swarm's rho.

    The same for every frame of a model (the live Xi is [`live_marker_svg`][]), so it is
    built once and the browser is sent it once.
    """
    points = curve.points
    lo, hi = _diagram_axes(curve)

    def sx(log_r):
        return _diagram_x(log_r, lo, hi)

    parts = [
        f'<svg id="phase-diagram" class="plot" viewBox="0 0 {_PD_W} {_PD_H}" width="100%" '
        f'style="max-width:{_PD_W}px" xmlns="http://www.w3.org/2000/svg" '
        'font-family="sans-serif">',
        f'<text x="{_PD_X0}" y="14" font-size="12" font-weight="bold">'
        "Tracking performance Xi against density rho</text>",
    ]
    enter_transition, enter_high = phase_boundaries(points["rho"], points["xi"])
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
                f'<rect class="band" x="{xa:.1f}" y="{_PD_Y1}" width="{xb - xa:.1f}" '
                f'height="{_PD_Y0 - _PD_Y1}" fill="{PHASE_COLOURS[name]}"/>'
            )
            parts.append(_tick(name, (xa + xb) / 2, _PD_Y1 + 12, "middle"))
    parts.append(
        f'<rect x="{_PD_X0}" y="{_PD_Y1}" width="{_PD_X1 - _PD_X0}" height="{_PD_Y0 - _PD_Y1}" '
        'fill="none" stroke="#999"/>'
    )
    for level in (XI_LOW, XI_HIGH):
        y = float(_diagram_y(level))
        parts.append(
            f'<line x1="{_PD_X0}" y1="{y:.1f}" x2="{_PD_X1}" y2="{y:.1f}" stroke="#bbb" '
            'stroke-dasharray="2 3"/>'
        )
    for v in (0, 0.5, 1):
        parts.append(_tick(f"{v:g}", _PD_X0 - 4, float(_diagram_y(v)) + 3, "end"))
    for e in range(lo, hi + 1):
        parts.append(_tick(f"1e{e}", float(sx(e)), _PD_H - 16, "middle"))
    parts.append(_tick("rho = N / L^2", (_PD_X0 + _PD_X1) / 2, _PD_H - 3, "middle"))
    xs, ys = sx(curve.log_rho), _diagram_y(curve.xi)
    parts.append(
        f'<polyline points="{_points(xs, ys)}" fill="none" stroke="#333" stroke-width="1.5"/>'
    )
    parts.extend(
        f'<circle class="curve-point" cx="{a:.1f}" cy="{b:.1f}" r="2" fill="#333"/>'
        for a, b in zip(xs.tolist(), ys.tolist(), strict=True)
    )
    marker_x = float(sx(min(max(math.log10(rho), lo), hi)))
    parts.append(
        f'<line id="rho-marker" x1="{marker_x:.1f}" y1="{_PD_Y1}" x2="{marker_x:.1f}" '
        f'y2="{_PD_Y0}" stroke="{TARGET_COLOUR}" stroke-width="2"/>'
    )
    parts.append("</svg>")
    return "".join(parts)


def live_marker_svg(curve: Curve, rho: float, live_xi: float) -> str:
    """The live swarm's dot on the phase diagram: an SVG of the diagram's size to lay on it.

    Empty while Xi is undefined (before the first step).
    """
    if not math.isfinite(live_xi):
        return ""
    lo, hi = _diagram_axes(curve)
    x = float(_diagram_x(min(max(math.log10(rho), lo), hi), lo, hi))
    return (
        f'<svg class="plot" viewBox="0 0 {_PD_W} {_PD_H}" width="100%" '
        f'style="max-width:{_PD_W}px" xmlns="http://www.w3.org/2000/svg">'
        f'<circle id="live-marker" cx="{x:.1f}" cy="{float(_diagram_y(live_xi)):.1f}" r="5" '
        f'fill="{TARGET_COLOUR}" stroke="#000"/></svg>'
    )


def metrics_html(model: SwarmModel, curve_phase: str | None) -> str:
    """The current numbers: step, rho, Xi, Theta, rho_L, Delta rho and the phases."""
    xi = model.xi
    n = model.params.N  # the swarm as it is now
    left = f" (N = {n} left)" if n < model.run_params.N else ""  # after a failure
    rows = [
        ("step", f'<span id="step-count">{model.steps}</span>'),
        ("rho = N / L^2", f'<span id="rho-now">{model.rho:.4g}</span>{left}'),
        ("Xi (tracking performance)", fmt(xi)),
        ("Theta (exploration ratio)", fmt(model.theta)),
        ("rho_L (local density)", fmt(model.rho_local)),
        ("Delta rho = rho_L - rho", fmt(model.delta_rho)),
        ("phase of these settings (curve)", f'<b id="phase">{curve_phase or "..."}</b>'),
        ("phase of the live Xi so far", phase_of_xi(xi) if math.isfinite(xi) else "-"),
    ]
    if model.params.rules.adapts_k:  # each tracker's own k: show where they went
        ks = model.swarm.k
        rows.append(("k, mean (min..max)", f"{ks.mean():.1f} ({ks.min()}..{ks.max()})"))
        rows.append(("each tracker's k", k_histogram_svg(ks, n - 1)))
    cells = "".join(
        f'<tr><td style="padding:1px 10px 1px 0;color:#555">{a}</td><td>{b}</td></tr>'
        for a, b in rows
    )
    return f'<table id="metrics" style="font-size:14px">{cells}</table>'


def k_histogram_svg(ks: np.ndarray, k_most: int, bins: int = 20) -> str:
    """How many trackers listen to how many neighbours: bars over k = 1 .. k_most.

    Under ``adaptive_k`` each tracker has its own k; this shows where they went (explorers
    high, trackers at most the starting k).
    """
    edges = np.linspace(0.5, k_most + 0.5, min(bins, k_most) + 1)
    counts, _ = np.histogram(ks, bins=edges)
    width, height = 180, 36
    bar = width / len(counts)
    top = max(int(counts.max()), 1)
    rects = "".join(
        f'<rect x="{i * bar:.1f}" y="{height - height * c / top:.1f}" width="{bar - 1:.1f}" '
        f'height="{height * c / top:.1f}" fill="{EXPLORE_COLOUR}"/>'
        for i, c in enumerate(counts.tolist())
        if c
    )
    return (
        f'<svg class="k-histogram" data-trackers="{len(ks)}" width="{width}" '
        f'height="{height + 12}" xmlns="http://www.w3.org/2000/svg">{rects}'
        f'<text x="0" y="{height + 11}" font-size="10">1</text>'
        f'<text x="{width}" y="{height + 11}" font-size="10" text-anchor="end">{k_most}</text>'
        "</svg>"
    )
