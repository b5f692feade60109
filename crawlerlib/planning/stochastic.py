"""Planning in expectation, for MDPs whose moves can slip (appendix A1).

A stochastic MDP here is given by *outcome tables*: for each pair (s, a), K possible outcomes
with next state ``successors[s, a, k]``, probability ``probabilities[s, a, k]`` and reward
``rewards[s, a, k]``. ``CrawlerMDP(..., slip=p)`` has K = 2 (the move, or the slip); a
deterministic MDP is the case K = 1.

* :func:`expected_value_iteration`: V ← max_a Σ_k p_k (r_k + γ V(s'_k)), the discounted optimum;
* :func:`policy_values_exact`: V^π of a fixed policy by one linear solve, (I − γ P_π) V = r_π;
* :func:`average_reward`: the optimal long-run reward per step (the *gain*) by relative value
  iteration. Karp's maximum mean cycle (act 11) answers this only for deterministic moves: with
  a slip the agent cannot choose its cycle, it can only choose the odds, so the gain is an
  expectation over where the slips take it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import spsolve

from .. import _validate
from ..tables import policy_array, tables


def outcome_tables(mdp) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(successors, probabilities, rewards)``, each (n_states, n_actions, K), of ``mdp``."""
    if all(hasattr(mdp, name) for name in ("successors", "probabilities", "outcome_rewards")):
        T, _ = tables(mdp)
        nxt = np.asarray(mdp.successors, dtype=np.int64)
        prob = np.asarray(mdp.probabilities, dtype=np.float64)
        rew = np.asarray(mdp.outcome_rewards, dtype=np.float64)
        if not (nxt.shape == prob.shape == rew.shape) or nxt.shape[:2] != T.shape:
            raise ValueError(f"mdp's outcome tables of shapes {nxt.shape}, {prob.shape}, {rew.shape} are invalid: "
                             f"expected (n_states, n_actions, K) with (n_states, n_actions) = {T.shape}")
        if nxt.min() < 0 or nxt.max() >= T.shape[0] or (prob < 0).any() or not np.allclose(prob.sum(axis=2), 1.0):
            raise ValueError("mdp's outcome tables are invalid: next states must be states and probabilities must sum to 1")
        return nxt, prob, rew
    T, R = tables(mdp)
    return T[:, :, None], np.ones(T.shape + (1,)), R[:, :, None]


def _backup(V, nxt, prob, rew, gamma):
    """Q(s, a) = Σ_k p_k (r_k + γ V(s'_k)) for every pair at once."""
    return (prob * (rew + gamma * V[nxt])).sum(axis=2)


@dataclass(frozen=True)
class ExpectedValueIteration:
    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    iterations: int


def expected_value_iteration(mdp, gamma: float = 0.99, tol: float = 1e-8, max_iter: int = 100_000) -> ExpectedValueIteration:
    """Value iteration in expectation; the policy takes the lowest action index on ties."""
    nxt, prob, rew = outcome_tables(mdp)
    gamma = _validate.gamma(gamma)
    tol = _validate.real("tol", tol, low=0.0, low_open=True)
    max_iter = _validate.positive_int("max_iter", max_iter)
    V = np.zeros(nxt.shape[0])
    for k in range(1, max_iter + 1):
        Q = _backup(V, nxt, prob, rew, gamma)
        V_new = Q.max(axis=1)
        if np.abs(V_new - V).max() < tol:
            return ExpectedValueIteration(V_new, Q, Q.argmax(axis=1), k)
        V = V_new
    raise ValueError(f"max_iter={max_iter} is invalid: value iteration did not reach tol={tol} (raise it)")


def _policy_chain(nxt, prob, rew, policy):
    n = nxt.shape[0]
    rows = np.arange(n)
    nxt_p, prob_p = nxt[rows, policy], prob[rows, policy]
    P = sparse.csr_matrix((prob_p.ravel(), (np.repeat(rows, nxt.shape[2]), nxt_p.ravel())), shape=(n, n))
    return P, (prob_p * rew[rows, policy]).sum(axis=1)


def policy_values_exact(mdp, policy, gamma: float = 0.99) -> np.ndarray:
    """V^π by a direct (sparse) linear solve of (I − γ P_π) V = r_π."""
    nxt, prob, rew = outcome_tables(mdp)
    policy = policy_array(policy, *nxt.shape[:2])
    gamma = _validate.gamma(gamma)
    P, r = _policy_chain(nxt, prob, rew, policy)
    return np.atleast_1d(spsolve((sparse.identity(nxt.shape[0], format="csc") - gamma * P).tocsc(), r))


@dataclass(frozen=True)
class AverageReward:
    """The optimal gain (long-run reward per step), a bias vector h and a gain-optimal policy."""

    gain: float
    bias: np.ndarray
    policy: np.ndarray
    iterations: int


def average_reward(mdp, tol: float = 1e-10, tau: float = 0.5, max_iter: int = 200_000) -> AverageReward:
    """Relative value iteration with the aperiodicity transform.

    Iterate h ← T_τ h − (T_τ h)(s₀), where T_τ h = τ·max_a[r + P h] + (1 − τ)·h: the lazy chain
    (stay put with probability 1 − τ) has the same optimal policies, gain τ·g, and is aperiodic,
    so the iteration converges even on a deterministic cycle. Stops when the span of the change
    is below ``tol``; returns the gain g and a policy greedy in h (lowest index on ties).
    Assumes the MDP is communicating (every state can reach every other), as the crawler is.
    """
    nxt, prob, rew = outcome_tables(mdp)
    tol = _validate.real("tol", tol, low=0.0, low_open=True)
    tau = _validate.real("tau", tau, low=0.0, high=1.0, low_open=True)
    max_iter = _validate.positive_int("max_iter", max_iter)
    h = np.zeros(nxt.shape[0])
    for k in range(1, max_iter + 1):
        Q = _backup(h, nxt, prob, rew, 1.0)
        Th = tau * Q.max(axis=1) + (1 - tau) * h
        diff = Th - h
        if diff.max() - diff.min() < tol:
            gain = float((diff.max() + diff.min()) / 2) / tau
            return AverageReward(gain, h - h[0], Q.argmax(axis=1), k)
        h = Th - Th[0]
    raise ValueError(f"max_iter={max_iter} is invalid: relative value iteration did not reach tol={tol} (raise it)")
