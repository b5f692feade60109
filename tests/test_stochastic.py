"""The slippery floor (appendix A1): stochastic tables, planning in expectation, learners that slip."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, agents, physics, planning
from crawlerlib.planning import stochastic


@pytest.mark.parametrize("p", [0.0, 0.1, 0.5])
def test_slip_tables_are_stochastic_matrices_and_slip_zero_is_the_deterministic_crawler(p):
    firm, slippery = CrawlerMDP(5, 7), CrawlerMDP(5, 7, slip=p)
    assert np.array_equal(firm.T, slippery.T) and np.array_equal(firm.R, slippery.R)
    nxt, prob, rew = stochastic.outcome_tables(slippery)
    assert nxt.shape == prob.shape == rew.shape == (35, 4, 2)
    assert np.allclose(prob.sum(axis=2), 1.0) and (prob >= 0).all()
    assert np.array_equal(nxt[:, :, 1], firm.T[:, physics.SLIP_ACTION])
    assert np.allclose(slippery.expected_rewards, (1 - p) * firm.R + p * firm.R[:, physics.SLIP_ACTION])
    # the cycle of slips: arm up → hand up → arm down → hand down → arm up
    assert physics.SLIP_ACTION.tolist() == [physics.HAND_UP, physics.HAND_DOWN, physics.ARM_DOWN, physics.ARM_UP]


def test_a_firm_floor_plans_exactly_as_before():
    mdp = CrawlerMDP(9, 13)
    ev = stochastic.expected_value_iteration(mdp, gamma=0.95, tol=1e-10)
    vi = planning.value_iteration(mdp, gamma=0.95, tol=1e-10)
    assert np.allclose(ev.V, vi.V, atol=1e-8) and (ev.policy == vi.policy).all()
    assert stochastic.average_reward(mdp).gain == pytest.approx(planning.max_mean_cycle(mdp), abs=1e-8)


@pytest.mark.parametrize("p", [0.05, 0.2])
def test_value_iteration_in_expectation_agrees_with_a_linear_solve(p):
    mdp = CrawlerMDP(5, 7, slip=p)
    ev = stochastic.expected_value_iteration(mdp, gamma=0.9, tol=1e-12)
    assert np.allclose(stochastic.policy_values_exact(mdp, ev.policy, gamma=0.9), ev.V, atol=1e-8)
    random_policy = np.random.default_rng(0).integers(0, 4, mdp.n_states)
    V = stochastic.policy_values_exact(mdp, random_policy, gamma=0.9)
    nxt, prob, rew = stochastic.outcome_tables(mdp)
    rows = np.arange(mdp.n_states)
    backup = (prob[rows, random_policy] * (rew[rows, random_policy] + 0.9 * V[nxt[rows, random_policy]])).sum(axis=1)
    assert np.allclose(V, backup, atol=1e-10)  # the Bellman equation of the fixed policy


class RandomMDP:
    """A small random MDP with K outcomes per pair, in outcome-table form."""

    def __init__(self, n, m, k, rng):
        self.successors = rng.integers(0, n, (n, m, k))
        w = rng.random((n, m, k)) + 0.05
        self.probabilities = w / w.sum(axis=2, keepdims=True)
        self.outcome_rewards = rng.normal(size=(n, m, k))
        self.successors[:, 0, 0] = (np.arange(n) + 1) % n  # a cycle through every state: communicating
        self.T, self.R = self.successors[:, :, 0], self.outcome_rewards[:, :, 0]


def _gain_by_brute_force(mdp):
    """The best gain over every deterministic stationary policy, each by its chain's stationary law."""
    n, m, _ = mdp.successors.shape
    best = -np.inf
    for code in range(m ** n):
        policy = np.array([(code // m ** s) % m for s in range(n)])
        P = np.zeros((n, n))
        for s in range(n):
            np.add.at(P[s], mdp.successors[s, policy[s]], mdp.probabilities[s, policy[s]])
        r = (mdp.probabilities[np.arange(n), policy] * mdp.outcome_rewards[np.arange(n), policy]).sum(axis=1)
        # Cesàro limit of P^t from every start: the long-run average reward of each state, take the best start
        avg = np.linalg.matrix_power((np.eye(n) + P) / 2, 4096) @ r
        best = max(best, avg.max())
    return best


@settings(max_examples=15, deadline=None)
@given(st.integers(0, 10_000))
def test_the_average_reward_solver_matches_brute_force_on_small_random_mdps(seed):
    mdp = RandomMDP(4, 2, 2, np.random.default_rng(seed))
    assert stochastic.average_reward(mdp, tol=1e-12).gain == pytest.approx(_gain_by_brute_force(mdp), abs=1e-6)


def test_the_determinism_probe_detects_the_slip():
    firm = planning.determinism_probe(CrawlerMDP(5, 7), steps=20_000, seed=1)
    slippery = planning.determinism_probe(CrawlerMDP(5, 7, slip=0.1), steps=20_000, seed=1)
    assert firm.deterministic_fraction == 1.0 and firm.table_mismatches == 0
    assert slippery.deterministic_fraction < 0.5 and slippery.table_mismatches > 0


def test_the_learners_slip_and_a_firm_floor_changes_nothing():
    firm, slippery = CrawlerMDP(9, 13), CrawlerMDP(9, 13, slip=0.2)
    for agent, kwargs in [(agents.q_learning, {}), (agents.dyna_q, dict(n_planning=5)), (agents.r_max, dict(m=3))]:
        a = agent(firm, 3000, seeds=[1], **kwargs)
        b = agent(CrawlerMDP(9, 13, slip=0.0), 3000, seeds=[1], **kwargs)
        c = agent(slippery, 3000, seeds=[1], **kwargs)
        assert np.array_equal(a.rewards, b.rewards)
        assert not np.array_equal(a.rewards, c.rewards)
    # with slip, the rewards are those of the moves carried out: every step's reward is R of some move
    runs = agents.q_learning(slippery, 2000, seeds=[0])
    assert np.isin(np.round(runs.rewards[0], 12), np.round(slippery.R, 12)).all()


def test_a_walk_slips_at_the_floor_s_rate_into_the_next_move_of_the_cycle():
    mdp = CrawlerMDP(9, 13, slip=0.3)
    s, a, s2, _ = planning.random_walk(mdp, 50_000, seed=4)
    planned, slipped = mdp.T[s, a], mdp.T[s, physics.SLIP_ACTION[a]]
    differ = planned != slipped                       # only there can a slip be seen
    assert ((s2 == planned) | (s2 == slipped)).all()
    assert np.mean(s2[differ] == slipped[differ]) == pytest.approx(0.3, abs=0.015)


def test_agents_that_assume_one_outcome_refuse_a_slippery_floor():
    mdp = CrawlerMDP(5, 7, slip=0.1)
    for agent in (agents.prioritized_sweeping, agents.replay_q_learning):
        with pytest.raises(ValueError, match="slip"):
            agent(mdp, 100, seeds=[0])
    with pytest.raises(ValueError, match="slip"):
        agents.dqn(mdp, 100, seeds=[0], hidden=(4,), warmup=10)


def test_bad_slips_and_bad_arguments_raise():
    for bad in (-0.1, 1.0, np.nan, "0.1", None):
        with pytest.raises(ValueError, match="slip"):
            CrawlerMDP(5, 7, slip=bad)
    mdp = CrawlerMDP(5, 7, slip=0.1)
    with pytest.raises(ValueError, match="rng"):
        mdp.step(mdp.start, 0)
    assert mdp.step(mdp.start, 0, np.random.default_rng(0))[0] in mdp.successors[mdp.start, 0]
    with pytest.raises(ValueError, match="gamma"):
        stochastic.expected_value_iteration(mdp, gamma=1.0)
    with pytest.raises(ValueError, match="tau"):
        stochastic.average_reward(mdp, tau=0.0)
    with pytest.raises(ValueError, match="policy"):
        stochastic.policy_values_exact(mdp, np.full(mdp.n_states, 7))
