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
from swarm_abm.landscape import shipped_law
from swarm_abm.phases import (
    PHASES,
    XI_HIGH,
    XI_LOW,
    argmax_k,
    cell_edges,
    phase_boundaries,
    phase_of_xi,
)

from .curves import Curve, landscape_sizes, shipped_landscape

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
    if model.params.L > model.run_params.L:  # after a widening
        left += f' (L = <span id="width-now">{model.params.L:.4g}</span> now)'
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


_LS_W, _LS_H = 420, 250  # the landscape's size in pixels
_LS_X0, _LS_X1, _LS_Y0, _LS_Y1 = 48, _LS_W - 60, _LS_H - 30, 24


def _viridis(value: float) -> str:
    """A colour of viridis for 0..1 (five stops, linear between them)."""
    stops = ((68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37))
    x = min(max(float(value), 0.0), 1.0) * (len(stops) - 1)
    i = min(int(x), len(stops) - 2)
    f = x - i
    rgb = (round(a + (b - a) * f) for a, b in zip(stops[i], stops[i + 1], strict=True))
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def landscape_axes(n: int) -> tuple[float, float]:
    """The log10 rho range of N = n's panel: its shipped map's, else the law's fitted rho N."""
    points = shipped_landscape(n)
    if points is not None:
        log_rho = np.log10(points["rho"].to_numpy(dtype=float))
        return float(log_rho.min()), float(log_rho.max())
    fit, _ = shipped_law()
    return math.log10(fit.rho_n[0] / n), math.log10(fit.rho_n[1] / n)


def _landscape_xy(n: int, log_rho, k):
    lo, hi = landscape_axes(n)
    pad = (hi - lo) / 60
    x = _LS_X0 + (_LS_X1 - _LS_X0) * (np.asarray(log_rho, dtype=float) - lo + pad) / (
        hi - lo + 2 * pad
    )
    y = _LS_Y0 + (_LS_Y1 - _LS_Y0) * (np.asarray(k, dtype=float) - 0.5) / (n - 1)
    return x, y


def log_ticks(lo: float, hi: float) -> list[float]:
    """Readable ticks of a log axis from 10^lo to 10^hi: 1, 2, 5 x 10^e (fewer if it is wide).

    At least two ticks for any range wider than a factor 2.5 (a map spanning 0.007 .. 0.075
    gets 0.01, 0.02, 0.05, not one tick "1e-2").
    """
    decades = hi - lo
    subs = (1, 2, 5) if decades <= 1.5 else (1, 3) if decades <= 3 else (1,)
    ticks = [
        m * 10.0**e
        for e in range(math.floor(lo) - 1, math.ceil(hi) + 1)
        for m in subs
        if lo - 1e-9 <= math.log10(m * 10.0**e) <= hi + 1e-9
    ]
    return ticks


def _k_ticks(n: int) -> list[int]:
    """The k axis's ticks: 1, N - 1 and round numbers between (about five in all)."""
    step = next(s for s in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000) if (n - 1) / s <= 5)
    return sorted({1, n - 1, *range(step, n - 1, step)} - {n - 2} if n > 3 else {1, n - 1})


def _landscape_frame(n: int, parts: list[str]) -> None:
    """The panel's axes: rho ticks, k ticks, their names."""
    lo, hi = landscape_axes(n)
    for value in log_ticks(lo, hi):
        x, _ = _landscape_xy(n, [math.log10(value)], [1])
        parts.append(_tick(f"{value:g}", float(x[0]), _LS_H - 16, "middle"))
    for k in _k_ticks(n):
        _, y = _landscape_xy(n, [0], [k])
        parts.append(_tick(str(k), _LS_X0 - 4, float(y[0]) + 3, "end"))
    parts.append(_tick("rho", (_LS_X0 + _LS_X1) / 2, _LS_H - 3, "middle"))
    parts.append(_tick("k", 12, (_LS_Y0 + _LS_Y1) / 2, "middle"))


