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

from .._numba import jit
from ..tables import tables


@jit
def _karp(T, R):
    n, n_actions = T.shape
    D = np.full((n + 1, n), -np.inf)
    D[0, :] = 0.0
    for k in range(1, n + 1):
        for u in range(n):
            if D[k - 1, u] == -np.inf:
                continue
            for a in range(n_actions):
                v = T[u, a]
                w = D[k - 1, u] + R[u, a]
                if w > D[k, v]:
                    D[k, v] = w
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


def max_mean_cycle(mdp) -> float:
    """The maximum mean reward of any cycle of the model's transition graph (Karp 1978).

    Parameters
    ----------
    mdp : CrawlerMDP or any object with ``T`` (n_states, n_actions) and ``R`` tables

    Returns
    -------
    float
        v*, the highest long-run average reward per step any policy can sustain. For the
        crawler, whose moves are all reversible, every cycle is reachable from the start state.
    """
    T, R = tables(mdp)
    return float(_karp(T, R))
