import math

import numpy as np
import pytest
from conftest import hand_built
from test_metrics import local_densities

from swarm_abm import ENGINES, REPORTERS, Params, SwarmModel, simulate, trajectory
from swarm_abm import algorithms as alg
from swarm_abm.metrics import local_density


@pytest.fixture(scope="module", params=ENGINES)
def run(request):
    p = Params(N=20, L=8.0, k=5)
    return p, trajectory(p, steps=600, seed=3, engine=request.param)


def test_speeds_never_exceed_v_max(run):
    p, tr = run
    # From step 1 on, a displacement is the speed-limited velocity, or less where a wall
    # clamps it (the first move also clamps the initial positions into the margin).
    steps = np.diff(tr["tracker_positions"][1:], axis=0)
    assert np.linalg.norm(steps, axis=2).max() <= p.v_max * (1 + 1e-12)
    assert np.linalg.norm(steps, axis=2).max() > 0.9 * p.v_max


def test_trackers_stay_inside_the_wall_margin_after_moving(run):
    p, tr = run
    wall = p.L / 2 - p.wall_margin
    assert np.abs(tr["tracker_positions"][1:]).max() <= wall


def test_target_stays_in_the_square(run):
    p, tr = run
    assert np.abs(tr["target_positions"]).max() <= p.L / 2


def test_xi_and_theta_are_the_means_of_the_states_each_step_starts_from(engine):
    p = Params(N=20, L=18.0, k=5)  # in the transition: the target is found and lost
    tr = trajectory(p, steps=600, seed=3, engine=engine)
    s = tr["summary"]
    # Step t measures cov(t) and the exploring fraction on the state step t - 1 left.
    x, target = tr["tracker_positions"][:-1], tr["target_positions"][:-1, None, :]
    covered = (np.linalg.norm(x - target, axis=2) <= p.r_detect).any(axis=1)
    assert s["xi"] == pytest.approx(covered.mean(), abs=1e-12)
    assert s["theta"] == pytest.approx((~tr["modes"][:-1]).mean(), abs=1e-12)
    assert 0.1 < s["xi"] < 0.9 and 0.1 < s["theta"] < 0.9
    assert s["rho"] == pytest.approx(p.N / p.L**2)
    assert s["delta_rho"] == pytest.approx(s["rho_local"] - s["rho"])
    assert s["steps"] == 600


def test_local_density_of_a_hexagonal_lattice_is_seven_over_pi_a_squared():
    a = 1.7
    rows, cols = 9, 9
    points = np.array(
        [
            ((c + 0.5 * (r % 2)) * a, r * a * math.sqrt(3) / 2)
            for r in range(rows)
            for c in range(cols)
        ]
    )
    centre = int(np.argmin(np.linalg.norm(points - points.mean(axis=0), axis=1)))
    idx, d2 = np.zeros(6, dtype=np.int64), np.zeros(6)
    alg.nearest(points, centre, 6, idx, d2)
    assert local_density(d2, 6) == pytest.approx(7 / (math.pi * a**2), rel=1e-12)


def test_local_density_of_coincident_neighbours_is_left_out():
    assert local_density(np.zeros(6), 6) == -1.0


@pytest.mark.parametrize("m", [1, 6, 15, 29])
def test_nearest_equals_brute_force_ties_broken_by_index(m):
    rng = np.random.default_rng(m)
    # Points on a coarse grid give many exactly equal distances.
    x = rng.integers(0, 6, size=(30, 2)).astype(float)
    idx, d2 = np.zeros(m, dtype=np.int64), np.zeros(m)
    for i in range(len(x)):
        alg.nearest(x, i, m, idx, d2)
        dist2 = ((x - x[i]) ** 2).sum(axis=1)
        others = np.array([j for j in range(len(x)) if j != i])
        order = others[np.lexsort((others, dist2[others]))][:m]
        assert idx.tolist() == order.tolist()
        assert np.array_equal(d2, dist2[order])


