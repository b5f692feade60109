"""Tabular Q-learning (Watkins 1989), for a population of seeds in one call.

The loop, for every run of the population::

    s ← start
    for t = 0 … budget−1:
        a  ← ε-greedy in Q[s]  (or Boltzmann, UCB1; see .exploration)
        s', r ← an outcome of (s, a): T[s, a], R[s, a] on a firm floor
        Q[s, a] ← Q[s, a] + α_t · (r + bonus + γ · max_a' Q[s', a'] − Q[s, a])
        s ← s'
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import jit
from ..constraints import Interval, Optional, Options
from ..parallel import CHECK_MASK, new_stop_flag, run_all, run_chunks
from ..rng import randint
from . import exploration as _exploration
from ._core import Population, Runs, check_memory, exploration_schedule, explores, greedy_action, prepare, row_max, sampled_outcome
from .exploration import COUNT, EPSILON, directed_action, reward_bonus
from .schedules import Schedule, constant, schedule_value
from .spec import EpsilonGreedy, ScheduleIn, agent, hyperparameter


@jit
def q_learning_run(world, settings, learner, start, budget, rng, stop):
    """One agent's training run; writes ``learner`` in place and returns the state it ends in (so a run can be
    continued in segments, as PBT does).

    The arguments come in groups (tuples), so that two same-dtype arrays cannot be swapped by position unnoticed:

    * ``world`` = (successors, probabilities, rewards): the MDP's outcome tables, each (n_states, n_actions, K), from
      which each step samples its outcome (:func:`._core.sampled_outcome`; K = 1 on a firm floor). The agent learns
      about the move it chose, whatever the floor made of it;
    * ``settings`` = (alpha, gamma, explore, strategy, c): the encoded schedules of α and of the exploration level
      (ε, or τ for Boltzmann) with the discount between them, the exploration strategy's code and its constant
      (the count bonus's β, UCB1's c);
    * ``learner`` = (Q, N, rewards, values, every, recent): (n_states, n_actions) the table and the visits,
      (budget,) every reward; if ``every`` > 0 the state values max_a Q(s, a) are copied into ``values`` every
      ``every`` steps; if ``recent`` holds w > 1 slots, the update learns from the mean reward of the last w steps
      (reward shaping);
    * ``start``, ``budget``: the first state and the environment steps; ``rng``: the run's generator state;
      ``stop``: the stop flag, which ends the run early when set (Ctrl-C; see :mod:`crawlerlib.parallel`).
    """
    successors, probabilities, outcome_rewards = world
    one_outcome = successors.shape[2] == 1
    alpha, gamma, explore, strategy, c = settings
    Q, N, rewards, values, every, recent = learner
    window, recent_sum = recent.shape[0], 0.0
    scores = np.empty((1, Q.shape[1]))  # scratch row for UCB1's argmax
    s = start
    snapshot, next_snapshot = 0, every if every > 0 else budget + 1  # a counter: no modulo per step
    for t in range(budget):
        if (t & CHECK_MASK) == 0 and stop[0] != 0:
            return s
        level = schedule_value(explore, t)  # ε, or τ for Boltzmann
        if strategy == EPSILON or strategy == COUNT:
            a = randint(rng, Q.shape[1]) if explores(rng, level) else greedy_action(Q, s, rng)  # random ties
        else:
            a = directed_action(Q, N, s, t, strategy, level, c, rng, scores)  # Boltzmann, UCB1
        if one_outcome:  # the firm floor's lookup on a branch of its own: the kernel runs twice as fast
            s_next, r = successors[s, a, 0], outcome_rewards[s, a, 0]
        else:
            k = sampled_outcome(probabilities, s, a, rng)
            s_next, r = successors[s, a, k], outcome_rewards[s, a, k]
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


def q_learning_segment(world, state: int, steps: int, *, alpha: float, gamma: float, epsilon: float, rng, Q, N,
                       rewards, stop=None) -> int:
    """Continue one ε-greedy Q-learning run for ``steps`` steps with constant α, γ and ε.

    For PBT, which trains members in segments and changes their hyperparameters in between:
    ``world`` is the MDP's outcome tables (an agent's ``Environment.outcomes``, or
    :func:`crawlerlib.planning.stochastic.sampled_outcomes` of the MDP), ``rng`` the run's generator row,
    ``Q`` and ``N`` its tables (updated in place), ``rewards`` its (steps,) slice of the reward trace.
    Returns the state the run ends in.
    """
    settings = (constant(alpha).as_array(), gamma, constant(epsilon).as_array(), EPSILON, 0.0)
    learner = (Q, N, rewards, np.zeros((0, Q.shape[0])), 0, np.zeros(1))
    return int(q_learning_run(world, settings, learner, state, steps, rng, new_stop_flag() if stop is None else stop))


@jit
def _segments_of(runs, world, states, steps, alphas, gammas, explores, rng, Q, N, rewards, stop):
    """:func:`q_learning_segment` for each run index in ``runs``, in one compiled loop (``rewards`` are
    the population's (n, steps) slices; ``alphas``, ``explores`` one encoded constant schedule per run)."""
    empty, recent = np.zeros((0, Q.shape[1])), np.zeros(1)
    for j in runs:
        states[j] = q_learning_run(world, (alphas[j], gammas[j], explores[j], EPSILON, 0.0),
                                   (Q[j], N[j], rewards[j], empty, 0, recent), states[j], steps, rng[j], stop)


def q_learning_segments(world, states, steps: int, *, alphas, gammas, epsilons, rng, Q, N, rewards, stop, workers=None):
    """Continue every run of a population for ``steps`` steps, run j with constant α_j, γ_j, ε_j.

    The same as calling :func:`q_learning_segment` for each run (the same numbers), but the runs
    are split into one chunk per core and each chunk is one compiled call: for short segments
    (PBT's 5,000 steps take a fraction of a millisecond) dispatching each run separately would
    cost more than running it. ``states`` (n,) is updated in place.
    """
    alphas = np.array([constant(a).as_array() for a in alphas])
    explores = np.array([constant(e).as_array() for e in epsilons])
    gammas = np.asarray(gammas, dtype=np.float64)
    run_chunks(lambda runs: _segments_of(runs, world, states, steps, alphas, gammas, explores, rng, Q, N, rewards, stop),
               len(states), workers=workers, stop=stop)


@dataclass(frozen=True, kw_only=True)
class QLearning(EpsilonGreedy):
    """Q-learning's hyperparameters: :class:`EpsilonGreedy`'s, and

    exploration : {'epsilon', 'boltzmann', 'count', 'ucb'}
        Action selection (see :mod:`crawlerlib.agents.exploration`). ``count`` is ε-greedy plus
        the bonus β/√N(s,a) in the update; ``ucb`` is UCB1 with constant ``c``.
    tau : float > 0 or Schedule
        Softmax temperature for ``boltzmann`` (required there).
    beta, c : float ≥ 0
        Constants of ``count`` and ``ucb``.
    record_every : int ≥ 0
        If positive, keep max_a Q(s, a) every ``record_every`` steps (for animations).
    reward_window : int in [1, budget]
        Learn from the mean Δx of the last ``reward_window`` steps instead of Δx (reward
        shaping); ``rewards`` always records the true Δx.
    """

    exploration: str = hyperparameter("epsilon", Options(tuple(_exploration.STRATEGIES)))
    tau: float | Schedule | None = hyperparameter(None, Optional(ScheduleIn(Interval(float, 0.0, None, closed="neither"))))
    beta: float = hyperparameter(0.5, Interval(float, 0.0))
    c: float = hyperparameter(1.0, Interval(float, 0.0))
    record_every: int = hyperparameter(0, Interval(int, 0))
    reward_window: int = hyperparameter(1, Interval(int, 1, "budget"))


@agent(QLearning)
def q_learning(mdp, budget: int, seeds, hp: QLearning, progress: bool) -> Runs:
    """Train one tabular Q-learner per seed on ``mdp`` and return every run's rewards.

    Parameters
    ----------
    mdp : CrawlerMDP or any object with ``T``, ``R`` and ``start``
    budget : int ≥ 1
        Environment steps per run.
    seeds : iterable of distinct non-negative ints
        One run per seed; a run's numbers depend only on its seed.
    **hyperparameters
        Keyword only, see :class:`QLearning` (and :class:`EpsilonGreedy`): alpha, gamma, eps_start,
        eps_end, eps_decay, epsilon, exploration, tau, beta, c, record_every, reward_window.
    progress : bool
        Show a progress bar over the runs.

    Returns
    -------
    Runs
    """
    pop = Population.create(prepare(mdp, budget, seeds), hp)
    exploration, record_every = hp.exploration, hp.record_every
    strategy = _exploration.STRATEGIES[exploration]
    if exploration == "boltzmann":
        if hp.tau is None:
            raise ValueError("tau=None is invalid: exploration='boltzmann' needs a temperature tau > 0")
        explore, constant_c = hp.tau, 0.0
    else:
        explore = exploration_schedule(pop.budget, hp)
        constant_c = {"count": hp.beta, "ucb": hp.c}.get(exploration, 0.0)
    n_snapshots = pop.budget // record_every if record_every else 0
    check_memory(pop.n_runs * n_snapshots * pop.T.shape[0] * 8.0, f"record_every={record_every} with budget={pop.budget}")
    values = np.zeros((pop.n_runs, n_snapshots, pop.T.shape[0]))
    alpha_a, explore_a = pop.alpha.as_array(), explore.as_array()

    world, settings = pop.outcomes, (alpha_a, pop.gamma, explore_a, strategy, constant_c)

    def run(k):
        learner = (pop.Q[k], pop.N[k], pop.rewards[k], values[k], record_every, np.zeros(hp.reward_window))
        q_learning_run(world, settings, learner, pop.start, pop.budget, pop.rng[k], pop.stop)

    run_all(run, pop.n_runs, progress=progress and "Q-learning", stop=pop.stop)
    config = dict(agent="q_learning", budget=pop.budget, **hp.as_dict(), schedule=explore, constant=constant_c, slip=pop.slip)
    return pop.result(config, values=values)