@functools.lru_cache(maxsize=16)
def landscape_svg(n: int) -> str:
    """The k-rho map of N = n: the shipped map where there is one, else the law's ridge.

    Element id ``landscape``. A shipped map: Xi over (log rho, k) as cells (between the k of
    the map, a cell takes the Xi of the k nearest below it) and its ridge k*(rho), the white
    line. Any other N (at least 2): the ridge the law predicts ([`swarm_abm.landscape`][]'s
    shipped law) over the rho N it was fitted on, with its 95 % band, labelled as predicted
    (class ``predicted``). The same for every frame (the live point is
    [`landscape_marker_svg`][]).
    """
    points = shipped_landscape(n)
    if points is None:
        return _predicted_landscape_svg(n)
    parts = [
        f'<svg id="landscape" class="plot" data-n="{n}" viewBox="0 0 {_LS_W} {_LS_H}" '
        f'width="100%" style="max-width:{_LS_W}px" xmlns="http://www.w3.org/2000/svg" '
        'font-family="sans-serif">',
        f'<text x="{_LS_X0}" y="14" font-size="12" font-weight="bold">'
        f"The k-rho landscape, N = {n}: Xi over rho and k</text>",
    ]
    by_rho = list(points.groupby("rho", sort=True))
    log_rho = np.log10([rho for rho, _ in by_rho])
    edges = cell_edges(log_rho)
    ridge_x, ridge_y = [], []
    for i, (_, column) in enumerate(by_rho):
        ks = column["k"].to_numpy()
        xi = column["xi"].to_numpy()
        (xa, xb), _ = _landscape_xy(n, edges[i : i + 2], [1, 1])
        for j, k in enumerate(ks):
            top = ks[j + 1] if j + 1 < len(ks) else n
            _, (ya, yb) = _landscape_xy(n, [0, 0], [k, top])
            parts.append(
                f'<rect class="cell" x="{xa:.1f}" y="{yb:.1f}" width="{xb - xa + 0.3:.1f}" '
                f'height="{ya - yb + 0.3:.1f}" fill="{_viridis(xi[j])}"/>'
            )
        best = int(argmax_k(xi))
        x, y = _landscape_xy(n, [log_rho[i]], [ks[best]])
        ridge_x.append(float(x[0]))
        ridge_y.append(float(y[0]))
    parts.append(
        f'<polyline class="ridge" points="{_points(np.array(ridge_x), np.array(ridge_y))}" '
        'fill="none" stroke="#fff" stroke-width="1.5"/>'
    )
    _landscape_frame(n, parts)
    for level in (0.0, 0.5, 1.0):
        y = _LS_Y0 - (_LS_Y0 - _LS_Y1) * level
        parts.append(
            f'<rect x="{_LS_X1 + 14}" y="{y - 8:.1f}" width="12" height="8" '
            f'fill="{_viridis(level)}"/>'
        )
        parts.append(_tick(f"{level:g}", _LS_X1 + 30, y, "start"))
    parts.append(_tick("Xi", _LS_X1 + 20, _LS_Y1 - 6, "middle"))
    parts.append("</svg>")
    return "".join(parts)


PREDICTED_RIDGE = 40
"""Densities the predicted ridge is drawn at."""


