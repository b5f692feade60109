"""Tabular Q-learning with the DQN's experience replay: the control for act 10.

The DQN of act 10 differs from tabular Q-learning in two ways at once: it generalises across
states (a network on the joint angles), and it learns from a replay buffer, making
``batch / train_every`` updates (8 by default) per real step where tabular makes one. This
agent keeps the table and takes the replay: the same buffer, warm-up, minibatch, update period
and target table as :func:`crawlerlib.agents.dqn`. What it gains over plain Q-learning is what
replay alone buys; what the DQN gains over it is what the network adds.

For every run::

    s ← start
    for t = 0 … budget−1:
        a ← ε-greedy in Q[s] (random ties);  s', r ← T[s, a], R[s, a]
        store (s, a, r, s') in the ring buffer
        if t ≥ warmup and t mod train_every = 0:
            for each of `batch` transitions (x, b, r, x') drawn uniformly from the buffer:
                Q[x, b] ← Q[x, b] + α · (r + γ · max_b' Q̄[x', b'] − Q[x, b])
        every target_sync steps: Q̄ ← Q
        s ← s'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import jit
from ..constraints import Interval
from ..parallel import CHECK_MASK, run_all
from ..rng import randint
from ._core import Population, Runs, check_memory, exploration_schedule, explores, greedy_action, prepare, row_max, sampled_outcome
from .schedules import schedule_value
from .spec import EpsilonGreedy, agent, hyperparameter


@jit
def replay_q_learning_run(world, settings, learner, memory, rng, stop):
    """One run of replayed tabular Q-learning (see the module docstring); writes ``learner`` and ``memory`` in place.

    The arguments come in groups (tuples), so that two same-dtype arrays cannot be swapped by position unnoticed:

    * ``world`` = (successors, probabilities, rewards): the MDP's outcome tables, each (n_states, n_actions, K)
      (a firm floor: K = 1), from which each step samples its outcome (:func:`._core.sampled_outcome`);
    * ``settings`` = (start, budget, alpha, gamma, explore, batch, capacity, train_every, warmup, target_sync): the
      first state, environment steps, the encoded schedules of α and ε with the discount between them, the
      minibatch size, ring-buffer size, steps between replays, transitions stored before the first, and steps
      between target-table copies;
    * ``learner`` = (Q, Q_target, N, rewards): (n_states, n_actions) the table, its target copy and the visits, and
      (budget,) every reward;
    * ``memory`` = (buf_s, buf_a, buf_r, buf_next): (capacity,) the ring buffer's states, actions, rewards and
      next states;
    * ``rng``: the run's generator state;  ``stop``: the stop flag.
    """
    successors, probabilities, outcome_rewards = world
    start, budget, alpha, gamma, explore, batch, capacity, train_every, warmup, target_sync = settings
    Q, Q_target, N, rewards = learner
    buf_s, buf_a, buf_r, buf_next = memory
    s, size, head = start, 0, 0
    for t in range(budget):
        if (t & CHECK_MASK) == 0 and stop[0] != 0:
            return
        a = randint(rng, Q.shape[1]) if explores(rng, schedule_value(explore, t)) else greedy_action(Q, s, rng)
        k = sampled_outcome(probabilities, s, a, rng)
        s_next, r = successors[s, a, k], outcome_rewards[s, a, k]
        N[s, a] += 1
        rewards[t] = r
        buf_s[head], buf_a[head], buf_r[head], buf_next[head] = s, a, r, s_next
        head = (head + 1) % capacity
        size = min(size + 1, capacity)
        if t >= warmup and t % train_every == 0:
            step = schedule_value(alpha, t)
            for _ in range(batch):
                k = randint(rng, size)
                x, b = buf_s[k], buf_a[k]
                Q[x, b] += step * (buf_r[k] + gamma * row_max(Q_target, buf_next[k]) - Q[x, b])
        if (t + 1) % target_sync == 0:
            Q_target[:, :] = Q
        s = s_next


@dataclass(frozen=True, kw_only=True)
class ReplayQLearning(EpsilonGreedy):
    """Replayed Q-learning's hyperparameters: :class:`EpsilonGreedy`'s, and, as for
    :func:`crawlerlib.agents.dqn` (same defaults): ``batch`` updates every ``train_every`` steps once
    ``warmup`` transitions are stored, from a ring buffer of ``buffer`` transitions, with targets from a
    table copied every ``target_sync`` steps."""

    batch: int = hyperparameter(32, Interval(int, 1, 100_000))
    buffer: int = hyperparameter(50_000, Interval(int, 1))
    train_every: int = hyperparameter(4, Interval(int, 1))
    warmup: int = hyperparameter(1_000, Interval(int, 1))
    target_sync: int = hyperparameter(1_000, Interval(int, 1))


@agent(ReplayQLearning)
def replay_q_learning(mdp, budget: int, seeds, hp: ReplayQLearning, progress: bool) -> Runs:
    """Tabular Q-learning that learns only from replayed minibatches, as the DQN does.

    Parameters
    ----------
    mdp, budget, seeds, progress
        As for :func:`crawlerlib.agents.q_learning`.
    **hyperparameters
        Keyword only, see :class:`ReplayQLearning`: alpha, gamma, eps_start, eps_end, eps_decay, epsilon
        as for :func:`crawlerlib.agents.q_learning`; batch, buffer, train_every, warmup, target_sync as
        for :func:`crawlerlib.agents.dqn`.

    Returns
    -------
    Runs
    """
    buffer, batch, train_every, warmup, target_sync = hp.buffer, hp.batch, hp.train_every, hp.warmup, hp.target_sync
    pop = Population.create(prepare(mdp, budget, seeds, firm_floor="replay_q_learning"), hp)
    explore = exploration_schedule(pop.budget, hp)
    capacity = min(buffer, pop.budget)
    check_memory(pop.n_runs * (capacity * 32.0 + pop.T.size * 8.0), f"buffer={buffer} with {pop.n_runs} seeds")
    settings = (pop.start, pop.budget, pop.alpha.as_array(), pop.gamma, explore.as_array(), batch, capacity,
                train_every, warmup, target_sync)

    def run(k):
        memory = (np.zeros(capacity, np.int64), np.zeros(capacity, np.int64), np.zeros(capacity),
                  np.zeros(capacity, np.int64))
        replay_q_learning_run(pop.outcomes, settings, (pop.Q[k], np.zeros_like(pop.Q[k]), pop.N[k], pop.rewards[k]),
                              memory, pop.rng[k], pop.stop)

    run_all(run, pop.n_runs, progress=progress and "replayed Q-learning", stop=pop.stop)
    config = dict(agent="replay_q_learning", budget=pop.budget, **hp.as_dict(), schedule=explore, capacity=capacity)
    return pop.result(config)
