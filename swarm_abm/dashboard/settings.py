"""The dashboard's inputs: one table, and the model it builds from their values.

[`INPUTS`][] is the one table of the page's inputs. The controls are drawn from it, the
defaults come from it, and it bounds what a shared server accepts. What makes a valid
model stays where it lives, in [`swarm_abm.Params`][]: the table only adds what a page
needs on top (a label, where a slider starts and ends, how it is scaled).
"""

from __future__ import annotations

import dataclasses
import math
import secrets
from typing import Any

from swarm_abm import Params, SwarmModel
from swarm_abm.params import PARAMETERS, PRESET_CHANGES, PRESETS


@dataclasses.dataclass(frozen=True)
class Input:
    """One input of the page.

    Args:
        name: the Params field it sets (or ``preset``, ``seed``).
        label: what the page calls it.
        default: its first value.
        low: where its slider starts (None: no slider).
        high: the largest value the page accepts (a bound of the page, not of the model:
            it keeps one tab from freezing a shared server); its slider ends there.
        scale: ``"linear"`` or ``"log"`` slider, None for none.
        step: the slider's step (of log10 of the value for a log slider).
        choices: the values of a choice (buttons), None for a number or text.
    """

    name: str
    label: str
    default: Any
    low: float | None = None
    high: float | None = None
    scale: str | None = None
    step: float = 1
    choices: tuple[str, ...] | None = None


def param_input(name: str, label: str, **page: Any) -> Input:
    """The input of a Params field: its default, least value and choices are Params' own.

    Args:
        name: the field.
        label: what the page calls it.
        **page: what only the page decides (``high``, ``scale``, ``step``; a ``low`` where
            the model's bound depends on other fields).
    """
    spec = PARAMETERS[name]
    low = spec.low if isinstance(spec.low, int | float) else None
    choices = tuple(spec.choices) if spec.choices is not None else None
    return Input(name, label, spec.default, **{"low": low, "choices": choices, **page})


INPUTS: tuple[Input, ...] = (
    Input("preset", "preset", PRESETS[0], choices=PRESETS),
    # log10 N from 0.3 (N = 2) to 3 (N = 1000) in steps of 0.01, as L: the paper's N = 20..50
    # is 15 % of the track (on a linear one, 3 %), N = 50 past its middle; a step is 2.3 %,
    # rounded to a whole N.
    param_input("N", "N, trackers", high=1000, scale="log", step=0.01),
    # log10 L from 0.3 (L = 2) to 3 (L = 1000) in steps of 0.01: the paper's sweep is
    # 10^0.6 ... 10^2.65, and one step changes L by 2.3 %.
    param_input("L", "L, arena width", low=2.0, high=1000.0, scale="log", step=0.01),
    # k's slider ends at N - 1 (Params' bound): high only caps what can be typed
    param_input("k", "k, neighbours", high=999, scale="linear"),
    param_input("memory", "memory, steps", high=200, scale="linear"),
    param_input("v_target", "target speed", high=0.5, scale="linear", step=0.01),
    param_input("strategy", "strategy"),
    Input("seed", "seed (blank: random)", "1"),
)
"""Every input of the page, in the order the settings column shows them."""

INPUT = {spec.name: spec for spec in INPUTS}
DEFAULTS: dict[str, Any] = {spec.name: spec.default for spec in INPUTS}
"""The controls' first values; the first model is built from exactly these."""

PARAM_INPUTS = tuple(spec.name for spec in INPUTS if spec.name not in ("preset", "seed"))
"""The inputs that are fields of Params."""

N_MAX = INPUT["N"].high

STEPS_PER_FRAME = (1, 2, 5, 10, 20, 50, 100, 200)
DEFAULT_STEPS_PER_FRAME = 10

TEACHING_PRESETS: dict[str, dict[str, Any]] = {
    name: {**DEFAULTS, **own}
    for name, own in {
        "Low density": {"N": 50, "L": 100.0, "strategy": "adaptive"},
        "Transition": {"N": 50, "L": 40.0, "strategy": "adaptive"},
        "High density": {"N": 50, "L": 15.0, "strategy": "adaptive"},
        "Adaptive (L = 20)": {"N": 50, "L": 20.0, "strategy": "adaptive"},
        "Baseline (L = 20)": {"N": 50, "L": 20.0, "strategy": "baseline"},
    }.items()
}
"""The settings each teaching button sets: the defaults (``DEFAULTS``: the ``kfamily``
preset, k = 10, seed 1) with its own N, L and strategy. On them (20,000 steps, one run each
with a sweep's seed, replicate 0 of base seeds 0, 1 and 2, as the dashboard's curves run) Xi
is 0.01 to 0.02 at L = 100, 0.33 to 0.36 at L = 40 and 1.0 at L = 15; at L = 20 the adaptive
strategy tracks all the time (Xi 1.0) and the baseline about a third of it (Xi 0.33 to
0.35)."""