def _predicted_landscape_svg(n: int) -> str:
    """N = n without a shipped map: the law's predicted k*(rho) and its 95 % band."""
    if n < 2:
        return (
            '<div id="landscape" class="no-landscape" style="font-size:13px;color:#555">'
            f"No k-rho landscape for N = {n}: a swarm of one has no neighbours.</div>"
        )
    fit, _ = shipped_law()
    lo, hi = landscape_axes(n)
    log_rho = np.linspace(lo, hi, PREDICTED_RIDGE)
    k, low, high = fit.interval(10.0**log_rho, np.full_like(log_rho, n))
    k, low, high = (np.clip(v, 1, n - 1) for v in (k, low, high))
    x, y = _landscape_xy(n, log_rho, k)
    _, y_low = _landscape_xy(n, log_rho, low)
    _, y_high = _landscape_xy(n, log_rho, high)
    band = _points(np.concatenate([x, x[::-1]]), np.concatenate([y_low, y_high[::-1]]))
    sizes = ", ".join(map(str, landscape_sizes())) or "none"
    parts = [
        f'<svg id="landscape" class="plot predicted" data-n="{n}" viewBox="0 0 {_LS_W} '
        f'{_LS_H}" width="100%" style="max-width:{_LS_W}px" xmlns="http://www.w3.org/2000/svg" '
        'font-family="sans-serif">',
        f'<text x="{_LS_X0}" y="14" font-size="12" font-weight="bold">'
        f"N = {n}: the best k PREDICTED by the law (no map run)</text>",
        f'<rect x="{_LS_X0}" y="{_LS_Y1}" width="{_LS_X1 - _LS_X0}" height="{_LS_Y0 - _LS_Y1}" '
        'fill="#f4f4f4"/>',
        f'<polygon class="band" points="{band}" fill="#9ecae1" opacity="0.6"/>',
        f'<polyline class="ridge predicted" points="{_points(x, y)}" fill="none" '
        'stroke="#08519c" stroke-width="1.8" stroke-dasharray="5 3"/>',
        f'<text x="{_LS_X1 - 2}" y="{_LS_Y1 + 12}" font-size="10" text-anchor="end">'
        f"{html.escape(fit.formula())}; band: 95% interval</text>",
        f'<text x="{_LS_X1 - 2}" y="{_LS_Y1 + 24}" font-size="10" text-anchor="end">'
        f"maps run for N = {sizes}</text>",
    ]
    _landscape_frame(n, parts)
    parts.append("</svg>")
    return "".join(parts)


def landscape_marker_svg(n: int, rho: float, k: float) -> str:
    """This swarm's (rho, k) on the landscape panel of N = n (its mean k under adaptive_k).

    Inside the drawn range of rho, a dot; outside it, a dot on the edge with an arrow and its
    rho written beside it (class ``outside``), so it does not pass for a point of the map.
    Empty for N < 2 (no panel).
    """
    if n < 2:
        return ""
    lo, hi = landscape_axes(n)
    log_rho = math.log10(rho)
    side = "left" if log_rho < lo else "right" if log_rho > hi else ""
    x, y = _landscape_xy(n, [min(max(log_rho, lo), hi)], [min(max(k, 1), n - 1)])
    x, y = float(x[0]), float(y[0])
    head = (
        f'<svg class="plot" viewBox="0 0 {_LS_W} {_LS_H}" width="100%" '
        f'style="max-width:{_LS_W}px" xmlns="http://www.w3.org/2000/svg">'
    )
    dot = (
        f'<circle id="landscape-live" cx="{x:.1f}" cy="{y:.1f}" r="5" '
        f'fill="{TARGET_COLOUR}" stroke="#000"{' class="outside"' if side else ""}/>'
    )
    if not side:
        return head + dot + "</svg>"
    sign = -1 if side == "left" else 1
    arrow = _points(
        np.array([x + sign * 8, x + sign * 16, x + sign * 8]), np.array([y - 5, y, y + 5])
    )
    anchor = "start" if side == "left" else "end"
    note = (
        f'<polygon class="outside-arrow" points="{arrow}" fill="{TARGET_COLOUR}"/>'
        f'<text class="outside" x="{x - sign * 8:.1f}" y="{y - 8:.1f}" font-size="10" '
        f'text-anchor="{anchor}" fill="{TARGET_COLOUR}">rho = {rho:.3g}: outside the drawn '
        f"range ({side})</text>"
    )
    return head + dot + note + "</svg>"
