"""How a tabular agent picks its action, and the bonus it may add to a reward.

The tabular loop draws its ε-greedy action with the inlined helper of :mod:`._core` (a call to
an out-of-line function there halves the throughput) and calls :func:`directed_action` for the
others, so every strategy shares the one learning loop. ``level`` is the value of the agent's
exploration schedule at this step (ε or τ) and ``c`` the strategy's constant.

* ``epsilon``    with probability ε a uniformly random action, otherwise greedy
* ``boltzmann``  P(a) ∝ exp(Q(s,a)/τ)
* ``count``      ε-greedy; the update adds β/√N(s,a) to the reward (``c`` = β)
* ``ucb``        argmax Q(s,a) + c·√(ln t / N(s,a)), every untried action first

Greedy ties are broken uniformly at random everywhere. exp and log are the course's own
(:mod:`crawlerlib.elementary`): the platform's differ from one CPU to another in their last bits. The functions take the whole table
and a row index rather than a row view, which also keeps the hot loop fast.
"""

from __future__ import annotations

import numpy as np

from .._numba import jit, jit_inline
from ..elementary import fast_exp, fast_log
from ..rng import randint, uniform
from ._core import greedy_action, row_max

STRATEGIES = {"epsilon": 0, "boltzmann": 1, "count": 2, "ucb": 3}
EPSILON, BOLTZMANN, COUNT, UCB = 0, 1, 2, 3


@jit
def softmax_action(Q, s, tau, rng):
    """Sample from P(a) ∝ exp(Q[s, a] / τ), shifted by the row's max for stability."""
    top = row_max(Q, s)
    total = 0.0
    for a in range(Q.shape[1]):
        total += fast_exp((Q[s, a] - top) / tau)
    u = uniform(rng) * total
    for a in range(Q.shape[1]):
        u -= fast_exp((Q[s, a] - top) / tau)
        if u <= 0.0:
            return a
    return Q.shape[1] - 1


@jit
def ucb_action(Q, N, s, t, c, rng, scores):
    """UCB1: an untried action if any (chosen at random), else argmax Q + c·√(ln t / N).

    ``scores`` is a (1, n_actions) scratch row, so the argmax shares the agents' tie rule.
    """
    n_actions = Q.shape[1]
    untried = 0
    for a in range(n_actions):
        if N[s, a] == 0:
            untried += 1
    if untried > 0:
        pick = randint(rng, untried)
        for a in range(n_actions):
            if N[s, a] == 0:
                if pick == 0:
                    return a
                pick -= 1
    log_t = fast_log(t)
    for a in range(n_actions):
        scores[0, a] = Q[s, a] + c * np.sqrt(log_t / N[s, a])
    return greedy_action(scores, 0, rng)


@jit
def directed_action(Q, N, s, t, strategy, level, c, rng, scores):
    """Boltzmann or UCB1 (kept out of line so the ε-greedy path stays small and fast)."""
    if strategy == BOLTZMANN:
        return softmax_action(Q, s, level, rng)
    return ucb_action(Q, N, s, t + 1, c, rng, scores)


@jit_inline
def reward_bonus(N, s, a, strategy, c):
    """The count bonus β/√N(s,a) (N already counts this visit); zero for other strategies."""
    if strategy == COUNT:
        return c / np.sqrt(N[s, a])
    return 0.0
