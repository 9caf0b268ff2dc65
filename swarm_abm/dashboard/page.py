"""The page: the settings (a column, or behind a button on a phone), the live view, the curve.

Every model lives inside a component ([`Page`][]), so each browser session (tab) gets its
own; nothing model-like is built at module level. The only module-level state is the cache
of phase-diagram curves ([`curves`][swarm_abm.dashboard.curves]), which are plain data and
the same for everyone. Inputs are bounded
([`settings.INPUTS`][swarm_abm.dashboard.settings.INPUTS]); a value that would make the
settings invalid is refused with a message beside its field, and the model plays on. The page
has no code console.
"""

from __future__ import annotations

import functools
import os
import threading
from collections.abc import Callable
from typing import Any

import ipyvue
import reacton.ipyvuetify as rv
import solara
import traitlets

from swarm_abm import Params
from swarm_abm.params import PARAMETERS, STRATEGY

from . import warming
from .curves import PAGE_CURVE_DENSITIES, curve_key, density_curve, page_curve_steps
from .player import LiveWidget
from .settings import (
    DEFAULT_STEPS_PER_FRAME,
    DEFAULTS,
    INPUT,
    INPUTS,
    STEPS_PER_FRAME,
    TEACHING_PRESETS,
    Input,
    build,
    changed,
    clamp_k,
    slider_position,
    slider_value,
    typed,
)

TITLE = "swarm_abm: search and track"
CURVE_NICE = 10
"""How much lower than the play the curve's thread runs (a Unix nice value)."""


def background() -> None:
    """Lower this thread's priority (Linux: a nice value per thread), for a curve's runs.

    A curve is background work: with a core of two busy computing it, the tabs playing
    (this server's other threads and the browsers) must still come first.
    """
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), CURVE_NICE)
    except (AttributeError, OSError):  # not Linux, or not allowed: the curve still runs
        pass


def _shown(value: Any) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


class FieldWidget(ipyvue.VueTemplate):
    """A field to type a value in, whose text is the browser's until it is committed.

    The server sends the model's value (``value``, as the field shows it) and hears the text
    only when Enter, or leaving the field, commits it: the text comes in that message, to
    ``on_commit``. A field whose text the server held (a ``v_model``) lost what was typed:
    reacton sets every property of every widget at each render of the page, which a curve
    computing renders at each density, and a key's update could reach the server after the
    Enter that followed it.
    """

    template = traitlets.Unicode(
        """
<template>
  <v-text-field :label="label" v-model="text" :error="error" :disabled="disabled"
    hide-details :style="field_style" @keyup.enter="commit(text)" @blur="commit(text)">
  </v-text-field>
</template>
<script>
module.exports = {
  data() { return { text: "" }; },
  created() { this.text = this.value; },
  watch: { value(shown) { this.text = shown; } },
};
</script>
"""
    ).tag(sync=True)
    label = traitlets.Unicode("").tag(sync=True)
    value = traitlets.Unicode("").tag(sync=True)
    error = traitlets.Bool(False).tag(sync=True)
    disabled = traitlets.Bool(False).tag(sync=True)
    field_style = traitlets.Unicode("").tag(sync=True)
    on_commit = traitlets.Any(None)  # not synced; a trait, so the page sets it as a property

    def vue_commit(self, text: str) -> None:
        """Called by the browser with the text committed."""
        if self.on_commit is not None:
            self.on_commit(text)


def typed_field(
    spec: Input, value: Any, on_text: Callable[[str], None], error: str | None, **props: Any
):
    """The input's field (labelled ``spec.label``), showing ``value``.

    ``on_text`` hears a committed text; with an ``error`` (why the last was refused) the
    field is red.
    """
    FieldWidget.element(
        label=spec.label, value=str(value), on_commit=on_text, error=error is not None, **props
    )


def error_line(message: str | None) -> None:
    """Why the value typed in the field above was refused (class ``input-error``)."""
    if message:
        rv.Html(
            tag="div", class_="input-error error--text", style_="font-size:12px", children=[message]
        )


