import types

import numpy as np
import pytest

from crawlerlib import agents, planning
from crawlerlib.agents import schedules


def test_dyna_q_with_no_planning_is_exactly_q_learning(small_mdp):
    q = agents.q_learning(small_mdp, 5000, seeds=[3, 8], alpha=0.5, gamma=0.99)
    d = agents.dyna_q(small_mdp, 5000, seeds=[3, 8], n_planning=0, alpha=0.5, gamma=0.99)
    assert np.array_equal(q.rewards, d.rewards) and np.array_equal(q.Q, d.Q)


def test_dyna_q_model_matches_the_true_tables_where_seen(small_mdp):
    runs = agents.dyna_q(small_mdp, 3000, seeds=[0, 1], n_planning=5)
    for k in range(2):
        known = runs.model["known"][k]
        assert 0 < known.sum() <= small_mdp.n_states * 4
        assert (runs.model["next"][k][known] == small_mdp.T[known]).all()
        assert np.allclose(runs.model["reward"][k][known], small_mdp.R[known])


def test_dyna_q_plus_differs_from_dyna_q_and_is_reproducible(small_mdp):
    plain = agents.dyna_q(small_mdp, 3000, seeds=[0], n_planning=10)
    plus = agents.dyna_q(small_mdp, 3000, seeds=[0], n_planning=10, kappa=0.01)
    again = agents.dyna_q(small_mdp, 3000, seeds=[0], n_planning=10, kappa=0.01)
    assert not np.array_equal(plain.Q, plus.Q) and np.array_equal(plus.rewards, again.rewards)
    assert plus.config["agent"] == "dyna_q+"


def test_planning_makes_dyna_learn_faster_than_q_learning(mdp):
    from crawlerlib import metrics

    q = metrics.max_velocity(agents.q_learning(mdp, 30_000, seeds=range(4)).rewards)
    d = metrics.max_velocity(agents.dyna_q(mdp, 30_000, seeds=range(4), n_planning=50).rewards)
    assert np.median(d) > 2 * np.median(q)


def test_prioritized_sweeping_reaches_q_star(chain):
    runs = agents.prioritized_sweeping(chain, 3000, seeds=range(3), n_planning=20, theta=0.0, alpha=1.0,
                                       gamma=0.9, epsilon=schedules.constant(1.0))
    q_star = planning.value_iteration(chain, gamma=0.9, tol=1e-12).Q
    assert np.allclose(runs.Q, q_star, atol=1e-6)


def test_prioritized_sweeping_heap_survives_overflow(small_mdp):
    # a long run with many pushes exercises the heap's rebuild path
    runs = agents.prioritized_sweeping(small_mdp, 20_000, seeds=[0], n_planning=200, theta=0.0,
                                       epsilon=schedules.constant(1.0))
    vi = planning.value_iteration(small_mdp, gamma=0.99, tol=1e-10)
    known = runs.model["known"][0]
    assert known.all() and np.allclose(runs.Q[0], vi.Q, atol=1e-3)


def test_r_max_values_equal_value_iteration_on_its_optimistic_model(small_mdp):
    runs = agents.r_max(small_mdp, 300, seeds=[0, 1], optimistic_reward=1.0, sweeps=100_000, tol=1e-12)
    for k in range(2):
        vi = planning.value_iteration(agents.optimistic_model(runs, k), gamma=0.99, tol=1e-12)
        assert np.allclose(runs.model["V"][k], vi.V[:-1], atol=1e-8)


def test_r_max_learns_the_exact_model_of_what_it_knows(mdp):
    runs = agents.r_max(mdp, 3000, seeds=[0, 1], m=1)
    for k in range(2):
        assert runs.model["known"][k].sum() > 100
        assert agents.model_mismatches(runs, mdp, k) == 0
    P = agents.learned_transitions(runs, 0)
    known = runs.model["known"][0]
    assert np.allclose(P[known].sum(axis=1), 1.0) and (P[~known] == 0).all()


def test_r_max_estimates_stochastic_transitions():
    # two states; action 0 in state 0 goes to 1 with probability 0.3, else stays
    P = np.zeros((2, 2, 2))
    P[0, 0] = [0.7, 0.3]
    P[0, 1] = [1.0, 0.0]
    P[1, :] = [0.5, 0.5]
    model = types.SimpleNamespace(P=P, R=np.array([[0.0, 0.1], [0.2, 0.0]]), start=0)
    runs = agents.r_max(model, 20_000, seeds=range(4), m=400, optimistic_reward=5.0)
    for k in range(4):
        assert runs.model["known"][k].all()
        assert np.allclose(agents.learned_transitions(runs, k), P, atol=0.1)


def test_r_max_finds_the_optimum_on_the_crawler(mdp):
    from crawlerlib import metrics

    v_star = planning.max_mean_cycle(mdp)
    runs = agents.r_max(mdp, 10_000, seeds=range(2))
    assert (metrics.max_velocity(runs.rewards) > 0.99 * v_star).all()


@pytest.mark.parametrize("agent, kwargs, name", [
    (agents.dyna_q, dict(n_planning=-1), "n_planning"), (agents.dyna_q, dict(kappa=-0.1), "kappa"),
    (agents.dyna_q, dict(budget=0), "budget"), (agents.dyna_q, dict(seeds=[]), "seeds"),
    (agents.dyna_q, dict(alpha=2.0), "alpha"), (agents.prioritized_sweeping, dict(n_planning=0), "n_planning"),
    (agents.prioritized_sweeping, dict(theta=-1.0), "theta"), (agents.prioritized_sweeping, dict(gamma=1.0), "gamma"),
    (agents.r_max, dict(optimistic_reward=0.0), "optimistic_reward"), (agents.r_max, dict(m=0), "m"),
    (agents.r_max, dict(sweeps=0), "sweeps"),
    (agents.r_max, dict(gamma=1.0), "gamma"), (agents.r_max, dict(budget=-5), "budget"),
])
def test_bad_arguments_raise(small_mdp, agent, kwargs, name):
    args = dict(mdp=small_mdp, budget=100, seeds=[0]) | kwargs
    with pytest.raises(ValueError, match=name):
        agent(**args)


