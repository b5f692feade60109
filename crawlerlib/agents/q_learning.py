"""Tabular Q-learning (Watkins 1989), for a population of seeds in one call.

The loop, for every run of the population::

    s ← start
    for t = 0 … budget−1:
        a  ← ε-greedy in Q[s]  (or Boltzmann, UCB1; see .exploration)
        s', r ← T[s, a], R[s, a]
        Q[s, a] ← Q[s, a] + α_t · (r + bonus + γ · max_a' Q[s', a'] − Q[s, a])
        s ← s'
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import _validate
from .._numba import jit, randint, seed_states, uniform
from ..planning._tables import start_state, tables
from . import exploration as _exploration
from .exploration import COUNT, EPSILON, directed_action, greedy_action, reward_bonus, row_max
from .population import run_all
from .schedules import Schedule, linear, make, schedule_value


@jit
def q_learning_run(T, R, start, budget, alpha, gamma, explore, strategy, c, rng, Q, N, rewards, values, every,
                   recent):
    """One agent's training run; writes ``Q``, visit counts ``N`` and per-step ``rewards``, and
    returns the state it ends in (so a run can be continued in segments, as PBT does).

    ``alpha`` and ``explore`` are encoded schedules; if ``every`` > 0 the state values
    max_a Q(s, a) are copied into ``values`` every ``every`` steps. If ``recent`` holds w > 1
    slots, the update learns from the mean reward of the last w steps (reward shaping).
    """
    n_actions = Q.shape[1]
    window, recent_sum = recent.shape[0], 0.0
    s = start
    snapshot, next_snapshot = 0, every if every > 0 else budget + 1  # a counter: no modulo per step
    for t in range(budget):
        level = schedule_value(explore, t)  # ε, or τ for Boltzmann
        if strategy == EPSILON or strategy == COUNT:
            if uniform(rng) < level:
                a = randint(rng, n_actions)  # explore
            else:
                a = greedy_action(Q, s, rng)  # exploit, ties at random
        else:
            a = directed_action(Q, N, s, t, strategy, level, c, rng)  # Boltzmann, UCB1
        s_next, r = T[s, a], R[s, a]
        N[s, a] += 1
        learned = r
        if window > 1:  # shaped reward: the mean Δx of the last `window` steps
            recent_sum += r - recent[t % window]
            recent[t % window] = r
            learned = recent_sum / min(t + 1, window)
        target = learned + reward_bonus(N, s, a, strategy, c) + gamma * row_max(Q, s_next)
        Q[s, a] += schedule_value(alpha, t) * (target - Q[s, a])
        rewards[t] = r
        s = s_next
        if t + 1 == next_snapshot:
            for x in range(Q.shape[0]):
                values[snapshot, x] = row_max(Q, x)
            snapshot, next_snapshot = snapshot + 1, next_snapshot + every
    return s


@dataclass(frozen=True)
class TabularRuns:
    """A population of tabular training runs.

    Attributes
    ----------
    rewards : ndarray (n_runs, budget)
        Reward of every step of every run.
    Q : ndarray (n_runs, n_states, n_actions)
        Final Q-tables.
    visits : ndarray of int64 (n_runs, n_states, n_actions)
        How often each run tried each pair.
    seeds : ndarray of int64
        The seed of each run, in order.
    values : ndarray (n_runs, n_snapshots, n_states)
        Snapshots of max_a Q(s, a) every ``config['record_every']`` steps (empty unless asked).
    config : dict
        The hyperparameters of the call.
    model : dict
        For model-based agents, the learned model of each run (see the agent's docstring).
    """

    rewards: np.ndarray
    Q: np.ndarray
    visits: np.ndarray
    seeds: np.ndarray
    values: np.ndarray
    config: dict = field(default_factory=dict)
    model: dict = field(default_factory=dict)

    @property
    def policies(self) -> np.ndarray:
        """Greedy policy of each final Q-table (lowest action index on ties), (n_runs, n_states)."""
        return np.argmax(self.Q, axis=2)


@dataclass
class Population:
    """What every tabular agent sets up: checked tables and arguments, and one row per run of the
    Q-table, visit counts, reward trace and random generator."""

    T: np.ndarray
    R: np.ndarray
    start: int
    budget: int
    seeds: np.ndarray
    alpha: Schedule
    gamma: float
    Q: np.ndarray
    N: np.ndarray
    rewards: np.ndarray
    rng: np.ndarray

    @classmethod
    def create(cls, mdp, budget, seeds, alpha, gamma) -> Population:
        T, R = tables(mdp)
        start = start_state(mdp, None)
        budget = _validate.positive_int("budget", budget)
        seeds = _validate.seeds(seeds)
        alpha_s = make(alpha, "alpha").check_range("alpha", 0.0, 1.0, low_open=True)
        gamma = _validate.gamma(gamma)
        shape = (len(seeds),) + T.shape
        return cls(T, R, start, budget, seeds, alpha_s, gamma, np.zeros(shape), np.zeros(shape, dtype=np.int64),
                   np.empty((len(seeds), budget)), seed_states(seeds))

    def empty_model(self):
        """A learned model per run: every pair a self-loop with reward 0 until it is tried."""
        n_runs, (n_states, n_actions) = len(self.seeds), self.T.shape
        model_next = np.repeat(np.arange(n_states)[None, :, None], n_actions, axis=2).repeat(n_runs, axis=0)
        return model_next, np.zeros((n_runs, n_states, n_actions))


def exploration_schedule(budget, eps_start, eps_end, eps_decay, epsilon) -> Schedule:
    """The ε schedule of an ε-greedy agent: ``epsilon`` if given, else linear ε_start → ε_end
    over ``eps_decay`` steps (default 60 % of the budget)."""
    if epsilon is None:
        eps_decay = int(round(0.6 * budget)) if eps_decay is None else eps_decay
        eps_decay = _validate.positive_int("eps_decay", eps_decay)
        epsilon = linear(_validate.real("eps_start", eps_start, low=0, high=1),
                         _validate.real("eps_end", eps_end, low=0, high=1), eps_decay)
    return make(epsilon, "epsilon").check_range("epsilon", 0.0, 1.0)


def q_learning(
    mdp,
    budget: int,
    seeds,
    alpha=0.5,
    gamma: float = 0.99,
    eps_start: float = 1.0,
    eps_end: float = 0.05,
    eps_decay: int | None = None,
    epsilon: Schedule | None = None,
    exploration: str = "epsilon",
    tau=None,
    beta: float = 0.5,
    c: float = 1.0,
    record_every: int = 0,
    reward_window: int = 1,
    progress: bool = False,
) -> TabularRuns:
    """Train one tabular Q-learner per seed on ``mdp`` and return every run's rewards.

    Parameters
    ----------
    mdp : CrawlerMDP or any object with ``T``, ``R`` and ``start``
    budget : int ≥ 1
        Environment steps per run.
    seeds : iterable of distinct non-negative ints
        One run per seed; a run's numbers depend only on its seed.
    alpha : float in (0, 1] or Schedule
        Learning rate.
    gamma : float in [0, 1)
        Discount factor.
    eps_start, eps_end, eps_decay : float, float, int
        The linear ε schedule, ε_start → ε_end over ``eps_decay`` steps (default 60 % of the
        budget), then constant. Ignored if ``epsilon`` is given.
    epsilon : Schedule, optional
        Any ε schedule (see :mod:`crawlerlib.agents.schedules`).
    exploration : {'epsilon', 'boltzmann', 'count', 'ucb'}
        Action selection (see :mod:`crawlerlib.agents.exploration`). ``count`` is ε-greedy plus
        the bonus β/√N(s,a) in the update; ``ucb`` is UCB1 with constant ``c``.
    tau : float or Schedule
        Softmax temperature for ``boltzmann`` (required there).
    beta, c : float ≥ 0
        Constants of ``count`` and ``ucb``.
    record_every : int ≥ 0
        If positive, keep max_a Q(s, a) every ``record_every`` steps (for animations).
    reward_window : int ≥ 1
        Learn from the mean Δx of the last ``reward_window`` steps instead of Δx (reward
        shaping); ``rewards`` always records the true Δx.
    progress : bool
        Show a progress bar over the runs.

    Returns
    -------
    TabularRuns
    """
    pop = Population.create(mdp, budget, seeds, alpha, gamma)
    T, R, start, budget, seeds, alpha_s, gamma = pop.T, pop.R, pop.start, pop.budget, pop.seeds, pop.alpha, pop.gamma
    if exploration not in _exploration.STRATEGIES:
        raise ValueError(f"exploration={exploration!r} is invalid: expected one of {sorted(_exploration.STRATEGIES)}")
    strategy = _exploration.STRATEGIES[exploration]
    if exploration == "boltzmann":
        if tau is None:
            raise ValueError("tau=None is invalid: exploration='boltzmann' needs a temperature tau > 0")
        explore = make(tau, "tau")
        if min(explore.start, explore.end) <= 0:
            raise ValueError(f"tau={tau!r} is invalid: the temperature must stay > 0")
        constant_c = 0.0
    else:
        explore = exploration_schedule(budget, eps_start, eps_end, eps_decay, epsilon)
        constant_c = {"count": _validate.real("beta", beta, low=0), "ucb": _validate.real("c", c, low=0)}.get(exploration, 0.0)
    record_every = _validate.integer("record_every", record_every, low=0)
    reward_window = _validate.positive_int("reward_window", reward_window)
    n_runs, n_states = len(seeds), T.shape[0]
    Q, N, rewards, rng = pop.Q, pop.N, pop.rewards, pop.rng
    values = np.zeros((n_runs, budget // record_every if record_every else 0, n_states))
    alpha_a, explore_a = alpha_s.as_array(), explore.as_array()

    def run(k):
        q_learning_run(T, R, start, budget, alpha_a, gamma, explore_a, strategy, constant_c, rng[k],
                       Q[k], N[k], rewards[k], values[k], record_every, np.zeros(reward_window))

    run_all(run, n_runs, progress=progress and "Q-learning")
    config = dict(agent="q_learning", budget=budget, alpha=alpha_s, gamma=gamma, exploration=exploration,
                  schedule=explore, constant=constant_c, record_every=record_every, reward_window=reward_window)
    return TabularRuns(rewards, Q, N, seeds, values, config)
