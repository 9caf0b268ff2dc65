"""The compiled algorithms' small pieces, each against plain arithmetic."""

import math

import numpy as np
import pytest

from swarm_abm import Params
from swarm_abm import algorithms as alg


@pytest.mark.parametrize("d", [1, 2, 3, 5, 6, 7, 12])
def test_power_is_q_to_the_d(d):
    for q in (0.5, 1.0, 1.7):
        assert alg.power(q, d) == pytest.approx(q**d, rel=1e-14)


def test_insert_nearest_keeps_the_m_nearest_in_order_ties_to_the_lower_index():
    m = 3
    idx, d2 = np.zeros(m, dtype=np.int64), np.zeros(m)
    count = 0
    for j, dd in [(4, 9.0), (1, 4.0), (7, 4.0), (2, 1.0), (3, 4.0), (0, 16.0)]:
        count = alg.insert_nearest(j, dd, count, m, idx, d2)
    assert count == m
    assert idx.tolist() == [2, 1, 3] and d2.tolist() == [1.0, 4.0, 4.0]


def test_attraction_velocity_without_a_point_is_inertia_alone():
    p = alg.KernelParams.of(Params())
    v = np.array([[1.0, -2.0]])
    x = np.zeros((1, 2))
    rng = np.random.default_rng(0)
    none = np.full((1, 2), np.nan)
    assert alg.attraction_velocity(0, x, v, none, p, rng) == (p.w, -2.0 * p.w)
    point = np.array([[4.0, 0.0]])
    r = np.random.default_rng(0).random()
    vx, vy = alg.attraction_velocity(0, x, v, point, p, rng)
    assert (vx, vy) == pytest.approx((p.w + p.c * r * 4.0, -2.0 * p.w))
    assert math.isfinite(vx)