def test_a_sighting_is_usable_for_memory_plus_one_steps():
    memory = 4  # the rule alone (both engines call this function; the next test runs it)
    model = hand_built([(0.0, 0.0), (5.0, 5.0)], k=1, engine="mesa", memory=memory)
    p, s = model.kernel_params, model.swarm
    alg.sense(0, 7, s.x, s.seen_t, s.seen_p, np.array([0.5, 0.0]), p)  # seen at t = 7
    assert s.seen_t[0] == 7
    far = np.array([-9.0, -9.0])
    for t in range(8, 7 + memory + 1):
        alg.sense(0, t, s.x, s.seen_t, s.seen_p, far, p)
        assert s.seen_t[0] == 7, f"forgotten too early, at t = {t}"
    alg.sense(0, 7 + memory + 1, s.x, s.seen_t, s.seen_p, far, p)
    assert s.seen_t[0] == -1


def test_a_sighting_keeps_a_lone_tracker_tracking_for_memory_plus_one_steps(engine):
    memory = 5
    model = hand_built([(0.0, 0.0), (8.0, 8.0)], k=1, engine=engine, memory=memory)
    model.swarm.seen_t[0] = 0  # pretend it saw the target before the run (t = 0)
    model.swarm.seen_p[0] = (1.0, 1.0)
    modes = []
    for _ in range(memory + 3):
        model.advance(1)
        modes.append(bool(model.swarm.tracking[0]))
    assert modes == [True] * (memory + 1) + [False] * 2


def test_repulsion_radius_moves_by_the_spec_steps_within_its_bounds(run):
    p, tr = run
    R = tr["repulsion_radius"]
    changes = np.round(np.diff(R, axis=0), 9)
    assert set(np.unique(changes)) <= {0.0, round(p.dR_explore, 9), round(-p.dR_track, 9)}
    assert {round(p.dR_explore, 9), round(-p.dR_track, 9)} <= set(np.unique(changes))
    assert R.min() >= p.R_min - p.dR_track - 1e-12
    assert R.max() <= p.R_max + p.dR_explore + 1e-12
    # The bound is tested before the change: R stops at the first value past a bound.
    explore = ~tr["modes"][1:]
    grew = changes > 0
    assert not np.any(grew & (R[:-1] >= p.R_max))
    assert np.all(grew[explore & (R[:-1] < p.R_max)])


def test_baseline_keeps_r_at_r_max_and_forgets_at_once(engine):
    p = Params(N=20, L=8.0, k=5, strategy="baseline")
    tr = trajectory(p, steps=300, seed=3, engine=engine)
    assert np.all(tr["repulsion_radius"] == p.R_max)
    assert p.memory_steps == 0


def test_information_travels_one_hop_only(engine):
    # A -- B ---- C on a line, k = 1: A and B are each other's nearest, C's nearest is B.
    model = hand_built([(0.0, 0.0), (1.0, 0.0), (2.5, 0.0)], k=1, engine=engine, memory=20)
    model.totals[0] = 10  # it is t = 10
    model.swarm.seen_t[0] = 9
    model.swarm.seen_p[0] = (0.5, 0.5)
    model.advance(1)
    assert model.swarm.tracking.tolist() == [True, True, False]
    assert np.array_equal(model.swarm.attraction[1], (0.5, 0.5))
    assert np.isnan(model.swarm.attraction[2]).all()
    assert model.swarm.seen_t[1] == -1, "B does not keep what it heard"


def test_a_newer_neighbour_sighting_replaces_the_own_one(engine):
    model = hand_built([(0.0, 0.0), (1.0, 0.0)], k=1, engine=engine, memory=20)
    model.totals[0] = 10
    model.swarm.seen_t[:] = (8, 9)
    model.swarm.seen_p[:] = ((3.0, 3.0), (4.0, 4.0))
    model.advance(1)
    assert model.swarm.seen_t[0] == -1, "0 drops its older sighting for its neighbour's"
    assert np.array_equal(model.swarm.attraction[0], (4.0, 4.0))
    assert np.array_equal(model.swarm.attraction[1], (4.0, 4.0))


def test_update_is_sequential_in_index_order(engine):
    # Nearest (k = 1): 0 -> 1, 1 -> 0, 2 -> 1. Own sightings at t = 10, 9, 8.
    # 1 takes 0's newer sighting and drops its own before 2 asks it, so 2 hears nothing
    # newer and keeps its own. Had everyone read the state from the start of the step,
    # 2 would have taken 1's sighting of t = 9.
    model = hand_built([(0.0, 0.0), (1.0, 0.0), (2.2, 0.0)], k=1, engine=engine, memory=20)
    model.totals[0] = 11
    model.swarm.seen_t[:] = (10, 9, 8)
    model.swarm.seen_p[:] = ((1.0, 1.0), (2.0, 2.0), (3.0, 3.0))
    model.advance(1)
    assert model.swarm.seen_t.tolist() == [10, -1, 8]
    assert np.array_equal(model.swarm.attraction[1], (1.0, 1.0))
    assert np.array_equal(model.swarm.attraction[2], (3.0, 3.0))


