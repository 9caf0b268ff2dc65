"""The paper's algorithms, one tracker or the target at a time, compiled by numba.

These functions are the model's behaviour. Both engines call them: the Mesa engine from
the agents' methods, one agent at a time in Python ([`swarm_abm.agents`][]), and the fast
engine from one compiled loop ([`swarm_abm.kernel`][]). So the floating-point operations
and the random draws are the same in both, in the same order, by construction.

State lives in arrays, one row per tracker ([`Swarm`][]), so that the compiled engine can
update it in place and Mesa agents can read it.

Order of the random draws (all from the model's one ``numpy.random.Generator``):

1. at set-up ([`swarm_abm.model.initial_state`][]): tracker positions (N x 2, row by row),
   target position (2), target heading (1), first waypoint (2);
2. in each step: the target's new waypoint (x then y) when it renews it (step 1), then
   one r ~ U(0, 1) for each tracker that has an attraction point, in index order (step 5);
3. at a failure, between two steps ([`swarm_abm.model.SwarmModel.remove_trackers`][]):
   the trackers that fail, ``rng.choice(n, n_failed, replace=False)``. A widening of the
   arena ([`swarm_abm.model.SwarmModel.widen`][]) draws nothing: a waypoint drawn after it
   is drawn over the new arena (``half_width``), the one being headed for is kept.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
from numba import njit

from .metrics import local_density
from .params import COUNT_DENSITY, Params, describe


class Swarm(NamedTuple):
    """The trackers' state; row i belongs to tracker i.

    Attributes:
        x: positions (N, 2), a view of the Mesa space's position array.
        v: velocities (N, 2), speed-limited, as kept for the next step.
        tracking: mode (N,): True for ``track``, False for ``explore``.
        R: adaptive repulsion radius (N,).
        seen_t: time of the tracker's own sighting (N,), -1 for none.
        seen_p: position of the target at that sighting (N, 2).
        attraction: attraction point in use this step (N, 2), NaN for none.
        density: local density of this step (N,), -1 where undefined.
        k: each tracker's connectivity (N,); all equal to Params.k but under a strategy
            that adapts k (``adaptive_k``, ``law_k``).
        k_level: that strategy's connectivity before rounding (N,); k is its nearest integer.
    """

    x: np.ndarray
    v: np.ndarray
    tracking: np.ndarray
    R: np.ndarray
    seen_t: np.ndarray
    seen_p: np.ndarray
    attraction: np.ndarray
    density: np.ndarray
    k: np.ndarray
    k_level: np.ndarray


class TargetState(NamedTuple):
    """The target's state.

    Attributes:
        position: where it is (2,).
        heading: its unit heading (2,).
        waypoint: the point it heads for (2,).
        timer: steps since it drew that waypoint (1,); at ``waypoint_timeout`` it draws
            another.
    """

    position: np.ndarray
    heading: np.ndarray
    waypoint: np.ndarray
    timer: np.ndarray


_DERIVED: dict[str, tuple[type, Callable[[Params], Any]]] = {
    "N": (int, lambda p: p.N),
    "half_width": (float, lambda p: p.L / 2),
    "wall": (float, lambda p: p.L / 2 - p.wall_margin),
    "memory": (int, lambda p: p.memory_steps),
    "n_local": (int, lambda p: p.n_local_used),
    "adaptive_repulsion": (bool, lambda p: p.rules.adaptive_repulsion),
    "adaptive_k": (bool, lambda p: p.rules.adapts_k and not p.rules.k_from_density),
    "k_from_density": (bool, lambda p: p.rules.k_from_density),
    "k_feedback": (bool, lambda p: p.rules.k_feedback),
    "k_start": (int, lambda p: p.k),
    "k_explorers_only": (bool, lambda p: p.k_adapted_for == "explorers"),
    "k_highest": (float, lambda p: p.k_highest),
    # read under law_feedback_k only, as its identity has it (law_k's keys do not name it)
    "count_cap": (
        float,
        lambda p: p.count_cap if p.rules.k_feedback and p.count_cap is not None else math.inf,
    ),
    "k_lowest": (float, lambda p: p.k_lowest),
    "count_density": (float, lambda p: COUNT_DENSITY),
}
"""What compiled code reads that is not a Params field of the same name: how it is made."""

_KERNEL_FIELDS: dict[str, tuple[type, Callable[[Params], Any]]] = {
    **{
        spec.name: (spec.kind, operator.attrgetter(spec.name))
        for spec in describe()
        if spec.kernel and spec.numeric and spec.name not in _DERIVED
    },
    **_DERIVED,
}

# Generated: one field per number the compiled code reads.
KernelParams = NamedTuple(
    "KernelParams", [(name, kind) for name, (kind, _) in _KERNEL_FIELDS.items()]
)
KernelParams.__doc__ = """[`Params`][swarm_abm.params.Params] as plain numbers, for compiled code.