@solara.component
def NumberInput(
    spec: Input,
    value: Any,
    draft: Any,
    on_draft: Callable[[Any], None],
    on_value: Callable[[Any], None],
    on_text: Callable[[str], None],
    error: str | None,
    high: float | None = None,
    disabled: bool = False,
    note: str = "",
):
    """A slider (element id ``slider-NAME``) showing its value, and a field to type one.

    Moving the slider shows the value at once (``on_draft``); the model is built again
    only when it is let go (``on_value``) or a typed value is committed (``on_text``), not at
    every pixel or key. ``error`` is why the value typed was refused, shown under them.
    """
    high = spec.high if high is None else high
    shown = value if draft is None else draft
    integer = isinstance(spec.default, int)

    def commit(position: float) -> None:
        on_draft(None)
        new = slider_value(spec, position)
        on_value(round(new) if integer else float(new))

    scale = ", log scale" if spec.scale == "log" else ""
    with rv.Html(
        tag="div", attributes={"id": f"slider-{spec.name}"}, class_="number-input swarm-input"
    ):
        rv.Html(
            tag="div",
            children=[f"{spec.label} = ", rv.Html(tag="b", children=[_shown(shown)])],
            class_="number-caption",
            style_="font-size:14px;margin-top:6px",
        )
        with solara.Row(style={"align-items": "center"}):
            with solara.Column(style={"flex": "1 1 auto", "padding": "0"}):
                slider = rv.Slider(
                    v_model=slider_position(spec, shown),
                    on_v_model=lambda position: on_draft(slider_value(spec, position)),
                    min=slider_position(spec, spec.low),
                    max=slider_position(spec, max(high, spec.low)),
                    step=spec.step,
                    hide_details=True,
                    dense=True,
                    disabled=disabled,
                )
            typed_field(
                spec,
                value,
                on_text,
                error,
                disabled=disabled,
                field_style="max-width:90px;min-width:70px",
            )
        error_line(error)
        solara.Text(
            f"{_shown(spec.low)}..{_shown(high)}{scale}{note}",
            style={"font-size": "11px", "color": "#777"},
        )

    def listen():
        widget = solara.get_widget(slider)

        def on_change(_widget, _event, position):
            commit(position)

        widget.on_event("change", on_change)
        return lambda: widget.on_event("change", on_change, remove=True)

    solara.use_effect(listen)  # after every render: the handler sees this render's value


@solara.component
def Controls(settings: dict[str, Any], on_settings: Callable[[Callable], None]):
    """The model's inputs, one per row of [`INPUTS`][]; k is kept within 1..N-1.

    ``settings`` are always valid (those of the model): a value that would make them invalid
    is not applied ([`changed`][swarm_abm.dashboard.settings.changed]), and its message shows
    beside its field until that input is changed.
    """
    drafts, set_drafts = solara.use_state({})
    errors, set_errors = solara.use_state({})  # input name: why its typed value was refused

    def change(name: str, value: Any) -> None:
        """Apply one input's new value, or refuse it with its message."""
        refused, moved = [], set()

        # From the settings as they are when the change lands, not as this render saw them:
        # two inputs changed in quick succession (N, then L) must not undo each other. (A
        # state updater runs at once: ``refused`` and ``moved`` are known on return.)
        def updated(old: dict[str, Any]) -> dict[str, Any]:
            try:
                new = changed(old, name, value)
            except ValueError as error:
                refused.append(str(error))
                return old
            moved.update(n for n in new if new[n] != old[n])
            return new

        on_settings(updated)
        # the field of an input that changed shows its new value: its old message goes
        mine = {name: refused[0]} if refused else {}
        set_errors(lambda old: {n: m for n, m in old.items() if n not in moved | {name}} | mine)

    def commit(name: str, text: str) -> None:
        try:
            value = typed(INPUT[name], text)
        except ValueError as error:
            message = str(error)
            set_errors(lambda old: {**old, name: message})
            return
        change(name, value)

    def current(name: str) -> Any:
        draft = drafts.get(name)
        return settings[name] if draft is None else draft

    k_high = clamp_k(INPUT["k"].high, current("N"))  # N - 1, as the N slider moves
    for spec in INPUTS:
        name = spec.name
        if spec.choices is not None:
            solara.ToggleButtonsSingle(
                value=settings[name],
                values=list(spec.choices),
                on_value=functools.partial(change, name),
            )
        elif spec.scale is None:
            with rv.Html(tag="div", class_="swarm-input", style_="margin-top:8px"):
                typed_field(spec, settings[name], functools.partial(commit, name), errors.get(name))
                error_line(errors.get(name))
        else:
            note = ""
            if name == "L":
                note = f"; rho = N / L^2 = {current('N') / current('L') ** 2:.4g}"
            if name == "v_target":
                note = f" (trackers: {Params.v_max:g})"
            NumberInput(
                spec,
                settings[name],
                drafts.get(name),
                functools.partial(lambda n, v: set_drafts(lambda d: {**d, n: v}), name),
                functools.partial(change, name),
                functools.partial(commit, name),
                errors.get(name),
                high=k_high if name == "k" else None,
                disabled=not _read_by(name, settings["strategy"]),
                note=note,
            )