def test_same_seed_same_trajectory_other_seed_another(engine):
    p = Params(N=15, L=10.0, k=4)
    a = trajectory(p, 200, seed=11, engine=engine)
    b = trajectory(p, 200, seed=11, engine=engine)
    c = trajectory(p, 200, seed=12, engine=engine)
    assert np.array_equal(a["tracker_positions"], b["tracker_positions"])
    assert np.array_equal(a["target_positions"], b["target_positions"])
    assert not np.allclose(a["tracker_positions"], c["tracker_positions"])


# The three runs below check the model against the phases it must show; they are long, so
# they run on the fast engine only (tests/test_engines.py shows the engines equal).


def test_dense_swarm_tracks_almost_always():
    assert simulate(Params(N=50, L=4.0, k=10), steps=3000, seed=1)["xi"] > 0.95


def test_sparse_swarm_almost_never_tracks():
    assert simulate(Params(N=50, L=400.0, k=10), steps=20000, seed=1)["xi"] < 0.02


def test_theta_is_one_while_no_one_has_seen_the_target(engine):
    # A seed under which the first sighting comes after a long search (reference preset).
    p = Params.preset("reference", N=50, L=200.0, k=10)
    tr = trajectory(p, 1000, seed=2, engine=engine)
    model = SwarmModel.from_params(p, seed=2, engine=engine)
    first_sighting = None
    for t in range(1000):
        model.advance(1)
        if (model.swarm.seen_t >= 0).any():
            first_sighting = t
            break
    assert first_sighting is not None and first_sighting > 50  # a long search, then a find
    limit = first_sighting
    assert not tr["modes"][: limit + 1].any()
    assert tr["modes"][limit + 1 :].any()
    model = SwarmModel.from_params(p, seed=2, engine=engine, steps=limit)
    model.advance(limit)
    assert model.theta == 1.0


def test_datacollector_logs_the_named_columns_every_step(engine):
    model = SwarmModel(N=10, L=6.0, k=3, steps=25, seed=1, engine=engine)
    while model.running:
        model.step()
    frame = model.datacollector.get_model_vars_dataframe()
    assert list(frame.columns) == list(REPORTERS)
    assert len(frame) == 26  # step 0, then every step
    assert model.steps == 25
    # Each column against the run's trajectory: step t measures the state step t - 1 left.
    tr = trajectory(Params(N=10, L=6.0, k=3), steps=25, seed=1, engine=engine)
    x, target = tr["tracker_positions"][:-1], tr["target_positions"][:-1, None, :]
    covered = (np.linalg.norm(x - target, axis=2) <= model.params.r_detect).any(axis=1)
    exploring = (~tr["modes"][:-1]).mean(axis=1)
    each = [local_densities(positions, 6) for positions in x]
    density = [np.nanmean(d) for d in each]
    pooled = np.cumsum([np.nansum(d) for d in each]) / np.cumsum(
        [np.isfinite(d).sum() for d in each]
    )
    steps = np.arange(1, 26)
    assert frame["covered"].iloc[1:].tolist() == covered.astype(float).tolist()
    assert frame["explore_fraction"].iloc[1:].to_numpy() == pytest.approx(exploring)
    assert frame["local_density"].iloc[1:].to_numpy() == pytest.approx(density, rel=1e-12)
    assert frame["xi"].iloc[1:].to_numpy() == pytest.approx(np.cumsum(covered) / steps)
    assert frame["theta"].iloc[1:].to_numpy() == pytest.approx(np.cumsum(exploring) / steps)
    assert frame["rho_local"].iloc[1:].to_numpy() == pytest.approx(pooled, rel=1e-12)
    assert 0 < covered.sum() < 25 or 0 < exploring.sum() < 25  # not a constant run
    assert list(model.summary()) == ["xi", "theta", "rho", "rho_local", "delta_rho", "steps"]


