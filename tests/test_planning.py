import itertools
import types

import numpy as np
import pytest
from helpers import TinyMDP
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, planning


def brute_force_max_mean_cycle(T, R):
    """Enumerate every simple cycle (the best mean is always attained on one)."""
    n, n_actions = T.shape
    best = -np.inf
    for length in range(1, n + 1):
        for nodes in itertools.permutations(range(n), length):
            if nodes[0] != min(nodes):
                continue  # each cycle once, by its smallest node
            total = 0.0
            for u, v in zip(nodes, nodes[1:] + nodes[:1]):
                weights = [R[u, a] for a in range(n_actions) if T[u, a] == v]
                if not weights:
                    break
                total += max(weights)
            else:
                best = max(best, total / length)
    return best


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 6).flatmap(lambda n: st.tuples(
    st.just(n),
    st.lists(st.integers(0, n - 1), min_size=2 * n, max_size=2 * n),
    st.lists(st.floats(-3, 3, allow_nan=False), min_size=2 * n, max_size=2 * n),
)))
def test_karp_equals_brute_force_on_random_graphs(case):
    n, targets, weights = case
    model = TinyMDP(np.reshape(targets, (n, 2)), np.reshape(weights, (n, 2)))
    assert planning.max_mean_cycle(model) == pytest.approx(brute_force_max_mean_cycle(model.T, model.R), abs=1e-9)


def test_karp_on_the_chain(chain):
    # the 3-cycle pays 1/3 per step, staying put pays 0.2
    assert planning.max_mean_cycle(chain) == pytest.approx(1 / 3)


@pytest.mark.parametrize("gamma", [0.5, 0.9, 0.99])
def test_value_iteration_matches_a_direct_solve_of_its_policy(small_mdp, gamma):
    vi = planning.value_iteration(small_mdp, gamma=gamma, tol=1e-12)
    exact = planning.policy_values(small_mdp, vi.policy, gamma)
    assert np.allclose(vi.V, exact, atol=1e-8)


@settings(max_examples=25, deadline=None)
@given(st.floats(0.0, 0.98), st.integers(0, 10_000))
def test_value_iteration_leaves_a_small_bellman_residual(gamma, seed):
    rng = np.random.default_rng(seed)
    model = TinyMDP(rng.integers(0, 8, size=(8, 3)), rng.normal(size=(8, 3)))
    vi = planning.value_iteration(model, gamma=gamma, tol=1e-10)
    backup = (model.R + gamma * vi.V[model.T]).max(axis=1)
    assert np.abs(backup - vi.V).max() <= 1e-10
    assert np.allclose(vi.Q.max(axis=1), backup)


def test_value_iteration_reports_its_work(small_mdp):
    loose = planning.value_iteration(small_mdp, gamma=0.99, tol=1e-2)
    tight = planning.value_iteration(small_mdp, gamma=0.99, tol=1e-8)
    assert 1 <= loose.iterations < tight.iterations
    assert tight.residual < 1e-8 and tight.seconds >= 0


def test_greedy_policy_takes_the_lowest_action_on_ties(chain):
    policy = planning.greedy_policy(TinyMDP([[0, 0]], [[0.0, 0.0]]), np.zeros(1), gamma=0.9)
    assert policy.tolist() == [0]
    vi = planning.value_iteration(chain, gamma=0.9)
    assert planning.greedy_policy(chain, vi.V, 0.9).tolist() == vi.policy.tolist()


def test_limit_cycle_and_rollout_on_the_chain(chain):
    cyc = planning.limit_cycle(chain, np.array([0, 0, 0]))
    assert cyc.states.tolist() == [0, 1, 2] and cyc.mean_reward == pytest.approx(1 / 3)
    assert len(cyc.transient) == 0
    stay = planning.limit_cycle(chain, np.array([0, 1, 0]))
    assert stay.states.tolist() == [1] and stay.transient.tolist() == [0]
    assert planning.rollout(chain, np.array([0, 0, 0]), steps=6).tolist() == [0, 1, 0, 0, 1, 0]


