"""Karp's maximum mean cycle: the best long-run reward per step of any policy.

In a deterministic MDP every stationary policy ends up going round a cycle of the transition
graph, and its long-run velocity is that cycle's mean reward. So the undiscounted optimum v* is
the maximum mean weight over all cycles of the graph with an edge s → T(s, a) of weight R(s, a)
for every pair. Karp (1978) computes it exactly in O(V·E) time:

    D_0(v) = 0,   D_k(v) = max over edges u → v of D_{k−1}(u) + w(u, v)

(D_k(v) is the heaviest walk of exactly k edges ending at v, from anywhere), and then

    v* = max_v min_{0 ≤ k < n} (D_n(v) − D_k(v)) / (n − k).
"""

from __future__ import annotations

import numpy as np

from .. import _validate
from .._numba import jit
from .stochastic import deterministic_tables


@jit
def _karp_walks(T, R, D, k_from, k_to):
    """Rows ``k_from … k_to − 1`` of D: D_k(v), the heaviest walk of exactly k edges ending at v."""
    n, n_actions = T.shape
    for k in range(k_from, k_to):
        for u in range(n):
            if D[k - 1, u] == -np.inf:
                continue
            for a in range(n_actions):
                v = T[u, a]
                w = D[k - 1, u] + R[u, a]
                if w > D[k, v]:
                    D[k, v] = w


@jit
def _karp_best(D):
    """max_v min_{0 ≤ k < n} (D_n(v) − D_k(v)) / (n − k) from the filled table D."""
    n = D.shape[1]
    best = -np.inf
    for v in range(n):
        if D[n, v] == -np.inf:
            continue
        worst = np.inf
        for k in range(n):
            if D[k, v] > -np.inf:
                worst = min(worst, (D[n, v] - D[k, v]) / (n - k))
        best = max(best, worst)
    return best


#: table entries one compiled call reads (2²² entries: a few milliseconds), so that Ctrl-C is seen between calls
WALK_WORK = 2**22


def max_mean_cycle(mdp) -> float:
    """The maximum mean reward of any cycle of the model's transition graph (Karp 1978).

    Parameters
    ----------
    mdp : CrawlerMDP or any object with ``T`` (n_states, n_actions) and ``R`` tables, deterministic
        (a slippery floor is refused: its optimum is :func:`crawlerlib.planning.average_reward`'s gain)

    Returns
    -------
    float
        v*, the highest long-run average reward per step any policy can sustain. For the
        crawler, whose moves are all reversible, every cycle is reachable from the start state.
    """
    T, R = deterministic_tables(mdp, "max_mean_cycle")
    n = T.shape[0]
    _validate.memory((n + 1.0) * n * 8, f"mdp with {n} states (Karp's table of (n + 1) × n walks)")
    D = np.full((n + 1, n), -np.inf)
    D[0, :] = 0.0
    rows_per_call = max(1, WALK_WORK // T.size)
    for k in range(1, n + 1, rows_per_call):
        _karp_walks(T, R, D, k, min(k + rows_per_call, n + 1))
    return float(_karp_best(D))