def test_collect_every_advances_that_many_steps_per_call(engine):
    model = SwarmModel(N=10, L=6.0, k=3, steps=250, collect_every=100, seed=1, engine=engine)
    calls = 0
    while model.running:
        model.step()
        calls += 1
    assert (calls, model.steps) == (3, 250)
    reference = SwarmModel(N=10, L=6.0, k=3, steps=250, seed=1, engine=engine)
    while reference.running:
        reference.step()
    assert model.summary() == reference.summary()


def test_agents_are_mesa_agents_on_the_continuous_space(engine):
    model = SwarmModel(N=12, L=6.0, k=3, seed=4, engine=engine)
    for _ in range(30):
        model.step()
    assert len(model.trackers) == 12
    tracker = list(model.trackers)[3]
    assert np.array_equal(tracker.position, model.swarm.x[3])
    modes = [t.mode for t in model.trackers]
    assert modes == ["track" if m else "explore" for m in model.swarm.tracking]
    assert set(modes) == {"explore", "track"}  # this dense swarm has both after 30 steps
    assert np.array_equal(model.target.position, model.target_state.position)
    assert model.space.agent_positions.shape == (13, 2)


def test_repulsion_is_eq_11_summed_over_the_neighbours():
    rng = np.random.default_rng(9)
    x = rng.uniform(-3, 3, size=(8, 2))
    R = np.full(8, 2.5)
    p = alg.KernelParams.of(Params(N=8, k=4, L=10.0))
    neighbours = np.array([3, 1, 6, 2])
    a = math.sqrt(math.pi * 2.5**2 / 4)
    expected = np.zeros(2)
    for j in neighbours:
        r_ij = x[j] - x[0]
        r = np.linalg.norm(r_ij)
        expected -= (a / r) ** 6 * r_ij / r
    assert np.allclose(alg.repulsion_velocity(0, neighbours, x, R, p), expected, rtol=1e-12)


def test_a_dense_transition_swarm_tracks_as_published():
    # N = 50, k = 15, L = 9.93: the published Xi is 1.00 and Theta 0.36 (T = 100,000).
    result = simulate(Params(N=50, L=9.93, k=15), steps=8000, seed=1)
    assert result["xi"] > 0.97
    assert 0.3 < result["theta"] < 0.45


def _connectivity_after(tracking, steps, N=6, k=3, k_adapted_for="all", **changes):
    params = Params(N=N, k=k, L=10.0, strategy="adaptive_k", k_adapted_for=k_adapted_for)
    p = alg.KernelParams.of(params.replace(**changes))
    k_of = np.full(N, k, dtype=np.int64)
    level = np.full(N, float(k))
    tracking = np.array(tracking)
    history = []
    for _ in range(steps):
        alg.adapt_connectivity(0, np.arange(1, k_of[0] + 1), tracking, k_of, level, p)
        history.append(int(k_of[0]))
    return history, level[0]


def test_adaptive_k_relaxes_towards_its_goal_over_k_window_steps():
    # Everyone explores (f = 1): goal = 10 + 20 * (1 - 0.5) = 20; after 10 steps of window
    # 10 the level is 20 - 10 * 0.9^10 = 16.51, so k = 17; it then settles on 20.
    rule = {"theta_target": 0.5, "k_gain": 20.0, "k_window": 10}
    history, _ = _connectivity_after([False] * 60, 10, N=60, k=10, **rule)
    assert history[0] == 11 and history[-1] == 17
    history, level = _connectivity_after([False] * 60, 400, N=60, k=10, **rule)
    assert history[-1] == 20 and abs(level - 20.0) < 1e-9


def test_adaptive_k_listens_to_more_neighbours_while_everyone_explores_up_to_n_minus_1():
    # goal 3 + 10 * 0.5 = 8 is more than there are others (N - 1 = 5)
    history, level = _connectivity_after(
        [False] * 6, 200, theta_target=0.5, k_gain=10.0, k_window=10
    )
    assert history[-1] == 5 and max(history) == 5 and level == 5.0


def test_adaptive_k_listens_to_fewer_while_everyone_tracks_down_to_1():
    history, level = _connectivity_after(
        [True] * 6, 200, theta_target=0.5, k_gain=10.0, k_window=10
    )
    assert history[-1] == 1 and min(history) == 1 and level == 1.0