def _read_by(name: str, strategy: str) -> bool:
    """Whether the strategy reads this parameter (a control it ignores is greyed out)."""
    return strategy not in STRATEGY or strategy in PARAMETERS[name].strategies


@solara.component
def Live(model, seed: int, selected: int | None, on_reset: Callable[[], None], ready: bool = True):
    """The running model: its buttons, the live view and the curve of its settings.

    Until ``ready`` (the compiled code warmed), Play, Step, "Lose half" and "Widen" are
    disabled.
    """
    playing, set_playing = solara.use_state(False)
    widget = solara.use_ref(None)  # the LiveWidget: Step runs a frame in it, not a render
    steps_per_frame, set_steps_per_frame = solara.use_state(DEFAULT_STEPS_PER_FRAME)
    key = curve_key(model.run_params)  # the settings' curve, also after a loss
    progress, set_progress = solara.use_state((key, 0, PAGE_CURVE_DENSITIES))

    def compute(cancel):
        background()
        return density_curve(key, cancel, lambda done, total: set_progress((key, done, total)))

    result = solara.use_thread(compute, dependencies=[key], intrusive_cancel=False)
    finished = result.state == solara.ResultState.FINISHED
    done, total = progress[1:] if progress[0] == key else (0, PAGE_CURVE_DENSITIES)
    with solara.Row(style={"align-items": "center", "flex-wrap": "wrap"}):
        solara.Button(
            "Pause" if playing else "Play",
            icon_name="mdi-pause" if playing else "mdi-play",
            on_click=lambda: set_playing(not playing),
            color="primary",
            classes=["play-button"],
            disabled=not ready,
        )
        solara.Button(
            "Step",
            icon_name="mdi-skip-next",
            on_click=lambda: widget.current.advance(),
            disabled=playing or not ready,
        )
        solara.Button("Reset", icon_name="mdi-restore", on_click=on_reset)
        solara.Button(
            "Lose half the swarm",
            icon_name="mdi-account-multiple-minus",
            on_click=lambda: widget.current.lose_half(),
            classes=["lose-half"],
            disabled=not ready,
        )
        solara.Button(
            "Widen the arena",
            icon_name="mdi-arrow-expand-all",
            on_click=lambda: widget.current.widen_arena(),
            classes=["widen-arena"],
            disabled=not ready,
        )
        solara.Select(
            "steps per frame",
            value=steps_per_frame,
            values=list(STEPS_PER_FRAME),
            on_value=set_steps_per_frame,
            style={"max-width": "140px"},
        )
        solara.Text(f"seed {seed}", style={"color": "#555"})
        if ready:  # what the browser tests wait for
            rv.Html(tag="span", attributes={"id": "model-ready"}, style_="display:none")
    if result.state == solara.ResultState.ERROR:
        solara.Error(f"Could not compute the phase diagram: {result.error}")
    live = LiveWidget.element(
        model=model,
        seed=seed,
        playing=playing,
        on_playing=set_playing,
        steps_per_frame=steps_per_frame,
        selected=selected,
        curve=result.value if finished else None,
        curve_status=(
            f"Computing Xi(rho) for N={key.N}, k={key.k} "
            f"({page_curve_steps(key.N):,} steps a density)"
        ),
        curve_done=done,
        curve_total=total,
    )

    p = model.run_params
    Downloads(widget, f"swarm_abm_N{p.N}_L{p.L:g}_k{p.k}_seed{seed}", finished)

    def remember():
        widget.current = solara.get_widget(live)

    solara.use_effect(remember, [])


