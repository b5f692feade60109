"""The one stochastic model: outcome tables that the planners and every agent read and sample."""

import types

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, agents
from crawlerlib.agents._core import sampled_outcome
from crawlerlib.planning import stochastic
from crawlerlib.rng import seed_states


def _as_tables(mdp):
    """The same MDP as a plain object that has only outcome tables (no slip, not a CrawlerMDP)."""
    return types.SimpleNamespace(T=mdp.T, R=mdp.R, start=mdp.start, successors=mdp.successors,
                                 probabilities=mdp.probabilities, outcome_rewards=mdp.outcome_rewards)


def _coin_mdp(p):
    """Two states, two actions: action 0 in state 0 reaches state 1 (reward 1) with probability ``p``, else it
    stays (reward 0); every other pair returns to state 0 with reward 0."""
    successors = np.zeros((2, 2, 2), dtype=np.int64)
    successors[0, 0] = [0, 1]
    probabilities = np.zeros((2, 2, 2))
    probabilities[..., 0] = 1.0
    probabilities[0, 0] = [1 - p, p]
    rewards = np.zeros((2, 2, 2))
    rewards[0, 0, 1] = 1.0
    return types.SimpleNamespace(T=successors[:, :, 0].copy(), R=np.zeros((2, 2)), start=0, successors=successors,
                                 probabilities=probabilities, outcome_rewards=rewards)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(0.05, 1.0), min_size=2, max_size=5), st.integers(0, 2**31))
def test_sampled_outcome_draws_each_outcome_at_its_probability(weights, seed):
    prob = np.array(weights) / np.sum(weights)
    table = prob[None, None, :].copy()
    rng = seed_states([seed])[0]
    draws = np.array([sampled_outcome(table, 0, 0, rng) for _ in range(4000)])
    freq = np.bincount(draws, minlength=len(prob)) / len(draws)
    assert np.abs(freq - prob).max() < 0.05  # 4000 draws: a standard error below 0.008


def test_one_outcome_draws_no_random_number_and_a_slip_is_u_below_slip():
    rng, copy = seed_states([3])[0], seed_states([3])[0]
    assert sampled_outcome(np.ones((1, 1, 1)), 0, 0, rng) == 0 and np.array_equal(rng, copy)
    # a crawler's two outcomes (carried out, slipped): the slip happens exactly when the one uniform is below slip
    table = np.array([[[0.8, 0.2]]])
    picks = [sampled_outcome(table, 0, 0, rng) for _ in range(2000)]
    from crawlerlib.rng import uniform
    expected = [int(uniform(copy) < 0.2) for _ in range(2000)]
    assert picks == expected


@pytest.mark.parametrize("agent, kwargs", [(agents.q_learning, {}), (agents.dyna_q, dict(n_planning=5)),
                                           (agents.r_max, dict(m=2))])
def test_an_mdp_given_by_its_outcome_tables_learns_the_same_numbers_as_the_slippery_crawler(agent, kwargs):
    crawler = CrawlerMDP(9, 13, slip=0.2)
    a, b = agent(crawler, 3000, [0, 1], **kwargs), agent(_as_tables(crawler), 3000, [0, 1], **kwargs)
    assert np.array_equal(a.rewards, b.rewards) and np.array_equal(a.Q, b.Q)


@pytest.mark.parametrize("agent", [agents.q_learning, agents.dyna_q, agents.r_max])
def test_the_learners_sample_outcome_tables_of_any_mdp(agent):
    """A stochastic MDP that is not a crawler: the step's reward is 1 exactly when the coin of probability 0.3 falls."""
    runs = agent(_coin_mdp(0.3), 20_000, [0], **({"epsilon": 1.0} if agent is not agents.r_max else {"m": 50}))
    tried = runs.visits[0, 0, 0] if agent is not agents.r_max else None
    paid = runs.rewards[0].sum()
    if tried is not None:
        assert abs(paid / tried - 0.3) < 0.03
    assert set(np.unique(runs.rewards[0])) <= {0.0, 1.0} and paid > 0


@pytest.mark.parametrize("agent, kwargs", [(agents.replay_q_learning, {}), (agents.prioritized_sweeping, {}),
                                           (agents.dqn, dict(features="one_hot"))])
def test_a_model_of_one_outcome_per_pair_refuses_stochastic_outcome_tables(agent, kwargs):
    with pytest.raises(ValueError, match="more than one outcome per pair"):
        agent(_coin_mdp(0.3), 100, [0], **kwargs)
    agent(_coin_mdp(0.0), 100, [0], **kwargs)  # the same tables with a sure coin are deterministic: accepted


def test_a_slip_without_tables_to_say_where_it_goes_is_refused():
    mdp = CrawlerMDP(5, 7)
    model = types.SimpleNamespace(T=mdp.T, R=mdp.R, start=mdp.start, slip=0.2)
    with pytest.raises(ValueError, match=r"mdp.slip=0.2 is invalid without outcome tables"):
        agents.q_learning(model, 100, [0])


def test_a_dense_P_is_read_as_outcome_tables_by_planners_and_learners():
    coin = _coin_mdp(0.3)
    P = np.zeros((2, 2, 2))
    P[0, 0] = [0.7, 0.3]
    P[0, 1, 0] = P[1, 0, 0] = P[1, 1, 0] = 1.0
    dense = types.SimpleNamespace(P=P, R=np.array([[0.3, 0.0], [0.0, 0.0]]), start=0)
    nxt, prob, rew = stochastic.outcome_tables(dense)
    assert nxt.shape == (2, 2, 2) and np.array_equal(prob, P) and stochastic.is_stochastic(dense)
    # the expected reward of the pair is the same in both forms, so the planners agree
    expected = (prob * rew).sum(axis=2)
    c_nxt, c_prob, c_rew = stochastic.outcome_tables(coin)
    assert np.allclose(expected, (c_prob * c_rew).sum(axis=2))
    v_dense = stochastic.expected_value_iteration(dense, gamma=0.9).V
    v_coin = stochastic.expected_value_iteration(coin, gamma=0.9).V
    assert np.allclose(v_dense, v_coin)
    one_hot = types.SimpleNamespace(P=np.eye(2)[[[0, 1], [0, 0]]], R=np.zeros((2, 2)), start=0)
    assert not stochastic.is_stochastic(one_hot)
    assert stochastic.sampled_outcomes(one_hot)[0].shape == (2, 2, 1)  # deterministic: one outcome, no dice
