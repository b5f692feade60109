"""REINFORCE and PPO (appendix A2's agents): gradients against finite differences, PPO's clipping
case by case, GAE against its definition, and the agents on small crawlers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from crawlerlib import CrawlerMDP, metrics
from crawlerlib.agents import policy_gradient as pg
from crawlerlib.elementary import fast_exp

RNG = np.random.default_rng(0)
PHI = RNG.normal(size=(12, 5))
ACTIONS = RNG.integers(0, 4, 12)


def _numeric_gradient(f, theta, h=1e-6):
    g = np.zeros_like(theta)
    for idx in np.ndindex(theta.shape):
        up, down = theta.copy(), theta.copy()
        up[idx] += h
        down[idx] -= h
        g[idx] = (f(up) - f(down)) / (2 * h)
    return g


def test_the_log_policy_gradient_matches_finite_differences():
    theta = RNG.normal(size=(5, 4))
    for s, a in [(0, 1), (3, 0), (7, 3)]:
        numeric = _numeric_gradient(lambda t, s=s, a=a: np.log(pg.policy_probabilities(t, PHI[s][None])[0, a]), theta)
        assert np.allclose(pg.log_policy_gradient(theta, PHI[s], a), numeric, atol=1e-7)


def test_the_reinforce_gradient_is_the_gradient_of_its_surrogate():
    theta, G, b = RNG.normal(size=(5, 4)), RNG.normal(size=12), RNG.normal(size=12)

    def surrogate(t):
        p = pg.policy_probabilities(t, PHI)
        return np.mean(np.log(p[np.arange(12), ACTIONS]) * (G - b))

    assert np.allclose(pg.reinforce_gradient(theta, PHI, ACTIONS, G, b), _numeric_gradient(surrogate, theta), atol=1e-7)


def test_the_ppo_gradient_matches_finite_differences_away_from_the_clip_edges():
    theta_old = RNG.normal(size=(5, 4))
    old = np.log(pg.policy_probabilities(theta_old, PHI)[np.arange(12), ACTIONS])
    theta = theta_old + 0.3 * RNG.normal(size=(5, 4))  # some ratios inside, some outside the clip range
    A = RNG.normal(size=12)
    grad = pg.ppo_gradient(theta, old, PHI, ACTIONS, A, clip=0.2)
    numeric = _numeric_gradient(lambda t: pg.ppo_objective(t, old, PHI, ACTIONS, A, clip=0.2), theta)
    assert np.allclose(grad, numeric, atol=1e-6)


def test_ppo_clipping_behaves_as_its_formula():
    phi = np.eye(2)
    theta = np.zeros((2, 2))                      # π = (½, ½) in both states
    actions = np.array([0, 0])
    A = np.array([1.0, -1.0])
    # ratio 2 on a positive advantage: clipped at 1 + ε, no gradient; ratio 2 on a negative one: unclipped
    old = np.log(np.array([0.25, 0.25]))
    assert pg.ppo_objective(theta, old, phi, actions, A, clip=0.2) == pytest.approx((1.2 * 1.0 + 2.0 * -1.0) / 2)
    g = pg.ppo_gradient(theta, old, phi, actions, A, clip=0.2)
    assert np.allclose(g[0], 0.0) and not np.allclose(g[1], 0.0)
    # ratio ½ on a negative advantage: clipped at 1 − ε, no gradient; on a positive one: unclipped
    old = np.log(np.array([1.0, 1.0]))
    A = np.array([-1.0, 1.0])
    assert pg.ppo_objective(theta, old, phi, actions, A, clip=0.2) == pytest.approx((0.8 * -1.0 + 0.5 * 1.0) / 2)
    g = pg.ppo_gradient(theta, old, phi, actions, A, clip=0.2)
    assert np.allclose(g[0], 0.0) and not np.allclose(g[1], 0.0)
    # inside the range the surrogate is ρA itself
    old = np.log(np.array([0.5, 0.5]))
    assert pg.ppo_objective(theta, old, phi, actions, np.array([2.0, 3.0])) == pytest.approx(2.5)


def test_gae_is_its_definition_and_lambda_one_gives_returns_minus_values():
    r, v, gamma, lam = RNG.normal(size=6), RNG.normal(size=6), 0.9, 0.7
    nxt = 0.4
    deltas = r + gamma * np.r_[v[1:], nxt] - v
    direct = [sum((gamma * lam) ** k * deltas[t + k] for k in range(6 - t)) for t in range(6)]
    assert np.allclose(pg.advantages_gae(r, v, nxt, gamma, lam), direct)
    returns = pg.discounted_returns(np.r_[r[:-1], r[-1] + gamma * nxt], gamma)
    assert np.allclose(pg.advantages_gae(r, v, nxt, gamma, 1.0), returns - v)


def test_the_agents_are_reproducible_and_learn_to_move_on_a_small_crawler():
    mdp = CrawlerMDP(5, 7)
    for agent in (pg.reinforce, pg.ppo):
        a = agent(mdp, 6000, seeds=[0, 1])
        b = agent(mdp, 6000, seeds=[1])
        assert np.array_equal(a.rewards[1], b.rewards[0]) and a.Q.shape == (2, mdp.n_states, 4)
        early, late = metrics.mean_velocity(a.rewards[:, :1000]), metrics.mean_velocity(a.rewards[:, -1000:])
        assert (late > early).all(), (agent.__name__, early, late)
    angles = pg.policy_features(CrawlerMDP(9, 13), "angles")
    assert angles.shape == (117, 36) and np.allclose(angles.max(), 1.0, atol=0.2)


@pytest.mark.parametrize("kwargs, name", [(dict(features="pixels"), "features"), (dict(horizon=1), "horizon"),
                                          (dict(lr=0.0), "lr"), (dict(gamma=1.0), "gamma"), (dict(seeds=[0, 0]), "seeds")])
def test_bad_arguments_raise(kwargs, name):
    call = dict(mdp=CrawlerMDP(5, 7), budget=500, seeds=[0]) | kwargs
    with pytest.raises(ValueError, match=name):
        pg.reinforce(**call)
    with pytest.raises(ValueError, match="clip"):
        pg.ppo(CrawlerMDP(5, 7), 500, [0], clip=1.5)
    with pytest.raises(ValueError, match="slip"):
        pg.ppo(CrawlerMDP(5, 7, slip=0.1), 500, [0])


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 40), st.integers(1, 7), st.floats(0.0, 1.0), st.floats(-30.0, 30.0), st.integers(0, 2**32 - 1))
def test_the_jitted_pieces_give_the_bits_of_their_numpy_formulas(n, n_actions, gamma, scale, seed):
    """The softmax, the returns and GAE run as jitted loops; each is the formula it replaced, bit for bit
    (so the course's policy-gradient runs did not move), on rows of fewer than 8 actions."""
    rng = np.random.default_rng(seed)
    phi, theta = rng.normal(size=(n, 5)), scale * rng.normal(size=(5, n_actions))
    logits = pg.features_times(phi, theta)
    e = fast_exp(logits - logits.max(axis=-1, keepdims=True))
    assert np.array_equal(pg.policy_probabilities(theta, phi), e / e.sum(axis=-1, keepdims=True))
    rewards, values = rng.normal(size=n), rng.normal(size=n)
    G, running = np.zeros(n), 0.0
    for t in range(n - 1, -1, -1):
        running = rewards[t] + gamma * running
        G[t] = running
    assert np.array_equal(pg.discounted_returns(rewards, gamma), G)
    deltas = rewards + gamma * np.r_[values[1:], 0.5] - values
    A, running = np.zeros(n), 0.0
    for t in range(n - 1, -1, -1):
        running = deltas[t] + gamma * 0.9 * running
        A[t] = running
    assert np.array_equal(pg.advantages_gae(rewards, values, 0.5, gamma, 0.9), A)


def test_a_nan_logit_makes_its_row_nan_and_a_one_dimensional_theta_is_refused():
    theta = np.array([[0.0, np.nan, 1.0], [1.0, 2.0, 3.0]])  # the NaN reaches every row (0 · NaN is NaN)
    assert np.isnan(pg.policy_probabilities(theta, np.array([[1.0, 0.0], [0.0, 1.0]]))).all()
    with pytest.raises(ValueError, match="theta of shape"):
        pg.policy_probabilities(np.ones(2), np.ones((3, 2)))