def test_steps_to_distance():
    assert planning.steps_to_distance(np.ones(10), 3) == 3
    assert planning.steps_to_distance(np.ones(10), 11) is None
    assert planning.steps_to_distance(np.ones((2, 5)) * [[1], [2]], 4) == [4, 2]


@pytest.mark.parametrize("shape", [(36, 52), (9, 13)])
def test_the_optimal_gait_is_a_cycle_at_the_karp_ceiling(shape):
    mdp = CrawlerMDP(*shape)
    vi = planning.value_iteration(mdp, gamma=0.99)
    cyc = planning.limit_cycle(mdp, vi.policy)
    v_star = planning.max_mean_cycle(mdp)
    assert cyc.mean_reward == pytest.approx(v_star, rel=1e-9)
    assert planning.rollout(mdp, vi.policy, steps=10_000)[-len(cyc) * 100:].mean() == pytest.approx(v_star)


def test_determinism_probe_on_the_crawler(small_mdp):
    report = planning.determinism_probe(small_mdp, steps=50_000, seed=1)
    assert report.deterministic_fraction == 1.0
    assert report.pairs_seen == report.pairs_total == small_mdp.n_states * 4
    assert report.table_mismatches == 0 and report.model.mismatches(small_mdp) == 0


def test_determinism_probe_catches_wrong_tables(small_mdp):
    R = small_mdp.R.copy()
    R[small_mdp.start, 0] += 1.0
    broken = types.SimpleNamespace(**{k: getattr(small_mdp, k) for k in
                                      ("n_arm", "n_hand", "n_states", "n_actions", "start", "T", "angles")}, R=R)
    assert planning.determinism_probe(broken, steps=20_000).table_mismatches == 1


def test_random_walk_is_reproducible_and_seeded(small_mdp):
    a = planning.random_walk(small_mdp, 1000, seed=3)
    b = planning.random_walk(small_mdp, 1000, seed=3)
    c = planning.random_walk(small_mdp, 1000, seed=4)
    assert all((x == y).all() for x, y in zip(a, b))
    assert not (a[1] == c[1]).all()
    assert (a[0][1:] == a[2][:-1]).all()  # each step starts where the last one ended


def test_empirical_model_from_transitions():
    model = planning.empirical_model([0, 0, 1], [1, 1, 0], [1, 1, 0], [0.5, 1.5, 2.0], n_states=2, n_actions=2)
    assert model.counts.tolist() == [[0, 2], [1, 0]]
    assert model.R.tolist() == [[0.0, 1.0], [2.0, 0.0]]
    assert model.T.tolist() == [[0, 1], [0, 1]]  # untried pairs are self-loops
    assert model.known.tolist() == [[False, True], [True, False]]


def test_planning_rejects_bad_arguments(small_mdp, chain):
    with pytest.raises(ValueError, match="gamma"):
        planning.value_iteration(small_mdp, gamma=1.0)
    with pytest.raises(ValueError, match="tol"):
        planning.value_iteration(small_mdp, tol=0)
    with pytest.raises(ValueError, match="max_iter"):
        planning.value_iteration(small_mdp, max_iter=0)
    with pytest.raises(ValueError, match="mdp"):
        planning.max_mean_cycle(object())
    with pytest.raises(ValueError, match="policy"):
        planning.limit_cycle(chain, np.array([0, 5, 0]))
    with pytest.raises(ValueError, match="steps"):
        planning.rollout(chain, np.zeros(3, int), steps=0)
    with pytest.raises(ValueError, match="start"):
        planning.rollout(chain, np.zeros(3, int), start=3)
    with pytest.raises(ValueError, match="steps"):
        planning.determinism_probe(small_mdp, steps=-1)
    with pytest.raises(ValueError, match="actions"):
        planning.empirical_model([0], [2], [0], [0.0], n_states=1, n_actions=2)
    with pytest.raises(ValueError, match="distance"):
        planning.steps_to_distance(np.ones(3), 0)