def test_adaptive_k_holds_k_when_the_exploring_fraction_is_on_target():
    # self and neighbours 1..3: two of four exploring = 0.5
    tracking = [False, False, True, True, False, False]
    history, _ = _connectivity_after(tracking, 300, theta_target=0.5, k_window=10)
    assert set(history) == {3}


def test_adaptive_k_for_explorers_gives_a_tracking_tracker_at_most_its_starting_k():
    # Tracker 0 tracks, its 3 neighbours explore: its level still moves (f = 3/4, above
    # theta_target), but it listens to k_start = 3 until it explores again.
    rule = {"theta_target": 0.5, "k_gain": 10.0, "k_window": 10}
    tracking = [True] + [False] * 9
    history, level = _connectivity_after(tracking, 200, N=10, k_adapted_for="explorers", **rule)
    assert set(history) == {3}
    assert level == pytest.approx(3 + 10 * (3 / 4 - 0.5), abs=1e-6)
    history, _ = _connectivity_after([False] * 6, 200, k_adapted_for="explorers", **rule)
    assert history[-1] == 5  # an explorer listens to its level: here N - 1
    history, _ = _connectivity_after([True] * 6, 200, k_adapted_for="explorers", **rule)
    assert history[-1] == 1  # a level below k_start holds for trackers too


def test_adaptive_k_rule_names_only_its_new_runs():
    # Runs stored before k_adapted_for existed ran the "all" rule: their names stay.
    old = Params(strategy="adaptive_k", k_adapted_for="all")
    assert "k_adapted_for" not in old.identity()
    assert Params(strategy="adaptive_k").identity()["k_adapted_for"] == "explorers"
    assert "k_adapted_for" not in Params().identity()
    with pytest.raises(ValueError, match="k_adapted_for: got 'some'"):
        Params(k_adapted_for="some")


def _law_connectivity_after(density, steps, N=50, k=10, strategy="law_k", heard=None, **changes):
    """Tracker 0's k under the law at a fixed rho_L; ``heard``: the modes of its k
    neighbours (True: tracking) and its own, first (none: all tracking)."""
    params = Params(N=N, k=k, L=30.0, strategy=strategy).replace(**changes)
    p = alg.KernelParams.of(params)
    k_of = np.full(N, k, dtype=np.int64)
    level = np.full(N, float(k))
    rho_local = np.full(N, density)
    tracking = np.ones(N, dtype=np.bool_)
    if heard is not None:
        tracking[: len(heard)] = heard
    neighbours = np.arange(1, k + 1)
    history = []
    for _ in range(steps):
        alg.connectivity_from_density(0, neighbours, tracking, rho_local, k_of, level, p)
        history.append(int(k_of[0]))
    return history, level[0]


def test_law_k_relaxes_towards_the_law_at_its_own_local_density():
    # rho_L = 0.04, N = 50: goal = 50 * 0.5 * (0.04 * 50)^-0.5 = 17.68; window 10:
    # after 10 steps 17.68 - 7.68 * 0.9^10 = 15.00, so k = 15; then it settles on 18.
    rule = {"law_scale": 0.5, "law_exponent": -0.5, "law_window": 10}
    goal = 50 * 0.5 * (0.04 * 50) ** -0.5
    history, _ = _law_connectivity_after(0.04, 10, **rule)
    assert history[0] == 11 and history[-1] == round(goal - (goal - 10) * 0.9**10)
    history, level = _law_connectivity_after(0.04, 400, **rule)
    assert history[-1] == 18 and level == pytest.approx(goal, abs=1e-9)


def test_law_k_listens_to_fewer_where_it_is_denser_within_1_and_n_minus_1():
    rule = {"law_scale": 0.5, "law_exponent": -0.5, "law_window": 5}
    ks = [_law_connectivity_after(rho, 300, **rule)[0][-1] for rho in (0.001, 0.01, 0.1, 100.0)]
    assert ks == [49, round(50 * 0.5 * 0.5**-0.5), round(50 * 0.5 * 5**-0.5), 1]


def test_law_k_holds_its_level_where_the_local_density_is_undefined():
    history, level = _law_connectivity_after(-1.0, 50, k=7, law_window=5)
    assert set(history) == {7} and level == 7.0