def _later(widget: solara.Ref, method: str) -> Callable[[], str]:
    """A download's data, made when it is clicked: what the live widget's ``method`` gives."""
    return lambda: getattr(widget.current, method)()


@solara.component
def Downloads(widget, stem: str, diagram: bool):
    """The run's table (CSV) and panels (SVG), made from the live widget when clicked.

    Files ``STEM.csv``, ``STEM_phase_diagram.svg`` (once ``diagram``: its curve is drawn)
    and ``STEM_landscape.svg``.
    """
    # One callable each for the component's life: a FileDownload whose data changes starts
    # again, dropping a download under way, and the page renders at each density of a curve.
    data = solara.use_memo(
        lambda: {m: _later(widget, m) for m in ("run_csv", "diagram_svg", "landscape_svg")}, []
    )
    files = [
        ("run_csv", ".csv", "Data (CSV)", "text/csv"),
        ("diagram_svg", "_phase_diagram.svg", "Phase diagram (SVG)", "image/svg+xml"),
        ("landscape_svg", "_landscape.svg", "Landscape (SVG)", "image/svg+xml"),
    ]
    with solara.Row(style={"align-items": "center", "flex-wrap": "wrap"}, classes=["downloads"]):
        solara.Text("Download:", style={"color": "#555"})
        for method, suffix, label, mime_type in files:
            if method != "diagram_svg" or diagram:
                solara.FileDownload(
                    data[method], filename=stem + suffix, label=label, mime_type=mime_type
                ).key(method)  # each keeps its own state as the diagram's comes and goes


def use_warmed() -> bool:
    """Whether the server's compiled code is warm; the component renders again once it is."""
    warm = warming.WARMING.start()

    def wait() -> bool:
        return warm.wait()  # blocks in C: nothing to cancel intrusively

    solara.use_thread(wait, dependencies=[warm], intrusive_cancel=False)
    return warm.ready


NARROW_PX = 760
"""Below this width (a phone; a tablet held upright is wider) the page is one column: the
swarm first, the settings behind a button at its top."""

SHEET_VH = 27
"""On a narrow screen the settings open as a sheet over the bottom of the screen, this tall
(in % of its height) and scrolled on their own, and the line about the model above the
swarm is hidden: the arena stays in view above the sheet (390 x 844, a phone held upright),
so a slider's effect is seen as it is moved."""

_CSS = f"""
.swarm-page {{ display: flex; gap: 20px; align-items: flex-start; padding: 8px 12px; }}
.swarm-settings {{ flex: 0 0 300px; max-width: 300px; }}
.swarm-settings .v-btn-toggle {{ flex-wrap: wrap; }}
.swarm-main {{ flex: 1 1 auto; min-width: 0; display: flex; flex-direction: column; gap: 8px; }}
.settings-toggle {{ display: none !important; }}
@media (max-width: {NARROW_PX - 1}px) {{
  .swarm-page {{ flex-direction: column; gap: 8px; padding: 4px 8px; }}
  .swarm-settings {{ display: none; flex: 0 0 auto; max-width: none; width: 100%; }}
  .swarm-settings.open {{
    display: block; position: fixed; left: 0; right: 0; bottom: 0; z-index: 5;
    max-height: {SHEET_VH}vh; overflow-y: auto; box-sizing: border-box; padding: 0 12px 12px;
    background: #fff; box-shadow: 0 -2px 10px rgba(0, 0, 0, 0.3);
  }}
  .swarm-page.settings-open {{ padding-bottom: {SHEET_VH}vh; }}
  .swarm-page.settings-open .swarm-intro {{ display: none; }}
  .swarm-main {{ width: 100%; }}
  .settings-toggle {{ display: inline-flex !important; }}
}}
"""
"""The page's layout: a column of settings beside the panels, or on a narrow screen the
panels alone, with the settings a tap away (the Settings button) in a sheet over the bottom
of the screen."""


