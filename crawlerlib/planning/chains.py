"""The long-run velocity of a greedy policy that breaks ties at random: a Markov chain.

Every learning agent of the course breaks greedy ties uniformly at random. Its final greedy
policy is therefore not one path but a Markov chain over states: in ``s`` it takes each
maximal action with probability 1 / (number of maximal actions). From the start state the
chain reaches one of its closed classes (bottom strongly connected components) and stays
there, earning that class's stationary mean reward. So the exact long-run velocity is

    greedy_v = Σ_C  P(reach C from start) · Σ_{s∈C} π_C(s) · r̄(s),

with π_C the class's stationary distribution and r̄(s) the mean reward of the maximal actions
of s. No seed, no rollout: an exact number. With no ties the chain is one path into one cycle
and this is that cycle's mean reward.
"""

from __future__ import annotations

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from .._numba import jit
from ..products import dot
from . import linear


@jit
def _reachable(T, maximal, start):
    """States reachable from ``start`` along maximal actions, in discovery order, and whether any has a tie."""
    n_states, n_actions = T.shape
    seen = np.zeros(n_states, dtype=np.bool_)
    order = np.empty(n_states, dtype=np.int64)
    seen[start] = True
    order[0] = start
    head, tail, tie = 0, 1, False
    while head < tail:
        s = order[head]
        head += 1
        k = 0
        for a in range(n_actions):
            if maximal[s, a]:
                k += 1
                nxt = T[s, a]
                if not seen[nxt]:
                    seen[nxt] = True
                    order[tail] = nxt
                    tail += 1
        if k > 1:
            tie = True
    return order[:tail], tie


def _stationary(P):
    """Stationary distribution of an irreducible chain (sparse P, states in index order).

    With π_0 = 1, the other entries solve x_j − Σ_{i≥1} x_i P_ij = P_0j: the matrix (I − P without
    state 0)ᵀ, column diagonally dominant, so :func:`.linear.solve` needs no pivoting; then π is
    normalised.
    """
    n = P.shape[0]
    if n == 1:
        return np.ones(1)
    coo = P.tocoo()
    inner = (coo.row > 0) & (coo.col > 0)
    rows = np.r_[np.arange(n - 1), coo.col[inner] - 1]  # the transpose: equation j holds P_ij
    cols = np.r_[np.arange(n - 1), coo.row[inner] - 1]
    vals = np.r_[np.ones(n - 1), -coo.data[inner]]
    rhs = np.zeros(n - 1)
    first = (coo.row == 0) & (coo.col > 0)
    np.add.at(rhs, coo.col[first] - 1, coo.data[first])  # P_0j
    x = np.r_[1.0, linear.solve(n - 1, rows, cols, vals, rhs)]
    return x / sum(x.tolist())


def tied_greedy_velocity(T, R, Q, start: int) -> float:
    """Exact long-run mean reward from ``start`` of the random-tie greedy policy of ``Q``.

    ``T`` (int) and ``R`` are the deterministic tables, ``Q`` a float table of the same shape.
    The public, validated entry point is :func:`crawlerlib.metrics.greedy_velocity`.
    """
    maximal = Q == Q.max(axis=1, keepdims=True)
    states, tie = _reachable(T, maximal, start)
    if not tie:  # one path into one cycle: follow it
        policy = np.argmax(maximal, axis=1)
        s, first_seen, path = start, {}, []
        while s not in first_seen:
            first_seen[s] = len(path)
            path.append(s)
            s = int(T[s, policy[s]])
        cycle = np.array(path[first_seen[s]:])
        return float(R[cycle, policy[cycle]].mean())
    states = np.sort(states)  # in index order, the chain's matrices are banded (see .linear)
    start_position = int(np.searchsorted(states, start))
    index = np.full(T.shape[0], -1, dtype=np.int64)
    index[states] = np.arange(len(states))
    m = maximal[states]
    weight = m / m.sum(axis=1, keepdims=True)
    rows, cols = np.nonzero(m)
    P = sparse.coo_matrix((weight[rows, cols], (rows, index[T[states][rows, cols]])), shape=(len(states),) * 2).tocsr()
    mean_reward = (weight * R[states]).sum(axis=1)
    return _long_run_reward(P, mean_reward, start_position)


def _long_run_reward(P, mean_reward, start: int) -> float:
    """The expected long-run reward per step, from state ``start``, of the chain ``P`` (sparse, over the
    states reachable from it, in index order so that its matrices are banded) that earns ``mean_reward[s]``
    in state ``s``: each closed class's stationary mean, weighted by the probability of reaching it."""
    n_classes, label = csgraph.connected_components(P, directed=True, connection="strong")
    coo = P.tocoo()
    leaves = np.zeros(n_classes, dtype=bool)
    leaves[label[coo.row[label[coo.row] != label[coo.col]]]] = True
    closed = [c for c in range(n_classes) if not leaves[c]]
    gain = np.zeros(P.shape[0])  # each closed class's mean reward, on its states
    for c in closed:
        members = np.flatnonzero(label == c)
        gain[members] = dot(_stationary(P[members][:, members]), mean_reward[members])
    in_closed = np.isin(label, closed)
    if in_closed[start]:  # the start state is recurrent
        return float(gain[start])
    # h = P_tt h + P_tc g over the transient states t: the expected limiting reward from each
    transient, recurrent = np.flatnonzero(~in_closed), np.flatnonzero(in_closed)
    inner = P[transient][:, transient].tocoo()
    b = linear.matvec(P[transient][:, recurrent], gain[recurrent])
    m = len(transient)  # (I − P_tt) h = b, row diagonally dominant
    h = linear.solve(m, np.r_[np.arange(m), inner.row], np.r_[np.arange(m), inner.col], np.r_[np.ones(m), -inner.data], b)
    return float(h[np.searchsorted(transient, start)])


def policy_velocity(successors, probabilities, rewards, weights, start: int) -> float:
    """Exact long-run mean reward from ``start`` of a stochastic policy on a stochastic MDP.

    The MDP is given by its outcome tables (each (n_states, n_actions, K): next state, probability and
    reward of outcome k, as :func:`crawlerlib.planning.stochastic.outcome_tables` returns them); the
    policy by ``weights`` (n_states, n_actions), the probability of each action in each state (rows
    sum to 1). In ``s`` the chain takes ``a`` with ``weights[s, a]`` and then outcome ``k`` with
    ``probabilities[s, a, k]``. For a deterministic MDP (K = 1) and the uniform weights of a Q-table's
    maximal actions this is :func:`tied_greedy_velocity`'s number.
    """
    nxt = np.asarray(successors, dtype=np.int64)
    prob = np.asarray(probabilities, dtype=np.float64)
    rew = np.asarray(rewards, dtype=np.float64)
    w = np.asarray(weights, dtype=np.float64)
    n_states, n_actions = w.shape
    joint = w[:, :, None] * prob  # P(a, k | s)
    s_idx, a_idx, k_idx = np.nonzero(joint > 0)
    full = sparse.coo_matrix((joint[s_idx, a_idx, k_idx], (s_idx, nxt[s_idx, a_idx, k_idx])),
                             shape=(n_states, n_states)).tocsr()
    states = np.sort(csgraph.breadth_first_order(full, start, directed=True, return_predecessors=False))
    P = full[states][:, states]
    mean_reward = (joint * rew).sum(axis=(1, 2))[states]
    return _long_run_reward(P.tocsr(), mean_reward, int(np.searchsorted(states, start)))