def test_law_feedback_k_corrects_the_law_by_the_exploring_fraction_it_hears():
    # N = 50, rho_L = 0.04: the law's goal 17.68 (as above). Of the tracker and its 10
    # neighbours 8 explore: f = 8 / 11; set point 0.5 + 0.1 ln(2): the goal rises by
    # 50 * 0.4 * (f - set point).
    law = {"law_scale": 0.5, "law_exponent": -0.5, "law_window": 10}
    # k_cap of N - 1 (not law_feedback_k's own plateau ceiling), as the last case reads
    rule = {
        **law,
        "law_gain": 0.4,
        "theta_target": 0.5,
        "theta_slope": 0.1,
        "k_ceiling": "fraction",
    }
    heard = [False] * 8 + [True] * 3
    f = 8 / 11
    goal = 50 * 0.5 * 2**-0.5 + 50 * 0.4 * (f - 0.5 - 0.1 * math.log(2))
    _, level = _law_connectivity_after(0.04, 400, strategy="law_feedback_k", heard=heard, **rule)
    assert level == pytest.approx(goal, abs=1e-9)
    # No gain: the law's own k, step for step; without feedback, the same under law_k.
    plain = _law_connectivity_after(0.04, 50, **law)
    assert (
        _law_connectivity_after(
            0.04, 50, strategy="law_feedback_k", heard=heard, **law, law_gain=0.0
        )
        == plain
    )
    assert _law_connectivity_after(0.04, 50, heard=heard, **rule) == plain
    # All explore and the gain is large: k is held at k_cap (N - 1), rounded.
    history, level = _law_connectivity_after(
        0.04, 400, strategy="law_feedback_k", heard=[False] * 11, **rule | {"law_gain": 5.0},
        k_cap=0.5,
    )  # fmt: skip
    assert level == pytest.approx(0.5 * 49) and history[-1] == 25
    assert _law_connectivity_after(0.04, 400, heard=[False] * 11, **law)[0][-1] == 18


def test_law_feedback_k_under_the_plateau_ceiling_holds_k_at_k_cap_of_the_plateau():
    # All explore, a large gain: k_level rises to the ceiling. Under "plateau" that is
    # k_cap A N^c (N = 50, A = 2, c = 0.5: 0.5 * 14.14 = 7.07), not k_cap (N - 1) = 24.5;
    # and A N^c above N - 1 is N - 1 (k_cap = 1: 49).
    rule = {"law_window": 10, "law_gain": 5.0, "k_ceiling": "plateau", "plateau_scale": 2.0}
    explore = {"strategy": "law_feedback_k", "heard": [False] * 11}
    history, level = _law_connectivity_after(
        0.04, 400, **explore, **rule, plateau_exponent=0.5, k_cap=0.5
    )
    assert level == pytest.approx(0.5 * 2.0 * 50**0.5) and history[-1] == 7
    _, level = _law_connectivity_after(0.04, 400, **explore, **rule, plateau_exponent=1.5)
    assert level == pytest.approx(49.0)
    # the plateau's constants name runs under "plateau" only
    fraction = Params(strategy="law_feedback_k", k_ceiling="fraction", k_cap=0.5)
    assert fraction.k_highest == fraction.replace(plateau_scale=3.0).k_highest == 24.5
    assert Params(strategy="law_k", k_ceiling="plateau", k_cap=0.5).k_highest == 49.0
    # and never below one neighbour, however small k_cap (0.01 of 17.4 at N = 20)
    assert Params(N=20, strategy="law_feedback_k", k_ceiling="plateau", k_cap=0.01).k_highest == 1


