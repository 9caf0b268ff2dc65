"""The metrics of paper Sect. 3.4, each against a computation of its own.

The running sums (:func:`swarm_abm.metrics.record_step`) and what is made of them
(:func:`~swarm_abm.metrics.running`, :func:`~swarm_abm.metrics.summary`,
:func:`~swarm_abm.metrics.around_failure`) on hand-made numbers, and rho_L of a whole run
recomputed from its trajectory.
"""

import math

import numpy as np
import pytest

from swarm_abm import Params, trajectory
from swarm_abm import metrics as m


def recorded(steps):
    """The totals and last values after recording ``steps`` of (covered, exploring, densities)."""
    totals, last = np.zeros(5), np.zeros(3)
    for covered, exploring, density in steps:
        m.record_step(totals, last, covered, exploring, np.asarray(density, dtype=float))
    return totals, last


def test_record_step_sums_each_metric_and_leaves_out_undefined_densities():
    totals, last = recorded([(1, 0.25, [1.0, 3.0, -1.0]), (0, 0.5, [2.0, 4.0, 6.0])])
    assert totals.tolist() == [2.0, 1.0, 0.75, 16.0, 5.0]
    assert last.tolist() == [0.0, 0.5, 4.0]  # the last step's mean of 2, 4, 6


def test_the_last_local_density_is_the_mean_over_the_trackers_that_have_one():
    _, last = recorded([(1, 0.0, [1.0, -1.0, 5.0, -1.0])])
    assert last[m.LAST_LOCAL_DENSITY] == 3.0
    _, none = recorded([(1, 0.0, [-1.0, -1.0])])
    assert math.isnan(none[m.LAST_LOCAL_DENSITY])


def test_running_divides_rho_local_by_its_count_and_xi_theta_by_the_steps():
    totals, _ = recorded([(1, 0.25, [1.0, 3.0, -1.0]), (0, 0.5, [2.0, 4.0, 6.0])])
    values = m.running(totals, rho=0.5)
    assert values == {"xi": 0.5, "theta": 0.375, "rho_local": 3.2, "delta_rho": 2.7}


def test_running_is_nan_before_the_first_step_and_summary_types_its_values():
    assert all(math.isnan(v) for v in m.running(np.zeros(5), rho=0.1).values())
    totals, _ = recorded([(1, 0.0, [2.0])] * 3)
    s = m.summary(totals, rho=0.25)
    assert s == {
        "xi": 1.0,
        "theta": 0.0,
        "rho": 0.25,
        "rho_local": 2.0,
        "delta_rho": 1.75,
        "steps": 3,
    }
    assert isinstance(s["steps"], int) and isinstance(s["xi"], float)
    assert list(s) == list(m.SUMMARY)


def test_around_failure_splits_the_sums_at_the_failure():
    at_failure, _ = recorded([(1, 0.0, [1.0])] * 2)
    totals, _ = recorded([(1, 0.0, [1.0])] * 2 + [(0, 1.0, [1.0])] * 6)
    split = m.around_failure(totals, at_failure, rho=0.2, rho_after=0.1)
    assert split == {
        "xi_before": 1.0,
        "theta_before": 0.0,
        "xi_after": 0.0,
        "theta_after": 1.0,
        "rho_after": 0.1,
    }
    before = m.around_failure(at_failure, at_failure, rho=0.2, rho_after=0.1)
    assert math.isnan(before["xi_after"]) and before["xi_before"] == 1.0


def test_coverage_counts_a_tracker_exactly_at_r_detect():
    x = np.array([[3.0, 4.0], [10.0, 10.0]])
    assert m.coverage(x, np.array([0.0, 0.0]), 5.0) == 1
    assert m.coverage(x, np.array([0.0, 0.0]), 4.999) == 0


def test_explore_fraction_is_the_share_not_tracking():
    assert m.explore_fraction(np.array([True, False, False, False])) == 0.75
    assert m.explore_fraction(np.array([True, True])) == 0.0


@pytest.mark.parametrize("n_local", [1, 3, 6])
def test_local_density_is_n_local_plus_one_over_pi_lbar_squared(n_local):
    d2 = np.array([1.0, 4.0, 9.0, 16.0, 25.0, 36.0, 49.0])
    lbar = np.mean(np.sqrt(d2[:n_local]))
    assert m.local_density(d2, n_local) == pytest.approx((n_local + 1) / (math.pi * lbar**2))


def local_densities(x, n_local):
    """Every tracker's local density from positions alone (brute force, numpy), NaN if undefined."""
    d = np.linalg.norm(x[:, None, :] - x[None, :, :], axis=2)
    np.fill_diagonal(d, np.inf)
    lbar = np.sort(d, axis=1)[:, :n_local].mean(axis=1)
    with np.errstate(divide="ignore"):
        return np.where(lbar > 0, (n_local + 1) / (math.pi * lbar**2), np.nan)


@pytest.mark.parametrize("n_local", [6, 3])
def test_rho_local_is_the_mean_local_density_over_trackers_and_steps(engine, n_local):
    p = Params(N=15, L=14.0, k=4, n_local=n_local)
    tr = trajectory(p, steps=200, seed=5, engine=engine)
    # Step t measures the local density on the positions step t - 1 left.
    each = np.concatenate([local_densities(x, n_local) for x in tr["tracker_positions"][:-1]])
    assert tr["summary"]["rho_local"] == pytest.approx(np.nanmean(each), rel=1e-12)
    assert tr["summary"]["rho_local"] > p.N / p.L**2  # clustered: above the global density