@solara.component
def Settings(
    settings: dict[str, Any],
    on_settings: Callable[[Callable], None],
    n: int,
    show_links: bool,
    on_show_links: Callable[[bool], None],
    selected: int,
    on_selected: Callable[[int], None],
    on_teach: Callable[[str], None],
):
    """The settings column: the model's inputs, the links of one tracker, the class presets."""
    solara.HTML(tag="h3", unsafe_innerHTML="Model")
    Controls(settings, on_settings)
    solara.Checkbox(
        label="show k-nearest links of one tracker", value=show_links, on_value=on_show_links
    )
    if show_links:
        solara.SliderInt(
            "tracker", value=min(selected, n - 1), min=0, max=n - 1, on_value=on_selected
        )
    solara.HTML(tag="h3", unsafe_innerHTML="For a class", style={"margin-top": "12px"})
    with solara.Row(style={"flex-wrap": "wrap"}):
        for name in TEACHING_PRESETS:
            solara.Button(name, on_click=functools.partial(on_teach, name), small=True)
    solara.Text("docs/teaching.md says what to look at in each.")


def panel(name: str) -> rv.Html:
    """A panel of the page's main column (element id ``panel-NAME``), in the order made.

    ``with panel("live"): ...`` puts what is drawn inside it into that panel. A view drawn
    when the settings change (not at each frame) is one more such block in [`Page`][]. A
    view that follows the running model frame by frame is drawn by the one widget that steps
    it, [`LiveWidget`][swarm_abm.dashboard.player.LiveWidget], in three places of
    ``player.py``: its part of the Vue template (``_TEMPLATE``), a synced traitlet for each
    piece of SVG or text it sends, and a ``draw_...`` method that the frame calls (the
    landscape panel: ``landscape``, ``landscape_marker``, ``landscape_caption`` and
    ``draw_landscape``).
    """
    return rv.Html(tag="section", attributes={"id": f"panel-{name}"}, class_="swarm-panel")


@solara.component
def Page():
    """The dashboard: one model per browser session."""
    settings, set_settings = solara.use_state(DEFAULTS)
    resets, set_resets = solara.use_state(0)
    show_links, set_show_links = solara.use_state(False)
    selected, set_selected = solara.use_state(0)
    settings_open, set_settings_open = solara.use_state(False)  # on a narrow screen

    built = solara.use_memo(lambda: build(settings), [tuple(settings.items()), resets])

    def teach(name: str) -> None:
        set_settings(TEACHING_PRESETS[name])
        set_resets(lambda r: r + 1)

    solara.Title(TITLE)
    solara.Style(_CSS)
    ready = use_warmed()
    with rv.Html(tag="div", class_="swarm-page" + (" settings-open" if settings_open else "")):
        with rv.Html(
            tag="aside",
            attributes={"id": "settings"},
            class_="swarm-settings" + (" open" if settings_open else ""),
        ):
            Settings(
                settings,
                set_settings,
                built.model.run_params.N,
                show_links,
                set_show_links,
                selected,
                set_selected,
                teach,
            )
        with rv.Html(tag="main", class_="swarm-main"):
            with solara.Row(style={"align-items": "center", "flex-wrap": "wrap"}):
                solara.Button(
                    "Hide settings" if settings_open else "Settings",
                    icon_name="mdi-close" if settings_open else "mdi-tune",
                    on_click=lambda: set_settings_open(not settings_open),
                    classes=["settings-toggle"],
                    outlined=True,
                )
                solara.Text(
                    "N trackers (slower than the target) search an L x L arena and track the "
                    "target together, each talking to its k nearest neighbours.",
                    classes=["swarm-intro"],
                )
            if not ready:
                rv.Html(
                    tag="div",
                    class_="model-compiling",
                    style_="display:flex;align-items:center;gap:8px;margin:8px 0;font-weight:bold",
                    children=[
                        rv.ProgressCircular(indeterminate=True, size=20, width=3, color="primary"),
                        rv.Html(tag="span", children=[warming.MESSAGE]),
                    ],
                )
            with panel("live"):
                Live(
                    built.model,
                    built.seed,
                    min(selected, built.model.run_params.N - 1) if show_links else None,
                    lambda: set_resets(lambda r: r + 1),
                    ready,
                )