Every numeric Params field marked ``kernel`` ([`param`][swarm_abm.params.param]), under its
own name, and what [`_DERIVED`][] makes from the others (the strategy's flags among them).
``KernelParams.of(params)`` builds one."""


def _kernel_params_of(cls, p: Params) -> KernelParams:
    """The compiled-code view of ``p``."""
    return cls(**{name: kind(get(p)) for name, (kind, get) in _KERNEL_FIELDS.items()})


KernelParams.of = classmethod(_kernel_params_of)


@njit(cache=True, inline="always")
def move_target(target, p, rng):
    """Step 1 of the model (docs/model.md): the non-evasive target heads for a random waypoint.

    The heading is the direction to the waypoint as it is at the start of the step, so
    on the step it renews its waypoint the target still heads for the old one. A target
    that leaves the square is put back on the wall it crossed and its heading mirrored.
    """
    pos, heading, waypoint = target.position, target.heading, target.waypoint
    dx = waypoint[0] - pos[0]
    dy = waypoint[1] - pos[1]
    distance = math.sqrt(dx * dx + dy * dy)
    if distance > 0.0:
        heading[0] = dx / distance
        heading[1] = dy / distance
    if distance <= p.waypoint_reach or target.timer[0] >= p.waypoint_timeout:
        waypoint[0] = rng.uniform(-p.half_width, p.half_width)
        waypoint[1] = rng.uniform(-p.half_width, p.half_width)
        target.timer[0] = 0
    else:
        target.timer[0] += 1
    for axis in range(2):
        pos[axis] += p.v_target * heading[axis]
        if pos[axis] > p.half_width:
            pos[axis] = p.half_width
            heading[axis] = -heading[axis]
        elif pos[axis] < -p.half_width:
            pos[axis] = -p.half_width
            heading[axis] = -heading[axis]


@njit(cache=True, inline="always")
def sense(i, t, x, seen_t, seen_p, target_position, p):
    """Step 3 of the model, the detection part of Algorithm 1, for tracker i at time t.

    A tracker within r_detect of the target records its own sighting; otherwise a
    sighting older than ``memory`` steps is forgotten (usable for memory + 1 steps).
    """
    dx = x[i, 0] - target_position[0]
    dy = x[i, 1] - target_position[1]
    if dx * dx + dy * dy <= p.r_detect * p.r_detect:
        seen_t[i] = t
        seen_p[i, 0] = target_position[0]
        seen_p[i, 1] = target_position[1]
    elif seen_t[i] >= 0 and t > seen_t[i] + p.memory:
        seen_t[i] = -1


@njit(cache=True, inline="always")
def insert_nearest(j, dd, count, m, idx, d2):
    """Insert candidate j at squared distance dd into the sorted lists of the m nearest.

    The lists are kept in ascending order of (distance, index): ties go to the lower
    index, whatever order the candidates come in. Returns the new count (at most m).
    """
    if count < m:
        slot = count
        count += 1
    elif dd < d2[m - 1] or (dd == d2[m - 1] and j < idx[m - 1]):
        slot = m - 1
    else:
        return count
    while slot > 0 and (d2[slot - 1] > dd or (d2[slot - 1] == dd and idx[slot - 1] > j)):
        d2[slot] = d2[slot - 1]
        idx[slot] = idx[slot - 1]
        slot -= 1
    d2[slot] = dd
    idx[slot] = j
    return count


@njit(cache=True, inline="always")
def nearest(x, i, m, idx, d2):
    """The m nearest other trackers of tracker i by Euclidean distance (brute force).

    Fills ``idx[:m]`` and ``d2[:m]`` (squared distances) in ascending order of distance,
    ties broken by the lower index. The fast engine finds the same lists faster
    ([`swarm_abm.neighbours`][]); this is the definition.
    """
    count = 0
    for j in range(x.shape[0]):
        if j != i:
            dx = x[i, 0] - x[j, 0]
            dy = x[i, 1] - x[j, 1]
            count = insert_nearest(j, dx * dx + dy * dy, count, m, idx, d2)


@njit(cache=True, inline="always")
def point_of_attraction(i, neighbours, seen_t, seen_p, attraction, tracking):
    """Algorithm 1 of the paper as the published data pin it down (step 4 of docs/model.md).

    Among its k neighbours, tracker i finds the most recent **own** sighting t_n (0 where
    a neighbour has none; neighbours pass on only what they saw themselves, so information
    travels one hop). If t_n > t_own, i forgets its own sighting and attracts to the
    neighbour's; else it attracts to its own sighting if it has one; else it explores.
    Nothing taken from a neighbour is remembered. Neighbours earlier in the index order
    have already done this step (sequential update), so one that has just dropped its
    own sighting for a neighbour's passes nothing on.

    Writes ``attraction[i]`` (NaN for none) and ``tracking[i]``.
    """
    t_own = max(seen_t[i], 0)
    t_n = 0
    source = -1
    for a in range(neighbours.shape[0]):
        j = neighbours[a]
        t_j = max(seen_t[j], 0)
        if t_j > t_n:
            t_n = t_j
            source = j
    if t_n > t_own:
        seen_t[i] = -1
    elif seen_t[i] >= 0:
        source = i
    else:
        source = -1
    if source >= 0:
        attraction[i, 0] = seen_p[source, 0]
        attraction[i, 1] = seen_p[source, 1]
        tracking[i] = True
    else:
        attraction[i, 0] = np.nan
        attraction[i, 1] = np.nan
        tracking[i] = False


@njit(cache=True, inline="always")
def attraction_velocity(i, x, v, attraction, p, rng):
    """Paper Eq. 10: v_att = omega v + c r (p - x), r ~ U(0, 1); omega v without a point.

    One draw of r, made only when the tracker has an attraction point.
    """
    vx = p.w * v[i, 0]
    vy = p.w * v[i, 1]
    if not math.isnan(attraction[i, 0]):
        r = rng.random()
        vx += p.c * r * (attraction[i, 0] - x[i, 0])
        vy += p.c * r * (attraction[i, 1] - x[i, 1])
    return vx, vy


@njit(cache=True, inline="always")
def adapt_repulsion_radius(i, tracking, R, p):
    """Algorithm 2 of the paper (the radius update): grow while exploring, shrink while tracking.

    The bound is tested before the change, so R can end up to dR_track below R_min or
    just above R_max. The baseline strategy keeps R where it is (R_max).
    """
    if not p.adaptive_repulsion:
        return
    if tracking[i]:
        if R[i] > p.R_min:
            R[i] -= p.dR_track
    elif R[i] < p.R_max:
        R[i] += p.dR_explore


@njit(cache=True, inline="always")
def power(q, d):
    """q^d for a whole d >= 1, by multiplication (pow() costs more; d = 6 by squaring)."""
    if d == 6:
        q2 = q * q
        return q2 * q2 * q2
    result = q
    for _ in range(d - 1):
        result *= q
    return result


@njit(cache=True, inline="always")
def repulsion_velocity(i, neighbours, x, R, p):
    """Paper Eq. 11 with a_R = sqrt(pi R^2 / k): sum over the k neighbours of (a/r)^d r_hat.

    k is the number of ``neighbours`` (the tracker's own k under ``adaptive_k``).

    The terms are summed in the order of ``neighbours`` (nearest first, as
    [`nearest`][] lists them). A neighbour at distance 0 (two trackers on one point)
    contributes nothing.
    """
    a_R = math.sqrt(math.pi * R[i] * R[i] / neighbours.shape[0])
    vx = 0.0
    vy = 0.0
    for n in range(neighbours.shape[0]):
        j = neighbours[n]
        dx = x[i, 0] - x[j, 0]
        dy = x[i, 1] - x[j, 1]
        r = math.sqrt(dx * dx + dy * dy)
        if r > 0.0:
            inverse_r = 1.0 / r
            strength = power(a_R * inverse_r, p.d) * inverse_r
            vx += strength * dx
            vy += strength * dy
    return vx, vy


@njit(cache=True, inline="always")
def share_and_steer(i, t, nearest_idx, nearest_d2, s, p, rng):
    """Steps 4 and 5 of the model for tracker i, given its nearest others in distance order.

    Local density from the n_local nearest, the point of attraction (Algorithm 1) from
    the k nearest, then the velocity: attraction (Eq. 10) plus adaptive repulsion
    (Algorithm 2, Eq. 11), limited to v_max. The new velocity is stored; positions move
    only after every tracker has steered ([`move_tracker`][]).
    """
    s.density[i] = local_density(nearest_d2, p.n_local)
    neighbours = nearest_idx[: s.k[i]]
    point_of_attraction(i, neighbours, s.seen_t, s.seen_p, s.attraction, s.tracking)
    vx, vy = attraction_velocity(i, s.x, s.v, s.attraction, p, rng)
    adapt_repulsion_radius(i, s.tracking, s.R, p)
    rx, ry = repulsion_velocity(i, neighbours, s.x, s.R, p)
    vx += rx
    vy += ry
    speed = math.sqrt(vx * vx + vy * vy)
    if speed > p.v_max:
        scale = p.v_max / speed
        vx *= scale
        vy *= scale
    s.v[i, 0] = vx
    s.v[i, 1] = vy
    if p.adaptive_k:
        adapt_connectivity(i, neighbours, s.tracking, s.k, s.k_level, p)
    elif p.k_from_density:
        connectivity_from_density(i, neighbours, s.tracking, s.density, s.k, s.k_level, p)


@njit(cache=True, inline="always")
def exploring_heard(i, neighbours, tracking):
    """The exploring fraction tracker i hears, f: of itself and its k neighbours.

    Their modes as it hears them: this step's for those before it in the order, last
    step's for those after.
    """
    exploring = 0 if tracking[i] else 1
    for a in range(neighbours.shape[0]):
        if not tracking[neighbours[a]]:
            exploring += 1
    return exploring / (neighbours.shape[0] + 1)


@njit(cache=True, inline="always")
def adapt_connectivity(i, neighbours, tracking, k, k_level, p):
    """The ``adaptive_k`` rule (beyond the paper): more neighbours where the swarm explores more.

    The paper finds that the best k is high at low density and low at high density, and
    that the exploration ratio at the best k stays about the same. The exploring fraction a
    tracker hears, f (itself and its k neighbours, their modes as it hears them: this step's
    for those before it in the order, last step's for those after), is the local sign
    of where it is: f above ``theta_target`` says that too few around it know where the target
    is, so it should listen further; below, that too many are drawn to the target. So its k
    level relaxes, over about ``k_window`` steps, towards k_start + k_gain (f - theta_target):

        k_level += (k_start + k_gain (f - theta_target) - k_level) / k_window

    kept within 1..N-1 (a tracker cannot hear more trackers than there are). The slow
    relaxation averages f over many sightings and losses of the target; anchoring on k_start
    (the parameter k) bounds k where f stays high whatever k is (at the low-density end,
    where a pure integrator would run k up to N - 1).

    k is k_level rounded. Who listens further than k_start (``k_adapted_for``): under
    ``"explorers"`` only a tracker that explores; one that tracks (its mode of this step; the
    new k applies from the next) listens to at most k_start. An explorer's only way to the
    target is a neighbour's sighting, so it is the one to listen far, while a tracker already
    has a point of attraction. In the runs that chose this (README, Beyond the paper),
    explorers alone listening far did better than every tracker doing so. Under ``"all"``
    every tracker uses k_level (the first version of the rule).

    No global quantity is used: no N, L or swarm-wide Theta (N - 1 is only the bound of any k).
    """
    f = exploring_heard(i, neighbours, tracking)
    goal = p.k_start + p.k_gain * (f - p.theta_target)
    level = k_level[i] + (goal - k_level[i]) / p.k_window
    k_level[i] = min(max(level, 1.0), p.N - 1.0)
    k[i] = int(k_level[i] + 0.5)
    if p.k_explorers_only and tracking[i] and k[i] > p.k_start:
        k[i] = p.k_start


@njit(cache=True, inline="always")
def connectivity_from_density(i, neighbours, tracking, density, k, k_level, p):
    """The ``law_k`` rule (beyond the paper): k from the law of k* at the tracker's own rho_L.

    The k-rho map (docs/landscape.md) finds the best k of a swarm of N at density rho near
    the law k*/N = a (rho N)^b. A tracker does not know the swarm's rho, but it knows N
    (the swarm's size: at deployment, and after a loss the size that remains) and it
    measures its own local density rho_L (Eq. 7, this step's, from its n_local nearest).
    So it reads the law at rho_L, and its k level relaxes towards that k over about
    ``law_window`` steps:

        k_level += (N a (rho_L N)^b - k_level) / law_window

    kept within 1..N-1; k is k_level rounded. The relaxation averages rho_L over the
    swarm's moves; an explorer's rho_L is near the swarm's density, while a tracker in the
    cluster round the target measures the cluster and so listens to fewer. a
    (``law_scale``) and b (``law_exponent``) need not be the map's: they are fitted for
    rho_L, not rho (batch/fit_adaptive_k.py). A step with rho_L undefined (every one of
    the n_local nearest on the tracker's own point) leaves the level as it is.

    ``law_feedback_k`` (``k_feedback``) corrects the law's k as ``adaptive_k`` steers its
    own ([`adapt_connectivity`][]): by the exploring fraction f the tracker hears against a
    set point that may follow rho_L, both in fractions of N, since the law is one:

        goal = N (a (rho_L N)^b + law_gain (f - theta_target - theta_slope ln(rho_L N)))

    and k_level stays at most the ceiling ``Params.k_highest``, k_cap (N - 1) or k_cap times
    the law's plateau: at the lowest densities the feedback of ``adaptive_k`` drives
    explorers to N - 1, where Xi is about half of the ridge's. With ``count_cap``, the law's
    term is at most a count that falls with rho_L, whatever N, before the feedback is added:

        N a (rho_L N)^b  ->  min(N a (rho_L N)^b, count_cap (rho_L / 0.05)^-count_exponent)

    since near the top of the transition the best k of N = 100, 150 and 200 is 14-19, nearly
    the same count at every size, while a law in fractions of N asks a large swarm for more
    (at N = 200 the feedback held k at 46-55 where the best k was 14). On the law's term,
    not on k_level: the relaxation then averages rho_L's swings as before, whereas a clamp
    read at each step's rho_L gives the cluster round the target (whose rho_L is several
    times the swarm's) a k of a few and the sparse parts a large one. And k_level stays at
    least ``k_floor``: a tracker whose feedback sends its k near 1 is pushed from its
    neighbours as k^-3 (Eq. 11 with d = 6).
    """
    highest = p.k_highest
    rho = density[i]
    if rho > 0.0:
        goal = p.N * p.law_scale * (rho * p.N) ** p.law_exponent
        if p.count_cap < math.inf:
            goal = min(goal, p.count_cap * (rho / p.count_density) ** -p.count_exponent)
        if p.k_feedback:
            set_point = p.theta_target + p.theta_slope * math.log(rho * p.N)
            goal += p.N * p.law_gain * (exploring_heard(i, neighbours, tracking) - set_point)
        level = k_level[i] + (goal - k_level[i]) / p.law_window
        k_level[i] = min(max(level, p.k_lowest), highest)
    k[i] = int(k_level[i] + 0.5)


@njit(cache=True, inline="always")
def move_tracker(i, x, v, p):
    """Step 6 of the model: x += v, each coordinate clamped to the wall margin.

    The velocity kept is the speed-limited one, not the displacement after the clamp.
    """
    for axis in range(2):
        value = x[i, axis] + v[i, axis]
        x[i, axis] = min(max(value, -p.wall), p.wall)
