"""Prioritized sweeping (Moore & Atkeson 1993; Sutton & Barto 2018, §8.4), for a population of seeds.

Dyna-Q replays remembered transitions at random. Prioritized sweeping replays them in order of
how much they would change: it keeps a queue of pairs keyed by the size of their Bellman error
and, after each update of a state, queues the pairs that *lead into* that state (its
predecessors in the learned model)::

    a ← ε-greedy in Q[s];   s', r ← env(s, a);   Model[s, a] ← (s', r)
    P ← |r + γ max Q[s'] − Q[s, a]|;   if P > θ: queue (s, a) with priority P
    repeat up to n times, while the queue is not empty:
        (ŝ, â) ← the pair of highest priority;   ŝ', r̂ ← Model[ŝ, â]
        Q[ŝ, â] ← Q[ŝ, â] + α (r̂ + γ max Q[ŝ'] − Q[ŝ, â])
        for every (s̄, ā) the model predicts leads to ŝ:
            P ← |r̄ + γ max Q[ŝ] − Q[s̄, ā]|;   if P > θ: queue (s̄, ā) with priority P

As in Sutton & Barto's box, the real transition is learned through the queue, so n ≥ 1 is
needed to learn at all. The model stores one outcome per pair: it assumes a deterministic world.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._numba import jit
from ..constraints import Interval
from ..parallel import CHECK_MASK, run_all
from ..rng import randint
from . import _heap
from ._core import Population, Runs, exploration_schedule, explores, greedy_action, prepare, row_max, sampled_outcome
from .schedules import schedule_value
from .spec import EpsilonGreedy, agent, hyperparameter


@jit
def prioritized_sweeping_run(world, settings, learner, model, queue, rng, stop):
    """One prioritized-sweeping run (see the module docstring); writes ``learner``, ``model`` and ``queue`` in place.

    The arguments come in groups (tuples), so that two same-dtype arrays cannot be swapped by position unnoticed:

    * ``world`` = (successors, probabilities, rewards): the MDP's outcome tables, each (n_states, n_actions, K)
      (a firm floor: K = 1), from which each step samples its outcome (:func:`._core.sampled_outcome`);
    * ``settings`` = (start, budget, alpha, gamma, explore, n_planning, theta): the first state, real steps, the
      encoded schedules of α and ε with the discount between them, queue updates per real step, and the priority
      threshold θ;
    * ``learner`` = (Q, N, rewards): (n_states, n_actions) values and visits, and (budget,) every reward;
    * ``model`` = (model_next, model_reward, first_predecessor, next_predecessor): the learned deterministic model
      (n_states, n_actions), and linked lists (n_states,) and (n_pairs,) of each state's predecessor pairs (−1 ends
      a list);
    * ``queue`` = (prio, item, queued): the priority queue (:mod:`._heap`);
    * ``rng``: the run's generator state;  ``stop``: the stop flag.
    """
    successors, probabilities, outcome_rewards = world
    start, budget, alpha, gamma, explore, n_planning, theta = settings
    Q, N, rewards = learner
    model_next, model_reward, first_predecessor, next_predecessor = model
    prio, item, queued = queue
    n_actions = Q.shape[1]
    size = 0
    s = start
    for t in range(budget):
        if stop[0] != 0:
            return
        a = randint(rng, n_actions) if explores(rng, schedule_value(explore, t)) else greedy_action(Q, s, rng)
        k = sampled_outcome(probabilities, s, a, rng)
        s_next, r = successors[s, a, k], outcome_rewards[s, a, k]
        pair = s * n_actions + a
        if N[s, a] == 0:  # a new edge of the model: remember it as a predecessor of s_next
            next_predecessor[pair] = first_predecessor[s_next]
            first_predecessor[s_next] = pair
        N[s, a] += 1
        model_next[s, a], model_reward[s, a] = s_next, r
        priority = abs(r + gamma * row_max(Q, s_next) - Q[s, a])
        if priority > theta:
            size = _heap.push(prio, item, size, queued, pair, priority)
        step_size = schedule_value(alpha, t)
        for i in range(n_planning):
            if (i & CHECK_MASK) == CHECK_MASK and stop[0] != 0:
                return
            p, size = _heap.pop(prio, item, size, queued)
            if p < 0:
                break
            ps, pa = p // n_actions, p % n_actions
            Q[ps, pa] += step_size * (model_reward[ps, pa] + gamma * row_max(Q, model_next[ps, pa]) - Q[ps, pa])
            target = gamma * row_max(Q, ps)
            q = first_predecessor[ps]
            while q >= 0:
                qs, qa = q // n_actions, q % n_actions
                priority = abs(model_reward[qs, qa] + target - Q[qs, qa])
                if priority > theta:
                    size = _heap.push(prio, item, size, queued, q, priority)
                q = next_predecessor[q]
        rewards[t] = r
        s = s_next


@dataclass(frozen=True, kw_only=True)
class PrioritizedSweeping(EpsilonGreedy):
    """Prioritized sweeping's hyperparameters: :class:`EpsilonGreedy`'s, and

    n_planning : int ≥ 1
        Queue updates per real step (fewer if the queue empties).
    theta : float ≥ 0
        Priority threshold θ: smaller Bellman errors are not queued.
    """

    n_planning: int = hyperparameter(50, Interval(int, 1))
    theta: float = hyperparameter(1e-4, Interval(float, 0.0))


@agent(PrioritizedSweeping)
def prioritized_sweeping(mdp, budget: int, seeds, hp: PrioritizedSweeping, progress: bool) -> Runs:
    """Train one prioritized-sweeping agent per seed.

    Parameters
    ----------
    budget : int ≥ 1
        Real environment steps per run.
    mdp, seeds, progress
        As for :func:`crawlerlib.agents.q_learning`.
    **hyperparameters
        Keyword only, see :class:`PrioritizedSweeping`: n_planning, theta, and the step size, discount
        and ε-greedy schedule as for Q-learning (alpha, gamma, eps_start, eps_end, eps_decay, epsilon).

    Returns
    -------
    Runs
        ``model``: per run, the deterministic model the queue replays from (``next`` state and
        ``reward`` of every pair) and the ``known`` mask of pairs tried at least once.
    """
    pop = Population.create(prepare(mdp, budget, seeds, firm_floor="prioritized_sweeping"), hp)
    n_planning, theta = hp.n_planning, hp.theta
    explore = exploration_schedule(pop.budget, hp)
    n_states = pop.T.shape[0]
    n_pairs = pop.T.size
    model_next, model_reward = pop.empty_model()
    settings = (pop.start, pop.budget, pop.alpha.as_array(), pop.gamma, explore.as_array(), n_planning, theta)

    def run(k):
        first, nxt = np.full(n_states, -1, dtype=np.int64), np.full(n_pairs, -1, dtype=np.int64)
        prioritized_sweeping_run(pop.outcomes, settings, (pop.Q[k], pop.N[k], pop.rewards[k]),
                                 (model_next[k], model_reward[k], first, nxt), _heap.new_heap(n_pairs),
                                 pop.rng[k], pop.stop)

    run_all(run, pop.n_runs, progress=progress and "prioritized sweeping", stop=pop.stop)
    config = dict(agent="prioritized_sweeping", budget=pop.budget, **hp.as_dict(), schedule=explore)
    return pop.result(config, dict(next=model_next, reward=model_reward, known=pop.N > 0))