def test_r_max_rejects_bad_probabilities():
    model = types.SimpleNamespace(P=np.full((2, 2, 2), 0.7), R=np.zeros((2, 2)), start=0)
    with pytest.raises(ValueError, match="mdp.P"):
        agents.r_max(model, 10, seeds=[0])


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from crawlerlib.agents import _heap  # noqa: E402


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 9), st.floats(0.001, 100.0)), min_size=1, max_size=200))
def test_heap_pops_live_pairs_by_priority(pushes):
    prio, item, queued = _heap.new_heap(10)
    prio, item = prio[:12], item[:12]  # a tiny capacity forces rebuilds
    size = 0
    best = {}
    for pair, priority in pushes:
        size = _heap.push(prio, item, size, queued, pair, priority)
        best[pair] = max(best.get(pair, 0.0), priority)
    popped = []
    while True:
        pair, size = _heap.pop(prio, item, size, queued)
        if pair < 0:
            break
        popped.append(pair)
    assert sorted(popped) == sorted(best)  # every queued pair exactly once
    assert [best[p] for p in popped] == sorted(best.values(), reverse=True)


def test_r_max_records_when_pairs_become_known(small_mdp):
    runs = agents.r_max(small_mdp, 500, seeds=[0], m=2)
    known_at, known = runs.model["known_at"][0], runs.model["known"][0]
    assert ((known_at > 0) == known).all() and known_at.max() <= 500
    # a pair becomes known on its m-th visit, so at least m steps in
    assert known_at[known].min() >= 2
    states = runs.model["states"][0]
    assert states[0] == small_mdp.start and (np.diff(states) != 0).any()


def test_optimistic_model_needs_r_max_runs_with_m_1(small_mdp):
    with pytest.raises(ValueError, match="R-MAX"):
        agents.optimistic_model(agents.dyna_q(small_mdp, 10, seeds=[0]))
    with pytest.raises(ValueError, match="m=2"):
        agents.optimistic_model(agents.r_max(small_mdp, 10, seeds=[0], m=2))


def _optimistic_q(V, known, outcomes, reward_mean, gamma, v_max, x, a):
    """R-MAX's Q̂(x, a): V_max if the pair is unknown, else its mean reward plus γ times the mean V of its outcomes."""
    if not known[x, a]:
        return v_max
    if outcomes.shape[2] == 1:
        return reward_mean[x, a] + gamma * V[outcomes[x, a, 0]]
    return reward_mean[x, a] + gamma * sum(V[y] for y in outcomes[x, a]) / outcomes.shape[2]


def _full_sweeps(V, known, outcomes, reward_mean, gamma, v_max, n_sweeps, tol):
    """R-MAX's K in-place sweeps as the textbook writes them: every state, every action, in order."""
    n_states, n_actions, _ = outcomes.shape
    for _ in range(n_sweeps):
        residual = 0.0
        for x in range(n_states):
            best = max(_optimistic_q(V, known, outcomes, reward_mean, gamma, v_max, x, a) for a in range(n_actions))
            residual = max(residual, abs(best - V[x]))
            V[x] = best
        if residual < tol:
            break


@pytest.mark.parametrize("m", [1, 3])
def test_r_max_sweeps_of_the_stale_states_are_full_sweeps(m):
    """The kernel recomputes only the states with a known pair whose inputs changed; as pairs become known one
    by one, with K sweeps after each, that gives bit for bit the V (and the early stops) of sweeping every state."""
    from crawlerlib.agents.rmax import _add_predecessor, _insert_sorted, _sweeps

    rng = np.random.default_rng(m)
    n_states, n_actions, gamma, v_max = 24, 4, 0.95, 1.0 / (1 - 0.95)
    outcomes = rng.integers(0, n_states, (n_states, n_actions, m))
    outcomes[rng.random((n_states, n_actions)) < 0.2, 0] = 0  # a state with many predecessors
    reward_mean = rng.normal(size=(n_states, n_actions))
    for n_sweeps, tol in ((1, 0.0), (5, 0.0), (60, 1e-6)):
        known = np.zeros((n_states, n_actions), dtype=bool)
        V_kernel, V_full = np.full(n_states, v_max), np.full(n_states, v_max)
        active, n_active = np.empty(n_states, dtype=np.int64), 0
        stale = np.zeros(n_states, dtype=bool)
        first, nxt = np.full(n_states, -1, dtype=np.int64), np.full(n_states * n_actions * m, -1, dtype=np.int64)
        stop = np.zeros(1, dtype=np.int64)
        for pair in rng.permutation(n_states * n_actions)[:60]:  # pairs become known in a random order
            s, a = divmod(int(pair), n_actions)
            known[s, a] = True
            if known[s].sum() == 1:
                n_active = _insert_sorted(active, n_active, s)
            stale[s] = True
            _add_predecessor(first, nxt, outcomes, s, a)
            _sweeps(V_kernel, known, outcomes, reward_mean, m, gamma, v_max, n_sweeps, tol, stop, active, n_active,
                    stale, first, nxt)
            _full_sweeps(V_full, known, outcomes, reward_mean, gamma, v_max, n_sweeps, tol)
            assert np.array_equal(V_kernel, V_full)
        assert np.array_equal(active[:n_active], np.flatnonzero(known.any(axis=1)))