def slider_position(spec: Input, value: float) -> float:
    """Where ``value`` sits on the input's slider (log10 of it on a log slider)."""
    if spec.scale == "log":
        return round(math.log10(max(value, spec.low)), 2)
    return value


def slider_value(spec: Input, position: float) -> float:
    """The value at a slider position: three significant digits on a log slider.

    A whole-number input's value (N) is rounded to a whole number.
    """
    if spec.scale == "log":
        value = float(f"{10**position:.3g}")
        return round(value) if isinstance(spec.default, int) else value
    return position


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


def with_preset(settings: dict[str, Any], name: str) -> dict[str, Any]:
    """The settings with preset ``name`` chosen: the fields any preset sets take its values.

    The inputs then show what the model will run with (a preset is no hidden layer under
    them), and any of them can still be moved after.
    """
    preset = Params.preset(name)
    fields = {field for changes in PRESET_CHANGES.values() for field in changes}
    return {**settings, "preset": name} | {f: getattr(preset, f) for f in fields if f in settings}


def params_of(settings: dict[str, Any]) -> Params:
    """The model parameters the controls describe.

    Only the page's own upper bounds are checked here; everything else is Params' to judge.

    Raises:
        ValueError: naming the parameter, the value given and what is allowed.
    """
    for name in PARAM_INPUTS:
        value, high = settings[name], INPUT[name].high
        if isinstance(value, int | float) and not isinstance(value, bool) and value > high:
            raise ValueError(f"{name}: got {value:g}, expected at most {high:g} in the dashboard")
    fields = {name: settings[name] for name in PARAM_INPUTS}
    for name, value in fields.items():  # a float field may be typed as a whole number
        if (
            PARAMETERS[name].kind is float
            and isinstance(value, int)
            and not isinstance(value, bool)
        ):
            fields[name] = float(value)
    # The preset gives what no input shows (w, c); the inputs, set by with_preset when the
    # preset was chosen, give the rest.
    return Params.preset(settings["preset"], **fields)


@dataclasses.dataclass
class Built:
    """A model built from the controls, and its seed."""

    model: SwarmModel
    seed: int


def build(settings: dict[str, Any]) -> Built:
    """A new fast-engine model for the controls' values.

    Raises:
        ValueError: as [`params_of`][] and [`parse_seed`][] do; the page builds only settings
            that [`changed`][] accepted.
    """
    params = params_of(settings)
    seed = parse_seed(settings["seed"])
    if seed is None:
        seed = secrets.randbelow(1_000_000)  # short, so that a user can type it back in
    return Built(model=SwarmModel.from_params(params, seed=seed, engine="fast"), seed=seed)


def typed(spec: Input, text: str) -> Any:
    """The value of what was typed in an input's field: a number for a number's field.

    Raises:
        ValueError: naming the input, what was typed and what it must be.
    """
    if isinstance(spec.default, str):
        return text  # the seed's text: parse_seed judges it
    kind, words = (int, "a whole number") if isinstance(spec.default, int) else (float, "a number")
    try:
        return kind(text)
    except ValueError:
        raise ValueError(f"{spec.name}: got {text.strip()!r}, expected {words}") from None


def changed(settings: dict[str, Any], name: str, value: Any) -> dict[str, Any]:
    """The settings with input ``name`` set to ``value``, if they make a valid model.

    Choosing a preset sets the inputs it changes ([`with_preset`][]); a new N (or preset)
    takes k down to N - 1 with it ([`clamp_k`][]); a k typed is taken as it is.

    Raises:
        ValueError: as [`build`][] would for the new settings. Nothing changes then: the
            page keeps its last valid settings, and so its model, and shows the message.
    """
    new = {**settings, name: value}
    if name == "preset":
        new = with_preset(new, value)
    if name != "k":
        new["k"] = clamp_k(new["k"], new["N"])
    params_of(new)
    parse_seed(new["seed"])
    return new


def clamp_k(k: int, n: int) -> int:
    """The k to use: within 1..N-1 (N taken within the page's bounds, whatever was typed)."""
    n = min(max(n, INPUT["N"].low), N_MAX)
    return min(max(int(k), 1), int(n) - 1)
