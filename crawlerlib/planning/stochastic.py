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
from scipy.sparse import csgraph

from .. import _validate
from ..mdp import CrawlerMDP
from ..tables import policy_array, tables
from . import linear

#: the attribute names of an MDP's outcome tables
OUTCOME_TABLES = ("successors", "probabilities", "outcome_rewards")


def outcome_tables(mdp) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(successors, probabilities, rewards)``, each (n_states, n_actions, K), of ``mdp``: the one
    stochastic model that the planners and the agents read.

    ``mdp`` gives them as outcome tables (``successors``, ``probabilities``, ``outcome_rewards``, as
    :class:`~crawlerlib.mdp.CrawlerMDP` does), as a dense ``P`` of shape (n_states, n_actions, n_states)
    beside ``R`` (outcome k is the next state k, with the pair's reward), or as ``T`` and ``R`` alone
    (K = 1). Checked before any solver or learner starts: K ≥ 1 outcomes per pair, integer next states that
    are states, probabilities ≥ 0 that sum to 1, finite rewards.
    """
    if all(hasattr(mdp, name) for name in OUTCOME_TABLES):
        T, _ = tables(mdp)
        nxt, prob, rew = (np.asarray(getattr(mdp, name)) for name in OUTCOME_TABLES)
        names, shape = ("successors", "probabilities", "outcome_rewards"), T.shape
    elif getattr(mdp, "P", None) is not None:
        R = np.asarray(getattr(mdp, "R", None))
        if R.ndim != 2 or R.shape[0] < 1 or R.shape[1] < 1:
            raise ValueError(f"mdp.R of shape {R.shape} is invalid: expected (n_states, n_actions) rewards beside mdp.P")
        prob, shape = np.asarray(mdp.P), R.shape
        if prob.shape != shape + (shape[0],):
            raise ValueError(f"mdp.P of shape {prob.shape} is invalid: expected (n_states, n_actions, n_states) = "
                             f"{shape + (shape[0],)} probabilities")
        nxt = np.broadcast_to(np.arange(shape[0]), prob.shape)
        rew = np.broadcast_to(R[:, :, None], prob.shape) if np.issubdtype(R.dtype, np.number) else R
        names = ("successors", "P", "R")
    else:
        T, R = tables(mdp)
        if getattr(mdp, "slip", 0.0) != 0.0:  # a slip with no tables to say where it goes
            raise ValueError(f"mdp.slip={mdp.slip!r} is invalid without outcome tables: give the model "
                             f"{', '.join(OUTCOME_TABLES)} (as CrawlerMDP does), or a dense P")
        return T[:, :, None], np.ones(T.shape + (1,)), R[:, :, None]
    if not (nxt.shape == prob.shape == rew.shape) or nxt.ndim != 3 or nxt.shape[:2] != shape or nxt.shape[2] < 1:
        raise ValueError(f"mdp's outcome tables of shapes {nxt.shape}, {prob.shape}, {rew.shape} are invalid: "
                         f"expected (n_states, n_actions, K) with (n_states, n_actions) = {shape} and K >= 1")
    if nxt.dtype == np.bool_ or not np.issubdtype(nxt.dtype, np.integer):  # 1.7 is not a state
        raise ValueError(f"mdp.successors of dtype {nxt.dtype} is invalid: expected integer next states")
    for name, table in ((names[1], prob), (names[2], rew)):
        if not np.issubdtype(table.dtype, np.number) or np.issubdtype(table.dtype, np.complexfloating):
            raise ValueError(f"mdp.{name} of dtype {table.dtype} is invalid: expected real numbers")
    nxt, prob, rew = (np.ascontiguousarray(table, dtype=dtype)
                      for table, dtype in ((nxt, np.int64), (prob, np.float64), (rew, np.float64)))
    if nxt.min() < 0 or nxt.max() >= shape[0]:
        raise ValueError(f"mdp.successors is invalid: next states must lie in [0, {shape[0] - 1}]")
    if not np.isfinite(prob).all() or (prob < 0).any() or not np.allclose(prob.sum(axis=2), 1.0):
        raise ValueError(f"mdp.{names[1]} is invalid: each pair's probabilities must be >= 0 and sum to 1")
    if not np.isfinite(rew).all():
        raise ValueError(f"mdp.{names[2]} is invalid: every reward must be a finite number (found NaN or infinity)")
    return nxt, prob, rew


def is_stochastic(mdp) -> bool:
    """Whether a pair of ``mdp`` can have two different outcomes: a crawler with ``slip`` > 0, or outcome
    tables (or a dense ``P``) in which two outcomes of positive probability differ in next state or reward."""
    if isinstance(mdp, CrawlerMDP):
        return mdp.slip > 0
    if getattr(mdp, "slip", 0.0) != 0.0:
        return _validate.real("mdp.slip", mdp.slip, low=0.0, high=1.0, high_open=True) > 0
    if not all(hasattr(mdp, name) for name in OUTCOME_TABLES) and getattr(mdp, "P", None) is None:
        return False
    nxt, prob, rew = outcome_tables(mdp)
    T, R = _likeliest(nxt, prob, rew)  # an outcome of positive probability, to compare the others with
    differs = (nxt != T[:, :, None]) | (rew != R[:, :, None])
    return bool((differs & (prob > 0)).any())


def sampled_outcomes(mdp) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`outcome_tables` as a learner samples them: one outcome per pair (K = 1, so no random number
    is drawn for a step) when ``mdp`` is not :func:`is_stochastic`; then the tables are ``T`` and ``R``."""
    if not is_stochastic(mdp):
        T, R = tables(mdp) if getattr(mdp, "P", None) is None else _likeliest(*outcome_tables(mdp))
        return T[:, :, None], np.ones(T.shape + (1,)), R[:, :, None]
    return outcome_tables(mdp)


def _likeliest(nxt, prob, rew) -> tuple[np.ndarray, np.ndarray]:
    """``(T, R)`` of each pair's likeliest outcome (of a deterministic MDP: its one outcome)."""
    k = prob.argmax(axis=2)[:, :, None]
    return np.take_along_axis(nxt, k, axis=2)[:, :, 0], np.take_along_axis(rew, k, axis=2)[:, :, 0]


def deterministic_tables(mdp, planner: str) -> tuple[np.ndarray, np.ndarray]:
    """``tables(mdp)`` for a planner that assumes one outcome per move; a stochastic ``mdp`` is refused."""
    T, R = tables(mdp)
    if is_stochastic(mdp):
        raise ValueError(f"mdp={mdp!r} is invalid for {planner}: its moves can slip (more than one outcome per pair), "
                         f"and {planner} plans for one outcome per move; use crawlerlib.planning.stochastic "
                         "(expected_value_iteration, policy_values_exact, average_reward)")
    return T, R


def _check_weakly_communicating(nxt, prob) -> None:
    """Refuse an MDP whose optimal gain may differ from state to state (:func:`average_reward` needs it to be
    one number). Accepted: a weakly communicating MDP, with one closed class of states and no set of other
    states in which some policy could stay for ever."""
    n = nxt.shape[0]
    possible = prob > 0
    rows = np.broadcast_to(np.arange(n)[:, None, None], nxt.shape)[possible]
    cols = nxt[possible]
    graph = sparse.csr_matrix((np.ones(rows.size), (rows, cols)), shape=(n, n))
    n_classes, label = csgraph.connected_components(graph, directed=True, connection="strong")
    if n_classes == 1:  # communicating: every state reaches every other
        return
    leaves = np.zeros(n_classes, dtype=bool)
    leaves[label[rows[label[rows] != label[cols]]]] = True
    closed = np.flatnonzero(~leaves)
    if len(closed) > 1:
        examples = [int(np.flatnonzero(label == c)[0]) for c in closed[:2]]
        raise ValueError(f"mdp is invalid for average_reward: it has {len(closed)} closed classes of states (states "
                         f"{examples[0]} and {examples[1]} can never reach each other), so its optimal gain differs from "
                         "state to state; average_reward needs a communicating MDP (every state reaches every other)")
    # the states outside the closed class must be transient under every policy: the largest set of them in
    # which some action keeps every outcome inside the set, shrunk to a fixed point, must be empty
    inside = label != closed[0]
    while True:
        kept = inside & (inside[nxt] | ~possible).all(axis=2).any(axis=1)
        if (kept == inside).all():
            break
        inside = kept
    if inside.any():
        raise ValueError(f"mdp is invalid for average_reward: a policy can stay for ever in states outside its closed "
                         f"class (state {int(np.flatnonzero(inside)[0])}, for one), so its optimal gain can differ from "
                         "state to state; average_reward needs a communicating MDP (every state reaches every other)")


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
    """V^π by a direct linear solve of (I − γ P_π) V = r_π (banded elimination, :mod:`.linear`)."""
    nxt, prob, rew = outcome_tables(mdp)
    policy = policy_array(policy, *nxt.shape[:2])
    gamma = _validate.gamma(gamma)
    P, r = _policy_chain(nxt, prob, rew, policy)
    n, coo = nxt.shape[0], P.tocoo()  # (I − γ P) V = r: row diagonally dominant, banded on the crawler
    return linear.solve(n, np.r_[np.arange(n), coo.row], np.r_[np.arange(n), coo.col], np.r_[np.ones(n), -gamma * coo.data], r)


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
    Needs the optimal gain to be one number: the MDP must be communicating (every state reaches every
    other, as the crawler's do) or at least weakly communicating; another MDP is refused before iterating.
    """
    nxt, prob, rew = outcome_tables(mdp)
    tol = _validate.real("tol", tol, low=0.0, low_open=True)
    # τ = 1 is no transform at all: on a periodic chain (the crawler's) the iteration would never settle
    tau = _validate.real("tau", tau, low=0.0, high=1.0, low_open=True, high_open=True)
    max_iter = _validate.positive_int("max_iter", max_iter)
    _check_weakly_communicating(nxt, prob)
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