def test_law_feedback_k_caps_the_laws_term_by_a_count_then_adds_its_feedback():
    # The law 50 * 0.5 (50 rho_L)^-0.5; the count 12 (rho_L / 0.05)^-2: at 0.05 the law
    # says 15.8 and the count 12; at 0.1, 11.2 and 3; at 0.01, 35.4 and 300 (the law's).
    law = {"law_scale": 0.5, "law_exponent": -0.5, "law_window": 10, "k_ceiling": "fraction"}
    count = {"strategy": "law_feedback_k", **law, "count_cap": 12.0, "count_exponent": 2.0}
    quiet = {**count, "law_gain": 0.0}
    levels = [_law_connectivity_after(rho, 400, **quiet)[1] for rho in (0.05, 0.1, 0.01)]
    assert levels == pytest.approx([12.0, 3.0, 50 * 0.5 * 0.5**-0.5])
    # The feedback is added to the capped term: all 11 explore, set point 0.5, gain 0.1:
    # + 50 * 0.1 * (1 - 0.5) = 2.5.
    heard = {"heard": [False] * 11, "law_gain": 0.1, "theta_target": 0.5}
    assert _law_connectivity_after(0.1, 400, **count, **heard)[1] == pytest.approx(5.5)
    # Above the count it changes nothing: the law's k alone, step for step.
    plain = _law_connectivity_after(0.04, 50, strategy="law_feedback_k", **law, law_gain=0.0)
    assert _law_connectivity_after(0.04, 50, **quiet | {"count_cap": 40.0}) == plain
    # law_k does not read it (its keys do not name it), so it changes nothing there.
    law_k = _law_connectivity_after(0.1, 50, **law)
    assert _law_connectivity_after(0.1, 50, **law, count_cap=12.0, count_exponent=2.0) == law_k
    # It names runs only where it is set: the adopted rule's stored runs keep their keys.
    assert "count_cap" not in Params(strategy="law_feedback_k").identity()
    assert Params(strategy="law_feedback_k", count_cap=12.0).identity()["count_cap"] == 12.0


def test_law_feedback_k_holds_k_at_least_at_its_floor_and_at_most_at_its_ceiling():
    # The count sends the law's k to 3 at rho_L = 0.1 (above): a floor of 5 holds it at 5;
    # a floor above the ceiling (k_cap 0.5 of N - 1: 24.5) leaves it at the ceiling.
    law = {"law_scale": 0.5, "law_exponent": -0.5, "law_window": 10, "law_gain": 0.0}
    count = {"strategy": "law_feedback_k", **law, "count_cap": 12.0, "count_exponent": 2.0}
    fraction = {"k_ceiling": "fraction", "k_cap": 0.5}
    assert _law_connectivity_after(0.1, 400, **count, **fraction, k_floor=5.0)[1] == 5.0
    assert _law_connectivity_after(0.1, 400, **count, **fraction, k_floor=30.0)[1] == 24.5
    assert Params(strategy="law_feedback_k", k_floor=30.0, **fraction).k_lowest == 24.5
    assert Params(strategy="law_k", k_floor=30.0).k_lowest == 1.0  # law_k has no floor
    assert "k_floor" not in Params(strategy="law_feedback_k").identity()
    with pytest.raises(ValueError, match=r"k_floor: got 0\.5"):
        Params(strategy="law_feedback_k", k_floor=0.5)


def test_law_feedback_k_runs_the_same_on_both_engines(engine):
    params = Params(N=30, L=20.0, k=10, strategy="law_feedback_k", law_window=50, k_cap=0.6)
    model = SwarmModel.from_params(params, seed=5, engine=engine)
    model.advance(600)
    other = SwarmModel.from_params(params, seed=5, engine="mesa" if engine == "fast" else "fast")
    other.advance(600)
    assert (model.swarm.k != 10).any() and model.swarm.k.max() <= round(0.6 * 29)
    assert np.array_equal(model.swarm.k, other.swarm.k)
    assert model.running_metrics() == other.running_metrics()
    # its own constants decide it, adaptive_k's do not
    assert simulate(params, 600, seed=5) != simulate(params.replace(law_gain=0.0), 600, seed=5)
    assert simulate(params, 600, seed=5) == simulate(params.replace(k_gain=1.0), 600, seed=5)


def test_law_k_runs_the_same_on_both_engines_and_moves_k(engine):
    params = Params(N=30, L=20.0, k=10, strategy="law_k", law_window=50)
    model = SwarmModel.from_params(params, seed=5, engine=engine)
    model.advance(600)
    assert (model.swarm.k != 10).any()
    other = SwarmModel.from_params(params, seed=5, engine="mesa" if engine == "fast" else "fast")
    other.advance(600)
    assert np.array_equal(model.swarm.k, other.swarm.k)
    assert model.running_metrics() == other.running_metrics()
    # the law's constants, not the exploring fraction's, decide it
    assert simulate(params, 600, seed=5) != simulate(params.replace(law_scale=2.0), 600, seed=5)
    assert simulate(params, 600, seed=5) == simulate(params.replace(k_gain=1.0), 600, seed=5)
