"""Invariants of the model over random valid parameters (Hypothesis).

Small swarms and few steps, any strategy and preset, drawn afresh on each run (a failing
example is printed and replayed first the next time): both engines give the same run, Xi and
Theta lie in [0, 1], rho_L is finite and positive wherever a density was defined, trackers
stay inside the walls and move no faster than v_max, and the compiled engine leaves no NaN
or inf in its state. ``np.errstate`` (tests/conftest.py) does not reach numba-compiled code,
so these checks are what guards the fast engine's numerics.
"""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swarm_abm import Params, SwarmModel, trajectory
from swarm_abm.params import PRESETS, strategies


@st.composite
def runs(draw):
    """A valid Params (N <= 12), a number of steps and a seed."""
    n = draw(st.integers(2, 12))
    params = Params.preset(
        draw(st.sampled_from(PRESETS)),
        N=n,
        k=draw(st.integers(1, n - 1)),
        L=draw(st.floats(1.5, 40.0, allow_nan=False)),
        strategy=draw(st.sampled_from(strategies())),
        n_local=draw(st.integers(1, n - 1)),
        d=draw(st.integers(1, 8)),
        memory=draw(st.integers(0, 30)),
    )
    return params, draw(st.integers(1, 60)), draw(st.integers(0, 2**31 - 1))


SETTINGS = settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(runs())
def test_both_engines_give_the_same_run(run):
    params, steps, seed = run
    fast = trajectory(params, steps, seed, engine="fast")
    mesa = trajectory(params, steps, seed, engine="mesa")
    for key in ("tracker_positions", "target_positions", "modes", "repulsion_radius"):
        np.testing.assert_array_equal(fast[key], mesa[key], err_msg=key)
    assert repr(fast["summary"]) == repr(mesa["summary"])  # NaN included


@SETTINGS
@given(runs())
def test_metrics_stay_in_range_and_trackers_inside_the_walls_within_v_max(run):
    params, steps, seed = run
    tr = trajectory(params, steps, seed, engine="fast")
    s = tr["summary"]
    assert 0.0 <= s["xi"] <= 1.0 and 0.0 <= s["theta"] <= 1.0
    assert math.isnan(s["rho_local"]) or (math.isfinite(s["rho_local"]) and s["rho_local"] > 0)
    assert s["rho"] == params.N / params.L**2
    x = tr["tracker_positions"]
    assert np.abs(x[1:]).max() <= params.L / 2 - params.wall_margin
    assert np.abs(tr["target_positions"]).max() <= params.L / 2
    # From step 1 on, a displacement is the speed-limited velocity (or less, at a wall).
    if steps > 1:
        assert np.linalg.norm(np.diff(x[1:], axis=0), axis=2).max() <= params.v_max * (1 + 1e-12)


@SETTINGS
@given(runs())
def test_the_fast_engine_leaves_no_nan_or_inf_in_its_state(run):
    params, steps, seed = run
    model = SwarmModel.from_params(params, seed=seed, engine="fast")
    model.advance(steps)
    s = model.swarm
    for name in ("x", "v", "R", "k_level"):
        assert np.isfinite(getattr(s, name)).all(), name
    assert np.isfinite(model.target_state.position).all()
    # NaN marks "no attraction point" (both coordinates), -1 "no density": nothing else.
    assert (np.isnan(s.attraction).all(axis=1) | np.isfinite(s.attraction).all(axis=1)).all()
    assert (np.isnan(s.attraction[:, 0]) == ~s.tracking).all()
    assert ((s.density == -1.0) | (np.isfinite(s.density) & (s.density > 0))).all()
    assert ((s.k >= 1) & (s.k <= params.N - 1)).all()


def test_errstate_does_not_reach_compiled_code_so_the_checks_above_are_needed():
    from numba import njit

    @njit
    def scale(a, b):
        return a * b - a * b

    # Under the suite's errstate numpy raises on an overflow; compiled code gives NaN silently.
    big = np.float64(1e308)
    with np.testing.assert_raises(FloatingPointError):
        big * np.float64(10.0)
    assert math.isnan(scale(1e308, 10.0))
